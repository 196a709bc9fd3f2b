#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/filters/edge_params.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace edgegrasp {
namespace filters {

namespace {

inline float
jumpThreshold(float z, const EdgeParams& p)
{
  return std::max(p.depth_jump_ratio * z, p.depth_jump_min_m);
}

std::string
fieldError(const char* field, const std::string& expected, double got)
{
  std::ostringstream s;
  s << "EdgeParams." << field << " must be " << expected << ", got " << got;
  return s.str();
}

// 8-neighbour offsets, in (du, dv).
constexpr int kDu8[8] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int kDv8[8] = {0, 1, 1, 1, 0, -1, -1, -1};
// 4-neighbour offsets: right, down, left, up.
constexpr int kDu4[4] = {1, 0, -1, 0};
constexpr int kDv4[4] = {0, 1, 0, -1};

// Scratch buffers reused across calls on one thread: a 640x480 frame needs about 10 MB
// of them, and allocating (and page-faulting) that on every frame cost as much as the
// work.
struct Workspace {
  std::vector<std::uint8_t> valid, blocked, near_block, near_smooth, tmp8, bend_dir,
      convex, cand, shadow_dirs, seen;
  std::vector<std::uint32_t> hit;
  std::vector<std::size_t> edge_px, crease_px, dd_px;
  std::vector<float> zs, tmpf, bend_cos, fine_cos, sx, sy;
  std::vector<int> prefix;
  std::vector<std::size_t> stack, comp;
};

Workspace&
workspace()
{
  thread_local Workspace ws;
  return ws;
}

// Separable "any set within Chebyshev radius r" dilation of a byte mask.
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

// Box mean of depth over a (2r+1)² window, by running sums; invalid pixels count as 0.
// Only windows free of missing depth and edges are ever read (see the near_smooth
// mask).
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

// Removes components of `type` with fewer than min_px pixels; pixels within Chebyshev
// distance `reach` are connected (1 = 8-connectivity; 2 bridges one-pixel gaps).
// `edge_px` lists every labelled pixel, so the scan never visits the (mostly empty)
// rest of the frame.
void
removeSmallComponents(std::vector<std::uint32_t>& labels, int w, int h,
                      const std::vector<std::size_t>& edge_px, std::uint32_t type,
                      int min_px, int reach, std::vector<std::uint8_t>& seen)
{
  if (min_px <= 1)
    return;
  Workspace& ws = workspace();
  std::vector<std::size_t>& stack = ws.stack;
  std::vector<std::size_t>& comp = ws.comp;
  const std::uint8_t mark = static_cast<std::uint8_t>(type & 0xFFu);
  for (const std::size_t s : edge_px) {
    if ((seen[s] & mark) || !(labels[s] & type))
      continue;
    stack.assign(1, s);
    comp.clear();
    seen[s] |= mark;
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      comp.push_back(i);
      const int u = static_cast<int>(i % w), v = static_cast<int>(i / w);
      for (int dv = -reach; dv <= reach; ++dv)
        for (int du = -reach; du <= reach; ++du) {
          const int uu = u + du, vv = v + dv;
          if (uu < 0 || vv < 0 || uu >= w || vv >= h)
            continue;
          const std::size_t j = static_cast<std::size_t>(vv) * w + uu;
          if (!(seen[j] & mark) && (labels[j] & type)) {
            seen[j] |= mark;
            stack.push_back(j);
          }
        }
    }
    if (static_cast<int>(comp.size()) < min_px) {
      std::uint32_t clear = type;
      if (type == EDGE_DD)
        clear |= EDGE_SHADOW | EDGE_SIDE_VALID | 0xFF00u;
      for (std::size_t i : comp)
        labels[i] &= ~clear;
    }
  }
}

} // namespace

std::string
EdgeParams::validate() const
{
  if (!(min_depth_m > 0.0f) || !std::isfinite(min_depth_m))
    return fieldError("min_depth_m", "a finite depth > 0 m", min_depth_m);
  if (!(max_depth_m > min_depth_m) || !std::isfinite(max_depth_m))
    return fieldError("max_depth_m", "finite and > min_depth_m", max_depth_m);
  if (border_px < 0 || border_px > 1000)
    return fieldError("border_px", "in [0, 1000] px", border_px);
  if (roi_u0 < 0 || roi_v0 < 0 || roi_width < 0 || roi_height < 0)
    return fieldError(
        "roi_u0/roi_v0/roi_width/roi_height", ">= 0 px",
        std::min(std::min(roi_u0, roi_v0), std::min(roi_width, roi_height)));
  if (!(depth_jump_ratio > 0.0f && depth_jump_ratio < 1.0f))
    return fieldError("depth_jump_ratio", "in (0, 1)", depth_jump_ratio);
  if (!(depth_jump_min_m >= 0.0f && depth_jump_min_m < 1.0f))
    return fieldError("depth_jump_min_m", "in [0, 1) m", depth_jump_min_m);
  if (shadow_search_px < 0 || shadow_search_px > 200)
    return fieldError("shadow_search_px", "in [0, 200] px", shadow_search_px);
  if (smooth_radius_px < 0 || smooth_radius_px > 20)
    return fieldError("smooth_radius_px", "in [0, 20] px", smooth_radius_px);
  if (crease_step_px < 1 || crease_step_px > 50)
    return fieldError("crease_step_px", "in [1, 50] px", crease_step_px);
  if (!(crease_angle_deg > 0.0f && crease_angle_deg < 180.0f))
    return fieldError("crease_angle_deg", "in (0, 180) deg", crease_angle_deg);
  if (!(crease_low_angle_deg > 0.0f && crease_low_angle_deg <= crease_angle_deg))
    return fieldError("crease_low_angle_deg", "in (0, crease_angle_deg] deg",
                      crease_low_angle_deg);
  if (!(crease_scale_ratio_max >= 1.0f && crease_scale_ratio_max <= 2.5f))
    return fieldError("crease_scale_ratio_max", "in [1, 2.5]", crease_scale_ratio_max);
  if (min_component_px < 0 || min_component_px > 100000)
    return fieldError("min_component_px", "in [0, 100000] px", min_component_px);
  if (min_cd_component_px < 0 || min_cd_component_px > 100000)
    return fieldError("min_cd_component_px", "in [0, 100000] px", min_cd_component_px);
  return {};
}

std::string
findInfinite(const OrganizedXYZ& xyz)
{
  for (std::size_t i = 0; i < xyz.size(); ++i) {
    const char* axis = std::isinf(xyz.x[i])   ? "x"
                       : std::isinf(xyz.y[i]) ? "y"
                       : std::isinf(xyz.z[i]) ? "z"
                                              : nullptr;
    if (axis) {
      std::ostringstream s;
      s << "point " << i << " (u " << i % xyz.width << ", v " << i / xyz.width
        << ") has an infinite " << axis << "; missing depth must be NaN";
      return s.str();
    }
  }
  return {};
}

bool
labelEdges(const OrganizedXYZ& xyz, const EdgeParams& p,
           std::vector<std::uint32_t>& labels, std::string& error)
{
  labels.clear();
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
  if (!error.empty())
    return false;
  const int u_end = p.roi_width > 0 ? std::min(w, p.roi_u0 + p.roi_width) : w;
  const int v_end = p.roi_height > 0 ? std::min(h, p.roi_v0 + p.roi_height) : h;
  std::vector<std::uint8_t>& valid = workspace().valid;
  valid.resize(n);
  const std::vector<float>& z = xyz.z;
  std::size_t n_valid = 0;
  bool any_inf = false;
  for (int v = 0; v < h; ++v) {
    const bool row_in = v >= p.roi_v0 && v < v_end;
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const float x = xyz.x[i], y = xyz.y[i], zz = z[i];
      if (!std::isfinite(x + y + zz))
        any_inf |= std::isinf(x) || std::isinf(y) || std::isinf(zz);
      const bool ok = row_in && u >= p.roi_u0 && u < u_end && std::isfinite(x) &&
                      std::isfinite(y) && zz >= p.min_depth_m && zz <= p.max_depth_m;
      valid[i] = ok;
      n_valid += ok;
    }
  }
  if (any_inf) {
    error = findInfinite(xyz);
    labels.clear();
    return false;
  }
  labels.assign(n, 0u);
  if (n_valid == 0)
    return true;

  // --- DD: scale-aware jump between 4-neighbours; the nearer pixel is the object side.
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      if (!valid[i])
        continue;
      for (int k = 0; k < 2; ++k) {
        const int uu = u + kDu4[k], vv = v + kDv4[k];
        if (uu >= w || vv >= h)
          continue;
        const std::size_t j = static_cast<std::size_t>(vv) * w + uu;
        if (!valid[j])
          continue;
        const float d = z[j] - z[i];
        const float t = jumpThreshold(std::min(z[i], z[j]), p);
        if (d > t) {
          labels[i] |= EDGE_DD;
          labels[j] |= EDGE_DD_OCCLUDED;
        }
        else if (d < -t) {
          labels[j] |= EDGE_DD;
          labels[i] |= EDGE_DD_OCCLUDED;
        }
      }
    }

  // --- Missing depth: a shadow when a farther surface lies across the gap, else NaN
  // boundary.
  std::vector<std::uint8_t>& shadow_dirs = workspace().shadow_dirs;
  if (shadow_dirs.size() !=
      n) // kept all-zero between calls (reset at the DD pixels below)
    shadow_dirs.assign(n, 0);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      if (!valid[i])
        continue;
      // Fast path: an interior pixel whose 4-neighbours are all valid borders no gap.
      if (u > 0 && v > 0 && u < w - 1 && v < h - 1 && valid[i - 1] && valid[i + 1] &&
          valid[i - w] && valid[i + w])
        continue;
      bool borders_gap = false;
      for (int k = 0; k < 4; ++k) {
        const int uu = u + kDu4[k], vv = v + kDv4[k];
        if (uu < 0 || vv < 0 || uu >= w || vv >= h)
          continue;
        if (valid[static_cast<std::size_t>(vv) * w + uu])
          continue;
        borders_gap = true;
        const float t = jumpThreshold(z[i], p);
        for (int s = 2; s <= p.shadow_search_px; ++s) {
          const int ru = u + s * kDu4[k], rv = v + s * kDv4[k];
          if (ru < 0 || rv < 0 || ru >= w || rv >= h)
            break;
          const std::size_t r = static_cast<std::size_t>(rv) * w + ru;
          if (!valid[r])
            continue;
          if (z[r] - z[i] > t)
            shadow_dirs[i] |= static_cast<std::uint8_t>(1u << k);
          break;
        }
      }
      if (shadow_dirs[i])
        labels[i] |= EDGE_DD | EDGE_SHADOW;
      else if (borders_gap && !(labels[i] & EDGE_DD))
        labels[i] |= EDGE_NAN_BOUNDARY;
    }

  // --- Object side of every DD pixel: away from farther 8-neighbours and shadow gaps.
  std::vector<std::size_t>& dd_px = workspace().dd_px;
  dd_px.clear();
  for (std::size_t i = 0; i < n; ++i)
    if (labels[i] & EDGE_DD)
      dd_px.push_back(i);
  for (const std::size_t i : dd_px) {
    const int u = static_cast<int>(i % w), v = static_cast<int>(i / w);
    labels[i] &= ~(EDGE_DD_OCCLUDED | EDGE_NAN_BOUNDARY);
    const float t = jumpThreshold(z[i], p);
    float su = 0.0f, sv = 0.0f;
    for (int k = 0; k < 8; ++k) {
      const int uu = u + kDu8[k], vv = v + kDv8[k];
      if (uu < 0 || vv < 0 || uu >= w || vv >= h)
        continue;
      const std::size_t j = static_cast<std::size_t>(vv) * w + uu;
      if (valid[j] && z[j] - z[i] > t) {
        const float norm = (kDu8[k] != 0 && kDv8[k] != 0) ? 0.70710678f : 1.0f;
        su -= kDu8[k] * norm;
        sv -= kDv8[k] * norm;
      }
    }
    for (int k = 0; k < 4; ++k)
      if (shadow_dirs[i] & (1u << k)) {
        su -= kDu4[k];
        sv -= kDv4[k];
      }
    labels[i] = withObjectSide(labels[i], su, sv);
  }
  for (const std::size_t i : dd_px)
    shadow_dirs[i] = 0;

  // --- CD: bend angle between 3D chords of the smoothed surface, away from DD and
  // gaps.
  Workspace& ws = workspace();
  const int s = p.crease_step_px, r = p.smooth_radius_px;
  // A pixel is tested only when no DD, occluded side, NaN boundary or missing pixel
  // lies within s of it (so both chords lie on one surface), and its chord ends only
  // use smoothing windows (radius r) free of them too: plain box sums are then exact.
  ws.blocked.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    ws.blocked[i] =
        !valid[i] || (labels[i] & (EDGE_DD | EDGE_DD_OCCLUDED | EDGE_NAN_BOUNDARY));
  dilate(ws.blocked, w, h, s, ws.near_block, ws);
  dilate(ws.blocked, w, h, r, ws.near_smooth, ws);
  // Box windows are cut by the image border: those pixels are never chord ends either.
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      if (u < r || v < r || u >= w - r || v >= h - r)
        ws.near_smooth[static_cast<std::size_t>(v) * w + u] = 1;
  boxSmooth(z, valid, w, h, r, ws.zs, ws);
  // bend_cos, fine_cos and cand are kept at their defaults between calls: only the
  // crease candidates are written, and they are reset at the end (saves ~4 MB of memset
  // a frame).
  if (ws.bend_cos.size() != n) {
    ws.bend_cos.assign(n, 2.0f);
    ws.fine_cos.assign(n, 2.0f);
    ws.cand.assign(n, 0);
  }
  ws.bend_dir.resize(n);
  ws.convex.resize(n);
  const int du_dir[4] = {1, 0, 1, 1};
  const int dv_dir[4] = {0, 1, 1, -1};
  std::ptrdiff_t off_s[4], off_1[4];
  for (int k = 0; k < 4; ++k) {
    off_s[k] = static_cast<std::ptrdiff_t>(dv_dir[k]) * s * w + du_dir[k] * s;
    off_1[k] = static_cast<std::ptrdiff_t>(dv_dir[k]) * w + du_dir[k];
  }
  const float deg = 3.14159265f / 180.0f;
  const float cos_high = std::cos(p.crease_angle_deg * deg);
  const float cos_low = std::cos(p.crease_low_angle_deg * deg);
  const float tan_half_low = std::tan(0.5f * p.crease_low_angle_deg * deg);
  const float tan2 = tan_half_low * tan_half_low;
  // Smoothed points: the measured ray scaled to the smoothed depth (0 where unusable).
  ws.sx.resize(n);
  ws.sy.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const float k = valid[i] ? ws.zs[i] / z[i] : 0.0f;
    ws.sx[i] = valid[i] ? xyz.x[i] * k : 0.0f;
    ws.sy[i] = valid[i] ? xyz.y[i] * k : 0.0f;
  }
  const float* zs = ws.zs.data();
  const float* SX = ws.sx.data();
  const float* SY = ws.sy.data();
  auto P = [&](std::size_t i, float& px, float& py, float& pz) {
    px = SX[i];
    py = SY[i];
    pz = zs[i];
  };
  auto bendCos = [&](std::size_t i, std::ptrdiff_t off, bool& is_convex) -> float {
    float ax, ay, az, px, py, pz, bx, by, bz;
    P(i - off, ax, ay, az);
    P(i, px, py, pz);
    P(i + off, bx, by, bz);
    const float vax = px - ax, vay = py - ay, vaz = pz - az;
    const float vbx = bx - px, vby = by - py, vbz = bz - pz;
    const float na = vax * vax + vay * vay + vaz * vaz,
                nb = vbx * vbx + vby * vby + vbz * vbz;
    if (!(na > 0.0f && nb > 0.0f))
      return 2.0f;
    // Convex when the chord midpoint lies farther along the viewing ray than p.
    is_convex = ((vbx - vax) * px + (vby - vay) * py + (vbz - vaz) * pz) > 0.0f;
    return (vax * vbx + vay * vby + vaz * vbz) / std::sqrt(na * nb);
  };
  // Cheap pre-test, branch-free so it vectorizes: |a + b − 2p| / |b − a| >= tan(θ/2)
  // for any bend θ < 90°, so a direction below the low threshold is never a crease. Bit
  // k of `hit` marks direction k.
  std::vector<std::uint32_t>& hit = ws.hit;
  hit.resize(
      n); // rows s..h-s-1, columns s..w-s-1 are written below and only those are read
  for (int v = s; v < h - s; ++v) {
    const std::size_t row = static_cast<std::size_t>(v) * w;
    for (int k = 0; k < 4; ++k) {
      const std::ptrdiff_t off = off_s[k];
      const std::uint32_t bit = 1u << k;
      const float* __restrict xi = SX + row;
      const float* __restrict yi = SY + row;
      const float* __restrict zi = zs + row;
      const float* __restrict xa = xi - off;
      const float* __restrict ya = yi - off;
      const float* __restrict za = zi - off;
      const float* __restrict xb = xi + off;
      const float* __restrict yb = yi + off;
      const float* __restrict zb = zi + off;
      std::uint32_t* __restrict hr = hit.data() + row;
      for (int u = s; u < w - s; ++u) {
        const float mx = xa[u] + xb[u] - 2.0f * xi[u];
        const float my = ya[u] + yb[u] - 2.0f * yi[u];
        const float mz = za[u] + zb[u] - 2.0f * zi[u];
        const float cx = xb[u] - xa[u], cy = yb[u] - ya[u], cz = zb[u] - za[u];
        const float lhs = mx * mx + my * my + mz * mz;
        const float rhs = tan2 * (cx * cx + cy * cy + cz * cz);
        const std::uint32_t b = lhs >= rhs ? bit : 0u;
        hr[u] = k == 0 ? b : (hr[u] | b);
      }
    }
  }
  ws.crease_px.clear();
  for (int v = s; v < h - s; ++v)
    for (int u = s; u < w - s; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      if (!hit[i] || ws.near_block[i])
        continue;
      float best = 2.0f;
      int best_k = 0;
      bool best_convex = false;
      for (int k = 0; k < 4; ++k) {
        if (!(hit[i] & (1u << k)))
          continue;
        const std::size_t a = i - off_s[k], b = i + off_s[k];
        if (ws.near_smooth[a] || ws.near_smooth[b])
          continue;
        bool cv = false;
        const float c = bendCos(i, off_s[k], cv);
        if (c < best) {
          best = c;
          best_k = k;
          best_convex = cv;
        }
      }
      if (best > cos_low)
        continue;
      ws.crease_px.push_back(i);
      ws.bend_cos[i] = best;
      ws.bend_dir[i] = static_cast<std::uint8_t>(best_k);
      ws.convex[i] = best_convex;
    }
  // Candidates must be creases rather than smooth bends: a smooth surface (a cylinder
  // near its silhouette) bends about twice as much over twice the baseline, a crease
  // about as much. Localization uses the finer step s/2, whose response peaks within a
  // pixel.
  const int s_fine = std::max(1, s / 2);

  for (const std::size_t i : ws.crease_px) {
    const int u = static_cast<int>(i % w), v = static_cast<int>(i / w);
    const float c = ws.bend_cos[i];
    if (c > cos_low)
      continue;
    const int k = ws.bend_dir[i];
    const int ua = u - 2 * s * du_dir[k], va = v - 2 * s * dv_dir[k];
    const int ub = u + 2 * s * du_dir[k], vb = v + 2 * s * dv_dir[k];
    if (ua >= 0 && ub >= 0 && ua < w && ub < w && va >= 0 && vb >= 0 && va < h &&
        vb < h) {
      const std::size_t a = static_cast<std::size_t>(va) * w + ua;
      const std::size_t b = static_cast<std::size_t>(vb) * w + ub;
      if (!ws.near_smooth[a] && !ws.near_smooth[b]) {
        bool cv;
        const float c2 = bendCos(i, 2 * off_s[k], cv);
        if (c2 <= 1.0f) {
          const float a1 = std::acos(std::max(-1.0f, c));
          const float a2 = std::acos(std::max(-1.0f, c2));
          if (a2 > p.crease_scale_ratio_max * a1)
            continue;
        }
      }
    }
    bool cv;
    const float cf = bendCos(i, static_cast<std::ptrdiff_t>(s_fine) * off_1[k], cv);
    // The same test at half the baseline, always available: a smooth bend halves.
    if (cf <= 1.0f && s_fine < s) {
      const float a1 = std::acos(std::max(-1.0f, c));
      const float af = std::acos(std::max(-1.0f, cf));
      if (af * p.crease_scale_ratio_max * static_cast<float>(s) / (2.0f * s_fine) < a1)
        continue;
    }
    ws.fine_cos[i] = cf <= 1.0f ? cf : c;
  }
  // Non-maximum suppression across the crease, then hysteresis from the strong pixels.
  // cand: 1 weak, 2 strong
  std::vector<std::size_t>& stack = ws.stack;
  stack.clear();
  for (const std::size_t i : ws.crease_px) {
    const float c = ws.fine_cos[i];
    if (c > 1.0f)
      continue;
    const std::ptrdiff_t off = off_1[ws.bend_dir[i]];
    if (!(c <= ws.fine_cos[i + off] && c < ws.fine_cos[i - off]))
      continue;
    ws.cand[i] = ws.bend_cos[i] <= cos_high ? 2 : 1;
    if (ws.cand[i] == 2)
      stack.push_back(i);
  }
  while (!stack.empty()) {
    const std::size_t i = stack.back();
    stack.pop_back();
    labels[i] |= ws.convex[i] ? EDGE_CD_CONVEX : EDGE_CD_CONCAVE;
    const int u = static_cast<int>(i % w), v = static_cast<int>(i / w);
    for (int k = 0; k < 8; ++k) {
      const int uu = u + kDu8[k], vv = v + kDv8[k];
      if (uu < 0 || vv < 0 || uu >= w || vv >= h)
        continue;
      const std::size_t j = static_cast<std::size_t>(vv) * w + uu;
      if (ws.cand[j] == 1) {
        ws.cand[j] = 2;
        stack.push_back(j);
      }
    }
  }

  for (const std::size_t i : ws.crease_px) {
    ws.bend_cos[i] = 2.0f;
    ws.fine_cos[i] = 2.0f;
    ws.cand[i] = 0;
  }

  // --- Clean: drop specks, then erase the border band.
  {
    std::vector<std::size_t>& edge_px = ws.edge_px;
    edge_px.clear();
    const std::uint32_t kinds = EDGE_DD | EDGE_CD_CONVEX | EDGE_CD_CONCAVE;
    for (std::size_t i = 0; i < n; ++i)
      if (labels[i] & kinds)
        edge_px.push_back(i);
    if (ws.seen.size() != n) // kept all-zero between calls (reset at edge_px below)
      ws.seen.assign(n, 0);
    removeSmallComponents(labels, w, h, edge_px, EDGE_DD, p.min_component_px, 1,
                          ws.seen);
    removeSmallComponents(labels, w, h, edge_px, EDGE_CD_CONVEX, p.min_cd_component_px,
                          2, ws.seen);
    removeSmallComponents(labels, w, h, edge_px, EDGE_CD_CONCAVE, p.min_cd_component_px,
                          2, ws.seen);
    for (const std::size_t i : edge_px)
      ws.seen[i] = 0;
  }
  if (p.border_px > 0) {
    const int b = std::min(p.border_px, std::max(w, h));
    for (int v = 0; v < h; ++v) {
      std::uint32_t* row = &labels[static_cast<std::size_t>(v) * w];
      if (v < b || v >= h - b) {
        std::fill(row, row + w, 0u);
        continue;
      }
      std::fill(row, row + std::min(b, w), 0u);
      std::fill(row + std::max(0, w - b), row + w, 0u);
    }
  }
  return true;
}

} // namespace filters
} // namespace edgegrasp
