// Small helpers shared by the planner stages (internal, not installed).
#pragma once

#include <edgegrasp/filters/organized_xyz.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace edgegrasp {
namespace stages {
namespace detail {

constexpr double kDeg = M_PI / 180.0;

inline double
clamp01(double x)
{
  return std::min(1.0, std::max(0.0, x));
}

/** Inside the frame and finite. */
inline bool
validAt(const filters::OrganizedXYZ& xyz, int u, int v)
{
  return u >= 0 && v >= 0 && u < xyz.width && v < xyz.height &&
         xyz.finite(static_cast<std::size_t>(v) * xyz.width + u);
}

inline Eigen::Vector3d
pointAt(const filters::OrganizedXYZ& xyz, int u, int v)
{
  const std::size_t i = static_cast<std::size_t>(v) * xyz.width + u;
  return Eigen::Vector3d(xyz.x[i], xyz.y[i], xyz.z[i]);
}

} // namespace detail
} // namespace stages
} // namespace edgegrasp
