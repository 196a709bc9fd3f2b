// The edge-labelling stages one at a time (detail/edge_stages.h), on small hand-built
// frames whose answer is known: steps, gaps, roofs, valleys, specks, the border band.
#include "edge_stage_util.h"

#include <edgegrasp/filters/detail/edge_stages.h>
#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/filters/edge_params.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

using namespace edgegrasp::filters;
using namespace edgegrasp::filters::detail;
using edgegrasp::test::runDepthStages;

namespace {

constexpr float kFocal = 300.0f; // px
const float kNan = std::numeric_limits<float>::quiet_NaN();

// A w x h pinhole frame (principal point at the image centre) whose ray through pixel
// (u, v) meets depth depth(u, v); NaN depth is missing.
template <typename DepthFn>
OrganizedXYZ
makeFrame(int w, int h, DepthFn depth)
{
  OrganizedXYZ f;
  f.resize(w, h);
  const float cx = 0.5f * (w - 1), cy = 0.5f * (h - 1);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const float z = depth(u, v);
      if (!std::isfinite(z))
        continue;
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      f.x[i] = (u - cx) * z / kFocal;
      f.y[i] = (v - cy) * z / kFocal;
      f.z[i] = z;
    }
  return f;
}

// Depth along the ray through column u of the surface Z = z0 + slope·|X - 0| about the
// image's centre column: a roof (slope > 0, crease nearest the camera) or a valley
// (slope < 0). Both halves are exact planes.
float
foldDepth(int u, int w, float z0, float slope)
{
  const float dx = (u - 0.5f * (w - 1)) / kFocal;
  return z0 / (1.0f - slope * std::fabs(dx));
}

std::uint32_t
at(const std::vector<std::uint32_t>& labels, int w, int u, int v)
{
  return labels[static_cast<std::size_t>(v) * w + u];
}

std::size_t
countWith(const std::vector<std::uint32_t>& labels, std::uint32_t type)
{
  std::size_t n = 0;
  for (const std::uint32_t l : labels)
    n += (l & type) != 0;
  return n;
}

bool
allEqual(const std::vector<std::uint8_t>& buf, std::uint8_t value)
{
  for (const std::uint8_t b : buf)
    if (b != value)
      return false;
  return true;
}

bool
allEqual(const std::vector<float>& buf, float value)
{
  for (const float b : buf)
    if (b != value)
      return false;
  return true;
}

} // namespace

// --- Stages 1-2: input checks and the valid mask -------------------------------------

TEST(EdgeStages, CheckInputRejectsMismatchedTinyFramesAndBadParameters)
{
  std::string error;
  EdgeParams p;
  OrganizedXYZ f = makeFrame(8, 6, [](int, int) { return 1.0f; });
  EXPECT_TRUE(checkInput(f, p, error)) << error;
  EXPECT_TRUE(error.empty());
  f.z.pop_back();
  EXPECT_FALSE(checkInput(f, p, error));
  EXPECT_NE(error.find("do not match"), std::string::npos) << error;
  EXPECT_FALSE(checkInput(makeFrame(2, 6, [](int, int) { return 1.0f; }), p, error));
  EXPECT_NE(error.find("too small"), std::string::npos) << error;
  p.crease_step_px = 0;
  EXPECT_FALSE(checkInput(makeFrame(8, 6, [](int, int) { return 1.0f; }), p, error));
  EXPECT_NE(error.find("crease_step_px"), std::string::npos) << error;
}

TEST(EdgeStages, ValidMaskKeepsRoiAndDepthWindowAndFlagsInfinity)
{
  // Depth 1 m except one NaN pixel and one pixel beyond max_depth_m.
  OrganizedXYZ f = makeFrame(10, 8, [](int u, int v) {
    return u == 2 && v == 3 ? kNan : (u == 7 && v == 4 ? 9.0f : 1.0f);
  });
  EdgeParams p;
  p.roi_u0 = 1;
  p.roi_v0 = 2;
  p.roi_width = 8;  // u 1..8
  p.roi_height = 4; // v 2..5
  std::vector<std::uint8_t> valid;
  bool any_inf = true;
  EXPECT_EQ(markValid(f, p, valid, any_inf), 8u * 4u - 2u);
  EXPECT_FALSE(any_inf);
  ASSERT_EQ(valid.size(), f.size());
  EXPECT_EQ(valid[3 * 10 + 1], 1);
  EXPECT_EQ(valid[3 * 10 + 0], 0); // left of the ROI
  EXPECT_EQ(valid[3 * 10 + 9], 0); // right of the ROI
  EXPECT_EQ(valid[1 * 10 + 4], 0); // above the ROI
  EXPECT_EQ(valid[6 * 10 + 4], 0); // below the ROI
  EXPECT_EQ(valid[3 * 10 + 2], 0); // NaN
  EXPECT_EQ(valid[4 * 10 + 7], 0); // too far
  f.x[5] = std::numeric_limits<float>::infinity();
  markValid(f, p, valid, any_inf);
  EXPECT_TRUE(any_inf);
}

// --- Stages 3 and 5: depth jumps and the object side ---------------------------------

TEST(EdgeStages, StepInUIsDepthEdgeOnTheNearSideWithObjectSideIntoIt)
{
  const int w = 40, h = 30;
  // Near surface (1.0 m) left of column 20, far surface (1.3 m) from it on.
  const OrganizedXYZ f =
      makeFrame(w, h, [](int u, int) { return u < 20 ? 1.0f : 1.3f; });
  const EdgeParams p;
  Workspace ws;
  std::vector<std::uint32_t> labels;
  bool any_inf = false;
  markValid(f, p, ws.valid, any_inf);
  labels.assign(f.size(), 0u);
  labelDepthJumps(f, p, ws.valid, labels);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::uint32_t want =
          u == 19 ? EDGE_DD : (u == 20 ? EDGE_DD_OCCLUDED : EDGE_NONE);
      ASSERT_EQ(at(labels, w, u, v), want) << "u " << u << " v " << v;
    }

  labelMissingDepth(f, p, ws.valid, labels, ws.shadow_dirs); // no gap: no change
  assignObjectSide(f, p, ws.valid, labels, ws.shadow_dirs, ws.dd_px);
  EXPECT_EQ(ws.dd_px.size(), static_cast<std::size_t>(h));
  for (int v = 1; v < h - 1; ++v) {
    float du = 0, dv = 0;
    ASSERT_TRUE(objectSide(at(labels, w, 19, v), du, dv)) << "v " << v;
    EXPECT_LT(du, -0.99f) << "v " << v; // the near surface lies to the left
    EXPECT_NEAR(dv, 0.0f, 0.03f) << "v " << v;
    EXPECT_TRUE(at(labels, w, 20, v) & EDGE_DD_OCCLUDED); // far side keeps its flag
    EXPECT_FALSE(at(labels, w, 20, v) & EDGE_SIDE_VALID);
  }
  EXPECT_TRUE(allEqual(ws.shadow_dirs, 0));
}

TEST(EdgeStages, StepInVPointsTheObjectSideDownIntoTheNearSurface)
{
  const int w = 30, h = 30;
  // Far surface above row 12, near surface from row 12 down.
  const OrganizedXYZ f =
      makeFrame(w, h, [](int, int v) { return v < 12 ? 2.0f : 1.5f; });
  Workspace ws;
  std::vector<std::uint32_t> labels;
  runDepthStages(f, EdgeParams{}, ws, labels);
  EXPECT_EQ(countWith(labels, EDGE_DD), static_cast<std::size_t>(w));
  for (int u = 1; u < w - 1; ++u) {
    ASSERT_TRUE(at(labels, w, u, 12) & EDGE_DD) << "u " << u;
    float du = 0, dv = 0;
    ASSERT_TRUE(objectSide(at(labels, w, u, 12), du, dv));
    EXPECT_GT(dv, 0.99f) << "u " << u;
  }
}

TEST(EdgeStages, SlopeBelowTheJumpThresholdIsNoDepthEdge)
{
  // 1 cm per pixel at 1-1.3 m stays under max(2 % of z, 1 cm) everywhere.
  const OrganizedXYZ f =
      makeFrame(30, 20, [](int u, int) { return 1.0f + 0.0099f * u; });
  Workspace ws;
  std::vector<std::uint32_t> labels;
  runDepthStages(f, EdgeParams{}, ws, labels);
  EXPECT_EQ(countWith(labels, 0xFFFFFFFFu), 0u);
}

// --- Stage 4: missing depth
// -----------------------------------------------------------

TEST(EdgeStages, GapWithAFartherSurfaceAcrossIsAShadowedDepthEdge)
{
  const int w = 40, h = 20;
  // Near surface, a 5 px gap (columns 15..19), then a farther surface.
  const OrganizedXYZ f = makeFrame(
      w, h, [](int u, int) { return u < 15 ? 1.0f : (u < 20 ? kNan : 1.5f); });
  const EdgeParams p;
  Workspace ws;
  std::vector<std::uint32_t> labels;
  bool any_inf = false;
  markValid(f, p, ws.valid, any_inf);
  labels.assign(f.size(), 0u);
  labelDepthJumps(f, p, ws.valid, labels);
  EXPECT_EQ(countWith(labels, 0xFFFFFFFFu), 0u); // no valid neighbours jump
  labelMissingDepth(f, p, ws.valid, labels, ws.shadow_dirs);
  for (int v = 0; v < h; ++v) {
    const std::size_t i = static_cast<std::size_t>(v) * w + 14;
    EXPECT_EQ(labels[i], EDGE_DD | EDGE_SHADOW) << "v " << v;
    EXPECT_EQ(ws.shadow_dirs[i], 1u << 0) << "v " << v; // the gap is to the right
    // Across the gap from the far side lies a nearer surface: not a shadow.
    EXPECT_EQ(at(labels, w, 20, v), static_cast<std::uint32_t>(EDGE_NAN_BOUNDARY));
  }
  EXPECT_EQ(countWith(labels, 0xFFFFFFFFu), 2u * h);

  assignObjectSide(f, p, ws.valid, labels, ws.shadow_dirs, ws.dd_px);
  for (int v = 0; v < h; ++v) {
    float du = 0, dv = 0;
    ASSERT_TRUE(objectSide(at(labels, w, 14, v), du, dv)) << "v " << v;
    EXPECT_LT(du, -0.99f); // away from the shadow
  }
  // The buffer is left zero for the next frame.
  EXPECT_TRUE(allEqual(ws.shadow_dirs, 0));
}

TEST(EdgeStages, GapOpenToTheFrameEdgeIsADepthEdgeTowardIt)
{
  const int w = 40, h = 20;
  // Near surface, then missing depth up to the image border: nothing is seen beyond
  // column 14 in rows 1.., whose pixels are the surface's silhouette. One far return
  // in the top-right corner (so the gap is no band without depth at the frame's side)
  // makes row 0's a shadowed DD.
  const OrganizedXYZ f = makeFrame(w, h, [](int u, int v) {
    return u < 15 ? 1.0f : (u == w - 1 && v == 0 ? 3.0f : kNan);
  });
  Workspace ws;
  std::vector<std::uint32_t> labels;
  runDepthStages(f, EdgeParams{}, ws, labels);
  // Column 14, and the far return itself, seen against nothing below it.
  EXPECT_EQ(countWith(labels, EDGE_DD), static_cast<std::size_t>(h) + 1);
  EXPECT_EQ(at(labels, w, w - 1, 0) & EDGE_TYPE_MASK, EDGE_DD | EDGE_OPEN);
  EXPECT_EQ(at(labels, w, 14, 0) & EDGE_TYPE_MASK, EDGE_DD | EDGE_SHADOW);
  for (int v = 1; v < h; ++v) {
    EXPECT_EQ(at(labels, w, 14, v) & EDGE_TYPE_MASK, EDGE_DD | EDGE_OPEN) << "v " << v;
    float du = 0, dv = 0;
    ASSERT_TRUE(objectSide(at(labels, w, 14, v), du, dv)) << "v " << v;
    EXPECT_LT(du, -0.99f); // away from the gap
  }
  EXPECT_TRUE(allEqual(ws.shadow_dirs, 0));
  // Off, the same pixels are NaN boundaries.
  EdgeParams off;
  off.open_gaps_are_dd = false;
  runDepthStages(f, off, ws, labels);
  EXPECT_EQ(countWith(labels, EDGE_DD), 1u);
  for (int v = 1; v < h; ++v)
    EXPECT_EQ(at(labels, w, 14, v), static_cast<std::uint32_t>(EDGE_NAN_BOUNDARY));
}

TEST(EdgeStages, GapOpenInOneDirectionOnlyIsADepthEdgeThatWay)
{
  // A hole in a surface (columns 15..24 of rows 5..14) that reaches the bottom border
  // through a channel (columns 18..21 below row 14): the hole's rim sees the surface
  // again to the left, the right and above, so only pixels whose column is missing all
  // the way down are open, and only downward.
  const int w = 40, h = 20;
  const OrganizedXYZ f = makeFrame(w, h, [](int u, int v) {
    const bool hole = u >= 15 && u < 25 && v >= 5 && v < 15;
    const bool channel = u >= 18 && u < 22 && v >= 15;
    return hole || channel ? kNan : 1.0f;
  });
  Workspace ws;
  std::vector<std::uint32_t> labels;
  runDepthStages(f, EdgeParams{}, ws, labels);
  // Above the hole, columns 18..21 are missing from row 5 to the bottom.
  for (int u = 15; u < 25; ++u) {
    const bool open = u >= 18 && u < 22;
    EXPECT_EQ(at(labels, w, u, 4) & EDGE_TYPE_MASK,
              open ? EDGE_DD | EDGE_OPEN
                   : static_cast<std::uint32_t>(EDGE_NAN_BOUNDARY))
        << "u " << u;
    if (open) {
      float du = 0, dv = 0;
      ASSERT_TRUE(objectSide(at(labels, w, u, 4), du, dv)) << "u " << u;
      EXPECT_LT(dv, -0.99f); // up, away from the gap below
    }
  }
  // The hole's left and right rims see the surface across it: NaN boundaries.
  EXPECT_EQ(at(labels, w, 14, 10), static_cast<std::uint32_t>(EDGE_NAN_BOUNDARY));
  EXPECT_EQ(at(labels, w, 25, 10), static_cast<std::uint32_t>(EDGE_NAN_BOUNDARY));
  // Beside the channel, the gap is to the side, where the surface goes on.
  EXPECT_EQ(at(labels, w, 17, 18), static_cast<std::uint32_t>(EDGE_NAN_BOUNDARY));
}

TEST(EdgeStages, OpenGapsAreFoundInEveryDirection)
{
  // A square surface in the middle of missing depth: its four sides are open DD, each
  // with its object side pointing in, away from the gap.
  const int w = 40, h = 30;
  const OrganizedXYZ f = makeFrame(w, h, [](int u, int v) {
    return u >= 10 && u < 30 && v >= 8 && v < 22 ? 1.0f : kNan;
  });
  // A valid pixel at the frame's corners keeps the gaps inside the valid pixels' box
  // (a column with no depth at all at the frame's side is like the frame's edge).
  OrganizedXYZ g = f;
  for (const auto& [u, v] : {std::pair<int, int>{0, 0}, {w - 1, h - 1}}) {
    const std::size_t i = static_cast<std::size_t>(v) * w + u;
    g.x[i] = 0.0f;
    g.y[i] = 0.0f;
    g.z[i] = 3.0f;
  }
  Workspace ws;
  std::vector<std::uint32_t> labels;
  runDepthStages(g, EdgeParams{}, ws, labels);
  struct Side {
    int u, v;
    float du, dv;
  };
  for (const Side& s : {Side{29, 15, -1, 0}, Side{10, 15, 1, 0}, Side{20, 21, 0, -1},
                        Side{20, 8, 0, 1}}) {
    const std::uint32_t l = at(labels, w, s.u, s.v);
    EXPECT_EQ(l & EDGE_TYPE_MASK, EDGE_DD | EDGE_OPEN) << s.u << "," << s.v;
    float du = 0, dv = 0;
    ASSERT_TRUE(objectSide(l, du, dv)) << s.u << "," << s.v;
    EXPECT_GT(du * s.du + dv * s.dv, 0.99f) << s.u << "," << s.v;
  }
  // Without the corner pixels the gaps to the left and right lie in columns with no
  // depth at all (outside the valid pixels' box): those sides are NaN boundaries. Rows
  // without depth are not a band: above and below, the sides stay open.
  runDepthStages(f, EdgeParams{}, ws, labels);
  EXPECT_EQ(at(labels, w, 29, 15), static_cast<std::uint32_t>(EDGE_NAN_BOUNDARY));
  EXPECT_EQ(at(labels, w, 10, 15), static_cast<std::uint32_t>(EDGE_NAN_BOUNDARY));
  EXPECT_EQ(at(labels, w, 20, 21) & EDGE_TYPE_MASK, EDGE_DD | EDGE_OPEN);
  EXPECT_EQ(at(labels, w, 20, 8) & EDGE_TYPE_MASK, EDGE_DD | EDGE_OPEN);
}

TEST(EdgeStages, ABandWithoutDepthAtTheFramesSideIsNoSilhouette)
{
  // A stereo camera leaves columns 0..7 without depth in every row: the surface's
  // first valid column borders that band, which is like the frame's edge, not a gap.
  // A notch open to the frame's top is open.
  const int w = 40, h = 20;
  const OrganizedXYZ f = makeFrame(w, h, [](int u, int v) {
    if (u < 8)
      return kNan;
    return u >= 20 && u < 26 && v < 6 ? kNan : 1.0f; // a notch open to the top
  });
  Workspace ws;
  std::vector<std::uint32_t> labels;
  runDepthStages(f, EdgeParams{}, ws, labels);
  EXPECT_EQ(at(labels, w, 8, 10), static_cast<std::uint32_t>(EDGE_NAN_BOUNDARY));
  EXPECT_EQ(at(labels, w, 22, 6) & EDGE_TYPE_MASK, EDGE_DD | EDGE_OPEN);
}

TEST(EdgeStages, TheRoiEdgeIsNoSilhouetteButAGapInsideItCanBeOpen)
{
  const int w = 40, h = 20;
  EdgeParams p;
  p.roi_width = 30; // columns 30.. count as missing
  Workspace ws;
  std::vector<std::uint32_t> labels;
  // A surface cut by the ROI's edge: column 29 borders only pixels outside the ROI.
  const OrganizedXYZ flat = makeFrame(w, h, [](int, int) { return 1.0f; });
  runDepthStages(flat, p, ws, labels);
  EXPECT_EQ(countWith(labels, EDGE_DD), 0u);
  EXPECT_EQ(at(labels, w, 29, 10), static_cast<std::uint32_t>(EDGE_NAN_BOUNDARY));
  // Missing depth inside the ROI from column 15 on, but for a far return at (29, 19):
  // in rows ..18 nothing is seen beyond column 14 (out to the ROI's edge and past it).
  const OrganizedXYZ gap = makeFrame(w, h, [](int u, int v) {
    return u < 15 ? 1.0f : (u == 29 && v == 19 ? 3.0f : kNan);
  });
  runDepthStages(gap, p, ws, labels);
  EXPECT_EQ(at(labels, w, 14, 10) & EDGE_TYPE_MASK, EDGE_DD | EDGE_OPEN);
  // The same with the ROI's left and top edges inside the frame: rows 2.. and columns
  // 3.. only. The surface's top row and first column border the ROI's edges.
  p.roi_u0 = 3;
  p.roi_v0 = 2;
  p.roi_width = 27;
  p.roi_height = 0; // to the frame's bottom
  runDepthStages(flat, p, ws, labels);
  EXPECT_EQ(countWith(labels, EDGE_DD), 0u);
  EXPECT_EQ(at(labels, w, 3, 10), static_cast<std::uint32_t>(EDGE_NAN_BOUNDARY));
  EXPECT_EQ(at(labels, w, 10, 2), static_cast<std::uint32_t>(EDGE_NAN_BOUNDARY));
  runDepthStages(gap, p, ws, labels);
  EXPECT_EQ(at(labels, w, 14, 10) & EDGE_TYPE_MASK, EDGE_DD | EDGE_OPEN);
  EXPECT_EQ(at(labels, w, 3, 10), static_cast<std::uint32_t>(EDGE_NAN_BOUNDARY));
}

TEST(EdgeStages, FartherSurfaceBeyondTheSearchDistanceIsANanBoundary)
{
  const int w = 40, h = 20;
  const OrganizedXYZ f = makeFrame(
      w, h, [](int u, int) { return u < 15 ? 1.0f : (u < 20 ? kNan : 1.5f); });
  EdgeParams p;
  p.shadow_search_px = 5; // the far surface is 6 px from column 14
  Workspace ws;
  std::vector<std::uint32_t> labels;
  runDepthStages(f, p, ws, labels);
  EXPECT_EQ(countWith(labels, EDGE_DD), 0u);
  EXPECT_EQ(at(labels, w, 14, 10), static_cast<std::uint32_t>(EDGE_NAN_BOUNDARY));
  p.shadow_search_px = 6;
  runDepthStages(f, p, ws, labels);
  EXPECT_EQ(at(labels, w, 14, 10) & EDGE_TYPE_MASK, EDGE_DD | EDGE_SHADOW);
}

// The shadow search against its definition, step by step: across each gap, the first
// valid pixel 2 .. shadow_search_px away inside the frame decides. Random frames with
// holes of every size (rows as short as 1 px, widths that are and are not multiples of
// 8), search distances from none to beyond the frame, depth edges already set.
TEST(EdgeStages, ShadowSearchIsTheStepByStepSearch)
{
  std::srand(29);
  std::size_t shadows = 0, nan_boundaries = 0;
  for (const auto& [w, h] :
       {std::pair{64, 40}, {77, 31}, {5, 9}, {1, 12}, {12, 1}, {200, 6}}) {
    for (const int reach : {0, 1, 2, 3, 9, 40, 200}) {
      EdgeParams p;
      p.open_gaps_are_dd = false;
      p.shadow_search_px = reach;
      const int hole = 1 + std::rand() % 12;
      // Every other frame has no depth in its last rows and columns, so that searches
      // run into the frame's sides.
      const bool open_sides = reach % 2 == 1;
      const OrganizedXYZ f = makeFrame(w, h, [&](int u, int v) {
        if ((u / hole + v / hole + std::rand() % 3) % 4 == 0 ||
            (open_sides && (u >= w - 3 || v >= h - 3) && u > 0 && v > 0))
          return kNan;
        return 0.8f + 0.1f * static_cast<float>(std::rand() % 8);
      });
      Workspace ws;
      bool any_inf = false;
      markValid(f, p, ws.valid, any_inf);
      const std::size_t n = f.size();
      std::vector<std::uint32_t> labels(n, 0u);
      for (std::size_t i = 0; i < n; ++i)
        if (std::rand() % 10 == 0)
          labels[i] = EDGE_DD;
      std::vector<std::uint32_t> want = labels;
      std::vector<std::uint8_t> want_dirs(n, 0), dirs;
      const std::vector<std::uint8_t>& valid = ws.valid;
      for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u) {
          const std::size_t i = static_cast<std::size_t>(v) * w + u;
          if (!valid[i])
            continue;
          bool gap = false, shadow = false;
          for (int k = 0; k < 4; ++k) {
            const int uu = u + kDu4[k], vv = v + kDv4[k];
            if (uu < 0 || vv < 0 || uu >= w || vv >= h ||
                valid[static_cast<std::size_t>(vv) * w + uu])
              continue;
            gap = true;
            for (int st = 2; st <= reach; ++st) {
              const int ru = u + st * kDu4[k], rv = v + st * kDv4[k];
              if (ru < 0 || rv < 0 || ru >= w || rv >= h)
                break;
              const std::size_t r = static_cast<std::size_t>(rv) * w + ru;
              if (!valid[r])
                continue;
              if (f.z[r] - f.z[i] > p.jumpThreshold(f.z[i])) {
                want_dirs[i] |= static_cast<std::uint8_t>(1u << k);
                shadow = true;
              }
              break;
            }
          }
          if (shadow)
            want[i] |= EDGE_DD | EDGE_SHADOW;
          else if (gap && !(want[i] & EDGE_DD))
            want[i] |= EDGE_NAN_BOUNDARY;
        }
      labelMissingDepth(f, p, ws.valid, labels, dirs);
      const std::string what = std::to_string(w) + " x " + std::to_string(h) +
                               ", reach " + std::to_string(reach);
      EXPECT_EQ(labels, want) << what;
      EXPECT_EQ(dirs, want_dirs) << what;
      shadows += countWith(want, EDGE_SHADOW);
      nan_boundaries += countWith(want, EDGE_NAN_BOUNDARY);
    }
  }
  EXPECT_GT(shadows, 500u);
  EXPECT_GT(nan_boundaries, 500u);
}

// --- Stage 6: creases
// -----------------------------------------------------------------

class EdgeStagesCrease : public ::testing::Test {
protected:
  static constexpr int kW = 81, kH = 60;

  // Runs every stage up to the creases on `f`; the folds below have no depth edge.
  void
  run(const OrganizedXYZ& f, bool has_dd = false)
  {
    runDepthStages(f, params_, ws_, labels_);
    if (!has_dd) {
      ASSERT_EQ(countWith(labels_, 0xFFFFFFFFu), 0u) << "unexpected depth edge";
    }
    labelCreases(f, params_, ws_.valid, labels_, ws_);
    // The crease buffers are back at their between-call values.
    EXPECT_TRUE(allEqual(ws_.cand, 0));
    EXPECT_TRUE(allEqual(ws_.bend_cos, 2.0f));
    EXPECT_TRUE(allEqual(ws_.fine_cos, 2.0f));
  }
  // Rows with a crease pixel of `type`; every such pixel must lie in column `u`.
  int
  rowsWithCreaseAt(int u, std::uint32_t type)
  {
    int rows = 0;
    for (int v = 0; v < kH; ++v) {
      bool row = false;
      for (int uu = 0; uu < kW; ++uu)
        if (at(labels_, kW, uu, v) & type) {
          EXPECT_EQ(uu, u) << "crease pixel off the fold at v " << v;
          row = true;
        }
      rows += row;
    }
    return rows;
  }

  EdgeParams params_;
  Workspace ws_;
  std::vector<std::uint32_t> labels_;
};

TEST_F(EdgeStagesCrease, RoofIsAConvexCreaseAlongTheFold)
{
  // Two planes at ±35° to the image plane meet in a ridge nearest the camera: a 70°
  // bend.
  run(makeFrame(kW, kH, [](int u, int) { return foldDepth(u, kW, 1.0f, 0.7f); }));
  EXPECT_EQ(countWith(labels_, EDGE_CD_CONCAVE), 0u);
  // One pixel in every tested row: rows s..h-s-1, where chords in all four directions
  // stay inside the frame.
  const int tested_rows = kH - 2 * params_.crease_step_px;
  EXPECT_EQ(rowsWithCreaseAt(kW / 2, EDGE_CD_CONVEX), tested_rows);
  EXPECT_EQ(countWith(labels_, EDGE_CD_CONVEX), static_cast<std::size_t>(tested_rows));
}

TEST_F(EdgeStagesCrease, ValleyIsAConcaveCreaseAlongTheFold)
{
  run(makeFrame(kW, kH, [](int u, int) { return foldDepth(u, kW, 1.0f, -0.7f); }));
  EXPECT_EQ(countWith(labels_, EDGE_CD_CONVEX), 0u);
  const int tested_rows = kH - 2 * params_.crease_step_px;
  EXPECT_EQ(rowsWithCreaseAt(kW / 2, EDGE_CD_CONCAVE), tested_rows);
  EXPECT_EQ(countWith(labels_, EDGE_CD_CONCAVE), static_cast<std::size_t>(tested_rows));
}

TEST_F(EdgeStagesCrease, TiltedPlaneHasNoCrease)
{
  run(makeFrame(kW, kH, [](int u, int v) {
    const float dx = (u - 0.5f * (kW - 1)) / kFocal,
                dy = (v - 0.5f * (kH - 1)) / kFocal;
    return 1.0f / (1.0f - 0.5f * dx - 0.3f * dy); // Z = 1 + 0.5 X + 0.3 Y
  }));
  EXPECT_EQ(countWith(labels_, EDGE_CD_CONVEX | EDGE_CD_CONCAVE), 0u);
}

TEST_F(EdgeStagesCrease, FoldGentlerThanTheLowAngleHasNoCrease)
{
  // A 2·atan(0.15) ≈ 17° fold stays below crease_low_angle_deg (22°).
  run(makeFrame(kW, kH, [](int u, int) { return foldDepth(u, kW, 1.0f, 0.15f); }));
  EXPECT_EQ(countWith(labels_, EDGE_CD_CONVEX | EDGE_CD_CONCAVE), 0u);
}

TEST_F(EdgeStagesCrease, SmoothBendIsRejectedByTheScaleTest)
{
  // A parabolic trough bends everywhere: about 45° over the 5 px baseline at its
  // bottom, a seed by angle alone, but about 80° over twice the baseline (ratio 1.8).
  const auto trough = [](int u, int) {
    const float x = (u - 0.5f * (kW - 1)) / kFocal;
    return 1.0f + 25.0f * x * x;
  };
  run(makeFrame(kW, kH, trough));
  EXPECT_EQ(countWith(labels_, EDGE_CD_CONVEX | EDGE_CD_CONCAVE), 0u);
  // Without the scale test (the largest ratio allowed) the same surface is creased.
  params_.crease_scale_ratio_max = 2.5f;
  run(makeFrame(kW, kH, trough));
  EXPECT_GT(countWith(labels_, EDGE_CD_CONVEX | EDGE_CD_CONCAVE), 0u);
}

TEST_F(EdgeStagesCrease, CreaseNextToADepthEdgeIsNotTested)
{
  // The roof, with its ridge column and everything right of it pushed 0.5 m back: a DD
  // now runs along the fold, and no chord may straddle it.
  run(makeFrame(kW, kH,
                [](int u, int v) {
                  return foldDepth(u, kW, 1.0f, 0.7f) + (u >= kW / 2 ? 0.5f : 0.0f);
                }),
      true);
  EXPECT_GT(countWith(labels_, EDGE_DD), 0u);
  EXPECT_EQ(countWith(labels_, EDGE_CD_CONVEX | EDGE_CD_CONCAVE), 0u);
}

// The pipeline is exactly the stages in order, on a frame with every kind of edge.
TEST_F(EdgeStagesCrease, LabelEdgesRunsTheStagesInOrder)
{
  const OrganizedXYZ f = makeFrame(kW, kH, [](int u, int v) {
    if (u >= 60 && u < 64)
      return kNan; // a gap with a farther surface across: shadow
    if (u >= 64)
      return 1.6f;
    if (v >= 45 && u < 20)
      return 1.4f; // a step down: DD
    return foldDepth(u, kW, 1.0f, 0.7f);
  });
  std::vector<std::uint32_t> pipeline;
  std::string error;
  ASSERT_TRUE(labelEdges(f, params_, pipeline, error)) << error;

  std::vector<std::uint32_t> staged;
  runDepthStages(f, params_, ws_, staged);
  labelCreases(f, params_, ws_.valid, staged, ws_);
  removeSmallComponents(staged, kW, kH, params_, ws_);
  clearBorder(staged, kW, kH, params_.border_px);
  EXPECT_EQ(pipeline, staged);
  EXPECT_GT(countWith(staged, EDGE_SHADOW), 0u);
  EXPECT_GT(countWith(staged, EDGE_DD), countWith(staged, EDGE_SHADOW));
  EXPECT_GT(countWith(staged, EDGE_CD_CONVEX), 0u);
}

// --- Stages 7-8: cleanup ------------------------------------------------------------

TEST(EdgeStages, SmallComponentsAreRemovedPerType)
{
  const int w = 40, h = 30;
  std::vector<std::uint32_t> labels(static_cast<std::size_t>(w) * h, 0u);
  auto set = [&](int u0, int u1, int v, std::uint32_t l) {
    for (int u = u0; u <= u1; ++u)
      labels[static_cast<std::size_t>(v) * w + u] = l;
  };
  const std::uint32_t dd_side = withObjectSide(EDGE_DD | EDGE_SHADOW, -1.0f, 0.0f);
  set(2, 4, 2, dd_side);              // 3 px DD speck: dropped with side and shadow
  set(2, 11, 6, EDGE_DD);             // 10 px DD line: kept
  set(2, 5, 10, EDGE_DD);             // two 4 px DD runs a pixel apart: DD is only
  set(7, 10, 10, EDGE_DD);            // 8-connected, so both are dropped
  set(2, 8, 16, EDGE_CD_CONVEX);      // two 7 px convex runs a pixel apart: CD
  set(10, 16, 16, EDGE_CD_CONVEX);    // bridges the gap, 14 px >= 12: kept
  set(2, 8, 17, EDGE_CD_CONCAVE);     // 7 px concave beside them: its own type, dropped
  set(20, 26, 24, EDGE_CD_CONVEX);    // isolated 7 px convex run: dropped
  set(30, 31, 24, EDGE_NAN_BOUNDARY); // not an edge kind that is filtered
  Workspace ws;
  removeSmallComponents(labels, w, h, EdgeParams{}, ws);
  for (int u = 2; u <= 4; ++u)
    EXPECT_EQ(at(labels, w, u, 2), 0u) << "u " << u;
  for (int u = 2; u <= 11; ++u)
    EXPECT_EQ(at(labels, w, u, 6), static_cast<std::uint32_t>(EDGE_DD)) << "u " << u;
  EXPECT_EQ(at(labels, w, 3, 10), 0u);
  EXPECT_EQ(at(labels, w, 8, 10), 0u);
  EXPECT_EQ(at(labels, w, 2, 16), static_cast<std::uint32_t>(EDGE_CD_CONVEX));
  EXPECT_EQ(at(labels, w, 16, 16), static_cast<std::uint32_t>(EDGE_CD_CONVEX));
  EXPECT_EQ(at(labels, w, 5, 17), 0u);
  EXPECT_EQ(at(labels, w, 23, 24), 0u);
  EXPECT_EQ(at(labels, w, 30, 24), static_cast<std::uint32_t>(EDGE_NAN_BOUNDARY));
  EXPECT_EQ(countWith(labels, 0xFFFFFFFFu), 10u + 14u + 2u);

  // Minimum sizes of 0 or 1 px keep even a single pixel.
  EdgeParams keep;
  keep.min_component_px = 1;
  keep.min_cd_component_px = 0;
  set(2, 2, 28, EDGE_DD);
  set(20, 20, 28, EDGE_CD_CONCAVE);
  const std::vector<std::uint32_t> before = labels;
  removeSmallComponents(labels, w, h, keep, ws);
  EXPECT_EQ(labels, before);
}

// The component removal against the definition: a breadth-first flood over the labels
// (Chebyshev reach 1 for depth edges, 2 for creases), on random frames whose widths are
// and are not multiples of 64 (components across word boundaries and along every side),
// sparse and dense, with a Workspace kept across frames and the pixel list in index
// order and shuffled.
TEST(EdgeStages, ComponentRemovalIsTheFloodFillByDefinition)
{
  auto byDefinition = [](std::vector<std::uint32_t> labels, int w, int h,
                         const EdgeParams& p) {
    const std::uint32_t types[3] = {EDGE_DD, EDGE_CD_CONVEX, EDGE_CD_CONCAVE};
    const int min_px[3] = {p.min_component_px, p.min_cd_component_px,
                           p.min_cd_component_px};
    for (int t = 0; t < 3; ++t) {
      const int reach = t == 0 ? 1 : 2;
      std::vector<char> done(labels.size(), 0);
      for (std::size_t s = 0; s < labels.size(); ++s) {
        if (done[s] || !(labels[s] & types[t]))
          continue;
        std::vector<std::size_t> comp{s};
        done[s] = 1;
        for (std::size_t k = 0; k < comp.size(); ++k) {
          const int u = static_cast<int>(comp[k] % w),
                    v = static_cast<int>(comp[k] / w);
          for (int dv = -reach; dv <= reach; ++dv)
            for (int du = -reach; du <= reach; ++du) {
              const int uu = u + du, vv = v + dv;
              if (uu < 0 || vv < 0 || uu >= w || vv >= h)
                continue;
              const std::size_t j = static_cast<std::size_t>(vv) * w + uu;
              if (!done[j] && (labels[j] & types[t])) {
                done[j] = 1;
                comp.push_back(j);
              }
            }
        }
        if (static_cast<int>(comp.size()) < min_px[t] && min_px[t] > 1) {
          std::uint32_t clear = types[t];
          if (t == 0)
            clear |= EDGE_SHADOW | EDGE_OPEN | EDGE_SIDE_VALID | 0xFF00u;
          for (const std::size_t i : comp)
            labels[i] &= ~clear;
        }
      }
    }
    return labels;
  };
  Workspace ws;
  std::srand(23);
  EdgeParams p;
  std::size_t changed = 0, kept = 0;
  for (const auto& [w, h] : {std::pair{640, 48},
                             {65, 33},
                             {63, 7},
                             {3, 3},
                             {130, 70},
                             {128, 20},
                             {1, 40},
                             {40, 1}}) {
    for (const int density : {3, 12, 40}) {
      std::vector<std::uint32_t> labels(static_cast<std::size_t>(w) * h, 0u);
      for (auto& l : labels) {
        const int r = std::rand() % 100;
        if (r < density / 3)
          l = EDGE_DD | (std::rand() % 2 ? EDGE_SHADOW : 0u) |
              static_cast<std::uint32_t>(std::rand() % 256) << 8 | EDGE_SIDE_VALID;
        else if (r < 2 * density / 3)
          l = EDGE_CD_CONVEX;
        else if (r < density)
          l = EDGE_CD_CONCAVE | (std::rand() % 4 == 0 ? EDGE_CD_CONVEX : 0u);
        else if (r < density + 2)
          l = EDGE_NAN_BOUNDARY;
      }
      p.min_component_px = 2 + std::rand() % 8;
      p.min_cd_component_px = std::rand() % 3 == 0 ? 1 : 2 + std::rand() % 14;
      const std::vector<std::uint32_t> want = byDefinition(labels, w, h, p);
      for (int listed = 0; listed < 2; ++listed) {
        std::vector<std::uint32_t> got = labels;
        const std::string what = std::to_string(w) + " x " + std::to_string(h) +
                                 ", density " + std::to_string(density) +
                                 (listed ? ", shuffled list" : "");
        if (listed) {
          ws.edge_px.clear();
          for (std::size_t i = 0; i < got.size(); ++i)
            if (got[i] & (EDGE_DD | EDGE_CD_CONVEX | EDGE_CD_CONCAVE))
              ws.edge_px.push_back(i);
          for (std::size_t i = ws.edge_px.size(); i > 1; --i)
            std::swap(ws.edge_px[i - 1],
                      ws.edge_px[static_cast<std::size_t>(std::rand()) % i]);
          removeSmallComponentsListed(got, w, h, p, ws);
        }
        else
          removeSmallComponents(got, w, h, p, ws);
        EXPECT_EQ(got, want) << what;
      }
      for (std::size_t i = 0; i < labels.size(); ++i)
        (labels[i] != want[i] ? changed : kept) += labels[i] != 0;
    }
  }
  // The frames hold components on both sides of the sizes.
  EXPECT_GT(changed, 1000u);
  EXPECT_GT(kept, 1000u);
}

TEST(EdgeStages, BorderBandIsCleared)
{
  const int w = 20, h = 16;
  std::vector<std::uint32_t> labels(static_cast<std::size_t>(w) * h, EDGE_DD);
  clearBorder(labels, w, h, 0);
  EXPECT_EQ(countWith(labels, EDGE_DD), labels.size());
  clearBorder(labels, w, h, 3);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const bool inside = u >= 3 && v >= 3 && u < w - 3 && v < h - 3;
      EXPECT_EQ(at(labels, w, u, v), inside ? EDGE_DD : 0u) << u << ", " << v;
    }
  clearBorder(labels, w, h, 1000); // wider than the frame
  EXPECT_EQ(countWith(labels, 0xFFFFFFFFu), 0u);
}

// The bit-packed dilation against the definition, pixel by pixel: widths that are and
// are not multiples of 64, radii from 0 to past a word and past the frame.
TEST(EdgeStages, BitDilationIsTheChebyshevWindowExactly)
{
  using namespace edgegrasp::filters::detail;
  Workspace ws;
  std::srand(11);
  for (const auto& [w, h] :
       {std::pair{640, 48}, {65, 33}, {63, 7}, {3, 3}, {130, 70}}) {
    for (const int r : {0, 1, 2, 5, 63, 64, 65, 200}) {
      std::vector<std::uint8_t> mask(static_cast<std::size_t>(w) * h);
      for (auto& m : mask)
        m = (std::rand() % 97) == 0;
      std::vector<std::uint64_t> bits(static_cast<std::size_t>(bitWords(w)) * h, 0);
      for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u)
          if (mask[static_cast<std::size_t>(v) * w + u])
            bits[static_cast<std::size_t>(v) * bitWords(w) + u / 64] |= std::uint64_t(1)
                                                                        << (u % 64);
      std::vector<std::uint8_t> out;
      dilateBits(bits, w, h, r, out, ws);
      ASSERT_EQ(out.size(), mask.size());
      for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u) {
          bool any = false;
          for (int b = std::max(0, v - r); b <= std::min(h - 1, v + r) && !any; ++b)
            for (int a = std::max(0, u - r); a <= std::min(w - 1, u + r) && !any; ++a)
              any = mask[static_cast<std::size_t>(b) * w + a];
          ASSERT_EQ(out[static_cast<std::size_t>(v) * w + u], any ? 1 : 0)
              << w << "x" << h << " r " << r << " at (" << u << ", " << v << ")";
        }
    }
  }
}

TEST(EdgeStages, AppendFlaggedListsEveryFlaggedIndexInOrderAcrossChunks)
{
  // Sparse and dense runs, flags on other bits than the mask, spans that start and end
  // off any chunk or word boundary, and an `out` that already holds entries.
  std::vector<std::uint32_t> labels(9000, 0u);
  std::srand(7);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const int r = std::rand() % 100;
    if (i >= 4000 && i < 4100)
      labels[i] = EDGE_DD; // a dense run across the chunk boundary at 4096
    else if (r < 3)
      labels[i] = EDGE_DD;
    else if (r < 8)
      labels[i] = EDGE_CD_CONVEX;
  }
  labels[0] = labels[2047] = labels[2048] = labels[8999] = EDGE_DD | EDGE_CD_CONCAVE;
  const std::pair<std::size_t, std::size_t> spans[] = {
      {0, 9000}, {1, 8999}, {2047, 2049}, {3, 11}, {4090, 4105}, {5000, 5000}};
  for (const auto& [i0, i1] : spans)
    for (const std::uint32_t mask :
         {static_cast<std::uint32_t>(EDGE_DD),
          static_cast<std::uint32_t>(EDGE_CD_CONVEX | EDGE_CD_CONCAVE)}) {
      std::vector<std::size_t> want{42}, got{42};
      for (std::size_t i = i0; i < i1; ++i)
        if (labels[i] & mask)
          want.push_back(i);
      appendFlagged(labels.data(), i0, i1, mask, got);
      EXPECT_EQ(got, want) << "span [" << i0 << ", " << i1 << ") mask " << mask;
    }
}

// --- Shared helpers: exact to the bit ----------------------------------------------

TEST(EdgeStages, BoxSmoothIsEachRowsExactSumThenTheRowSumsInOrder)
{
  // The reference: each row's window sum exact in double (any order gives it), rounded
  // to float, then the 2r+1 row sums added in float from the top and scaled; the
  // radius-2 paths must give these floats bit for bit, on 1 and 2 threads.
  std::srand(11);
  for (const int w : {37, 64, 70})
    for (const int r : {1, 2, 3}) {
      const int h = 31;
      const std::size_t n = static_cast<std::size_t>(w) * h;
      std::vector<float> z(n);
      std::vector<std::uint8_t> valid(n);
      for (std::size_t i = 0; i < n; ++i) {
        z[i] = 0.4f + 2.6f * static_cast<float>(std::rand()) / RAND_MAX;
        valid[i] = std::rand() % 7 != 0;
      }
      std::vector<float> rows(n), want(n);
      for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u) {
          double sum = 0;
          for (int k = std::max(0, u - r); k <= std::min(w - 1, u + r); ++k) {
            const std::size_t j = static_cast<std::size_t>(v) * w + k;
            sum += valid[j] ? static_cast<double>(z[j]) : 0.0;
          }
          rows[static_cast<std::size_t>(v) * w + u] = static_cast<float>(sum);
        }
      const float norm = 1.0f / static_cast<float>((2 * r + 1) * (2 * r + 1));
      for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u) {
          float acc = 0.0f;
          for (int k = std::max(0, v - r); k <= std::min(h - 1, v + r); ++k)
            acc += rows[static_cast<std::size_t>(k) * w + u];
          want[static_cast<std::size_t>(v) * w + u] = acc * norm;
        }
      for (const int threads : {1, 2}) {
        EdgeParams p;
        p.threads = threads;
        Workspace ws;
        std::vector<float> got;
        boxSmooth(z, valid, w, h, r, got, ws, bandsFor(p, h));
        ASSERT_EQ(got.size(), n);
        std::size_t differ = 0;
        for (std::size_t i = 0; i < n; ++i)
          differ += std::memcmp(&got[i], &want[i], sizeof(float)) != 0;
        EXPECT_EQ(differ, 0u) << "w " << w << " r " << r << " threads " << threads;
      }
    }
}

TEST(EdgeStages, ObjectSideBitsAreTheSumOfTheSidesForEverySet)
{
  // Every set of farther 8-neighbours and shadow gaps: the side the summed unit steps
  // away from them give (withObjectSide), as assignObjectSide summed them per pixel.
  std::size_t with_side = 0;
  for (unsigned farther = 0; farther < 256; ++farther)
    for (unsigned shadow = 0; shadow < 16; ++shadow) {
      float su = 0.0f, sv = 0.0f;
      for (int k = 0; k < 8; ++k)
        if (farther & (1u << k)) {
          const float norm = (kDu8[k] != 0 && kDv8[k] != 0) ? 0.70710678f : 1.0f;
          su -= kDu8[k] * norm;
          sv -= kDv8[k] * norm;
        }
      for (int k = 0; k < 4; ++k)
        if (shadow & (1u << k)) {
          su -= kDu4[k];
          sv -= kDv4[k];
        }
      const std::uint32_t want = withObjectSide(0u, su, sv);
      ASSERT_EQ(objectSideBits(farther, shadow), want)
          << "farther " << farther << " shadow " << shadow;
      with_side += (want & EDGE_SIDE_VALID) != 0;
    }
  EXPECT_GT(with_side, 3000u); // most sets give a side; opposite ones cancel
}
