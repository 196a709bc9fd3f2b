// Bad inputs to the edge filters, and composition with PCL's own filters.
#include "test_util.h"

#include <edgegrasp/filters/edge_params.h>
#include <edgegrasp/filters/edge_type_filter.h>
#include <edgegrasp/filters/organized_edge_labeler.h>
#include <edgegrasp/filters/organized_xyz.h>

#include <gtest/gtest.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/passthrough.h>
#include <pcl/point_types.h>

#include <limits>

using namespace edgegrasp;
using namespace edgegrasp::filters;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

namespace {

// A near square (z = 0.8 m) over a far background (z = 1.2 m).
Cloud::Ptr
nearSquare(int w = 64, int h = 48)
{
  Cloud::Ptr c(new Cloud(w, h));
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const bool inside = u >= 20 && u < 40 && v >= 14 && v < 34;
      const float z = inside ? 0.8f : 1.2f;
      (*c)(u, v) = pcl::PointXYZ((u - w / 2) * z / 525.0f, (v - h / 2) * z / 525.0f, z);
    }
  return c;
}

bool
runLabeler(const Cloud::ConstPtr& c, std::string& error, EdgeParams p = EdgeParams{})
{
  OrganizedEdgeLabeler<pcl::PointXYZ> labeler;
  if (c)
    labeler.setInputCloud(c);
  labeler.setParams(p);
  pcl::PointCloud<pcl::Label> labels;
  std::vector<pcl::PointIndices> indices;
  const bool ok = labeler.compute(labels, indices);
  error = labeler.getLastError();
  if (!ok) {
    EXPECT_TRUE(labels.empty());
    EXPECT_TRUE(indices.empty());
  }
  return ok;
}

} // namespace

TEST(EdgeInputs, MarksObjectSideOfNearSquare)
{
  OrganizedEdgeLabeler<pcl::PointXYZ> labeler;
  labeler.setInputCloud(nearSquare());
  pcl::PointCloud<pcl::Label> labels;
  std::vector<pcl::PointIndices> indices;
  ASSERT_TRUE(labeler.compute(labels, indices)) << labeler.getLastError();
  ASSERT_EQ(indices.size(), static_cast<std::size_t>(EDGE_TYPE_COUNT));
  // The square's outline is 4·20 − 4 = 76 DD pixels, all inside the square.
  EXPECT_EQ(indices[edgeTypeIndex(EDGE_DD)].indices.size(), 76u);
  float du, dv;
  ASSERT_TRUE(
      objectSide(labels(20, 24).label, du, dv)); // left column: object to the right
  EXPECT_GT(du, 0.9f);
  ASSERT_TRUE(
      objectSide(labels(39, 24).label, du, dv)); // right column: object to the left
  EXPECT_LT(du, -0.9f);
  ASSERT_TRUE(objectSide(labels(30, 14).label, du, dv)); // top row: object below
  EXPECT_GT(dv, 0.9f);
  EXPECT_TRUE(labels(19, 24).label & EDGE_DD_OCCLUDED);
  // Outputs are replaced, not appended to, on a second call.
  ASSERT_TRUE(labeler.compute(labels, indices));
  EXPECT_EQ(indices[edgeTypeIndex(EDGE_DD)].indices.size(), 76u);
}

TEST(EdgeInputs, RejectsMissingInput)
{
  std::string error;
  EXPECT_FALSE(runLabeler(nullptr, error));
  EXPECT_NE(error.find("no input cloud"), std::string::npos) << error;
}

TEST(EdgeInputs, RejectsUnorganizedCloud)
{
  Cloud::Ptr c(new Cloud);
  for (int i = 0; i < 100; ++i)
    c->push_back(pcl::PointXYZ(0, 0, 1));
  std::string error;
  EXPECT_FALSE(runLabeler(c, error));
  EXPECT_NE(error.find("not organized"), std::string::npos) << error;
}

TEST(EdgeInputs, RejectsOneByOneAndOneRowClouds)
{
  std::string error;
  Cloud::Ptr one(new Cloud(1, 1, pcl::PointXYZ(0, 0, 1)));
  EXPECT_FALSE(runLabeler(one, error));
  EXPECT_NE(error.find("not organized"), std::string::npos) << error;
  Cloud::Ptr column(new Cloud(1, 50, pcl::PointXYZ(0, 0, 1)));
  EXPECT_FALSE(runLabeler(column, error));
  EXPECT_NE(error.find("too small"), std::string::npos) << error;
}

TEST(EdgeInputs, RejectsSizeMismatch)
{
  Cloud::Ptr c = nearSquare();
  c->points.pop_back(); // width·height no longer matches
  std::string error;
  EXPECT_FALSE(runLabeler(c, error));
  EXPECT_NE(error.find("width x height"), std::string::npos) << error;
}

TEST(EdgeInputs, RejectsInfiniteCoordinates)
{
  Cloud::Ptr c = nearSquare();
  (*c)(5, 7).z = std::numeric_limits<float>::infinity();
  std::string error;
  EXPECT_FALSE(runLabeler(c, error));
  EXPECT_NE(error.find("infinite z"), std::string::npos) << error;
  EXPECT_NE(error.find("u 5, v 7"), std::string::npos) << error;
}

TEST(EdgeInputs, AllNanFrameSucceedsWithNoEdges)
{
  const float nan = std::numeric_limits<float>::quiet_NaN();
  Cloud::Ptr c(new Cloud(32, 24, pcl::PointXYZ(nan, nan, nan)));
  OrganizedEdgeLabeler<pcl::PointXYZ> labeler;
  labeler.setInputCloud(c);
  pcl::PointCloud<pcl::Label> labels;
  std::vector<pcl::PointIndices> indices;
  ASSERT_TRUE(labeler.compute(labels, indices));
  for (const auto& l : labels)
    EXPECT_EQ(l.label, 0u);
}

TEST(EdgeInputs, AReusedLabelVectorKeepsNothingOfWhatItHeld)
{
  // The labeller writes every label of a frame (no zero fill first): a vector full of
  // set bits, or holding another frame's labels, comes out as a fresh one.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  OrganizedXYZ square, empty, holes;
  toOrganizedXYZ(*nearSquare(), square);
  toOrganizedXYZ(Cloud(64, 48, pcl::PointXYZ(nan, nan, nan)), empty);
  Cloud::Ptr c = nearSquare();
  for (int v = 10; v < 20; ++v)
    for (int u = 30; u < 50; ++u)
      (*c)(u, v) = pcl::PointXYZ(nan, nan, nan);
  toOrganizedXYZ(*c, holes);
  const EdgeParams p;
  std::string error;
  for (const OrganizedXYZ* f : {&square, &empty, &holes}) {
    std::vector<std::uint32_t> fresh, reused(f->size(), 0xFFFFFFFFu), after;
    ASSERT_TRUE(labelEdges(*f, p, fresh, error)) << error;
    ASSERT_TRUE(labelEdges(*f, p, reused, error)) << error;
    EXPECT_EQ(reused, fresh);
    ASSERT_TRUE(labelEdges(f == &square ? holes : square, p, after, error)) << error;
    ASSERT_TRUE(labelEdges(*f, p, after, error)) << error;
    EXPECT_EQ(after, fresh);
  }
}

TEST(EdgeInputs, RejectsInvalidParameters)
{
  std::string error;
  EdgeParams p;
  p.depth_jump_ratio = -0.1f;
  EXPECT_FALSE(runLabeler(nearSquare(), error, p));
  EXPECT_NE(error.find("depth_jump_ratio"), std::string::npos) << error;
  p = EdgeParams{};
  p.max_depth_m = 0.05f;
  EXPECT_FALSE(runLabeler(nearSquare(), error, p));
  EXPECT_NE(error.find("max_depth_m"), std::string::npos) << error;
  p = EdgeParams{};
  p.crease_low_angle_deg = p.crease_angle_deg + 1;
  EXPECT_FALSE(runLabeler(nearSquare(), error, p));
  EXPECT_NE(error.find("crease_low_angle_deg"), std::string::npos) << error;
}

TEST(EdgeInputs, NanGapOpenToTheBorderIsADepthEdgeUnlessOpenGapsAreOff)
{
  Cloud::Ptr c(new Cloud(64, 48, pcl::PointXYZ(0, 0, 1.0f)));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < 48; ++v)
    for (int u = 40; u < 64; ++u)
      (*c)(u, v) = pcl::PointXYZ(nan, nan, nan);
  // One far return at the top-right corner: the missing columns are no band without
  // depth at the frame's side (which would count as the frame's edge).
  (*c)(63, 0) = pcl::PointXYZ(0, 0, 3.0f);
  OrganizedEdgeLabeler<pcl::PointXYZ> labeler;
  labeler.setInputCloud(c);
  pcl::PointCloud<pcl::Label> labels;
  std::vector<pcl::PointIndices> indices;
  ASSERT_TRUE(labeler.compute(labels, indices));
  EXPECT_FALSE(indices[edgeTypeIndex(EDGE_DD)].indices.empty());
  EXPECT_EQ(labels(39, 20).label & EDGE_TYPE_MASK, EDGE_DD | EDGE_OPEN);
  EdgeParams off;
  off.open_gaps_are_dd = false;
  labeler.setParams(off);
  ASSERT_TRUE(labeler.compute(labels, indices));
  EXPECT_TRUE(indices[edgeTypeIndex(EDGE_DD)].indices.empty());
  EXPECT_EQ(labels(39, 20).label & EDGE_TYPE_MASK,
            static_cast<std::uint32_t>(EDGE_NAN_BOUNDARY));
}

TEST(EdgeInputs, ShadowBesideAnOccluderMakesTheOccluderADepthEdge)
{
  Cloud::Ptr c = nearSquare();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 14; v < 34; ++v)
    for (int u = 40; u < 46; ++u) // shadow right of the square, background beyond it
      (*c)(u, v) = pcl::PointXYZ(nan, nan, nan);
  OrganizedEdgeLabeler<pcl::PointXYZ> labeler;
  labeler.setInputCloud(c);
  pcl::PointCloud<pcl::Label> labels;
  std::vector<pcl::PointIndices> indices;
  ASSERT_TRUE(labeler.compute(labels, indices));
  const std::uint32_t l = labels(39, 24).label;
  EXPECT_TRUE(l & EDGE_DD);
  EXPECT_TRUE(l & EDGE_SHADOW);
  float du, dv;
  ASSERT_TRUE(objectSide(l, du, dv));
  EXPECT_LT(du, -0.9f); // object to the left of the shadow
  // The background beside the shadow is not an object side.
  EXPECT_FALSE(labels(46, 24).label & EDGE_DD);
}

// PassThrough (keep organized) -> EdgeTypeFilter -> ExtractIndices, as with any PCL
// filter.
TEST(EdgeFilterPipeline, ComposesWithPassThroughAndExtractIndices)
{
  Cloud::Ptr scene = nearSquare();
  Cloud::Ptr cropped(new Cloud);
  pcl::PassThrough<pcl::PointXYZ> pass;
  pass.setInputCloud(scene);
  pass.setFilterFieldName("z");
  pass.setFilterLimits(0.1f, 1.5f);
  pass.setKeepOrganized(true);
  pass.filter(*cropped);
  ASSERT_TRUE(cropped->isOrganized());

  EdgeTypeFilter<pcl::PointXYZ> edges(true);
  edges.setInputCloud(cropped);
  edges.setEdgeTypes(EDGE_DD);
  pcl::Indices kept;
  edges.filter(kept);
  ASSERT_TRUE(edges.getLastError().empty()) << edges.getLastError();
  EXPECT_EQ(kept.size(), 76u);
  EXPECT_EQ(edges.getRemovedIndices()->size(), cropped->size() - 76u);

  Cloud organized;
  edges.setKeepOrganized(true);
  edges.filter(organized);
  EXPECT_EQ(organized.width, cropped->width);
  EXPECT_EQ(organized.height, cropped->height);
  EXPECT_FALSE(std::isfinite(organized(0, 0).z));
  EXPECT_FLOAT_EQ(organized(20, 24).z, 0.8f);

  edges.setKeepOrganized(false);
  edges.setNegative(true);
  Cloud rest;
  edges.filter(rest);
  EXPECT_EQ(rest.size(), cropped->size() - 76u);

  pcl::PointIndices::Ptr idx(new pcl::PointIndices);
  idx->indices = kept;
  pcl::ExtractIndices<pcl::PointXYZ> extract;
  extract.setInputCloud(cropped);
  extract.setIndices(idx);
  Cloud dd;
  extract.filter(dd);
  EXPECT_EQ(dd.size(), 76u);
  for (const auto& p : dd)
    EXPECT_FLOAT_EQ(p.z, 0.8f);
}

TEST(EdgeFilterPipeline, BadInputGivesEmptyOutputAndAMessage)
{
  Cloud::Ptr c(new Cloud);
  c->push_back(pcl::PointXYZ(0, 0, 1));
  EdgeTypeFilter<pcl::PointXYZ> edges;
  edges.setInputCloud(c);
  Cloud out;
  edges.filter(out);
  EXPECT_TRUE(out.empty());
  EXPECT_NE(edges.getLastError().find("not organized"), std::string::npos);
}

TEST(EdgeFilterPipeline, WorksForEveryInstantiatedPointType)
{
  pcl::PointCloud<pcl::PointXYZRGBA>::Ptr a(new pcl::PointCloud<pcl::PointXYZRGBA>);
  pcl::PointCloud<pcl::PointXYZRGBL>::Ptr b(new pcl::PointCloud<pcl::PointXYZRGBL>);
  pcl::copyPointCloud(*nearSquare(), *a);
  pcl::copyPointCloud(*nearSquare(), *b);
  OrganizedEdgeLabeler<pcl::PointXYZRGBA> la;
  OrganizedEdgeLabeler<pcl::PointXYZRGBL> lb;
  la.setInputCloud(a);
  lb.setInputCloud(b);
  std::vector<std::uint32_t> wa, wb;
  ASSERT_TRUE(la.computeLabels(wa));
  ASSERT_TRUE(lb.computeLabels(wb));
  EXPECT_EQ(wa, wb);
}
