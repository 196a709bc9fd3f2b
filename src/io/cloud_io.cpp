#include "image_codec.h"
#include "read_file.h"

#include <edgegrasp/filters/edge_params.h>
#include <edgegrasp/io/cloud_io.h>
#include <edgegrasp/io/config_error.h>
#include <edgegrasp/io/output_files.h>
#include <edgegrasp/io/pcd_format.h>

#include <pcl/PCLPointCloud2.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

namespace edgegrasp {
namespace io {

namespace fs = std::filesystem;

namespace {

int
fieldIndex(const pcl::PCLPointCloud2& c, const std::string& name)
{
  for (std::size_t i = 0; i < c.fields.size(); ++i)
    if (c.fields[i].name == name)
      return static_cast<int>(i);
  return -1;
}

} // namespace

void
writeFileAtomic(const std::string& path, const std::string& content)
{
  OutputSet set;
  set.writeText(path, content);
  set.commit();
}

namespace {

constexpr std::size_t kMaxPcdFileBytes = std::size_t(4) << 30;

} // namespace

Frame
frameFromPcd(const std::string& name, const char* bytes, std::size_t n)
{
  Frame f;
  f.path = name;
  f.blob = std::make_shared<pcl::PCLPointCloud2>();
  decodePcd(name, bytes, n, *f.blob);
  const pcl::PCLPointCloud2& c = *f.blob;
  int xyz_k[3];
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    xyz_k[a] = fieldIndex(c, axes[a]);
    if (xyz_k[a] < 0 || c.fields[xyz_k[a]].datatype != pcl::PCLPointField::FLOAT32 ||
        c.fields[xyz_k[a]].count != 1)
      throw InputError(name + ": field '" + axes[a] +
                       "' missing or not one float32 (SIZE 4, TYPE F, COUNT 1)");
  }
  f.xyz.resize(static_cast<int>(c.width), static_cast<int>(c.height));
  const std::size_t n_pts = f.xyz.size();
  std::vector<float>* dst[3] = {&f.xyz.x, &f.xyz.y, &f.xyz.z};
  bool dense = true, finite_or_nan = true;
  for (int a = 0; a < 3; ++a) {
    const std::size_t off = c.fields[xyz_k[a]].offset;
    float* out = dst[a]->data();
    const unsigned char* in = c.data.data() + off;
    bool nan = false, inf = false; // branch-free per point
    for (std::size_t i = 0; i < n_pts; ++i) {
      float v;
      std::memcpy(&v, in + i * c.point_step, 4);
      out[i] = v;
      nan |= v != v;
      inf |= std::fabs(v) == std::numeric_limits<float>::infinity();
    }
    dense = dense && !nan;
    finite_or_nan = finite_or_nan && !inf;
  }
  f.blob->is_dense = dense;
  if (!finite_or_nan) // which point, and which of its coordinates
    throw InputError(name + ": " + filters::findInfinite(f.xyz));
  const int lk = fieldIndex(c, "label");
  if (lk >= 0 && c.fields[lk].datatype == pcl::PCLPointField::UINT32) {
    f.has_labels = true;
    f.labels.resize(n_pts);
    const std::size_t off = c.fields[lk].offset;
    for (std::size_t i = 0; i < n_pts; ++i)
      std::memcpy(&f.labels[i], &c.data[i * c.point_step + off], 4);
  }
  int ck = fieldIndex(c, "rgba");
  if (ck < 0)
    ck = fieldIndex(c, "rgb");
  if (ck >= 0 && c.fields[ck].count == 1 &&
      (c.fields[ck].datatype == pcl::PCLPointField::UINT32 ||
       c.fields[ck].datatype == pcl::PCLPointField::FLOAT32)) {
    f.has_rgb = true;
    f.rgb.resize(n_pts);
    const std::size_t off = c.fields[ck].offset;
    for (std::size_t i = 0; i < n_pts; ++i) {
      std::uint32_t v;
      std::memcpy(&v, &c.data[i * c.point_step + off], 4);
      f.rgb[i] = v & 0x00FFFFFFu;
    }
  }
  return f;
}

Frame
loadFrame(const std::string& path)
{
  // decodePcd checks the header and every size against the bytes read before it
  // allocates anything for the points.
  const FileBytes bytes = readRegularFile(path, kMaxPcdFileBytes, true);
  return frameFromPcd(path, bytes.data.get(), bytes.size);
}

Frame
loadDepthImage(const std::string& path, const CameraIntrinsics& camera)
{
  const std::string bad = camera.validate();
  if (!bad.empty())
    throw InputError(path + ": " + bad);
  const FileBytes bytes = readRegularFile(path, kMaxPcdFileBytes, true);
  std::string why;
  const cv::Mat depth = codec::decode(
      reinterpret_cast<const unsigned char*>(bytes.data.get()), bytes.size, why);
  if (depth.empty())
    throw InputError(path + ": not a readable image (" + why + ")");
  if (depth.type() != CV_16UC1)
    throw InputError(path + ": not a 16-bit single-channel depth image (got " +
                     std::to_string(depth.channels()) + " channel(s) of " +
                     std::to_string(8 * depth.elemSize1()) +
                     " bits); a colour image given as depth?");
  if (depth.cols != camera.width || depth.rows != camera.height)
    throw InputError(path + ": depth image is " + std::to_string(depth.cols) + " x " +
                     std::to_string(depth.rows) + " but the camera profile is " +
                     std::to_string(camera.width) + " x " +
                     std::to_string(camera.height));
  Frame f;
  f.path = path;
  f.xyz.resize(depth.cols, depth.rows);
  for (int v = 0; v < depth.rows; ++v) {
    const std::uint16_t* row = depth.ptr<std::uint16_t>(v);
    for (int u = 0; u < depth.cols; ++u) {
      if (row[u] == 0)
        continue; // no measurement
      const std::size_t i = static_cast<std::size_t>(v) * depth.cols + u;
      const double z = row[u] * camera.depth_unit_m;
      f.xyz.x[i] = static_cast<float>((u - camera.cx) * z / camera.fx);
      f.xyz.y[i] = static_cast<float>((v - camera.cy) * z / camera.fy);
      f.xyz.z[i] = static_cast<float>(z);
    }
  }
  // An organized XYZ blob, so that writers extending the frame (edge labels) work on
  // depth images as on PCD files.
  f.blob = std::make_shared<pcl::PCLPointCloud2>();
  pcl::PCLPointCloud2& c = *f.blob;
  c.width = static_cast<std::uint32_t>(depth.cols);
  c.height = static_cast<std::uint32_t>(depth.rows);
  for (int k = 0; k < 3; ++k) {
    pcl::PCLPointField pf;
    pf.name = std::string(1, "xyz"[k]);
    pf.offset = static_cast<std::uint32_t>(4 * k);
    pf.datatype = pcl::PCLPointField::FLOAT32;
    pf.count = 1;
    c.fields.push_back(pf);
  }
  c.point_step = 12;
  c.row_step = 12 * c.width;
  c.data.resize(static_cast<std::size_t>(c.row_step) * c.height);
  for (std::size_t i = 0; i < f.xyz.size(); ++i) {
    std::memcpy(&c.data[12 * i], &f.xyz.x[i], 4);
    std::memcpy(&c.data[12 * i + 4], &f.xyz.y[i], 4);
    std::memcpy(&c.data[12 * i + 8], &f.xyz.z[i], 4);
  }
  return f;
}

std::size_t
writeDepthImage(const filters::OrganizedXYZ& xyz, const CameraIntrinsics& camera,
                const std::string& path, OutputSet& set)
{
  const std::string ext = lowerExtension(path);
  if (!isDepthImagePath(path))
    throw InputError(path + ": a depth image's name ends in .png, .tif or .tiff");
  if (!(camera.depth_unit_m > 0))
    throw InputError(path + ": the camera's depth_unit_m must be > 0");
  cv::Mat depth(xyz.height, xyz.width, CV_16UC1, cv::Scalar(0));
  std::size_t too_far = 0;
  for (int v = 0; v < xyz.height; ++v)
    for (int u = 0; u < xyz.width; ++u) {
      const float z = xyz.z[static_cast<std::size_t>(v) * xyz.width + u];
      if (!std::isfinite(z) || z <= 0)
        continue;
      const double units = std::round(z / camera.depth_unit_m);
      if (units > 65535) {
        ++too_far;
        continue;
      }
      depth.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(units);
    }
  std::vector<unsigned char> bytes;
  std::string why;
  if (!(ext == ".png" ? codec::encodePng(depth, bytes, why)
                      : codec::encodeTiff(depth, bytes, why)))
    throw InputError(path + ": cannot write the depth image (" + why + ")");
  set.writeBytes(path, reinterpret_cast<const char*>(bytes.data()), bytes.size());
  return too_far;
}

bool
isDepthImagePath(const std::string& path)
{
  const std::string ext = lowerExtension(path);
  return ext == ".png" || ext == ".tif" || ext == ".tiff";
}

void
loadColourImage(const std::string& path, Frame& frame)
{
  const FileBytes bytes = readRegularFile(path, kMaxPcdFileBytes, true);
  std::string why;
  const cv::Mat colour = codec::decode(
      reinterpret_cast<const unsigned char*>(bytes.data.get()), bytes.size, why);
  if (colour.empty())
    throw InputError(path + ": not a readable image (" + why + ")");
  if (colour.depth() != CV_8U ||
      (colour.channels() != 1 && colour.channels() != 3 && colour.channels() != 4))
    throw InputError(path + ": not an 8-bit grey, colour or colour+alpha image (got " +
                     std::to_string(colour.channels()) + " channel(s) of " +
                     std::to_string(8 * colour.elemSize1()) +
                     " bits); a depth image given as colour?");
  if (colour.cols != frame.xyz.width || colour.rows != frame.xyz.height)
    throw InputError(path + ": colour image is " + std::to_string(colour.cols) + " x " +
                     std::to_string(colour.rows) + " but the frame " + frame.path +
                     " is " + std::to_string(frame.xyz.width) + " x " +
                     std::to_string(frame.xyz.height) +
                     " (the colour must be registered to the depth, pixel for pixel)");
  frame.rgb.assign(frame.xyz.size(), 0);
  for (int v = 0; v < colour.rows; ++v)
    for (int u = 0; u < colour.cols; ++u) {
      const unsigned char* p = colour.ptr<unsigned char>(v) + u * colour.channels();
      // Decoded as BGR(A) (image_codec.h); grey repeats its one channel.
      const std::uint32_t b = p[0], g = colour.channels() == 1 ? p[0] : p[1],
                          r = colour.channels() == 1 ? p[0] : p[2];
      frame.rgb[static_cast<std::size_t>(v) * colour.cols + u] =
          (r << 16) | (g << 8) | b;
    }
  frame.has_rgb = true;
}

std::string
colourBeside(const std::string& depth_path)
{
  const fs::path p(depth_path);
  const std::string name = p.filename().string();
  const std::size_t at = lowerCase(name).rfind("depth");
  if (at == std::string::npos)
    return {};
  std::error_code ec;
  for (const char* word : {"color", "colour", "rgb"})
    for (const char* ext : {".png", ".jpg", ".jpeg", ".tif", ".tiff"}) {
      std::string other = name.substr(0, at) + word + name.substr(at + 5);
      other = fs::path(other).replace_extension(ext).string();
      const fs::path q = p.parent_path() / other;
      if (fs::is_regular_file(q, ec))
        return q.string();
    }
  return {};
}

namespace {

char
pcdType(std::uint8_t datatype, int& size)
{
  using T = pcl::PCLPointField;
  switch (datatype) {
  case T::INT8: size = 1; return 'I';
  case T::UINT8: size = 1; return 'U';
  case T::INT16: size = 2; return 'I';
  case T::UINT16: size = 2; return 'U';
  case T::INT32: size = 4; return 'I';
  case T::UINT32: size = 4; return 'U';
  case T::INT64: size = 8; return 'I';
  case T::UINT64: size = 8; return 'U';
  case T::FLOAT64: size = 8; return 'F';
  default: size = 4; return 'F';
  }
}

// A packed cloud as binary PCD v0.7, in memory.
std::string
binaryPcd(const pcl::PCLPointCloud2& c)
{
  std::ostringstream h;
  h << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS";
  for (const auto& f : c.fields)
    h << " " << f.name;
  std::ostringstream size, type, count;
  for (const auto& f : c.fields) {
    int bytes = 4;
    const char t = pcdType(f.datatype, bytes);
    size << " " << bytes;
    type << " " << t;
    count << " " << f.count;
  }
  h << "\nSIZE" << size.str() << "\nTYPE" << type.str() << "\nCOUNT" << count.str()
    << "\nWIDTH " << c.width << "\nHEIGHT " << c.height
    << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS "
    << static_cast<std::size_t>(c.width) * c.height << "\nDATA binary\n";
  std::string out = h.str();
  out.append(reinterpret_cast<const char*>(c.data.data()), c.data.size());
  return out;
}

} // namespace

void
saveWithEdgeLabels(const Frame& frame, const std::vector<std::uint32_t>& edge_labels,
                   const std::string& path, OutputSet& set)
{
  if (!frame.blob || edge_labels.size() != frame.xyz.size())
    throw InputError(path + ": internal error: edge labels do not match the frame");
  const pcl::PCLPointCloud2& in = *frame.blob;
  if (fieldIndex(in, "edge_label") >= 0)
    throw InputError(frame.path + ": already has an 'edge_label' field");
  // The input's fields, in order, then edge_label (uint32) appended to every point.
  pcl::PCLPointCloud2 out;
  out.header = in.header;
  out.width = in.width;
  out.height = in.height;
  out.is_bigendian = in.is_bigendian;
  out.is_dense = in.is_dense;
  out.fields = in.fields;
  pcl::PCLPointField f;
  f.name = "edge_label";
  f.offset = in.point_step;
  f.datatype = pcl::PCLPointField::UINT32;
  f.count = 1;
  out.fields.push_back(f);
  out.point_step = in.point_step + 4;
  out.row_step = out.point_step * out.width;
  out.data.resize(static_cast<std::size_t>(out.row_step) * out.height);
  for (std::size_t i = 0; i < edge_labels.size(); ++i) {
    const std::size_t row = i / in.width, col = i % in.width;
    std::uint8_t* dst = &out.data[i * out.point_step];
    std::memcpy(dst, &in.data[row * in.row_step + col * in.point_step], in.point_step);
    std::memcpy(dst + in.point_step, &edge_labels[i], 4);
  }
  set.writeText(path, binaryPcd(out));
}

void
saveOrganized(const filters::OrganizedXYZ& xyz,
              const std::vector<std::uint32_t>* labels, const std::string& path,
              OutputSet& set)
{
  // Written field by field so that no padding fields ("_") reach the file.
  pcl::PCLPointCloud2 out;
  out.width = static_cast<std::uint32_t>(xyz.width);
  out.height = static_cast<std::uint32_t>(xyz.height);
  out.is_dense = false;
  const char* names[4] = {"x", "y", "z", "label"};
  const int nf = labels ? 4 : 3;
  for (int k = 0; k < nf; ++k) {
    pcl::PCLPointField f;
    f.name = names[k];
    f.offset = static_cast<std::uint32_t>(4 * k);
    f.datatype = k < 3 ? pcl::PCLPointField::FLOAT32 : pcl::PCLPointField::UINT32;
    f.count = 1;
    out.fields.push_back(f);
  }
  out.point_step = static_cast<std::uint32_t>(4 * nf);
  out.row_step = out.point_step * out.width;
  out.data.resize(static_cast<std::size_t>(out.row_step) * out.height);
  for (std::size_t i = 0; i < xyz.size(); ++i) {
    std::uint8_t* dst = &out.data[i * out.point_step];
    std::memcpy(dst, &xyz.x[i], 4);
    std::memcpy(dst + 4, &xyz.y[i], 4);
    std::memcpy(dst + 8, &xyz.z[i], 4);
    if (labels)
      std::memcpy(dst + 12, &(*labels)[i], 4);
  }
  set.writeText(path, binaryPcd(out));
}

void
saveWithEdgeLabels(const Frame& frame, const std::vector<std::uint32_t>& edge_labels,
                   const std::string& path)
{
  OutputSet set;
  saveWithEdgeLabels(frame, edge_labels, path, set);
  set.commit();
}

void
saveOrganized(const filters::OrganizedXYZ& xyz,
              const std::vector<std::uint32_t>* labels, const std::string& path)
{
  OutputSet set;
  saveOrganized(xyz, labels, path, set);
  set.commit();
}

} // namespace io
} // namespace edgegrasp
