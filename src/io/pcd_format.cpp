#include <edgegrasp/io/config_error.h>
#include <edgegrasp/io/pcd_format.h>

#include <pcl/PCLPointCloud2.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <set>
#include <string_view>
#include <type_traits>

namespace edgegrasp {
namespace io {

namespace {

// The v0.7 keywords, in the order the format prescribes.
constexpr std::array<std::string_view, 10> kKeywords = {
    "VERSION", "FIELDS", "SIZE",      "TYPE",   "COUNT",
    "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
enum Key {
  kVersion,
  kFields,
  kSize,
  kType,
  kCount,
  kWidth,
  kHeight,
  kViewpoint,
  kPoints,
  kData
};

std::string
quoted(std::string_view s)
{
  std::string out = "'";
  for (const char c : s.substr(0, 40))
    out += (c >= 32 && c < 127) ? c : '?';
  if (s.size() > 40)
    out += "...";
  return out + "'";
}

std::vector<std::string_view>
tokens(std::string_view line)
{
  std::vector<std::string_view> t;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t'))
      ++i;
    const std::size_t b = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t')
      ++i;
    if (i > b)
      t.push_back(line.substr(b, i - b));
  }
  return t;
}

// A positive decimal integer, digits only, at most `max`; false otherwise.
bool
positive(std::string_view s, std::uint64_t max, std::uint64_t& v)
{
  if (s.empty() || s.size() > 19)
    return false;
  v = 0;
  for (const char c : s) {
    if (c < '0' || c > '9')
      return false;
    v = v * 10 + static_cast<std::uint64_t>(c - '0');
  }
  return v >= 1 && v <= max;
}

// A whole token as a double (strtod grammar, nan and inf included).
bool
number(std::string_view s, double& v)
{
  char buf[64];
  if (s.empty() || s.size() >= sizeof buf)
    return false;
  std::memcpy(buf, s.data(), s.size());
  buf[s.size()] = '\0';
  char* end = nullptr;
  errno = 0;
  v = std::strtod(buf, &end);
  return end == buf + s.size();
}

std::uint8_t
pclType(const PcdField& f)
{
  using T = pcl::PCLPointField;
  switch (f.type) {
  case 'F': return f.size == 4 ? T::FLOAT32 : T::FLOAT64;
  case 'I':
    return f.size == 1   ? T::INT8
           : f.size == 2 ? T::INT16
           : f.size == 4 ? T::INT32
                         : T::INT64;
  default:
    return f.size == 1   ? T::UINT8
           : f.size == 2 ? T::UINT16
           : f.size == 4 ? T::UINT32
                         : T::UINT64;
  }
}

// One ascii value into its binary slot; false when the token is not a value of the
// field's type and size.
bool
asciiValue(std::string_view tok, const PcdField& f, unsigned char* dst)
{
  if (f.type == 'F') {
    double d = 0;
    if (!number(tok, d))
      return false;
    if (f.size == 4) {
      const float v = static_cast<float>(d);
      std::memcpy(dst, &v, 4);
    }
    else
      std::memcpy(dst, &d, 8);
    return true;
  }
  bool neg = false;
  std::string_view digits = tok;
  if (!digits.empty() && (digits[0] == '-' || digits[0] == '+')) {
    if (f.type == 'U' && digits[0] == '-')
      return false;
    neg = digits[0] == '-';
    digits.remove_prefix(1);
  }
  if (digits.empty() || digits.size() > 20)
    return false;
  unsigned __int128 mag = 0;
  for (const char c : digits) {
    if (c < '0' || c > '9')
      return false;
    mag = mag * 10 + static_cast<unsigned>(c - '0');
  }
  const int bits = static_cast<int>(8 * f.size);
  if (f.type == 'U') {
    const unsigned __int128 max = (static_cast<unsigned __int128>(1) << bits) - 1;
    if (mag > max)
      return false;
    const std::uint64_t v = static_cast<std::uint64_t>(mag);
    std::memcpy(dst, &v, f.size); // little-endian: the low bytes
    return true;
  }
  const unsigned __int128 lim = static_cast<unsigned __int128>(1) << (bits - 1);
  if (neg ? mag > lim : mag >= lim)
    return false;
  const std::int64_t v =
      neg ? -static_cast<std::int64_t>(mag - 1) - 1 : static_cast<std::int64_t>(mag);
  std::memcpy(dst, &v, f.size);
  return true;
}

void
decodeAscii(const std::string& name, const PcdHeader& h, const char* bytes,
            std::size_t n, std::vector<unsigned char>& data, std::size_t first_line)
{
  std::size_t values = 0;
  for (const PcdField& f : h.fields)
    values += f.count;
  const std::size_t npts = h.points();
  std::size_t pos = h.body_offset, line_no = first_line, point = 0;
  while (pos < n) {
    const char* nl = static_cast<const char*>(std::memchr(bytes + pos, '\n', n - pos));
    const std::size_t end = nl ? static_cast<std::size_t>(nl - bytes) : n;
    std::string_view line(bytes + pos, end - pos);
    ++line_no;
    pos = end + 1;
    if (!line.empty() && line.back() == '\r')
      line.remove_suffix(1);
    const auto t = tokens(line);
    if (t.empty())
      continue;
    const std::string where = name + ": ascii point " + std::to_string(point + 1) +
                              " (line " + std::to_string(line_no) + ")";
    if (point >= npts)
      throw InputError(name + ": line " + std::to_string(line_no) +
                       ": data after the last of the " + std::to_string(npts) +
                       " points the header announces");
    if (!nl)
      throw InputError(where +
                       ": the file ends inside this point (no line end): cut short?");
    if (t.size() != values)
      throw InputError(where + ": " + std::to_string(t.size()) + " values, " +
                       std::to_string(values) +
                       " expected (one per FIELDS entry and COUNT)");
    unsigned char* dst = &data[point * h.point_bytes];
    std::size_t k = 0;
    for (const PcdField& f : h.fields)
      for (std::uint32_t c = 0; c < f.count; ++c, ++k)
        if (!asciiValue(t[k], f, dst + f.offset + c * f.size))
          throw InputError(
              where + ", field '" + f.name + "': " + quoted(t[k]) + " is not a " +
              (f.type == 'F'   ? "number"
               : f.type == 'I' ? std::to_string(8 * f.size) + "-bit integer"
                               : std::to_string(8 * f.size) + "-bit unsigned integer"));
    ++point;
  }
  if (point < npts)
    throw InputError(name + ": truncated ascii PCD: " + std::to_string(point) +
                     " points, the header announces " + std::to_string(npts));
}

} // namespace

namespace {

// Copies of LZF runs, each writing exactly the bytes the run defines when the output
// has room for the chunk that overruns it (kChunk − 1 bytes past the run at most).
// Bytes written past a run are rewritten by the runs that follow, in order, before
// anything reads them: every run reads only output before its own start or bytes of
// its own that it has already written.
constexpr std::size_t kChunk = 8;

// A back reference's `len` bytes from `back` bytes behind d (d[i] = d[i − back] for
// i < len, so a reference shorter than its distance repeats the last `back` bytes).
inline void
copyBack(unsigned char* d, std::size_t back, std::size_t len, bool room)
{
  const unsigned char* from =
      d - back; // the run's source, at or after the output's start
  if (!room) {
    for (std::size_t k = 0; k < len; ++k)
      d[k] = from[k]; // the definition, byte by byte
    return;
  }
  // A period of at least kChunk bytes that the run repeats: `back` itself, or its
  // first multiple of kChunk or more when the run repeats a short pattern.
  std::size_t period = back, k = 0;
  if (back < kChunk) {
    period = back * ((kChunk + back - 1) / back);
    for (; k < std::min(len, period); ++k)
      d[k] = from[k];
  }
  for (; k < len; k += kChunk)
    std::memcpy(d + k, d + k - period, kChunk); // source wholly before d + k
}

// Field bytes of n points, fb each, packed in `from`, to every `step` bytes of `to`.
// The common sizes take fixed-size copies (plain loads and stores, not a memcpy call
// per point).
void
interleaveField(const unsigned char* from, std::size_t fb, std::size_t n,
                unsigned char* to, std::size_t step)
{
  const auto each = [&](auto size) {
    for (std::size_t i = 0; i < n; ++i)
      std::memcpy(to + i * step, from + i * size, size);
  };
  switch (fb) {
  case 1: each(std::integral_constant<std::size_t, 1>{}); break;
  case 2: each(std::integral_constant<std::size_t, 2>{}); break;
  case 4: each(std::integral_constant<std::size_t, 4>{}); break;
  case 8: each(std::integral_constant<std::size_t, 8>{}); break;
  case 12: each(std::integral_constant<std::size_t, 12>{}); break;
  case 16: each(std::integral_constant<std::size_t, 16>{}); break;
  default:
    for (std::size_t i = 0; i < n; ++i)
      std::memcpy(to + i * step, from + i * fb, fb);
  }
}

} // namespace

// LZF as liblzf writes it: a control byte below 32 starts a literal run of that many
// bytes plus one; above, its top 3 bits are the length − 2 (7: one more length byte
// follows) and its low 5 bits with the next byte the distance − 1. Literal runs are
// at most 32 bytes and references at most 264, so the chunked copies (up to 32 and 271
// bytes) run wherever the output has that much room left, and the last runs fall back
// to exact copies.
bool
lzfDecompress(const unsigned char* in, std::size_t in_n, unsigned char* out,
              std::size_t out_n)
{
  std::size_t ip = 0, op = 0;
  while (ip < in_n) {
    const unsigned ctrl = in[ip++];
    if (ctrl < 32) { // a literal run of ctrl + 1 bytes
      const std::size_t len = ctrl + 1;
      if (len > in_n - ip || len > out_n - op)
        return false;
      if (in_n - ip >= 32 && out_n - op >= 32)
        std::memcpy(out + op, in + ip, 32); // one fixed-size copy for every length
      else
        std::memcpy(out + op, in + ip, len);
      ip += len;
      op += len;
    }
    else { // a back reference
      std::size_t len = ctrl >> 5;
      if (ip >= in_n)
        return false;
      if (len == 7) {
        len += in[ip++];
        if (ip >= in_n)
          return false;
      }
      const std::size_t back = ((ctrl & 0x1fu) << 8) + in[ip++] + 1;
      len += 2;
      if (back > op || len > out_n - op)
        return false;
      copyBack(out + op, back, len, out_n - op >= len + kChunk);
      op += len;
    }
  }
  return op == out_n;
}

PcdHeader
parsePcdHeader(const std::string& name, const char* bytes, std::size_t n,
               std::size_t file_size)
{
  PcdHeader h;
  std::array<bool, kKeywords.size()> seen{};
  int last = -1;
  std::size_t pos = 0, line_no = 0;
  std::vector<std::string_view> sizes, types, counts;
  bool have_data = false;
  const std::size_t limit = std::min(n, kMaxPcdHeaderBytes);
  while (pos < limit && !have_data) {
    const char* nl =
        static_cast<const char*>(std::memchr(bytes + pos, '\n', limit - pos));
    if (!nl)
      break;
    std::string_view line(bytes + pos, static_cast<std::size_t>(nl - bytes) - pos);
    pos = static_cast<std::size_t>(nl - bytes) + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r')
      line.remove_suffix(1);
    const auto t = tokens(line);
    if (t.empty() || t[0][0] == '#')
      continue;
    const std::string at = name + ": PCD header line " + std::to_string(line_no) + ": ";
    int key = -1;
    for (std::size_t k = 0; k < kKeywords.size(); ++k)
      if (t[0] == kKeywords[k])
        key = static_cast<int>(k);
    if (key < 0) {
      if (last < 0)
        throw InputError(name + ": not a PCD file (it starts with " + quoted(line) +
                         ")");
      throw InputError(at + "unknown keyword " + quoted(t[0]) +
                       " (PCD v0.7 has VERSION FIELDS SIZE TYPE COUNT WIDTH HEIGHT "
                       "VIEWPOINT POINTS DATA, in that order)");
    }
    const std::string kw(kKeywords[key]);
    if (seen[key])
      throw InputError(at + kw + " appears a second time");
    if (key < last)
      throw InputError(at + kw + " comes after " + std::string(kKeywords[last]) +
                       " (PCD v0.7 order: VERSION FIELDS SIZE TYPE COUNT WIDTH HEIGHT "
                       "VIEWPOINT POINTS DATA)");
    seen[key] = true;
    last = key;
    const std::vector<std::string_view> v(t.begin() + 1, t.end());
    const auto one = [&]() {
      if (v.size() != 1)
        throw InputError(at + kw + " takes one value, got " + std::to_string(v.size()));
    };
    const auto perField = [&]() {
      if (!seen[kFields])
        throw InputError(at + kw + " before FIELDS");
      if (v.size() != h.fields.size())
        throw InputError(at + kw + " has " + std::to_string(v.size()) +
                         " values, FIELDS names " + std::to_string(h.fields.size()));
    };
    std::uint64_t u = 0;
    switch (key) {
    case kVersion:
      one();
      if (v[0] != "0.7" && v[0] != ".7" && v[0] != "0.6" && v[0] != ".6")
        throw InputError(at + "VERSION " + quoted(v[0]) +
                         " is not supported (0.7 or 0.6 expected)");
      break;
    case kFields: {
      if (v.empty() || v.size() > 1024)
        throw InputError(at + "FIELDS needs 1 to 1024 names, got " +
                         std::to_string(v.size()));
      std::set<std::string_view> names;
      for (const std::string_view f : v) {
        for (const char c : f)
          if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
            throw InputError(at + "field name " + quoted(f) +
                             " has characters other than letters, digits and _");
        if (f != "_" && !names.insert(f).second)
          throw InputError(at + "field " + quoted(f) + " is listed twice");
        PcdField pf;
        pf.name = std::string(f);
        h.fields.push_back(pf);
      }
      break;
    }
    case kSize:
      perField();
      for (std::size_t k = 0; k < v.size(); ++k) {
        if (!positive(v[k], 8, u) || (u != 1 && u != 2 && u != 4 && u != 8))
          throw InputError(at + "SIZE of field '" + h.fields[k].name + "' is " +
                           quoted(v[k]) + "; 1, 2, 4 or 8 expected");
        h.fields[k].size = static_cast<std::uint32_t>(u);
      }
      break;
    case kType:
      perField();
      if (!seen[kSize])
        throw InputError(at + "TYPE before SIZE");
      for (std::size_t k = 0; k < v.size(); ++k) {
        PcdField& f = h.fields[k];
        if (v[k] != "F" && v[k] != "I" && v[k] != "U")
          throw InputError(at + "TYPE of field '" + f.name + "' is " + quoted(v[k]) +
                           "; F, I or U expected");
        f.type = v[k][0];
        if (f.type == 'F' && f.size != 4 && f.size != 8)
          throw InputError(at + "field '" + f.name + "' is TYPE F with SIZE " +
                           std::to_string(f.size) + "; floats have SIZE 4 or 8");
      }
      break;
    case kCount:
      perField();
      for (std::size_t k = 0; k < v.size(); ++k) {
        if (!positive(v[k], 1u << 20, u))
          throw InputError(at + "COUNT of field '" + h.fields[k].name + "' is " +
                           quoted(v[k]) + "; a positive integer expected");
        h.fields[k].count = static_cast<std::uint32_t>(u);
      }
      break;
    case kWidth:
    case kHeight:
      one();
      if (!positive(v[0], std::numeric_limits<std::int32_t>::max(), u))
        throw InputError(at + kw + " is " + quoted(v[0]) +
                         "; a positive integer expected");
      (key == kWidth ? h.width : h.height) = static_cast<std::uint32_t>(u);
      break;
    case kViewpoint: {
      if (v.size() != 7)
        throw InputError(at + "VIEWPOINT takes 7 numbers (tx ty tz qw qx qy qz), got " +
                         std::to_string(v.size()));
      double d = 0;
      for (const std::string_view s : v)
        if (!number(s, d) || !std::isfinite(d))
          throw InputError(at + "VIEWPOINT value " + quoted(s) + " is not a number");
      break;
    }
    case kPoints:
      one();
      if (!seen[kWidth] || !seen[kHeight])
        throw InputError(at + "POINTS before WIDTH and HEIGHT");
      if (!positive(v[0], std::numeric_limits<std::uint64_t>::max() / 2, u) ||
          u != static_cast<std::uint64_t>(h.width) * h.height)
        throw InputError(
            at + "POINTS is " + quoted(v[0]) + ", WIDTH x HEIGHT is " +
            std::to_string(static_cast<std::uint64_t>(h.width) * h.height));
      break;
    case kData:
      one();
      if (v[0] == "ascii")
        h.data = PcdHeader::Data::Ascii;
      else if (v[0] == "binary")
        h.data = PcdHeader::Data::Binary;
      else if (v[0] == "binary_compressed")
        h.data = PcdHeader::Data::BinaryCompressed;
      else
        throw InputError(at + "DATA must be ascii, binary or binary_compressed, got " +
                         quoted(v[0]));
      have_data = true;
      break;
    }
  }
  if (!have_data) {
    if (!seen[kVersion] && !seen[kFields])
      throw InputError(name + ": not a PCD file (no DATA line in the header)");
    throw InputError(name + ": PCD header has no DATA line" +
                     (pos >= kMaxPcdHeaderBytes ? " in its first 1 MiB" : ""));
  }
  for (const int k : {kFields, kSize, kType, kWidth, kHeight})
    if (!seen[k])
      throw InputError(name + ": PCD header has no " + std::string(kKeywords[k]) +
                       " line");
  h.body_offset = pos;

  std::uint32_t offset = 0;
  for (PcdField& f : h.fields) {
    f.offset = offset;
    const std::uint64_t bytes_f = static_cast<std::uint64_t>(f.size) * f.count;
    if (offset + bytes_f > (1u << 24))
      throw InputError(name + ": PCD header describes points of over 16 MiB each");
    offset += static_cast<std::uint32_t>(bytes_f);
  }
  h.point_bytes = offset;
  if (static_cast<std::uint64_t>(h.point_bytes) * h.width >
      std::numeric_limits<std::uint32_t>::max())
    throw InputError(name + ": PCD header describes rows of over 4 GiB (WIDTH " +
                     std::to_string(h.width) + " x " + std::to_string(h.point_bytes) +
                     " bytes a point)");
  if (h.height < 2)
    throw InputError(name + ": cloud is not organized (HEIGHT " +
                     std::to_string(h.height) + ", WIDTH " + std::to_string(h.width) +
                     "); edgegrasp needs an organized depth frame");
  if (h.points() > kMaxPcdPoints)
    throw InputError(name + ": " + std::to_string(h.width) + " x " +
                     std::to_string(h.height) + " points is more than the " +
                     std::to_string(kMaxPcdPoints) + " edgegrasp reads");
  const std::size_t body = h.points() * h.point_bytes;
  if (body > kMaxPcdBodyBytes)
    throw InputError(name + ": " + std::to_string(h.points()) + " points of " +
                     std::to_string(h.point_bytes) + " bytes are more than the " +
                     std::to_string(kMaxPcdBodyBytes >> 20) + " MiB edgegrasp reads");
  const std::size_t left = file_size - std::min(file_size, h.body_offset);
  switch (h.data) {
  case PcdHeader::Data::Binary:
    if (left < body)
      throw InputError(name + ": truncated PCD: " + std::to_string(left) +
                       " bytes of binary data, " + std::to_string(body) + " expected");
    break;
  case PcdHeader::Data::BinaryCompressed:
    if (left < 8)
      throw InputError(name + ": truncated binary_compressed PCD (no size words)");
    break;
  case PcdHeader::Data::Ascii: {
    // Each value takes at least one character and one separator.
    std::size_t values = 0;
    for (const PcdField& f : h.fields)
      values += f.count;
    if (left < h.points() * (2 * values) - 1)
      throw InputError(name + ": truncated ascii PCD: " + std::to_string(left) +
                       " bytes cannot hold " + std::to_string(h.points()) +
                       " points of " + std::to_string(values) + " values");
    break;
  }
  }
  return h;
}

void
decodePcd(const std::string& name, const char* bytes, std::size_t n,
          pcl::PCLPointCloud2& out)
{
  const PcdHeader h = parsePcdHeader(name, bytes, n, n);
  std::size_t header_lines = 0;
  for (std::size_t i = 0; i < h.body_offset; ++i)
    header_lines += bytes[i] == '\n';
  const std::size_t body = h.points() * h.point_bytes;
  std::vector<unsigned char> data;
  switch (h.data) {
  case PcdHeader::Data::Binary:
    data.resize(body);
    if (body)
      std::memcpy(data.data(), bytes + h.body_offset, body);
    break;
  case PcdHeader::Data::BinaryCompressed: {
    std::uint32_t sizes[2];
    std::memcpy(sizes, bytes + h.body_offset, 8);
    const std::size_t left = n - h.body_offset - 8;
    if (sizes[0] > left)
      throw InputError(
          name + ": truncated binary_compressed PCD: " + std::to_string(sizes[0]) +
          " compressed bytes announced, " + std::to_string(left) + " present");
    if (sizes[1] != body)
      throw InputError(name + ": corrupt binary_compressed PCD: it unpacks to " +
                       std::to_string(sizes[1]) + " bytes, the header needs " +
                       std::to_string(body));
    // LZF turns 3 bytes into at most 264: a larger claim is not an LZF stream, and is
    // refused before anything that size is allocated.
    if (body / 88 > sizes[0] + 1)
      throw InputError(name +
                       ": corrupt binary_compressed PCD: " + std::to_string(sizes[0]) +
                       " compressed bytes cannot unpack to " + std::to_string(body));
    std::unique_ptr<unsigned char[]> soa(new unsigned char[body]); // all overwritten
    data.resize(body);
    if (!lzfDecompress(reinterpret_cast<const unsigned char*>(bytes) + h.body_offset +
                           8,
                       sizes[0], soa.get(), body))
      throw InputError(name +
                       ": corrupt binary_compressed PCD data (LZF stream does not "
                       "unpack to " +
                       std::to_string(body) + " bytes)");
    // The stream holds each field for all points in turn; interleave them.
    std::size_t src = 0;
    const std::size_t npts = h.points();
    for (const PcdField& f : h.fields) {
      const std::size_t fb = static_cast<std::size_t>(f.size) * f.count;
      interleaveField(soa.get() + src, fb, npts, data.data() + f.offset, h.point_bytes);
      src += fb * npts;
    }
    break;
  }
  case PcdHeader::Data::Ascii:
    data.resize(body);
    decodeAscii(name, h, bytes, n, data, header_lines);
    break;
  }
  pcl::PCLPointCloud2 c;
  c.width = h.width;
  c.height = h.height;
  c.point_step = static_cast<std::uint32_t>(h.point_bytes);
  c.row_step = static_cast<std::uint32_t>(h.point_bytes * h.width);
  c.is_bigendian = false;
  c.is_dense = false;
  for (const PcdField& f : h.fields) {
    pcl::PCLPointField pf;
    pf.name = f.name;
    pf.offset = f.offset;
    pf.datatype = pclType(f);
    pf.count = f.count;
    c.fields.push_back(pf);
  }
  c.data = std::move(data);
  out = std::move(c);
}

} // namespace io
} // namespace edgegrasp
