// Curvature discontinuities (CD): creases, from the bend angle between 3D chords of the
// smoothed surface, convex or concave. Away from depth edges and gaps only.
#include <edgegrasp/filters/detail/edge_stages.h>
#include <edgegrasp/filters/edge_label.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace edgegrasp {
namespace filters {
namespace detail {

namespace {

// The four chord directions tested: along u, along v and the two diagonals. Opposite
// directions give the same bend, so four cover all eight.
constexpr int kDuDir[4] = {1, 0, 1, 1};
constexpr int kDvDir[4] = {0, 1, 1, -1};

/** The smoothed surface points, one array per coordinate (see smoothSurface). */
struct Surface {
  const float* x;
  const float* y;
  const float* z;
};

// Cosine of the bend at i between the chords i-off..i and i..i+off; 2 when a chord has
// no length. is_convex is only written for real bends.
inline float
bendCos(const Surface& sp, std::size_t i, std::ptrdiff_t off, bool& is_convex)
{
  const std::size_t a = i - off, b = i + off;
  const float ax = sp.x[a], ay = sp.y[a], az = sp.z[a];
  const float px = sp.x[i], py = sp.y[i], pz = sp.z[i];
  const float bx = sp.x[b], by = sp.y[b], bz = sp.z[b];
  const float vax = px - ax, vay = py - ay, vaz = pz - az;
  const float vbx = bx - px, vby = by - py, vbz = bz - pz;
  const float na = vax * vax + vay * vay + vaz * vaz,
              nb = vbx * vbx + vby * vby + vbz * vbz;
  if (!(na > 0.0f && nb > 0.0f))
    return 2.0f;
  // Convex when the chord midpoint lies farther along the viewing ray than p.
  is_convex = ((vbx - vax) * px + (vby - vay) * py + (vbz - vaz) * pz) > 0.0f;
  return (vax * vbx + vay * vby + vaz * vbz) / std::sqrt(na * nb);
}

// blocked[u] = 1 where a row's pixel is missing or a DD, occluded side or NaN
// boundary (plain values: vectorizes).
EDGEGRASP_ROW_KERNEL void
blockedRow(const std::uint8_t* __restrict valid, const std::uint32_t* __restrict labels,
           std::uint8_t* __restrict blocked, int w)
{
  constexpr std::uint32_t kBlocking = EDGE_DD | EDGE_DD_OCCLUDED | EDGE_NAN_BOUNDARY;
  for (int u = 0; u < w; ++u)
    blocked[u] = (valid[u] == 0) | ((labels[u] & kBlocking) != 0);
}

// A pixel is tested only when no DD, occluded side, NaN boundary or missing pixel lies
// within s of it (near_block clear, so both chords lie on one surface), and its chord
// ends only use smoothing windows (radius r) free of them too (near_smooth clear):
// plain box sums are then exact.
void
markBlocked(const std::vector<std::uint8_t>& valid,
            const std::vector<std::uint32_t>& labels, int w, int h, int s, int r,
            const Bands& bands, Workspace& ws)
{
  // Packed 64 pixels a word: both dilations are then shifts and ORs of whole words.
  const int nw = bitWords(w);
  ws.bits.resize(static_cast<std::size_t>(nw) * h); // every word is written below
  forEachBand(h, bands, [&, w, nw](int v0, int v1, int) {
    std::vector<std::uint8_t> blocked(static_cast<std::size_t>(w));
    for (int v = v0; v < v1; ++v) {
      const std::size_t row = static_cast<std::size_t>(v) * w;
      blockedRow(valid.data() + row, labels.data() + row, blocked.data(), w);
      std::uint64_t* dst = &ws.bits[static_cast<std::size_t>(v) * nw];
      for (int j = 0; j < nw; ++j)
        dst[j] = packBytes(blocked.data() + 64 * j, std::min(64, w - 64 * j));
    }
  });
  dilateBits(ws.bits, w, h, s, ws.near_block, ws, bands);
  dilateBits(ws.bits, w, h, r, ws.near_smooth, ws, bands);
  // Box windows are cut by the image border: those pixels are never chord ends either.
  const int rr = std::min({r, w, h});
  for (int v = 0; v < h; ++v) {
    std::uint8_t* row = &ws.near_smooth[static_cast<std::size_t>(v) * w];
    if (v < rr || v >= h - rr)
      std::fill(row, row + w, std::uint8_t(1));
    else {
      std::fill(row, row + rr, std::uint8_t(1));
      std::fill(row + w - rr, row + w, std::uint8_t(1));
    }
  }
}

// x and y of the rays through pixels [i0, i1) scaled to the smoothed depth zs (0 where
// invalid). The arithmetic runs on every pixel and the invalid ones are masked after
// (a conditional division would not vectorize under the default -ftrapping-math); a
// valid pixel gets the same operations, so the same floats, as a per-pixel branch.
EDGEGRASP_ROW_KERNEL void
rescaleRays(const float* __restrict x, const float* __restrict y,
            const float* __restrict z, const float* __restrict zs,
            const std::uint8_t* __restrict valid, float* __restrict sx,
            float* __restrict sy, std::size_t i0, std::size_t i1)
{
  for (std::size_t i = i0; i < i1; ++i) {
    const bool ok = valid[i] != 0;
    const float k = zs[i] / (ok ? z[i] : 1.0f);
    const float xs = x[i] * k, ys = y[i] * k;
    sx[i] = ok ? xs : 0.0f;
    sy[i] = ok ? ys : 0.0f;
  }
}

// Smoothed points: the measured ray scaled to the box-smoothed depth (0 where
// unusable).
void
smoothSurface(const OrganizedXYZ& xyz, const std::vector<std::uint8_t>& valid, int r,
              const Bands& bands, Workspace& ws)
{
  const std::size_t n = xyz.size();
  const int w = xyz.width;
  const std::vector<float>& z = xyz.z;
  ws.sx.resize(n);
  ws.sy.resize(n);
  boxSmooth(z, valid, w, xyz.height, r, ws.zs, ws, bands, [&](int v0, int v1) {
    rescaleRays(xyz.x.data(), xyz.y.data(), z.data(), ws.zs.data(), valid.data(),
                ws.sx.data(), ws.sy.data(), static_cast<std::size_t>(v0) * w,
                static_cast<std::size_t>(v1) * w);
  });
}

// Direction `off` of the pre-test at i (see preTestSpan): the chords' cosine below the
// low threshold without bendCos's root and division, va·vb <= 0 or (va·vb)² <=
// cos2·|va|²·|vb|² (the same va, vb and sums as bendCos). It keeps every direction
// bendCos takes, which the half-angle bound of earlier builds, |a + b − 2p|² >=
// tan²(θ/2)·|b − a|², did only up to rounding at the threshold and for low thresholds
// of at most 90°; the labels of the 106 frames compared were the same.
inline bool
mayBend(const float* __restrict x, const float* __restrict y, const float* __restrict z,
        std::ptrdiff_t i, std::ptrdiff_t off, float cos2)
{
  const std::ptrdiff_t a = i - off, b = i + off;
  const float vax = x[i] - x[a], vay = y[i] - y[a], vaz = z[i] - z[a];
  const float vbx = x[b] - x[i], vby = y[b] - y[i], vbz = z[b] - z[i];
  const float dot = vax * vbx + vay * vby + vaz * vbz;
  const float na = vax * vax + vay * vay + vaz * vaz;
  const float nb = vbx * vbx + vby * vby + vbz * vbz;
  return (dot <= 0.0f) | (dot * dot <= cos2 * (na * nb));
}

// The pre-test of pixels [i0, i1) (i indexes every array alike): bit k of hit[i] is set
// when direction k may bend past the low threshold (mayBend; cos2 is the threshold's
// square with a margin for the rounding of either computation, so every direction
// whose bendCos reaches the threshold is kept) and neither chord end's smoothing
// window is blocked; 0 for blocked pixels. Two branch-free loops on plain values (the
// float test, then the byte masks), so that both vectorize: GCC does not vectorize them
// as one.
EDGEGRASP_ROW_KERNEL void
preTestSpan(const float* __restrict x, const float* __restrict y,
            const float* __restrict z, const std::uint8_t* __restrict near_block,
            const std::uint8_t* __restrict near_smooth, std::uint8_t* __restrict hit,
            std::uint32_t* __restrict bends, std::ptrdiff_t i0, std::ptrdiff_t i1,
            float cos2, std::ptrdiff_t o0, std::ptrdiff_t o1, std::ptrdiff_t o2,
            std::ptrdiff_t o3)
{
  // The float test's bits go through a 32-bit scratch: stored as bytes they made GCC
  // run the loop 64 pixels a step (AVX-512), four registers for each of its values,
  // and spill them.
  for (std::ptrdiff_t i = i0; i < i1; ++i)
    bends[i - i0] = (mayBend(x, y, z, i, o0, cos2) ? 1u : 0u) |
                    (mayBend(x, y, z, i, o1, cos2) ? 2u : 0u) |
                    (mayBend(x, y, z, i, o2, cos2) ? 4u : 0u) |
                    (mayBend(x, y, z, i, o3, cos2) ? 8u : 0u);
  const std::uint8_t* ns = near_smooth;
  for (std::ptrdiff_t i = i0; i < i1; ++i) {
    const unsigned ends_free =
        ((ns[i - o0] | ns[i + o0]) ? 0u : 1u) | ((ns[i - o1] | ns[i + o1]) ? 0u : 2u) |
        ((ns[i - o2] | ns[i + o2]) ? 0u : 4u) | ((ns[i - o3] | ns[i + o3]) ? 0u : 8u);
    hit[i] =
        static_cast<std::uint8_t>(bends[i - i0] & (near_block[i] ? 0u : ends_free));
  }
}

// The pre-test (preTestSpan) of one row's pixels [i0, i1), in spans of 32: a span
// whose pixels are all blocked (40–60 % of the spans on the mOSD frames lie in
// missing depth or beside depth edges) gets hit 0 without the arithmetic.
void
preTestRow(const float* x, const float* y, const float* z,
           const std::uint8_t* near_block, const std::uint8_t* near_smooth,
           std::uint8_t* hit, std::uint32_t* bends, std::ptrdiff_t i0,
           std::ptrdiff_t i1, float cos2, const std::ptrdiff_t off[4])
{
  constexpr std::ptrdiff_t kSpan = 32;
  constexpr std::uint64_t kAllOnes = 0x0101010101010101ull; // near_block is 0 or 1
  // Consecutive spans that are not all blocked run as one call (longer vector loops).
  std::ptrdiff_t run = i0;
  for (std::ptrdiff_t i = i0; i < i1; i += kSpan) {
    const std::ptrdiff_t end = std::min(i1, i + kSpan);
    if (end - i < kSpan)
      break;
    std::uint64_t all = kAllOnes;
    for (int q = 0; q < 4; ++q) {
      std::uint64_t word;
      std::memcpy(&word, near_block + i + 8 * q, 8);
      all &= word;
    }
    if (all != kAllOnes)
      continue;
    if (run < i)
      preTestSpan(x, y, z, near_block, near_smooth, hit, bends, run, i, cos2, off[0],
                  off[1], off[2], off[3]);
    std::memset(hit + i, 0, kSpan);
    run = end;
  }
  // The row's last run. Its pixels past a multiple of 16, or all of it when it is
  // shorter than 32, would go to the kernel's scalar remainder loop (about 16 times
  // slower a pixel): the run stops at a multiple of 16 and the row's last 32 pixels
  // are tested again, whole. Every pixel's result depends on that pixel alone, and a
  // blocked pixel's is 0, as the memset left it.
  const std::ptrdiff_t len = i1 - run, rest = len % 16;
  if (len <= 0)
    return;
  if (i1 - i0 < 32 || (rest == 0 && len >= 32)) {
    preTestSpan(x, y, z, near_block, near_smooth, hit, bends, run, i1, cos2, off[0],
                off[1], off[2], off[3]);
    return;
  }
  if (len >= 32)
    preTestSpan(x, y, z, near_block, near_smooth, hit, bends, run, i1 - rest, cos2,
                off[0], off[1], off[2], off[3]);
  preTestSpan(x, y, z, near_block, near_smooth, hit, bends, i1 - 32, i1, cos2, off[0],
              off[1], off[2], off[3]);
}

// The pre-test (preTestRow) of rows [v0, v1): of those, rows s..h-s-1, columns
// s..w-s-1 of ws.hit are written, and only those are read.
void
preTestBends(const Surface& sp, int w, int h, int s, float cos2,
             const std::ptrdiff_t off_s[4], int v0, int v1, Workspace& ws)
{
  std::vector<std::uint32_t> bends(static_cast<std::size_t>(w)); // preTestSpan's
  for (int v = std::max(s, v0); v < std::min(h - s, v1); ++v) {
    const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(v) * w;
    preTestRow(sp.x, sp.y, sp.z, ws.near_block.data(), ws.near_smooth.data(),
               ws.hit.data(), bends.data(), row + s, row + w - s, cos2, off_s);
  }
}

// Depth noise σ(z) (the sensor's model; triangulating sensors' grows with z²) at the
// three chord ends bends two chords of length L by about 2·atan(σ / L): at range the
// chords are longer but the noise grows faster, and flat surfaces show creases that are
// not there. A bend counts only beyond crease_noise_sigmas times that.
inline bool
aboveNoise(const Surface& sp, std::size_t i, std::ptrdiff_t off, float bend_cos,
           const EdgeParams& p)
{
  const std::size_t a = i - off;
  const float dx = sp.x[i] - sp.x[a], dy = sp.y[i] - sp.y[a], dz = sp.z[i] - sp.z[a];
  const float len = std::sqrt(dx * dx + dy * dy + dz * dz);
  const float sigma = p.noiseSigma(sp.z[i]) * p.crease_noise_sigmas;
  const float x = sigma / std::max(len, 1e-6f);
  const float c = std::max(-1.0f, std::min(1.0f, bend_cos));
  // acos(c) > 2·atan(x) exactly when c < cos(2·atan(x)) = (1 − x²) / (1 + x²). Away
  // from that bound (by 1e-5, where acosf's and atanf's errors of a few 1e-7 rad
  // cannot reach: |d acos / dc| >= 1) the cosine decides; next to it (or when the
  // bound is not finite) the angles are compared as they always were, so the result
  // is that of the angle test on every pixel.
  const float x2 = x * x;
  const float cos_floor = (1.0f - x2) / (1.0f + x2);
  if (x >= 0.0f && c < cos_floor - 1e-5f)
    return true;
  if (x >= 0.0f && c > cos_floor + 1e-5f)
    return false;
  return std::acos(c) > 2.0f * std::atan(x);
}

// acos on [-1, 1] within 5e-7 rad of std::acos (Abramowitz & Stegun 4.4.46, measured
// against acosf on every 5e-8 step and the 1e7 floats next to ±1), for deciding the
// scale tests below away from their bounds. Branch-free: it vectorizes.
inline float
fastAcos(float c)
{
  constexpr float kPoly[8] = {1.5707963050f,  -0.2145988016f, 0.0889789874f,
                              -0.0501743046f, 0.0308918810f,  -0.0170881256f,
                              0.0066700901f,  -0.0012624911f};
  const float x = std::fabs(c);
  float poly = kPoly[7];
  for (int k = 6; k >= 0; --k)
    poly = poly * x + kPoly[k];
  const float a = std::sqrt(1.0f - x) * poly;
  return c < 0.0f ? 3.14159265f - a : a;
}

// The scale tests compare bend angles. Where the fast angles differ from the bound by
// more than 1e-5 rad per unit of scale (20 times fastAcos's error plus the float
// rounding of the products) they decide; next to the bound the angles are computed
// as they always were, so every decision is that of std::acos.
// Wider: acos(c2) > ratio · acos(c) (the bend over twice the baseline grows too much).
inline bool
widerBendsMore(float c, float c2, float ratio)
{
  c = std::max(-1.0f, c);
  c2 = std::max(-1.0f, c2);
  const float d = fastAcos(c2) - ratio * fastAcos(c);
  const float tol = 1e-5f * (1.0f + std::fabs(ratio));
  if (d > tol)
    return true;
  if (d < -tol)
    return false;
  return std::acos(c2) > ratio * std::acos(c);
}

// Finer: acos(cf) · ratio · s / (2 s_fine) < acos(c) (the bend over the finer step
// shrinks too much).
inline bool
finerBendsLess(float c, float cf, float ratio, int s, int s_fine)
{
  c = std::max(-1.0f, c);
  cf = std::max(-1.0f, cf);
  const float k = ratio * static_cast<float>(s) / (2.0f * s_fine);
  const float d = fastAcos(cf) * k - fastAcos(c);
  const float tol = 1e-5f * (1.0f + std::fabs(k));
  if (d < -tol)
    return true;
  if (d > tol)
    return false;
  return std::acos(cf) * ratio * static_cast<float>(s) / (2.0f * s_fine) < std::acos(c);
}

// The pixel offsets of each direction k: one chord (s steps) and one step.
struct ChordOffsets {
  std::ptrdiff_t s[4], one[4];
};

// Where candidate i (at u, v, sharpest bend along k) may take the wider test: its chord
// ends 2s away lie in the frame, with unblocked smoothing windows. No branch (one
// mispredicted often on the mOSD frames): an end outside the frame reads pixel (u, v)
// instead, and the answer is false.
inline bool
wideUsable(int u, int v, int k, int w, int h, int s, const Workspace& ws)
{
  const int ua = u - 2 * s * kDuDir[k], va = v - 2 * s * kDvDir[k];
  const int ub = u + 2 * s * kDuDir[k], vb = v + 2 * s * kDvDir[k];
  const bool inside = (ua >= 0) & (ub >= 0) & (ua < w) & (ub < w) & (va >= 0) &
                      (vb >= 0) & (va < h) & (vb < h);
  const std::size_t a =
      static_cast<std::size_t>(inside ? va : v) * w + (inside ? ua : u);
  const std::size_t b =
      static_cast<std::size_t>(inside ? vb : v) * w + (inside ? ub : u);
  return inside & ((ws.near_smooth[a] | ws.near_smooth[b]) == 0);
}

// Candidates must be creases rather than smooth bends: a smooth surface (a cylinder
// near its silhouette) bends about twice as much over twice the baseline, a crease
// about as much. Candidate i's sharpest bend has cosine c (at most the low threshold)
// along direction k. Returns the bend over the finer step s/2 for a survivor, whose
// response peaks within a pixel (for localization), and 2 for a candidate dropped.
// The batch kernel (scaleBends) decides the same away from the bounds.
float
testScale(const Surface& sp, const EdgeParams& p, int w, int h, const ChordOffsets& off,
          std::size_t i, float c, int k, const Workspace& ws)
{
  const int s = p.crease_step_px;
  const int s_fine = std::max(1, s / 2);
  const int u = static_cast<int>(i % w), v = static_cast<int>(i / w);
  if (wideUsable(u, v, k, w, h, s, ws)) {
    bool cv;
    const float c2 = bendCos(sp, i, 2 * off.s[k], cv);
    if (c2 <= 1.0f && widerBendsMore(c, c2, p.crease_scale_ratio_max))
      return 2.0f;
  }
  bool cv;
  const float cf = bendCos(sp, i, static_cast<std::ptrdiff_t>(s_fine) * off.one[k], cv);
  // The same test at half the baseline, always available: a smooth bend halves.
  if (cf <= 1.0f && s_fine < s &&
      finerBendsLess(c, cf, p.crease_scale_ratio_max, s, s_fine))
    return 2.0f;
  return cf <= 1.0f ? cf : c;
}

// bendCos's arithmetic without its branches, in the same operations: the cosine (2
// when a chord has no length), the convexity and |a − p|².
inline float
bendOf(float px, float py, float pz, float ax, float ay, float az, float bx, float by,
       float bz, bool& convex, float& na_out)
{
  const float vax = px - ax, vay = py - ay, vaz = pz - az;
  const float vbx = bx - px, vby = by - py, vbz = bz - pz;
  const float na = vax * vax + vay * vay + vaz * vaz,
              nb = vbx * vbx + vby * vby + vbz * vbz;
  convex = ((vbx - vax) * px + (vby - vay) * py + (vbz - vaz) * pz) > 0.0f;
  na_out = na;
  const float c = (vax * vbx + vay * vby + vaz * vbz) / std::sqrt(na * nb);
  return ((na > 0.0f) & (nb > 0.0f)) ? c : 2.0f;
}

// bendOf's cosine before its select, and whether both chords have a length (as 0/1: a
// select on a bool here would not vectorize).
inline float
bendRaw(float px, float py, float pz, float ax, float ay, float az, float bx, float by,
        float bz, unsigned& ok)
{
  const float vax = px - ax, vay = py - ay, vaz = pz - az;
  const float vbx = bx - px, vby = by - py, vbz = bz - pz;
  const float na = vax * vax + vay * vay + vaz * vaz,
              nb = vbx * vbx + vby * vby + vbz * vbz;
  ok = static_cast<unsigned>(na > 0.0f) & static_cast<unsigned>(nb > 0.0f);
  return (vax * vbx + vay * vby + vaz * vbz) / std::sqrt(na * nb);
}

// The noise model's terms of aboveNoise, for the batch kernel.
struct NoiseBound {
  float sigma_const, sigma_quad, sigmas;
};

// The first tests of the n pixels of a row span (x, y, z and hit point at its first
// pixel; the chord ends lie o_k away): the sharpest bend among each pixel's pre-tested
// directions, the bits of hit (bendCos; the first of equal ones, in direction order),
// and code 1 when it reaches cos_low and stands out of the noise, 0 when it does not
// (and for a pixel without a pre-tested direction), 2 when it lies within 1e-5 of
// aboveNoise's bound or that bound is not finite (aboveNoise decides those). Every
// pixel of the span is computed, the ones without a hit too (their code is 0): the
// loads are then contiguous and the loop vectorizes, where gathering the hits' chord
// ends into a batch took more time than the arithmetic (test57 has 19 k hits, 2.8
// span pixels a hit).
EDGEGRASP_ROW_KERNEL void
bestBendsSpan(const float* __restrict x, const float* __restrict y,
              const float* __restrict z, const std::int32_t* __restrict hit,
              std::ptrdiff_t n, std::ptrdiff_t o0, std::ptrdiff_t o1, std::ptrdiff_t o2,
              std::ptrdiff_t o3, float cos_low, NoiseBound nbd,
              float* __restrict best_cos, std::uint32_t* __restrict info)
{
  const bool noise = nbd.sigmas > 0.0f;
  for (std::ptrdiff_t j = 0; j < n; ++j) {
    const float px = x[j], py = y[j], pz = z[j];
    const int dirs = hit[j];
    float best = 2.0f, na_best = 0.0f;
    unsigned k_best = 0, cv_best = 0;
    // Direction k, its chord ends o away (written out four times: a loop over the
    // offsets would not vectorize).
    const auto consider = [&](std::ptrdiff_t o, unsigned k) {
      bool cv;
      float na;
      const std::ptrdiff_t a = j - o, b = j + o;
      const float c = bendOf(px, py, pz, x[a], y[a], z[a], x[b], y[b], z[b], cv, na);
      // The bit as a float: a byte-wide condition beside float ones would not
      // vectorize.
      const float on = static_cast<float>((dirs >> k) & 1);
      const bool take = (on > 0.5f) & (c < best);
      best = take ? c : best;
      k_best = take ? k : k_best;
      cv_best = take ? static_cast<unsigned>(cv) : cv_best;
      na_best = take ? na : na_best;
    };
    consider(o0, 0);
    consider(o1, 1);
    consider(o2, 2);
    consider(o3, 3);
    // aboveNoise's bound, in its operations (its chord is p − a, of length √na).
    const float len = std::sqrt(na_best);
    const float sigma = (nbd.sigma_const + nbd.sigma_quad * pz * pz) * nbd.sigmas;
    const float xr = sigma / (len < 1e-6f ? 1e-6f : len);
    const float c_hi = best < 1.0f ? best : 1.0f;
    const float c = -1.0f < c_hi ? c_hi : -1.0f;
    const float x2 = xr * xr;
    const float cos_floor = (1.0f - x2) / (1.0f + x2);
    const unsigned above = (xr >= 0.0f) & (c < cos_floor - 1e-5f);
    const unsigned below = (xr >= 0.0f) & (c > cos_floor + 1e-5f);
    const unsigned noise_code = noise ? (above | ((1u - above - below) << 1)) : 1u;
    best_cos[j] = best;
    info[j] = (static_cast<unsigned>(best <= cos_low) * noise_code) | (k_best << 2) |
              (cv_best << 4);
  }
}

// The scale tests take candidates kChunk at a time, their chord ends copied into one
// array per coordinate (so that the kernel's loads are contiguous: it then vectorizes
// without gathers) in a block that stays in L1.
constexpr int kChunk = 64;

// A chunk's points for the scale tests: p, the ends of the wider chords (p itself when
// the wider test is unusable: the chord then has no length), of the finer ones, and
// the sharpest bend's cosine c.
struct ScaleChunk {
  float p[3][kChunk], a2[3][kChunk], b2[3][kChunk], af[3][kChunk], bf[3][kChunk];
  float c[kChunk];
};

// testScale's tests of a chunk's n candidates: code 1 and the fine cosine when they
// keep a candidate, code 0 and fine 2 when they drop it, code 2 (fine 2) when an angle
// lies within the tolerance of its bound (testScale decides those). ratio is
// crease_scale_ratio_max; k_fine the finer test's scale, when there is one (has_fine:
// s_fine < s).
EDGEGRASP_ROW_KERNEL void
scaleBends(const ScaleChunk* __restrict ch, int n, float ratio, bool has_fine,
           float k_fine, float* __restrict fine, std::uint32_t* __restrict code)
{
  const float tol_wide = 1e-5f * (1.0f + std::fabs(ratio));
  const float tol_fine = 1e-5f * (1.0f + std::fabs(k_fine));
  for (int j = 0; j < n; ++j) {
    const float px = ch->p[0][j], py = ch->p[1][j], pz = ch->p[2][j];
    // bendCos's cosines (raw: valid where ok2, okf; bendCos returns 2 elsewhere).
    unsigned ok2, okf;
    const float c2 = bendRaw(px, py, pz, ch->a2[0][j], ch->a2[1][j], ch->a2[2][j],
                             ch->b2[0][j], ch->b2[1][j], ch->b2[2][j], ok2);
    const float cf = bendRaw(px, py, pz, ch->af[0][j], ch->af[1][j], ch->af[2][j],
                             ch->bf[0][j], ch->bf[1][j], ch->bf[2][j], okf);
    const float c = ch->c[j];
    const float cc = -1.0f < c ? c : -1.0f;
    const float acos_c = fastAcos(cc);
    const float c2c = -1.0f < c2 ? c2 : -1.0f;
    const float d_wide = fastAcos(c2c) - ratio * acos_c;
    const float cfc = -1.0f < cf ? cf : -1.0f;
    const float d_fine = fastAcos(cfc) * k_fine - acos_c;
    // Each test drops, passes or (neither, NaN included) is undecided; 0/1 values in
    // unsigned arithmetic (bool negations would not vectorize).
    const unsigned fine_real = okf & static_cast<unsigned>(cf <= 1.0f);
    const unsigned wide_on = ok2 & static_cast<unsigned>(c2 <= 1.0f);
    const unsigned fine_on = static_cast<unsigned>(has_fine) & fine_real;
    const unsigned wide_drop_raw = d_wide > tol_wide;
    const unsigned wide_pass = d_wide < -tol_wide;
    const unsigned fine_drop_raw = d_fine < -tol_fine;
    const unsigned fine_pass = d_fine > tol_fine;
    const unsigned wide_drop = wide_on & wide_drop_raw;
    const unsigned wide_near = wide_on & (1u - wide_drop_raw - wide_pass);
    const unsigned fine_drop = fine_on & fine_drop_raw;
    const unsigned fine_near = fine_on & (1u - fine_drop_raw - fine_pass);
    // Dropped by the wider test; else undecided by either (the finer one is not reached
    // when the wider one drops).
    const unsigned near = (1u - wide_drop) & (wide_near | fine_near);
    const unsigned keep = (1u - wide_drop - wide_near) & (1u - fine_drop - fine_near);
    // 2 for a candidate dropped (code 0), so that the caller needs no branch on it.
    fine[j] = keep ? (fine_real ? cf : c) : 2.0f;
    code[j] = keep | (near << 1);
  }
}

// Copies point i's coordinates into column j of a chunk's rows dst[0..2].
inline void
putPoint(const float* __restrict x, const float* __restrict y,
         const float* __restrict z, std::size_t i, float (*__restrict dst)[kChunk],
         int j)
{
  dst[0][j] = x[i];
  dst[1][j] = y[i];
  dst[2][j] = z[i];
}

// A survivor of the first tests: the pixel, its sharpest bend's direction k and
// convexity, and its finer bend, the crease it stands for; appended to `found` and
// recorded in ws (the arrays suppression and the trace read).
inline void
keepCandidate(std::size_t i, float c, int k, bool convex, float fine,
              std::vector<std::size_t>& found, Workspace& ws)
{
  found.push_back(i);
  ws.bend_cos[i] = c;
  ws.bend_dir[i] = static_cast<std::uint8_t>(k);
  ws.convex[i] = convex;
  ws.fine_cos[i] = fine;
}

// The candidates that passed the first tests, on their way through the scale tests a
// chunk at a time (scaleBends; testScale next to a bound).
struct ScaleBatch {
  ScaleChunk in;
  std::size_t px[kChunk];
  std::uint8_t dir[kChunk], convex[kChunk];
  float fine[kChunk];
  std::uint32_t code[kChunk]; // 32-bit: a byte-wide code would not vectorize
  int n = 0;
};

// The scale tests of the batch's candidates; the survivors are kept, in the batch's
// order, as keepCandidate keeps them. Without a branch on the outcome (about 40 % of
// the candidates survive, so it was mispredicted often): a dropped candidate's values
// are written to index `sink` of the arrays (past the frame's pixels, one per band, a
// cache line apart; stores to the frame's missed the cache often), its index past
// found's end.
void
flushScaleTests(const Surface& sp, int w, int h, const EdgeParams& p,
                const ChordOffsets& off, std::size_t sink, ScaleBatch& sb,
                std::vector<std::size_t>& found, Workspace& ws)
{
  const int s = p.crease_step_px;
  const int s_fine = std::max(1, s / 2);
  const float k_fine =
      p.crease_scale_ratio_max * static_cast<float>(s) / (2.0f * s_fine);
  scaleBends(&sb.in, sb.n, p.crease_scale_ratio_max, s_fine < s, k_fine, sb.fine,
             sb.code);
  std::size_t n = found.size();
  found.resize(n + static_cast<std::size_t>(sb.n));
  std::size_t* out = found.data();
  float* bend_cos = ws.bend_cos.data();
  float* fine_cos = ws.fine_cos.data();
  std::uint8_t* bend_dir = ws.bend_dir.data();
  std::uint8_t* convex = ws.convex.data();
  for (int q = 0; q < sb.n; ++q) {
    const std::size_t i = sb.px[q];
    const float c = sb.in.c[q];
    const int k = sb.dir[q];
    const std::uint32_t code = sb.code[q];
    float fine = sb.fine[q]; // 2 when dropped
    if (code == 2)           // rare: a bend within the tolerance of its bound
      fine = testScale(sp, p, w, h, off, i, c, k, ws);
    const std::size_t keep = fine <= 1.0f;
    out[n] = i;
    n += keep;
    // i when kept, else the sink (masks: GCC made a select here a branch).
    const std::size_t at = sink ^ ((i ^ sink) & (std::size_t{0} - keep));
    bend_cos[at] = c;
    fine_cos[at] = fine;
    bend_dir[at] = static_cast<std::uint8_t>(k);
    convex[at] = sb.convex[q] != 0;
  }
  found.resize(n);
  sb.n = 0;
}

// One row's pre-test bits and first-test results (bestBendsSpan's), by column.
struct RowBends {
  std::vector<std::int32_t> hit; // widened (see bestBendsOf)
  std::vector<float> cos;
  std::vector<std::uint32_t> info;
};

// The span [u0, u1) of row `row` through bestBendsSpan, its results at [u0, u1) of the
// row buffers.
inline void
bestBendsOf(const Surface& sp, const std::uint8_t* hit, std::size_t row, int u0, int u1,
            const std::ptrdiff_t o[4], float cos_low, NoiseBound nbd, RowBends& rb)
{
  const std::size_t i = row + u0;
  // 32-bit: with a byte among its inputs, GCC vectorizes the kernel 64 pixels a
  // vector step (AVX-512), longer than most spans, which then ran scalar.
  for (int u = u0; u < u1; ++u)
    rb.hit[static_cast<std::size_t>(u)] = hit[row + u];
  bestBendsSpan(sp.x + i, sp.y + i, sp.z + i, rb.hit.data() + u0, u1 - u0, o[0], o[1],
                o[2], o[3], cos_low, nbd, rb.cos.data() + u0, rb.info.data() + u0);
}

// For each 8-bit mask, the positions of its set bits in ascending order, one per
// 4-bit nibble from the lowest.
struct SetBitPositions {
  std::uint32_t at[256];
};
constexpr SetBitPositions
setBitPositions()
{
  SetBitPositions t{};
  for (unsigned m = 0; m < 256; ++m) {
    unsigned n = 0;
    for (unsigned b = 0; b < 8; ++b)
      if (m & (1u << b))
        t.at[m] |= b << (4 * n++);
  }
  return t;
}
constexpr SetBitPositions kSetBitPositions = setBitPositions();

// The first tests (bestBendsOf) of row `row`'s columns [s, u_end) that lie in a span of
// kSpan holding a pre-tested pixel: consecutive spans as one call. A last span shorter
// than kSpan is the row's last kSpan pixels instead (a vector loop's scalar remainder
// is many times slower a pixel; every result depends on its own pixel alone, so a pixel
// computed twice gets the same). The spans' first columns are written to `spans`, in
// order, and counted.
constexpr int kSpan = 16;

int
bestBendsOfRow(const Surface& sp, const std::uint8_t* hit, std::size_t row, int s,
               int u_end, const std::ptrdiff_t o[4], float cos_low, NoiseBound nbd,
               RowBends& rb, int* spans)
{
  int run = -1, n = 0;
  for (int u = s; u < u_end; u += kSpan) {
    const int e = std::min(u_end, u + kSpan);
    bool any = false;
    if (e - u == kSpan) {
      std::uint64_t a, b;
      std::memcpy(&a, hit + row + u, 8);
      std::memcpy(&b, hit + row + u + 8, 8);
      any = (a | b) != 0;
    }
    else {
      for (int q = u; q < e; ++q)
        any |= hit[row + q] != 0;
    }
    if (any) {
      spans[n++] = u;
      if (run < 0)
        run = u;
      if (e - u < kSpan) {
        // The row's short last span.
        if (run < u)
          bestBendsOf(sp, hit, row, run, u, o, cos_low, nbd, rb);
        bestBendsOf(sp, hit, row, std::max(s, u_end - kSpan), u_end, o, cos_low, nbd,
                    rb);
        run = -1;
      }
    }
    else if (run >= 0) {
      bestBendsOf(sp, hit, row, run, u, o, cos_low, nbd, rb);
      run = -1;
    }
  }
  if (run >= 0)
    bestBendsOf(sp, hit, row, run, u_end, o, cos_low, nbd, rb);
  return n;
}

// Every unblocked pixel of rows [v0, v1) whose sharpest bend over step s reaches the
// low threshold and stands out of the noise is a crease candidate; those that pass
// the scale tests too are appended to `found` (in row order) and recorded in ws. A
// row's pre-tested pixels take the first tests in spans of 16 pixels that hold any
// (bestBendsOfRow), the survivors the scale tests a chunk at a time; only those spans
// are searched for them.
void
testCandidates(const Surface& sp, int w, int h, float cos_low, const EdgeParams& p,
               const ChordOffsets& off, int v0, int v1, std::size_t sink,
               std::vector<std::size_t>& found, Workspace& ws)
{
  const int s = p.crease_step_px;
  found.clear();
  const std::uint8_t* hit = ws.hit.data();
  const NoiseBound nbd{p.noise_sigma_const_m, p.noise_sigma_quad_m,
                       p.crease_noise_sigmas};
  const int s_fine = std::max(1, s / 2);
  RowBends rb;
  rb.cos.resize(static_cast<std::size_t>(w));
  rb.hit.resize(static_cast<std::size_t>(w));
  rb.info.resize(static_cast<std::size_t>(w));
  std::vector<int> spans(static_cast<std::size_t>(w / kSpan + 1));
  std::vector<int> cols(static_cast<std::size_t>(w) + 8); // 8 written past the last
  ScaleBatch sb;
  // Local copies: the batch's stores could otherwise alias them, and they would be
  // reloaded for every pixel.
  const float *x = sp.x, *y = sp.y, *z = sp.z;
  const std::ptrdiff_t o[4] = {off.s[0], off.s[1], off.s[2], off.s[3]};
  // wideUsable's test with its terms worked out once for each direction: the wider
  // chord's ends 2s away lie in the frame when u (for a direction with a step along
  // the row) and v (with one across) lie at least 2s inside it; the chords' offsets.
  std::ptrdiff_t o2k[4], ofk[4];
  int u_lo[4], u_hi[4], v_lo[4], v_hi[4];
  for (int k = 0; k < 4; ++k) {
    o2k[k] = 2 * off.s[k];
    ofk[k] = static_cast<std::ptrdiff_t>(s_fine) * off.one[k];
    u_lo[k] = kDuDir[k] ? 2 * s : 0;
    u_hi[k] = kDuDir[k] ? w - 2 * s : w;
    v_lo[k] = kDvDir[k] ? 2 * s : 0;
    v_hi[k] = kDvDir[k] ? h - 2 * s : h;
  }
  const std::uint8_t* ns = ws.near_smooth.data();
  const auto candidate = [&](std::size_t i, int u, int v) {
    const unsigned info = rb.info[static_cast<std::size_t>(u)];
    const unsigned code = info & 3u;
    if (code == 0)
      return;
    const float c = rb.cos[static_cast<std::size_t>(u)];
    const int k = static_cast<int>((info >> 2) & 3u);
    if (code == 2 && !aboveNoise(sp, i, off.s[k], c, p))
      return;
    // wideUsable(u, v, k, w, h, s, ws), without a branch: an end outside the frame
    // reads pixel i instead, and the answer is false.
    const bool inside = (u >= u_lo[k]) & (u < u_hi[k]) & (v >= v_lo[k]) & (v < v_hi[k]);
    const std::ptrdiff_t d = o2k[k] & -static_cast<std::ptrdiff_t>(inside);
    const bool usable = inside & ((ns[i - d] | ns[i + d]) == 0);
    const std::ptrdiff_t o2 = o2k[k] & -static_cast<std::ptrdiff_t>(usable);
    const std::ptrdiff_t of = ofk[k];
    const int m = sb.n;
    putPoint(x, y, z, i, sb.in.p, m);
    putPoint(x, y, z, i - o2, sb.in.a2, m);
    putPoint(x, y, z, i + o2, sb.in.b2, m);
    putPoint(x, y, z, i - of, sb.in.af, m);
    putPoint(x, y, z, i + of, sb.in.bf, m);
    sb.in.c[m] = c;
    sb.px[m] = i;
    sb.dir[m] = static_cast<std::uint8_t>(k);
    sb.convex[m] = static_cast<std::uint8_t>(info >> 4);
    if (++sb.n == kChunk)
      flushScaleTests(sp, w, h, p, off, sink, sb, found, ws);
  };
  for (int v = std::max(s, v0); v < std::min(h - s, v1); ++v) {
    const std::size_t row = static_cast<std::size_t>(v) * w;
    const int u_end = w - s;
    const int n_spans =
        bestBendsOfRow(sp, hit, row, s, u_end, o, cos_low, nbd, rb, spans.data());
    // The row's pre-tested columns, listed without a branch on each (a loop over a
    // word's set bits ended at a different count each time, mispredicted): eight
    // columns are written for each word, of which as many are kept as it has hits.
    int n_cols = 0;
    for (int j = 0; j < n_spans; ++j) {
      const int e = std::min(u_end, spans[static_cast<std::size_t>(j)] + kSpan);
      int u = spans[static_cast<std::size_t>(j)];
      for (; u + 8 <= e; u += 8) {
        std::uint64_t word;
        std::memcpy(&word, hit + row + u, 8);
        const unsigned m = nonzeroBytes(word);
        const std::uint32_t at = kSetBitPositions.at[m];
        int* c = cols.data() + n_cols;
        for (int q = 0; q < 8; ++q)
          c[q] = u + static_cast<int>((at >> (4 * q)) & 7u);
        n_cols += __builtin_popcount(m);
      }
      for (; u < e; ++u) {
        cols[static_cast<std::size_t>(n_cols)] = u;
        n_cols += hit[row + u] != 0;
      }
    }
    for (int q = 0; q < n_cols; ++q) {
      const int u = cols[static_cast<std::size_t>(q)];
      candidate(row + u, u, v);
    }
  }
  if (sb.n > 0)
    flushScaleTests(sp, w, h, p, off, sink, sb, found, ws);
}

// testCandidates's reference (CreaseTests::OneByOne): each pre-tested pixel through
// the scalar tests, bendCos, aboveNoise and testScale.
void
testCandidatesOneByOne(const Surface& sp, int w, int h, float cos_low,
                       const EdgeParams& p, const ChordOffsets& off, int v0, int v1,
                       std::vector<std::size_t>& found, Workspace& ws)
{
  const int s = p.crease_step_px;
  found.clear();
  for (int v = std::max(s, v0); v < std::min(h - s, v1); ++v)
    for (int u = s; u < w - s; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const unsigned dirs = ws.hit[i];
      if (!dirs)
        continue;
      float best = 2.0f;
      int best_k = 0;
      bool best_convex = false;
      for (int k = 0; k < 4; ++k) {
        if (!(dirs & (1u << k)))
          continue;
        bool cv = false;
        const float c = bendCos(sp, i, off.s[k], cv);
        if (c < best) {
          best = c;
          best_k = k;
          best_convex = cv;
        }
      }
      if (best > cos_low)
        continue;
      if (p.crease_noise_sigmas > 0.0f && !aboveNoise(sp, i, off.s[best_k], best, p))
        continue;
      const float fine = testScale(sp, p, w, h, off, i, best, best_k, ws);
      if (fine <= 1.0f)
        keepCandidate(i, best, best_k, best_convex, fine, found, ws);
    }
}
// Non-maximum suppression across the crease, on the given candidates (their fine_cos
// and their neighbours' final; the candidates' are at most 1, every other pixel's 2):
// ws.cand 1 weak, 2 strong (bend beyond crease_angle_deg), the strong ones appended to
// `seeds` in order.
void
suppress(float cos_high, const std::ptrdiff_t off_1[4],
         const std::vector<std::size_t>& candidates, std::vector<std::size_t>& seeds,
         Workspace& ws)
{
  // Without a branch on the outcomes (each went either way often): a candidate that is
  // not a local minimum gets cand 0, the value it holds, and every index is written
  // past the seeds' end.
  seeds.resize(candidates.size());
  std::size_t n = 0;
  const float* fine_cos = ws.fine_cos.data();
  for (const std::size_t i : candidates) {
    const float c = fine_cos[i];
    const std::ptrdiff_t off = off_1[ws.bend_dir[i]];
    const unsigned peak = (c <= fine_cos[i + off]) & (c < fine_cos[i - off]);
    const unsigned strong = ws.bend_cos[i] <= cos_high;
    ws.cand[i] = static_cast<std::uint8_t>(peak * (1u + strong));
    seeds[n] = i;
    n += peak & strong;
  }
  seeds.resize(n);
}

// Hysteresis from the strong pixels in ws.stack through 8-connected weak ones: the
// labels are those of every candidate connected to a seed, whatever the seeds' order.
// Every pixel on the stack is a candidate, at least crease_step_px >= 1 pixels inside
// the frame, so its 8 neighbours lie in the frame: they are index offsets, no row and
// column needed.
void
trace(int w, std::vector<std::uint32_t>& labels, Workspace& ws)
{
  std::ptrdiff_t off8[8];
  for (int k = 0; k < 8; ++k)
    off8[k] = static_cast<std::ptrdiff_t>(kDv8[k]) * w + kDu8[k];
  std::vector<std::size_t>& stack = ws.stack;
  while (!stack.empty()) {
    const std::size_t i = stack.back();
    stack.pop_back();
    labels[i] |= ws.convex[i] ? EDGE_CD_CONVEX : EDGE_CD_CONCAVE;
    for (int k = 0; k < 8; ++k) {
      const std::size_t j = i + off8[k];
      if (ws.cand[j] == 1) {
        ws.cand[j] = 2;
        stack.push_back(j);
      }
    }
  }
}

} // namespace

void
labelCreases(const OrganizedXYZ& xyz, const EdgeParams& p,
             const std::vector<std::uint8_t>& valid, std::vector<std::uint32_t>& labels,
             Workspace& ws, CreaseTests tests)
{
  const int w = xyz.width, h = xyz.height;
  const std::size_t n = xyz.size();
  const int s = p.crease_step_px, r = p.smooth_radius_px;
  const Bands bands = bandsFor(p, h);
  markBlocked(valid, labels, w, h, s, r, bands, ws);
  smoothSurface(xyz, valid, r, bands, ws);
  // bend_cos, fine_cos and cand are kept at their defaults between calls: only the
  // crease candidates and the sinks are written, and they are reset at the end (saves
  // ~4 MB of memset a frame). Past the frame's pixels, one sink a band, kSinkStride
  // apart so that no two bands' share a cache line (see flushScaleTests). Both sizes
  // are tested: another frame size and band count can give the same n_sink.
  constexpr std::size_t kSinkStride = 64;
  const std::size_t n_sink = n + kSinkStride * static_cast<std::size_t>(bands.count);
  if (ws.bend_cos.size() != n_sink || ws.cand.size() != n) {
    ws.bend_cos.assign(n_sink, 2.0f);
    ws.fine_cos.assign(n_sink, 2.0f);
    ws.cand.assign(n, 0);
  }
  ws.bend_dir.resize(n_sink);
  ws.convex.resize(n_sink);
  ws.hit.resize(n);
  if (ws.band_px.size() < static_cast<std::size_t>(bands.count))
    ws.band_px.resize(static_cast<std::size_t>(bands.count));
  if (ws.band_seeds.size() < static_cast<std::size_t>(bands.count))
    ws.band_seeds.resize(static_cast<std::size_t>(bands.count));
  // Pixel offsets of one chord (s steps) and of one step along each direction.
  ChordOffsets off;
  for (int k = 0; k < 4; ++k) {
    off.s[k] = static_cast<std::ptrdiff_t>(kDvDir[k]) * s * w + kDuDir[k] * s;
    off.one[k] = static_cast<std::ptrdiff_t>(kDvDir[k]) * w + kDuDir[k];
  }
  const float deg = 3.14159265f / 180.0f;
  const float cos_high = std::cos(p.crease_angle_deg * deg);
  const float cos_low = std::cos(p.crease_low_angle_deg * deg);
  // The pre-test's squared cosine bound (preTestSpan): the threshold raised by 1e-4 of
  // itself plus 1e-5 (far beyond the few 1e-7 by which the rounded cosines can differ),
  // squared. At or below a threshold of 0 the sign test alone would decide, so every
  // direction passes the squared one.
  const float cos_loose = cos_low * (1.0f + 1e-4f) + 1e-5f;
  const float cos2 =
      cos_low > 0.0f ? cos_loose * cos_loose : std::numeric_limits<float>::max();
  const Surface sp{ws.sx.data(), ws.sy.data(), ws.zs.data()};
  // Each band finds and scale-tests the candidates of its rows (every write is to the
  // band's own pixels); suppression reads the neighbours' fine bends, so it waits for
  // all bands; the trace runs alone from the seeds in row order.
  forEachBand(h, bands, [&](int v0, int v1, int band) {
    withBandList(ws.band_px, band, [&](std::vector<std::size_t>& mine) {
      preTestBends(sp, w, h, s, cos2, off.s, v0, v1, ws);
      if (tests == CreaseTests::Batch)
        testCandidates(sp, w, h, cos_low, p, off, v0, v1,
                       n + kSinkStride * static_cast<std::size_t>(band), mine, ws);
      else
        testCandidatesOneByOne(sp, w, h, cos_low, p, off, v0, v1, mine, ws);
    });
  });
  forEachBand(h, bands, [&](int, int, int band) {
    withBandList(ws.band_seeds, band, [&](std::vector<std::size_t>& seeds) {
      suppress(cos_high, off.one, ws.band_px[static_cast<std::size_t>(band)], seeds,
               ws);
    });
  });
  joinBands(ws.band_px, bands.count, ws.crease_px);
  joinBands(ws.band_seeds, bands.count, ws.stack);
  trace(w, labels, ws);
  for (const std::size_t i : ws.crease_px) {
    ws.bend_cos[i] = 2.0f;
    ws.fine_cos[i] = 2.0f;
    ws.cand[i] = 0;
  }
  std::fill(ws.bend_cos.begin() + static_cast<std::ptrdiff_t>(n), ws.bend_cos.end(),
            2.0f);
  std::fill(ws.fine_cos.begin() + static_cast<std::ptrdiff_t>(n), ws.fine_cos.end(),
            2.0f);
}

} // namespace detail
} // namespace filters
} // namespace edgegrasp
