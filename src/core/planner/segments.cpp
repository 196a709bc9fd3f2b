// Edge chains → line segments: linking with a gap tolerance, recursive max-deviation
// split, merging of collinear neighbours, and the object side of DD segments (METHOD
// step 6).
#include <edgegrasp/filters/detail/edge_stages.h>
#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/planner_stages.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace edgegrasp {

using namespace edgegrasp::filters;

namespace {

struct Px {
  int u, v;
};

constexpr std::uint32_t kTypeBits = EDGE_DD | EDGE_CD_CONVEX | EDGE_CD_CONCAVE;

// The DD and the CD-convex pixels of the frame in index order, and the count of each
// type, from one pass over the labels (forEachFlagged), or over `listed` (every pixel
// with a type bit, in index order) when given.
void
gatherEdgePixels(const std::vector<std::uint32_t>& labels,
                 const std::vector<std::size_t>* listed, std::vector<std::size_t>& dd,
                 std::vector<std::size_t>& convex, stages::EdgePixelCounts& counts)
{
  auto take = [&](std::size_t i, std::uint32_t code) {
    if (code & EDGE_DD) {
      dd.push_back(i);
      ++counts.dd;
    }
    if (code & EDGE_CD_CONVEX) {
      convex.push_back(i);
      ++counts.cd_convex;
    }
    counts.cd_concave += (code & EDGE_CD_CONCAVE) != 0;
  };
  if (listed) {
    for (const std::size_t i : *listed)
      take(i, labels[i] & kTypeBits);
    return;
  }
  filters::detail::forEachFlagged(labels.data(), 0, labels.size(), kTypeBits, take);
}

// The rings r = 1..gap around a pixel (ring 1 always), each in the walk's order (rows,
// then columns), with their squared distances and pixel offsets in a frame w wide;
// ring r is [end[r-1], end[r]). Pixels at least `gap` from the frame's sides read them
// without bounds tests. ring1_orth: ring 1's 4-neighbours (squared distance 1; the
// diagonals have 2), as bits of its eight steps.
struct Rings {
  struct Step {
    int du, dv, d;
    std::ptrdiff_t off;
  };
  std::vector<Step> steps;
  std::vector<std::size_t> end{0};
  unsigned ring1_orth = 0;

  Rings(int w, int gap)
  {
    for (int r = 1; r <= std::max(gap, 1); ++r) {
      for (int dv = -r; dv <= r; ++dv)
        for (int du = -r; du <= r; ++du)
          if (std::max(std::abs(du), std::abs(dv)) == r)
            steps.push_back(
                {du, dv, du * du + dv * dv, static_cast<std::ptrdiff_t>(dv) * w + du});
      end.push_back(steps.size());
    }
    for (std::size_t k = 0; k < end[1]; ++k)
      ring1_orth |= (steps[k].d == 1 ? 1u : 0u) << k;
  }
};

// Traces the pixels of one edge type into ordered chains. Chains start at end points
// (one neighbour or none) so open edges are walked end to end; what remains (closed
// loops) is traced from its first pixel. A walk that runs out of 8-neighbours jumps to
// the nearest unvisited pixel within link_gap_px.
std::vector<std::vector<Px>>
traceChains(const std::vector<std::uint32_t>& labels, int w, int h, std::uint32_t type,
            const std::vector<std::size_t>& pixels, int gap, int min_px)
{
  const std::size_t n = labels.size();
  // `pixels` are those of this type, in index order; `seen` is a reused buffer cleared
  // only where it was set.
  thread_local std::vector<std::uint8_t> seen;
  seen.resize(n, 0);
  auto at = [&](int u, int v) -> bool {
    return u >= 0 && v >= 0 && u < w && v < h &&
           (labels[static_cast<std::size_t>(v) * w + u] & type);
  };
  auto neighbours = [&](int u, int v) {
    int c = 0;
    for (int dv = -1; dv <= 1; ++dv)
      for (int du = -1; du <= 1; ++du)
        c += (du || dv) && at(u + du, v + dv);
    return c;
  };
  const Rings rings(w, gap);
  const std::vector<Rings::Step>& ring = rings.steps;
  const std::vector<std::size_t>& ring_end = rings.end;
  const unsigned ring1_orth = rings.ring1_orth;
  // neighbours() of a pixel at least one from the frame's sides: ring 1, by offset.
  auto innerNeighbours = [&](std::size_t i) {
    int c = 0;
    for (std::size_t k = 0; k < ring_end[1]; ++k)
      c += (labels[i + ring[k].off] & type) != 0;
    return c;
  };
  std::vector<std::vector<Px>> chains;
  auto walk = [&](int u0, int v0) {
    std::vector<Px> chain;
    int u = u0, v = v0;
    seen[static_cast<std::size_t>(v) * w + u] = 1;
    chain.push_back({u, v});
    for (;;) {
      int best_u = -1, best_v = -1, best_d = 1 << 30;
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const bool inner = u >= gap && v >= gap && u < w - gap && v < h - gap;
      int r = 1;
      if (inner && gap >= 1) {
        // Ring 1 without a branch per step (they mispredicted): the unvisited pixels of
        // the type as bits, and of them the first 4-neighbour in the ring's order, else
        // the first diagonal, the one the scan below would take.
        unsigned open = 0;
        for (std::size_t k = 0; k < 8; ++k) {
          const std::size_t j = i + ring[k].off;
          open |= (static_cast<unsigned>((labels[j] & type) != 0) &
                   static_cast<unsigned>(seen[j] == 0))
                  << k;
        }
        if (open) {
          const unsigned orth = open & ring1_orth;
          const Rings::Step& st =
              ring[static_cast<std::size_t>(__builtin_ctz(orth ? orth : open))];
          best_u = u + st.du;
          best_v = v + st.dv;
        }
        r = 2;
      }
      for (; r <= gap && best_u < 0; ++r)
        for (std::size_t k = ring_end[static_cast<std::size_t>(r - 1)];
             k < ring_end[static_cast<std::size_t>(r)]; ++k) {
          const Rings::Step& st = ring[k];
          if (inner) {
            const std::size_t j = i + st.off;
            if (!(labels[j] & type) || seen[j])
              continue;
          }
          else {
            const int uu = u + st.du, vv = v + st.dv;
            if (!at(uu, vv) || seen[static_cast<std::size_t>(vv) * w + uu])
              continue;
          }
          if (st.d < best_d) {
            best_d = st.d;
            best_u = u + st.du;
            best_v = v + st.dv;
          }
        }
      if (best_u < 0)
        break;
      u = best_u;
      v = best_v;
      seen[static_cast<std::size_t>(v) * w + u] = 1;
      chain.push_back({u, v});
    }
    if (static_cast<int>(chain.size()) >= min_px)
      chains.push_back(std::move(chain));
  };
  // The pixels are in index order: each one's row follows from the last one's, without
  // a division (a division per pixel was a fifth of the tracing).
  for (int pass = 0; pass < 2; ++pass) {
    filters::detail::RowCursor cursor(static_cast<std::size_t>(w));
    for (const std::size_t i : pixels) {
      if (seen[i])
        continue;
      cursor.at(i);
      const int u = static_cast<int>(cursor.col()), v = static_cast<int>(cursor.row());
      if (pass == 0 &&
          (u >= 1 && v >= 1 && u < w - 1 && v < h - 1 ? innerNeighbours(i) > 1
                                                      : neighbours(u, v) > 1))
        continue;
      walk(u, v);
    }
  }
  for (const std::size_t i : pixels)
    seen[i] = 0;
  return chains;
}

float
pointLineDistance(const Px& p, const Px& a, const Px& b)
{
  const float dx = static_cast<float>(b.u - a.u), dy = static_cast<float>(b.v - a.v);
  const float len = std::sqrt(dx * dx + dy * dy);
  const float px = static_cast<float>(p.u - a.u), py = static_cast<float>(p.v - a.v);
  if (len < 1e-6f)
    return std::sqrt(px * px + py * py);
  return std::fabs(px * dy - py * dx) / len;
}

// Recursive split at the point of maximum deviation from the chord.
void
split(const std::vector<Px>& c, int a, int b, float tol,
      std::vector<std::pair<int, int>>& out)
{
  float worst = -1;
  int at = -1;
  for (int k = a + 1; k < b; ++k) {
    const float d = pointLineDistance(c[k], c[a], c[b]);
    if (d > worst) {
      worst = d;
      at = k;
    }
  }
  if (at >= 0 && worst > tol) {
    split(c, a, at, tol, out);
    split(c, at, b, tol, out);
  }
  else
    out.emplace_back(a, b);
}

// Total-least-squares line through pixels; endpoints are the extreme projections.
void
fitSegment(const std::vector<Px>& pts, Segment& s)
{
  Eigen::Vector2f mean = Eigen::Vector2f::Zero();
  for (const Px& p : pts)
    mean += Eigen::Vector2f(static_cast<float>(p.u), static_cast<float>(p.v));
  mean /= static_cast<float>(pts.size());
  // The covariance's three sums in plain floats, in pixel order: the same additions as
  // Eigen's cov += d·dᵀ, whose element-wise stores each iteration read back as a vector
  // (a store-forwarding stall per pixel).
  const float mu = mean.x(), mv = mean.y();
  float cuu = 0.0f, cuv = 0.0f, cvv = 0.0f;
  for (const Px& p : pts) {
    const float du = static_cast<float>(p.u) - mu, dv = static_cast<float>(p.v) - mv;
    cuu += du * du;
    cuv += du * dv;
    cvv += dv * dv;
  }
  Eigen::Matrix2f cov;
  cov << cuu, cuv, cuv, cvv;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2f> es(cov);
  Eigen::Vector2f dir = es.eigenvectors().col(1);
  // Orient along the pixel order so that p0 is the first pixel's end.
  const Eigen::Vector2f first(static_cast<float>(pts.front().u),
                              static_cast<float>(pts.front().v));
  const Eigen::Vector2f last(static_cast<float>(pts.back().u),
                             static_cast<float>(pts.back().v));
  if ((last - first).dot(dir) < 0)
    dir = -dir;
  float tmin = 1e30f, tmax = -1e30f;
  for (const Px& p : pts) {
    const float t =
        (Eigen::Vector2f(static_cast<float>(p.u), static_cast<float>(p.v)) - mean)
            .dot(dir);
    tmin = std::min(tmin, t);
    tmax = std::max(tmax, t);
  }
  s.p0 = mean + tmin * dir;
  s.p1 = mean + tmax * dir;
  s.normal = Eigen::Vector2f(-dir.y(), dir.x());
}

struct Piece {
  std::vector<Px> pts;
  std::uint32_t type;
  Eigen::Vector2f side; // mean object-side vector (DD)
};

// objectSide's direction for each of the 256 side bytes (the same floats, without a
// sine and cosine for every pixel).
struct SideDirections {
  float du[256], dv[256];
};

const SideDirections&
sideDirections()
{
  static const SideDirections table = [] {
    SideDirections t{};
    for (std::uint32_t q = 0; q < 256; ++q)
      objectSide(EDGE_SIDE_VALID | (q << 8), t.du[q], t.dv[q]);
    return t;
  }();
  return table;
}

Eigen::Vector2f
meanSide(const std::vector<Px>& pts, const std::vector<std::uint32_t>& labels, int w)
{
  const SideDirections& dirs = sideDirections();
  Eigen::Vector2f s = Eigen::Vector2f::Zero();
  for (const Px& p : pts) {
    const std::uint32_t l = labels[static_cast<std::size_t>(p.v) * w + p.u];
    if (l & EDGE_SIDE_VALID) {
      const std::uint32_t q = (l >> 8) & 0xFFu;
      s += Eigen::Vector2f(dirs.du[q], dirs.dv[q]);
    }
  }
  return pts.empty() ? s : Eigen::Vector2f(s / static_cast<float>(pts.size()));
}

float
pieceAngleDeg(const Piece& a, const Piece& b)
{
  auto dir = [](const Piece& p) {
    return Eigen::Vector2f(static_cast<float>(p.pts.back().u - p.pts.front().u),
                           static_cast<float>(p.pts.back().v - p.pts.front().v))
        .normalized();
  };
  const float c = std::fabs(dir(a).dot(dir(b)));
  return std::acos(std::min(1.0f, c)) * 57.2957795f;
}

float
pieceLength(const Piece& p)
{
  return std::hypot(static_cast<float>(p.pts.back().u - p.pts.front().u),
                    static_cast<float>(p.pts.back().v - p.pts.front().v));
}

// Hard merge conditions (METHOD step 6): collinear within merge_angle_deg and one is
// short, or both DD with the same object side, or both convex CD; and the union stays
// within the line tolerance.
bool
mayMerge(const Piece& a, const Piece& b, const SegmentParams& p)
{
  if (a.type != b.type || pieceAngleDeg(a, b) > p.merge_angle_deg)
    return false;
  const bool short_one =
      pieceLength(a) < p.min_segment_px || pieceLength(b) < p.min_segment_px;
  const bool same_side = a.type == EDGE_DD && a.side.dot(b.side) > 0.0f;
  if (!(short_one || same_side || a.type == EDGE_CD_CONVEX))
    return false;
  const Px& s = a.pts.front();
  const Px& e = b.pts.back();
  for (const Px& q : a.pts)
    if (pointLineDistance(q, s, e) > p.line_tolerance_px)
      return false;
  for (const Px& q : b.pts)
    if (pointLineDistance(q, s, e) > p.line_tolerance_px)
      return false;
  return true;
}

} // namespace

namespace stages {

void
extractSegments(const OrganizedXYZ& xyz, const std::vector<std::uint32_t>& labels,
                const SegmentParams& p, std::vector<Segment>& segments,
                std::size_t& n_chains, EdgePixelCounts* counts,
                const std::vector<std::size_t>* edge_pixels)
{
  segments.clear();
  n_chains = 0;
  const int w = xyz.width, h = xyz.height;
  std::vector<std::size_t> dd, convex;
  EdgePixelCounts found;
  gatherEdgePixels(labels, edge_pixels, dd, convex, found);
  if (counts)
    *counts = found;
  for (std::uint32_t type : {static_cast<std::uint32_t>(EDGE_DD),
                             static_cast<std::uint32_t>(EDGE_CD_CONVEX)}) {
    const auto chains = traceChains(labels, w, h, type, type == EDGE_DD ? dd : convex,
                                    p.link_gap_px, p.min_chain_px);
    n_chains += chains.size();
    for (const auto& c : chains) {
      std::vector<std::pair<int, int>> ranges;
      split(c, 0, static_cast<int>(c.size()) - 1, p.line_tolerance_px, ranges);
      std::vector<Piece> pieces;
      for (const auto& r : ranges) {
        Piece pc;
        pc.type = type;
        pc.pts.assign(c.begin() + r.first, c.begin() + r.second + 1);
        pc.side = meanSide(pc.pts, labels, w);
        pieces.push_back(std::move(pc));
      }
      // Merge neighbouring pieces of the chain while the hard conditions hold.
      std::vector<Piece> merged;
      for (Piece& pc : pieces) {
        if (!merged.empty() && mayMerge(merged.back(), pc, p)) {
          Piece& m = merged.back();
          m.pts.insert(m.pts.end(), pc.pts.begin() + 1, pc.pts.end());
          m.side = meanSide(m.pts, labels, w);
        }
        else
          merged.push_back(std::move(pc));
      }
      for (Piece& pc : merged) {
        if (pc.pts.size() < 2)
          continue;
        Segment s;
        s.edge_type = type;
        fitSegment(pc.pts, s);
        if (type == EDGE_DD) {
          // The object side is the mean pixel side projected on the normal; a segment
          // whose pixels disagree (a thin sliver between two jumps) has no usable side.
          const float along = pc.side.dot(s.normal);
          if (std::fabs(along) < p.min_side_agreement)
            continue;
          if (along < 0)
            s.normal = -s.normal;
          s.has_side = true;
        }
        s.pixels.reserve(pc.pts.size());
        for (const Px& q : pc.pts)
          s.pixels.push_back(q.v * w + q.u);
        s.id = static_cast<int>(segments.size());
        segments.push_back(std::move(s));
      }
    }
  }
}

std::vector<int>
longSegments(const std::vector<Segment>& segments, const SegmentParams& params)
{
  std::vector<int> ids;
  for (const Segment& s : segments)
    if (s.lengthPx() >= params.min_segment_px)
      ids.push_back(s.id);
  return ids;
}

std::vector<float>
segmentDepths(const OrganizedXYZ& xyz, const std::vector<Segment>& segments)
{
  std::vector<float> depth(segments.size(), 1.0f);
  std::vector<float> zs;
  for (const Segment& sg : segments) {
    zs.clear();
    for (int idx : sg.pixels)
      if (xyz.finite(static_cast<std::size_t>(idx)))
        zs.push_back(xyz.z[static_cast<std::size_t>(idx)]);
    if (!zs.empty()) {
      std::nth_element(zs.begin(), zs.begin() + zs.size() / 2, zs.end());
      depth[sg.id] = zs[zs.size() / 2];
    }
  }
  return depth;
}

} // namespace stages
} // namespace edgegrasp
