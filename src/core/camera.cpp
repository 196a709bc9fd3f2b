#include <edgegrasp/camera.h>
#include <edgegrasp/filters/detail/simd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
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

// The pixels of one row that estimateIntrinsics uses (x, y and z finite, z > 0) and
// their rays x/z, y/z, each computed as the float division it always was. Every pixel
// is divided and the unused ones masked after (a conditional division would not
// vectorize): x·0 is 0 exactly when x is finite.
EDGEGRASP_ROW_KERNEL void
raysOfRow(const float* __restrict x, const float* __restrict y,
          const float* __restrict z, int w, std::uint8_t* __restrict ok,
          float* __restrict rx, float* __restrict ry)
{
  for (int u = 0; u < w; ++u) {
    ok[u] = static_cast<std::uint8_t>((x[u] * 0.0f == 0.0f) & (y[u] * 0.0f == 0.0f) &
                                      (z[u] * 0.0f == 0.0f) & (z[u] > 0.0f));
    rx[u] = x[u] / z[u];
    ry[u] = y[u] / z[u];
  }
}

struct Residuals {
  double fx, fy, cx, cy, v;
};

// du² + dv² of one row's pixels against intrinsics k (du = fx·x/z + cx − u, in
// doubles, in that order) for every pixel: those raysOfRow did not mark hold garbage.
EDGEGRASP_ROW_KERNEL void
residualsOfRow(const float* __restrict x, const float* __restrict y,
               const float* __restrict z, int w, Residuals k, double* __restrict sq)
{
  for (int u = 0; u < w; ++u) {
    const double du = k.fx * x[u] / z[u] + k.cx - u;
    const double dv = k.fy * y[u] / z[u] + k.cy - k.v;
    sq[u] = du * du + dv * dv;
  }
}
} // namespace

double
profileMedianResidualPx(const filters::OrganizedXYZ& xyz, const CameraIntrinsics& k,
                        std::size_t& points)
{
  // The squared residuals: the root is monotonic, so the root of their median is the
  // median of the roots, bit for bit, with one root instead of a root per point.
  std::vector<double> r;
  const int step = std::max(1, std::min(xyz.width, xyz.height) / 60);
  r.reserve(static_cast<std::size_t>((xyz.width + step - 1) / step) *
            static_cast<std::size_t>((xyz.height + step - 1) / step));
  for (int v = 0; v < xyz.height; v += step)
    for (int u = 0; u < xyz.width; u += step) {
      const std::size_t i = static_cast<std::size_t>(v) * xyz.width + u;
      if (!xyz.finite(i) || !(xyz.z[i] > 0.0f))
        continue;
      const double du = k.fx * xyz.x[i] / xyz.z[i] + k.cx - u;
      const double dv = k.fy * xyz.y[i] / xyz.z[i] + k.cy - v;
      r.push_back(du * du + dv * dv);
    }
  points = r.size();
  if (r.empty())
    return 0.0;
  std::nth_element(r.begin(), r.begin() + static_cast<long>(r.size() / 2), r.end());
  return std::sqrt(r[r.size() / 2]);
}

double
frameFocalPx(const filters::OrganizedXYZ& xyz, const CameraIntrinsics* camera)
{
  if (camera)
    return camera->fx;
  IntrinsicsFit fit;
  std::string error;
  return estimateIntrinsics(xyz, fit, error) ? fit.intrinsics.fx : 0.0;
}

bool
estimateIntrinsics(const filters::OrganizedXYZ& xyz, IntrinsicsFit& fit,
                   std::string& error)
{
  fit = IntrinsicsFit{};
  const int w = xyz.width;
  std::vector<std::uint8_t> ok(xyz.size()); // the pixels used, for both passes
  std::vector<float> rx_row(static_cast<std::size_t>(w)), ry_row(rx_row.size());
  std::vector<double> sq_row(rx_row.size());
  // n, Σu and Σv are sums of integers far below 2^53, so integer sums give the same
  // doubles; the other sums run in pixel order, as they always did.
  std::uint64_t n_int = 0, su_int = 0, sv_int = 0;
  double sxx = 0, sx = 0, sxu = 0, syy = 0, sy = 0, syv = 0;
  for (int v = 0; v < xyz.height; ++v) {
    const std::size_t row = static_cast<std::size_t>(v) * w;
    std::uint8_t* row_ok = ok.data() + row;
    raysOfRow(xyz.x.data() + row, xyz.y.data() + row, xyz.z.data() + row, w, row_ok,
              rx_row.data(), ry_row.data());
    std::uint64_t row_n = 0;
    for (int u = 0; u < w; ++u) {
      if (!row_ok[u])
        continue;
      const double rx = rx_row[static_cast<std::size_t>(u)];
      const double ry = ry_row[static_cast<std::size_t>(u)];
      ++row_n;
      su_int += static_cast<std::uint64_t>(u);
      sxx += rx * rx;
      sx += rx;
      sxu += rx * u;
      syy += ry * ry;
      sy += ry;
      syv += ry * v;
    }
    n_int += row_n;
    sv_int += row_n * static_cast<std::uint64_t>(v);
  }
  const double n = static_cast<double>(n_int), su = static_cast<double>(su_int),
               sv = static_cast<double>(sv_int);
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
  for (int v = 0; v < xyz.height; ++v) {
    const std::size_t row = static_cast<std::size_t>(v) * w;
    const Residuals r{k.fx, k.fy, k.cx, k.cy, static_cast<double>(v)};
    residualsOfRow(xyz.x.data() + row, xyz.y.data() + row, xyz.z.data() + row, w, r,
                   sq_row.data());
    const std::uint8_t* row_ok = ok.data() + row;
    for (int u = 0; u < w; ++u)
      if (row_ok[u])
        ss += sq_row[static_cast<std::size_t>(u)];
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
