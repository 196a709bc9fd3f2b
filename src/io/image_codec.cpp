#include "image_codec.h"

#include <opencv2/imgproc.hpp>

#include <jpeglib.h>
#include <png.h>
#include <tiffio.h>

#include <algorithm>
#include <csetjmp>
#include <cstdint>
#include <cstdio> // jpeglib.h needs FILE
#include <cstring>
#include <mutex>

namespace edgegrasp {
namespace io {
namespace codec {

namespace {

bool
sizeOk(std::uint64_t w, std::uint64_t h, std::string& error)
{
  if (w == 0 || h == 0 || w > static_cast<std::uint64_t>(kMaxSide) ||
      h > static_cast<std::uint64_t>(kMaxSide) || w * h > kMaxPixels) {
    error = "image of " + std::to_string(w) + " x " + std::to_string(h) +
            " pixels (at most " + std::to_string(kMaxSide) + " a side and " +
            std::to_string(kMaxPixels) + " in all)";
    return false;
  }
  return true;
}

// --- PNG
// ------------------------------------------------------------------------------ libpng
// reports errors by longjmp: every function that calls setjmp keeps only plain data in
// its frame, and the image memory belongs to the caller.

struct PngRead {
  const unsigned char* data;
  std::size_t size, pos;
  char message[160];
};

void
pngError(png_structp png, png_const_charp msg)
{
  auto* r = static_cast<PngRead*>(png_get_error_ptr(png));
  std::snprintf(r->message, sizeof r->message, "%s", msg);
  png_longjmp(png, 1);
}

void
pngWarning(png_structp, png_const_charp)
{}

void
pngReadBytes(png_structp png, png_bytep out, png_size_t n)
{
  auto* r = static_cast<PngRead*>(png_get_io_ptr(png));
  if (r->size - r->pos < n)
    png_error(png, "truncated");
  std::memcpy(out, r->data + r->pos, n);
  r->pos += n;
}

struct PngShape {
  png_uint_32 width = 0, height = 0;
  int depth = 0, channels = 0;
};

// Reads the header and sets the transforms; false with r.message on error.
bool
pngHeader(png_structp png, png_infop info, PngRead& r, PngShape& shape)
{
  if (setjmp(png_jmpbuf(png)))
    return false;
  png_set_read_fn(png, &r, pngReadBytes);
  png_set_user_limits(png, kMaxSide, kMaxSide);
  png_read_info(png, info);
  const int type = png_get_color_type(png, info);
  const int bits = png_get_bit_depth(png, info);
  if (type == PNG_COLOR_TYPE_PALETTE)
    png_set_palette_to_rgb(png);
  if (type == PNG_COLOR_TYPE_GRAY && bits < 8)
    png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) {
    if (type == PNG_COLOR_TYPE_GRAY)
      png_set_strip_alpha(png); // a transparent grey level is still that grey
    else
      png_set_tRNS_to_alpha(png);
  }
  if (type == PNG_COLOR_TYPE_GRAY_ALPHA)
    png_set_strip_alpha(png);
  if (bits == 16)
    png_set_swap(png); // host order (little-endian)
  png_set_bgr(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  shape.width = png_get_image_width(png, info);
  shape.height = png_get_image_height(png, info);
  shape.depth = png_get_bit_depth(png, info);
  shape.channels = png_get_channels(png, info);
  return true;
}

bool
pngRows(png_structp png, png_bytepp rows)
{
  if (setjmp(png_jmpbuf(png)))
    return false;
  png_read_image(png, rows);
  png_read_end(png, nullptr);
  return true;
}

cv::Mat
decodePng(const unsigned char* data, std::size_t size, std::string& error)
{
  PngRead r{data, size, 0, {0}};
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, &r, pngError, pngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    error = "out of memory";
    return {};
  }
  PngShape s;
  cv::Mat img;
  if (pngHeader(png, info, r, s)) {
    if ((s.depth == 8 || s.depth == 16) && s.channels >= 1 && s.channels <= 4 &&
        s.channels != 2 && sizeOk(s.width, s.height, error)) {
      img.create(static_cast<int>(s.height), static_cast<int>(s.width),
                 CV_MAKETYPE(s.depth == 16 ? CV_16U : CV_8U, s.channels));
      std::vector<png_bytep> rows(s.height);
      for (png_uint_32 v = 0; v < s.height; ++v)
        rows[v] = img.ptr<png_byte>(static_cast<int>(v));
      if (!pngRows(png, rows.data())) {
        img.release();
        error = std::string("damaged PNG (") + r.message + ")";
      }
    }
    else if (error.empty())
      error = "PNG of " + std::to_string(s.channels) + " channel(s) of " +
              std::to_string(s.depth) + " bits";
  }
  else
    error = std::string("damaged PNG (") + r.message + ")";
  png_destroy_read_struct(&png, &info, nullptr);
  return img;
}

struct PngWrite {
  std::vector<unsigned char>* out;
  char message[160];
};

void
pngWriteError(png_structp png, png_const_charp msg)
{
  auto* w = static_cast<PngWrite*>(png_get_error_ptr(png));
  std::snprintf(w->message, sizeof w->message, "%s", msg);
  png_longjmp(png, 1);
}

void
pngWriteBytes(png_structp png, png_bytep data, png_size_t n)
{
  auto* w = static_cast<PngWrite*>(png_get_io_ptr(png));
  w->out->insert(w->out->end(), data, data + n);
}

void
pngFlush(png_structp)
{}

bool
pngWrite(png_structp png, png_infop info, PngWrite& w, png_uint_32 width,
         png_uint_32 height, int bits, int type, bool swap, png_bytepp rows)
{
  if (setjmp(png_jmpbuf(png)))
    return false;
  png_set_write_fn(png, &w, pngWriteBytes, pngFlush);
  png_set_compression_level(png, 3);
  png_set_IHDR(png, info, width, height, bits, type, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (type == PNG_COLOR_TYPE_RGB || type == PNG_COLOR_TYPE_RGB_ALPHA)
    png_set_bgr(png);
  if (swap)
    png_set_swap(png);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  return true;
}

// --- TIFF
// -----------------------------------------------------------------------------

struct TiffMemory {
  const unsigned char* data = nullptr;       // reading
  std::vector<unsigned char>* out = nullptr; // writing
  std::size_t size = 0;
  toff_t pos = 0;
};

tsize_t
tiffRead(thandle_t h, tdata_t buf, tsize_t n)
{
  auto* m = static_cast<TiffMemory*>(h);
  if (!m->data || m->pos >= m->size || n <= 0)
    return 0;
  const std::size_t k = std::min<std::size_t>(
      static_cast<std::size_t>(n), m->size - static_cast<std::size_t>(m->pos));
  std::memcpy(buf, m->data + m->pos, k);
  m->pos += k;
  return static_cast<tsize_t>(k);
}

tsize_t
tiffWrite(thandle_t h, tdata_t buf, tsize_t n)
{
  auto* m = static_cast<TiffMemory*>(h);
  if (!m->out || n < 0)
    return 0;
  const std::size_t end =
      static_cast<std::size_t>(m->pos) + static_cast<std::size_t>(n);
  if (end > m->out->size())
    m->out->resize(end);
  std::memcpy(m->out->data() + m->pos, buf, static_cast<std::size_t>(n));
  m->pos = end;
  m->size = std::max(m->size, end);
  return n;
}

toff_t
tiffSeek(thandle_t h, toff_t off, int whence)
{
  auto* m = static_cast<TiffMemory*>(h);
  std::int64_t base = 0;
  if (whence == SEEK_CUR)
    base = static_cast<std::int64_t>(m->pos);
  else if (whence == SEEK_END)
    base = static_cast<std::int64_t>(m->size);
  const std::int64_t to = base + static_cast<std::int64_t>(off);
  if (to < 0)
    return static_cast<toff_t>(-1);
  m->pos = static_cast<toff_t>(to);
  return m->pos;
}

int
tiffClose(thandle_t)
{
  return 0;
}

toff_t
tiffSize(thandle_t h)
{
  return static_cast<TiffMemory*>(h)->size;
}

int
tiffMap(thandle_t, tdata_t*, toff_t*)
{
  return 0;
}

void
tiffUnmap(thandle_t, tdata_t, toff_t)
{}

// libtiff prints its errors and warnings on stderr unless told otherwise (a global
// setting, made once).
void
silenceTiff()
{
  static std::once_flag once;
  std::call_once(once, [] {
    TIFFSetErrorHandler(nullptr);
    TIFFSetWarningHandler(nullptr);
  });
}

cv::Mat
decodeTiff(const unsigned char* data, std::size_t size, std::string& error)
{
  silenceTiff();
  TiffMemory m;
  m.data = data;
  m.size = size;
  TIFF* t = TIFFClientOpen("memory", "rm", &m, tiffRead, tiffWrite, tiffSeek, tiffClose,
                           tiffSize, tiffMap, tiffUnmap);
  if (!t) {
    error = "damaged TIFF (no readable header)";
    return {};
  }
  std::uint32_t w = 0, h = 0;
  std::uint16_t bits = 0, spp = 1, planar = PLANARCONFIG_CONTIG,
                format = SAMPLEFORMAT_UINT, photometric = PHOTOMETRIC_MINISBLACK;
  TIFFGetField(t, TIFFTAG_IMAGEWIDTH, &w);
  TIFFGetField(t, TIFFTAG_IMAGELENGTH, &h);
  TIFFGetFieldDefaulted(t, TIFFTAG_BITSPERSAMPLE, &bits);
  TIFFGetFieldDefaulted(t, TIFFTAG_SAMPLESPERPIXEL, &spp);
  TIFFGetFieldDefaulted(t, TIFFTAG_PLANARCONFIG, &planar);
  TIFFGetFieldDefaulted(t, TIFFTAG_SAMPLEFORMAT, &format);
  TIFFGetField(t, TIFFTAG_PHOTOMETRIC, &photometric);
  cv::Mat img;
  if (!sizeOk(w, h, error)) {
  }
  else if ((bits != 8 && bits != 16) || (spp != 1 && spp != 3 && spp != 4) ||
           planar != PLANARCONFIG_CONTIG || format != SAMPLEFORMAT_UINT ||
           TIFFIsTiled(t) ||
           !(photometric == PHOTOMETRIC_MINISBLACK || photometric == PHOTOMETRIC_RGB))
    error = "TIFF of " + std::to_string(spp) + " sample(s) of " + std::to_string(bits) +
            " bits that is not read here (striped, unsigned, 8 or 16 bits, grey or "
            "RGB(A) only)";
  else {
    img.create(static_cast<int>(h), static_cast<int>(w),
               CV_MAKETYPE(bits == 16 ? CV_16U : CV_8U, spp));
    const tmsize_t need = static_cast<tmsize_t>(img.step[0]);
    if (TIFFScanlineSize(t) != need) {
      error = "damaged TIFF (row size)";
      img.release();
    }
    for (std::uint32_t v = 0; !img.empty() && v < h; ++v)
      if (TIFFReadScanline(t, img.ptr(static_cast<int>(v)), v, 0) < 0) {
        error = "damaged TIFF (row " + std::to_string(v) + " unreadable)";
        img.release();
      }
    if (!img.empty() && spp >= 3) // RGB(A) → BGR(A), in place
      cv::cvtColor(img, img, spp == 3 ? cv::COLOR_RGB2BGR : cv::COLOR_RGBA2BGRA);
  }
  TIFFClose(t);
  return img;
}

// --- JPEG
// -----------------------------------------------------------------------------

struct JpegError {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

void
jpegFail(j_common_ptr c)
{
  auto* e = reinterpret_cast<JpegError*>(c->err);
  (*c->err->format_message)(c, e->message);
  std::longjmp(e->jump, 1);
}

void
jpegQuiet(j_common_ptr, int)
{}

bool
jpegHeader(jpeg_decompress_struct& c, JpegError& e, const unsigned char* data,
           std::size_t size)
{
  if (setjmp(e.jump))
    return false;
  jpeg_create_decompress(&c);
  jpeg_mem_src(&c, data, static_cast<unsigned long>(size));
  jpeg_read_header(&c, TRUE);
  c.out_color_space = c.num_components == 1 ? JCS_GRAYSCALE : JCS_EXT_BGR;
  jpeg_start_decompress(&c);
  return true;
}

bool
jpegRows(jpeg_decompress_struct& c, JpegError& e, unsigned char* dst, std::size_t step)
{
  if (setjmp(e.jump))
    return false;
  while (c.output_scanline < c.output_height) {
    JSAMPROW row = dst + step * c.output_scanline;
    jpeg_read_scanlines(&c, &row, 1);
  }
  jpeg_finish_decompress(&c);
  return true;
}

cv::Mat
decodeJpeg(const unsigned char* data, std::size_t size, std::string& error)
{
  jpeg_decompress_struct c{};
  JpegError e{};
  c.err = jpeg_std_error(&e.mgr);
  e.mgr.error_exit = jpegFail;
  e.mgr.emit_message = jpegQuiet;
  cv::Mat img;
  if (!jpegHeader(c, e, data, size))
    error = std::string("damaged JPEG (") + e.message + ")";
  else if (sizeOk(c.output_width, c.output_height, error)) {
    img.create(static_cast<int>(c.output_height), static_cast<int>(c.output_width),
               c.output_components == 1 ? CV_8UC1 : CV_8UC3);
    if (c.output_components != img.channels()) {
      error = "JPEG of " + std::to_string(c.output_components) + " components";
      img.release();
    }
    else if (!jpegRows(c, e, img.data, img.step[0])) {
      error = std::string("damaged JPEG (") + e.message + ")";
      img.release();
    }
  }
  jpeg_destroy_decompress(&c);
  return img;
}

} // namespace

cv::Mat
decode(const unsigned char* data, std::size_t size, std::string& error)
{
  error.clear();
  static const unsigned char png_magic[8] = {0x89, 'P',  'N',  'G',
                                             '\r', '\n', 0x1a, '\n'};
  if (size >= 8 && std::memcmp(data, png_magic, 8) == 0)
    return decodePng(data, size, error);
  if (size >= 4 &&
      (std::memcmp(data, "II*\0", 4) == 0 || std::memcmp(data, "MM\0*", 4) == 0))
    return decodeTiff(data, size, error);
  if (size >= 3 && data[0] == 0xFF && data[1] == 0xD8 && data[2] == 0xFF)
    return decodeJpeg(data, size, error);
  error = "not a PNG, TIFF or JPEG image";
  return {};
}

bool
encodePng(const cv::Mat& image, std::vector<unsigned char>& out, std::string& error)
{
  int type = 0, bits = 8;
  switch (image.type()) {
  case CV_8UC1: type = PNG_COLOR_TYPE_GRAY; break;
  case CV_8UC3: type = PNG_COLOR_TYPE_RGB; break;
  case CV_8UC4: type = PNG_COLOR_TYPE_RGB_ALPHA; break;
  case CV_16UC1:
    type = PNG_COLOR_TYPE_GRAY;
    bits = 16;
    break;
  default: error = "no PNG for this image type"; return false;
  }
  if (image.empty()) {
    error = "an empty image";
    return false;
  }
  PngWrite w{&out, {0}};
  out.clear();
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, &w, pngWriteError, pngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    error = "out of memory";
    return false;
  }
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.rows));
  for (int v = 0; v < image.rows; ++v)
    rows[v] = const_cast<png_bytep>(image.ptr<png_byte>(v));
  const bool ok = pngWrite(png, info, w, static_cast<png_uint_32>(image.cols),
                           static_cast<png_uint_32>(image.rows), bits, type, bits == 16,
                           rows.data());
  png_destroy_write_struct(&png, &info);
  if (!ok)
    error = std::string("PNG encoder: ") + w.message;
  return ok;
}

bool
encodeTiff(const cv::Mat& image, std::vector<unsigned char>& out, std::string& error)
{
  if (image.empty() || (image.type() != CV_8UC1 && image.type() != CV_8UC3 &&
                        image.type() != CV_16UC1)) {
    error = "no TIFF for this image type";
    return false;
  }
  silenceTiff();
  out.clear();
  TiffMemory m;
  m.out = &out;
  TIFF* t = TIFFClientOpen("memory", "w", &m, tiffRead, tiffWrite, tiffSeek, tiffClose,
                           tiffSize, tiffMap, tiffUnmap);
  if (!t) {
    error = "TIFF encoder: cannot start";
    return false;
  }
  cv::Mat rgb; // a new buffer for colour (the caller's image is never written)
  if (image.channels() == 3)
    cv::cvtColor(image, rgb, cv::COLOR_BGR2RGB);
  else
    rgb = image;
  TIFFSetField(t, TIFFTAG_IMAGEWIDTH, static_cast<std::uint32_t>(image.cols));
  TIFFSetField(t, TIFFTAG_IMAGELENGTH, static_cast<std::uint32_t>(image.rows));
  TIFFSetField(t, TIFFTAG_BITSPERSAMPLE,
               static_cast<std::uint16_t>(8 * image.elemSize1()));
  TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL,
               static_cast<std::uint16_t>(image.channels()));
  TIFFSetField(t, TIFFTAG_PHOTOMETRIC,
               image.channels() == 1 ? PHOTOMETRIC_MINISBLACK : PHOTOMETRIC_RGB);
  TIFFSetField(t, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
  TIFFSetField(t, TIFFTAG_COMPRESSION, COMPRESSION_LZW);
  TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, TIFFDefaultStripSize(t, 0));
  bool ok = true;
  for (int v = 0; ok && v < rgb.rows; ++v)
    ok = TIFFWriteScanline(t, const_cast<uchar*>(rgb.ptr(v)),
                           static_cast<std::uint32_t>(v), 0) >= 0;
  TIFFClose(t); // writes the directory
  if (!ok)
    error = "TIFF encoder: a row was not written";
  return ok;
}

} // namespace codec
} // namespace io
} // namespace edgegrasp
