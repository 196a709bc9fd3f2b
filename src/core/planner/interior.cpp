// The surface between the contacts (METHOD step 10, first half): the quadrilateral the
// fingers squeeze, the continuity test and the pixels the approach plane is fitted to.
#include "frame_access.h"

#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/planner_stages.h>

#include <algorithm>
#include <cmath>

namespace edgegrasp {
namespace stages {

using namespace edgegrasp::filters;
using detail::validAt;

InteriorQuad
interiorQuad(const std::array<ContactRegion, 2>& r)
{
  InteriorQuad q;
  q.a0 = Eigen::Vector2d(r[0].px_segment[0], r[0].px_segment[1]);
  q.a1 = Eigen::Vector2d(r[0].px_segment[2], r[0].px_segment[3]);
  // Pair the ends of region 1 with those of region 0 that they face.
  q.b0 = Eigen::Vector2d(r[1].px_segment[0], r[1].px_segment[1]);
  q.b1 = Eigen::Vector2d(r[1].px_segment[2], r[1].px_segment[3]);
  const bool flip = (q.b0 - q.a0).norm() + (q.b1 - q.a1).norm() >
                    (q.b1 - q.a0).norm() + (q.b0 - q.a1).norm();
  if (flip)
    std::swap(q.b0, q.b1);
  q.path_a.reserve(r[0].pixels.size());
  for (const auto& px : r[0].pixels)
    q.path_a.push_back(px.cast<double>());
  q.path_b.reserve(r[1].pixels.size());
  for (const auto& px : r[1].pixels)
    q.path_b.push_back(px.cast<double>());
  if (flip)
    std::reverse(q.path_b.begin(), q.path_b.end());
  return q;
}

namespace {

// How far (px) a region's pixel may lie off its chord and still end an interior line:
// an edge's own rasterization and the mixed-pixel fix's one-pixel move. Farther off,
// the region bends (a step onto an object stacked on the target, flush with it), and
// the chord is what a straight pad spans.
constexpr double kPathOffChordPx = 2.0;

// The pixel at fraction s of `path` (by count: the region's pixels, ordered along its
// segment) when it lies within kPathOffChordPx of the chord c0 → c1, else (or when
// there is no path) the point at s on the chord.
Eigen::Vector2d
alongSide(const std::vector<Eigen::Vector2d>& path, const Eigen::Vector2d& c0,
          const Eigen::Vector2d& c1, double s)
{
  const Eigen::Vector2d c = c0 + s * (c1 - c0);
  if (path.empty() || !((c1 - c0).norm() > 0.0))
    return c;
  const double at = std::clamp(s, 0.0, 1.0) * static_cast<double>(path.size() - 1);
  const Eigen::Vector2d q = path[static_cast<std::size_t>(std::lround(at))];
  const Eigen::Vector2d d = (c1 - c0).normalized(), r = q - c0;
  return std::fabs(r.x() * d.y() - r.y() * d.x()) <= kPathOffChordPx ? q : c;
}

} // namespace

void
InteriorQuad::lineAt(double s, Eigen::Vector2d& e0, Eigen::Vector2d& e1) const
{
  e0 = alongSide(path_a, a0, a1, s);
  e1 = alongSide(path_b, b0, b1, s);
}

namespace {

// Sample k of `steps` on the line e0 → e1: its pixel index, or -1 when it has no depth.
long
sampleAt(const OrganizedXYZ& xyz, const Eigen::Vector2d& e0, const Eigen::Vector2d& e1,
         int k, int steps)
{
  const Eigen::Vector2d q = e0 + (e1 - e0) * (static_cast<double>(k) / steps);
  const int u = detail::roundPx(q.x()), v = detail::roundPx(q.y());
  return validAt(xyz, u, v) ? static_cast<long>(v) * xyz.width + u : -1;
}

float
depthNear(const OrganizedXYZ& xyz, const Eigen::Vector2d& from,
          const Eigen::Vector2d& to)
{
  const int steps = static_cast<int>(std::ceil((to - from).norm()));
  for (int k = 0; k <= std::min(3, steps); ++k) {
    const Eigen::Vector2d q = from + (to - from) * (static_cast<double>(k) / steps);
    const int u = detail::roundPx(q.x()), v = detail::roundPx(q.y());
    if (validAt(xyz, u, v))
      return xyz.z[static_cast<std::size_t>(v) * xyz.width + u];
  }
  return NAN;
}

// What walkLine saw: samples taken, those without depth, and whether visit stopped it.
struct LineWalk {
  int missing = 0, samples = 0;
  bool stopped = false;
};

// The samples of the line e0 → e1 away from its ends (k = 2 … steps − 2 of `steps`, one
// per pixel of its length): visit(k, steps, pixel index) for each with depth, until it
// returns false; the others are counted as missing.
template <class Visit>
LineWalk
walkLine(const OrganizedXYZ& xyz, const Eigen::Vector2d& e0, const Eigen::Vector2d& e1,
         Visit&& visit)
{
  const int steps = static_cast<int>(std::ceil((e1 - e0).norm()));
  LineWalk w;
  for (int k = 2; k <= steps - 2; ++k) {
    ++w.samples;
    const long at = sampleAt(xyz, e0, e1, k, steps);
    if (at < 0) {
      ++w.missing;
      continue;
    }
    if (!visit(k, steps, static_cast<std::size_t>(at))) {
      w.stopped = true;
      break;
    }
  }
  return w;
}

// A broken line whose breaks all come from something nearer than the surface between
// its ends (an object on top of the target, or in front of it): the depth expected
// between the ends is their linear interpolation; no sample lies behind it (a gap
// between two objects), some lie in front by more than the jump threshold (the
// occluder), the face shows on both sides of it, and every depth edge or concave
// crease on the face lies within kOccluderReach samples of the occluder (its own
// outline and foot).
bool
occludedOnly(const OrganizedXYZ& xyz, const std::vector<std::uint32_t>& labels,
             const Eigen::Vector2d& e0, const Eigen::Vector2d& e1,
             const EdgeParams& edges)
{
  constexpr int kOccluderReach = 4;
  const float z0 = depthNear(xyz, e0, e1), z1 = depthNear(xyz, e1, e0);
  if (!std::isfinite(z0) || !std::isfinite(z1))
    return false;
  std::vector<int> occluder, edges_at, surface;
  const LineWalk walk = walkLine(xyz, e0, e1, [&](int k, int steps, std::size_t idx) {
    const double f = static_cast<double>(k) / steps;
    const float z = xyz.z[idx];
    const float ref = static_cast<float>(z0 + f * (z1 - z0));
    const float t = edges.jumpThreshold(ref);
    if (z > ref + t)
      return false; // behind the surface: a gap, not an occluder
    if (z < ref - t)
      occluder.push_back(k);
    else if (labels[idx] & (EDGE_CD_CONCAVE | EDGE_DD))
      edges_at.push_back(k);
    else
      surface.push_back(k);
    return true;
  });
  if (walk.stopped || occluder.empty() || 2 * walk.missing > walk.samples)
    return false;
  // The face shows on both sides of the occluder: two objects side by side, one taller,
  // look like an occluder reaching one end.
  constexpr int kSurfaceEachSide = 3;
  const int first = occluder.front(), last = occluder.back();
  int before = 0, after = 0;
  for (const int k : surface) {
    before += k < first;
    after += k > last;
  }
  if (before < kSurfaceEachSide || after < kSurfaceEachSide)
    return false;
  for (const int k : edges_at) {
    bool near = false;
    for (const int o : occluder)
      near |= std::abs(o - k) <= kOccluderReach;
    if (!near)
      return false;
  }
  return true;
}

// Whether the line e0 → e1, away from its ends, crosses a depth jump, a DD or concave
// CD pixel, or mostly missing depth.
bool
lineBroken(const OrganizedXYZ& xyz, const std::vector<std::uint32_t>& labels,
           const Eigen::Vector2d& e0, const Eigen::Vector2d& e1,
           const EdgeParams& edges)
{
  float prev = NAN;
  const LineWalk walk = walkLine(xyz, e0, e1, [&](int, int, std::size_t idx) {
    const float z = xyz.z[idx];
    // A concave crease or a depth edge between the contacts separates two surfaces
    // (touching or stacked objects): not one face to squeeze.
    if (labels[idx] & (EDGE_CD_CONCAVE | EDGE_DD | EDGE_DD_OCCLUDED))
      return false;
    if (std::isfinite(prev) &&
        std::fabs(z - prev) > edges.jumpThreshold(std::min(z, prev)))
      return false;
    prev = z;
    return true;
  });
  return walk.stopped || (walk.samples > 0 && 10 * walk.missing > 3 * walk.samples);
}

} // namespace

// Walk five lines from contact region 0 to region 1. Two objects side by side or
// stacked, or an occluder between the contacts, break them; two of five broken lines
// reject the pair, unless every broken line is broken only by something in front of the
// surface (Occluded: the hand may still fit, the collision test decides).
Interior
interiorContinuity(const OrganizedXYZ& xyz, const std::vector<std::uint32_t>& labels,
                   const InteriorQuad& quad, const EdgeParams& edges,
                   bool tell_occluded)
{
  int broken = 0, occluded = 0;
  for (double s : {0.2, 0.35, 0.5, 0.65, 0.8}) {
    Eigen::Vector2d e0, e1;
    quad.lineAt(s, e0, e1);
    if (!lineBroken(xyz, labels, e0, e1, edges))
      continue;
    ++broken;
    occluded += tell_occluded && occludedOnly(xyz, labels, e0, e1, edges);
  }
  if (broken < 2)
    return Interior::Continuous;
  return occluded == broken ? Interior::Occluded : Interior::Broken;
}

bool
interiorContinuous(const OrganizedXYZ& xyz, const std::vector<std::uint32_t>& labels,
                   const InteriorQuad& quad, const EdgeParams& edges)
{
  return interiorContinuity(xyz, labels, quad, edges, false) == Interior::Continuous;
}

// Both contact regions and the surface between them, each pixel once (repeated points
// make RANSAC draw degenerate samples).
void
approachPlanePixels(const OrganizedXYZ& xyz, const std::array<ContactRegion, 2>& r,
                    const InteriorQuad& quad, const PlaneParams& p,
                    std::vector<int>& plane_px, const EdgeParams* skip_nearer)
{
  plane_px.clear();
  for (const ContactRegion& rr : r)
    for (const auto& q : rr.pixels)
      if (validAt(xyz, q.x(), q.y()))
        plane_px.push_back(q.y() * xyz.width + q.x());
  const Eigen::Vector2d &a0 = quad.a0, &a1 = quad.a1, &b0 = quad.b0, &b1 = quad.b1;
  const double along = std::max((a1 - a0).norm(), (b1 - b0).norm());
  const double across = std::max((b0 - a0).norm(), (b1 - a1).norm());
  const int na = std::max(1, static_cast<int>(along / p.interior_step_px));
  const int nc = std::max(1, static_cast<int>(across / p.interior_step_px));
  for (int ia = 0; ia <= na; ++ia) {
    const double s = static_cast<double>(ia) / na;
    const Eigen::Vector2d e0 = a0 + s * (a1 - a0), e1 = b0 + s * (b1 - b0);
    const float z0 = skip_nearer ? depthNear(xyz, e0, e1) : NAN;
    const float z1 = skip_nearer ? depthNear(xyz, e1, e0) : NAN;
    for (int ic = 1; ic < nc; ++ic) {
      const double q = static_cast<double>(ic) / nc;
      const Eigen::Vector2d px = e0 + q * (e1 - e0);
      const int u = detail::roundPx(px.x()), v = detail::roundPx(px.y());
      if (!validAt(xyz, u, v))
        continue;
      if (skip_nearer && std::isfinite(z0) && std::isfinite(z1)) {
        const float ref = static_cast<float>(z0 + q * (z1 - z0));
        const float t = skip_nearer->jumpThreshold(ref);
        if (xyz.z[static_cast<std::size_t>(v) * xyz.width + u] < ref - t)
          continue; // the occluder, not the surface between the contacts
      }
      plane_px.push_back(v * xyz.width + u);
    }
  }
  std::sort(plane_px.begin(), plane_px.end());
  plane_px.erase(std::unique(plane_px.begin(), plane_px.end()), plane_px.end());
}

} // namespace stages
} // namespace edgegrasp
