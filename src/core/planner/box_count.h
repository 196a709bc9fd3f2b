// Counting the observed points inside a box of the hand (internal): the collision
// test's inner loop, vectorized.
#pragma once

#include <cstddef>

namespace edgegrasp {
namespace stages {
namespace detail {

/** A box in the grasp frame: a point p (camera frame) lies inside when l = Rt·(p −
 * origin) − centre has |l_i| <= half_i for each axis. Rt is row-major. */
struct BoxInFrame {
  double rt[9];
  double origin[3], centre[3], half[3];
};

/** How many of the n points (x[u], y[u], z[u]), finite, lie inside the box. l is
 * rounded exactly as Eigen 3.4 rounds `Rt * (Eigen::Vector3d(x, y, z) - origin) -
 * centre` for a Matrix3d Rt (rows 0 and 1 summed left to right, row 2 as r0 + (r1 +
 * r2)), so every point is in or out as it is there (test_plane_count checks this). SSE2
 * or AVX2, picked at load time. */
int
countInBox(const float* x, const float* y, const float* z, int n,
           const BoxInFrame& box);

/** countInBox over `rows` rows of `cols` points each, row r starting at x + r·stride
 * (and y, z likewise), summed; it stops after the row where the sum reaches stop_at.
 * One call for the box's rows (the collision test's boxes span 30–40 short rows, and
 * a call per row cost about as much as the rows). */
int
countInBoxRows(const float* x, const float* y, const float* z, std::size_t stride,
               int rows, int cols, const BoxInFrame& box, int stop_at);

/** The prism a finger's pad face sweeps when lifted along the support normal (the
 * beneath check, collision.cpp): for a point p, l = Rt·p − shift, each row rounded as
 * Eigen 3.4 rounds a Matrix3d row's dot with a Vector3d, r0·p0 + (r1·p1 + r2·p2), and
 * ty = (l1 − side·half_y)·inv_up_y, the lift at which p's column down meets the face.
 * Rt is row-major; side is −1 or +1. */
struct PadPrism {
  double rt[9];
  double shift[3];
  double up_x, up_z;
  double half[3];
  double side, inv_up_y, search;
};

/** flags[u] = 1 for each of the n points (x[u], y[u], z[u]) above the pad face within
 * the prism: side·l1 > half_y, 0 < ty <= search, |l0 − ty·up_x| <= half_x and
 * |l2 − ty·up_z| <= half_z (in that order of operations; a point without depth is never
 * flagged), else 0. Returns how many. SSE2, AVX2 or AVX-512, picked at load time. */
int
flagInPadPrism(const float* x, const float* y, const float* z, int n,
               const PadPrism& prism, unsigned char* flags);

} // namespace detail
} // namespace stages
} // namespace edgegrasp
