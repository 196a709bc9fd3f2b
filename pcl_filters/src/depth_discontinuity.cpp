// Depth discontinuities (DD): jumps between neighbours, jumps across missing depth
// (shadows) against plain NaN boundaries, and the object side of every DD pixel.
#include <edgegrasp/filters/detail/edge_stages.h>
#include <edgegrasp/filters/edge_label.h>

namespace edgegrasp {
namespace filters {
namespace detail {

namespace {

// The jump test on rows [v0, v1): pairs across (to the right) and/or down. Plain values
// (the parameters copied), so no store to labels can alias what the loop reads.
template <bool kAcross, bool kDown>
void
jumpRows(const float* z, const std::uint8_t* valid, std::uint32_t* labels, int w, int h,
         const EdgeParams p, int v0, int v1)
{
  for (int v = v0; v < v1; ++v)
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      if (!valid[i])
        continue;
      for (int k = kAcross ? 0 : 1; k < (kDown ? 2 : 1); ++k) {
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
}

// labelMissingDepth on rows [v0, v1), on plain values (see jumpRows).
void
missingRows(const float* z, const std::uint8_t* valid, std::uint32_t* labels,
            std::uint8_t* shadow_dirs, int w, int h, const EdgeParams p, int v0, int v1)
{
  for (int v = v0; v < v1; ++v)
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
}

} // namespace

void
labelDepthJumps(const OrganizedXYZ& xyz, const EdgeParams& p,
                const std::vector<std::uint8_t>& valid,
                std::vector<std::uint32_t>& labels)
{
  const int w = xyz.width, h = xyz.height;
  const std::vector<float>& z = xyz.z;
  // Scale-aware jump between 4-neighbours; the nearer pixel is the object side. Each
  // pair is tested once, from its left or upper pixel; a pair only ORs flags in, so
  // the order the pairs are tested in does not matter. Row v of a band [v0, v1) tests
  // the pairs down to row v + 1 only for v + 1 < v1, so no two bands write one pixel;
  // the pairs across band boundaries are tested afterwards.
  const float* zp = z.data();
  const std::uint8_t* vp = valid.data();
  std::uint32_t* lp = labels.data();
  const Bands bands = bandsFor(p, h);
  std::vector<int> last(static_cast<std::size_t>(bands.count), -1);
  forEachBand(h, bands, [&](int v0, int v1, int band) {
    if (v1 <= v0)
      return;
    jumpRows<true, true>(zp, vp, lp, w, h, p, v0, v1 - 1);
    if (band == bands.count - 1)
      jumpRows<true, true>(zp, vp, lp, w, h, p, v1 - 1, v1);
    else
      jumpRows<true, false>(zp, vp, lp, w, h, p, v1 - 1, v1);
    last[static_cast<std::size_t>(band)] = v1 - 1;
  });
  for (int b = 0; b + 1 < bands.count; ++b) {
    const int v = last[static_cast<std::size_t>(b)];
    if (v >= 0)
      jumpRows<false, true>(zp, vp, lp, w, h, p, v, v + 1);
  }
}

void
labelMissingDepth(const OrganizedXYZ& xyz, const EdgeParams& p,
                  const std::vector<std::uint8_t>& valid,
                  std::vector<std::uint32_t>& labels,
                  std::vector<std::uint8_t>& shadow_dirs)
{
  const int w = xyz.width, h = xyz.height;
  const std::size_t n = xyz.size();
  const std::vector<float>& z = xyz.z;
  // A shadow when a farther surface lies across the gap, else a NaN boundary.
  if (shadow_dirs.size() != n) // kept all-zero between calls (see assignObjectSide)
    shadow_dirs.assign(n, 0);
  // Each pixel writes only its own label and shadow bits: bands run at once.
  const float* zp = z.data();
  const std::uint8_t* vp = valid.data();
  std::uint32_t* lp = labels.data();
  std::uint8_t* sp = shadow_dirs.data();
  forEachBand(h, bandsFor(p, h), [&](int v0, int v1, int) {
    missingRows(zp, vp, lp, sp, w, h, p, v0, v1);
  });
}

void
assignObjectSide(const OrganizedXYZ& xyz, const EdgeParams& p,
                 const std::vector<std::uint8_t>& valid,
                 std::vector<std::uint32_t>& labels,
                 std::vector<std::uint8_t>& shadow_dirs,
                 std::vector<std::size_t>& dd_px)
{
  const int w = xyz.width, h = xyz.height;
  const std::vector<float>& z = xyz.z;
  // Away from farther 8-neighbours and shadow gaps. A DD pixel reads its neighbours'
  // depth and writes only its own label: bands run at once, each on its own pixels.
  const Bands bands = bandsFor(p, h);
  std::vector<std::vector<std::size_t>> band_px(static_cast<std::size_t>(bands.count));
  forEachBand(h, bands, [&](int v0, int v1, int band) {
    std::vector<std::size_t>& mine = band_px[static_cast<std::size_t>(band)];
    const std::size_t end = static_cast<std::size_t>(v1) * w;
    for (std::size_t i = static_cast<std::size_t>(v0) * w; i < end; ++i)
      if (labels[i] & EDGE_DD)
        mine.push_back(i);
    for (const std::size_t i : mine) {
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
    // Only shadowed DD pixels have shadow bits: clearing those leaves the buffer zero
    // for the next frame without a full-frame memset.
    for (const std::size_t i : mine)
      shadow_dirs[i] = 0;
  });
  joinBands(band_px, bands.count, dd_px);
}

} // namespace detail
} // namespace filters
} // namespace edgegrasp
