// Writes the PCD seed corpus of fuzz_pcd into the folder given: small organized frames
// (a box on a tilted table, with NaN holes) in each encoding and with the common field
// layouts, written by PCL's own writer so that the seeds are what real files look like.
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <iostream>
#include <string>

namespace {

template <class P>
void
boxOnTable(pcl::PointCloud<P>& c, int w, int h)
{
  c.width = static_cast<std::uint32_t>(w);
  c.height = static_cast<std::uint32_t>(h);
  c.resize(static_cast<std::size_t>(w) * h);
  c.is_dense = false;
  const double f = 0.8 * w, cx = (w - 1) / 2.0, cy = (h - 1) / 2.0;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      P& p = c[static_cast<std::size_t>(v) * w + u];
      double z = 1.0 - 0.3 * (v - cy) / h;
      if (std::abs(u - cx) < w / 6.0 && std::abs(v - cy) < h / 5.0)
        z -= 0.12;
      if (u == 0 && v % 3 == 0) {
        p.x = p.y = p.z = NAN;
        continue;
      }
      p.x = static_cast<float>((u - cx) * z / f);
      p.y = static_cast<float>((v - cy) * z / f);
      p.z = static_cast<float>(z);
    }
}

} // namespace

int
main(int argc, char** argv)
{
  if (argc != 2) {
    std::cerr << "usage: make_pcd_seeds DIR\n";
    return 2;
  }
  const std::string d = argv[1];
  pcl::PointCloud<pcl::PointXYZ> a;
  boxOnTable(a, 3, 3);
  pcl::PointCloud<pcl::PointXYZL> b;
  boxOnTable(b, 8, 6);
  for (auto& p : b)
    p.label = 2;
  pcl::PointCloud<pcl::PointXYZ> c;
  boxOnTable(c, 24, 18);
  pcl::PointCloud<pcl::PointXYZRGBA> e;
  boxOnTable(e, 32, 24);
  for (auto& p : e)
    p.rgba = 0xff336699u;
  const bool ok =
      pcl::io::savePCDFileBinary(d + "/tiny_binary.pcd", a) == 0 &&
      pcl::io::savePCDFileASCII(d + "/labelled_ascii.pcd", b) == 0 &&
      pcl::io::savePCDFileBinaryCompressed(d + "/box_compressed.pcd", c) == 0 &&
      pcl::io::savePCDFileBinary(d + "/box_rgba_binary.pcd", e) == 0;
  return ok ? 0 : 1;
}
