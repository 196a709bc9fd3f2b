#include <edgegrasp/camera.h>

#include <cmath>
#include <sstream>

namespace edgegrasp {

CameraIntrinsics
CameraIntrinsics::kinectV1()
{
  return CameraIntrinsics{640, 480, 525.0, 525.0, 319.5, 239.5};
}

CameraIntrinsics
CameraIntrinsics::kinectOne()
{
  return CameraIntrinsics{512, 424, 365.5, 365.5, 255.5, 211.5};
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
  const std::string bad = k.validate();
  if (!bad.empty()) {
    error = "recovered intrinsics are not plausible: " + bad;
    return false;
  }
  return true;
}

} // namespace edgegrasp
