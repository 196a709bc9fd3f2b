// The scratch buffers and image helpers the edge-labelling stages share.
#include <edgegrasp/filters/detail/edge_stages.h>

#include <algorithm>

namespace edgegrasp {
namespace filters {
namespace detail {

Workspace&
workspace()
{
  thread_local Workspace ws;
  return ws;
}

void
dilateBits(const std::vector<std::uint64_t>& in, int w, int h, int r,
           std::vector<std::uint8_t>& out, Workspace& ws)
{
  const int nw = bitWords(w);
  const std::uint64_t last =
      (w % 64) ? (std::uint64_t(1) << (w % 64)) - 1 : ~std::uint64_t(0);
  // Rows: every pixel ORs in its neighbours up to r either side (shifts by k across
  // word boundaries; what moves past the last pixel is masked off).
  std::vector<std::uint64_t>& rows = ws.bits_tmp;
  rows.resize(static_cast<std::size_t>(nw) * h);
  for (int v = 0; v < h; ++v) {
    const std::uint64_t* src = &in[static_cast<std::size_t>(v) * nw];
    std::uint64_t* dst = &rows[static_cast<std::size_t>(v) * nw];
    for (int j = 0; j < nw; ++j)
      dst[j] = src[j];
    for (int k = 1; k <= r && k < w; ++k) {
      const int q = k / 64, b = k % 64;
      for (int j = 0; j < nw; ++j) {
        std::uint64_t m = 0;
        // Toward higher u: pixel u lands on u + k.
        if (j - q >= 0)
          m |= src[j - q] << b;
        if (b && j - q - 1 >= 0)
          m |= src[j - q - 1] >> (64 - b);
        // Toward lower u: pixel u lands on u − k.
        if (j + q < nw)
          m |= src[j + q] >> b;
        if (b && j + q + 1 < nw)
          m |= src[j + q + 1] << (64 - b);
        dst[j] |= m;
      }
    }
    dst[nw - 1] &= last;
  }
  // Columns: the OR of the rows within r, then unpacked to bytes.
  out.resize(static_cast<std::size_t>(w) * h);
  std::vector<std::uint64_t>& acc = ws.bits_row;
  acc.resize(static_cast<std::size_t>(nw));
  for (int v = 0; v < h; ++v) {
    std::fill(acc.begin(), acc.end(), 0);
    for (int k = std::max(0, v - r); k <= std::min(h - 1, v + r); ++k) {
      const std::uint64_t* src = &rows[static_cast<std::size_t>(k) * nw];
      for (int j = 0; j < nw; ++j)
        acc[j] |= src[j];
    }
    std::uint8_t* dst = &out[static_cast<std::size_t>(v) * w];
    for (int j = 0; j < nw; ++j) {
      const std::uint64_t word = acc[j];
      const int n = std::min(64, w - 64 * j);
      std::uint8_t* d = dst + 64 * j;
      for (int b = 0; b < n; ++b)
        d[b] = static_cast<std::uint8_t>((word >> b) & 1u);
    }
  }
}

void
boxSmooth(const std::vector<float>& z, const std::vector<std::uint8_t>& valid, int w,
          int h, int r, std::vector<float>& out, Workspace& ws)
{
  out.resize(z.size());
  if (r <= 0) {
    out = z;
    return;
  }
  std::vector<float>& tmp = ws.tmpf;
  tmp.resize(z.size());
  const float norm = 1.0f / static_cast<float>((2 * r + 1) * (2 * r + 1));
  for (int v = 0; v < h; ++v) {
    const std::size_t row = static_cast<std::size_t>(v) * w;
    double acc = 0.0;
    for (int u = 0; u < std::min(w, r); ++u)
      acc += valid[row + u] ? z[row + u] : 0.0f;
    for (int u = 0; u < w; ++u) {
      if (u + r < w)
        acc += valid[row + u + r] ? z[row + u + r] : 0.0f;
      if (u - r - 1 >= 0)
        acc -= valid[row + u - r - 1] ? z[row + u - r - 1] : 0.0f;
      tmp[row + u] = static_cast<float>(acc);
    }
  }
  // Columns: direct sums of the 2r+1 row sums, walked row by row (cache friendly;
  // running float sums would drift over 480 rows).
  for (int v = 0; v < h; ++v) {
    float* dst = &out[static_cast<std::size_t>(v) * w];
    for (int u = 0; u < w; ++u)
      dst[u] = 0.0f;
    for (int k = std::max(0, v - r); k <= std::min(h - 1, v + r); ++k) {
      const float* src = &tmp[static_cast<std::size_t>(k) * w];
      for (int u = 0; u < w; ++u)
        dst[u] += src[u];
    }
    for (int u = 0; u < w; ++u)
      dst[u] *= norm;
  }
}

} // namespace detail
} // namespace filters
} // namespace edgegrasp
