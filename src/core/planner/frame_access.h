// Small helpers shared by the planner stages (internal, not installed).
#pragma once

#include <edgegrasp/filters/organized_xyz.h>
#include <edgegrasp/grasp.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace edgegrasp {
namespace stages {
namespace detail {

constexpr double kDeg = M_PI / 180.0;

/** A candidate's record before it has contacts: the stage, and the ids and midpoints of
 * its `count` segments (`index`: positions in `segments`). */
inline CandidateRecord
segmentRecord(CandidateStage stage, const std::vector<Segment>& segments,
              const int* index, int count)
{
  CandidateRecord r;
  r.stage = stage;
  r.count = count;
  for (int k = 0; k < count; ++k) {
    const Segment& s = segments[static_cast<std::size_t>(index[k])];
    r.segment_id[static_cast<std::size_t>(k)] = s.id;
    r.pixel[static_cast<std::size_t>(k)] = 0.5f * (s.p0 + s.p1);
  }
  return r;
}

inline double
clamp01(double x)
{
  return std::min(1.0, std::max(0.0, x));
}

/** std::lround(x) as an int, for pixel coordinates: inline (libm's lround is a call,
 * 2 % of a three-finger frame), the same integer for every x. x − trunc(x) is exact,
 * so the half-way test is; below 2^22 in magnitude the truncation to int is defined,
 * beyond that (and for NaN and infinities) lround decides, as before. */
template <class Real>
inline int
roundPx(Real x)
{
  if (!(std::fabs(x) < static_cast<Real>(4194304)))
    return static_cast<int>(std::lround(x));
  const int t = static_cast<int>(x); // toward zero
  const Real f = x - static_cast<Real>(t);
  return t + (f >= static_cast<Real>(0.5)) - (f <= static_cast<Real>(-0.5));
}

/** How far a DD contact lies outward along the closing axis beyond the last pixel
 * centre that sees the object: one pixel at the contact's depth, in the axis'
 * image-plane share. Half a pixel (the mean offset of that centre) left the synthetic
 * widths 1.8 mm short (median), one pixel 0.1–0.8 mm. */
inline double
silhouetteShift(double depth_m, const Eigen::Vector3d& closing, double fx)
{
  const double z = std::max(0.05, depth_m);
  const double lateral = std::sqrt(std::max(0.0, 1.0 - closing.z() * closing.z()));
  return z / fx * lateral;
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

/** The rotation whose matrix has columns x, y, z (a right-handed orthonormal frame). */
inline Eigen::Quaterniond
frameRotation(const Eigen::Vector3d& x, const Eigen::Vector3d& y,
              const Eigen::Vector3d& z)
{
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  return Eigen::Quaterniond(R).normalized();
}

/** 3D distance from the segment's first to its last pixel with depth (m). */
template <typename SegmentT>
double
segmentLength3d(const filters::OrganizedXYZ& xyz, const SegmentT& s)
{
  int first = -1, last = -1;
  for (int idx : s.pixels)
    if (xyz.finite(static_cast<std::size_t>(idx))) {
      if (first < 0)
        first = idx;
      last = idx;
    }
  if (first < 0)
    return 0.0;
  return (pointAt(xyz, first % xyz.width, first / xyz.width) -
          pointAt(xyz, last % xyz.width, last / xyz.width))
      .norm();
}

} // namespace detail
} // namespace stages
} // namespace edgegrasp
