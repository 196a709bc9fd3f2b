#include "image_codec.h"
#include "read_file.h"

#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/io/cloud_io.h>
#include <edgegrasp/io/config_error.h>
#include <edgegrasp/io/edge_image.h>
#include <edgegrasp/io/output_files.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace edgegrasp {
namespace io {

using namespace edgegrasp::filters;
namespace fs = std::filesystem;

cv::Mat
renderEdgeImage(const OrganizedXYZ& xyz, const std::vector<std::uint32_t>& labels,
                bool ticks, const std::vector<std::uint32_t>* rgb)
{
  if (rgb && rgb->size() != xyz.size())
    rgb = nullptr;
  cv::Mat img(xyz.height, xyz.width, CV_8UC3, cv::Scalar(0, 0, 0));
  float zmin = 1e9f, zmax = -1e9f;
  for (std::size_t i = 0; i < xyz.size(); ++i)
    if (std::isfinite(xyz.z[i])) {
      zmin = std::min(zmin, xyz.z[i]);
      zmax = std::max(zmax, xyz.z[i]);
    }
  const float range = std::max(zmax - zmin, 1e-3f);
  for (int v = 0; v < xyz.height; ++v)
    for (int u = 0; u < xyz.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * xyz.width + u;
      cv::Vec3b& px = img.at<cv::Vec3b>(v, u);
      if (rgb) {
        const std::uint32_t c = (*rgb)[i];
        px = cv::Vec3b(c & 0xff, (c >> 8) & 0xff, (c >> 16) & 0xff);
      }
      else if (std::isfinite(xyz.z[i])) {
        const auto g =
            static_cast<unsigned char>(150.0f - 110.0f * (xyz.z[i] - zmin) / range);
        px = cv::Vec3b(g, g, g);
      }
      const std::uint32_t l = i < labels.size() ? labels[i] : 0u;
      if (l & EDGE_DD)
        px = cv::Vec3b(0, 0, 255);
      else if (l & EDGE_CD_CONVEX)
        px = cv::Vec3b(0, 220, 0);
      else if (l & EDGE_CD_CONCAVE)
        px = cv::Vec3b(255, 90, 0);
      else if (l & EDGE_DD_OCCLUDED)
        px = cv::Vec3b(0, 120, 200);
      else if (l & EDGE_NAN_BOUNDARY)
        px = cv::Vec3b(170, 170, 170);
    }
  if (ticks && !labels.empty()) {
    int count = 0;
    for (int v = 0; v < xyz.height; ++v)
      for (int u = 0; u < xyz.width; ++u) {
        const std::uint32_t l = labels[static_cast<std::size_t>(v) * xyz.width + u];
        float du, dv;
        if (!(l & EDGE_DD) || !objectSide(l, du, dv) || (++count % 9) != 0)
          continue;
        cv::line(img, cv::Point(u, v),
                 cv::Point(static_cast<int>(std::lround(u + 5 * du)),
                           static_cast<int>(std::lround(v + 5 * dv))),
                 cv::Scalar(0, 230, 255), 1);
      }
  }
  return img;
}

bool
isPngPath(const std::string& path)
{
  return lowerExtension(path) == ".png";
}

void
writePng(const cv::Mat& image, const std::string& path, OutputSet& set)
{
  if (!isPngPath(path))
    throw InputError(path + ": cannot write PNG (the name does not end in .png)");
  // Encoded in memory and written by the set (an exclusive temp, never a name the
  // encoder opens itself).
  std::vector<unsigned char> png;
  std::string why;
  if (!codec::encodePng(image, png, why))
    throw InputError(path + ": cannot write PNG (" + why + ")");
  set.writeBytes(path, reinterpret_cast<const char*>(png.data()), png.size());
}

void
writePng(const cv::Mat& image, const std::string& path)
{
  OutputSet set;
  writePng(image, path, set);
  set.commit();
}

} // namespace io
} // namespace edgegrasp
