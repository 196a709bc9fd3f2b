/**
 * \file edge_stages.h
 * \brief Internal: the stages labelEdges() runs, in order, and the scratch buffers and
 * image helpers they share. Declared here so tests can run one stage on a hand-built
 * frame; applications call labelEdges() (edge_params.h) instead.
 *
 * Every stage works on the same row-major frame of width x height pixels. Buffers
 * documented as "kept zero between calls" must be all zero (or of another size) on
 * entry and are left all zero on return: resetting only the pixels a stage touched is
 * what keeps a frame free of full-frame clears.
 */
#pragma once

#include <edgegrasp/filters/detail/bands.h>
#include <edgegrasp/filters/detail/simd.h>
#include <edgegrasp/filters/edge_params.h>
#include <edgegrasp/filters/organized_xyz.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace edgegrasp {
namespace filters {
namespace detail {

/** 8-neighbour offsets, in (du, dv), by increasing angle atan2(dv, du) from +u. */
inline constexpr int kDu8[8] = {1, 1, 0, -1, -1, -1, 0, 1};
inline constexpr int kDv8[8] = {0, 1, 1, 1, 0, -1, -1, -1};
/** 4-neighbour offsets: right, down, left, up. Bit k of a shadow mask is direction k.
 */
inline constexpr int kDu4[4] = {1, 0, -1, 0};
inline constexpr int kDv4[4] = {0, 1, 0, -1};

/** Smallest depth step (m) that counts as a discontinuity at depth z: PCL's
 * scale-aware jump test. */
inline float
jumpThreshold(float z, const EdgeParams& p)
{
  return p.jumpThreshold(z);
}

/** Scratch buffers reused across calls on one thread: a 640x480 frame needs about 10 MB
 * of them, and allocating (and page-faulting) that on every frame cost as much as the
 * work. shadow_dirs, cand (0) and bend_cos, fine_cos (2.0) are kept at those
 * values between calls; the rest is overwritten before it is read. */
struct Workspace {
  std::vector<std::uint8_t> valid, near_block, near_smooth, bend_dir, convex, cand,
      shadow_dirs, hit;
  std::vector<std::size_t> edge_px, crease_px, dd_px;
  std::vector<float> zs, tmpf, bend_cos, fine_cos, sx, sy;
  std::vector<std::size_t> stack, comp;
  /** Bit masks, (w + 63) / 64 words a row (dilateBits, and the component removal's
   * unvisited pixels). */
  std::vector<std::uint64_t> bits, bits_tmp;
  /** Per band of rows (forEachBand): pixel lists gathered in row order, joined in band
   * order so that every list equals the one-thread list. */
  std::vector<std::vector<std::size_t>> band_px, band_seeds;
};

/** The calling thread's Workspace, the one labelEdges() uses. */
Workspace&
workspace();

/** The row and column of pixel indices met in index order, without a division per
 * pixel: at(i) moves the row forward from the last index (an index behind the last one,
 * or rows ahead, is divided). Any order gives the right answer. */
class RowCursor {
public:
  explicit RowCursor(std::size_t width) : w_(width) {}
  void
  at(std::size_t i)
  {
    if (i < start_ || i - start_ >= 8 * w_) {
      row_ = i / w_;
      start_ = row_ * w_;
    }
    while (i - start_ >= w_) {
      ++row_;
      start_ += w_;
    }
    col_ = i - start_;
  }
  std::size_t
  row() const
  {
    return row_;
  }
  std::size_t
  col() const
  {
    return col_;
  }

private:
  std::size_t w_, row_ = 0, start_ = 0, col_ = 0;
};

/** Words of one row of a bit mask w pixels wide: bit b of word j is pixel 64·j + b. */
inline int
bitWords(int w)
{
  return (w + 63) / 64;
}

/** The n <= 64 bytes at p, each 0 or 1, as the bits of one word (bit b = byte b): eight
 * bytes at a time, gathered by one multiplication (each byte's bit lands in the top
 * byte, at its own place, without carries). */
inline std::uint64_t
packBytes(const std::uint8_t* p, int n)
{
  std::uint64_t word = 0;
  int b = 0;
  for (; b + 8 <= n; b += 8) {
    std::uint64_t x = 0;
    for (int k = 0; k < 8; ++k) // one load on little-endian machines
      x |= static_cast<std::uint64_t>(p[b + k]) << (8 * k);
    word |= ((x * 0x0102040810204080ull) >> 56) << b;
  }
  for (; b < n; ++b)
    word |= static_cast<std::uint64_t>(p[b] & 1u) << b;
  return word;
}

/** codes[k] = labels[k] & mask for k < n (mask within the low byte, EDGE_TYPE_MASK):
 * a vectorized row kernel. Returns how many codes are not 0. */
std::size_t
flagCodes(const std::uint32_t* labels, std::uint32_t mask, std::uint8_t* codes,
          std::size_t n);

/** fn(i, code) for every i in [i0, i1), in order, whose code labels[i] & mask (mask
 * within the low byte) is not 0: the labels are coded chunk by chunk (flagCodes), and
 * the (few) non-zero codes found eight bytes at a time. */
template <class Fn>
void
forEachFlagged(const std::uint32_t* labels, std::size_t i0, std::size_t i1,
               std::uint32_t mask, Fn&& fn)
{
  constexpr std::size_t kChunk = 2048;
  alignas(64) std::uint8_t codes[kChunk];
  for (std::size_t c = i0; c < i1; c += kChunk) {
    const std::size_t m = std::min(kChunk, i1 - c);
    if (flagCodes(labels + c, mask, codes, m) == 0)
      continue;
    std::size_t k = 0;
    for (; k + 8 <= m; k += 8) {
      std::uint64_t word;
      std::memcpy(&word, codes + k, 8);
      while (word) { // the lowest non-zero byte is the next code
        const unsigned b = static_cast<unsigned>(__builtin_ctzll(word)) >> 3;
        fn(c + k + b, codes[k + b]);
        word &= ~(std::uint64_t{0xFF} << (8 * b));
      }
    }
    for (; k < m; ++k)
      if (codes[k])
        fn(c + k, codes[k]);
  }
}

/** Appends to `out`, in order, every index i in [i0, i1) with labels[i] & mask (mask
 * within the low byte; forEachFlagged). */
void
appendFlagged(const std::uint32_t* labels, std::size_t i0, std::size_t i1,
              std::uint32_t mask, std::vector<std::size_t>& out);

/** The low n <= 64 bits of word as n bytes 0 or 1 at d (byte b = bit b). */
void
unpackBits(std::uint64_t word, std::uint8_t* d, int n);

/** Bit b of the result is set when byte b of `word` (from the lowest address, as it was
 * loaded from memory) is not 0: a row's nonzero bytes found eight at a time, without a
 * branch on each. */
inline unsigned
nonzeroBytes(std::uint64_t word)
{
  std::uint64_t m;
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
  m = __builtin_bswap64(word);
#else
  m = word;
#endif
  // The high bit of each nonzero byte, moved to the byte's low bit; the multiply then
  // gathers the eight bits into the top byte (no carries: one bit each).
  constexpr std::uint64_t kLow7 = 0x7f7f7f7f7f7f7f7full;
  m = ((((m & kLow7) + kLow7) | m) & ~kLow7) >> 7;
  return static_cast<unsigned>((m * 0x0102040810204080ull) >> 56);
}

/** "Any set within Chebyshev radius r" (a (2r+1)² window, cut by the frame's border)
 * of a bit mask (bitWords(w) words a row, no bit set beyond w), written as 0/1 bytes
 * in `out`: separable whole-word shifts and ORs, over `bands` bands of rows (the same
 * bytes for any number). Uses ws.bits_tmp. */
void
dilateBits(const std::vector<std::uint64_t>& in, int w, int h, int r,
           std::vector<std::uint8_t>& out, Workspace& ws, const Bands& bands = {});

/** Box mean of depth over a (2r+1)² window; invalid pixels count as 0, so only windows
 * free of missing depth are exact (the crease stage reads no others). r <= 0 copies z.
 * Valid depths are > 0 (markValid with EdgeParams::validate()'s min_depth_m > 0): the
 * sums, each row's exact in double, then the 2r+1 row sums in float from the top, are
 * then never −0, which the radius-2 paths rely on.
 * Over `bands` bands of rows, the same floats for any number; rows_done(v0, v1), when
 * given, runs on each band's thread once its rows of `out` are final (while they are
 * in cache). Uses ws.tmpf. */
void
boxSmooth(const std::vector<float>& z, const std::vector<std::uint8_t>& valid, int w,
          int h, int r, std::vector<float>& out, Workspace& ws, const Bands& bands = {},
          const std::function<void(int, int)>& rows_done = nullptr);

// --- The stages, in the order labelEdges() runs them (stage 7 as listEdgePixels, then
// removeSmallComponentsListed). ------------------------------------------------------

/** Stage 1: array sizes, the 3 x 3 minimum and the parameters. False with `error` set
 * when any is wrong. */
bool
checkInput(const OrganizedXYZ& xyz, const EdgeParams& p, std::string& error);

/** The ROI of `p` in a w × h frame, clamped to it: columns [u0, u1), rows [v0, v1)
 * (roi_width/height 0: up to the frame's edge). */
struct RoiBox {
  int u0 = 0, u1 = 0, v0 = 0, v1 = 0;
};

inline RoiBox
roiBox(const EdgeParams& p, int w, int h)
{
  const int u_end = p.roi_width > 0 ? std::min(w, p.roi_u0 + p.roi_width) : w;
  const int v_end = p.roi_height > 0 ? std::min(h, p.roi_v0 + p.roi_height) : h;
  RoiBox r;
  r.u0 = std::clamp(p.roi_u0, 0, w);
  r.u1 = std::clamp(u_end, r.u0, w);
  r.v0 = std::clamp(p.roi_v0, 0, h);
  r.v1 = std::clamp(v_end, r.v0, h);
  return r;
}

/** Stage 2: valid[i] = 1 for pixels inside the ROI with finite x, y and depth within
 * [min_depth_m, max_depth_m]. Returns how many are valid; `any_inf` tells whether some
 * coordinate is infinite (an input error, see findInfinite()). */
std::size_t
markValid(const OrganizedXYZ& xyz, const EdgeParams& p,
          std::vector<std::uint8_t>& valid, bool& any_inf);

/** Stage 3: DD between valid 4-neighbours whose depths differ by more than
 * jumpThreshold() of the nearer: EDGE_DD on the nearer pixel, EDGE_DD_OCCLUDED on the
 * farther. `labels` holds one word per pixel, every one of them written (the labels
 * start here: what they held before is gone). */
void
labelDepthJumps(const OrganizedXYZ& xyz, const EdgeParams& p,
                const std::vector<std::uint8_t>& valid,
                std::vector<std::uint32_t>& labels);

/** Stage 4: every valid pixel beside missing depth. When the first valid pixel across
 * the gap (within shadow_search_px) is farther by more than the jump threshold, the
 * pixel is a shadowed DD (EDGE_DD | EDGE_SHADOW, bit k of shadow_dirs[i] set for 4-
 * direction k); with open_gaps_are_dd, when no valid pixel lies beyond it that way out
 * to the frame's edge (the missing neighbour inside the ROI and in a column that has
 * depth somewhere), an open DD (EDGE_DD | EDGE_OPEN, bit k set); otherwise, unless it
 * is already a DD, an EDGE_NAN_BOUNDARY. shadow_dirs is kept zero between calls: only
 * assignObjectSide() clears it again. */
void
labelMissingDepth(const OrganizedXYZ& xyz, const EdgeParams& p,
                  const std::vector<std::uint8_t>& valid,
                  std::vector<std::uint32_t>& labels,
                  std::vector<std::uint8_t>& shadow_dirs);

/** Stage 5: object side of every DD pixel, pointing away from its farther valid
 * 8-neighbours and its shadow gaps (edge_label.h); DD pixels lose any OCCLUDED or NaN
 * boundary flag. Lists the DD pixels in dd_px and clears their shadow_dirs, leaving it
 * all zero. */
void
assignObjectSide(const OrganizedXYZ& xyz, const EdgeParams& p,
                 const std::vector<std::uint8_t>& valid,
                 std::vector<std::uint32_t>& labels,
                 std::vector<std::uint8_t>& shadow_dirs,
                 std::vector<std::size_t>& dd_px);

/** How labelCreases tests the pixels its pre-test keeps: in batch kernels (what
 * labelEdges runs), or one at a time with the scalar tests, the reference the kernels
 * must match label for label (for tests). */
enum class CreaseTests { Batch, OneByOne };

/** Stage 6: CD creases, EDGE_CD_CONVEX or EDGE_CD_CONCAVE, from the bend between 3D
 * chords of the smoothed surface, tested only away from DD, occluded sides, NaN
 * boundaries and missing depth (so labels must hold stages 3-5). Uses every crease
 * buffer of ws and leaves cand, bend_cos and fine_cos at their between-call values. */
void
labelCreases(const OrganizedXYZ& xyz, const EdgeParams& p,
             const std::vector<std::uint8_t>& valid, std::vector<std::uint32_t>& labels,
             Workspace& ws, CreaseTests tests = CreaseTests::Batch);

/** Stage 7: drop DD components (8-connected) below min_component_px, with their
 * shadow and object-side bits, and CD components of one type (pixels within 2 px
 * connected) below min_cd_component_px. Uses ws.edge_px, ws.stack, ws.comp and
 * ws.bits. */
void
removeSmallComponents(std::vector<std::uint32_t>& labels, int w, int h,
                      const EdgeParams& p, Workspace& ws);

/** Stage 7 as labelEdges runs it: removeSmallComponents on ws.edge_px as given, every
 * pixel with a DD or CD bit, in index order (listEdgePixels lists them without a scan
 * of the frame). Uses ws.stack, ws.comp and ws.bits. */
void
removeSmallComponentsListed(std::vector<std::uint32_t>& labels, int w, int h,
                            const EdgeParams& p, Workspace& ws);

/** ws.edge_px = every pixel with a DD or CD bit, in index order, from the lists the
 * stages before made: ws.dd_px (assignObjectSide: every DD pixel) and the crease
 * candidates ws.crease_px (labelCreases: every CD pixel is one, and none is a DD
 * pixel), without a scan of the frame. Uses ws.comp as scratch. */
void
listEdgePixels(const std::vector<std::uint32_t>& labels, Workspace& ws);

/** The side bits (the side byte and EDGE_SIDE_VALID, as withObjectSide sets them) that
 * assignObjectSide gives a DD pixel whose farther valid 8-neighbours are the set bits
 * of `farther` (bit k: kDu8[k], kDv8[k]) and whose shadow gaps are those of `shadow`
 * (bit k: kDu4[k], kDv4[k]), from its table. */
std::uint32_t
objectSideBits(unsigned farther, unsigned shadow);
/** Stage 8: clear every label within border_px of the image border. */
void
clearBorder(std::vector<std::uint32_t>& labels, int w, int h, int border_px);

} // namespace detail
} // namespace filters
} // namespace edgegrasp
