// The grasp planner: pair search, contacts, approach plane (PCL SAC), pose, collision
// check and the explained ranking.
#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/grasp_planner.h>

#include <Eigen/Eigenvalues>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_plane.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <sstream>

namespace edgegrasp {

using namespace edgegrasp::filters;

namespace {

using Clock = std::chrono::steady_clock;

double
msSince(Clock::time_point t)
{
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

double
clamp01(double x)
{
  return std::min(1.0, std::max(0.0, x));
}

constexpr double kDeg = M_PI / 180.0;

// PCL's plane model, minus its error print for collinear samples: the rows of an
// organized cloud of a plane are exact 3D lines, so RANSAC draws collinear triples
// routinely, and rejecting them is normal operation, not an error.
class QuietPlaneModel : public pcl::SampleConsensusModelPlane<pcl::PointXYZ> {
public:
  using pcl::SampleConsensusModelPlane<pcl::PointXYZ>::SampleConsensusModelPlane;

protected:
  bool
  isSampleGood(const pcl::Indices& samples) const override
  {
    if (samples.size() != sample_size_)
      return false;
    const Eigen::Vector3f p0 = (*input_)[samples[0]].getVector3fMap();
    const Eigen::Vector3f p1 = (*input_)[samples[1]].getVector3fMap();
    const Eigen::Vector3f p2 = (*input_)[samples[2]].getVector3fMap();
    return (p1 - p0).cross(p2 - p0).stableNorm() >=
           Eigen::NumTraits<float>::dummy_precision();
  }
};

struct Candidate {
  int i, j;
  Eigen::Vector2f n[2];
  float lo[2],
      hi[2]; // contact region on each segment, in px along the fitted direction
  float worst_angle_deg;
};

struct Region {
  std::vector<Eigen::Vector2i>
      pixels; // after the mixed-pixel fix, ordered along the segment
  std::vector<Eigen::Vector3d> points; // their 3D points (valid only)
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();
  Eigen::Vector4d px_segment = Eigen::Vector4d::Zero();
  double length_m = 0;
};

bool
validAt(const OrganizedXYZ& xyz, int u, int v)
{
  return u >= 0 && v >= 0 && u < xyz.width && v < xyz.height &&
         xyz.finite(static_cast<std::size_t>(v) * xyz.width + u);
}

Eigen::Vector3d
pointAt(const OrganizedXYZ& xyz, int u, int v)
{
  const std::size_t i = static_cast<std::size_t>(v) * xyz.width + u;
  return Eigen::Vector3d(xyz.x[i], xyz.y[i], xyz.z[i]);
}

// METHOD step 9: DD pixels may be mixed with the background. Walk along the inward
// normal from one pixel outside to `search` pixels inside, find the strongest depth
// step between consecutive valid samples, and take the first pixel past it (plus the
// inset) as the contact on the object surface. Convex CD pixels are on the surface
// already.
Eigen::Vector2i
fixMixedPixel(const OrganizedXYZ& xyz, int u, int v, const Eigen::Vector2f& n, bool dd,
              const PlannerParams& p)
{
  if (!dd)
    return Eigen::Vector2i(u, v);
  float best = 0.0f;
  int best_k = 0;
  float prev_z = NAN;
  for (int k = -1; k <= p.mixed_pixel_search_px; ++k) {
    const int uu = static_cast<int>(std::lround(u + k * n.x()));
    const int vv = static_cast<int>(std::lround(v + k * n.y()));
    if (!validAt(xyz, uu, vv))
      continue;
    const float z = xyz.z[static_cast<std::size_t>(vv) * xyz.width + uu];
    if (std::isfinite(prev_z) && prev_z - z > best) {
      best = prev_z - z;
      best_k = k;
    }
    prev_z = z;
  }
  const int k = std::max(0, best_k) + p.contact_inset_px;
  int uu = static_cast<int>(std::lround(u + k * n.x()));
  int vv = static_cast<int>(std::lround(v + k * n.y()));
  if (!validAt(xyz, uu, vv)) {
    uu = static_cast<int>(std::lround(u + std::max(0, best_k) * n.x()));
    vv = static_cast<int>(std::lround(v + std::max(0, best_k) * n.y()));
  }
  return Eigen::Vector2i(uu, vv);
}

bool
buildRegion(const OrganizedXYZ& xyz, const Segment& s, const Eigen::Vector2f& n,
            float lo, float hi, const PlannerParams& p, Region& r)
{
  const Eigen::Vector2f d = s.direction();
  std::vector<std::pair<float, int>> picked;
  for (int idx : s.pixels) {
    const Eigen::Vector2f q(static_cast<float>(idx % xyz.width),
                            static_cast<float>(idx / xyz.width));
    const float t = (q - s.p0).dot(d);
    if (t >= lo - 0.5f && t <= hi + 0.5f)
      picked.emplace_back(t, idx);
  }
  if (picked.empty())
    return false;
  std::sort(picked.begin(), picked.end());
  std::size_t valid = 0;
  Eigen::Vector2d sum_px = Eigen::Vector2d::Zero();
  for (const auto& tp : picked) {
    const int u = tp.second % xyz.width, v = tp.second / xyz.width;
    const Eigen::Vector2i q = fixMixedPixel(xyz, u, v, n, s.edge_type == EDGE_DD, p);
    r.pixels.push_back(q);
    if (validAt(xyz, q.x(), q.y())) {
      r.points.push_back(pointAt(xyz, q.x(), q.y()));
      sum_px += q.cast<double>();
      ++valid;
    }
  }
  if (valid < 2 ||
      static_cast<float>(valid) < p.min_contact_valid_ratio * picked.size())
    return false;
  for (const auto& pt : r.points)
    r.centre += pt;
  r.centre /= static_cast<double>(valid);
  r.centre_px = sum_px / static_cast<double>(valid);
  r.px_segment = Eigen::Vector4d(r.pixels.front().x(), r.pixels.front().y(),
                                 r.pixels.back().x(), r.pixels.back().y());
  r.length_m = (r.points.back() - r.points.front()).norm();
  return true;
}

// The surface between the fingers must be one continuous face: walk five lines from
// contact region 0 to region 1 and look, away from their ends, for a depth jump, a DD
// or concave CD pixel, or mostly missing depth. Two objects side by side or stacked, or
// an occluder between the contacts, break them; two of five broken lines reject the
// pair.
bool
interiorContinuous(const OrganizedXYZ& xyz, const std::vector<std::uint32_t>& labels,
                   const Eigen::Vector2d& a0, const Eigen::Vector2d& a1,
                   const Eigen::Vector2d& b0, const Eigen::Vector2d& b1,
                   const PlannerParams& p)
{
  int broken = 0;
  const double fractions[5] = {0.2, 0.35, 0.5, 0.65, 0.8};
  for (double s : fractions) {
    const Eigen::Vector2d e0 = a0 + s * (a1 - a0), e1 = b0 + s * (b1 - b0);
    const int steps = static_cast<int>(std::ceil((e1 - e0).norm()));
    int missing = 0, samples = 0;
    float prev = NAN;
    bool jump = false;
    for (int k = 2; k <= steps - 2 && !jump; ++k) {
      const Eigen::Vector2d q = e0 + (e1 - e0) * (static_cast<double>(k) / steps);
      const int u = static_cast<int>(std::lround(q.x())),
                v = static_cast<int>(std::lround(q.y()));
      ++samples;
      if (!validAt(xyz, u, v)) {
        ++missing;
        continue;
      }
      const std::size_t idx = static_cast<std::size_t>(v) * xyz.width + u;
      const float z = xyz.z[idx];
      // A concave crease or a depth edge between the contacts separates two surfaces
      // (touching or stacked objects): not one face to squeeze.
      if (labels[idx] & (EDGE_CD_CONCAVE | EDGE_DD | EDGE_DD_OCCLUDED)) {
        jump = true;
        break;
      }
      if (std::isfinite(prev)) {
        const float t = std::max(p.edges.depth_jump_ratio * std::min(z, prev),
                                 p.edges.depth_jump_min_m);
        jump = std::fabs(z - prev) > t;
      }
      prev = z;
    }
    if (jump || (samples > 0 && 10 * missing > 3 * samples))
      ++broken;
  }
  return broken < 2;
}

// True when the points span no plane (second principal spread under 2 mm): RANSAC would
// only draw degenerate samples.
bool
nearlyCollinear(const pcl::PointCloud<pcl::PointXYZ>& pts)
{
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& q : pts)
    mean += Eigen::Vector3d(q.x, q.y, q.z);
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& q : pts) {
    const Eigen::Vector3d d = Eigen::Vector3d(q.x, q.y, q.z) - mean;
    cov += d * d.transpose();
  }
  cov /= static_cast<double>(pts.size());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov, Eigen::EigenvaluesOnly);
  return es.eigenvalues()[1] < 0.002 * 0.002;
}

double
segmentLength3d(const OrganizedXYZ& xyz, const Segment& s)
{
  int first = -1, last = -1;
  for (int idx : s.pixels)
    if (xyz.finite(static_cast<std::size_t>(idx))) {
      if (first < 0)
        first = idx;
      last = idx;
    }
  if (first < 0)
    return 0.0;
  return (pointAt(xyz, first % xyz.width, first / xyz.width) -
          pointAt(xyz, last % xyz.width, last / xyz.width))
      .norm();
}

// Observed points inside a box (grasp frame centre c, half extents h) of the grasp.
int
pointsInBox(const OrganizedXYZ& xyz, const CameraIntrinsics& k,
            const Eigen::Matrix3d& R, const Eigen::Vector3d& origin,
            const Eigen::Vector3d& c, const Eigen::Vector3d& h, int stop_at)
{
  if ((h.array() <= 0).any())
    return 0;
  double umin = 1e9, umax = -1e9, vmin = 1e9, vmax = -1e9;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d l(c.x() + ((corner & 1) ? h.x() : -h.x()),
                            c.y() + ((corner & 2) ? h.y() : -h.y()),
                            c.z() + ((corner & 4) ? h.z() : -h.z()));
    const Eigen::Vector3d pc = origin + R * l;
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
  const int u0 = std::max(0, static_cast<int>(std::floor(umin)));
  const int u1 = std::min(xyz.width - 1, static_cast<int>(std::ceil(umax)));
  const int v0 = std::max(0, static_cast<int>(std::floor(vmin)));
  const int v1 = std::min(xyz.height - 1, static_cast<int>(std::ceil(vmax)));
  int count = 0;
  const Eigen::Matrix3d Rt = R.transpose();
  for (int v = v0; v <= v1; ++v)
    for (int u = u0; u <= u1; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * xyz.width + u;
      if (!xyz.finite(i))
        continue;
      const Eigen::Vector3d l =
          Rt * (Eigen::Vector3d(xyz.x[i], xyz.y[i], xyz.z[i]) - origin) - c;
      if (std::fabs(l.x()) <= h.x() && std::fabs(l.y()) <= h.y() &&
          std::fabs(l.z()) <= h.z() && ++count >= stop_at)
        return count;
    }
  return count;
}

// Finger boxes at the final pose and the palm behind them, against observed points,
// with the jaws at `opening` (m) and every box stretched `sweep_m` back along the
// approach (the volume it passes through from the pre-grasp pose). Points hidden behind
// observed surfaces cannot be checked from one view; this is what a single depth frame
// can tell.
bool
collides(const OrganizedXYZ& xyz, const CameraIntrinsics& k, const Grasp& g,
         const GripperProfile& gr, const PlannerParams& p, double opening,
         double sweep_m, double insertion_m)
{
  Eigen::Matrix3d R;
  R.col(0) = g.third;
  R.col(1) = g.closing;
  R.col(2) = g.approach;
  const double m = p.collision_margin_m;
  const double half_open = 0.5 * opening;
  const double z_tip = insertion_m, z_back = insertion_m - gr.finger_length_m - sweep_m;
  const Eigen::Vector3d finger_half(0.5 * gr.finger_width_m - m,
                                    0.5 * gr.finger_thickness_m - m,
                                    0.5 * (z_tip - z_back) - m);
  for (int s = -1; s <= 1; s += 2) {
    const Eigen::Vector3d c(0, s * (half_open + 0.5 * gr.finger_thickness_m),
                            0.5 * (z_tip + z_back));
    if (pointsInBox(xyz, k, R, g.position, c, finger_half, p.min_collision_points) >=
        p.min_collision_points)
      return true;
  }
  if (gr.palm_thickness_m <= 0)
    return false;
  const double palm_front = insertion_m - gr.finger_length_m;
  const double palm_back = palm_front - gr.palm_thickness_m - sweep_m;
  const Eigen::Vector3d palm_c(0, 0, 0.5 * (palm_front + palm_back));
  const Eigen::Vector3d palm_half(0.5 * gr.finger_width_m - m,
                                  half_open + gr.finger_thickness_m - m,
                                  0.5 * (palm_front - palm_back) - m);
  return pointsInBox(xyz, k, R, g.position, palm_c, palm_half,
                     p.min_collision_points) >= p.min_collision_points;
}

std::string
bad(const char* field, const std::string& expected)
{
  return std::string("PlannerParams.") + field + " must be " + expected;
}

} // namespace

std::string
PlanStats::reason() const
{
  if (grasps > 0)
    return {};
  if (dd_pixels + cd_convex_pixels == 0)
    return "no reachable edge pixels (DD or convex CD) in the frame";
  if (long_segments < 2)
    return "fewer than two reachable segments longer than min_segment_px";
  const std::pair<std::size_t, const char*> stages[] = {
      {pass_angle, "no segment pair is parallel enough for the angle test"},
      {pass_overlap, "no parallel pair overlaps (overlap test)"},
      {pass_relative, "no overlapping pair has the object between its segments"},
      {pass_image_distance, "no pair inside the image distance window"},
      {pass_friction, "no pair passes the friction-cone test"},
      {pass_contacts, "no pair has enough valid 3D contact points"},
      {pass_width, "no pair fits the gripper opening range"},
      {pass_interior, "no pair has one continuous surface between its contacts"},
      {pass_plane, "no pair has an approach plane (RANSAC inlier ratio too low)"},
      {pass_collision, "every candidate collides with observed points"}};
  for (const auto& s : stages)
    if (s.first == 0)
      return s.second;
  return "no grasp left";
}

std::string
GripperProfile::validate() const
{
  std::ostringstream e;
  auto pos = [&](double v, const char* f) {
    if (!(v > 0 && std::isfinite(v)) && e.str().empty())
      e << "gripper " << f << " must be a finite length > 0 m, got " << v;
  };
  if (!(min_opening_m >= 0 && std::isfinite(min_opening_m)))
    e << "gripper min_opening_m must be >= 0 m, got " << min_opening_m;
  pos(max_opening_m, "max_opening_m");
  pos(finger_width_m, "finger_width_m");
  pos(finger_thickness_m, "finger_thickness_m");
  pos(finger_length_m, "finger_length_m");
  if (e.str().empty() && !(maxObjectWidth() > min_opening_m))
    e << "gripper max_opening_m must exceed min_opening_m";
  if (e.str().empty() &&
      !(finger_insertion_m >= 0 && finger_insertion_m < finger_length_m))
    e << "gripper finger_insertion_m must be in [0, finger_length_m)";
  if (e.str().empty() && !(clearance_m >= 0 && palm_thickness_m >= 0))
    e << "gripper clearance_m and palm_thickness_m must be >= 0 m";
  if (e.str().empty() && !(friction_coefficient > 0 && friction_coefficient < 10))
    e << "gripper friction_coefficient must be in (0, 10), got "
      << friction_coefficient;
  if (e.str().empty() && !(pregrasp_backoff_m >= 0 && pregrasp_backoff_m < 2))
    e << "gripper pregrasp_backoff_m must be in [0, 2) m, got " << pregrasp_backoff_m;
  if (e.str().empty() && !(grip_force_n > 0 && std::isfinite(grip_force_n)))
    e << "gripper grip_force_n must be a finite force > 0 N, got " << grip_force_n;
  return e.str();
}

GripperProfile
GripperProfile::unconstrained()
{
  GripperProfile g;
  g.name = "unconstrained";
  g.min_opening_m = 0.0;
  g.max_opening_m = 0.30;
  g.finger_width_m = 0.02;
  g.finger_thickness_m = 0.005;
  g.finger_length_m = 0.03;
  g.finger_insertion_m = 0.005;
  g.clearance_m = 0.002;
  g.palm_thickness_m = 0.0;
  g.friction_coefficient = 0.5;
  g.pregrasp_backoff_m = 0.10;
  return g;
}

std::string
PlannerParams::validate() const
{
  const std::string e = edges.validate();
  if (!e.empty())
    return e;
  if (link_gap_px < 1 || link_gap_px > 20)
    return bad("link_gap_px", "in [1, 20] px");
  if (!(line_tolerance_px > 0 && line_tolerance_px <= 50))
    return bad("line_tolerance_px", "in (0, 50] px");
  if (min_chain_px < 2)
    return bad("min_chain_px", ">= 2 px");
  if (!(merge_angle_deg >= 0 && merge_angle_deg < 90))
    return bad("merge_angle_deg", "in [0, 90) deg");
  if (!(min_segment_px >= 2))
    return bad("min_segment_px", ">= 2 px");
  if (!(min_side_agreement >= 0 && min_side_agreement <= 1))
    return bad("min_side_agreement", "in [0, 1]");
  if (!(angle_tolerance_deg > 0 && angle_tolerance_deg < 90))
    return bad("angle_tolerance_deg", "in (0, 90) deg");
  if (!(min_overlap_px >= 1))
    return bad("min_overlap_px", ">= 1 px");
  if (!(min_pair_distance_px >= 0 &&
        (max_pair_distance_px == 0 || max_pair_distance_px > min_pair_distance_px)))
    return bad("min/max_pair_distance_px", "0 <= min < max (max 0 = from the gripper)");
  if (mixed_pixel_search_px < 0 || mixed_pixel_search_px > 30 || contact_inset_px < 0 ||
      contact_inset_px > 10)
    return bad("mixed_pixel_search_px/contact_inset_px", "in [0, 30] / [0, 10] px");
  if (!(min_contact_valid_ratio > 0 && min_contact_valid_ratio <= 1))
    return bad("min_contact_valid_ratio", "in (0, 1]");
  if (!(max_contact_length_m > 0))
    return bad("max_contact_length_m", "> 0 m");
  if (!(plane_inlier_m > 0 && plane_inlier_m < 1))
    return bad("plane_inlier_m", "in (0, 1) m");
  if (!(plane_min_inlier_ratio > 0 && plane_min_inlier_ratio <= 1))
    return bad("plane_min_inlier_ratio", "in (0, 1]");
  if (ransac_max_iterations < 1 || ransac_max_iterations > 100000)
    return bad("ransac_max_iterations", "in [1, 100000]");
  if (interior_step_px < 1 || interior_step_px > 50)
    return bad("interior_step_px", "in [1, 50] px");
  if (!(collision_margin_m >= 0) || min_collision_points < 1)
    return bad("collision_margin_m/min_collision_points", ">= 0 m / >= 1");
  if (!(pregrasp_opening_step_m >= 1e-4 && pregrasp_opening_step_m <= 0.1))
    return bad("pregrasp_opening_step_m", "in [0.0001, 0.1] m");
  if (!(insertion_step_m == 0 || (insertion_step_m >= 1e-4 && insertion_step_m <= 0.1)))
    return bad("insertion_step_m", "0 or in [0.0001, 0.1] m");
  if (!(insertion_palm_standoff_m >= 0 && insertion_palm_standoff_m < 1))
    return bad("insertion_palm_standoff_m", "in [0, 1) m");
  const Weights& w = weights;
  if (w.plane_fit < 0 || w.segment_length < 0 || w.overlap < 0 ||
      w.friction_margin < 0 || w.width_margin < 0 || w.approach_angle < 0 ||
      w.jaw_margin < 0 ||
      w.plane_fit + w.segment_length + w.overlap + w.friction_margin + w.width_margin +
              w.approach_angle + w.jaw_margin <=
          0)
    return bad("weights", ">= 0 with a positive sum");
  if (!(suppress_radius_m >= 0) || max_grasps < 0)
    return bad("suppress_radius_m/max_grasps", ">= 0");
  return {};
}

GraspPlanner::GraspPlanner(const PlannerParams& params, const GripperProfile& gripper)
: params_(params), gripper_(gripper)
{}

bool
GraspPlanner::plan(const OrganizedXYZ& xyz, const CameraIntrinsics* camera,
                   PlanResult& out, std::string& error) const
{
  out = PlanResult{};
  error.clear();
  if (hook_)
    hook_();
  const auto t_start = Clock::now();
  const PlannerParams& p = params_;
  error = p.validate();
  if (error.empty())
    error = gripper_.validate();
  if (!error.empty())
    return false;
  if (xyz.width < 3 || xyz.height < 3 || xyz.x.size() != xyz.size() ||
      xyz.y.size() != xyz.size() || xyz.z.size() != xyz.size()) {
    error = "frame of " + std::to_string(xyz.width) + " x " +
            std::to_string(xyz.height) +
            " is not an organized depth frame of at least 3 x 3";
    return false;
  }
  if (camera) {
    error = camera->validate();
    if (error.empty() && (camera->width != xyz.width || camera->height != xyz.height)) {
      std::ostringstream s;
      s << "camera profile is " << camera->width << " x " << camera->height
        << " but the frame is " << xyz.width << " x " << xyz.height;
      error = s.str();
    }
    if (!error.empty())
      return false;
    out.camera = *camera;
    out.camera_source = "profile";
  }
  else {
    IntrinsicsFit fit;
    if (!estimateIntrinsics(xyz, fit, error)) {
      // An empty frame is not an error: it simply has no grasp.
      if (error.find("fewer than 16") == std::string::npos)
        return false;
      error.clear();
      fit.intrinsics.width = xyz.width;
      fit.intrinsics.height = xyz.height;
    }
    out.camera = fit.intrinsics;
    out.camera_source = "estimated";
    out.camera_rms_px = fit.rms_px;
  }

  // --- edges
  auto t = Clock::now();
  if (!labelEdges(xyz, p.edges, out.edge_labels, error))
    return false;
  PlanStats& st = out.stats;
  for (std::uint32_t l : out.edge_labels) {
    st.dd_pixels += (l & EDGE_DD) != 0;
    st.cd_convex_pixels += (l & EDGE_CD_CONVEX) != 0;
    st.cd_concave_pixels += (l & EDGE_CD_CONCAVE) != 0;
  }
  out.timing.edges_ms = msSince(t);

  // --- segments
  t = Clock::now();
  extractSegments(xyz, out.edge_labels, p, out.segments, st.chains);
  st.segments = out.segments.size();
  std::vector<int> longs;
  for (const Segment& s : out.segments)
    if (s.lengthPx() >= p.min_segment_px)
      longs.push_back(s.id);
  st.long_segments = longs.size();
  out.timing.segments_ms = msSince(t);

  // --- pairs (image-space tests)
  t = Clock::now();
  const double phi_deg = p.angle_test == PlannerParams::AngleTest::FrictionCone
                             ? std::atan(gripper_.friction_coefficient) / kDeg
                             : p.angle_tolerance_deg;
  const float cos_parallel = static_cast<float>(
      std::cos(std::min(89.0, p.angle_test == PlannerParams::AngleTest::FrictionCone
                                  ? 2 * phi_deg
                                  : phi_deg) *
               kDeg));
  // Median depth of every segment, for the gripper-derived image distance window.
  std::vector<float> seg_depth(out.segments.size(), 1.0f);
  for (const Segment& sg : out.segments) {
    std::vector<float> zs;
    for (int idx : sg.pixels)
      if (xyz.finite(static_cast<std::size_t>(idx)))
        zs.push_back(xyz.z[static_cast<std::size_t>(idx)]);
    if (!zs.empty()) {
      std::nth_element(zs.begin(), zs.begin() + zs.size() / 2, zs.end());
      seg_depth[sg.id] = zs[zs.size() / 2];
    }
  }
  std::vector<Candidate> cands;
  for (std::size_t a = 0; a < longs.size(); ++a)
    for (std::size_t b = a + 1; b < longs.size(); ++b) {
      const Segment& si = out.segments[longs[a]];
      const Segment& sj = out.segments[longs[b]];
      ++st.pairs_tried;
      const Eigen::Vector2f di = si.direction(), dj = sj.direction();
      if (std::fabs(di.dot(dj)) < cos_parallel)
        continue;
      ++st.pass_angle;
      // Overlap: each segment's part that the other projects onto is its contact
      // region.
      const float li = si.lengthPx(), lj = sj.lengthPx();
      const float ti0 = (sj.p0 - si.p0).dot(di), ti1 = (sj.p1 - si.p0).dot(di);
      const float tj0 = (si.p0 - sj.p0).dot(dj), tj1 = (si.p1 - sj.p0).dot(dj);
      Candidate c;
      c.i = si.id;
      c.j = sj.id;
      c.lo[0] = std::max(0.0f, std::min(ti0, ti1));
      c.hi[0] = std::min(li, std::max(ti0, ti1));
      c.lo[1] = std::max(0.0f, std::min(tj0, tj1));
      c.hi[1] = std::min(lj, std::max(tj0, tj1));
      if (c.hi[0] - c.lo[0] < p.min_overlap_px || c.hi[1] - c.lo[1] < p.min_overlap_px)
        continue;
      ++st.pass_overlap;
      const Eigen::Vector2f ci = si.p0 + di * (0.5f * (c.lo[0] + c.hi[0]));
      const Eigen::Vector2f cj = sj.p0 + dj * (0.5f * (c.lo[1] + c.hi[1]));
      const Eigen::Vector2f line = cj - ci;
      // Relative position: each object side faces the other segment. CD normals have no
      // measured side and are turned toward the partner.
      c.n[0] =
          si.has_side ? si.normal : (si.normal.dot(line) >= 0 ? si.normal : -si.normal);
      c.n[1] = sj.has_side ? sj.normal
                           : (sj.normal.dot(-line) >= 0 ? sj.normal : -sj.normal);
      if (!(c.n[0].dot(line) > 0 && c.n[1].dot(-line) > 0 && c.n[0].dot(c.n[1]) < 0))
        continue;
      ++st.pass_relative;
      const float dist = std::fabs(line.dot(c.n[0]));
      const float max_px =
          p.max_pair_distance_px > 0
              ? p.max_pair_distance_px
              : static_cast<float>(
                    1.25 * gripper_.max_opening_m * out.camera.fx /
                    std::max(0.05f, std::min(seg_depth[si.id], seg_depth[sj.id])));
      if (!(dist > p.min_pair_distance_px && dist < max_px))
        continue;
      ++st.pass_image_distance;
      const Eigen::Vector2f l = line.normalized();
      const double ai = std::acos(std::min(1.0f, c.n[0].dot(l))) / kDeg;
      const double aj = std::acos(std::min(1.0f, c.n[1].dot(-l))) / kDeg;
      if (p.angle_test == PlannerParams::AngleTest::FrictionCone) {
        c.worst_angle_deg = static_cast<float>(std::max(ai, aj));
        if (c.worst_angle_deg > phi_deg)
          continue;
      }
      else {
        c.worst_angle_deg =
            static_cast<float>(std::acos(std::min(1.0f, -c.n[0].dot(c.n[1]))) / kDeg);
        if (c.worst_angle_deg > phi_deg)
          continue;
      }
      ++st.pass_friction;
      cands.push_back(c);
    }
  out.timing.pairs_ms = msSince(t);

  // --- geometry: contacts, width, plane, pose, collision, score
  t = Clock::now();
  std::vector<Grasp> grasps;
  pcl::PointCloud<pcl::PointXYZ>::Ptr plane_pts(new pcl::PointCloud<pcl::PointXYZ>);
  std::vector<int> scratch_px;
  const double max_w = gripper_.maxObjectWidth(), min_w = gripper_.min_opening_m;
  const double wsum = p.weights.plane_fit + p.weights.segment_length +
                      p.weights.overlap + p.weights.friction_margin +
                      p.weights.width_margin + p.weights.approach_angle +
                      p.weights.jaw_margin;
  for (const Candidate& c : cands) {
    const Segment& si = out.segments[c.i];
    const Segment& sj = out.segments[c.j];
    Region r[2];
    if (!buildRegion(xyz, si, c.n[0], c.lo[0], c.hi[0], p, r[0]) ||
        !buildRegion(xyz, sj, c.n[1], c.lo[1], c.hi[1], p, r[1]) ||
        r[0].length_m > p.max_contact_length_m ||
        r[1].length_m > p.max_contact_length_m)
      continue;
    ++st.pass_contacts;
    // Contact points: each region's centre, moved along the closing direction to the
    // outermost points (10th percentile) under the finger pad (within half a finger
    // width of the centre), where the closing jaw first touches. On a straight edge
    // this is the centre; on a rim arc it is the arc, not its chord.
    const Eigen::Vector3d dir = (r[1].centre - r[0].centre).normalized();
    for (int k = 0; k < 2; ++k) {
      std::vector<double> proj;
      proj.reserve(r[k].points.size());
      for (const auto& q : r[k].points) {
        const Eigen::Vector3d d = q - r[k].centre;
        if ((d - d.dot(dir) * dir).norm() <= 0.5 * gripper_.finger_width_m)
          proj.push_back(q.dot(dir));
      }
      if (proj.empty())
        continue;
      const std::size_t at = proj.size() / 10;
      if (k == 0)
        std::nth_element(proj.begin(), proj.begin() + at, proj.end());
      else
        std::nth_element(proj.begin(), proj.begin() + at, proj.end(),
                         std::greater<double>());
      r[k].centre += (proj[at] - r[k].centre.dot(dir)) * dir;
    }
    const double width = (r[1].centre - r[0].centre).dot(dir);
    if (!(width >= min_w && width <= max_w))
      continue;
    ++st.pass_width;
    // Approach plane through both contact regions and the surface between them.
    // Approach plane through both contact regions and the surface between them, each
    // pixel once (repeated points make RANSAC draw degenerate samples).
    std::vector<int>& plane_px = scratch_px;
    plane_px.clear();
    for (const Region& rr : r)
      for (const auto& q : rr.pixels)
        if (validAt(xyz, q.x(), q.y()))
          plane_px.push_back(q.y() * xyz.width + q.x());
    {
      const Eigen::Vector2d a0(r[0].px_segment[0], r[0].px_segment[1]);
      const Eigen::Vector2d a1(r[0].px_segment[2], r[0].px_segment[3]);
      // Pair the ends of region 1 with those of region 0 that they face.
      Eigen::Vector2d b0(r[1].px_segment[0], r[1].px_segment[1]);
      Eigen::Vector2d b1(r[1].px_segment[2], r[1].px_segment[3]);
      if ((b0 - a0).norm() + (b1 - a1).norm() > (b1 - a0).norm() + (b0 - a1).norm())
        std::swap(b0, b1);
      if (!interiorContinuous(xyz, out.edge_labels, a0, a1, b0, b1, p))
        continue;
      ++st.pass_interior;
      const double along = std::max((a1 - a0).norm(), (b1 - b0).norm());
      const double across = std::max((b0 - a0).norm(), (b1 - a1).norm());
      const int na = std::max(1, static_cast<int>(along / p.interior_step_px));
      const int nc = std::max(1, static_cast<int>(across / p.interior_step_px));
      for (int ia = 0; ia <= na; ++ia)
        for (int ic = 1; ic < nc; ++ic) {
          const double s = static_cast<double>(ia) / na,
                       q = static_cast<double>(ic) / nc;
          const Eigen::Vector2d e0 = a0 + s * (a1 - a0), e1 = b0 + s * (b1 - b0);
          const Eigen::Vector2d px = e0 + q * (e1 - e0);
          const int u = static_cast<int>(std::lround(px.x())),
                    v = static_cast<int>(std::lround(px.y()));
          if (validAt(xyz, u, v))
            plane_px.push_back(v * xyz.width + u);
        }
    }
    std::sort(plane_px.begin(), plane_px.end());
    plane_px.erase(std::unique(plane_px.begin(), plane_px.end()), plane_px.end());
    plane_pts->clear();
    for (const int idx : plane_px)
      plane_pts->push_back(pcl::PointXYZ(xyz.x[idx], xyz.y[idx], xyz.z[idx]));
    if (plane_pts->size() < 3 || nearlyCollinear(*plane_pts))
      continue;
    pcl::SampleConsensusModelPlane<pcl::PointXYZ>::Ptr model(
        new QuietPlaneModel(plane_pts));
    pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, p.plane_inlier_m);
    ransac.setMaxIterations(p.ransac_max_iterations);
    if (!ransac.computeModel())
      continue;
    pcl::Indices inliers;
    ransac.getInliers(inliers);
    const double ratio = static_cast<double>(inliers.size()) / plane_pts->size();
    if (ratio < p.plane_min_inlier_ratio || inliers.size() < 3)
      continue;
    Eigen::VectorXf coeff, refined;
    ransac.getModelCoefficients(coeff);
    model->optimizeModelCoefficients(inliers, coeff, refined);
    Eigen::Vector3d normal(refined[0], refined[1], refined[2]);
    if (!(normal.norm() > 1e-9))
      continue;
    const double nn = normal.norm();
    normal /= nn;
    const double d0 = refined[3] / nn;
    double ss = 0;
    for (const auto idx : inliers) {
      const auto& q = (*plane_pts)[idx];
      const double dist = normal.dot(Eigen::Vector3d(q.x, q.y, q.z)) + d0;
      ss += dist * dist;
    }
    const double rms = std::sqrt(ss / inliers.size());
    ++st.pass_plane;

    Grasp g;
    g.position = 0.5 * (r[0].centre + r[1].centre);
    g.approach = normal.dot(g.position) > 0 ? normal : Eigen::Vector3d(-normal);
    Eigen::Vector3d close = r[1].centre - r[0].centre;
    close -= close.dot(g.approach) * g.approach;
    if (close.norm() < 0.3 * width)
      continue; // contacts lie along the approach: no closing direction in the plane
    g.closing = close.normalized();
    g.third = g.closing.cross(g.approach);
    Eigen::Matrix3d R;
    R.col(0) = g.third;
    R.col(1) = g.closing;
    R.col(2) = g.approach;
    g.orientation = Eigen::Quaterniond(R).normalized();
    g.width_m = width;
    g.pregrasp_position = g.position - gripper_.pregrasp_backoff_m * g.approach;
    for (int k = 0; k < 2; ++k) {
      const Segment& s = k == 0 ? si : sj;
      Contact& ct = g.contacts[k];
      ct.point = r[k].centre;
      ct.pixel = r[k].centre_px;
      ct.pixel_segment = r[k].px_segment;
      ct.edge_type = s.edge_type;
      ct.segment_id = s.id;
      g.segment_length_m[k] = segmentLength3d(xyz, s);
    }
    const double tight =
        std::min(gripper_.max_opening_m, width + 2 * gripper_.clearance_m);
    if (collides(xyz, out.camera, g, gripper_, p, tight, 0.0,
                 gripper_.finger_insertion_m))
      continue;
    ++st.pass_collision;
    // Insertion: as deep as the fingers and the palm stay clear of observed points.
    g.insertion_m = gripper_.finger_insertion_m;
    if (p.insertion_step_m > 0)
      for (double ins = gripper_.finger_length_m - p.insertion_palm_standoff_m;
           ins > gripper_.finger_insertion_m; ins -= p.insertion_step_m)
        if (!collides(xyz, out.camera, g, gripper_, p, tight, 0.0, ins)) {
          g.insertion_m = ins;
          break;
        }
    // Pre-grasp opening: as wide as the jaws go while the opened fingers and the palm,
    // on their way in from the pre-grasp pose, clear every observed point; a jaw opened
    // only to the contact width plus clearance turns small pose errors into pushes.
    g.pregrasp_opening_m = tight;
    for (double o = gripper_.max_opening_m; o > tight; o -= p.pregrasp_opening_step_m)
      if (!collides(xyz, out.camera, g, gripper_, p, o, gripper_.pregrasp_backoff_m,
                    g.insertion_m)) {
        g.pregrasp_opening_m = o;
        break;
      }
    g.plane_rms_m = rms;
    g.plane_inlier_ratio = ratio;
    g.friction_angle_deg = c.worst_angle_deg;
    g.overlap_m = std::min(r[0].length_m, r[1].length_m);
    const double view = clamp01(g.approach.dot(g.position.normalized()));
    g.approach_angle_deg = std::acos(view) / kDeg;
    ScoreTerms& tm = g.terms;
    tm.plane_fit = clamp01(1.0 - rms / p.plane_inlier_m);
    tm.segment_length = clamp01(std::min(g.segment_length_m[0], g.segment_length_m[1]) /
                                gripper_.finger_width_m);
    tm.overlap = clamp01(g.overlap_m / gripper_.finger_width_m);
    tm.friction_margin = clamp01((phi_deg - c.worst_angle_deg) / phi_deg);
    tm.width_margin =
        clamp01(std::min(width - min_w, max_w - width) / (0.5 * (max_w - min_w)));
    tm.approach_angle = view;
    tm.jaw_margin = clamp01((g.pregrasp_opening_m - width) / 0.03);
    const PlannerParams::Weights& w = p.weights;
    g.score = (w.plane_fit * tm.plane_fit + w.segment_length * tm.segment_length +
               w.overlap * tm.overlap + w.friction_margin * tm.friction_margin +
               w.width_margin * tm.width_margin + w.approach_angle * tm.approach_angle +
               w.jaw_margin * tm.jaw_margin) /
              wsum;
    grasps.push_back(g);
  }
  out.timing.geometry_ms = msSince(t);

  // --- ranking: best first, ties broken by segment ids so the order is total.
  t = Clock::now();
  std::sort(grasps.begin(), grasps.end(), [](const Grasp& a, const Grasp& b) {
    if (a.score != b.score)
      return a.score > b.score;
    if (a.contacts[0].segment_id != b.contacts[0].segment_id)
      return a.contacts[0].segment_id < b.contacts[0].segment_id;
    return a.contacts[1].segment_id < b.contacts[1].segment_id;
  });
  const double cos_dup = std::cos(20.0 * kDeg);
  for (const Grasp& g : grasps) {
    bool dup = false;
    if (p.suppress_radius_m > 0)
      for (const Grasp& k : out.grasps)
        if ((k.position - g.position).norm() < p.suppress_radius_m &&
            std::fabs(k.closing.dot(g.closing)) > cos_dup) {
          dup = true;
          break;
        }
    if (dup) {
      ++st.suppressed;
      continue;
    }
    if (p.max_grasps > 0 && static_cast<int>(out.grasps.size()) >= p.max_grasps)
      break;
    out.grasps.push_back(g);
  }
  st.grasps = out.grasps.size();
  out.timing.ranking_ms = msSince(t);
  out.timing.total_ms = msSince(t_start);
  return true;
}

} // namespace edgegrasp
