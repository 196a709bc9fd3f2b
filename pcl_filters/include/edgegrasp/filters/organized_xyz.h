/**
 * \file organized_xyz.h
 * \brief Structure-of-arrays copy of an organized cloud's coordinates, the form every
 *        non-template edgegrasp algorithm works on (keeps PCL templates out of the
 * core).
 */
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

namespace edgegrasp {
namespace filters {

/** Organized x/y/z in metres, camera optical frame (x right, y down, z forward),
 * row-major. Invalid points hold NaN in all three arrays. */
struct OrganizedXYZ {
  int width = 0;
  int height = 0;
  std::vector<float> x, y, z;

  std::size_t
  size() const
  {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  }
  bool
  finite(std::size_t i) const
  {
    return std::isfinite(x[i]) && std::isfinite(y[i]) && std::isfinite(z[i]);
  }
  void
  resize(int w, int h)
  {
    width = w;
    height = h;
    x.assign(size(), NAN);
    y.assign(size(), NAN);
    z.assign(size(), NAN);
  }
};

/** Copy any PCL point cloud with x, y, z members into an OrganizedXYZ. */
template <typename CloudT>
void
toOrganizedXYZ(const CloudT& cloud, OrganizedXYZ& out)
{
  out.resize(static_cast<int>(cloud.width), static_cast<int>(cloud.height));
  const std::size_t n = out.size() < cloud.size() ? out.size() : cloud.size();
  for (std::size_t i = 0; i < n; ++i) {
    out.x[i] = cloud[i].x;
    out.y[i] = cloud[i].y;
    out.z[i] = cloud[i].z;
  }
}

} // namespace filters
} // namespace edgegrasp
