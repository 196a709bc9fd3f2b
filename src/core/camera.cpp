#include <edgegrasp/camera.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

namespace edgegrasp {

CameraIntrinsics
CameraIntrinsics::kinectV1()
{
  CameraIntrinsics k;
  k.width = 640;
  k.height = 480;
  k.fx = k.fy = 525.0;
  k.cx = 319.5;
  k.cy = 239.5;
  return k;
}

CameraIntrinsics
CameraIntrinsics::kinectOne()
{
  CameraIntrinsics k;
  k.width = 512;
  k.height = 424;
  k.fx = k.fy = 365.5;
  k.cx = 255.5;
  k.cy = 211.5;
  return k;
}

std::string
CameraIntrinsics::validate() const
{
  std::ostringstream s;
  if (width < 3 || width > 16384)
    s << "camera width must be in [3, 16384] px, got " << width;
  else if (height < 3 || height > 16384)
    s << "camera height must be in [3, 16384] px, got " << height;
  else if (!(fx > 0.0 && std::isfinite(fx)))
    s << "camera fx must be a finite focal length > 0 px, got " << fx;
  else if (!(fy > 0.0 && std::isfinite(fy)))
    s << "camera fy must be a finite focal length > 0 px, got " << fy;
  else if (!std::isfinite(cx) || !std::isfinite(cy))
    s << "camera cx/cy must be finite";
  else if (!(depth_unit_m > 0 && depth_unit_m <= 0.1))
    s << "camera depth_unit_m must be in (0, 0.1] m, got " << depth_unit_m;
  else if (cx < 0 || cx > width || cy < 0 || cy > height)
    s << "camera principal point (cx " << cx << ", cy " << cy << ") lies outside the "
      << width << " x " << height << " image";
  else if (fx / fy < 0.75 || fx / fy > 1.0 / 0.75)
    s << "camera fx / fy is " << fx / fy << " (fx " << fx << ", fy " << fy
      << "); a depth camera's pixels are close to square (0.75 to 1.33)";
  else
    s << sensor.validate();
  return s.str();
}

namespace {
// Least squares of  a = f·r + c  over pairs (r, a); false when r does not vary.
bool
fitLine(double srr, double sr, double sa, double sra, double n, double& f, double& c)
{
  const double det = n * srr - sr * sr;
  if (!(std::fabs(det) > 1e-12 * n * n))
    return false;
  f = (n * sra - sr * sa) / det;
  c = (sa - f * sr) / n;
  return true;
}
} // namespace

double
profileMedianResidualPx(const filters::OrganizedXYZ& xyz, const CameraIntrinsics& k,
                        std::size_t& points)
{
  std::vector<double> r;
  const int step = std::max(1, std::min(xyz.width, xyz.height) / 60);
  for (int v = 0; v < xyz.height; v += step)
    for (int u = 0; u < xyz.width; u += step) {
      const std::size_t i = static_cast<std::size_t>(v) * xyz.width + u;
      if (!xyz.finite(i) || !(xyz.z[i] > 0.0f))
        continue;
      const double du = k.fx * xyz.x[i] / xyz.z[i] + k.cx - u;
      const double dv = k.fy * xyz.y[i] / xyz.z[i] + k.cy - v;
      r.push_back(std::sqrt(du * du + dv * dv));
    }
  points = r.size();
  if (r.empty())
    return 0.0;
  std::nth_element(r.begin(), r.begin() + static_cast<long>(r.size() / 2), r.end());
  return r[r.size() / 2];
}

bool
estimateIntrinsics(const filters::OrganizedXYZ& xyz, IntrinsicsFit& fit,
                   std::string& error)
{
  fit = IntrinsicsFit{};
  double n = 0, sxx = 0, sx = 0, su = 0, sxu = 0, syy = 0, sy = 0, sv = 0, syv = 0;
  for (int v = 0; v < xyz.height; ++v)
    for (int u = 0; u < xyz.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * xyz.width + u;
      if (!xyz.finite(i) || !(xyz.z[i] > 0.0f))
        continue;
      const double rx = xyz.x[i] / xyz.z[i], ry = xyz.y[i] / xyz.z[i];
      n += 1;
      sxx += rx * rx;
      sx += rx;
      su += u;
      sxu += rx * u;
      syy += ry * ry;
      sy += ry;
      sv += v;
      syv += ry * v;
    }
  if (n < 16) {
    error = "cannot recover intrinsics: fewer than 16 valid points";
    return false;
  }
  CameraIntrinsics k;
  k.width = xyz.width;
  k.height = xyz.height;
  if (!fitLine(sxx, sx, su, sxu, n, k.fx, k.cx) ||
      !fitLine(syy, sy, sv, syv, n, k.fy, k.cy)) {
    error =
        "cannot recover intrinsics: valid points do not spread over rows and columns";
    return false;
  }
  double ss = 0;
  for (int v = 0; v < xyz.height; ++v)
    for (int u = 0; u < xyz.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * xyz.width + u;
      if (!xyz.finite(i) || !(xyz.z[i] > 0.0f))
        continue;
      const double du = k.fx * xyz.x[i] / xyz.z[i] + k.cx - u;
      const double dv = k.fy * xyz.y[i] / xyz.z[i] + k.cy - v;
      ss += du * du + dv * dv;
    }
  fit.intrinsics = k;
  fit.rms_px = std::sqrt(ss / n);
  fit.points_used = static_cast<std::size_t>(n);
  if (!(fit.rms_px <= kMaxIntrinsicsRmsPx)) {
    std::ostringstream e;
    e << "cannot recover intrinsics: the points do not follow one pinhole camera (rms "
      << fit.rms_px << " px over " << fit.points_used << " points, at most "
      << kMaxIntrinsicsRmsPx << " accepted); give a camera profile";
    error = e.str();
    return false;
  }
  const std::string bad = k.validate();
  if (!bad.empty()) {
    error = "recovered intrinsics are not plausible: " + bad;
    return false;
  }
  return true;
}

} // namespace edgegrasp
