// Cleanup after labelling: drop specks (small components), then erase the border band.
#include <edgegrasp/filters/detail/edge_stages.h>
#include <edgegrasp/filters/edge_label.h>

#include <algorithm>

namespace edgegrasp {
namespace filters {
namespace detail {

namespace {

// The components of one type (see removeSmallComponentsListed): the pixels of the type
// not yet visited are the set bits of `open` (bitWords(w) words a row), and those of a
// component of fewer than min_px pixels lose `clear`. Pixels within Chebyshev distance
// `reach` (1 .. 31) are connected: a pixel's neighbours in one row are one shift of at
// most two words, instead of a label and a visited flag for each of the (2·reach + 1)²
// − 1 of them. A component is the same set in any visiting order; the stack holds
// pixels as (v << 32) | u, so no division finds a pixel's row and column. `stack` and
// `comp` are scratch; with `atomic_clear` the bits are cleared by atomic operations (a
// flood of another type may clear other bits of the same labels at once).
void
removeComponentsOf(std::vector<std::uint32_t>& labels, int w, int h,
                   std::uint64_t* open, std::uint32_t clear, int min_px, int reach,
                   bool atomic_clear, std::vector<std::size_t>& stack,
                   std::vector<std::size_t>& comp)
{
  const int nw = bitWords(w);
  static_assert(sizeof(std::size_t) >= 8, "pixels are packed as (v << 32) | u");
  const auto pack = [](int u, int v) {
    return (static_cast<std::size_t>(v) << 32) | static_cast<std::size_t>(u);
  };
  for (int sv = 0; sv < h; ++sv)
    for (int j = 0; j < nw; ++j) {
      std::uint64_t& seed_word = open[static_cast<std::size_t>(sv) * nw + j];
      while (seed_word) { // the flood below clears this word's bits as it visits them
        const int su = 64 * j + __builtin_ctzll(seed_word);
        seed_word &= seed_word - 1;
        stack.assign(1, pack(su, sv));
        comp.clear();
        while (!stack.empty()) {
          const std::size_t uv = stack.back();
          stack.pop_back();
          const int u = static_cast<int>(uv & 0xFFFFFFFFu),
                    v = static_cast<int>(uv >> 32);
          comp.push_back(static_cast<std::size_t>(v) * w + u);
          const int u0 = std::max(0, u - reach), u1 = std::min(w - 1, u + reach);
          const int j0 = u0 / 64, off = u0 % 64, j1 = u1 / 64;
          const std::uint64_t len_mask = (std::uint64_t(2) << (u1 - u0)) - 1;
          const int vv1 = std::min(h - 1, v + reach);
          for (int vv = std::max(0, v - reach); vv <= vv1; ++vv) {
            std::uint64_t* row = open + static_cast<std::size_t>(vv) * nw;
            // Pixels u0 .. u1 of row vv not yet visited, as bits 0 .. u1 − u0 (they
            // straddle two words only when off > 0).
            std::uint64_t m = row[j0] >> off;
            if (j1 != j0)
              m |= row[j1] << (64 - off);
            m &= len_mask;
            if (!m)
              continue;
            row[j0] &= ~(m << off);
            if (j1 != j0)
              row[j1] &= ~(m >> (64 - off));
            for (; m; m &= m - 1)
              stack.push_back(pack(u0 + __builtin_ctzll(m), vv));
          }
        }
        if (static_cast<int>(comp.size()) < min_px)
          for (const std::size_t i : comp) {
            if (atomic_clear)
              __atomic_fetch_and(&labels[i], ~clear, __ATOMIC_RELAXED);
            else
              labels[i] &= ~clear;
          }
      }
    }
}

} // namespace

void
removeSmallComponents(std::vector<std::uint32_t>& labels, int w, int h,
                      const EdgeParams& p, Workspace& ws)
{
  std::vector<std::size_t>& edge_px = ws.edge_px;
  const std::uint32_t kinds = EDGE_DD | EDGE_CD_CONVEX | EDGE_CD_CONCAVE;
  // The list of labelled pixels in row order, gathered band by band; the components
  // are then followed on one thread.
  const Bands bands = bandsFor(p, h);
  if (ws.band_px.size() < static_cast<std::size_t>(bands.count))
    ws.band_px.resize(static_cast<std::size_t>(bands.count));
  forEachBand(h, bands, [&](int v0, int v1, int band) {
    withBandList(ws.band_px, band, [&](std::vector<std::size_t>& mine) {
      mine.clear();
      appendFlagged(labels.data(), static_cast<std::size_t>(v0) * w,
                    static_cast<std::size_t>(v1) * w, kinds, mine);
    });
  });
  joinBands(ws.band_px, bands.count, edge_px);
  removeSmallComponentsListed(labels, w, h, p, ws);
}

void
listEdgePixels(const std::vector<std::uint32_t>& labels, Workspace& ws)
{
  constexpr std::uint32_t kCd = EDGE_CD_CONVEX | EDGE_CD_CONCAVE;
  std::vector<std::size_t>& creases = ws.comp; // scratch until the components
  // No branch on the label (about half the candidates are traced creases).
  creases.resize(ws.crease_px.size());
  std::size_t n = 0;
  for (const std::size_t i : ws.crease_px) {
    creases[n] = i;
    n += (labels[i] & kCd) != 0;
  }
  creases.resize(n);
  ws.edge_px.resize(ws.dd_px.size() + creases.size());
  std::merge(ws.dd_px.begin(), ws.dd_px.end(), creases.begin(), creases.end(),
             ws.edge_px.begin());
}

void
removeSmallComponentsListed(std::vector<std::uint32_t>& labels, int w, int h,
                            const EdgeParams& p, Workspace& ws)
{
  // One bit mask per type, of its pixels, from the list in one pass (it is in index
  // order: the row follows without a division). Removing a DD component clears no CD
  // bit, so the three masks can be made before any is used.
  constexpr std::uint32_t kTypes[3] = {EDGE_DD, EDGE_CD_CONVEX, EDGE_CD_CONCAVE};
  const int min_px[3] = {p.min_component_px, p.min_cd_component_px,
                         p.min_cd_component_px};
  const std::size_t plane = static_cast<std::size_t>(bitWords(w)) * h;
  const std::size_t nw = static_cast<std::size_t>(bitWords(w));
  std::vector<std::uint64_t>& open = ws.bits;
  open.assign(3 * plane, 0);
  RowCursor cursor(static_cast<std::size_t>(w));
  for (const std::size_t i : ws.edge_px) {
    cursor.at(i);
    const std::size_t u = cursor.col();
    const std::size_t word = cursor.row() * nw + u / 64;
    const std::uint64_t bit = std::uint64_t(1) << (u % 64);
    const std::uint32_t l = labels[i];
    // No branch on the pixel's types (they vary from pixel to pixel).
    for (int t = 0; t < 3; ++t)
      open[static_cast<std::size_t>(t) * plane + word] |=
          bit & (std::uint64_t{0} - static_cast<std::uint64_t>((l & kTypes[t]) != 0));
  }
  // Depth edges are 8-connected (reach 1); creases are joined across one-pixel gaps
  // (reach 2). A dropped DD takes its shadow and open flags and object side with it.
  const auto removeOf = [&](int t, bool atomic_clear, std::vector<std::size_t>& stack,
                            std::vector<std::size_t>& comp) {
    if (min_px[t] <= 1)
      return;
    const std::uint32_t clear =
        t == 0 ? EDGE_DD | EDGE_SHADOW | EDGE_OPEN | EDGE_SIDE_VALID | 0xFF00u
               : kTypes[t];
    removeComponentsOf(labels, w, h, open.data() + static_cast<std::size_t>(t) * plane,
                       clear, min_px[t], t == 0 ? 1 : 2, atomic_clear, stack, comp);
  };
  // With threads, the depth edges on one and both crease types on another (of about
  // the same cost on the mOSD frames: fewer pixels, more rows a pixel); the types are
  // separate masks, and each clears its own bits of the labels.
  if (bandsFor(p, h).threads > 1) {
    forEachBand(2, Bands{2, 2}, [&](int, int, int group) {
      std::vector<std::size_t> stack, comp;
      if (group == 0)
        removeOf(0, true, stack, comp);
      else {
        removeOf(1, true, stack, comp);
        removeOf(2, true, stack, comp);
      }
    });
    return;
  }
  for (int t = 0; t < 3; ++t)
    removeOf(t, false, ws.stack, ws.comp);
}

void
clearBorder(std::vector<std::uint32_t>& labels, int w, int h, int border_px)
{
  if (border_px <= 0)
    return;
  const int b = std::min(border_px, std::max(w, h));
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

} // namespace detail
} // namespace filters
} // namespace edgegrasp
