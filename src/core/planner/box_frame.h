// A collision box from the Eigen types the collision test works in (internal): the
// plain BoxInFrame that countInBox (box_count.h, kept free of Eigen) reads.
#pragma once

#include "box_count.h"

#include <Eigen/Core>

namespace edgegrasp {
namespace stages {
namespace detail {

/** The box of centre c and half extents h in the frame whose points p map to
 * Rt·(p − origin). */
inline BoxInFrame
boxInFrame(const Eigen::Matrix3d& Rt, const Eigen::Vector3d& origin,
           const Eigen::Vector3d& c, const Eigen::Vector3d& h)
{
  BoxInFrame box;
  for (int r = 0; r < 3; ++r) {
    for (int col = 0; col < 3; ++col)
      box.rt[3 * r + col] = Rt(r, col);
    box.origin[r] = origin[r];
    box.centre[r] = c[r];
    box.half[r] = h[r];
  }
  return box;
}

/** The prism a pad face of half extents h sweeps when lifted up to `search` along the
 * support normal, `up` in box axes (PadPrism), for points mapped to Rt·p − shift. */
inline PadPrism
padPrism(const Eigen::Matrix3d& Rt, const Eigen::Vector3d& shift,
         const Eigen::Vector3d& h, const Eigen::Vector3d& up, int side, double search)
{
  PadPrism prism;
  for (int r = 0; r < 3; ++r) {
    for (int col = 0; col < 3; ++col)
      prism.rt[3 * r + col] = Rt(r, col);
    prism.shift[r] = shift[r];
    prism.half[r] = h[r];
  }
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
