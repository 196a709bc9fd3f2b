// Depth discontinuities (DD): jumps between neighbours, jumps across missing depth
// (shadows) or onto gaps open to the frame's edge, against plain NaN boundaries, and
// the object side of every DD pixel.
#include <edgegrasp/filters/detail/edge_stages.h>
#include <edgegrasp/filters/edge_label.h>

#include <algorithm>
#include <cstring>

namespace edgegrasp {
namespace filters {
namespace detail {

namespace {

// The jump test between each pixel of row a and its partner at the same index of row
// b (b is a shifted by one: the right neighbours; or the row below), n pixels: bit 0
// when the row-a pixel is the nearer by more than the jump threshold (it is the DD,
// its partner the occluded side), bit 1 when the partner is. Pairs with an invalid
// pixel get 0. Branch-free on plain values, so it vectorizes; the floats are those of
// the per-pair test (d = z_b − z_a against jumpThreshold of the nearer).
EDGEGRASP_ROW_KERNEL void
pairCodes(const float* __restrict za, const float* __restrict zb,
          const std::uint8_t* __restrict va, const std::uint8_t* __restrict vb,
          std::uint8_t* __restrict out, int n, const EdgeParams p)
{
  for (int u = 0; u < n; ++u) {
    const float zi = za[u], zj = zb[u];
    const float d = zj - zi;
    const float t = p.jumpThreshold(zj < zi ? zj : zi); // std::min(zi, zj)
    const bool both = (va[u] != 0) & (vb[u] != 0);
    out[u] = static_cast<std::uint8_t>((both & (d > t)) | ((both & (d < -t)) << 1));
  }
}

// labels = DD / OCCLUDED of one row from its pairs (every label of the row written: the
// frame's labels start here): right[u] is the code of pair (u − 1, u) (right[0] = 0,
// right[w] = 0: one longer than the row on each side), down the codes with the row
// below, up those of the row above with this one.
EDGEGRASP_ROW_KERNEL void
combineCodes(const std::uint8_t* __restrict right, const std::uint8_t* __restrict down,
             const std::uint8_t* __restrict up, std::uint32_t* __restrict labels, int w)
{
  for (int u = 0; u < w; ++u) {
    const unsigned r = right[u + 1], l = right[u], d = down[u], a = up[u];
    const unsigned dd = (r & 1u) | (l >> 1) | (d & 1u) | (a >> 1);
    const unsigned occ = (r >> 1) | (l & 1u) | (d >> 1) | (a & 1u);
    labels[u] = (dd ? EDGE_DD : 0u) | (occ ? EDGE_DD_OCCLUDED : 0u);
  }
}

// The jump test on rows [v0, v1), which writes the labels of those rows only (pairs
// with the rows beside the band are tested from both bands, each writing its own
// pixel).
void
jumpRows(const float* z, const std::uint8_t* valid, std::uint32_t* labels, int w, int h,
         const EdgeParams& p, int v0, int v1)
{
  const std::size_t wz = static_cast<std::size_t>(w);
  std::vector<std::uint8_t> right(wz + 2, 0), up(wz, 0), down(wz, 0);
  auto downCodes = [&](int v, std::uint8_t* out) {
    const std::size_t row = static_cast<std::size_t>(v) * wz;
    if (v + 1 < h)
      pairCodes(z + row, z + row + wz, valid + row, valid + row + wz, out, w, p);
    else
      std::fill(out, out + w, std::uint8_t(0));
  };
  if (v0 > 0)
    downCodes(v0 - 1, up.data());
  for (int v = v0; v < v1; ++v) {
    const std::size_t row = static_cast<std::size_t>(v) * wz;
    pairCodes(z + row, z + row + 1, valid + row, valid + row + 1, right.data() + 1,
              w - 1, p);
    downCodes(v, down.data());
    combineCodes(right.data(), down.data(), up.data(), labels + row, w);
    std::swap(up, down);
  }
}

// The 4-directions k (bit k; kDu4, kDv4) in which the pixel at (u, v) borders missing
// depth: its neighbour that way lies inside the frame and is invalid.
inline unsigned
gapDirs(const std::uint8_t* valid, int w, int h, int u, int v)
{
  const std::size_t i = static_cast<std::size_t>(v) * w + u;
  return (u + 1 < w && !valid[i + 1] ? 1u : 0u) |
         (v + 1 < h && !valid[i + w] ? 2u : 0u) | (u > 0 && !valid[i - 1] ? 4u : 0u) |
         (v > 0 && !valid[i - w] ? 8u : 0u);
}

// Where each row's and column's valid pixels start and end (first = size, last = -1
// when there is none), and the box gaps must lie in: a pixel beside missing depth holds
// no return beyond it, along its row or column, when it is the last valid pixel that
// way.
struct ValidExtent {
  std::vector<int> row_first, row_last, col_first, col_last;
  int u0 = 0, u1 = 0, v0 = 0, v1 = 0; ///< the box gaps must lie in, [u0, u1) × [v0, v1)
};

// Column extents, one row at a time: first[u] = min(first[u], v) and last[u] = v where
// row[u] is valid (branch-free, so it vectorizes).
EDGEGRASP_ROW_KERNEL void
columnExtentRow(const std::uint8_t* __restrict row, int v, int* __restrict first,
                int* __restrict last, int w)
{
  for (int u = 0; u < w; ++u) {
    const bool m = row[u] != 0;
    first[u] = (m & (v < first[u])) ? v : first[u];
    last[u] = m ? v : last[u];
  }
}

// The first (from the left) and last valid index of a row of n flags; n and -1 when
// none is valid. Eight flags a word.
void
rowExtent(const std::uint8_t* row, int n, int& first, int& last)
{
  int a = 0;
  for (std::uint64_t word = 0; a + 8 <= n; a += 8) {
    std::memcpy(&word, row + a, 8);
    if (word)
      break;
  }
  while (a < n && !row[a])
    ++a;
  if (a == n) {
    first = n;
    last = -1;
    return;
  }
  int b = n - 1;
  for (std::uint64_t word = 0; b - 7 > a; b -= 8) {
    std::memcpy(&word, row + b - 7, 8);
    if (word)
      break;
  }
  while (b >= a && !row[b])
    --b;
  first = a;
  last = b;
}

// The extents of `valid` (which is 0 outside the ROI), and the box gaps must lie in:
// the ROI's rows, and its columns from the first to the last that has a valid pixel.
// Columns with no depth in any row at the frame's (or the ROI's) side, such as the band
// a stereo camera leaves without depth, are like the frame's edge: beside them nothing
// is open. (Rows without depth are not: above a table, a background out of range.)
void
validExtent(const std::uint8_t* valid, int w, int h, const EdgeParams& p,
            ValidExtent& e)
{
  const std::size_t wz = static_cast<std::size_t>(w);
  e.row_first.resize(static_cast<std::size_t>(h));
  e.row_last.resize(static_cast<std::size_t>(h));
  // Each band its own column extents, of its rows; then the first band's first and the
  // last band's last valid row (bands in row order), column by column.
  const Bands bands = bandsFor(p, h);
  std::vector<int> firsts(wz * static_cast<std::size_t>(bands.count), h);
  std::vector<int> lasts(wz * static_cast<std::size_t>(bands.count), -1);
  forEachBand(h, bands, [&](int v0, int v1, int band) {
    int* first = firsts.data() + wz * static_cast<std::size_t>(band);
    int* last = lasts.data() + wz * static_cast<std::size_t>(band);
    for (int v = v0; v < v1; ++v) {
      const std::uint8_t* row = valid + static_cast<std::size_t>(v) * w;
      rowExtent(row, w, e.row_first[static_cast<std::size_t>(v)],
                e.row_last[static_cast<std::size_t>(v)]);
      // A row with no valid pixel changes no column.
      if (e.row_last[static_cast<std::size_t>(v)] >= 0)
        columnExtentRow(row, v, first, last, w);
    }
  });
  e.col_first.assign(firsts.begin(), firsts.begin() + static_cast<std::ptrdiff_t>(wz));
  e.col_last.assign(lasts.begin(), lasts.begin() + static_cast<std::ptrdiff_t>(wz));
  for (int b = 1; b < bands.count; ++b)
    for (std::size_t u = 0; u < wz; ++u) {
      const std::size_t j = wz * static_cast<std::size_t>(b) + u;
      e.col_first[u] = std::min(e.col_first[u], firsts[j]);
      e.col_last[u] = std::max(e.col_last[u], lasts[j]);
    }
  e.u0 = w;
  e.u1 = 0;
  for (int v = 0; v < h; ++v)
    if (e.row_last[static_cast<std::size_t>(v)] >= 0) {
      e.u0 = std::min(e.u0, e.row_first[static_cast<std::size_t>(v)]);
      e.u1 = std::max(e.u1, e.row_last[static_cast<std::size_t>(v)] + 1);
    }
  const RoiBox roi = roiBox(p, w, h);
  e.v0 = roi.v0;
  e.v1 = roi.v1;
}

// Whether the gap beside valid pixel (u, v) in 4-direction k (its neighbour there
// missing) is open: the neighbour lies inside the box (so inside the ROI) and no valid
// pixel lies beyond (u, v) that way. A pixel at the ROI's edge is not given a
// silhouette there, nor one beside a band of columns with no depth at all.
inline bool
openGap(const ValidExtent& e, int u, int v, int k)
{
  const int uu = u + kDu4[k], vv = v + kDv4[k];
  if (uu < e.u0 || uu >= e.u1 || vv < e.v0 || vv >= e.v1)
    return false;
  switch (k) {
  case 0: return u == e.row_last[static_cast<std::size_t>(v)];
  case 1: return v == e.col_last[static_cast<std::size_t>(u)];
  case 2: return u == e.row_first[static_cast<std::size_t>(v)];
  default: return v == e.col_first[static_cast<std::size_t>(u)];
  }
}

// The index of the first valid byte of valid[a .. b] from a upward, or −1 (also when
// a > b); eight bytes at a time (a valid byte is 1, the others 0).
inline std::ptrdiff_t
firstValidFrom(const std::uint8_t* valid, std::ptrdiff_t a, std::ptrdiff_t b)
{
#if defined(__GNUC__) && defined(__BYTE_ORDER__) && \
    __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  for (; a + 7 <= b; a += 8) {
    std::uint64_t word;
    std::memcpy(&word, valid + a, 8);
    if (word) // the lowest address is the lowest byte
      return a + (__builtin_ctzll(word) >> 3);
  }
#endif
  for (; a <= b; ++a)
    if (valid[a])
      return a;
  return -1;
}

// The index of the first valid byte of valid[a .. b] from b downward, or −1 (also when
// a > b).
inline std::ptrdiff_t
lastValidFrom(const std::uint8_t* valid, std::ptrdiff_t a, std::ptrdiff_t b)
{
#if defined(__GNUC__) && defined(__BYTE_ORDER__) && \
    __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  for (; b - 7 >= a; b -= 8) {
    std::uint64_t word;
    std::memcpy(&word, valid + b - 7, 8);
    if (word) // the highest address is the highest byte
      return b - (__builtin_clzll(word) >> 3);
  }
#endif
  for (; b >= a; --b)
    if (valid[b])
      return b;
  return -1;
}

// The gap test of one valid pixel beside missing depth (see labelMissingDepth), in the
// 4-directions of `gaps` (gapDirs, not 0); `open` (null: off) tells the open gaps.
// Across a gap in direction k the first valid pixel 2 .. shadow_search_px away inside
// the frame decides: a shadow when it is farther by more than the jump threshold.
// Along the row that pixel is found eight bytes at a time. The directions are written
// out, one test each (a loop over the four, with a test of the neighbour and a switch
// on k, took four mispredicted branches a pixel).
void
missingPixel(const float* z, const std::uint8_t* valid, std::uint32_t* labels,
             std::uint8_t* shadow_dirs, int w, int h, const EdgeParams& p,
             const ValidExtent* open, int u, int v, unsigned gaps)
{
  const std::size_t i = static_cast<std::size_t>(v) * w + u;
  const std::ptrdiff_t ii = static_cast<std::ptrdiff_t>(i);
  bool shadow = false, opens = false;
  const int reach = p.shadow_search_px;
  const float t = jumpThreshold(z[i], p);
  // Whether the gap in direction k is open; if not, whether the first valid pixel
  // beyond it, r (−1: none), makes it a shadow.
  const auto across = [&](int k, auto&& first_beyond) {
    if (open && openGap(*open, u, v, k)) {
      shadow_dirs[i] |= static_cast<std::uint8_t>(1u << k);
      opens = true;
      return;
    }
    const std::ptrdiff_t r = first_beyond();
    if (r >= 0 && z[r] - z[i] > t) {
      shadow_dirs[i] |= static_cast<std::uint8_t>(1u << k);
      shadow = true;
    }
  };
  const auto down_column = [&](int dv) {
    const int steps = std::min(reach, dv > 0 ? h - 1 - v : v);
    const std::ptrdiff_t stride = static_cast<std::ptrdiff_t>(dv) * w;
    for (int s = 2; s <= steps; ++s)
      if (valid[ii + s * stride])
        return ii + s * stride;
    return std::ptrdiff_t{-1};
  };
  if (gaps & 1u)
    across(0, [&] {
      return firstValidFrom(valid, ii + 2, ii + std::min(reach, w - 1 - u));
    });
  if (gaps & 2u)
    across(1, [&] { return down_column(1); });
  if (gaps & 4u)
    across(2, [&] { return lastValidFrom(valid, ii - std::min(reach, u), ii - 2); });
  if (gaps & 8u)
    across(3, [&] { return down_column(-1); });
  if (shadow_dirs[i])
    labels[i] |= EDGE_DD | (shadow ? EDGE_SHADOW : 0u) | (opens ? EDGE_OPEN : 0u);
  else if (!(labels[i] & EDGE_DD))
    labels[i] |= EDGE_NAN_BOUNDARY;
}

// need[u] = gapDirs of the interior pixels 1 .. w−2 of a row, 0 for the invalid ones
// (rows above and below given; branch-free, so it vectorizes).
EDGEGRASP_ROW_KERNEL void
gapCandidates(const std::uint8_t* __restrict mid, const std::uint8_t* __restrict above,
              const std::uint8_t* __restrict below, std::uint8_t* __restrict need,
              int w)
{
  for (int u = 1; u + 1 < w; ++u)
    need[u] = static_cast<std::uint8_t>(
        (mid[u] != 0) * ((mid[u + 1] == 0) | ((below[u] == 0) << 1) |
                         ((mid[u - 1] == 0) << 2) | ((above[u] == 0) << 3)));
}

// labelMissingDepth on rows [v0, v1): the gap test runs only on the pixels a vectorized
// screen finds beside missing depth (few), the rest of the row is skipped 8 at a time.
void
missingRows(const float* z, const std::uint8_t* valid, std::uint32_t* labels,
            std::uint8_t* shadow_dirs, int w, int h, const EdgeParams& p,
            const ValidExtent* open, int v0, int v1)
{
  std::vector<std::uint8_t> need(static_cast<std::size_t>(w) + 8, 0);
  for (int v = v0; v < v1; ++v) {
    const std::size_t row = static_cast<std::size_t>(v) * w;
    const std::uint8_t* mid = valid + row;
    if (v == 0 || v + 1 == h || w < 3) {
      for (int u = 0; u < w; ++u)
        if (mid[u])
          if (const unsigned gaps = gapDirs(valid, w, h, u, v))
            missingPixel(z, valid, labels, shadow_dirs, w, h, p, open, u, v, gaps);
      continue;
    }
    gapCandidates(mid, mid - w, mid + w, need.data(), w);
    need[0] = static_cast<std::uint8_t>(mid[0] ? gapDirs(valid, w, h, 0, v) : 0u);
    need[static_cast<std::size_t>(w) - 1] =
        static_cast<std::uint8_t>(mid[w - 1] ? gapDirs(valid, w, h, w - 1, v) : 0u);
    for (int u = 0; u < w; u += 8) {
      std::uint64_t word;
      std::memcpy(&word, need.data() + u, 8); // need has 8 bytes of zero past the row
      if (!word)
        continue;
      // The pixels are the word's nonzero bytes, lowest address first, taken without a
      // branch on each byte (mispredicted often).
      for (unsigned m = nonzeroBytes(word); m; m &= m - 1) {
        const int b = u + __builtin_ctz(m);
        missingPixel(z, valid, labels, shadow_dirs, w, h, p, open, b, v,
                     need[static_cast<std::size_t>(b)]);
      }
    }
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
  // Scale-aware jump between 4-neighbours; the nearer pixel is the object side. A
  // band labels its own rows only, testing the pairs with the rows just outside it as
  // well, so bands never write one pixel.
  const float* zp = z.data();
  const std::uint8_t* vp = valid.data();
  std::uint32_t* lp = labels.data();
  forEachBand(h, bandsFor(p, h),
              [&](int v0, int v1, int) { jumpRows(zp, vp, lp, w, h, p, v0, v1); });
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
  // A shadow when a farther surface lies across the gap, a DD too when nothing lies
  // beyond it (open), else a NaN boundary.
  if (shadow_dirs.size() != n) // kept all-zero between calls (see assignObjectSide)
    shadow_dirs.assign(n, 0);
  ValidExtent extent;
  if (p.open_gaps_are_dd)
    validExtent(valid.data(), w, h, p, extent);
  const ValidExtent* open = p.open_gaps_are_dd ? &extent : nullptr;
  // Each pixel writes only its own label and shadow bits: bands run at once.
  const float* zp = z.data();
  const std::uint8_t* vp = valid.data();
  std::uint32_t* lp = labels.data();
  std::uint8_t* sp = shadow_dirs.data();
  forEachBand(h, bandsFor(p, h), [&](int v0, int v1, int) {
    missingRows(zp, vp, lp, sp, w, h, p, open, v0, v1);
  });
}

namespace {

// withObjectSide's side bits (the side byte and EDGE_SIDE_VALID) for every set of
// farther 8-neighbours (bits 0–7, in kDu8 order) and shadow gaps (bits 8–11, kDu4
// order), from the sum assignObjectSide forms, term by term in the same order: the
// same floats, so the same side, without an atan2 and a rounding for every DD pixel.
struct SideTable {
  std::uint32_t bits[1u << 12];
};

const SideTable&
sideTable()
{
  static const SideTable table = [] {
    SideTable t{};
    for (unsigned m = 0; m < (1u << 12); ++m) {
      float su = 0.0f, sv = 0.0f;
      for (int k = 0; k < 8; ++k)
        if (m & (1u << k)) {
          const float norm = (kDu8[k] != 0 && kDv8[k] != 0) ? 0.70710678f : 1.0f;
          su -= kDu8[k] * norm;
          sv -= kDv8[k] * norm;
        }
      for (int k = 0; k < 4; ++k)
        if (m & (1u << (8 + k))) {
          su -= kDu4[k];
          sv -= kDv4[k];
        }
      t.bits[m] = withObjectSide(0u, su, sv);
    }
    return t;
  }();
  return table;
}

} // namespace

std::uint32_t
objectSideBits(unsigned farther, unsigned shadow)
{
  return sideTable().bits[(farther & 0xFFu) | ((shadow & 0xFu) << 8)];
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
    std::vector<std::size_t> mine; // on this thread's stack (see withBandList)
    appendFlagged(labels.data(), static_cast<std::size_t>(v0) * w,
                  static_cast<std::size_t>(v1) * w, EDGE_DD, mine);
    const SideTable& sides = sideTable();
    std::ptrdiff_t off8[8];
    for (int k = 0; k < 8; ++k)
      off8[k] = static_cast<std::ptrdiff_t>(kDv8[k]) * w + kDu8[k];
    // `mine` is in row order: its rows follow without a division.
    int v = v0;
    std::size_t row = static_cast<std::size_t>(v0) * w;
    for (const std::size_t i : mine) {
      while (i >= row + static_cast<std::size_t>(w)) {
        ++v;
        row += static_cast<std::size_t>(w);
      }
      const int u = static_cast<int>(i - row);
      const float t = jumpThreshold(z[i], p);
      unsigned farther = 0;
      if (u > 0 && v > 0 && u + 1 < w && v + 1 < h) {
        // Inside the frame's rim: every neighbour exists, and the test is one bit each,
        // without a branch (they mispredicted; an invalid neighbour's depth, NaN or
        // not, is masked by its valid byte).
        for (int k = 0; k < 8; ++k) {
          const std::size_t j = i + off8[k];
          farther |= (static_cast<unsigned>(valid[j] != 0) &
                      static_cast<unsigned>(z[j] - z[i] > t))
                     << k;
        }
      }
      else
        for (int k = 0; k < 8; ++k) {
          const int uu = u + kDu8[k], vv = v + kDv8[k];
          if (uu < 0 || vv < 0 || uu >= w || vv >= h)
            continue;
          const std::size_t j = static_cast<std::size_t>(vv) * w + uu;
          if (valid[j] && z[j] - z[i] > t)
            farther |= 1u << k;
        }
      const unsigned m = farther | (static_cast<unsigned>(shadow_dirs[i] & 0xFu) << 8);
      labels[i] = (labels[i] & ~(EDGE_DD_OCCLUDED | EDGE_NAN_BOUNDARY |
                                 EDGE_SIDE_VALID | 0xFF00u)) |
                  sides.bits[m];
    }
    // Only shadowed DD pixels have shadow bits: clearing those leaves the buffer zero
    // for the next frame without a full-frame memset.
    for (const std::size_t i : mine)
      shadow_dirs[i] = 0;
    band_px[static_cast<std::size_t>(band)].swap(mine);
  });
  joinBands(band_px, bands.count, dd_px);
}

} // namespace detail
} // namespace filters
} // namespace edgegrasp
