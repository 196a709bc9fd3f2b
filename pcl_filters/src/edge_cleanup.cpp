// Cleanup after labelling: drop specks (small components), then erase the border band.
#include <edgegrasp/filters/detail/edge_stages.h>
#include <edgegrasp/filters/edge_label.h>

#include <algorithm>

namespace edgegrasp {
namespace filters {
namespace detail {

namespace {

// Removes components of `type` with fewer than min_px pixels; pixels within Chebyshev
// distance `reach` are connected (1 = 8-connectivity; 2 bridges one-pixel gaps).
// `edge_px` lists every labelled pixel, so the scan never visits the (mostly empty)
// rest of the frame. Marks visited pixels in `seen` with the type's bit. A component is
// the same set in any visiting order; the stack holds pixels as (v << 32) | u, so no
// division finds a pixel's row and column, and pixels at least `reach` from the frame's
// sides take their neighbours by offset, without bounds tests.
void
removeComponentsOf(std::vector<std::uint32_t>& labels, int w, int h,
                   const std::vector<std::size_t>& edge_px, std::uint32_t type,
                   int min_px, int reach, Workspace& ws)
{
  if (min_px <= 1)
    return;
  std::vector<std::uint8_t>& seen = ws.seen;
  std::vector<std::size_t>& stack = ws.stack;
  std::vector<std::size_t>& comp = ws.comp;
  const std::uint8_t mark = static_cast<std::uint8_t>(type & 0xFFu);
  std::uint8_t* seen_px = seen.data();
  const std::uint32_t* label_px = labels.data();
  // The neighbourhood's offsets, centre excluded (it is always seen).
  std::vector<std::ptrdiff_t> offsets;
  for (int dv = -reach; dv <= reach; ++dv)
    for (int du = -reach; du <= reach; ++du)
      if (du != 0 || dv != 0)
        offsets.push_back(static_cast<std::ptrdiff_t>(dv) * w + du);
  static_assert(sizeof(std::size_t) >= 8, "pixels are packed as (v << 32) | u");
  const auto pack = [](std::size_t u, std::size_t v) {
    return (v << 32) | u;
  };
  for (const std::size_t s : edge_px) {
    if ((seen_px[s] & mark) || !(label_px[s] & type))
      continue;
    stack.assign(
        1, pack(s % static_cast<std::size_t>(w), s / static_cast<std::size_t>(w)));
    comp.clear();
    seen_px[s] |= mark;
    while (!stack.empty()) {
      const std::size_t uv = stack.back();
      stack.pop_back();
      const int u = static_cast<int>(uv & 0xFFFFFFFFu), v = static_cast<int>(uv >> 32);
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      comp.push_back(i);
      if (u >= reach && v >= reach && u < w - reach && v < h - reach) {
        std::size_t k = 0;
        for (int dv = -reach; dv <= reach; ++dv)
          for (int du = -reach; du <= reach; ++du) {
            if (du == 0 && dv == 0)
              continue;
            const std::size_t j = i + offsets[k++];
            if (!(seen_px[j] & mark) && (label_px[j] & type)) {
              seen_px[j] |= mark;
              stack.push_back(pack(static_cast<std::size_t>(u + du),
                                   static_cast<std::size_t>(v + dv)));
            }
          }
        continue;
      }
      for (int dv = -reach; dv <= reach; ++dv)
        for (int du = -reach; du <= reach; ++du) {
          const int uu = u + du, vv = v + dv;
          if (uu < 0 || vv < 0 || uu >= w || vv >= h)
            continue;
          const std::size_t j = static_cast<std::size_t>(vv) * w + uu;
          if (!(seen_px[j] & mark) && (label_px[j] & type)) {
            seen_px[j] |= mark;
            stack.push_back(
                pack(static_cast<std::size_t>(uu), static_cast<std::size_t>(vv)));
          }
        }
    }
    if (static_cast<int>(comp.size()) < min_px) {
      // A dropped DD takes its shadow and open flags and object side with it.
      std::uint32_t clear = type;
      if (type == EDGE_DD)
        clear |= EDGE_SHADOW | EDGE_OPEN | EDGE_SIDE_VALID | 0xFF00u;
      for (std::size_t i : comp)
        labels[i] &= ~clear;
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
  creases.clear();
  for (const std::size_t i : ws.crease_px)
    if (labels[i] & kCd)
      creases.push_back(i);
  ws.edge_px.resize(ws.dd_px.size() + creases.size());
  std::merge(ws.dd_px.begin(), ws.dd_px.end(), creases.begin(), creases.end(),
             ws.edge_px.begin());
}

void
removeSmallComponentsListed(std::vector<std::uint32_t>& labels, int w, int h,
                            const EdgeParams& p, Workspace& ws)
{
  const std::size_t n = labels.size();
  const std::vector<std::size_t>& edge_px = ws.edge_px;
  if (ws.seen.size() != n) // kept all-zero between calls (reset at edge_px below)
    ws.seen.assign(n, 0);
  removeComponentsOf(labels, w, h, edge_px, EDGE_DD, p.min_component_px, 1, ws);
  // Creases are joined across one-pixel gaps (reach 2); depth edges only 8-connected.
  removeComponentsOf(labels, w, h, edge_px, EDGE_CD_CONVEX, p.min_cd_component_px, 2,
                     ws);
  removeComponentsOf(labels, w, h, edge_px, EDGE_CD_CONCAVE, p.min_cd_component_px, 2,
                     ws);
  for (const std::size_t i : edge_px)
    ws.seen[i] = 0;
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
