// A collision box from the Eigen types the collision test works in (internal): the
// plain BoxInFrame that countInBox (box_count.h, kept free of Eigen) reads.
#pragma once

#include "box_count.h"

#include <Eigen/Core>

namespace edgegrasp {
namespace stages {
namespace detail {

/** m row-major into out[9]. */
inline void
rowMajor(const Eigen::Matrix3d& m, double* out)
{
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col)
      out[3 * r + col] = m(r, col);
}

/** v's coordinates into out[3]. */
inline void
coordinates(const Eigen::Vector3d& v, double* out)
{
  for (int r = 0; r < 3; ++r)
    out[r] = v[r];
}

/** The box of centre c and half extents h in the frame whose points p map to
 * Rt·(p − origin). */
inline BoxInFrame
boxInFrame(const Eigen::Matrix3d& Rt, const Eigen::Vector3d& origin,
           const Eigen::Vector3d& c, const Eigen::Vector3d& h)
{
  BoxInFrame box;
  rowMajor(Rt, box.rt);
  coordinates(origin, box.origin);
  coordinates(c, box.centre);
  coordinates(h, box.half);
  return box;
}

/** The prism a pad face of half extents h sweeps when lifted up to `search` along the
 * support normal, `up` in box axes (PadPrism), for points mapped to Rt·p − shift. */
inline PadPrism
padPrism(const Eigen::Matrix3d& Rt, const Eigen::Vector3d& shift,
         const Eigen::Vector3d& h, const Eigen::Vector3d& up, int side, double search)
{
  PadPrism prism;
  rowMajor(Rt, prism.rt);
  coordinates(shift, prism.shift);
  coordinates(h, prism.half);
  prism.up_x = up.x();
  prism.up_z = up.z();
  prism.side = side;
  prism.inv_up_y = 1.0 / up.y();
  prism.search = search;
  return prism;
}

} // namespace detail
} // namespace stages
} // namespace edgegrasp
