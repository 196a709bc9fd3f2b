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
dilate(const std::vector<std::uint8_t>& in, int w, int h, int r,
       std::vector<std::uint8_t>& out, Workspace& ws)
{
  std::vector<std::uint8_t>& tmp = ws.tmp8;
  tmp.resize(in.size());
  out.resize(in.size());
  std::vector<int>& prefix = ws.prefix;
  prefix.resize(static_cast<std::size_t>(std::max(w, h)) + 1);
  for (int v = 0; v < h; ++v) {
    const std::uint8_t* row = &in[static_cast<std::size_t>(v) * w];
    prefix[0] = 0;
    for (int u = 0; u < w; ++u)
      prefix[u + 1] = prefix[u] + (row[u] ? 1 : 0);
    std::uint8_t* dst = &tmp[static_cast<std::size_t>(v) * w];
    const int lo = std::min(r, w), hi = std::max(lo, w - r - 1);
    for (int u = 0; u < lo; ++u)
      dst[u] = (prefix[std::min(w, u + r + 1)] - prefix[0]) > 0;
    const int* __restrict pre = prefix.data();
    for (int u = lo; u < hi; ++u)
      dst[u] = (pre[u + r + 1] - pre[u - r]) > 0;
    for (int u = hi; u < w; ++u)
      dst[u] = (prefix[w] - prefix[std::max(0, u - r)]) > 0;
  }
  // Columns: running per-column counts, walked row by row (cache friendly).
  prefix.assign(static_cast<std::size_t>(w), 0);
  for (int v = 0; v < std::min(h, r); ++v)
    for (int u = 0; u < w; ++u)
      prefix[u] += tmp[static_cast<std::size_t>(v) * w + u];
  for (int v = 0; v < h; ++v) {
    if (v + r < h) {
      const std::uint8_t* add = &tmp[static_cast<std::size_t>(v + r) * w];
      for (int u = 0; u < w; ++u)
        prefix[u] += add[u];
    }
    if (v - r - 1 >= 0) {
      const std::uint8_t* sub = &tmp[static_cast<std::size_t>(v - r - 1) * w];
      for (int u = 0; u < w; ++u)
        prefix[u] -= sub[u];
    }
    std::uint8_t* dst = &out[static_cast<std::size_t>(v) * w];
    for (int u = 0; u < w; ++u)
      dst[u] = prefix[u] > 0;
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
