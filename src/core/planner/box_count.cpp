// The collision test's point count (box_count.h): no Eigen here, so the AVX2 copy
// shares no types with libpcl.
#include "box_count.h"

#include <edgegrasp/filters/detail/simd.h>

#include <cfloat>
#include <cmath>

namespace edgegrasp {
namespace stages {
namespace detail {

namespace {

// countInBoxKernel's loop, inlined into each copy of the kernels.
[[gnu::always_inline]] inline int
countInBoxLoop(const float* __restrict x, const float* __restrict y,
               const float* __restrict z, int n, const BoxInFrame& b)
{
  const double* m = b.rt;
  int count = 0;
  for (int u = 0; u < n; ++u) {
    const bool finite = (std::fabs(x[u]) <= FLT_MAX) & (std::fabs(y[u]) <= FLT_MAX) &
                        (std::fabs(z[u]) <= FLT_MAX);
    const double d0 = static_cast<double>(x[u]) - b.origin[0];
    const double d1 = static_cast<double>(y[u]) - b.origin[1];
    const double d2 = static_cast<double>(z[u]) - b.origin[2];
    const double l0 = ((m[0] * d0 + m[1] * d1) + m[2] * d2) - b.centre[0];
    const double l1 = ((m[3] * d0 + m[4] * d1) + m[5] * d2) - b.centre[1];
    const double l2 = (m[6] * d0 + (m[7] * d1 + m[8] * d2)) - b.centre[2];
    count += (finite & (std::fabs(l0) <= b.half[0]) & (std::fabs(l1) <= b.half[1]) &
              (std::fabs(l2) <= b.half[2]))
                 ? 1
                 : 0;
  }
  return count;
}

EDGEGRASP_ROW_KERNEL int
countInBoxKernel(const float* __restrict x, const float* __restrict y,
                 const float* __restrict z, int n, const BoxInFrame b)
{
  return countInBoxLoop(x, y, z, n, b);
}

EDGEGRASP_ROW_KERNEL int
countInBoxRowsKernel(const float* __restrict x, const float* __restrict y,
                     const float* __restrict z, std::size_t stride, int rows, int cols,
                     const BoxInFrame b, int stop_at)
{
  int count = 0;
  for (int r = 0; r < rows && count < stop_at; ++r) {
    const std::size_t i = static_cast<std::size_t>(r) * stride;
    count += countInBoxLoop(x + i, y + i, z + i, cols, b);
  }
  return count;
}

EDGEGRASP_ROW_KERNEL int
padPrismKernel(const float* __restrict x, const float* __restrict y,
               const float* __restrict z, int n, const PadPrism b,
               unsigned char* __restrict flags)
{
  const double* m = b.rt;
  int count = 0;
  for (int u = 0; u < n; ++u) {
    const double p0 = x[u], p1 = y[u], p2 = z[u];
    const double l0 = (m[0] * p0 + (m[1] * p1 + m[2] * p2)) - b.shift[0];
    const double l1 = (m[3] * p0 + (m[4] * p1 + m[5] * p2)) - b.shift[1];
    const double l2 = (m[6] * p0 + (m[7] * p1 + m[8] * p2)) - b.shift[2];
    const double ty = (l1 - b.side * b.half[1]) * b.inv_up_y;
    const bool in = (b.side * l1 > b.half[1]) & (ty > 0.0) & (ty <= b.search) &
                    (std::fabs(l0 - ty * b.up_x) <= b.half[0]) &
                    (std::fabs(l2 - ty * b.up_z) <= b.half[2]);
    flags[u] = in ? 1 : 0;
    count += in ? 1 : 0;
  }
  return count;
}

} // namespace

int
flagInPadPrism(const float* x, const float* y, const float* z, int n,
               const PadPrism& prism, unsigned char* flags)
{
  return padPrismKernel(x, y, z, n, prism, flags);
}

int
countInBox(const float* x, const float* y, const float* z, int n, const BoxInFrame& box)
{
  return countInBoxKernel(x, y, z, n, box);
}

int
countInBoxRows(const float* x, const float* y, const float* z, std::size_t stride,
               int rows, int cols, const BoxInFrame& box, int stop_at)
{
  return countInBoxRowsKernel(x, y, z, stride, rows, cols, box, stop_at);
}

} // namespace detail
} // namespace stages
} // namespace edgegrasp
