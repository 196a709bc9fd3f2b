// Each planner stage on its own (planner_stages.h), on hand-built frames with known
// answers.
#include "test_util.h"

#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/filters/edge_params.h>
#include <edgegrasp/planner_stages.h>
#include <edgegrasp/synth/scene.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>

using namespace edgegrasp;
using namespace edgegrasp::stages;

namespace {

const CameraIntrinsics kCam = [] {
  CameraIntrinsics k;
  k.width = 160;
  k.height = 120;
  k.fx = k.fy = 400.0;
  k.cx = 79.5;
  k.cy = 59.5;
  return k;
}();

// Straight away from the camera: the approach of a hand seen from above.
const Eigen::Vector3d kAway = Eigen::Vector3d::UnitZ();

// A frame seen by kCam with depth(u, v) per pixel (NaN = missing).
template <typename DepthFn>
filters::OrganizedXYZ
frameFrom(DepthFn depth)
{
  filters::OrganizedXYZ xyz;
  xyz.resize(kCam.width, kCam.height);
  for (int v = 0; v < kCam.height; ++v)
    for (int u = 0; u < kCam.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * kCam.width + u;
      const float z = depth(u, v);
      if (!std::isfinite(z))
        continue;
      xyz.z[i] = z;
      xyz.x[i] = static_cast<float>((u - kCam.cx) / kCam.fx * z);
      xyz.y[i] = static_cast<float>((v - kCam.cy) / kCam.fy * z);
    }
  return xyz;
}

Segment
segment(int id, Eigen::Vector2f p0, Eigen::Vector2f p1, Eigen::Vector2f normal,
        bool has_side = true)
{
  Segment s;
  s.id = id;
  s.edge_type = filters::EDGE_DD;
  s.p0 = p0;
  s.p1 = p1;
  s.normal = normal;
  s.has_side = has_side;
  const int n = static_cast<int>(std::ceil((p1 - p0).norm()));
  for (int k = 0; k <= n; ++k) {
    const Eigen::Vector2f q = p0 + (p1 - p0) * (static_cast<float>(k) / n);
    s.pixels.push_back(static_cast<int>(std::lround(q.y())) * kCam.width +
                       static_cast<int>(std::lround(q.x())));
  }
  return s;
}

// A flat frame at 0.7 m and two facing vertical DD segments 40 px apart, paired: the
// inputs graspPose needs besides the contact regions.
struct FacingPair {
  filters::OrganizedXYZ xyz = frameFrom([](int, int) { return 0.7f; });
  std::vector<Segment> segs = {segment(0, {60, 30}, {60, 90}, {1, 0}),
                               segment(1, {100, 30}, {100, 90}, {-1, 0})};
  PairCandidate pair;
  FacingPair()
  {
    pair.i = 0;
    pair.j = 1;
  }
};

PairParams
pairParams()
{
  return PairParams{};
}

} // namespace

TEST(StageSegments, BoxTopGivesSidedSegmentsAndDepths)
{
  synth::Scene s = test::boxScene(false);
  synth::Rendering r;
  std::string error;
  ASSERT_TRUE(synth::render(s, r, error)) << error;
  std::vector<std::uint32_t> labels;
  ASSERT_TRUE(filters::labelEdges(r.xyz, filters::EdgeParams{}, labels, error))
      << error;
  std::vector<Segment> segs;
  std::size_t chains = 0;
  extractSegments(r.xyz, labels, SegmentParams{}, segs, chains);
  ASSERT_GE(chains, 1u);
  const std::vector<int> longs = longSegments(segs, SegmentParams{});
  int sided = 0;
  for (int id : longs) {
    EXPECT_GE(segs[id].lengthPx(), SegmentParams{}.min_segment_px);
    sided += segs[id].edge_type == filters::EDGE_DD && segs[id].has_side;
  }
  EXPECT_GE(sided, 4) << "the box top's four outline sides";
  SegmentParams strict;
  strict.min_segment_px = 1000;
  EXPECT_TRUE(longSegments(segs, strict).empty());
  // The box top is 12 cm above the table, the camera 0.8 m above it.
  const std::vector<float> depth = segmentDepths(r.xyz, segs);
  ASSERT_EQ(depth.size(), segs.size());
  int near_top = 0;
  for (int id : longs)
    near_top += std::fabs(depth[id] - 0.68f) < 0.03f;
  EXPECT_GE(near_top, 4);
}

TEST(StageSegments, CountsEveryTypeAndGivesTheSameSegmentsWithOrWithoutCounting)
{
  // Labels written by hand: pixels of every type, of two at once, in the last chunk's
  // tail and at index 0, so that the single gathering pass must sort them all.
  filters::OrganizedXYZ xyz;
  xyz.resize(97, 61); // 5917 pixels: two full chunks of 2048 and a tail
  for (std::size_t i = 0; i < xyz.size(); ++i) {
    xyz.x[i] = 0.001f * static_cast<float>(i % 97);
    xyz.y[i] = 0.001f * static_cast<float>(i / 97);
    xyz.z[i] = 1.0f;
  }
  std::vector<std::uint32_t> labels(xyz.size(), 0u);
  for (int u = 5; u < 90; ++u) {
    labels[static_cast<std::size_t>(20) * 97 + u] = filters::EDGE_DD;
    labels[static_cast<std::size_t>(40) * 97 + u] = filters::EDGE_CD_CONVEX;
    labels[static_cast<std::size_t>(50) * 97 + u] = filters::EDGE_CD_CONCAVE;
  }
  labels[0] = filters::EDGE_DD | filters::EDGE_CD_CONVEX;
  labels[xyz.size() - 1] = filters::EDGE_CD_CONCAVE | filters::EDGE_SHADOW;
  labels[4096] = filters::EDGE_DD_OCCLUDED | filters::EDGE_NAN_BOUNDARY; // no type
  EdgePixelCounts counts;
  std::vector<Segment> with, without;
  std::size_t chains_with = 0, chains_without = 0;
  extractSegments(xyz, labels, SegmentParams{}, with, chains_with, &counts);
  extractSegments(xyz, labels, SegmentParams{}, without, chains_without);
  // The same from the list of the pixels with a type bit instead of the frame's scan.
  std::vector<std::size_t> listed;
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (labels[i] &
        (filters::EDGE_DD | filters::EDGE_CD_CONVEX | filters::EDGE_CD_CONCAVE))
      listed.push_back(i);
  EdgePixelCounts listed_counts;
  std::vector<Segment> from_list;
  std::size_t chains_listed = 0;
  extractSegments(xyz, labels, SegmentParams{}, from_list, chains_listed,
                  &listed_counts, &listed);
  EXPECT_EQ(listed_counts.dd, 86u);
  EXPECT_EQ(listed_counts.cd_convex, 86u);
  EXPECT_EQ(listed_counts.cd_concave, 86u);
  EXPECT_EQ(chains_listed, chains_with);
  ASSERT_EQ(from_list.size(), with.size());
  for (std::size_t k = 0; k < with.size(); ++k)
    EXPECT_EQ(from_list[k].pixels, with[k].pixels) << "segment " << k;
  EXPECT_EQ(counts.dd, 86u);
  EXPECT_EQ(counts.cd_convex, 86u);
  EXPECT_EQ(counts.cd_concave, 86u);
  EXPECT_EQ(chains_with, chains_without);
  ASSERT_EQ(with.size(), without.size());
  for (std::size_t k = 0; k < with.size(); ++k)
    EXPECT_EQ(with[k].pixels, without[k].pixels);
  // The DD row and the convex row each give one chain; concave edges are not traced.
  EXPECT_EQ(chains_with, 2u);
}

TEST(StagePairs, AntiparallelFacingSegmentsPairWithTheirOverlap)
{
  // Two vertical edges 40 px apart, object between them (normals face each other).
  std::vector<Segment> segs = {
      segment(0, {60, 30}, {60, 90}, {1, 0}),
      segment(1, {100, 50}, {100, 110}, {-1, 0}),
  };
  const std::vector<float> depth = {0.7f, 0.7f};
  PlanStats st;
  const auto pairs =
      findPairs(segs, {0, 1}, depth, kCam, GripperProfile{}, pairParams(), st);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(st.pairs_tried, 1u);
  EXPECT_EQ(st.pass_friction, 1u);
  // Segment 0 runs v 30..90 and segment 1 v 50..110: they overlap over v 50..90.
  EXPECT_NEAR(pairs[0].lo[0], 20.0f, 0.5f);
  EXPECT_NEAR(pairs[0].hi[0], 60.0f, 0.5f);
  EXPECT_NEAR(pairs[0].lo[1], 0.0f, 0.5f);
  EXPECT_NEAR(pairs[0].hi[1], 40.0f, 0.5f);
  EXPECT_NEAR(pairs[0].worst_angle_deg, 0.0f, 1e-3f);
}

TEST(StagePairs, EachTestRejectsWhatItShould)
{
  const GripperProfile gripper; // mu 0.5: cone half-angle 26.6 deg
  const std::vector<float> depth = {0.7f, 0.7f};
  auto count = [&](const std::vector<Segment>& segs, PlanStats& st) {
    st = PlanStats{};
    return findPairs(segs, {0, 1}, depth, kCam, gripper, pairParams(), st).size();
  };
  PlanStats st;
  // Normals pointing away from each other: the object is outside, not between.
  EXPECT_EQ(count({segment(0, {60, 30}, {60, 90}, {-1, 0}),
                   segment(1, {100, 30}, {100, 90}, {1, 0})},
                  st),
            0u);
  EXPECT_EQ(st.pass_overlap, 1u);
  EXPECT_EQ(st.pass_relative, 0u);
  // 70 deg apart: not parallel.
  EXPECT_EQ(count({segment(0, {60, 30}, {60, 90}, {1, 0}),
                   segment(1, {100, 40}, {100 + 56.4f, 40 + 20.5f}, {-0.342f, 0.94f})},
                  st),
            0u);
  EXPECT_EQ(st.pass_angle, 0u);
  // No overlap along the edges.
  EXPECT_EQ(count({segment(0, {60, 5}, {60, 40}, {1, 0}),
                   segment(1, {100, 60}, {100, 110}, {-1, 0})},
                  st),
            0u);
  EXPECT_EQ(st.pass_overlap, 0u);
  // Too far for a 7 cm gripper at 0.7 m (1.25 · 7 cm · 400 px / 0.7 m = 50 px).
  EXPECT_EQ(count({segment(0, {20, 30}, {20, 90}, {1, 0}),
                   segment(1, {140, 30}, {140, 90}, {-1, 0})},
                  st),
            0u);
  EXPECT_EQ(st.pass_relative, 1u);
  EXPECT_EQ(st.pass_image_distance, 0u);
  // 45 deg apart (within twice the cone half-angle, so parallel enough), but the line
  // between the contact regions is 30 deg off the tilted segment's normal: outside
  // its friction cone.
  const float c45 = 0.70710678f;
  std::vector<Segment> tilted = {
      segment(0, {60, 30}, {60, 90}, {1, 0}),
      segment(1, {100, 40}, {100 + 40 * c45, 40 + 40 * c45}, {-c45, c45})};
  const GripperProfile wide = GripperProfile::unconstrained();
  st = PlanStats{};
  EXPECT_TRUE(findPairs(tilted, {0, 1}, depth, kCam, wide, pairParams(), st).empty());
  EXPECT_EQ(st.pass_image_distance, 1u);
  EXPECT_EQ(st.pass_friction, 0u);
  // The authors' fixed test bounds the angle between the normals instead: 45 > 25 deg.
  PairParams fixed = pairParams();
  fixed.angle_test = PairParams::AngleTest::FixedTolerance;
  st = PlanStats{};
  EXPECT_TRUE(findPairs(tilted, {0, 1}, depth, kCam, wide, fixed, st).empty());
  fixed.angle_tolerance_deg = 50;
  st = PlanStats{};
  EXPECT_EQ(findPairs(tilted, {0, 1}, depth, kCam, wide, fixed, st).size(), 1u);
}

TEST(StageContacts, MixedPixelFixStepsOntoTheNearSurface)
{
  // Near surface (0.6 m) for u < 80, far (1.0 m) beyond; one mixed pixel at u = 80.
  const auto xyz = frameFrom([](int u, int) {
    return u < 80 ? 0.6f : u == 80 ? 0.85f : 1.0f;
  });
  // A DD pixel labelled on the mixed column, object side toward −u.
  const Eigen::Vector2i q = fixMixedPixel(xyz, 80, 60, Eigen::Vector2f(-1, 0), true,
                                          ContactParams{}, filters::EdgeParams{});
  EXPECT_EQ(q.y(), 60);
  EXPECT_LT(q.x(), 80);
  EXPECT_FLOAT_EQ(xyz.z[static_cast<std::size_t>(q.y()) * xyz.width + q.x()], 0.6f);
  // Behind a shadow (no depth outside), small steps inside are surface noise: the DD
  // pixel itself is the contact; a real discontinuity further in still counts.
  const auto shadowed = frameFrom([](int u, int) {
    return u < 78 ? 0.6f : u == 78 ? 0.603f : u < 81 ? 0.606f : NAN;
  });
  EXPECT_EQ(fixMixedPixel(shadowed, 80, 60, Eigen::Vector2f(-1, 0), true,
                          ContactParams{}, filters::EdgeParams{}),
            Eigen::Vector2i(80, 60));
  // Convex CD pixels stay where they are.
  EXPECT_EQ(fixMixedPixel(xyz, 80, 60, Eigen::Vector2f(-1, 0), false, ContactParams{},
                          filters::EdgeParams{}),
            Eigen::Vector2i(80, 60));
}

// The fixes a frame's triples share (MixedPixelFixes) give every region exactly what
// fixing it anew gives: along either normal, on a segment listed against its own
// direction (so a fix read for the wrong pixel would show), for every range; nothing
// is kept for a crease or a normal that is not the segment's.
TEST(StageContacts, SharedFixesGiveTheRegionsOfFreshFixes)
{
  // A disc 0.6 m away on a 1.0 m background, with a ring of mixed depths.
  const auto xyz = frameFrom([](int u, int v) {
    const float r = std::hypot(u - 80.0f, v - 60.0f);
    return r < 30.0f ? 0.6f : r < 31.5f ? 0.9f : 1.0f;
  });
  const Eigen::Vector2f d = Eigen::Vector2f(0.8f, 0.6f);
  const Eigen::Vector2f n(-d.y(), d.x());
  // A chord of the rim at an angle, its pixels from p1 back to p0.
  Segment s = segment(0, Eigen::Vector2f(80, 60) + 30.5f * n - 12.0f * d,
                      Eigen::Vector2f(80, 60) + 30.5f * n + 12.0f * d, -n);
  std::reverse(s.pixels.begin(), s.pixels.end());
  Segment crease = s;
  crease.id = 1;
  crease.edge_type = filters::EDGE_CD_CONVEX;
  const ContactParams cp;
  const filters::EdgeParams ep;
  MixedPixelFixes fixes;
  fixes.add(xyz, s, -n, cp, ep);
  fixes.add(xyz, s, n, cp, ep);
  fixes.add(xyz, crease, -n, cp, ep);
  fixes.add(xyz, s, Eigen::Vector2f(1, 0), cp, ep);
  EXPECT_NE(fixes.find(s, -n), nullptr);
  EXPECT_NE(fixes.find(s, n), nullptr);
  EXPECT_EQ(fixes.find(crease, -n), nullptr);
  EXPECT_EQ(fixes.find(s, Eigen::Vector2f(1, 0)), nullptr);
  int moved = 0, regions = 0;
  for (const Eigen::Vector2f& along : {Eigen::Vector2f(-n), n})
    for (float lo = 0; lo < 20; lo += 3.5f) {
      ContactRegion fresh, shared;
      const bool ok_fresh = contactRegion(xyz, s, along, lo, lo + 6, cp, ep, fresh);
      const bool ok_shared =
          contactRegion(xyz, s, along, lo, lo + 6, cp, ep, shared, &fixes);
      ASSERT_EQ(ok_fresh, ok_shared) << lo;
      if (!ok_fresh)
        continue;
      ++regions;
      ASSERT_EQ(fresh.pixels, shared.pixels) << lo;
      ASSERT_EQ(fresh.points.size(), shared.points.size());
      EXPECT_EQ(fresh.centre, shared.centre);
      EXPECT_EQ(fresh.length_m, shared.length_m);
      for (const Eigen::Vector2i& q : fresh.pixels)
        moved += std::hypot(q.x() - 80.0, q.y() - 60.0) < 30.0;
    }
  // Regions along the inward normal, whose fixes step off the mixed ring onto the disc.
  EXPECT_GE(regions, 5);
  EXPECT_GT(moved, 20);
}

TEST(StageContacts, ContactsOnAnArcAreItsOuterPointsNotItsChord)
{
  // Two rim arcs of a 7 cm cylinder seen from above, bulging outward: the jaws touch
  // the outermost points, so the width is the diameter, not the chord distance.
  const double r = 0.035;
  std::array<ContactRegion, 2> regions;
  for (int k = 0; k < 2; ++k) {
    const double side = k == 0 ? -1.0 : 1.0;
    for (int a = -10; a <= 10; ++a) {
      const double phi = a * 2.0 * M_PI / 180.0; // ±20 deg of arc
      regions[k].points.emplace_back(side * r * std::cos(phi), r * std::sin(phi), 0.7);
    }
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : regions[k].points)
      mean += p;
    regions[k].centre = mean / regions[k].points.size();
  }
  const double chord = (regions[1].centre - regions[0].centre).norm();
  GripperProfile g;
  g.finger_width_m = 0.03;
  const std::array<ContactRegion, 2> arcs = regions;
  const Eigen::Vector3d closing = Eigen::Vector3d::UnitX();
  const double width =
      placeContacts(regions, closing, kAway, {false, false}, kCam, g, 0);
  EXPECT_LT(chord, 2 * r - 0.001);
  EXPECT_NEAR(width, 2 * r, 0.0005);
  EXPECT_NEAR((regions[1].centre - regions[0].centre).dot(closing), width, 1e-12);
  // DD contacts reach one pixel further out on each side (0.7 m / 400 px).
  regions = arcs;
  const double dd_width =
      placeContacts(regions, closing, kAway, {true, true}, kCam, g, 0);
  EXPECT_NEAR(dd_width - width, 2 * 0.7 / 400.0, 1e-9);
}

TEST(StageContacts, ThePadTouchesWhatLiesOnItsFace)
{
  // Two straight edges 6 cm apart at 0.7 m, seen from above, and points beside one of
  // them 6 mm further out: they count when they lie on the pad's face (2 cm across,
  // from 6.5 cm behind the contacts to the deepest insertion past them along the
  // approach, on the line through both contacts), not when they lie beyond its tips or
  // beside it.
  GripperProfile g;
  g.finger_width_m = 0.02;
  g.finger_length_m = 0.08;
  g.finger_insertion_m = 0.015;
  std::array<ContactRegion, 2> edges;
  for (int k = 0; k < 2; ++k) {
    const double side = k == 0 ? -1.0 : 1.0;
    for (int a = -10; a <= 10; ++a)
      edges[k].points.emplace_back(side * 0.03, 0.001 * a, 0.7);
    edges[k].centre = Eigen::Vector3d(side * 0.03, 0, 0.7);
  }
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  auto widthWith = [&](const Eigen::Vector3d& extra, double deepest = 0.015,
                       double region1_y = 0) {
    std::array<ContactRegion, 2> r = edges;
    for (auto& q : r[1].points)
      q.y() += region1_y;
    r[1].centre.y() += region1_y;
    for (int k = 0; k < 5; ++k)
      r[0].points.push_back(extra);
    return placeContacts(r, x, kAway, {false, false}, kCam, g, deepest);
  };
  EXPECT_NEAR(widthWith(Eigen::Vector3d(-0.03, 0, 0.7)), 0.06, 1e-12);
  // 5 cm nearer the camera: on the pad, which reaches 6.5 cm back.
  EXPECT_NEAR(widthWith(Eigen::Vector3d(-0.036, 0, 0.65)), 0.066, 1e-12);
  // 5 cm deeper: beyond the finger tips at the profile's insertion, on the pad when
  // the fingers may go 7 cm deep.
  EXPECT_NEAR(widthWith(Eigen::Vector3d(-0.036, 0, 0.75)), 0.06, 1e-12);
  EXPECT_NEAR(widthWith(Eigen::Vector3d(-0.036, 0, 0.75), 0.07), 0.066, 1e-12);
  // 2 cm beside the centres: off the 2 cm wide pad.
  EXPECT_NEAR(widthWith(Eigen::Vector3d(-0.036, 0.02, 0.7)), 0.06, 1e-12);
  // A pad's face is a rectangle, not a disc: 9 mm across and 4 cm back is on it.
  EXPECT_NEAR(widthWith(Eigen::Vector3d(-0.036, 0.009, 0.66)), 0.066, 1e-12);
  // The pads lie on the line through the midpoint of both contacts: with the other
  // region 8 mm over, 13 mm beside this one's centre is on its pad, 7 mm the other way
  // is not.
  EXPECT_NEAR(widthWith(Eigen::Vector3d(-0.036, 0.013, 0.7), 0.015, 0.008), 0.066,
              1e-12);
  EXPECT_NEAR(widthWith(Eigen::Vector3d(-0.036, -0.007, 0.7), 0.015, 0.008), 0.06,
              1e-12);
  // A region with no point on the pad (5 cm over, beside its 2 cm face): the outermost
  // of all its points, here its last five 7 mm further out.
  std::array<ContactRegion, 2> off = edges;
  for (auto& q : off[0].points)
    q.y() += 0.05;
  for (std::size_t k = off[0].points.size() - 5; k < off[0].points.size(); ++k)
    off[0].points[k].x() = -0.037;
  EXPECT_NEAR(placeContacts(off, x, kAway, {false, false}, kCam, g, 0.015), 0.067,
              1e-12);
}

TEST(StageContacts, ChainPointsAreTheNextSegmentsOfTheSameChain)
{
  // Segments as extractSegments numbers them: a chain's pieces in order, each starting
  // on the last pixel of the one before, of one edge type.
  const FacingPair f;
  std::vector<Segment> segs = {
      segment(0, {40, 10}, {59, 29}, {1, 0}), segment(1, {60, 30}, {60, 60}, {1, 0}),
      segment(2, {60, 60}, {80, 80}, {1, 0}), segment(3, {80, 80}, {100, 80}, {0, 1}),
      segment(4, {100, 80}, {110, 70}, {0, 1})};
  segs[3].edge_type = filters::EDGE_CD_CONVEX;
  const ContactParams params;
  const filters::EdgeParams edges;
  std::vector<Eigen::Vector3d> pts;
  // From segment 1: segment 0 does not end where it starts; segment 2 follows, then
  // segment 3 is a crease.
  chainPoints(f.xyz, segs, 1, 2, params, edges, pts);
  ASSERT_EQ(pts.size(), segs[2].pixels.size());
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const int idx = segs[2].pixels[k];
    EXPECT_LT(
        (pts[k] - Eigen::Vector3d(f.xyz.x[idx], f.xyz.y[idx], f.xyz.z[idx])).norm(),
        1e-9);
  }
  // From segment 2, one hop: segment 1 back (segment 3 is a crease).
  chainPoints(f.xyz, segs, 2, 1, params, edges, pts);
  EXPECT_EQ(pts.size(), segs[1].pixels.size());
  // Segment 3 a depth edge too: two hops reach segments 3 and 4 from segment 2.
  segs[3].edge_type = filters::EDGE_DD;
  chainPoints(f.xyz, segs, 2, 2, params, edges, pts);
  EXPECT_EQ(pts.size(),
            segs[1].pixels.size() + segs[3].pixels.size() + segs[4].pixels.size());
  chainPoints(f.xyz, segs, 2, 0, params, edges, pts);
  EXPECT_TRUE(pts.empty());
  // A depth edge's pixels step onto the object (0.7 m, right of column 70) along their
  // own segment's object side, off the background (0.9 m) they were found on.
  const filters::OrganizedXYZ step =
      frameFrom([](int u, int) { return u > 70 ? 0.7f : 0.9f; });
  const std::vector<Segment> side = {segment(0, {70, 10}, {70, 40}, {1, 0}),
                                     segment(1, {70, 40}, {70, 70}, {1, 0})};
  chainPoints(step, side, 0, 1, params, edges, pts);
  ASSERT_EQ(pts.size(), side[1].pixels.size());
  for (const Eigen::Vector3d& q : pts)
    EXPECT_NEAR(q.z(), 0.7, 1e-6);
}

TEST(StageInterior, FlatFaceIsContinuousAnEdgeBetweenBreaksIt)
{
  const auto xyz = frameFrom([](int, int) { return 0.7f; });
  std::vector<std::uint32_t> labels(xyz.size(), 0u);
  InteriorQuad q{{50, 40}, {50, 80}, {110, 40}, {110, 80}, {}, {}};
  EXPECT_TRUE(interiorContinuous(xyz, labels, q, filters::EdgeParams{}));
  for (int v = 0; v < xyz.height; ++v)
    labels[static_cast<std::size_t>(v) * xyz.width + 80] = filters::EDGE_DD;
  EXPECT_FALSE(interiorContinuous(xyz, labels, q, filters::EdgeParams{}));
  // A depth step without labels breaks it too.
  const auto step = frameFrom([](int u, int) { return u < 80 ? 0.7f : 0.8f; });
  std::fill(labels.begin(), labels.end(), 0u);
  EXPECT_FALSE(interiorContinuous(step, labels, q, filters::EdgeParams{}));
}

// A face at 0.7 m from column 50 to right(v), missing depth beyond both sides (a stereo
// camera's shadow), its outline labelled DD; the contact regions lie on the DD pixels,
// region 0 on column 50 from row 40 to 80, region 1 on the right outline from row 80 up
// to 40 (the other way, as a segment traced from its other end gives it): the quad
// comes from interiorQuad(), which turns region 1 to face region 0.
InteriorQuad
bentQuad(const filters::OrganizedXYZ& xyz, std::vector<std::uint32_t>& labels,
         const std::function<int(int)>& right)
{
  std::fill(labels.begin(), labels.end(), 0u);
  std::array<ContactRegion, 2> r;
  for (int v = 40; v <= 80; ++v) {
    labels[static_cast<std::size_t>(v) * xyz.width + 50] = filters::EDGE_DD;
    labels[static_cast<std::size_t>(v) * xyz.width + right(v)] = filters::EDGE_DD;
    r[0].pixels.emplace_back(50, v);
    r[1].pixels.emplace_back(right(120 - v), 120 - v);
  }
  for (ContactRegion& c : r)
    c.px_segment = Eigen::Vector4d(c.pixels.front().x(), c.pixels.front().y(),
                                   c.pixels.back().x(), c.pixels.back().y());
  const InteriorQuad q = interiorQuad(r);
  EXPECT_EQ(q.b0, Eigen::Vector2d(right(40), 40));
  EXPECT_EQ(q.path_b.front(), q.b0);
  EXPECT_EQ(q.path_b.back(), q.b1);
  return q;
}

TEST(StageInterior, LinesEndOnARegionThatBendsWithinTwoPixelsOfItsChord)
{
  // The outline moves 4 px outward from row 60 to row 80: its chord passes up to 2 px
  // outside the face, and lines ending on the chord start across the face's own DD.
  const auto slant = [](int v) {
    return v <= 60 ? 110 : 110 + (v - 60) / 5;
  };
  const auto face = frameFrom([&](int u, int v) {
    return u >= 50 && u <= slant(std::clamp(v, 40, 80)) ? 0.7f : NAN;
  });
  std::vector<std::uint32_t> labels(face.size(), 0u);
  InteriorQuad q = bentQuad(face, labels, slant);
  EXPECT_TRUE(interiorContinuous(face, labels, q, filters::EdgeParams{}));
  q.path_a.clear();
  q.path_b.clear();
  EXPECT_FALSE(interiorContinuous(face, labels, q, filters::EdgeParams{}));
  // A step of 6 px (a wider object under the target, flush with it): the region leaves
  // its chord by up to 3 px, and the lines at 35, 50 and 65 % end on the chord; those
  // at 35 and 50 % start across the narrower part's DD.
  const auto step = [](int v) {
    return v <= 60 ? 110 : 116;
  };
  const auto stacked = frameFrom([&](int u, int v) {
    return u >= 50 && u <= step(std::clamp(v, 40, 80)) ? 0.7f : NAN;
  });
  q = bentQuad(stacked, labels, step);
  EXPECT_FALSE(interiorContinuous(stacked, labels, q, filters::EdgeParams{}));
}

// fromAbove on two vertical columns of points 8 cm apart (closing along x), 10 cm tall,
// over a support 0.5 m under the camera (normal −y in the camera frame, offset 0.5).
TEST(StageFromAbove, ContactsGoUnderTheTopAndNeverAboveTheCamera)
{
  GripperProfile g;
  g.finger_insertion_m = 0.012;
  SupportPlane support;
  support.found = true;
  support.normal = Eigen::Vector3d(0, -1, 0);
  auto regions = [](double bottom_y) {
    std::array<ContactRegion, 2> r;
    for (int k = 0; k < 2; ++k)
      for (int i = 0; i <= 100; ++i)
        r[k].points.emplace_back(k == 0 ? -0.04 : 0.04, bottom_y - 0.001 * i, 0.8);
    return r;
  };
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  ApproachPlane top;
  std::array<ContactRegion, 2> out;
  // Standing on the support (y = 0.5) up to 0.4: the contacts 12 mm under the top.
  support.offset = 0.5;
  ASSERT_TRUE(fromAbove(regions(0.5), x, support, g, kCam, top, out));
  EXPECT_EQ(top.normal, support.normal);
  for (const ContactRegion& r : out)
    EXPECT_NEAR(support.distance(r.centre), 0.1 - 0.012, 0.003);
  // A closing axis 20° off the support: not seen from the side.
  const Eigen::Vector3d tilted(std::cos(0.35), std::sin(0.35), 0);
  EXPECT_FALSE(fromAbove(regions(0.5), tilted, support, g, kCam, top, out));
  // The camera only 5 cm over the support: the contacts, 8.8 cm up, lie above it.
  support.offset = 0.05;
  EXPECT_FALSE(fromAbove(regions(0.05), x, support, g, kCam, top, out));
  support.found = false;
  EXPECT_FALSE(fromAbove(regions(0.5), x, support, g, kCam, top, out));
}

TEST(StagePlane, TiltedPlaneIsRecoveredAndALineIsNot)
{
  // z = 0.7 + 0.5·x (a plane tilted about the camera's y axis).
  const auto xyz = frameFrom([](int u, int) {
    const double xn = (u - kCam.cx) / kCam.fx;
    return static_cast<float>(0.7 / (1.0 - 0.5 * xn));
  });
  std::vector<int> px;
  for (int v = 40; v < 80; v += 2)
    for (int u = 40; u < 120; u += 2)
      px.push_back(v * xyz.width + u);
  ApproachPlane plane;
  ASSERT_TRUE(fitApproachPlane(xyz, px, PlaneParams{}, plane));
  const Eigen::Vector3d expected = Eigen::Vector3d(-0.5, 0, 1).normalized();
  EXPECT_GT(std::fabs(plane.normal.dot(expected)), 0.9999);
  EXPECT_LT(plane.rms_m, 1e-4);
  EXPECT_DOUBLE_EQ(plane.inlier_ratio, 1.0);
  std::vector<int> line;
  for (int u = 40; u < 120; ++u)
    line.push_back(60 * xyz.width + u);
  EXPECT_FALSE(fitApproachPlane(xyz, line, PlaneParams{}, plane));
}

TEST(StagePose, FrameFromContactsAndPlane)
{
  const FacingPair f;
  std::array<ContactRegion, 2> r;
  r[0].centre = Eigen::Vector3d(-0.03, 0, 0.7);
  r[1].centre = Eigen::Vector3d(0.03, 0, 0.7);
  r[0].length_m = 0.05;
  r[1].length_m = 0.04;
  for (int k = 0; k < 2; ++k)
    for (int t = 0; t <= 10; ++t)
      r[k].points.push_back(r[k].centre + Eigen::Vector3d(0, 0.004 * (t - 5), 0));
  ApproachPlane plane;
  plane.normal = Eigen::Vector3d(0, 0, -1); // facing the camera: approach is flipped
  Eigen::Vector3d closing;
  ASSERT_TRUE(closingAxis(r, plane, ContactParams{}, 11.0, closing));
  EXPECT_LT((closing - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  Grasp g;
  graspPose(f.xyz, f.segs, f.pair, r, 0.06, plane, closing, GripperProfile{}, g);
  EXPECT_LT((g.approach - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  EXPECT_LT((g.closing - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  EXPECT_LT((g.position - Eigen::Vector3d(0, 0, 0.7)).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(g.width_m, 0.06);
  EXPECT_DOUBLE_EQ(g.overlap_m, 0.04);
  EXPECT_EQ(g.contacts[1].segment_id, 1);
  EXPECT_NEAR(g.segment_length_m[0], 60 * 0.7 / 400.0, 1e-3);
  // The closing axis is normal to the edges, not along the centres' offset: edges along
  // y, contact 1 shifted along them, still close along x.
  std::array<ContactRegion, 2> shifted = r;
  for (auto& q : shifted[1].points)
    q.y() += 0.01;
  shifted[1].centre.y() += 0.01;
  ASSERT_TRUE(closingAxis(shifted, plane, ContactParams{}, 11.0, closing));
  EXPECT_LT((closing - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  // Straight edges 40 deg apart in 3D: more than twice an 11 deg friction cone.
  std::array<ContactRegion, 2> skew = r;
  for (int t = 0; t <= 10; ++t)
    skew[1].points[t] =
        skew[1].centre +
        0.004 * (t - 5) *
            Eigen::Vector3d(std::sin(40 * M_PI / 180), std::cos(40 * M_PI / 180), 0);
  EXPECT_FALSE(closingAxis(skew, plane, ContactParams{}, 11.0, closing));
  // Contacts one behind the other along the approach: no closing direction.
  std::array<ContactRegion, 2> stacked = r;
  stacked[1].centre = Eigen::Vector3d(-0.03, 0, 0.76);
  for (auto& q : stacked[1].points)
    q += Eigen::Vector3d(-0.06, 0, 0.06);
  EXPECT_FALSE(closingAxis(stacked, plane, ContactParams{}, 11.0, closing));
}

TEST(StagePose, ARegionPastABoxCornerKeepsTheEdgesDirection)
{
  // Two edges along y 6 cm apart; region 1 runs past the box's corner onto the next
  // edge (along −x, 5 to 15 mm) for its last 3 of 21 points. Its first to last point
  // leans 41 deg off y (the mean of both edges 22 deg); the line through the rest does
  // not, and the axis stays the face normal x.
  std::array<ContactRegion, 2> r;
  r[0].centre = Eigen::Vector3d(-0.03, 0, 0.7);
  r[1].centre = Eigen::Vector3d(0.03, 0, 0.7);
  for (int t = 0; t <= 20; ++t) {
    r[0].points.push_back(r[0].centre + Eigen::Vector3d(0, 0.001 * (t - 10), 0));
    r[1].points.push_back(
        t <= 17 ? r[1].centre + Eigen::Vector3d(0, 0.001 * (t - 10), 0)
                : r[1].centre + Eigen::Vector3d(-0.005 * (t - 17), 0.007, 0));
  }
  ApproachPlane plane;
  plane.normal = Eigen::Vector3d(0, 0, -1);
  ContactParams params;
  params.min_straight_length_m = 0; // the parallel test is closingAxis' other concern
  Eigen::Vector3d closing;
  ASSERT_TRUE(closingAxis(r, plane, params, 11.0, closing));
  EXPECT_LT((closing - Eigen::Vector3d::UnitX()).norm(), 1e-9);
  // From first to last point (band 0), as before: off the face normal.
  params.edge_line_band_m = 0;
  ASSERT_TRUE(closingAxis(r, plane, params, 11.0, closing));
  EXPECT_GT((closing - Eigen::Vector3d::UnitX()).norm(), 0.05);
}

TEST(StagePose, RoundSilhouettesCloseAcrossTheViewingRay)
{
  // A 4 cm sphere 0.7 m ahead, its silhouette arcs on either side (±40 deg: 9 mm off
  // their chords, round by isStraight's 3 mm), and a closing axis leaning 30 deg along
  // the ray, as the approach plane of a round surface gives it.
  const Eigen::Vector3d centre(0, 0, 0.7);
  const double r = 0.04;
  std::array<ContactRegion, 2> arcs;
  for (int k = 0; k < 2; ++k) {
    const double side = k == 0 ? -1.0 : 1.0;
    for (int a = -10; a <= 10; ++a) {
      const double phi = a * 4.0 * M_PI / 180.0;
      arcs[k].points.push_back(
          centre + r * Eigen::Vector3d(side * std::cos(phi), std::sin(phi), 0));
    }
    arcs[k].centre = centre + Eigen::Vector3d(side * r, 0, 0);
  }
  const Eigen::Vector3d leaning =
      Eigen::Vector3d(std::cos(M_PI / 6), 0, std::sin(M_PI / 6));
  Eigen::Vector3d across;
  ASSERT_TRUE(silhouetteClosing(arcs, leaning, across));
  EXPECT_LT((across - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  // The jaws then span the diameter at the silhouette; along the leaning axis the
  // silhouette points are 2r·cos 30° apart.
  GripperProfile g;
  g.finger_width_m = 0.02;
  std::array<ContactRegion, 2> placed = arcs;
  const Eigen::Vector3d leaning_approach(-std::sin(M_PI / 6), 0, std::cos(M_PI / 6));
  EXPECT_NEAR(placeContacts(placed, across, kAway, {false, false}, kCam, g, 0), 2 * r,
              0.0005);
  placed = arcs;
  EXPECT_LT(
      placeContacts(placed, leaning, leaning_approach, {false, false}, kCam, g, 0.07),
      2 * r - 0.008);
  // The pose keeps that axis and turns the approach off the plane normal to be normal
  // to it: an orthonormal frame.
  const FacingPair f;
  ApproachPlane plane;
  plane.normal = Eigen::Vector3d(-std::sin(M_PI / 6), 0, std::cos(M_PI / 6));
  Grasp pose;
  graspPose(f.xyz, f.segs, f.pair, arcs, 2 * r, plane, across, GripperProfile{}, pose);
  EXPECT_LT((pose.closing - across).norm(), 1e-12);
  EXPECT_NEAR(pose.approach.dot(pose.closing), 0.0, 1e-12);
  EXPECT_NEAR(pose.approach.norm(), 1.0, 1e-12);
  EXPECT_LT((pose.approach - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  EXPECT_NEAR(pose.third.norm(), 1.0, 1e-12);
  // Straight regions (a box's or an upright cylinder's silhouette) keep the plane's
  // axis, and so do regions too short to tell.
  std::array<ContactRegion, 2> lines = arcs;
  for (int k = 0; k < 2; ++k)
    for (auto& q : lines[k].points)
      q.x() = arcs[k].centre.x();
  EXPECT_FALSE(silhouetteClosing(lines, leaning, across));
  std::array<ContactRegion, 2> one_straight = arcs;
  one_straight[1] = lines[1];
  EXPECT_FALSE(silhouetteClosing(one_straight, leaning, across));
  std::array<ContactRegion, 2> short_arcs = arcs;
  short_arcs[0].points.resize(2);
  EXPECT_FALSE(silhouetteClosing(short_arcs, leaning, across));
  // What is left across the ray must still point from region 0 toward region 1: here
  // region 1 lies 10 cm behind region 0 and 1 cm to its right, the axis leans left.
  std::array<ContactRegion, 2> behind = arcs;
  behind[0].centre = Eigen::Vector3d(0, 0, 0.65);
  behind[1].centre = Eigen::Vector3d(0.01, 0, 0.75);
  EXPECT_FALSE(
      silhouetteClosing(behind, Eigen::Vector3d(-0.5, 0, std::sqrt(0.75)), across));
  // An axis mostly along the ray has too little left across it.
  const Eigen::Vector3d along_ray =
      Eigen::Vector3d(std::cos(1.2), 0, std::sin(1.2)); // 69 deg toward the ray
  EXPECT_FALSE(silhouetteClosing(arcs, along_ray, across));
}

TEST(StagePose, ArcsOfOneCircleCloseOnItsDiameter)
{
  // A 4 cm circle in the plane z = 0.7 (normal −z), its centre at (0.01, 0.02): two
  // arcs (60 deg: 5 mm off their chords, round by isStraight) that overlap beside the
  // centre along the axis x, at 10..70 deg and 110..170 deg.
  const double r = 0.04;
  const Eigen::Vector3d c(0.01, 0.02, 0.7);
  std::array<ContactRegion, 2> arcs;
  for (int k = 0; k < 2; ++k) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int a = 0; a <= 20; ++a) {
      const double deg = k == 0 ? 170.0 - 3.0 * a : 10.0 + 3.0 * a;
      const double phi = deg * M_PI / 180.0;
      arcs[k].points.push_back(c +
                               r * Eigen::Vector3d(std::cos(phi), std::sin(phi), 0));
      mean += arcs[k].points.back();
    }
    arcs[k].centre = mean / 21.0;
  }
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), kUp(0, 0, -1);
  std::array<ContactRegion, 2> placed = arcs;
  EXPECT_NEAR(rimContacts(placed, x, kUp, {false, false}, kCam), 2 * r, 1e-9);
  EXPECT_LT((placed[0].centre - (c - r * x)).norm(), 1e-9);
  EXPECT_LT((placed[1].centre - (c + r * x)).norm(), 1e-9);
  // Each contact's pixel follows it (kCam: 400 px focal length, centre 79.5, 59.5).
  EXPECT_NEAR(placed[1].centre_px.x(), 400 * (c.x() + r) / c.z() + 79.5, 1e-9);
  EXPECT_NEAR(placed[1].centre_px.y(), 400 * c.y() / c.z() + 59.5, 1e-9);
  // The outermost points under 2 cm pads on the line through both regions' centres span
  // less.
  GripperProfile g;
  g.finger_width_m = 0.02;
  placed = arcs;
  EXPECT_LT(placeContacts(placed, x, kAway, {false, false}, kCam, g, 0), 2 * r - 0.005);
  // DD contacts: one pixel's footprint further out on either side (0.7 m / 400 px).
  placed = arcs;
  EXPECT_NEAR(rimContacts(placed, x, kUp, {true, true}, kCam), 2 * r + 2 * 0.7 / 400.0,
              1e-9);
  // Not one circle: the second arc on a circle of 6 cm.
  std::array<ContactRegion, 2> two = arcs;
  for (auto& q : two[1].points)
    q = c + (q - c) * 1.5;
  placed = two;
  EXPECT_LT(rimContacts(placed, x, kUp, {false, false}, kCam), 0.0);
  EXPECT_EQ(placed[0].centre, two[0].centre);
  // Both arcs on one side of the centre along the axis.
  std::array<ContactRegion, 2> one_side = arcs;
  for (auto& q : one_side[0].points)
    q.x() = 2 * c.x() - q.x();
  one_side[0].centre.x() = 2 * c.x() - one_side[0].centre.x();
  EXPECT_LT(rimContacts(one_side, x, kUp, {false, false}, kCam), 0.0);
  // Straight regions are no arcs.
  std::array<ContactRegion, 2> lines;
  for (int k = 0; k < 2; ++k)
    for (int t = 0; t <= 20; ++t)
      lines[k].points.emplace_back(k == 0 ? -0.03 : 0.03, 0.002 * t, 0.7);
  EXPECT_LT(rimContacts(lines, x, kUp, {false, false}, kCam), 0.0);
}

TEST(StagePose, AnUprightCanClosesOnItsDiameter)
{
  // A 6 cm can standing on a table at 0.8 m that faces the camera (support normal −z),
  // its rim at 0.7 m. Each region is a run down the can's side, where the view grazes
  // it, at 160 and 20 deg: 56.4 mm apart along x, not the 60 mm a jaw closes on. Beside
  // each, along its chain, the rim's arc (100..220 deg, −40..80 deg).
  const double r = 0.03;
  const Eigen::Vector2d c(0.01, -0.02);
  SupportPlane support;
  support.found = true;
  support.normal = Eigen::Vector3d(0, 0, -1);
  support.offset = 0.8;
  auto at = [&](double deg, double z) {
    const double phi = deg * M_PI / 180.0;
    return Eigen::Vector3d(c.x() + r * std::cos(phi), c.y() + r * std::sin(phi), z);
  };
  std::array<ContactRegion, 2> can;
  for (int k = 0; k < 2; ++k) {
    const double deg = k == 0 ? 160.0 : 20.0;
    for (int a = 0; a <= 10; ++a)
      can[k].points.push_back(at(deg, 0.71 + 0.005 * a));
    can[k].centre = at(deg, 0.735);
    for (int a = 0; a <= 24; ++a)
      can[k].beside.push_back(at((k == 0 ? 100.0 : -40.0) + 5.0 * a, 0.7));
  }
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  std::array<ContactRegion, 2> placed = can;
  EXPECT_NEAR(uprightContacts(placed, x, support, {false, false}, kCam), 2 * r, 1e-9);
  // On the diameter through the can's axis, each at its own height.
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d want(c.x() + (k == 0 ? -r : r), c.y(), 0.735);
    EXPECT_LT((placed[k].centre - want).norm(), 1e-9) << k;
    EXPECT_NEAR(placed[k].centre_px.x(), 400 * want.x() / want.z() + 79.5, 1e-9);
  }
  // DD contacts one pixel's footprint further out on either side.
  placed = can;
  EXPECT_NEAR(uprightContacts(placed, x, support, {true, true}, kCam),
              2 * r + 2 * 0.735 / 400.0, 1e-9);
  // A few points of another outline along a chain are left out of the fit.
  std::array<ContactRegion, 2> stray = can;
  for (int a = 0; a < 4; ++a)
    stray[1].beside.emplace_back(c.x() + 0.05, c.y() + 0.01 * a, 0.7);
  EXPECT_NEAR(uprightContacts(stray, x, support, {false, false}, kCam), 2 * r, 1e-9);
  // No support, or an axis 20 deg out of the table's plane: no circle.
  placed = can;
  SupportPlane none = support;
  none.found = false;
  EXPECT_LT(uprightContacts(placed, x, none, {false, false}, kCam), 0.0);
  const Eigen::Vector3d tilted(std::cos(0.35), 0, std::sin(0.35));
  EXPECT_LT(uprightContacts(placed, tilted, support, {false, false}, kCam), 0.0);
  EXPECT_EQ(placed[0].centre, can[0].centre);
  // A 6 cm box's vertical edges alone: two dots seen along the normal.
  std::array<ContactRegion, 2> box = can;
  for (int k = 0; k < 2; ++k) {
    box[k].beside.clear();
    for (auto& q : box[k].points)
      q.head<2>() = c + Eigen::Vector2d(k == 0 ? -r : r, 0);
  }
  EXPECT_LT(uprightContacts(box, x, support, {false, false}, kCam), 0.0);
  // Its top edges: 1 cm of each a region, 4 cm of it beside the region. Their points
  // cover 130 deg of the circle through them, the regions' own lie 1.2 mm RMS off it,
  // all 1.8 mm.
  for (int k = 0; k < 2; ++k) {
    const double ex = c.x() + (k == 0 ? -r : r);
    box[k].points.clear();
    for (int a = -5; a <= 5; ++a)
      box[k].points.emplace_back(ex, c.y() + 0.001 * a, 0.7);
    box[k].centre = Eigen::Vector3d(ex, c.y(), 0.7);
    for (int a = 0; a <= 13; ++a)
      box[k].beside.emplace_back(ex, c.y() - 0.02 + 0.003 * a, 0.7);
  }
  EXPECT_LT(uprightContacts(box, x, support, {false, false}, kCam), 0.0);
  // Both regions on one side of the can's axis.
  std::array<ContactRegion, 2> one_side = can;
  one_side[0] = can[1];
  one_side[0].centre = can[1].centre;
  EXPECT_LT(uprightContacts(one_side, x, support, {false, false}, kCam), 0.0);
}

TEST(StageCollision, FingersIntoTheSurfaceCollideAboveItDoNot)
{
  const auto table = frameFrom([](int, int) { return 0.8f; });
  Grasp g;
  g.position = Eigen::Vector3d(0, 0, 0.79); // 1 cm above the table
  g.approach = Eigen::Vector3d::UnitZ();
  g.closing = Eigen::Vector3d::UnitX();
  g.third = g.closing.cross(g.approach);
  g.width_m = 0.04;
  const GripperProfile gr;
  const CollisionParams p;
  // Tips 1.5 cm past the contacts: 5 mm into the table.
  EXPECT_TRUE(collides(table, kCam, g, gr, p, 0.05, 0.0, 0.015));
  EXPECT_FALSE(collides(table, kCam, g, gr, p, 0.05, 0.0, 0.005));
  Grasp h = g;
  EXPECT_FALSE(clearHand(table, kCam, gr, p, h));
  // Higher up, the hand clears; the insertion search stops short of the table and the
  // pre-grasp opening goes to the full opening (nothing beside the object).
  g.position.z() = 0.70;
  ASSERT_TRUE(clearHand(table, kCam, gr, p, g));
  EXPECT_NEAR(g.insertion_m, gr.finger_length_m - p.insertion_palm_standoff_m, 1e-9);
  EXPECT_DOUBLE_EQ(g.pregrasp_opening_m, gr.max_opening_m);
  // 5 cm above the table, the tips (shrunk by the 3 mm margin) may reach 5 cm deep.
  g.position.z() = 0.75;
  ASSERT_TRUE(clearHand(table, kCam, gr, p, g));
  EXPECT_NEAR(g.insertion_m, 0.05, 1e-9);
}

TEST(StageRanking, BestFirstDuplicatesSuppressedCapped)
{
  std::vector<Grasp> gs(4);
  for (int k = 0; k < 4; ++k) {
    gs[k].closing = Eigen::Vector3d::UnitX();
    gs[k].position = Eigen::Vector3d(0.05 * k, 0, 0.7);
    gs[k].score = 0.5 + 0.1 * k;
    gs[k].contacts[0].segment_id = k;
  }
  gs[1].position = gs[3].position + Eigen::Vector3d(0.002, 0, 0); // duplicate of 3
  std::vector<Grasp> out;
  std::size_t suppressed = 0;
  std::vector<Grasp> in = gs;
  rankGrasps(in, RankingParams{}, out, suppressed);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(suppressed, 1u);
  EXPECT_EQ(out[0].contacts[0].segment_id, 3);
  EXPECT_EQ(out[1].contacts[0].segment_id, 2);
  EXPECT_EQ(out[2].contacts[0].segment_id, 0);
  RankingParams capped;
  capped.max_grasps = 2;
  in = gs;
  rankGrasps(in, capped, out, suppressed);
  EXPECT_EQ(out.size(), 2u);
}

TEST(StageRanking, ScoreIsTheWeightedMeanOfItsTerms)
{
  Grasp g;
  g.position = Eigen::Vector3d(0, 0, 0.7);
  g.approach = Eigen::Vector3d::UnitZ();
  g.width_m = 0.045;
  g.pregrasp_opening_m = 0.07;
  g.plane_rms_m = 0.009;
  g.segment_length_m = {0.05, 0.01};
  g.overlap_m = 0.01;
  g.friction_angle_deg = 0;
  const GripperProfile gr; // 2–7 cm, finger 2 cm, clearance 5 mm
  RankingParams rp;
  scoreGrasp(gr, 26.565, PlaneParams{}, rp, g);
  EXPECT_NEAR(g.terms.plane_fit, 0.5, 1e-9);
  EXPECT_NEAR(g.terms.segment_length, 0.5, 1e-9);
  EXPECT_NEAR(g.terms.overlap, 0.5, 1e-9);
  EXPECT_NEAR(g.terms.friction_margin, 1.0, 1e-9);
  EXPECT_NEAR(g.terms.approach_angle, 1.0, 1e-9);
  EXPECT_NEAR(g.terms.jaw_margin, 0.025 / 0.03, 1e-9);
  const ScoreTerms& t = g.terms;
  EXPECT_NEAR(g.score,
              (t.plane_fit + t.segment_length + t.overlap + t.friction_margin +
               t.width_margin + t.approach_angle + t.jaw_margin) /
                  7.0,
              1e-12);
  rp.weights = RankingParams::Weights{1, 0, 0, 0, 0, 0, 0};
  scoreGrasp(gr, 26.565, PlaneParams{}, rp, g);
  EXPECT_NEAR(g.score, 0.5, 1e-12);
}

namespace {

// Depth along pixel (u, v)'s ray to the plane n·p + d = 0.
float
planeDepth(const Eigen::Vector3d& n, double d, int u, int v)
{
  const Eigen::Vector3d r((u - kCam.cx) / kCam.fx, (v - kCam.cy) / kCam.fy, 1.0);
  return static_cast<float>(-d / n.dot(r));
}

// A camera 1.5 m above a floor, tilted down; optionally a table 40 cm above the floor
// (36 % of the image) with a box 10 cm tall on it, else the box on the floor.
filters::OrganizedXYZ
roomFrame(bool table)
{
  const Eigen::Vector3d n(0.0, -0.6, -0.8);
  return frameFrom([&](int u, int v) {
    const bool on_table = table && u >= 30 && u < 130 && v >= 30 && v < 100;
    const bool box = u >= 60 && u < 90 && v >= 45 && v < 65;
    const double top = table ? 1.1 : 1.5;
    if (box)
      return planeDepth(n, top - 0.1, u, v);
    return planeDepth(n, on_table ? 1.1 : 1.5, u, v);
  });
}

} // namespace

TEST(StageSupport, TheTableIsTheSupportNotTheLargerFloorUnderIt)
{
  const SceneParams params;
  const SupportPlane floor_only = findSupportPlane(roomFrame(false), params);
  ASSERT_TRUE(floor_only.found);
  EXPECT_NEAR(floor_only.offset, 1.5, 0.01);
  const SupportPlane table = findSupportPlane(roomFrame(true), params);
  ASSERT_TRUE(table.found);
  EXPECT_NEAR(table.offset, 1.1, 0.01);
  EXPECT_GT(table.normal.dot(Eigen::Vector3d(0.0, -0.6, -0.8)), 0.999);
  EXPECT_NEAR(table.inlier_ratio, 0.30, 0.08); // the table without the box
}

TEST(StageSupport, ContactsOnOrBeneathTheSupportAreOnItAboveAreNot)
{
  SupportPlane s;
  s.found = true;
  s.normal = Eigen::Vector3d(0.0, -0.6, -0.8);
  s.offset = 1.1;
  const SceneParams params;
  // Points at signed distance h from the plane (positive towards the camera).
  auto at = [&](double h, double x) -> Eigen::Vector3d {
    return Eigen::Vector3d(x, 0.0, 0.0) + (-s.offset + h) * s.normal;
  };
  Grasp g;
  g.contacts[0].point = at(0.0, -0.03);
  g.contacts[1].point = at(0.002, 0.03);
  EXPECT_TRUE(onSupport(g, s, params)); // a crease on the table
  g.contacts[1].point = at(-0.30, 0.03);
  g.contacts[0].point = at(-0.35, -0.03);
  EXPECT_TRUE(onSupport(g, s, params)); // the floor beyond the table's edge
  g.contacts[1].point = at(0.05, 0.03);
  EXPECT_FALSE(onSupport(g, s, params)); // one contact on an object
  s.found = false;
  g.contacts[1].point = at(0.0, 0.03);
  EXPECT_FALSE(onSupport(g, s, params));
}

namespace {

// A flat 20 × 15 × 5 cm box on the table with a 16 cm wide, 4 cm high box on it,
// centred at world y = upper_y and upper_depth deep; the sample scenes' oblique camera.
// at() and along() take world points and directions into the camera frame.
struct StackedBoxes {
  synth::Scene scene;
  synth::Rendering r;
  Eigen::Matrix3d to_world;

  StackedBoxes(double upper_y, double upper_depth)
  {
    synth::Primitive lower, upper;
    lower.center = Eigen::Vector3d(0, 0, 0.025);
    lower.size = Eigen::Vector3d(0.20, 0.15, 0.05);
    upper.center = Eigen::Vector3d(0, upper_y, 0.07);
    upper.size = Eigen::Vector3d(0.16, upper_depth, 0.04);
    scene.objects = {lower, upper};
    std::string error;
    EXPECT_TRUE(synth::render(scene, r, error)) << error;
    to_world = synth::cameraRotation(scene);
  }
  Eigen::Vector3d
  at(double x, double y, double z) const
  {
    return to_world.transpose() * (Eigen::Vector3d(x, y, z) - scene.camera_position);
  }
  Eigen::Vector3d
  along(double x, double y, double z) const
  {
    return to_world.transpose() * Eigen::Vector3d(x, y, z);
  }
};

} // namespace

TEST(StageBeneath, AJawUnderTheUpperOfTwoStackedBoxesIsBeneathOneInTheOpenIsNot)
{
  // The upper box 1.5 cm back from the lower's front.
  const StackedBoxes boxes(0.0075, 0.135);
  const synth::Scene& scene = boxes.scene;
  const synth::Rendering& r = boxes.r;
  auto at = [&](double x, double y, double z) {
    return boxes.at(x, y, z);
  };
  auto along = [&](double x, double y, double z) {
    return boxes.along(x, y, z);
  };
  const SceneParams sp;
  SupportPlane support = findSupportPlane(r.xyz, sp);
  ASSERT_TRUE(support.found);
  const GripperProfile gr; // 0–7 cm jaws, 1 cm thick
  CollisionParams p;
  // The upper box pinched top to bottom at its front face (world y = −6 cm), approached
  // level from the front: the lower jaw lies under the upper box, where the lower one
  // is.
  Grasp g;
  g.position = at(0, -0.06, 0.07);
  g.approach = along(0, 1, 0);
  g.closing = along(0, 0, 1);
  g.third = g.closing.cross(g.approach);
  g.width_m = 0.04;
  g.insertion_m = gr.finger_insertion_m;
  EXPECT_TRUE(beneathObject(r.xyz, scene.camera, support, sp, gr, p, g));
  // The closing axis the other way round: the same two jaws.
  Grasp flipped = g;
  flipped.closing = -g.closing;
  flipped.third = flipped.closing.cross(flipped.approach);
  EXPECT_TRUE(beneathObject(r.xyz, scene.camera, support, sp, gr, p, flipped));
  // Tilted 30° toward the boxes: the lower jaw still looks up at the upper box.
  Grasp tilted = g;
  tilted.closing = along(0, std::sin(M_PI / 6), std::cos(M_PI / 6));
  tilted.third = tilted.closing.cross(tilted.approach);
  EXPECT_TRUE(beneathObject(r.xyz, scene.camera, support, sp, gr, p, tilted));
  // The same hand 30 cm to the side, over the bare table: nothing stands above the
  // lower jaw.
  Grasp aside = g;
  aside.position = at(0.30, -0.06, 0.07);
  EXPECT_FALSE(beneathObject(r.xyz, scene.camera, support, sp, gr, p, aside));
  // Level jaws from above: the pads face sideways, and the tilt limit leaves them to
  // the collision test.
  Grasp level = g;
  level.position = at(0, 0.0075, 0.085);
  level.approach = along(0, 0, -1);
  level.closing = along(1, 0, 0);
  level.third = level.closing.cross(level.approach);
  level.width_m = 0.16;
  EXPECT_FALSE(beneathObject(r.xyz, scene.camera, support, sp, gr, p, level));
  // Here the lower jaw also meets the lower box's front face: clearHand refuses it as a
  // collision, before asking what rests above.
  {
    BeneathCheck check{support, sp};
    Grasp h = g;
    EXPECT_FALSE(clearHand(r.xyz, scene.camera, gr, p, h, &check));
    EXPECT_FALSE(check.found);
  }
  // Switched off, and without a support plane, nothing is beneath.
  p.beneath_check = false;
  EXPECT_FALSE(beneathObject(r.xyz, scene.camera, support, sp, gr, p, g));
  p.beneath_check = true;
  support.found = false;
  EXPECT_FALSE(beneathObject(r.xyz, scene.camera, support, sp, gr, p, g));
}

TEST(StageBeneath, ClearHandRefusesAJawHiddenUnderAnOverhangAndSaysWhy)
{
  // The upper box overhangs the lower one by 3 cm at the back, away from the camera;
  // pinched top to bottom there, approached from behind, the lower jaw meets no
  // observed point, but what it presses up against hides the space it is in.
  const StackedBoxes boxes(0.03, 0.15);
  const synth::Scene& scene = boxes.scene;
  const synth::Rendering& r = boxes.r;
  const SceneParams sp;
  const SupportPlane support = findSupportPlane(r.xyz, sp);
  ASSERT_TRUE(support.found);
  GripperProfile gr; // 0–7 cm jaws
  const CollisionParams p;
  Grasp g;
  g.position = boxes.at(0, 0.105, 0.07);
  g.approach = boxes.along(0, -1, 0);
  g.closing = boxes.along(0, 0, 1);
  g.third = g.closing.cross(g.approach);
  g.width_m = 0.04;
  ASSERT_TRUE(clearHand(r.xyz, scene.camera, gr, p, g)); // no observed point in the way
  BeneathCheck check{support, sp};
  Grasp h = g;
  EXPECT_FALSE(clearHand(r.xyz, scene.camera, gr, p, h, &check));
  EXPECT_TRUE(check.found);
  // Switched off, the hand clears as without the check.
  CollisionParams off = p;
  off.beneath_check = false;
  BeneathCheck unchecked{support, sp};
  Grasp k = g;
  EXPECT_TRUE(clearHand(r.xyz, scene.camera, gr, off, k, &unchecked));
  EXPECT_FALSE(unchecked.found);
}
