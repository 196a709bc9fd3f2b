// The RANSAC inlier count (plane_count.h): no Eigen here, so the AVX2 copy shares no
// types with libpcl.
#include "plane_count.h"

#include <edgegrasp/filters/detail/simd.h>

#include <cmath>
#include <limits>

namespace edgegrasp {
namespace stages {
namespace detail {

namespace {

EDGEGRASP_ROW_KERNEL std::size_t
countBelow(const float* __restrict p, std::size_t n, float c0, float c1, float c2,
           float c3, float t)
{
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const float x = p[4 * i], y = p[4 * i + 1], z = p[4 * i + 2];
    const float d = (c0 * x + c2 * z) + (c1 * y + c3 * 1.0f);
    count += std::fabs(d) < t ? 1u : 0u;
  }
  return count;
}

EDGEGRASP_ROW_KERNEL void
distances(const float* __restrict p, std::size_t n, float c0, float c1, float c2,
          float c3, float* __restrict out)
{
  for (std::size_t i = 0; i < n; ++i) {
    const float x = p[4 * i], y = p[4 * i + 1], z = p[4 * i + 2];
    out[i] = std::fabs((c0 * x + c2 * z) + (c1 * y + c3 * 1.0f));
  }
}

} // namespace

float
floatBelowBound(double threshold)
{
  // For a float f, f < threshold exactly when f < t, the least float >= threshold
  // (when threshold is not a float, no float lies between it and t).
  if (std::isnan(threshold))
    return std::numeric_limits<float>::quiet_NaN(); // no comparison with NaN holds
  float t = static_cast<float>(threshold);
  if (static_cast<double>(t) < threshold)
    t = std::nextafter(t, std::numeric_limits<float>::infinity());
  return t;
}

std::size_t
countNearPlane(const float* xyzw, std::size_t n, const float c[4], double threshold)
{
  const float t = floatBelowBound(threshold);
  if (std::isnan(t))
    return 0;
  return countBelow(xyzw, n, c[0], c[1], c[2], c[3], t);
}

void
planeDistances(const float* xyzw, std::size_t n, const float c[4], float* out)
{
  distances(xyzw, n, c[0], c[1], c[2], c[3], out);
}

} // namespace detail
} // namespace stages
} // namespace edgegrasp
