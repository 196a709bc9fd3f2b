// GraspPlanner::plan: the method as a pipeline of the stages in planner_stages.h
// (METHOD.md steps 6–12), with the per-stage counts and timings.
#include "planner/frame_access.h"

#include <edgegrasp/filters/detail/bands.h>
#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/grasp_planner.h>
#include <edgegrasp/planner_stages.h>

#include <chrono>
#include <functional>
#include <iterator>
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

// The frame's shape and the intrinsics to plan with: the profile's, checked against
// the frame, or recovered from the cloud.
bool
frameCamera(const OrganizedXYZ& xyz, const CameraIntrinsics* camera, PlanResult& out,
            std::string& error)
{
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
    // The profile must describe this cloud: its projection lands each point on its own
    // pixel (checked where the cloud has enough points to tell).
    std::size_t points = 0;
    const double miss = profileMedianResidualPx(xyz, *camera, points);
    if (points >= 16 && miss > kMaxIntrinsicsRmsPx) {
      std::ostringstream s;
      s << "camera profile does not describe this cloud: it projects the points a "
           "median "
        << miss << " px away from their pixels";
      IntrinsicsFit fit;
      std::string ignored;
      if (estimateIntrinsics(xyz, fit, ignored))
        s << " (the cloud itself fits fx " << fit.intrinsics.fx << ", fy "
          << fit.intrinsics.fy << ", cx " << fit.intrinsics.cx << ", cy "
          << fit.intrinsics.cy << ")";
      error = s.str();
      return false;
    }
    out.camera = *camera;
    out.camera_source = "profile";
  }
  else {
    IntrinsicsFit fit;
    if (!estimateIntrinsics(xyz, fit, error)) {
      // An empty frame is not an error: it simply has no grasp.
      if (error.find("fewer than 16") == std::string::npos)
        return false;
      // Too few points to estimate anything: the Kinect defaults stand in, and the
      // result says so.
      error.clear();
      out.camera = CameraIntrinsics::kinectV1(); // its field of view, at this size
      out.camera.fx *= xyz.width / 640.0;
      out.camera.fy = out.camera.fx;
      out.camera.width = xyz.width;
      out.camera.height = xyz.height;
      out.camera.cx = 0.5 * (xyz.width - 1);
      out.camera.cy = 0.5 * (xyz.height - 1);
      out.camera_source = "default";
      out.camera_rms_px = NAN;
      return true;
    }
    out.camera = fit.intrinsics;
    out.camera_source = "estimated";
    out.camera_rms_px = fit.rms_px;
  }
  return true;
}

// The sensor behind the frame (the camera's, else the parameters'), the edge parameters
// its noise gives, and the frame to plan on: `xyz`, or `filtered` when the sensor has
// artefacts to remove (counted in out.stats).
const OrganizedXYZ&
sensorFrame(const OrganizedXYZ& xyz, const CameraIntrinsics* camera,
            const PlannerParams& p, PlanResult& out, filters::EdgeParams& edges,
            OrganizedXYZ& filtered)
{
  const SensorModel& sensor =
      camera && camera->sensor.kind != SensorModel::Kind::Unspecified ? camera->sensor
                                                                      : p.sensor;
  out.camera.sensor = sensor;
  edges = applySensor(sensor, p.edges, out.camera.fx);
  if (sensor.kind != SensorModel::Kind::TimeOfFlight &&
      sensor.kind != SensorModel::Kind::ActiveStereo)
    return xyz;
  filtered = xyz;
  const PrefilterCounts removed =
      prefilterDepth(sensor, edges, filtered, out.camera.fx);
  out.stats.flying_pixels = removed.flying;
  out.stats.speckle_pixels = removed.speckle;
  out.stats.ramp_pixels = removed.ramp;
  return filtered;
}

// The support plane (the table), found once per frame and kept in the result.
stages::SupportPlane
supportOf(const OrganizedXYZ& frame, const SceneParams& scene, PlanResult& out)
{
  const stages::SupportPlane support = stages::findSupportPlane(frame, scene);
  out.support.found = support.found;
  out.support.normal = support.normal;
  out.support.offset = support.offset;
  out.support.inlier_ratio = support.inlier_ratio;
  return support;
}

// The stages every candidate grasp goes through once it has a pose, for either hand:
// not all on the support (a crease or noise on the table, not an object) nor beneath
// it (the floor beyond its edge), inside the workspace, clear of the observed points,
// no finger beneath what stands on the support (not for a rim pinch, whose outer pad
// runs down the wall's outside under the rim by design); then scored and kept.
CandidateStage
keepIfClear(const OrganizedXYZ& frame, const stages::SupportPlane& support,
            const PlannerParams& p, const GripperProfile& gripper, double phi_deg,
            const CameraIntrinsics& camera, PlanStats& st, Grasp& g,
            std::vector<Grasp>& grasps, bool rim = false)
{
  if (stages::onSupport(g, support, p.scene))
    return CandidateStage::Support;
  ++st.pass_support;
  if (!stages::inWorkspace(g, p.scene))
    return CandidateStage::Workspace;
  ++st.pass_workspace;
  stages::BeneathCheck beneath{support, p.scene};
  if (gripper.threeFinger() ? !stages::clearThreeFingerHand(frame, camera, gripper,
                                                            p.collision, g, &beneath)
                            : !stages::clearHand(frame, camera, gripper, p.collision, g,
                                                 rim ? nullptr : &beneath)) {
    if (!beneath.found)
      return CandidateStage::Collision;
    ++st.pass_collision;
    return CandidateStage::Beneath;
  }
  ++st.pass_collision;
  ++st.pass_beneath;
  stages::scoreGrasp(gripper, phi_deg, p.plane, p.ranking, g);
  grasps.push_back(g);
  return CandidateStage::Kept;
}

// What one band of candidates produced: counts, grasps and, when asked, records.
struct Band {
  PlanStats counts;
  std::vector<Grasp> kept;
  std::vector<CandidateRecord> records;
};

// A candidate's record, written into the band's list when it goes out of scope with
// the stage it reached; nothing when records are off.
class Recorder {
public:
  Recorder(std::vector<CandidateRecord>* out, const std::vector<Segment>& segments,
           const int* ids, int count)
  : out_(out)
  {
    if (out_)
      rec_ =
          stages::detail::segmentRecord(CandidateStage::Contacts, segments, ids, count);
  }
  Recorder(const Recorder&) = delete;
  Recorder&
  operator=(const Recorder&) = delete;
  ~Recorder()
  {
    if (out_)
      out_->push_back(rec_);
  }
  void
  stage(CandidateStage s)
  {
    rec_.stage = s;
  }
  void
  pixel(int k, const Eigen::Vector2d& px)
  {
    rec_.pixel[static_cast<std::size_t>(k)] = px.cast<float>();
  }
  void
  contact(int k, const Contact& c)
  {
    pixel(k, c.pixel);
    rec_.segment_id[static_cast<std::size_t>(k)] = c.segment_id;
  }
  // A grasp's two contacts (a rim pinch's: one segment, two contacts).
  void
  contacts(const Grasp& g)
  {
    rec_.count = 2;
    contact(0, g.contacts[0]);
    contact(1, g.contacts[1]);
  }

private:
  std::vector<CandidateRecord>* out_;
  CandidateRecord rec_;
};

// The geometry counts of one band of candidates, added to the frame's.
void
addGeometryCounts(const PlanStats& part, PlanStats& st)
{
  st.pass_contacts += part.pass_contacts;
  st.pass_interior += part.pass_interior;
  st.pass_plane += part.pass_plane;
  st.pass_closing += part.pass_closing;
  st.pass_width += part.pass_width;
  st.pass_support += part.pass_support;
  st.pass_workspace += part.pass_workspace;
  st.pass_collision += part.pass_collision;
  st.pass_beneath += part.pass_beneath;
}

// Runs geometry(k, band) for the n candidates on p.threads threads: each band of
// candidates keeps its grasps, counts and records apart, joined in candidate order, so
// the lists and the counts are those of one thread.
template <class Geometry>
std::vector<Grasp>
eachCandidate(std::size_t n, const PlannerParams& p, PlanResult& out, Geometry geometry)
{
  const filters::detail::Bands bands = filters::detail::bandsForItems(p.threads, n, 8);
  std::vector<Band> parts(static_cast<std::size_t>(bands.count));
  filters::detail::forEachBand(
      static_cast<int>(n), bands, [&](int k0, int k1, int band) {
        Band& b = parts[static_cast<std::size_t>(band)];
        if (p.record_candidates) // a record never allocates in ~Recorder
          b.records.reserve(static_cast<std::size_t>(k1 - k0));
        for (int k = k0; k < k1; ++k)
          geometry(static_cast<std::size_t>(k), b);
      });
  std::vector<Grasp> grasps;
  for (Band& b : parts) {
    addGeometryCounts(b.counts, out.stats);
    for (Grasp& g : b.kept)
      grasps.push_back(std::move(g));
    out.candidates.insert(out.candidates.end(), b.records.begin(), b.records.end());
  }
  return grasps;
}

// Step 12: best first, duplicates suppressed.
void
rank(std::vector<Grasp>& grasps, const RankingParams& ranking, PlanResult& out)
{
  const auto t = Clock::now();
  stages::rankGrasps(grasps, ranking, out.grasps, out.stats.suppressed);
  out.stats.grasps = out.grasps.size();
  out.timing.ranking_ms = msSince(t);
}

// What placing a pair's contacts needs besides the pair: the frame and its support,
// the parameters, the hand and the result so far (segments, camera).
struct PairScene {
  const OrganizedXYZ& frame;
  const stages::SupportPlane& support;
  const PlannerParams& p;
  const GripperProfile& gripper;
  const filters::EdgeParams& edges;
  double phi_deg;
  const PlanResult& out;
};

// One placement of a pair's contacts along `axis`, the grasp's pose and the tests after
// it, on copies of the regions. `circle`: two arcs of one circle close on its diameter
// (rimContacts, fitted in the plane across the viewing ray when `across_the_ray`, else
// across the approach plane's normal; else uprightContacts, on the regions' chain
// points, found on first need into `regions`), or the try ends at Closing, counting
// nothing; else the outermost points under the pads (placeContacts). `sphere`: set when
// a silhouette's circle across the viewing ray fitted.
CandidateStage
placeOnce(const PairScene& c, const stages::PairCandidate& pair,
          std::array<stages::ContactRegion, 2>& regions, bool& chained,
          const stages::ApproachPlane& plane, const Eigen::Vector3d& axis,
          bool across_the_ray, bool circle, PlanStats& counts, bool& sphere,
          std::vector<Grasp>& kept)
{
  const std::array<bool, 2> dd = {c.out.segments[pair.i].edge_type == EDGE_DD,
                                  c.out.segments[pair.j].edge_type == EDGE_DD};
  std::array<stages::ContactRegion, 2> rg = regions;
  double width;
  if (circle) {
    const Eigen::Vector3d across =
        across_the_ray ? Eigen::Vector3d((rg[0].centre + rg[1].centre).normalized())
                       : plane.normal;
    width = stages::rimContacts(rg, axis, across, dd, c.out.camera);
    sphere = across_the_ray && width >= 0;
    if (width < 0) {
      // The rest of each region's outline along its chain, once per pair.
      if (!chained) {
        const int ids[2] = {pair.i, pair.j};
        for (int k = 0; k < 2; ++k)
          stages::chainPoints(c.frame, c.out.segments, ids[k], 2, c.p.contacts, c.edges,
                              regions[k].beside);
        chained = true;
      }
      for (int k = 0; k < 2; ++k)
        rg[k].beside = regions[k].beside;
      width = stages::uprightContacts(rg, axis, c.support, dd, c.out.camera);
    }
    if (width < 0)
      return CandidateStage::Closing;
  }
  else
    width = stages::placeContacts(
        rg, axis,
        stages::graspApproach(plane, 0.5 * (rg[0].centre + rg[1].centre), axis), dd,
        c.out.camera, c.gripper,
        c.gripper.finger_length_m - c.p.collision.insertion_palm_standoff_m);
  if (!(width >= c.gripper.min_opening_m && width <= c.gripper.maxObjectWidth()))
    return CandidateStage::Width;
  ++counts.pass_width;
  Grasp g;
  stages::graspPose(c.frame, c.out.segments, pair, rg, width, plane, axis, c.gripper,
                    g);
  const PlanStats placed = counts;
  const CandidateStage stage = keepIfClear(c.frame, c.support, c.p, c.gripper,
                                           c.phi_deg, c.out.camera, counts, g, kept);
  if (stage != CandidateStage::Collision || !c.p.plane.from_above)
    return stage;
  // The hand met observed points along the plane's normal: a pair seen from the side
  // (an upright can's silhouettes, its front bulging into the palm) tried again from
  // above, on the points near the top of what the regions outline.
  stages::ApproachPlane top = plane;
  if (!stages::fromAbove(regions, axis, c.support, c.gripper, c.out.camera, top, rg))
    return stage;
  const double w_top = stages::placeContacts(
      rg, axis, stages::graspApproach(top, 0.5 * (rg[0].centre + rg[1].centre), axis),
      dd, c.out.camera, c.gripper,
      c.gripper.finger_length_m - c.p.collision.insertion_palm_standoff_m);
  if (!(w_top >= c.gripper.min_opening_m && w_top <= c.gripper.maxObjectWidth()))
    return stage;
  PlanStats again = placed;
  stages::graspPose(c.frame, c.out.segments, pair, rg, w_top, top, axis, c.gripper, g);
  // A placement tried after a collision clears the observed points with its boxes
  // unshrunk, as the three-finger retries do: otherwise it may only pass inside the
  // margin of what the first one met.
  PlannerParams strict = c.p;
  strict.collision.margin_m = 0.0;
  if (keepIfClear(c.frame, c.support, strict, c.gripper, c.phi_deg, c.out.camera, again,
                  g, kept) != CandidateStage::Kept)
    return stage;
  counts = again;
  return CandidateStage::Kept;
}

// The placements of one pair, in this order: two arcs of depth edges (round
// silhouettes) across the viewing ray on the silhouette's circle (a sphere); the
// plane's axis on a circle (a cylinder's rim, whose silhouette across the ray is an
// ellipse); across the ray on the outermost points; the plane's axis on them. Other
// pairs: the plane's axis on a circle, then on the outermost points. Once a circle
// fitted, the points are not tried (only placeOnce's placement from above, after a
// collision, takes the points near the regions' top): the pads, wider than a chord's
// region, would close on a wider chord nearer its centre than the width says; once the
// silhouette's circle fitted (a sphere's size), nothing else is (a circle in the plane
// of a sphere's silhouette arcs came out 4 mm smaller than the sphere). The first that
// keeps a grasp decides; else the one that got furthest. Adds the deciding try's counts
// to the band's and returns its stage.
CandidateStage
placePair(const PairScene& c, const stages::PairCandidate& pair,
          std::array<stages::ContactRegion, 2>& regions,
          const stages::ApproachPlane& plane, const Eigen::Vector3d& closing,
          Band& band)
{
  struct Try {
    bool ray, circle;
  };
  Eigen::Vector3d across_ray;
  const bool round = c.out.segments[pair.i].edge_type == EDGE_DD &&
                     c.out.segments[pair.j].edge_type == EDGE_DD &&
                     stages::silhouetteClosing(regions, closing, across_ray);
  static constexpr Try kRound[] = {
      {true, true}, {false, true}, {true, false}, {false, false}};
  static constexpr Try kOther[] = {{false, true}, {false, false}};
  const Try* const tries = round ? kRound : kOther;
  const std::size_t n_tries = round ? std::size(kRound) : std::size(kOther);
  CandidateStage decided = CandidateStage::Closing;
  PlanStats decided_counts;
  bool fitted = false, chained = false;
  for (std::size_t k = 0; k < n_tries; ++k) {
    const Try& t = tries[k];
    if (fitted && !t.circle)
      break;
    PlanStats counts;
    bool sphere = false;
    const CandidateStage s =
        placeOnce(c, pair, regions, chained, plane, t.ray ? across_ray : closing, t.ray,
                  t.circle, counts, sphere, band.kept);
    fitted |= t.circle && s != CandidateStage::Closing;
    if (k == 0 || s > decided) {
      decided = s;
      decided_counts = counts;
    }
    if (s == CandidateStage::Kept || sphere)
      break;
  }
  addGeometryCounts(decided_counts, band.counts);
  return decided;
}

// Steps 7–12 for jaws: pairs of segments, the geometry of each, then the ranking.
void
planPairs(const OrganizedXYZ& frame, const PlannerParams& p,
          const GripperProfile& gripper, const filters::EdgeParams& edges,
          const std::vector<int>& longs, PlanResult& out)
{
  PlanStats& st = out.stats;
  // --- pairs (steps 7–8, image space)
  auto t = Clock::now();
  const std::vector<stages::PairCandidate> pairs = stages::findPairs(
      out.segments, longs, stages::segmentDepths(frame, out.segments), out.camera,
      gripper, p.pairs, st, p.record_candidates ? &out.candidates : nullptr);
  out.timing.pairs_ms = msSince(t);

  // --- geometry per pair (steps 9–11): contacts, width, interior, plane, pose, hand
  t = Clock::now();
  const stages::SupportPlane support = supportOf(frame, p.scene, out);
  const double phi_deg = stages::angleLimitDeg(p.pairs, gripper);
  const double max_w = gripper.maxObjectWidth();
  std::vector<Grasp> grasps =
      eachCandidate(pairs.size(), p, out, [&](std::size_t k, Band& band) {
        thread_local std::vector<int> plane_px;
        PlanStats& counts = band.counts;
        const stages::PairCandidate& pair = pairs[k];
        const int ids[2] = {pair.i, pair.j};
        Recorder rec(p.record_candidates ? &band.records : nullptr, out.segments, ids,
                     2);
        std::array<stages::ContactRegion, 2> regions;
        if (!stages::contactRegions(frame, out.segments, pair, p.contacts, edges,
                                    regions))
          return;
        ++counts.pass_contacts;
        rec.pixel(0, regions[0].centre_px);
        rec.pixel(1, regions[1].centre_px);
        // A jaw spans at most the centres' distance on straight edges (a little more on
        // rims): pairs far wider than the gripper go before the plane fit.
        rec.stage(CandidateStage::TooWide);
        if (stages::centreDistance(regions) > 1.2 * max_w + 0.01)
          return;
        rec.stage(CandidateStage::Interior);
        const stages::InteriorQuad quad = stages::interiorQuad(regions);
        const stages::Interior interior = stages::interiorContinuity(
            frame, out.edge_labels, quad, edges, p.plane.accept_occluded_interior);
        if (interior == stages::Interior::Broken)
          return;
        ++counts.pass_interior;
        rec.stage(CandidateStage::Plane);
        stages::approachPlanePixels(frame, regions, quad, p.plane, plane_px,
                                    interior == stages::Interior::Occluded ? &edges
                                                                           : nullptr);
        stages::ApproachPlane plane;
        if (!stages::fitApproachPlane(frame, plane_px, p.plane, plane))
          return;
        ++counts.pass_plane;
        rec.stage(CandidateStage::Closing);
        Eigen::Vector3d closing;
        if (!stages::closingAxis(regions, plane, p.contacts, phi_deg, closing))
          return;
        ++counts.pass_closing;
        rec.stage(placePair(PairScene{frame, support, p, gripper, edges, phi_deg, out},
                            pair, regions, plane, closing, band));
      });
  // --- rim pinches: a DD segment whose object side is an open container's inside
  std::vector<Grasp> rims =
      eachCandidate(longs.size(), p, out, [&](std::size_t k, Band& band) {
        Grasp g;
        const stages::Rim rim = stages::rimPinch(
            frame, out.edge_labels, out.segments[static_cast<std::size_t>(longs[k])],
            support, p.scene, out.camera, gripper, p.rims, phi_deg, g);
        if (rim == stages::Rim::None)
          return;
        const int ids[1] = {longs[k]};
        Recorder rec(p.record_candidates ? &band.records : nullptr, out.segments, ids,
                     1);
        rec.contacts(g);
        if (rim == stages::Rim::Width) {
          rec.stage(CandidateStage::Width);
          return;
        }
        PlanStats rim_counts; // the pair counts stay the pairs'
        rec.stage(keepIfClear(frame, support, p, gripper, phi_deg, out.camera,
                              rim_counts, g, band.kept, true));
      });
  grasps.insert(grasps.end(), rims.begin(), rims.end());
  out.timing.geometry_ms = msSince(t);

  rank(grasps, p.ranking, out);
}

// Steps 7–12 for a three-finger hand: triples instead of pairs (planner_stages.h).
void
planTriples(const OrganizedXYZ& frame, const PlannerParams& p,
            const GripperProfile& gripper, const filters::EdgeParams& edges,
            const std::vector<int>& longs, PlanResult& out)
{
  PlanStats& st = out.stats;
  auto t = Clock::now();
  const std::vector<stages::TripleCandidate> triples = stages::findTriples(
      out.segments, longs, stages::segmentDepths(frame, out.segments), out.camera,
      gripper, p.pairs, st, p.record_candidates ? &out.candidates : nullptr);
  out.timing.pairs_ms = msSince(t);

  t = Clock::now();
  const stages::SupportPlane support = supportOf(frame, p.scene, out);
  const double phi_deg = stages::angleLimitDeg(p.pairs, gripper);
  // A placement tried after one that collided must clear the observed points with its
  // boxes unshrunk: a turn of a few degrees moves a pad about as far as the margin.
  PlannerParams retry = p;
  retry.collision.margin_m = 0;
  // The mixed-pixel fix of every segment side the triples use, once (a segment takes
  // part in many triples).
  stages::MixedPixelFixes fixes;
  for (const stages::TripleCandidate& tc : triples)
    for (int k = 0; k < (tc.ids[1] == tc.ids[2] ? 2 : 3); ++k)
      fixes.add(frame, out.segments[tc.ids[k]], tc.n[k], p.contacts, edges);
  std::vector<Grasp> grasps =
      eachCandidate(triples.size(), p, out, [&](std::size_t k, Band& band) {
        const stages::TripleCandidate& t = triples[k];
        Recorder rec(p.record_candidates ? &band.records : nullptr, out.segments,
                     t.ids.data(), 3);
        Grasp g;
        CandidateStage stage = CandidateStage::Contacts;
        // The later stages; a placement tried after the first is held to `retry` and
        // counts only when kept.
        int calls = 0;
        PlanStats again;
        CandidateStage first_stage = CandidateStage::Kept;
        auto later = [&](Grasp& h) {
          const bool first = calls++ == 0;
          const CandidateStage s =
              keepIfClear(frame, support, first ? p : retry, gripper, phi_deg,
                          out.camera, first ? band.counts : again, h, band.kept);
          if (first)
            first_stage = s;
          else if (s == CandidateStage::Kept) { // the stages the first placement failed
            if (first_stage == CandidateStage::Collision)
              ++band.counts.pass_collision;
            ++band.counts.pass_beneath;
          }
          return s;
        };
        if (stages::threeFingerGrasp(frame, out.edge_labels, out.segments, t,
                                     out.camera, gripper, p, edges, band.counts, g,
                                     &stage, std::ref(later), &fixes))
          for (int f = 0; f < 3; ++f)
            rec.contact(f, g.contacts[static_cast<std::size_t>(f)]);
        rec.stage(stage);
      });
  out.timing.geometry_ms = msSince(t);
  rank(grasps, p.ranking, out);
}

} // namespace

const char*
stageName(CandidateStage stage)
{
  switch (stage) {
  case CandidateStage::Angle: return "angle";
  case CandidateStage::Overlap: return "overlap";
  case CandidateStage::Facing: return "facing";
  case CandidateStage::ImageWidth: return "image width";
  case CandidateStage::ImageFriction: return "image friction";
  case CandidateStage::Contacts: return "contacts";
  case CandidateStage::TooWide: return "too wide";
  case CandidateStage::Interior: return "interior";
  case CandidateStage::Plane: return "plane";
  case CandidateStage::Closing: return "closing";
  case CandidateStage::Width: return "width";
  case CandidateStage::Support: return "support";
  case CandidateStage::Workspace: return "workspace";
  case CandidateStage::Collision: return "collision";
  case CandidateStage::Beneath: return "beneath";
  case CandidateStage::Kept: return "kept";
  }
  return "?";
}

std::string
PlanStats::reason() const
{
  if (grasps > 0)
    return {};
  if (dd_pixels + cd_convex_pixels == 0)
    return "no reachable edge pixels (DD or convex CD) in the frame";
  if (long_segments < 2)
    return "fewer than two reachable segments longer than min_segment_px";
  if (triples) {
    const std::pair<std::size_t, const char*> stages3[] = {
        {pairs_tried, "no two segments in the hand's reach facing each other"},
        {pass_angle, "no triple whose friction cones span the plane (angle test)"},
        {pass_overlap, "no triple whose projection strips meet (overlap test)"},
        {pass_relative, "no triple whose edges face one another"},
        {pass_image_distance, "no triple inside the hand's reach in the image"},
        {pass_friction, "no triple is in force closure (image space)"},
        {pass_contacts, "no triple has enough valid 3D contact points"},
        {pass_interior, "no triple has one continuous surface between its contacts"},
        {pass_plane, "no triple has an approach plane (RANSAC inlier ratio too low)"},
        {pass_closing,
         "no triple takes the hand: no finger layout with every closing direction in "
         "its contact's friction cone and a metric force-focus point"},
        {pass_width, "no triple fits the fingers' strokes"},
        {pass_support,
         "every candidate has all contacts on or beneath the support plane"},
        {pass_workspace, "every candidate lies outside the workspace"},
        {pass_collision, "every candidate collides with observed points"},
        {pass_beneath,
         "every candidate has a finger beneath what stands on the support"}};
    for (const auto& s : stages3)
      if (s.first == 0)
        return s.second;
    return "no grasp left";
  }
  const std::pair<std::size_t, const char*> stages[] = {
      {pass_angle, "no segment pair is parallel enough for the angle test"},
      {pass_overlap, "no parallel pair overlaps (overlap test)"},
      {pass_relative, "no overlapping pair has the object between its segments"},
      {pass_image_distance, "no pair inside the image distance window"},
      {pass_friction, "no pair passes the friction-cone test"},
      {pass_contacts, "no pair has enough valid 3D contact points"},
      {pass_interior, "no pair has one continuous surface between its contacts"},
      {pass_plane, "no pair has an approach plane (RANSAC inlier ratio too low)"},
      {pass_closing,
       "no pair has a closing axis across its contacts (edges not parallel "
       "in 3D within the friction cones, or one behind the other)"},
      {pass_width, "no pair fits the gripper opening range"},
      {pass_support,
       "every candidate has both contacts on or beneath the support plane"},
      {pass_workspace, "every candidate lies outside the workspace"},
      {pass_collision, "every candidate collides with observed points"},
      {pass_beneath,
       "every candidate has a finger beneath what stands on the support"}};
  for (const auto& s : stages)
    if (s.first == 0)
      return s.second;
  return "no grasp left";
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
  if (!frameCamera(xyz, camera, out, error))
    return false;

  // --- the sensor: thresholds from its noise, its artefacts removed
  auto t = Clock::now();
  filters::EdgeParams edges;
  // The pre-filtered copy of the frame (time of flight, stereo) is kept per thread: a
  // new 3.7 MB copy for every frame was page-faulted in again each time.
  thread_local OrganizedXYZ filtered;
  const OrganizedXYZ& frame = sensorFrame(xyz, camera, p, out, edges, filtered);
  edges.threads = p.threads;
  PlanStats& st = out.stats;
  st.triples = gripper_.threeFinger();

  // --- edges (steps 1–5)
  // The edge pixels' list comes with the labels, so the segments need not scan the
  // frame for them (a buffer kept per thread: it is rebuilt for every frame).
  thread_local std::vector<std::size_t> edge_pixels;
  if (!labelEdges(frame, edges, out.edge_labels, edge_pixels, error))
    return false;
  out.timing.edges_ms = msSince(t);

  // --- segments (step 6), and the edge pixels of each type counted on the way
  t = Clock::now();
  stages::EdgePixelCounts counts;
  stages::extractSegments(frame, out.edge_labels, p.segments, out.segments, st.chains,
                          &counts, &edge_pixels);
  st.dd_pixels = counts.dd;
  st.cd_convex_pixels = counts.cd_convex;
  st.cd_concave_pixels = counts.cd_concave;
  st.segments = out.segments.size();
  const std::vector<int> longs = stages::longSegments(out.segments, p.segments);
  st.long_segments = longs.size();
  out.timing.segments_ms = msSince(t);

  // --- pairs or triples, their geometry, the ranking (steps 7–12)
  if (gripper_.threeFinger())
    planTriples(frame, p, gripper_, edges, longs, out);
  else
    planPairs(frame, p, gripper_, edges, longs, out);
  out.timing.total_ms = msSince(t_start);
  return true;
}

} // namespace edgegrasp
