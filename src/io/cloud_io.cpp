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
  if (c.height < 2)
    throw InputError(path + ": cloud is not organized (HEIGHT " +
                     std::to_string(c.height) + ", WIDTH " + std::to_string(c.width) +
                     "); edgegrasp needs an organized depth frame");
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
  pcl::PointCloud<pcl::Label> lab(frame.xyz.width, frame.xyz.height);
  for (std::size_t i = 0; i < edge_labels.size(); ++i)
    lab[i].label = edge_labels[i];
  pcl::PCLPointCloud2 lab2, out;
  pcl::toPCLPointCloud2(lab, lab2);
  lab2.fields[0].name = "edge_label";
  pcl::PCLPointCloud2 in = *frame.blob;
  if (fieldIndex(in, "edge_label") >= 0)
    throw InputError(frame.path + ": already has an 'edge_label' field");
  if (!pcl::concatenateFields(in, lab2, out))
    throw InputError(path + ": cannot join the edge labels to the input fields");
  savePcdAtomic(out, path);
}

void
saveOrganized(const filters::OrganizedXYZ& xyz,
              const std::vector<std::uint32_t>* labels, const std::string& path)
{
  pcl::PCLPointCloud2 out;
  if (labels) {
    pcl::PointCloud<pcl::PointXYZL> c(xyz.width, xyz.height);
    for (std::size_t i = 0; i < xyz.size(); ++i) {
      c[i].x = xyz.x[i];
      c[i].y = xyz.y[i];
      c[i].z = xyz.z[i];
      c[i].label = (*labels)[i];
    }
    c.is_dense = false;
    pcl::toPCLPointCloud2(c, out);
  }
  else {
    pcl::PointCloud<pcl::PointXYZ> c(xyz.width, xyz.height);
    for (std::size_t i = 0; i < xyz.size(); ++i)
      c[i] = pcl::PointXYZ(xyz.x[i], xyz.y[i], xyz.z[i]);
    c.is_dense = false;
    pcl::toPCLPointCloud2(c, out);
  }
  savePcdAtomic(out, path);
}

} // namespace io
} // namespace edgegrasp
