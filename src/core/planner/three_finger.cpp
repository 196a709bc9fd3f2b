// Three-finger hands in metres (METHOD steps 9–11 for a triangular grasp): contact
// regions, interior, the approach plane through the three regions, the hand placed on
// that plane by its finger layout, the metric force-focus test and the pose.
#include "frame_access.h"

#include <edgegrasp/filters/detail/simd.h>
#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/planner_stages.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <functional>

namespace edgegrasp {
namespace stages {

using namespace edgegrasp::filters;
using detail::clamp01;
using detail::kDeg;
using detail::segmentLength3d;
using detail::validAt;

namespace {

// Contact regions shorter than this in the image (px) take their direction on the
// approach plane from their segment (threeFingerGrasp).
constexpr double kShortRegionPx = 16.0;

double
wrapDeg(double a)
{
  a = std::fmod(a, 360.0);
  if (a > 180.0)
    a -= 360.0;
  if (a <= -180.0)
    a += 360.0;
  return a;
}

double
angleDeg(const Eigen::Vector2d& a, const Eigen::Vector2d& b)
{
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) / kDeg;
}

// A contact region seen on the approach plane.
struct Region2 {
  std::vector<Eigen::Vector2d> pts;
  /** Each point's height above the plane (along the approach, toward the hand). */
  std::vector<double> height;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Vector2d dir = Eigen::Vector2d::UnitX(); ///< along the edge
  Eigen::Vector2d n = Eigen::Vector2d::UnitY();   ///< inward (the finger force)
  bool dd = false;
};

// The hand on the plane: rotation, centre, and each finger's stroke and contact.
struct Placement {
  double quality = -1; ///< smallest of the friction and stroke margins, in [0, 1]
  double theta_deg = 0;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  /** Finger directions (from the axis), pad centres and contacts (where the pads
   * touch). */
  std::array<Eigen::Vector2d, 3> d, p, q;
  std::array<double, 3> r = {0, 0, 0};
  /** Where each pad touches along its finger's direction (linked jaws: up to 2 mm
   * short of the common stroke r) and where its contact lies across it, from the hand
   * centre. */
  std::array<double, 3> rc = {0, 0, 0};
  std::array<double, 3> lat = {0, 0, 0};
  /** And the contact's height above the plane. */
  std::array<double, 3> h = {0, 0, 0};
  /** The part of rc beyond the last pixel that sees the object (a DD contact's
   * silhouette, one pixel; 0 otherwise): the contact, the observed point, lies that
   * much short of where the pad touches. */
  std::array<double, 3> silhouette = {0, 0, 0};
  std::array<double, 3> friction_deg = {0, 0, 0};
  std::array<int, 3> region = {0, 1, 2};
  bool strokes_ok = false;
};

// What identifies a placement (placeAt(h, region, theta_deg) gives it again), with the
// hand's centre and its fingers' directions and pads.
struct PlacementKey {
  double quality = -1;
  double theta_deg = 0;
  std::array<int, 3> region = {0, 1, 2};
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  std::array<Eigen::Vector2d, 3> d, p;
};

PlacementKey
keyOf(const Placement& pl)
{
  return {pl.quality, pl.theta_deg, pl.region, pl.c, pl.d, pl.p};
}

// Whether some finger of `a` matches no finger of `b`. Two fingers match when their
// directions lie less than apart_deg apart and their pads less than a turn by apart_deg
// moves the pad of `a` about its hand's axis (the chord at the pad's distance from the
// axis, at least `pad_m` — the pad's own width — for a pad at the axis). Fingers, not
// the hand's rotation, are compared: a hand may be symmetric (three linked jaws at
// 120°, turned by 120° with the contacts handed on, is the same hand), and its pads may
// stay on their contacts while the hand turns.
bool
fingersApart(const PlacementKey& a, const PlacementKey& b, double apart_deg,
             double pad_m)
{
  const double chord = 2.0 * std::sin(0.5 * apart_deg * kDeg);
  const double cos_apart = std::cos(apart_deg * kDeg);
  for (int f = 0; f < 3; ++f) {
    const double moved = chord * std::max((a.p[f] - a.c).norm(), pad_m);
    bool matched = false;
    for (int g = 0; g < 3; ++g)
      matched |= a.d[f].dot(b.d[g]) > cos_apart && (a.p[f] - b.p[g]).norm() < moved;
    if (!matched)
      return true;
  }
  return false;
}

// Pixels the plane is fitted to: the contact regions' valid ones, each once, sorted.
// Not the surface between them: over a curved part (a sphere's cap) the points inside
// the triangle bulge toward the camera, and the least-squares plane of a narrow
// triangle over a dome tilts toward its long side (a 3 cm sphere's came out 81° off
// the optical axis, the contacts squeezed onto a line); the fingertips act in the
// plane through the contacts.
void
planePixels(const OrganizedXYZ& xyz, const std::array<ContactRegion, 3>& r, int count,
            std::vector<int>& px)
{
  px.clear();
  for (int k = 0; k < count; ++k)
    for (const auto& q : r[k].pixels)
      if (validAt(xyz, q.x(), q.y()))
        px.push_back(q.y() * xyz.width + q.x());
  std::sort(px.begin(), px.end());
  px.erase(std::unique(px.begin(), px.end()), px.end());
}

// Where finger f touches region `g` for a hand centre c: the outermost point under its
// pad along its direction (the 90th percentile from the axis, robust to a stray pixel),
// its distance along d as the stroke and its offset across d (on a curved part a flat
// pad touches off its centre line). False when the pad covers fewer than two of the
// region's points.
bool
padStroke(const Region2& g, const Eigen::Vector2d& c, const Eigen::Vector2d& d,
          double offset, double half_width, std::vector<Eigen::Vector3d>& buf,
          double& r, double& lateral, double& height)
{
  const Eigen::Vector2d l(-d.y(), d.x());
  buf.clear();
  for (std::size_t i = 0; i < g.pts.size(); ++i) {
    const Eigen::Vector2d& q = g.pts[i];
    const double across = (q - c).dot(l);
    if (std::fabs(across - offset) <= half_width)
      buf.emplace_back((q - c).dot(d), across, g.height[i]);
  }
  if (buf.size() < 2)
    return false;
  const std::size_t at = buf.size() - 1 - buf.size() / 10;
  std::nth_element(
      buf.begin(), buf.begin() + at, buf.end(),
      [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a.x() < b.x(); });
  r = buf[at].x();
  lateral = buf[at].y();
  height = buf[at].z();
  return true;
}

// The smallest stroke margin (m; negative: out of range) after the hand centre moves
// by (sx, sy) on the plane; dx, dy, r: the three fingers' directions and strokes.
inline double
marginAt(const double* dx, const double* dy, const double* r, double min_stroke,
         double max_stroke, double sx, double sy)
{
  double m = 1e9;
  for (int f = 0; f < 3; ++f) {
    const double rf = r[f] - (dx[f] * sx + dy[f] * sy);
    m = std::min(m, std::min(rf - min_stroke, max_stroke - rf));
  }
  return m;
}

double
strokeMargin(const ThreeFingerLayout& L, const std::array<double, 3>& r,
             const std::array<Eigen::Vector2d, 3>& d, const Eigen::Vector2d& shift)
{
  const double dx[3] = {d[0].x(), d[1].x(), d[2].x()};
  const double dy[3] = {d[0].y(), d[1].y(), d[2].y()};
  return marginAt(dx, dy, r.data(), L.min_stroke_m, L.max_stroke_m, shift.x(),
                  shift.y());
}

// marginAt the shifts (sx, y0 + step·j), j = -k .. k, into row[0 .. 2k], in a loop that
// vectorizes.
EDGEGRASP_ROW_KERNEL void
marginRow(double sx, double y0, double step, int k, const double* __restrict dx,
          const double* __restrict dy, const double* __restrict r, double min_stroke,
          double max_stroke, double* __restrict row)
{
  for (int j = -k; j <= k; ++j)
    row[j + k] = marginAt(dx, dy, r, min_stroke, max_stroke, sx,
                          y0 + step * static_cast<double>(j));
}

// The centre shift that maximizes strokeMargin: a grid of 4 mm (coarser for strokes
// longer than 8 cm: at most 41 × 41 points) as far as the stroke range in every
// direction, then a 1 mm grid around its best; each grid's shortest shift among
// margins within 0.1 mm of its best (an opposed hand's strokes do not change across
// its closing direction).
Eigen::Vector2d
balancingShift(const ThreeFingerLayout& L, const std::array<double, 3>& r,
               const std::array<Eigen::Vector2d, 3>& d)
{
  Eigen::Vector2d best = Eigen::Vector2d::Zero();
  // Each grid point's margin is computed once (marginRow) and kept for the second
  // sweep.
  std::vector<double> margin;
  const double dx[3] = {d[0].x(), d[1].x(), d[2].x()};
  const double dy[3] = {d[0].y(), d[1].y(), d[2].y()};
  auto search = [&](const Eigen::Vector2d around, double step, int k) {
    const int n = 2 * k + 1;
    margin.resize(static_cast<std::size_t>(n) * n);
    double top = -1e9;
    for (int i = -k; i <= k; ++i) {
      double* row = margin.data() + static_cast<std::size_t>(i + k) * n;
      marginRow(around.x() + step * static_cast<double>(i), around.y(), step, k, dx, dy,
                r.data(), L.min_stroke_m, L.max_stroke_m, row);
      for (int j = 0; j < n; ++j)
        top = std::max(top, row[j]);
    }
    double shortest = 1e9;
    std::size_t at = 0;
    for (int i = -k; i <= k; ++i)
      for (int j = -k; j <= k; ++j, ++at) {
        if (margin[at] < top - 1e-4)
          continue;
        const Eigen::Vector2d s = around + step * Eigen::Vector2d(i, j);
        if (s.squaredNorm() < shortest) {
          shortest = s.squaredNorm();
          best = s;
        }
      }
  };
  const double range = L.max_stroke_m - L.min_stroke_m;
  const double coarse = std::max(0.004, range / 20.0);
  search(Eigen::Vector2d::Zero(), coarse, static_cast<int>(std::ceil(range / coarse)));
  search(best, 0.001, static_cast<int>(std::ceil(coarse / 0.001)));
  return best;
}

// The approach plane's own 2D frame: e1 × e2 = a3, the approach (away from the
// camera); o is the regions' centroid on the plane.
struct PlaneFrame {
  Eigen::Vector3d o, e1, e2, a3;
  Eigen::Vector2d
  to2(const Eigen::Vector3d& q) const
  {
    return Eigen::Vector2d((q - o).dot(e1), (q - o).dot(e2));
  }
  Eigen::Vector3d
  to3(const Eigen::Vector2d& q) const
  {
    return o + q.x() * e1 + q.y() * e2;
  }
  Eigen::Vector3d
  dir3(const Eigen::Vector2d& v) const
  {
    return v.x() * e1 + v.y() * e2;
  }
};

PlaneFrame
planeFrame(const ApproachPlane& plane, const std::array<ContactRegion, 3>& r, int count)
{
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int k = 0; k < count; ++k)
    centroid += r[k].centre / count;
  PlaneFrame F;
  F.a3 = plane.normal.dot(centroid) > 0 ? plane.normal : Eigen::Vector3d(-plane.normal);
  F.o = centroid - (plane.normal.dot(centroid) + plane.offset) * plane.normal;
  F.e1 = Eigen::Vector3d::UnitX() - F.a3.x() * F.a3;
  if (F.e1.norm() < 1e-3)
    F.e1 = Eigen::Vector3d::UnitY() - F.a3.y() * F.a3;
  F.e1.normalize();
  F.e2 = F.a3.cross(F.e1);
  return F;
}

// A shared edge carries two pads side by side: they may stand on the edge beyond the
// part facing the thumb (region r1), as far as the hand reaches sideways.
ContactRegion
sharedEdgeRegion(const OrganizedXYZ& xyz, const Segment& s, const TripleCandidate& t,
                 const ContactRegion& r1, const CameraIntrinsics& camera,
                 const GripperProfile& gripper, const PlannerParams& P,
                 const EdgeParams& edges, const MixedPixelFixes* fixes)
{
  const ThreeFingerLayout& L = gripper.three;
  double side = 0;
  for (int f = 1; f < 3; ++f)
    side =
        std::max(side, std::fabs(L.offsetM(f)) +
                           L.max_stroke_m * std::fabs(std::sin(L.angleDeg(f) * kDeg)));
  side += 0.5 * gripper.finger_width_m;
  const float px = static_cast<float>(side * camera.fx / std::max(0.05, r1.centre.z()));
  ContactRegion wide;
  if (!contactRegion(xyz, s, t.n[1], std::max(0.0f, t.lo[1] - px),
                     std::min(s.lengthPx(), t.hi[1] + px), P.contacts, edges, wide,
                     fixes))
    wide = r1;
  return wide;
}

// Each region on the plane: its points and heights (region 1 of a shared edge: the
// wide one's), mean, direction and inward normal. False when a region has no
// direction.
bool
regionsOnPlane(const std::vector<Segment>& segments, const TripleCandidate& t,
               const std::array<ContactRegion, 3>& r, const ContactRegion& wide,
               bool shared, int count, const ApproachPlane& plane, const PlaneFrame& F,
               const CameraIntrinsics& camera, std::array<Region2, 3>& g2)
{
  for (int k = 0; k < count; ++k) {
    Region2& q = g2[k];
    q.dd = segments[t.ids[k]].edge_type == EDGE_DD;
    for (const auto& pt : r[k].points)
      q.mean += F.to2(pt) / static_cast<double>(r[k].points.size());
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (const auto& pt : r[k].points)
      cov += (F.to2(pt) - q.mean) * (F.to2(pt) - q.mean).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
    // A short region, or points that (nearly) coincide, have no reliable direction of
    // their own (points a pixel apart, shifted by the mixed-pixel fix: a 3.4 cm
    // sphere's two regions came out 116° apart on the plane where their segments are
    // 150° apart in the image): the segment's, its line through the region's centre
    // pixel cast onto the plane (its own when the rays graze the plane).
    const Eigen::Vector4d& ends = r[k].px_segment;
    const bool own = es.eigenvalues()[1] > 1e-10;
    bool cast = false;
    if ((ends.head<2>() - ends.tail<2>()).norm() < kShortRegionPx || !own) {
      // Each ray meets the plane in front of the camera, not at a grazing angle.
      const Eigen::Vector2d sd = segments[t.ids[k]].direction().cast<double>();
      auto onPlane = [&](const Eigen::Vector2d& uv, Eigen::Vector3d& at) {
        const Eigen::Vector3d ray =
            Eigen::Vector3d((uv.x() - camera.cx) / camera.fx,
                            (uv.y() - camera.cy) / camera.fy, 1.0)
                .normalized();
        const double cosine = plane.normal.dot(ray);
        if (!(std::fabs(cosine) > 0.05))
          return false;
        const double along = -plane.offset / cosine;
        at = along * ray;
        return along > 0;
      };
      Eigen::Vector3d a, b;
      if (onPlane(r[k].centre_px + 2.0 * sd, a) &&
          onPlane(r[k].centre_px - 2.0 * sd, b)) {
        q.dir = Eigen::Vector2d((a - b).dot(F.e1), (a - b).dot(F.e2));
        cast = q.dir.norm() > 1e-12 && q.dir.allFinite();
      }
    }
    if (cast)
      q.dir.normalize();
    else if (own)
      q.dir = es.eigenvectors().col(1).normalized();
    else
      return false;
    for (const auto& pt : (shared && k == 1 ? wide : r[k]).points) {
      q.pts.push_back(F.to2(pt));
      q.height.push_back((pt - F.o).dot(F.a3));
    }
  }
  for (int k = 0; k < count; ++k) {
    Eigen::Vector2d others = Eigen::Vector2d::Zero();
    for (int j = 0; j < count; ++j)
      if (j != k)
        others += g2[j].mean / (count - 1);
    Eigen::Vector2d nrm(-g2[k].dir.y(), g2[k].dir.x());
    g2[k].n = nrm.dot(others - g2[k].mean) >= 0 ? nrm : Eigen::Vector2d(-nrm);
  }
  return true;
}

// What every hand placement for one triple shares.
struct HandContext {
  const std::array<Region2, 3>& g2;
  int count;
  bool shared;
  const ThreeFingerLayout& L;
  double finger_width;
  double half_pad;
  double stroke_half;
  /** The friction cone's half-angle (deg), and the same less the profile's margin:
   * the rotations swept keep every finger within the latter. */
  double phi, phi_hand;
  std::array<double, 3> alpha, ell; ///< each finger's angle and line offset
  const PlaneFrame& F;
  const CameraIntrinsics& camera;
};

// The hand centre for the fingers' directions pl.d: each finger's line crosses its
// region's line at parameter t_f(c) and stroke r_f(c), both linear in c; least
// squares on t_f = 0 (a shared region: the two fingers' mean) and, weaker, on every
// r_f at mid-stroke (what the lines leave free, such as the position between two
// parallel faces, goes to balancing the strokes). False when a finger runs along its
// region.
bool
centreByLeastSquares(const HandContext& h, const std::array<int, 3>& perm,
                     Placement& pl)
{
  Eigen::Matrix2d A = Eigen::Matrix2d::Identity() * 1e-6;
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  std::array<Eigen::Vector2d, 3> grad, rgrad;
  std::array<double, 3> t0, r0;
  for (int f = 0; f < 3; ++f) {
    const Region2& q = h.g2[perm[f]];
    const Eigen::Vector2d l(-pl.d[f].y(), pl.d[f].x());
    // c + ell l + rr d = mean + tt dir  →  [d, −dir] [rr; tt] = mean − c − ell l.
    Eigen::Matrix2d M;
    M.col(0) = pl.d[f];
    M.col(1) = -q.dir;
    if (std::fabs(M.determinant()) < 1e-6)
      return false;
    const Eigen::Matrix2d Mi = M.inverse();
    t0[f] = Mi.row(1).dot(q.mean - h.ell[f] * l);
    grad[f] = -Mi.row(1).transpose();
    r0[f] = Mi.row(0).dot(q.mean - h.ell[f] * l);
    rgrad[f] = -Mi.row(0).transpose();
  }
  Eigen::Vector2d mean_all = Eigen::Vector2d::Zero();
  for (int k = 0; k < h.count; ++k)
    mean_all += h.g2[k].mean / h.count;
  b += 1e-6 * mean_all;
  auto row = [&](const Eigen::Vector2d& gr, double rhs, double w = 1.0) {
    A += w * gr * gr.transpose();
    b += w * gr * rhs;
  };
  const double mid_stroke = 0.5 * (h.L.min_stroke_m + h.L.max_stroke_m);
  for (int f = 0; f < 3; ++f)
    row(rgrad[f], mid_stroke - r0[f], 1.0);
  if (h.shared) {
    row(grad[0], -t0[0]);
    row(0.5 * (grad[1] + grad[2]), -0.5 * (t0[1] + t0[2]));
  }
  else
    for (int f = 0; f < 3; ++f)
      row(grad[f], -t0[f]);
  pl.c = A.ldlt().solve(b);
  return true;
}

// The pads where they touch for the centre pl.c (padStroke). False when a pad covers
// fewer than two of its region's points.
bool
touchPads(const HandContext& h, Placement& pl, std::vector<Eigen::Vector3d>& buf)
{
  for (int f = 0; f < 3; ++f) {
    const Region2& q = h.g2[pl.region[f]];
    if (!padStroke(q, pl.c, pl.d[f], h.ell[f], h.half_pad, buf, pl.r[f], pl.lat[f],
                   pl.h[f]))
      return false;
    // DD: the silhouette lies one pixel beyond the last pixel centre that sees the
    // object (as placeContacts does for jaws); the stroke goes there.
    pl.silhouette[f] = 0;
    if (q.dd) {
      const Eigen::Vector3d d3 = h.F.dir3(pl.d[f]);
      const double z = std::max(0.05, h.F.to3(pl.c + pl.r[f] * pl.d[f]).z());
      pl.silhouette[f] =
          z / h.camera.fx * std::sqrt(std::max(0.0, 1.0 - d3.z() * d3.z()));
      pl.r[f] += pl.silhouette[f];
    }
  }
  return true;
}

// The hand at rotation theta_deg with fingers on regions perm: its centre, the pads
// where they touch, strokes and quality. False when the fingers cannot be placed (no
// centre, a pad off its region, linked strokes that disagree, pads that overlap).
bool
placeAt(const HandContext& h, const std::array<int, 3>& perm, double theta_deg,
        std::vector<Eigen::Vector3d>& buf, Placement& pl)
{
  const ThreeFingerLayout& L = h.L;
  pl.region = perm;
  pl.theta_deg = theta_deg;
  for (int f = 0; f < 3; ++f) {
    const double ang = (pl.theta_deg - h.alpha[f]) * kDeg;
    pl.d[f] = Eigen::Vector2d(std::cos(ang), std::sin(ang));
    pl.friction_deg[f] = angleDeg(-pl.d[f], h.g2[perm[f]].n);
  }
  if (!centreByLeastSquares(h, perm, pl))
    return false;
  // Linked fingers: shift the centre so every pad touches at once ([d_f, 1] [dc; r] =
  // r_f) and look again, three times, then accept the strokes when they agree within
  // 2 mm (the first pad to touch centres the part).
  bool ok = true;
  for (int round = 0; round < (L.linked ? 4 : 1); ++round) {
    ok = touchPads(h, pl, buf);
    if (!ok || !L.linked || round == 3)
      break;
    Eigen::Matrix3d M;
    Eigen::Vector3d rhs;
    for (int f = 0; f < 3; ++f) {
      M.row(f) << pl.d[f].x(), pl.d[f].y(), 1.0;
      rhs[f] = pl.r[f];
    }
    if (std::fabs(M.determinant()) < 1e-6) {
      ok = false;
      break;
    }
    pl.c += M.partialPivLu().solve(rhs).head<2>();
  }
  if (!ok)
    return false;
  // Independent fingers with a stroke out of range: the least squares weighs the two
  // fingers on one side against the thumb (on 4.1–4.4 cm spheres the thumb came out
  // at 4.5–5.1 cm, its fingers at 3.3–4.0). Shift the centre by the δ that maximizes
  // the smallest stroke margin (each stroke becomes r_f − d_f·δ; the smallest shift
  // among equals), and touch again. The shifted placement replaces this one only when
  // its pads touch with a larger margin (the linear model ignores that the pads slide
  // across a curved part).
  const double margin0 = strokeMargin(L, pl.r, pl.d, Eigen::Vector2d::Zero());
  if (!L.linked && margin0 < 0) {
    const Eigen::Vector2d shift = balancingShift(L, pl.r, pl.d);
    if (shift.squaredNorm() > 0) {
      const Placement before = pl;
      pl.c += shift;
      if (!touchPads(h, pl, buf) ||
          !(strokeMargin(L, pl.r, pl.d, Eigen::Vector2d::Zero()) > margin0))
        pl = before;
    }
  }
  if (L.linked) {
    const double r_max = *std::max_element(pl.r.begin(), pl.r.end());
    const double r_min = *std::min_element(pl.r.begin(), pl.r.end());
    if (r_max - r_min > 0.002)
      return false;
    pl.rc = pl.r;
    pl.r = {r_max, r_max, r_max};
  }
  else
    pl.rc = pl.r;
  // The contact is the observed point under the pad, not the silhouette beyond it: on
  // the synthetic cylinders and spheres the silhouette put the contacts 1.4 mm (clean)
  // and 1.9 mm (noisy) outside the true surface (median), the observed points 0.0 and
  // 0.1 mm inside.
  for (int f = 0; f < 3; ++f) {
    const Eigen::Vector2d l(-pl.d[f].y(), pl.d[f].x());
    pl.p[f] = pl.c + h.ell[f] * l + pl.r[f] * pl.d[f];
    pl.q[f] = pl.c + pl.lat[f] * l + (pl.rc[f] - pl.silhouette[f]) * pl.d[f];
  }
  // No two pads overlap (two on one edge, or fingers converging at small strokes), and
  // every contact lies under its pad (the linked shift moved the pads).
  for (int a = 0; a < 3; ++a) {
    if (!(std::fabs(pl.lat[a] - h.ell[a]) <= h.half_pad + 1e-9))
      return false;
    for (int b = a + 1; b < 3; ++b)
      if (!((pl.p[a] - pl.p[b]).norm() >= h.finger_width))
        return false;
  }
  double fric = 1.0, stroke = 1.0;
  for (int f = 0; f < 3; ++f) {
    fric = std::min(fric, (h.phi - pl.friction_deg[f]) / h.phi);
    stroke =
        std::min(stroke, std::min(pl.r[f] - L.min_stroke_m, L.max_stroke_m - pl.r[f]) /
                             h.stroke_half);
  }
  pl.strokes_ok = stroke >= 0;
  pl.quality = std::min(fric, std::max(0.0, stroke));
  return true;
}

// The hand: every assignment of fingers to regions, every rotation about the approach
// (1° steps) that keeps each finger's closing direction inside its contact's friction
// cone (by the profile's friction_margin_deg), placed by placeAt. `best`: the best
// placement with every stroke in range; `best_any`: the first placement otherwise
// (quality < 0: none); `all` (if given): every placement with its strokes in range.
void
placeHand(const HandContext& h, Placement& best, Placement& best_any,
          std::vector<PlacementKey>* all)
{
  std::vector<std::array<int, 3>> perms;
  if (h.shared)
    perms.push_back({0, 1, 1});
  else {
    std::array<int, 3> q = {0, 1, 2};
    do
      perms.push_back(q);
    while (std::next_permutation(q.begin(), q.end()));
  }
  std::vector<Eigen::Vector3d> buf;
  for (const auto& perm : perms) {
    std::array<double, 3> centre_deg;
    for (int f = 0; f < 3; ++f) {
      const Eigen::Vector2d& nk = h.g2[perm[f]].n;
      centre_deg[f] = std::atan2(nk.y(), nk.x()) / kDeg + h.alpha[f] - 180.0;
    }
    double lo = -1e9, hi = 1e9;
    for (int f = 0; f < 3; ++f) {
      const double cf = centre_deg[0] + wrapDeg(centre_deg[f] - centre_deg[0]);
      lo = std::max(lo, cf - h.phi_hand);
      hi = std::min(hi, cf + h.phi_hand);
    }
    if (lo > hi)
      continue;
    const int steps = std::max(1, static_cast<int>(std::ceil(hi - lo)));
    for (int s = 0; s <= steps; ++s) {
      Placement pl;
      if (!placeAt(h, perm, lo + (hi - lo) * s / steps, buf, pl))
        continue;
      if (!pl.strokes_ok) {
        if (best_any.quality < 0)
          best_any = pl;
        continue;
      }
      if (pl.quality > best.quality)
        best = pl;
      if (all)
        all->push_back(keyOf(pl));
    }
  }
}

// The index of the best placement of `all` not yet used (quality, then the sweep's
// order) with a finger apart from every placement in `tried` (fingersApart), marked
// used; -1 when none is left.
int
nextApart(const std::vector<PlacementKey>& all, std::vector<char>& used,
          const std::vector<PlacementKey>& tried, double apart_deg, double pad_m)
{
  int next = -1;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (used[i] || !(all[i].quality >= 0) ||
        (next >= 0 && !(all[i].quality > all[static_cast<std::size_t>(next)].quality)))
      continue;
    bool apart = true;
    for (const PlacementKey& k : tried)
      apart = apart && fingersApart(all[i], k, apart_deg, pad_m);
    if (apart)
      next = static_cast<int>(i);
  }
  if (next >= 0)
    used[static_cast<std::size_t>(next)] = 1;
  return next;
}

// The grasp of placement `best` (its contacts' normals cn, the force-closure margin).
void
graspFromPlacement(const OrganizedXYZ& xyz, const std::vector<Segment>& segments,
                   const TripleCandidate& t, const std::array<ContactRegion, 3>& r,
                   int count, bool shared, const ApproachPlane& plane,
                   const PlaneFrame& F, const Placement& best,
                   const std::array<Eigen::Vector2d, 3>& cn, double phi, double margin,
                   const CameraIntrinsics& camera, const GripperProfile& gripper,
                   Grasp& g)
{
  g = Grasp{};
  g.contacts.resize(3);
  g.fingers.resize(3);
  g.segment_length_m.assign(3, 0.0);
  g.position = F.to3(best.c);
  g.approach = F.a3;
  g.closing = F.dir3(-best.d[0]).normalized();
  g.third = g.closing.cross(g.approach);
  g.orientation = detail::frameRotation(g.third, g.closing, g.approach);
  g.pregrasp_position = g.position - gripper.pregrasp_backoff_m * g.approach;
  Eigen::Vector2d focus;
  double focus_margin = 0;
  g.has_focus = forceFocus(best.q, cn, phi, focus, focus_margin);
  if (g.has_focus)
    g.focus = F.to3(focus);
  double worst = 0;
  for (int f = 0; f < 3; ++f) {
    const int k = best.region[f];
    const Segment& s = segments[t.ids[k]];
    Finger& fi = g.fingers[f];
    // The hand is rigid: every pad at the plane's height, as its pose and the palm.
    fi.tip = F.to3(best.p[f]);
    fi.closing = F.dir3(-best.d[f]).normalized();
    fi.stroke_m = best.r[f];
    Contact& ct = g.contacts[f];
    ct.point = F.to3(best.q[f]) + best.h[f] * F.a3;
    ct.pixel = Eigen::Vector2d(camera.fx * ct.point.x() / ct.point.z() + camera.cx,
                               camera.fy * ct.point.y() / ct.point.z() + camera.cy);
    ct.pixel_segment = r[k].px_segment;
    ct.edge_type = s.edge_type;
    ct.segment_id = s.id;
    g.segment_length_m[f] = segmentLength3d(xyz, s);
    worst = std::max(worst, best.friction_deg[f]);
  }
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b)
      g.width_m =
          std::max(g.width_m, (g.contacts[a].point - g.contacts[b].point).norm());
  g.plane_rms_m = plane.rms_m;
  g.plane_inlier_ratio = plane.inlier_ratio;
  g.friction_angle_deg = std::max(worst, phi - margin);
  g.overlap_m = r[0].length_m;
  for (int k = 1; k < count; ++k)
    g.overlap_m = std::min(g.overlap_m, r[k].length_m / (shared ? 2.0 : 1.0));
  g.approach_angle_deg =
      std::acos(clamp01(g.approach.dot(g.position.normalized()))) / kDeg;
}

// The hand's context on the plane frame F for regions g2, with friction cone phi (deg).
HandContext
handContext(const std::array<Region2, 3>& g2, int count, bool shared,
            const GripperProfile& gripper, double phi, const PlaneFrame& F,
            const CameraIntrinsics& camera)
{
  const ThreeFingerLayout& L = gripper.three;
  HandContext h{g2,
                count,
                shared,
                L,
                gripper.finger_width_m,
                0.5 * gripper.finger_width_m,
                0.5 * (L.max_stroke_m - L.min_stroke_m),
                phi,
                std::max(0.0, phi - L.friction_margin_deg),
                {},
                {},
                F,
                camera};
  for (int f = 0; f < 3; ++f) {
    h.alpha[f] = L.angleDeg(f);
    h.ell[f] = L.offsetM(f);
  }
  return h;
}

// After the best placement collided (or put a finger beneath an object): the others of
// `all`, best first, each in force closure and with a finger apart from every one tried
// before (nextApart), up to `retries` tried, until `later` keeps one (it replaces `g`).
// `build` makes a placement's grasp. Kept when one is kept, else `first` (the best
// placement's stage).
template <typename Build>
CandidateStage
placeAgain(const HandContext& h, const Placement& best,
           const std::vector<PlacementKey>& all, int retries, double apart_deg,
           double pad_m, const Build& build,
           const std::function<CandidateStage(Grasp&)>& later, CandidateStage first,
           Grasp& g)
{
  std::vector<PlacementKey> tried = {keyOf(best)};
  std::vector<char> used(all.size(), 0);
  std::vector<Eigen::Vector3d> buf;
  for (int n = 0; n < retries;) {
    const int i = nextApart(all, used, tried, apart_deg, pad_m);
    if (i < 0)
      break;
    const PlacementKey& k = all[static_cast<std::size_t>(i)];
    Placement pl;
    if (!placeAt(h, k.region, k.theta_deg, buf, pl) || !pl.strokes_ok)
      continue;
    std::array<Eigen::Vector2d, 3> kn;
    for (int f = 0; f < 3; ++f)
      kn[f] = h.g2[pl.region[f]].n;
    double m = 0;
    if (!forceClosure(pl.q, kn, h.phi, m))
      continue;
    tried.push_back(keyOf(pl));
    ++n;
    Grasp other;
    build(pl, kn, m, other);
    if (later(other) == CandidateStage::Kept) {
      g = std::move(other);
      return CandidateStage::Kept;
    }
  }
  return first;
}

} // namespace

bool
threeFingerGrasp(const OrganizedXYZ& xyz, const std::vector<std::uint32_t>& labels,
                 const std::vector<Segment>& segments, const TripleCandidate& t,
                 const CameraIntrinsics& camera, const GripperProfile& gripper,
                 const PlannerParams& P, const EdgeParams& edges, PlanStats& st,
                 Grasp& g, CandidateStage* failed,
                 const std::function<CandidateStage(Grasp&)>& later,
                 const MixedPixelFixes* fixes)
{
  auto fail = [failed](CandidateStage stage) {
    if (failed)
      *failed = stage;
    return false;
  };
  const ThreeFingerLayout& L = gripper.three;
  const bool shared = t.ids[1] == t.ids[2];
  const int count = shared ? 2 : 3;
  std::array<ContactRegion, 3> r;
  for (int k = 0; k < count; ++k)
    if (!contactRegion(xyz, segments[t.ids[k]], t.n[k], t.lo[k], t.hi[k], P.contacts,
                       edges, r[k], fixes))
      return fail(CandidateStage::Contacts);
  ++st.pass_contacts;
  const double reach = 2.0 * L.max_stroke_m;
  for (int a = 0; a < count; ++a)
    for (int b = a + 1; b < count; ++b)
      if ((r[a].centre - r[b].centre).norm() > 1.2 * reach + 0.01)
        return fail(CandidateStage::TooWide);
  // One surface between every two regions.
  for (int a = 0; a < count; ++a)
    for (int b = a + 1; b < count; ++b) {
      const std::array<ContactRegion, 2> two = {r[a], r[b]};
      if (interiorContinuity(xyz, labels, interiorQuad(two), edges, false) ==
          Interior::Broken)
        return fail(CandidateStage::Interior);
    }
  ++st.pass_interior;
  std::vector<int> px;
  planePixels(xyz, r, count, px);
  ApproachPlane plane;
  if (!fitApproachPlane(xyz, px, P.plane, plane))
    return fail(CandidateStage::Plane);
  // RANSAC may keep a long region and drop a short one as outliers: every region's
  // centre lies on the plane.
  for (int k = 0; k < count; ++k)
    if (!(std::fabs(plane.normal.dot(r[k].centre) + plane.offset) <= P.plane.inlier_m))
      return fail(CandidateStage::Plane);
  ++st.pass_plane;

  const PlaneFrame F = planeFrame(plane, r, count);
  const ContactRegion wide = shared ? sharedEdgeRegion(xyz, segments[t.ids[1]], t, r[1],
                                                       camera, gripper, P, edges, fixes)
                                    : ContactRegion{};
  std::array<Region2, 3> g2;
  if (!regionsOnPlane(segments, t, r, wide, shared, count, plane, F, camera, g2))
    return fail(CandidateStage::Closing);

  const double phi = angleLimitDeg(P.pairs, gripper);
  const HandContext h = handContext(g2, count, shared, gripper, phi, F, camera);
  Placement best, best_any;
  std::vector<PlacementKey> all;
  const int retries = later ? P.collision.three_finger_retries : 0;
  placeHand(h, best, best_any, retries > 0 ? &all : nullptr);
  if (best.quality < 0 && best_any.quality < 0)
    return fail(CandidateStage::Closing);
  // The metric force-closure test on the contacts, with their edges' normals.
  const Placement& use = best.quality >= 0 ? best : best_any;
  std::array<Eigen::Vector2d, 3> cn;
  for (int f = 0; f < 3; ++f)
    cn[f] = g2[use.region[f]].n;
  double margin = 0;
  if (!forceClosure(use.q, cn, phi, margin))
    return fail(CandidateStage::Closing);
  ++st.pass_closing;
  if (best.quality < 0)
    return fail(CandidateStage::Width);
  ++st.pass_width;
  graspFromPlacement(xyz, segments, t, r, count, shared, plane, F, best, cn, phi,
                     margin, camera, gripper, g);
  if (!later)
    return true;
  CandidateStage stage = later(g);
  if (stage == CandidateStage::Collision || stage == CandidateStage::Beneath)
    stage = placeAgain(
        h, best, all, retries, P.collision.retry_apart_deg, gripper.finger_width_m,
        [&](const Placement& pl, const std::array<Eigen::Vector2d, 3>& kn, double m,
            Grasp& out) {
          graspFromPlacement(xyz, segments, t, r, count, shared, plane, F, pl, kn, phi,
                             m, camera, gripper, out);
        },
        later, stage, g);
  if (failed)
    *failed = stage;
  return true;
}

} // namespace stages
} // namespace edgegrasp
