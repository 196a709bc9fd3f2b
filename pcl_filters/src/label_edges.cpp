// labelEdges(): the edge-labelling pipeline. Each stage lives in its own file
// (depth_discontinuity.cpp, curvature_discontinuity.cpp, edge_cleanup.cpp) and is
// declared, with the scratch buffers the stages share, in detail/edge_stages.h.
#include <edgegrasp/filters/detail/edge_stages.h>
#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/filters/edge_params.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace edgegrasp {
namespace filters {

namespace detail {

bool
checkInput(const OrganizedXYZ& xyz, const EdgeParams& p, std::string& error)
{
  const int w = xyz.width, h = xyz.height;
  const std::size_t n = xyz.size();
  if (w <= 0 || h <= 0 || xyz.x.size() != n || xyz.y.size() != n || xyz.z.size() != n) {
    error = "x/y/z arrays do not match width x height";
    return false;
  }
  if (w < 3 || h < 3) {
    std::ostringstream s;
    s << "organized frame of " << w << " x " << h
      << " is too small: edge labelling needs at least 3 x 3 pixels";
    error = s.str();
    return false;
  }
  error = p.validate();
  return error.empty();
}

namespace {

// markValid on rows [v0, v1): valid pixels counted, infinite coordinates flagged. A
// function of plain values, so that the loops vectorize (no captured references that a
// byte store could alias).
EDGEGRASP_ROW_KERNEL std::size_t
markValidRows(const float* x, const float* y, const float* z, std::uint8_t* valid,
              int w, int v0, int v1, int roi_v0, int roi_v1, int u0, int u1, float zmin,
              float zmax, bool& any_inf)
{
  constexpr float kInf = std::numeric_limits<float>::infinity();
  bool inf = false;
  std::size_t n_valid = 0;
  for (int v = v0; v < v1; ++v) {
    const std::size_t row = static_cast<std::size_t>(v) * w;
    const float *xr = x + row, *yr = y + row, *zr = z + row;
    std::uint8_t* out = valid + row;
    // Branch-free (missing depth is common and would defeat a branch), so it
    // vectorizes: |c| == inf is false for NaN.
    std::uint8_t row_inf = 0;
    for (int u = 0; u < w; ++u)
      row_inf |= static_cast<std::uint8_t>((std::fabs(xr[u]) == kInf) |
                                           (std::fabs(yr[u]) == kInf) |
                                           (std::fabs(zr[u]) == kInf));
    inf |= row_inf != 0;
    if (!(v >= roi_v0 && v < roi_v1)) {
      std::fill(out, out + w, std::uint8_t(0));
      continue;
    }
    std::fill(out, out + u0, std::uint8_t(0));
    std::fill(out + u1, out + w, std::uint8_t(0));
    // x·0 is 0 for finite x and NaN otherwise: one compare tests x and y finite;
    // NaN depth fails both range compares. Branch-free, so it vectorizes.
    std::size_t row_valid = 0;
    for (int u = u0; u < u1; ++u) {
      const float finite_xy = xr[u] * 0.0f + yr[u] * 0.0f;
      const std::uint8_t ok = static_cast<std::uint8_t>(
          (finite_xy == 0.0f) & (zr[u] >= zmin) & (zr[u] <= zmax));
      out[u] = ok;
      row_valid += ok;
    }
    n_valid += row_valid;
  }
  any_inf = inf;
  return n_valid;
}

} // namespace

std::size_t
markValid(const OrganizedXYZ& xyz, const EdgeParams& p,
          std::vector<std::uint8_t>& valid, bool& any_inf)
{
  const int w = xyz.width, h = xyz.height;
  const RoiBox roi = roiBox(p, w, h);
  valid.resize(xyz.size());
  const std::vector<float>& z = xyz.z;
  any_inf = false;
  const float zmin = p.min_depth_m, zmax = p.max_depth_m;
  const Bands bands = bandsFor(p, h);
  std::vector<std::size_t> band_valid(static_cast<std::size_t>(bands.count), 0);
  std::vector<char> band_inf(static_cast<std::size_t>(bands.count), 0);
  forEachBand(h, bands, [&](int v0, int v1, int band) {
    bool inf = false;
    band_valid[static_cast<std::size_t>(band)] =
        markValidRows(xyz.x.data(), xyz.y.data(), z.data(), valid.data(), w, v0, v1,
                      roi.v0, roi.v1, roi.u0, roi.u1, zmin, zmax, inf);
    band_inf[static_cast<std::size_t>(band)] = inf;
  });
  std::size_t n_valid = 0;
  for (int b = 0; b < bands.count; ++b) {
    n_valid += band_valid[static_cast<std::size_t>(b)];
    any_inf = any_inf || band_inf[static_cast<std::size_t>(b)];
  }
  return n_valid;
}

} // namespace detail

namespace {

// labelEdges, and the edge pixels' list when `listed` is given.
bool
labelEdgesImpl(const OrganizedXYZ& xyz, const EdgeParams& p,
               std::vector<std::uint32_t>& labels, std::vector<std::size_t>* listed,
               std::string& error)
{
  if (listed)
    listed->clear();
  if (!detail::checkInput(xyz, p, error)) {
    labels.clear();
    return false;
  }
  detail::Workspace& ws = detail::workspace();
  bool any_inf = false;
  const std::size_t n_valid = detail::markValid(xyz, p, ws.valid, any_inf);
  if (any_inf) {
    labels.clear();
    error = findInfinite(xyz);
    return false;
  }
  const int w = xyz.width, h = xyz.height;
  labels.resize(xyz.size());
  if (n_valid == 0) {
    std::fill(labels.begin(), labels.end(), 0u);
    return true;
  }
  // Depth discontinuities first: the crease test must stay clear of them. The jump
  // test writes every label, each band's rows on the thread that labels them next (a
  // reused vector is not filled first; a new one is zeroed by its resize).
  detail::labelDepthJumps(xyz, p, ws.valid, labels);
  detail::labelMissingDepth(xyz, p, ws.valid, labels, ws.shadow_dirs);
  detail::assignObjectSide(xyz, p, ws.valid, labels, ws.shadow_dirs, ws.dd_px);
  detail::labelCreases(xyz, p, ws.valid, labels, ws);
  detail::listEdgePixels(labels, ws);
  detail::removeSmallComponentsListed(labels, w, h, p, ws);
  detail::clearBorder(labels, w, h, p.border_px);
  if (listed) {
    // Every pixel with a DD or CD bit is in ws.edge_px (in index order); the cleanup
    // only cleared bits.
    constexpr std::uint32_t kKinds = EDGE_DD | EDGE_CD_CONVEX | EDGE_CD_CONCAVE;
    listed->reserve(ws.edge_px.size());
    for (const std::size_t i : ws.edge_px)
      if (labels[i] & kKinds)
        listed->push_back(i);
  }
  return true;
}

} // namespace

bool
labelEdges(const OrganizedXYZ& xyz, const EdgeParams& p,
           std::vector<std::uint32_t>& labels, std::string& error)
{
  return labelEdgesImpl(xyz, p, labels, nullptr, error);
}

bool
labelEdges(const OrganizedXYZ& xyz, const EdgeParams& p,
           std::vector<std::uint32_t>& labels, std::vector<std::size_t>& edge_pixels,
           std::string& error)
{
  return labelEdgesImpl(xyz, p, labels, &edge_pixels, error);
}

} // namespace filters
} // namespace edgegrasp
