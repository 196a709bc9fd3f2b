// Raw depth frames → organized clouds (io/depth_frame.h), the device-free half of the
// Kinect One grabber: pinhole back-projection, un-mirroring, undistortion checked
// against OpenCV's implementation of the same lens model, invalid depths, bad input.
#include <edgegrasp/io/depth_frame.h>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

using edgegrasp::filters::OrganizedXYZ;
using edgegrasp::io::DepthFrameConverter;
using edgegrasp::io::DepthLens;

namespace {

// Factory values of a real Kinect One (as libfreenect2 reports them), rounded.
DepthLens
kinectOneLens(bool distorted, bool mirrored)
{
  DepthLens l;
  l.fx = 365.456;
  l.fy = 365.456;
  l.cx = 254.878;
  l.cy = 205.395;
  if (distorted) {
    l.k1 = 0.0905474;
    l.k2 = -0.26819;
    l.k3 = 0.0950862;
    l.p1 = 0.0012; // real devices report 0; non-zero here to test the tangential terms
    l.p2 = -0.0008;
  }
  l.mirrored = mirrored;
  return l;
}

// OpenCV's projection of the ray through undistorted pixel (u, v) (delivered-image
// coordinates): the same lens model, an independent implementation.
cv::Point2d
opencvDistort(const DepthLens& l, double u, double v)
{
  const cv::Matx33d K(l.fx, 0, l.cx, 0, l.fy, l.cy, 0, 0, 1);
  const std::vector<double> dist = {l.k1, l.k2, l.p1, l.p2, l.k3};
  std::vector<cv::Point3d> ray = {{(u - l.cx) / l.fx, (v - l.cy) / l.fy, 1.0}};
  std::vector<cv::Point2d> px;
  cv::projectPoints(ray, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, dist, px);
  return px[0];
}

std::vector<float>
randomDepth(const DepthLens& l, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> d(600.0f, 4000.0f);
  std::vector<float> depth(static_cast<std::size_t>(l.width) * l.height);
  for (float& z : depth)
    z = d(rng);
  return depth;
}

} // namespace

TEST(DepthFrame, ZeroDistortionIsThePinholeBackProjection)
{
  for (const bool mirrored : {false, true}) {
    const DepthLens lens = kinectOneLens(false, mirrored);
    const DepthFrameConverter conv(lens, 0.5, 4.5);
    const std::vector<float> depth = randomDepth(lens, 7);
    OrganizedXYZ out;
    EXPECT_EQ(conv.convert(depth.data(), 512, 424, out), depth.size());
    ASSERT_EQ(out.width, 512);
    ASSERT_EQ(out.height, 424);
    const double cx = mirrored ? 511.0 - lens.cx : lens.cx;
    EXPECT_DOUBLE_EQ(conv.intrinsics().cx, cx);
    EXPECT_DOUBLE_EQ(conv.intrinsics().cy, lens.cy);
    EXPECT_DOUBLE_EQ(conv.intrinsics().fx, lens.fx);
    double worst = 0.0;
    for (int v = 0; v < 424; ++v)
      for (int u = 0; u < 512; ++u) {
        const int c = mirrored ? 511 - u : u; // the delivered image's column
        const double z = depth[static_cast<std::size_t>(v) * 512 + c] / 1000.0;
        const std::size_t i = static_cast<std::size_t>(v) * 512 + u;
        worst = std::max({worst, std::abs(out.x[i] - (u - cx) / lens.fx * z),
                          std::abs(out.y[i] - (v - lens.cy) / lens.fy * z),
                          std::abs(out.z[i] - z)});
      }
    EXPECT_LE(worst, 1e-6) << (mirrored ? "mirrored" : "direct");
  }
}

// Mirrored: a point to the camera's right (x > 0) was delivered on the image's left.
TEST(DepthFrame, MirroredFramesComeOutRightHanded)
{
  const DepthLens lens = kinectOneLens(false, true);
  const DepthFrameConverter conv(lens, 0.5, 4.5);
  std::vector<float> depth(512 * 424, 0.0f);
  depth[200 * 512 + 10] = 1000.0f; // delivered column 10: the camera's far right
  OrganizedXYZ out;
  EXPECT_EQ(conv.convert(depth.data(), 512, 424, out), 1u);
  const std::size_t i = 200 * 512 + 501;
  EXPECT_FLOAT_EQ(out.z[i], 1.0f);
  EXPECT_GT(out.x[i], 0.6f); // (501 − 256.1)/365.5 m to the right
}

// Each output pixel takes the raw pixel nearest to where OpenCV's model of the lens
// puts its ray; the raw depths are all different, so the depth names its source.
TEST(DepthFrame, UndistortionPicksThePixelOpenCvsLensModelNames)
{
  for (const bool mirrored : {false, true}) {
    const DepthLens lens = kinectOneLens(true, mirrored);
    const DepthFrameConverter conv(lens, 0.5, 4.5);
    std::vector<float> depth(512 * 424);
    for (std::size_t i = 0; i < depth.size(); ++i)
      depth[i] = 600.0f + 0.015625f * static_cast<float>(i); // exact in float
    OrganizedXYZ out;
    conv.convert(depth.data(), 512, 424, out);
    std::size_t checked = 0, outside = 0, moved = 0, ambiguous = 0;
    for (int v = 0; v < 424; ++v)
      for (int u = 0; u < 512; ++u) {
        const int c = mirrored ? 511 - u : u;
        const cv::Point2d d = opencvDistort(lens, c, v);
        const std::size_t i = static_cast<std::size_t>(v) * 512 + u;
        // Rounding within 1e-4 px of a half pixel may go either way in float vs double.
        const double fu = d.x - std::floor(d.x), fv = d.y - std::floor(d.y);
        if (std::abs(fu - 0.5) < 1e-4 || std::abs(fv - 0.5) < 1e-4) {
          ++ambiguous;
          continue;
        }
        const long iu = std::lround(d.x), iv = std::lround(d.y);
        if (iu < 0 || iu >= 512 || iv < 0 || iv >= 424) {
          EXPECT_TRUE(std::isnan(out.z[i])) << u << "," << v;
          ++outside;
          continue;
        }
        ASSERT_FALSE(std::isnan(out.z[i])) << u << "," << v;
        // Neighbouring raw depths differ by 15.6 µm: 2 µm tells them apart.
        const double expect = depth[static_cast<std::size_t>(iv) * 512 + iu] / 1000.0;
        ASSERT_NEAR(out.z[i], expect, 2e-6)
            << "pixel " << u << "," << v << ": OpenCV puts it at " << d.x << "," << d.y;
        moved += (iu != c || iv != v);
        ++checked;
      }
    EXPECT_GT(checked, 200000u);
    EXPECT_GT(outside, 0u);    // the corners look past the raw image
    EXPECT_GT(moved, 100000u); // the lens moves most pixels
    EXPECT_LT(ambiguous, 100u);
  }
}

// A tilted plane rendered through the lens (the raw image a distorting camera gives):
// undistorted, the points lie on the plane; without undistortion they do not.
TEST(DepthFrame, UndistortedPlaneIsFlat)
{
  const DepthLens lens = kinectOneLens(true, false);
  // Plane z = 1.2 + 0.4·x (m), seen by a camera at the origin.
  const auto planeDepth = [](double xn) {
    return 1.2 / (1.0 - 0.4 * xn);
  };
  const cv::Matx33d K(lens.fx, 0, lens.cx, 0, lens.fy, lens.cy, 0, 0, 1);
  const std::vector<double> dist = {lens.k1, lens.k2, lens.p1, lens.p2, lens.k3};
  std::vector<cv::Point2d> raw_px, rays;
  for (int v = 0; v < 424; ++v)
    for (int u = 0; u < 512; ++u)
      raw_px.emplace_back(u, v);
  // The ray each raw pixel sees: OpenCV's iterative inverse of the lens model.
  cv::undistortPoints(
      raw_px, rays, K, dist, cv::noArray(), cv::noArray(),
      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-12));
  std::vector<float> depth(raw_px.size());
  for (std::size_t i = 0; i < depth.size(); ++i)
    depth[i] = static_cast<float>(1000.0 * planeDepth(rays[i].x));
  const auto worstOffPlane = [&](bool undistort) {
    const DepthFrameConverter conv(lens, 0.5, 4.5, undistort);
    OrganizedXYZ out;
    conv.convert(depth.data(), 512, 424, out);
    double worst = 0.0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (std::isnan(out.z[i]))
        continue;
      // Distance to the plane 0.4x − z + 1.2 = 0.
      worst = std::max(worst, std::abs(0.4 * out.x[i] - out.z[i] + 1.2) /
                                  std::sqrt(1.0 + 0.16));
      ++n;
    }
    EXPECT_GT(n, 190000u);
    return worst;
  };
  // Nearest-pixel resampling moves a ray by at most half a pixel diagonal: on this
  // plane that is under 2 mm at the image's far side.
  const double flat = worstOffPlane(true);
  const double raw = worstOffPlane(false);
  EXPECT_LT(flat, 0.002) << "undistorted";
  EXPECT_GT(raw, 5.0 * flat) << "raw " << raw << " m vs undistorted " << flat << " m";
}

TEST(DepthFrame, InvalidAndOutOfRangeDepthsBecomeNan)
{
  const DepthLens lens = kinectOneLens(false, false);
  const DepthFrameConverter conv(lens, 0.5, 4.5);
  std::vector<float> depth(512 * 424, 1500.0f);
  const float inf = std::numeric_limits<float>::infinity();
  const float bad[] = {
      0.0f, -5.0f, std::numeric_limits<float>::quiet_NaN(), inf, -inf, 499.9f, 4500.1f};
  for (std::size_t k = 0; k < std::size(bad); ++k)
    depth[k] = bad[k];
  depth[10] = 500.0f; // the limits themselves are valid
  depth[11] = 4500.0f;
  OrganizedXYZ out;
  EXPECT_EQ(conv.convert(depth.data(), 512, 424, out), depth.size() - std::size(bad));
  for (std::size_t k = 0; k < std::size(bad); ++k) {
    EXPECT_TRUE(std::isnan(out.x[k]) && std::isnan(out.y[k]) && std::isnan(out.z[k]))
        << "raw depth " << bad[k];
  }
  EXPECT_FLOAT_EQ(out.z[10], 0.5f);
  EXPECT_FLOAT_EQ(out.z[11], 4.5f);
  // The interleaved form agrees, pcl::PointXYZ's stride of 4 floats included.
  std::vector<float> xyz(depth.size() * 4, 7.0f);
  EXPECT_EQ(conv.convertInterleaved(depth.data(), 512, 424, xyz.data(), 4),
            depth.size() - std::size(bad));
  for (std::size_t i = 0; i < depth.size(); ++i) {
    const float* p = &xyz[i * 4];
    ASSERT_TRUE((std::isnan(p[2]) && std::isnan(out.z[i])) || p[2] == out.z[i]) << i;
    ASSERT_TRUE((std::isnan(p[0]) && std::isnan(out.x[i])) || p[0] == out.x[i]) << i;
    ASSERT_EQ(p[3], 7.0f); // padding untouched
  }
}

TEST(DepthFrame, BadLensRangeOrFrameIsRefusedWithTheReason)
{
  const auto refuse = [](const DepthLens& l, double lo, double hi, const char* what) {
    try {
      DepthFrameConverter c(l, lo, hi);
      ADD_FAILURE() << "accepted: " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  DepthLens l = kinectOneLens(true, true);
  refuse(l, 0.5, 0.5, "depth range");
  refuse(l, std::nan(""), 4.5, "depth range");
  l.fx = 0.0;
  refuse(l, 0.5, 4.5, "focal length");
  l = kinectOneLens(true, true);
  l.cx = 600.0;
  refuse(l, 0.5, 4.5, "principal point");
  l = kinectOneLens(true, true);
  l.k2 = std::numeric_limits<double>::infinity();
  refuse(l, 0.5, 4.5, "distortion");
  l = kinectOneLens(true, true);
  l.width = 1;
  refuse(l, 0.5, 4.5, "lens size");

  const DepthFrameConverter conv(kinectOneLens(true, true), 0.5, 4.5);
  std::vector<float> depth(640 * 480, 1000.0f);
  OrganizedXYZ out;
  EXPECT_THROW(conv.convert(depth.data(), 640, 480, out), std::invalid_argument);
  EXPECT_THROW(conv.convert(nullptr, 512, 424, out), std::invalid_argument);
  EXPECT_THROW(conv.convertInterleaved(depth.data(), 512, 424, nullptr, 4),
               std::invalid_argument);
  EXPECT_THROW(conv.convertInterleaved(depth.data(), 512, 424, depth.data(), 2),
               std::invalid_argument);
}
