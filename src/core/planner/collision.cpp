// The hand against the observed points (METHOD step 11): finger and palm boxes at the
// grasp pose and along the approach, the insertion depth and the pre-grasp opening;
// and the fingers against what stands on the support (the space beneath it is solid).
#include "box_frame.h"

#include <edgegrasp/planner_stages.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace edgegrasp {
namespace stages {

using namespace edgegrasp::filters;

namespace {

// A box of the hand: centre c and half extents h in the frame whose axes are R's
// columns, with its origin at `origin` (camera frame).
struct HandBoxAt {
  Eigen::Matrix3d R;
  Eigen::Vector3d origin, c, h;
};

// The grasp frame: x along `third`, y the closing axis, z the approach.
Eigen::Matrix3d
graspFrame(const Grasp& g)
{
  Eigen::Matrix3d R;
  R.col(0) = g.third;
  R.col(1) = g.closing;
  R.col(2) = g.approach;
  return R;
}

// Half extents of a finger box, shrunk by the margin m, from z_back to z_tip along the
// approach.
Eigen::Vector3d
fingerHalf(const GripperProfile& gr, double m, double z_tip, double z_back)
{
  return Eigen::Vector3d(0.5 * gr.finger_width_m - m, 0.5 * gr.finger_thickness_m - m,
                         0.5 * (z_tip - z_back) - m);
}

// Jaw s (−1 or +1) with the jaws at `opening`.
HandBoxAt
jawBox(const Grasp& g, const GripperProfile& gr, double m, double opening, double z_tip,
       double z_back, int s)
{
  return {graspFrame(g), g.position,
          Eigen::Vector3d(0, s * (0.5 * opening + 0.5 * gr.finger_thickness_m),
                          0.5 * (z_tip + z_back)),
          fingerHalf(gr, m, z_tip, z_back)};
}

// A three-finger hand's finger, its pad `open_stroke_m` from the hand axis (at least
// clearance_m outside its contact). Finger frame: x across the pad, y outward (away
// from the hand axis), z the approach; the tip's line of action passes the contact.
HandBoxAt
threeFingerBox(const Grasp& g, const Finger& fi, const GripperProfile& gr, double m,
               double open_stroke_m, double z_tip, double z_back)
{
  HandBoxAt b;
  b.R.col(1) = -fi.closing;
  b.R.col(2) = g.approach;
  b.R.col(0) = b.R.col(1).cross(b.R.col(2));
  b.origin = fi.tip;
  const double pad = std::max(open_stroke_m, fi.stroke_m + gr.clearance_m);
  b.c = Eigen::Vector3d(0, pad - fi.stroke_m + 0.5 * gr.finger_thickness_m,
                        0.5 * (z_tip + z_back));
  b.h = fingerHalf(gr, m, z_tip, z_back);
  return b;
}

// The pixel rectangle [u0, u1] × [v0, v1] that holds the projections of the box's
// corners; false when it lies beside or beyond the frame. A corner within 5 cm of the
// camera plane takes the whole frame.
bool
pixelBounds(const OrganizedXYZ& xyz, const CameraIntrinsics& k, const HandBoxAt& b,
            int& u0, int& u1, int& v0, int& v1)
{
  double umin = 1e9, umax = -1e9, vmin = 1e9, vmax = -1e9;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d l(b.c.x() + ((corner & 1) ? b.h.x() : -b.h.x()),
                            b.c.y() + ((corner & 2) ? b.h.y() : -b.h.y()),
                            b.c.z() + ((corner & 4) ? b.h.z() : -b.h.z()));
    const Eigen::Vector3d pc = b.origin + b.R * l;
    if (pc.z() < 0.05) {
      umin = vmin = 0;
      umax = k.width - 1;
      vmax = k.height - 1;
      break;
    }
    const double u = k.fx * pc.x() / pc.z() + k.cx, v = k.fy * pc.y() / pc.z() + k.cy;
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    vmin = std::min(vmin, v);
    vmax = std::max(vmax, v);
  }
  u0 = std::max(0, static_cast<int>(std::floor(umin)));
  u1 = std::min(xyz.width - 1, static_cast<int>(std::ceil(umax)));
  v0 = std::max(0, static_cast<int>(std::floor(vmin)));
  v1 = std::min(xyz.height - 1, static_cast<int>(std::ceil(vmax)));
  return u1 >= u0 && v1 >= v0;
}

// Observed points inside a box of the hand; once stop_at are found the count stops (it
// is then at least stop_at).
int
pointsInBox(const OrganizedXYZ& xyz, const CameraIntrinsics& k, const HandBoxAt& b,
            int stop_at)
{
  const Eigen::Vector3d& h = b.h;
  if ((h.array() <= 0).any())
    return 0;
  int u0, u1, v0, v1;
  if (!pixelBounds(xyz, k, b, u0, u1, v0, v1))
    return 0;
  const detail::BoxInFrame box = detail::boxInFrame(b.R.transpose(), b.origin, b.c, h);
  // Row by row; counting stops after the row where it reaches stop_at.
  const std::size_t i = static_cast<std::size_t>(v0) * xyz.width + u0;
  return detail::countInBoxRows(&xyz.x[i], &xyz.y[i], &xyz.z[i],
                                static_cast<std::size_t>(xyz.width), v1 - v0 + 1,
                                u1 - u0 + 1, box, stop_at);
}

// The pixel rows v0..v1 of the convex polygon `poly` (image points, in order around
// it) and, per row, its columns [lo, hi] over the row's band v ± 1.5 px, widened by
// 1.5 px: a point near the polygon's edge may sit up to a pixel off its own pixel
// centre (estimated intrinsics). Returns false when no row lies in the frame.
bool
polygonRows(const std::vector<Eigen::Vector2d>& poly, int width, int height, int& v0,
            int& v1, std::vector<int>& lo, std::vector<int>& hi)
{
  double vmin = 1e300, vmax = -1e300;
  for (const Eigen::Vector2d& p : poly) {
    vmin = std::min(vmin, p.y());
    vmax = std::max(vmax, p.y());
  }
  v0 = std::max(0, static_cast<int>(std::floor(vmin - 1.5)));
  v1 = std::min(height - 1, static_cast<int>(std::ceil(vmax + 1.5)));
  if (v1 < v0)
    return false;
  lo.assign(static_cast<std::size_t>(v1 - v0 + 1), width);
  hi.assign(static_cast<std::size_t>(v1 - v0 + 1), -1);
  const std::size_t n = poly.size();
  for (int v = v0; v <= v1; ++v) {
    const double y0 = v - 1.5, y1 = v + 1.5;
    double umin = 1e300, umax = -1e300;
    for (std::size_t e = 0; e < n; ++e) {
      const Eigen::Vector2d& a = poly[e];
      const Eigen::Vector2d& b = poly[e + 1 < n ? e + 1 : 0];
      // The part of edge a–b inside the band.
      const double ya = a.y(), yb = b.y();
      double t0 = 0, t1 = 1;
      if (std::abs(yb - ya) > 1e-12) {
        double s0 = (y0 - ya) / (yb - ya), s1 = (y1 - ya) / (yb - ya);
        if (s0 > s1)
          std::swap(s0, s1);
        t0 = std::max(t0, s0);
        t1 = std::min(t1, s1);
      }
      else if (ya < y0 || ya > y1) {
        continue;
      }
      if (t0 > t1)
        continue;
      for (const double t : {t0, t1}) {
        const double u = a.x() + t * (b.x() - a.x());
        umin = std::min(umin, u);
        umax = std::max(umax, u);
      }
    }
    if (umax < umin)
      continue;
    const std::size_t r = static_cast<std::size_t>(v - v0);
    lo[r] = std::max(0, static_cast<int>(std::floor(umin - 1.5)));
    hi[r] = std::min(width - 1, static_cast<int>(std::ceil(umax + 1.5)));
  }
  return true;
}

// Convex hull of a few image points, counter-clockwise in image coordinates.
std::vector<Eigen::Vector2d>
hull2d(std::vector<Eigen::Vector2d> p)
{
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a,
                  const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0)
      --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0)
      --k;
    h[k++] = p[i];
  }
  h.resize(k > 1 ? k - 1 : k);
  return h;
}

// Observed points standing on the support (farther from it than its inlier distance)
// above a finger's pad: their column down to the support enters the box through the pad
// face (the box's y face on the side `pad_side`, −1 or +1), at most search_m below
// them, where the camera cannot see. The count stops at stop_at. Only the pixels of the
// prism the pad face sweeps when lifted search_m are read.
int
pointsAbovePad(const OrganizedXYZ& xyz, const CameraIntrinsics& k,
               const SupportPlane& support, const SceneParams& scene,
               const HandBoxAt& b, int pad_side, double min_tilt_rad, double search_m,
               int stop_at)
{
  const Eigen::Vector3d& h = b.h;
  if ((h.array() <= 0).any())
    return 0;
  const Eigen::Matrix3d Rt = b.R.transpose();
  const Eigen::Vector3d up = Rt * support.normal; // box axes
  // Only a pad that looks up by min_tilt or more lies beneath what it touches.
  if (!(pad_side * up.y() >= std::sin(min_tilt_rad)))
    return 0;
  thread_local std::vector<Eigen::Vector2d> corners;
  thread_local std::vector<int> lo, hi;
  corners.clear();
  bool near_camera = false;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d l(b.c.x() + ((c & 1) ? h.x() : -h.x()),
                            b.c.y() + pad_side * h.y(),
                            b.c.z() + ((c & 2) ? h.z() : -h.z()));
    const Eigen::Vector3d pc =
        b.origin + b.R * l + ((c & 4) ? search_m : 0.0) * support.normal;
    if (pc.z() < 0.05) {
      near_camera = true;
      break;
    }
    corners.emplace_back(k.fx * pc.x() / pc.z() + k.cx, k.fy * pc.y() / pc.z() + k.cy);
  }
  int v0 = 0, v1 = xyz.height - 1;
  if (near_camera) { // the whole frame
    lo.assign(static_cast<std::size_t>(xyz.height), 0);
    hi.assign(static_cast<std::size_t>(xyz.height), xyz.width - 1);
  }
  else if (!polygonRows(hull2d(corners), xyz.width, xyz.height, v0, v1, lo, hi)) {
    return 0;
  }
  const Eigen::Vector3d shift = Rt * b.origin + b.c;
  const double inv_up_y = 1.0 / up.y();
  // Rows from the pad's end of the prism first: what rests on the pad is usually right
  // above it, and the count stops at stop_at.
  const Eigen::Vector3d pad =
      b.origin + b.R * (b.c + Eigen::Vector3d(0, pad_side * h.y(), 0));
  const bool pad_low = near_camera || pad.z() < 0.05 ||
                       k.fy * pad.y() / pad.z() + k.cy > 0.5 * (v0 + v1);
  // P − t·n crosses the pad face's plane at t = ty and must be inside the face's
  // rectangle there, above the support and within search_m: the prism's tests run on
  // a row at a time (detail::flagInPadPrism, the same doubles as Rt.row(k).dot(P)), the
  // rest on the points they flag. A point without depth (NaN) is never flagged.
  const detail::PadPrism prism = detail::padPrism(Rt, shift, h, up, pad_side, search_m);
  thread_local std::vector<unsigned char> flags;
  flags.resize(static_cast<std::size_t>(xyz.width));
  int count = 0;
  for (int n = 0; n <= v1 - v0; ++n) {
    const int v = pad_low ? v1 - n : v0 + n;
    const std::size_t r = static_cast<std::size_t>(v - v0);
    if (hi[r] < lo[r])
      continue;
    const std::size_t row = static_cast<std::size_t>(v) * xyz.width;
    if (detail::flagInPadPrism(&xyz.x[row + lo[r]], &xyz.y[row + lo[r]],
                               &xyz.z[row + lo[r]], hi[r] - lo[r] + 1, prism,
                               flags.data()) == 0)
      continue;
    for (int u = lo[r]; u <= hi[r]; ++u) {
      if (!flags[static_cast<std::size_t>(u - lo[r])])
        continue;
      const std::size_t i = row + u;
      const Eigen::Vector3d P(xyz.x[i], xyz.y[i], xyz.z[i]);
      const double ly = Rt.row(1).dot(P) - shift.y();
      const double ty = (ly - pad_side * h.y()) * inv_up_y;
      const double height = support.distance(P);
      if (height <= supportTolerance(P, scene) || ty > height)
        continue;
      // Where the column meets the pad: solid only when hidden there, behind an
      // observed surface or where the sensor has no depth. Seen free, it is air (the
      // near side of a ball's or a bowl's bulge).
      const Eigen::Vector3d E = P - ty * support.normal;
      if (E.z() > 0.05) {
        const int eu = static_cast<int>(std::lround(k.fx * E.x() / E.z() + k.cx));
        const int ev = static_cast<int>(std::lround(k.fy * E.y() / E.z() + k.cy));
        if (eu >= 0 && ev >= 0 && eu < xyz.width && ev < xyz.height) {
          const std::size_t j = static_cast<std::size_t>(ev) * xyz.width + eu;
          if (xyz.finite(j) && xyz.z[j] >= E.z() - supportTolerance(E, scene))
            continue;
        }
      }
      if (++count >= stop_at)
        return count;
    }
  }
  return count;
}

// beneathObject with the tips insertion_m past the contacts (g.insertion_m unread).
bool
beneathAt(const OrganizedXYZ& xyz, const CameraIntrinsics& camera,
          const SupportPlane& support, const SceneParams& scene,
          const GripperProfile& gr, const CollisionParams& p, const Grasp& g,
          double insertion_m)
{
  if (!p.beneath_check || !support.found)
    return false;
  const double m = p.margin_m;
  const double z_tip = insertion_m, z_back = insertion_m - gr.finger_length_m;
  auto beneath = [&](const HandBoxAt& b, int pad_side) {
    return pointsAbovePad(xyz, camera, support, scene, b, pad_side,
                          p.beneath_min_tilt_deg * M_PI / 180.0, p.beneath_search_m,
                          p.min_points) >= p.min_points;
  };
  if (gr.threeFinger()) {
    // A finger's y points away from the hand axis: its pad faces −y.
    for (const Finger& fi : g.fingers)
      if (beneath(threeFingerBox(g, fi, gr, m, 0.0, z_tip, z_back), -1))
        return true;
    return false;
  }
  // Jaw s stands at s·y of the closing axis; its pad faces the other jaw.
  const double tight = std::min(gr.max_opening_m, g.width_m + 2 * gr.clearance_m);
  for (int s = -1; s <= 1; s += 2)
    if (beneath(jawBox(g, gr, m, tight, z_tip, z_back, s), -s))
      return true;
  return false;
}

// Sets g.insertion_m to the deepest insertion, from finger_length_m − the palm standoff
// down in insertion_step_m steps, where the hand clears the observed points
// (collides_at(insertion) false), else to the profile's finger_insertion_m (its
// collision already tested). With `beneath`, the deepest clear one must have no finger
// beneath what rests on the support, or else the profile's insertion is taken; false
// when a finger is beneath there too (beneath->found).
template <typename CollidesAt>
bool
chooseInsertion(const OrganizedXYZ& xyz, const CameraIntrinsics& camera,
                const GripperProfile& gripper, const CollisionParams& p,
                BeneathCheck* beneath, Grasp& g, CollidesAt collides_at)
{
  auto beneath_at = [&](double ins) {
    return beneath &&
           beneathAt(xyz, camera, beneath->support, beneath->scene, gripper, p, g, ins);
  };
  if (p.insertion_step_m > 0)
    for (double ins = gripper.finger_length_m - p.insertion_palm_standoff_m;
         ins > gripper.finger_insertion_m; ins -= p.insertion_step_m)
      if (!collides_at(ins)) {
        if (beneath_at(ins))
          break;
        g.insertion_m = ins;
        return true;
      }
  g.insertion_m = gripper.finger_insertion_m;
  if (beneath_at(g.insertion_m)) {
    beneath->found = true;
    return false;
  }
  return true;
}

} // namespace

// Points hidden behind observed surfaces cannot be checked from one view; this is what
// a single depth frame can tell.
bool
collides(const OrganizedXYZ& xyz, const CameraIntrinsics& k, const Grasp& g,
         const GripperProfile& gr, const CollisionParams& p, double opening,
         double sweep_m, double insertion_m)
{
  const double m = p.margin_m;
  const double z_tip = insertion_m, z_back = insertion_m - gr.finger_length_m - sweep_m;
  for (int s = -1; s <= 1; s += 2)
    if (pointsInBox(xyz, k, jawBox(g, gr, m, opening, z_tip, z_back, s),
                    p.min_points) >= p.min_points)
      return true;
  if (gr.palm_thickness_m <= 0)
    return false;
  const double palm_front = insertion_m - gr.finger_length_m;
  const double palm_back = palm_front - gr.palm_thickness_m - sweep_m;
  const HandBoxAt palm{graspFrame(g), g.position,
                       Eigen::Vector3d(0, 0, 0.5 * (palm_front + palm_back)),
                       Eigen::Vector3d(0.5 * gr.finger_width_m - m,
                                       0.5 * opening + gr.finger_thickness_m - m,
                                       0.5 * (palm_front - palm_back) - m)};
  return pointsInBox(xyz, k, palm, p.min_points) >= p.min_points;
}

bool
clearHand(const OrganizedXYZ& xyz, const CameraIntrinsics& camera,
          const GripperProfile& gripper, const CollisionParams& p, Grasp& g,
          BeneathCheck* beneath)
{
  const double tight =
      std::min(gripper.max_opening_m, g.width_m + 2 * gripper.clearance_m);
  if (collides(xyz, camera, g, gripper, p, tight, 0.0, gripper.finger_insertion_m))
    return false;
  // Insertion: as deep as the fingers and the palm stay clear of observed points (and
  // of what rests on the support).
  if (!chooseInsertion(xyz, camera, gripper, p, beneath, g, [&](double ins) {
        return collides(xyz, camera, g, gripper, p, tight, 0.0, ins);
      }))
    return false;
  // Pre-grasp opening: as wide as the jaws go while the opened fingers and the palm, on
  // their way in from the pre-grasp pose, clear every observed point; a jaw opened only
  // to the contact width plus clearance turns small pose errors into pushes.
  g.pregrasp_opening_m = tight;
  for (double o = gripper.max_opening_m; o > tight; o -= p.pregrasp_opening_step_m)
    if (!collides(xyz, camera, g, gripper, p, o, gripper.pregrasp_backoff_m,
                  g.insertion_m)) {
      g.pregrasp_opening_m = o;
      break;
    }
  return true;
}

bool
collidesThreeFinger(const OrganizedXYZ& xyz, const CameraIntrinsics& k, const Grasp& g,
                    const GripperProfile& gr, const CollisionParams& p,
                    double open_stroke_m, double sweep_m, double insertion_m)
{
  const double m = p.margin_m;
  const double z_tip = insertion_m, z_back = insertion_m - gr.finger_length_m - sweep_m;
  const Eigen::Matrix3d G = graspFrame(g);
  // The palm covers the fingers' footprint (grasp x and y).
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const Finger& fi : g.fingers) {
    const HandBoxAt b = threeFingerBox(g, fi, gr, m, open_stroke_m, z_tip, z_back);
    for (int corner = 0; corner < 4; ++corner) {
      const Eigen::Vector3d l(
          ((corner & 1) ? 0.5 : -0.5) * gr.finger_width_m,
          b.c.y() + ((corner & 2) ? 0.5 : -0.5) * gr.finger_thickness_m, 0.0);
      const Eigen::Vector3d q = G.transpose() * (fi.tip + b.R * l - g.position);
      lo = lo.cwiseMin(q.head<2>());
      hi = hi.cwiseMax(q.head<2>());
    }
    if (pointsInBox(xyz, k, b, p.min_points) >= p.min_points)
      return true;
  }
  if (gr.palm_thickness_m <= 0)
    return false;
  const double palm_front = insertion_m - gr.finger_length_m;
  const double palm_back = palm_front - gr.palm_thickness_m - sweep_m;
  const HandBoxAt palm{G, g.position,
                       Eigen::Vector3d(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()),
                                       0.5 * (palm_front + palm_back)),
                       Eigen::Vector3d(0.5 * (hi.x() - lo.x()) - m,
                                       0.5 * (hi.y() - lo.y()) - m,
                                       0.5 * (palm_front - palm_back) - m)};
  return pointsInBox(xyz, k, palm, p.min_points) >= p.min_points;
}

bool
clearThreeFingerHand(const OrganizedXYZ& xyz, const CameraIntrinsics& camera,
                     const GripperProfile& gripper, const CollisionParams& p, Grasp& g,
                     BeneathCheck* beneath)
{
  if (collidesThreeFinger(xyz, camera, g, gripper, p, 0.0, 0.0,
                          gripper.finger_insertion_m))
    return false;
  if (!chooseInsertion(xyz, camera, gripper, p, beneath, g, [&](double ins) {
        return collidesThreeFinger(xyz, camera, g, gripper, p, 0.0, 0.0, ins);
      }))
    return false;
  // Pre-grasp: every pad as far out as it goes while the opened hand, on its way in,
  // clears every observed point (each pad at least clearance_m outside its contact).
  double tight = 0;
  for (const Finger& f : g.fingers)
    tight = std::max(tight, f.stroke_m + gripper.clearance_m);
  const double max_s = gripper.three.max_stroke_m;
  double open = 0.0;
  for (double s = max_s; s > tight; s -= 0.5 * p.pregrasp_opening_step_m)
    if (!collidesThreeFinger(xyz, camera, g, gripper, p, s, gripper.pregrasp_backoff_m,
                             g.insertion_m)) {
      open = s;
      break;
    }
  double widest = 0;
  for (Finger& f : g.fingers) {
    f.pregrasp_stroke_m =
        std::min(max_s, std::max(open, f.stroke_m + gripper.clearance_m));
    widest = std::max(widest, f.pregrasp_stroke_m);
  }
  g.pregrasp_opening_m = 2.0 * widest;
  return true;
}

bool
beneathObject(const OrganizedXYZ& xyz, const CameraIntrinsics& camera,
              const SupportPlane& support, const SceneParams& scene,
              const GripperProfile& gr, const CollisionParams& p, const Grasp& g)
{
  return beneathAt(xyz, camera, support, scene, gr, p, g, g.insertion_m);
}

} // namespace stages
} // namespace edgegrasp
