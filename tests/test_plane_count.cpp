// The planner's vectorized counts against the code they replace, point for point:
// RANSAC's inlier count (plane_count.cpp) against PCL's, and the collision test's box
// count (box_count.cpp) against Eigen's transform, boundaries included; and its inline
// rounding of pixel coordinates against std::lround.
#include "../src/core/planner/box_frame.h"
#include "../src/core/planner/frame_access.h"
#include "../src/core/planner/plane_count.h"
#include "../src/core/planner/plane_ransac.h"

#include <Eigen/Geometry>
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

// Plane t of a test: unit normals near randomCloud's plane (even t), arbitrary
// unnormalized ones (odd t).
Eigen::VectorXf
randomPlane(std::mt19937& rng, int t)
{
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  Eigen::VectorXf c(4);
  if (t % 2)
    c << u(rng), u(rng), u(rng), u(rng);
  else {
    Eigen::Vector3f nrm(0.1f + 0.05f * u(rng), -0.2f + 0.05f * u(rng), -1.0f);
    nrm.normalize();
    c << nrm[0], nrm[1], nrm[2], 1.0f + 0.01f * u(rng);
  }
  return c;
}

// q's signed distance to plane c, rounded as PCL's count rounds it.
float
pclDistance(const Eigen::VectorXf& c, const pcl::PointXYZ& q)
{
  return (c[0] * q.x + c[2] * q.z) + (c[1] * q.y + c[3]);
}

TEST(PlaneCount, VectorizedCountIsPclsCountForEveryPlaneAndThreshold)
{
  std::mt19937 rng(7);
  for (const std::size_t n : {1u, 3u, 7u, 8u, 9u, 31u, 1000u, 4099u}) {
    const auto cloud = randomCloud(rng, n);
    QuietPlaneModel model(cloud);
    for (int t = 0; t < 60; ++t) {
      const Eigen::VectorXf c = randomPlane(rng, t);
      // Thresholds at exact point distances (the boundary: strictly below counts),
      // between floats, and plain ones.
      const float d = pclDistance(c, (*cloud)[static_cast<std::size_t>(t) % n]);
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

// A model whose selection's distances can be read.
class SeenPlaneModel : public QuietPlaneModel {
public:
  using QuietPlaneModel::QuietPlaneModel;
  const std::vector<double>&
  distances() const
  {
    return error_sqr_dists_;
  }
};

TEST(PlaneCount, VectorizedSelectionIsPclsSelectionForEveryPlaneAndThreshold)
{
  std::mt19937 rng(5);
  std::size_t selected = 0;
  for (const std::size_t n : {1u, 3u, 8u, 9u, 31u, 1000u, 4099u}) {
    const auto cloud = randomCloud(rng, n);
    SeenPlaneModel ours(cloud), pcls(cloud);
    for (int t = 0; t < 40; ++t) {
      const Eigen::VectorXf c = randomPlane(rng, t);
      const float d = pclDistance(c, (*cloud)[static_cast<std::size_t>(t) % n]);
      for (const double thr :
           {0.0, 0.004, 0.02, 1.0, static_cast<double>(std::fabs(d)),
            std::nextafter(static_cast<double>(std::fabs(d)), 1.0),
            std::nextafter(static_cast<double>(std::fabs(d)), 0.0), std::nan("")}) {
        pcl::Indices a{42}, b{42}; // both cleared first
        ours.selectWithinDistance(c, thr, a);
        pcls.PclPlane::selectWithinDistance(c, thr, b);
        ASSERT_EQ(a, b) << "n " << n << " plane " << t << " threshold " << thr;
        ASSERT_EQ(ours.distances(), pcls.distances()) << "n " << n << " plane " << t;
        selected += a.size();
      }
    }
  }
  EXPECT_GT(selected, 1000u); // planes through the cloud, not only misses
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
  // Indices set again to every point: a vector of the caller's, so PCL's count still
  // runs, and still agrees.
  pcl::Indices every(500);
  for (int i = 0; i < 500; ++i)
    every[static_cast<std::size_t>(i)] = i;
  model.setIndices(every);
  EXPECT_EQ(model.countWithinDistance(c, 0.01),
            model.PclPlane::countWithinDistance(c, 0.01));
}

TEST(PlaneCount, ANewCloudUnderTheOldIndicesUsesPclsCount)
{
  std::mt19937 rng(13);
  QuietPlaneModel model(randomCloud(rng, 100));
  Eigen::VectorXf c(4);
  c << 0.1f, -0.2f, -1.0f, 1.0f;
  c.head<3>().normalize();
  EXPECT_EQ(model.countWithinDistance(c, 0.01),
            model.PclPlane::countWithinDistance(c, 0.01));
  // PCL keeps the 100 indices when the cloud is replaced: the count covers those.
  model.setInputCloud(randomCloud(rng, 200));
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

TEST(BoxCount, VectorizedCountIsEigensTransformForEveryPoint)
{
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<float> uf(-0.3f, 0.3f), depth(0.4f, 1.2f);
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(3.0 * u(rng),
                          Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized())
            .toRotationMatrix();
    const Eigen::Vector3d origin(0.1 * u(rng), 0.1 * u(rng), 0.8 + 0.1 * u(rng));
    const Eigen::Vector3d c(0.02 * u(rng), 0.05 * u(rng), 0.03 * u(rng));
    Eigen::Vector3d h(0.01 + 0.05 * std::fabs(u(rng)), 0.01 + 0.05 * std::fabs(u(rng)),
                      0.01 + 0.05 * std::fabs(u(rng)));
    const int n = 1 + trial % 67;
    std::vector<float> x(n), y(n), z(n);
    for (int i = 0; i < n; ++i) {
      x[i] = uf(rng);
      y[i] = uf(rng);
      z[i] = depth(rng);
    }
    x[0] = trial % 3 ? x[0] : std::nanf(""); // missing points count as outside
    const Eigen::Matrix3d Rt = R.transpose();
    auto local = [&](int i) {
      return Eigen::Vector3d(Rt * (Eigen::Vector3d(x[i], y[i], z[i]) - origin) - c);
    };
    // Put one point exactly on a face, inside on the other axes: it is inside, since
    // the test is |l| <= half, only when l is rounded as Eigen rounds it.
    const int on = n - 1;
    if (std::isfinite(x[on]))
      for (int a = 0; a < 3; ++a)
        h[a] = std::fabs(local(on)[a]) + (a == trial % 3 ? 0.0 : 0.01);
    int expected = 0;
    for (int i = 0; i < n; ++i) {
      if (!(std::isfinite(x[i]) && std::isfinite(y[i]) && std::isfinite(z[i])))
        continue;
      const Eigen::Vector3d l = local(i);
      expected += std::fabs(l.x()) <= h.x() && std::fabs(l.y()) <= h.y() &&
                  std::fabs(l.z()) <= h.z();
    }
    const edgegrasp::stages::detail::BoxInFrame box =
        edgegrasp::stages::detail::boxInFrame(Rt, origin, c, h);
    ASSERT_EQ(
        edgegrasp::stages::detail::countInBox(x.data(), y.data(), z.data(), n, box),
        expected)
        << "trial " << trial;
  }
}

// The beneath check's prism test (flagInPadPrism) against the Eigen expressions it
// replaces in pointsAbovePad, point for point, with points placed on the faces.
TEST(BoxCount, PadPrismFlagsAreEigensTestsForEveryPoint)
{
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<float> uf(-0.3f, 0.3f), depth(0.4f, 1.2f);
  int flagged = 0, on_face = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Eigen::Matrix3d Rt =
        Eigen::AngleAxisd(3.0 * u(rng),
                          Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized())
            .toRotationMatrix()
            .transpose();
    const Eigen::Vector3d shift(0.1 * u(rng), 0.1 * u(rng), 0.8 + 0.1 * u(rng));
    const Eigen::Vector3d up =
        Eigen::Vector3d(0.3 * u(rng), 0.5 + 0.5 * std::fabs(u(rng)), 0.3 * u(rng))
            .normalized();
    const int side = trial % 2 ? 1 : -1;
    const double search = 0.2 + 0.3 * std::fabs(u(rng));
    const int n = 2 + trial % 67;
    std::vector<float> x(n), y(n), z(n);
    for (int i = 0; i < n; ++i) {
      x[i] = uf(rng);
      y[i] = uf(rng);
      z[i] = depth(rng);
    }
    x[0] = trial % 3 ? x[0] : std::nanf(""); // a point without depth is never flagged
    auto P = [&](int i) {
      return Eigen::Vector3d(x[i], y[i], z[i]);
    };
    // Half extents around the points, and one point on a face (the boundary, where the
    // rounding decides).
    Eigen::Vector3d h(0.2 + 0.3 * std::fabs(u(rng)), 0.0,
                      0.2 + 0.3 * std::fabs(u(rng)));
    h.y() = std::max(0.0, side * (Rt.row(1).dot(P(n - 1)) - shift.y()) - 0.02);
    const int on = n - 1;
    const double ly_on = Rt.row(1).dot(P(on)) - shift.y();
    const double ty_on = (ly_on - side * h.y()) / up.y();
    if (trial % 4 == 1)
      h.x() = std::abs(Rt.row(0).dot(P(on)) - shift.x() - ty_on * up.x());
    if (trial % 4 == 2)
      h.z() = std::abs(Rt.row(2).dot(P(on)) - shift.z() - ty_on * up.z());
    if (trial % 4 == 3)
      h.y() = side * ly_on; // side·ly > h.y fails exactly there
    const edgegrasp::stages::detail::PadPrism prism =
        edgegrasp::stages::detail::padPrism(Rt, shift, h, up, side, search);
    std::vector<unsigned char> flags(n, 7);
    const int count = edgegrasp::stages::detail::flagInPadPrism(
        x.data(), y.data(), z.data(), n, prism, flags.data());
    int expected = 0;
    for (int i = 0; i < n; ++i) {
      const double ly = Rt.row(1).dot(P(i)) - shift.y();
      const double ty = (ly - side * h.y()) * prism.inv_up_y;
      const bool in =
          side * ly > h.y() && ty > 0 && ty <= search &&
          std::abs(Rt.row(0).dot(P(i)) - shift.x() - ty * up.x()) <= h.x() &&
          std::abs(Rt.row(2).dot(P(i)) - shift.z() - ty * up.z()) <= h.z();
      ASSERT_EQ(flags[i], in ? 1 : 0) << "trial " << trial << " point " << i;
      expected += in;
      on_face += in && i == on && (trial % 4 == 1 || trial % 4 == 2);
    }
    ASSERT_EQ(count, expected) << "trial " << trial;
    flagged += count;
  }
  EXPECT_GT(flagged, 300); // prisms that hold points, not only misses
  EXPECT_GT(on_face, 20);  // and points exactly on a face, flagged
}

// The collision test's one call per box: the rows' countInBox counts summed, up to
// the row where the sum reaches stop_at, on rows of a wider frame (its stride).
TEST(BoxCount, RowsCountIsTheSumOfTheRowCountsUpToTheStop)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<float> uf(-0.3f, 0.3f), depth(0.6f, 1.0f);
  const int w = 41, h = 13;
  std::vector<float> x(w * h), y(w * h), z(w * h);
  for (int i = 0; i < w * h; ++i) {
    x[i] = uf(rng);
    y[i] = uf(rng);
    z[i] = i % 17 ? depth(rng) : std::nanf("");
  }
  int stopped = 0, full = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Eigen::Matrix3d Rt =
        Eigen::AngleAxisd(3.0 * u(rng),
                          Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized())
            .toRotationMatrix()
            .transpose();
    const Eigen::Vector3d origin(0.05 * u(rng), 0.05 * u(rng), 0.8);
    const Eigen::Vector3d c(0.05 * u(rng), 0.05 * u(rng), 0.05 * u(rng));
    const Eigen::Vector3d half(0.05 + 0.2 * std::fabs(u(rng)),
                               0.05 + 0.2 * std::fabs(u(rng)),
                               0.05 + 0.2 * std::fabs(u(rng)));
    const edgegrasp::stages::detail::BoxInFrame box =
        edgegrasp::stages::detail::boxInFrame(Rt, origin, c, half);
    const int v0 = static_cast<int>(rng() % h), u0 = static_cast<int>(rng() % w);
    const int rows = static_cast<int>(rng() % (h - v0 + 1)); // 0 rows too
    const int cols = 1 + static_cast<int>(rng() % (w - u0));
    const int stop_at = 1 + static_cast<int>(rng() % 12);
    int expected = 0;
    for (int r = 0; r < rows && expected < stop_at; ++r) {
      const std::size_t i = static_cast<std::size_t>(v0 + r) * w + u0;
      expected += edgegrasp::stages::detail::countInBox(&x[i], &y[i], &z[i], cols, box);
    }
    (expected >= stop_at ? stopped : full) += 1;
    const std::size_t i0 = static_cast<std::size_t>(v0) * w + u0;
    ASSERT_EQ(edgegrasp::stages::detail::countInBoxRows(&x[i0], &y[i0], &z[i0], w, rows,
                                                        cols, box, stop_at),
              expected)
        << "trial " << trial;
  }
  // Both endings happen: the stop and every row counted.
  EXPECT_GT(stopped, 50);
  EXPECT_GT(full, 50);
}

// roundPx (the planner's inline std::lround) against std::lround: every half-way
// value between -3000 and 3000 and its float and double neighbours, random
// coordinates, signed zeros and values beyond 2^22 (lround's own).
TEST(RoundPx, IsLroundForPixelCoordinates)
{
  using edgegrasp::stages::detail::roundPx;
  auto check = [](auto x) {
    ASSERT_EQ(roundPx(x), static_cast<int>(std::lround(x))) << std::hexfloat << x;
  };
  for (int k = -3000; k <= 3000; ++k) {
    const float hf = static_cast<float>(k) + 0.5f;
    const double hd = static_cast<double>(k) + 0.5;
    for (const float f : {hf, std::nextafter(hf, 1e9f), std::nextafter(hf, -1e9f),
                          static_cast<float>(k)})
      check(f);
    for (const double d : {hd, std::nextafter(hd, 1e9), std::nextafter(hd, -1e9)})
      check(d);
  }
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> small(-2000.0, 2000.0), large(-3e7, 3e7);
  for (int i = 0; i < 200000; ++i) {
    check(static_cast<float>(small(rng)));
    check(small(rng));
    check(static_cast<float>(large(rng)));
    check(large(rng));
  }
  for (const float f : {0.0f, -0.0f, 0.49999997f, -0.49999997f, 4194303.5f, 4194304.5f})
    check(f);
}

} // namespace
