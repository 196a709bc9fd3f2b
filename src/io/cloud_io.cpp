#include <edgegrasp/filters/edge_params.h>
#include <edgegrasp/io/cloud_io.h>
#include <edgegrasp/io/config_error.h>

#include <pcl/PCLPointCloud2.h>
#include <pcl/common/io.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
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

std::string
tempPathFor(const std::string& path)
{
  const fs::path p(path);
  const std::string name = "." + p.stem().string() + ".tmp" +
                           std::to_string(::getpid()) + p.extension().string();
  return (p.parent_path() / name).string();
}

void
commitTemp(const std::string& tmp, const std::string& path)
{
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(path + ": cannot write file (" + ec.message() + ")");
  }
}

void
writeFileAtomic(const std::string& path, const std::string& content)
{
  const std::string tmp = tempPathFor(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      throw InputError(path + ": cannot write file (folder missing or not writable)");
    out << content;
    out.flush();
    if (!out) {
      out.close();
      std::remove(tmp.c_str());
      throw InputError(path + ": write failed (disk full?)");
    }
  }
  commitTemp(tmp, path);
}

// PCL's PCDReader trusts the header: on a garbage or truncated file it can read past
// the buffer and crash. Check the header and the body size here first, and say what is
// wrong.
void
checkPcdFile(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(path + ": cannot open file");
  std::map<std::string, std::vector<std::string>> h;
  std::string line;
  std::streamoff body = -1;
  int lines = 0;
  while (std::getline(in, line) && ++lines < 64) {
    if (!line.empty() && line.back() == '\r')
      line.pop_back();
    if (line.empty() || line[0] == '#')
      continue;
    std::istringstream ls(line);
    std::string key, v;
    ls >> key;
    std::vector<std::string> values;
    while (ls >> v)
      values.push_back(v);
    h[key] = values;
    if (key == "DATA") {
      body = in.tellg();
      break;
    }
  }
  if (body < 0)
    throw InputError(path + ": not a PCD file (no DATA line in the header)");
  for (const char* k : {"FIELDS", "SIZE", "TYPE", "WIDTH", "HEIGHT", "DATA"})
    if (h[k].empty())
      throw InputError(path + ": PCD header field " + k + " missing");
  const std::size_t nf = h["FIELDS"].size();
  if (h["SIZE"].size() != nf || h["TYPE"].size() != nf ||
      (!h["COUNT"].empty() && h["COUNT"].size() != nf))
    throw InputError(path +
                     ": PCD header FIELDS, SIZE, TYPE and COUNT disagree in length");
  std::size_t width = 0, height = 0, point_bytes = 0;
  try {
    width = std::stoul(h["WIDTH"][0]);
    height = std::stoul(h["HEIGHT"][0]);
    for (std::size_t k = 0; k < nf; ++k)
      point_bytes += std::stoul(h["SIZE"][k]) *
                     (h["COUNT"].empty() ? 1 : std::stoul(h["COUNT"][k]));
  } catch (...) {
    throw InputError(path +
                     ": PCD header WIDTH, HEIGHT, SIZE or COUNT is not a number");
  }
  if (height < 2)
    throw InputError(path + ": cloud is not organized (HEIGHT " +
                     std::to_string(height) + ", WIDTH " + std::to_string(width) +
                     "); edgegrasp needs an organized depth frame");
  if (!h["POINTS"].empty() && h["POINTS"][0] != std::to_string(width * height))
    throw InputError(path + ": PCD header POINTS is not WIDTH x HEIGHT");
  const std::string data = h["DATA"][0];
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  const std::streamoff left = size - body;
  if (data == "binary") {
    if (static_cast<std::size_t>(left) < width * height * point_bytes)
      throw InputError(path + ": truncated PCD: " + std::to_string(left) +
                       " bytes of binary data, " +
                       std::to_string(width * height * point_bytes) + " expected");
  }
  else if (data == "binary_compressed") {
    std::uint32_t sizes[2] = {0, 0};
    in.seekg(body);
    if (left < 8 || !in.read(reinterpret_cast<char*>(sizes), 8) ||
        static_cast<std::streamoff>(sizes[0]) > left - 8 ||
        sizes[1] != width * height * point_bytes)
      throw InputError(path + ": truncated or corrupt binary_compressed PCD data");
  }
  else if (data != "ascii")
    throw InputError(path +
                     ": PCD DATA must be ascii, binary or binary_compressed, got '" +
                     data + "'");
}

Frame
loadFrame(const std::string& path)
{
  Frame f;
  f.path = path;
  std::error_code ec;
  if (!fs::exists(path, ec))
    throw InputError(path + ": no such file");
  if (!fs::is_regular_file(path, ec))
    throw InputError(path + ": not a regular file");
  checkPcdFile(path);
  f.blob = std::make_shared<pcl::PCLPointCloud2>();
  pcl::PCDReader reader;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  // PCL prints its own diagnostics for corrupt files; the thrown message is the one
  // that counts for the caller.
  const pcl::console::VERBOSITY_LEVEL old = pcl::console::getVerbosityLevel();
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  int rc = -1;
  try {
    rc = reader.read(path, *f.blob, origin, orientation, version);
  } catch (const std::exception& e) {
    pcl::console::setVerbosityLevel(old);
    throw InputError(path + ": not a readable PCD file (" + e.what() + ")");
  }
  pcl::console::setVerbosityLevel(old);
  if (rc < 0)
    throw InputError(path +
                     ": not a readable PCD file (corrupt, truncated or wrong format)");
  const pcl::PCLPointCloud2& c = *f.blob;
  for (const char* axis : {"x", "y", "z"}) {
    const int k = fieldIndex(c, axis);
    if (k < 0 || c.fields[k].datatype != pcl::PCLPointField::FLOAT32)
      throw InputError(path + ": field '" + axis + "' missing or not float32");
  }
  if (static_cast<std::size_t>(c.row_step) * c.height > c.data.size() ||
      static_cast<std::size_t>(c.point_step) * c.width > c.row_step)
    throw InputError(path +
                     ": point data shorter than WIDTH x HEIGHT (truncated file)");
  pcl::PointCloud<pcl::PointXYZ> xyz;
  pcl::fromPCLPointCloud2(c, xyz);
  filters::toOrganizedXYZ(xyz, f.xyz);
  const std::string inf = filters::findInfinite(f.xyz);
  if (!inf.empty())
    throw InputError(path + ": " + inf);
  const std::size_t n = f.xyz.size();
  const int lk = fieldIndex(c, "label");
  if (lk >= 0 && c.fields[lk].datatype == pcl::PCLPointField::UINT32) {
    f.has_labels = true;
    f.labels.resize(n);
    const std::size_t off = c.fields[lk].offset;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t row = i / c.width, col = i % c.width;
      std::memcpy(&f.labels[i], &c.data[row * c.row_step + col * c.point_step + off],
                  4);
    }
  }
  int ck = fieldIndex(c, "rgba");
  if (ck < 0)
    ck = fieldIndex(c, "rgb");
  if (ck >= 0 && c.fields[ck].count == 1 &&
      (c.fields[ck].datatype == pcl::PCLPointField::UINT32 ||
       c.fields[ck].datatype == pcl::PCLPointField::FLOAT32)) {
    f.has_rgb = true;
    f.rgb.resize(n);
    const std::size_t off = c.fields[ck].offset;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t row = i / c.width, col = i % c.width;
      std::uint32_t v;
      std::memcpy(&v, &c.data[row * c.row_step + col * c.point_step + off], 4);
      f.rgb[i] = v & 0x00FFFFFFu;
    }
  }
  return f;
}

namespace {
void
savePcdAtomic(const pcl::PCLPointCloud2& cloud, const std::string& path)
{
  const std::string tmp = tempPathFor(path);
  pcl::PCDWriter writer;
  int rc = -1;
  try {
    rc = writer.writeBinary(tmp, cloud);
  } catch (const std::exception& e) {
    rc = -1;
  }
  if (rc < 0) {
    std::remove(tmp.c_str());
    throw InputError(path + ": cannot write PCD file (folder missing or not writable)");
  }
  commitTemp(tmp, path);
}
} // namespace

void
saveWithEdgeLabels(const Frame& frame, const std::vector<std::uint32_t>& edge_labels,
                   const std::string& path)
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
  savePcdAtomic(out, path);
}

void
saveOrganized(const filters::OrganizedXYZ& xyz,
              const std::vector<std::uint32_t>* labels, const std::string& path)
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
  savePcdAtomic(out, path);
}

} // namespace io
} // namespace edgegrasp
