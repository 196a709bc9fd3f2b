#include <edgegrasp/io/depth_frame.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace edgegrasp {
namespace io {

std::string
DepthLens::validate() const
{
  std::ostringstream s;
  if (width < 3 || height < 3 || width > 16384 || height > 16384)
    s << "lens size " << width << "x" << height << ": expected 3..16384 each";
  else if (!(std::isfinite(fx) && fx > 1.0 && std::isfinite(fy) && fy > 1.0))
    s << "lens focal length fx " << fx << ", fy " << fy << ": expected finite > 1 px";
  else if (!(std::isfinite(cx) && std::isfinite(cy) && cx >= 0 && cx <= width - 1 &&
             cy >= 0 && cy <= height - 1))
    s << "lens principal point (" << cx << ", " << cy << "): expected inside the "
      << width << "x" << height << " image";
  else if (!(std::isfinite(k1) && std::isfinite(k2) && std::isfinite(k3) &&
             std::isfinite(p1) && std::isfinite(p2)))
    s << "lens distortion k1 " << k1 << ", k2 " << k2 << ", k3 " << k3 << ", p1 " << p1
      << ", p2 " << p2 << ": expected finite numbers";
  return s.str();
}

void
DepthLens::distort(double u, double v, double& ud, double& vd) const
{
  const double x = (u - cx) / fx, y = (v - cy) / fy;
  const double x2 = x * x, y2 = y * y, r2 = x2 + y2, xy2 = 2.0 * x * y;
  const double kr = 1.0 + ((k3 * r2 + k2) * r2 + k1) * r2;
  ud = fx * (x * kr + p1 * xy2 + p2 * (r2 + 2.0 * x2)) + cx;
  vd = fy * (y * kr + p1 * (r2 + 2.0 * y2) + p2 * xy2) + cy;
}

DepthFrameConverter::DepthFrameConverter(const DepthLens& lens, double min_depth_m,
                                         double max_depth_m, bool undistort)
: lens_(lens)
{
  const std::string bad = lens.validate();
  if (!bad.empty())
    throw std::invalid_argument(bad);
  if (!(std::isfinite(min_depth_m) && std::isfinite(max_depth_m) && min_depth_m >= 0 &&
        max_depth_m > min_depth_m))
    throw std::invalid_argument("depth range [" + std::to_string(min_depth_m) + ", " +
                                std::to_string(max_depth_m) +
                                "] m: expected 0 <= min < max");
  min_mm_ = static_cast<float>(min_depth_m * 1000.0);
  max_mm_ = static_cast<float>(max_depth_m * 1000.0);
  const int w = lens.width, h = lens.height;
  intrinsics_.width = w;
  intrinsics_.height = h;
  intrinsics_.fx = lens.fx;
  intrinsics_.fy = lens.fy;
  intrinsics_.cx = lens.mirrored ? (w - 1) - lens.cx : lens.cx;
  intrinsics_.cy = lens.cy;

  source_.assign(static_cast<std::size_t>(w) * h, -1);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const int c = lens.mirrored ? (w - 1) - u : u; // column in the delivered image
      double ud = c, vd = v;
      if (undistort)
        lens.distort(c, v, ud, vd);
      const double iu = std::floor(ud + 0.5), iv = std::floor(vd + 0.5);
      if (iu >= 0 && iu < w && iv >= 0 && iv < h)
        source_[static_cast<std::size_t>(v) * w + u] =
            static_cast<std::int32_t>(iv) * w + static_cast<std::int32_t>(iu);
    }
  ray_x_.resize(static_cast<std::size_t>(w));
  ray_y_.resize(static_cast<std::size_t>(h));
  for (int u = 0; u < w; ++u)
    ray_x_[u] = static_cast<float>((u - intrinsics_.cx) / intrinsics_.fx);
  for (int v = 0; v < h; ++v)
    ray_y_[v] = static_cast<float>((v - intrinsics_.cy) / intrinsics_.fy);
}

namespace {

void
checkFrame(const DepthLens& lens, const float* depth_mm, std::size_t width,
           std::size_t height)
{
  if (width != static_cast<std::size_t>(lens.width) ||
      height != static_cast<std::size_t>(lens.height))
    throw std::invalid_argument("depth frame is " + std::to_string(width) + "x" +
                                std::to_string(height) + ", the lens is " +
                                std::to_string(lens.width) + "x" +
                                std::to_string(lens.height));
  if (!depth_mm)
    throw std::invalid_argument("depth frame has no data");
}

} // namespace

template <typename Sink>
std::size_t
DepthFrameConverter::run(const float* depth_mm, std::size_t width, std::size_t height,
                         Sink&& sink) const
{
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::size_t valid = 0, i = 0;
  for (std::size_t v = 0; v < height; ++v)
    for (std::size_t u = 0; u < width; ++u, ++i) {
      const std::int32_t s = source_[i];
      const float d = s >= 0 ? depth_mm[s] : nan;
      // The comparisons are false for NaN, so NaN, ±inf, 0 and negatives all fail here.
      if (d >= min_mm_ && d <= max_mm_ && d > 0.0f) {
        const float z = d * 0.001f;
        sink(i, ray_x_[u] * z, ray_y_[v] * z, z);
        ++valid;
      }
      else
        sink(i, nan, nan, nan);
    }
  return valid;
}

std::size_t
DepthFrameConverter::convert(const float* depth_mm, std::size_t width,
                             std::size_t height, filters::OrganizedXYZ& out) const
{
  checkFrame(lens_, depth_mm, width, height);
  out.width = lens_.width;
  out.height = lens_.height;
  out.x.resize(out.size());
  out.y.resize(out.size());
  out.z.resize(out.size());
  return run(depth_mm, width, height, [&out](std::size_t i, float x, float y, float z) {
    out.x[i] = x;
    out.y[i] = y;
    out.z[i] = z;
  });
}

std::size_t
DepthFrameConverter::convertInterleaved(const float* depth_mm, std::size_t width,
                                        std::size_t height, float* xyz,
                                        std::size_t stride) const
{
  if (!xyz || stride < 3)
    throw std::invalid_argument("interleaved output needs a buffer and a stride >= 3");
  checkFrame(lens_, depth_mm, width, height);
  return run(depth_mm, width, height,
             [xyz, stride](std::size_t i, float x, float y, float z) {
               float* p = xyz + i * stride;
               p[0] = x;
               p[1] = y;
               p[2] = z;
             });
}

} // namespace io
} // namespace edgegrasp
