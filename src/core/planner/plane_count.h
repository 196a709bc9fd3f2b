// Counting the points near a plane for RANSAC (internal): the count PCL's
// SampleConsensusModelPlane::countWithinDistance makes, vectorized.
#pragma once

#include <cstddef>

namespace edgegrasp {
namespace stages {
namespace detail {

/** How many of the n points xyzw[4i .. 4i+2] (pcl::PointXYZ's layout: x, y, z and a
 * pad, 16 bytes a point) satisfy |c0·x + c1·y + c2·z + c3| < threshold, with the dot
 * product rounded exactly as Eigen's 4-float dot in PCL's portable count,
 * (c0·x + c2·z) + (c1·y + c3·1), and the threshold compared in double: the same count,
 * point for point. SSE2, AVX2 or AVX-512, picked at load time. */
std::size_t
countNearPlane(const float* xyzw, std::size_t n, const float c[4], double threshold);

/** The n points' distances |c0·x + c1·y + c2·z + c3| (layout as countNearPlane's),
 * rounded as countNearPlane's, which are the floats PCL's selectWithinDistance
 * computes, into out[0 .. n). SSE2, AVX2 or AVX-512, picked at load time. */
void
planeDistances(const float* xyzw, std::size_t n, const float c[4], float* out);

/** The float t for which a float f satisfies f < threshold (compared in double) exactly
 * when f < t; NaN when no float does (threshold NaN). */
float
floatBelowBound(double threshold);

} // namespace detail
} // namespace stages
} // namespace edgegrasp
