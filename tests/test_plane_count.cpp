// The RANSAC inlier count: the vectorized count (plane_count.cpp) against PCL's own,
// point for point, including points exactly at the threshold.
#include "../src/core/planner/plane_count.h"
#include "../src/core/planner/plane_ransac.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

using edgegrasp::stages::detail::QuietPlaneModel;
using PclPlane = pcl::SampleConsensusModelPlane<pcl::PointXYZ>;

pcl::PointCloud<pcl::PointXYZ>::Ptr
randomCloud(std::mt19937& rng, std::size_t n)
{
  std::uniform_real_distribution<float> u(-0.5f, 0.5f), depth(0.3f, 2.5f);
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (std::size_t i = 0; i < n; ++i) {
    // Most points on a plane near z = 1 (as the contact regions are), some off it.
    const float x = u(rng), y = u(rng);
    const float z = i % 4 ? 1.0f + 0.1f * x - 0.2f * y + 0.002f * u(rng) : depth(rng);
    cloud->push_back(pcl::PointXYZ(x, y, z));
  }
  return cloud;
}

TEST(PlaneCount, VectorizedCountIsPclsCountForEveryPlaneAndThreshold)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (const std::size_t n : {1u, 3u, 7u, 8u, 9u, 31u, 1000u, 4099u}) {
    const auto cloud = randomCloud(rng, n);
    QuietPlaneModel model(cloud);
    for (int t = 0; t < 60; ++t) {
      Eigen::VectorXf c(4);
      // Unit normals near the cloud's plane, and arbitrary unnormalized ones.
      if (t % 2)
        c << u(rng), u(rng), u(rng), u(rng);
      else {
        Eigen::Vector3f nrm(0.1f + 0.05f * u(rng), -0.2f + 0.05f * u(rng), -1.0f);
        nrm.normalize();
        c << nrm[0], nrm[1], nrm[2], 1.0f + 0.01f * u(rng);
      }
      // Thresholds at exact point distances (the boundary: strictly below counts),
      // between floats, and plain ones.
      const pcl::PointXYZ& q = (*cloud)[static_cast<std::size_t>(t) % n];
      const float d = (c[0] * q.x + c[2] * q.z) + (c[1] * q.y + c[3]);
      for (const double thr :
           {0.0, 0.001, 0.004, 0.02, 1.0, static_cast<double>(std::fabs(d)),
            std::nextafter(static_cast<double>(std::fabs(d)), 1.0),
            std::nextafter(static_cast<double>(std::fabs(d)), 0.0)}) {
        const std::size_t ours = model.countWithinDistance(c, thr);
        const std::size_t pcls = model.PclPlane::countWithinDistance(c, thr);
        ASSERT_EQ(ours, pcls) << "n " << n << " plane " << t << " threshold " << thr;
      }
    }
  }
}

TEST(PlaneCount, OtherIndicesUsePclsCount)
{
  std::mt19937 rng(11);
  const auto cloud = randomCloud(rng, 500);
  QuietPlaneModel model(cloud);
  pcl::Indices some;
  for (int i = 0; i < 500; i += 3)
    some.push_back(i);
  model.setIndices(some);
  Eigen::VectorXf c(4);
  c << 0.1f, -0.2f, -1.0f, 1.0f;
  c.head<3>().normalize();
  const std::size_t all = model.PclPlane::countWithinDistance(c, 0.01);
  EXPECT_EQ(model.countWithinDistance(c, 0.01), all);
  EXPECT_GT(all, 0u);
  EXPECT_LT(all, some.size());
  // After the indices change back to every point, the fast count applies again.
  pcl::Indices every(500);
  for (int i = 0; i < 500; ++i)
    every[static_cast<std::size_t>(i)] = i;
  model.setIndices(every);
  EXPECT_EQ(model.countWithinDistance(c, 0.01),
            model.PclPlane::countWithinDistance(c, 0.01));
}

TEST(PlaneCount, NanThresholdCountsNothing)
{
  const float pts[8] = {0.0f, 0.0f, 1.0f, 0.0f, 0.1f, 0.0f, 1.0f, 0.0f};
  const float c[4] = {0.0f, 0.0f, 1.0f, -1.0f};
  EXPECT_EQ(edgegrasp::stages::detail::countNearPlane(pts, 2, c, 0.5), 2u);
  EXPECT_EQ(edgegrasp::stages::detail::countNearPlane(pts, 2, c, std::nan("")), 0u);
}

} // namespace
