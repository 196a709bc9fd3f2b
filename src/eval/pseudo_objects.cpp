#include <edgegrasp/eval/pseudo_objects.h>
#include <edgegrasp/planner_stages.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace edgegrasp {
namespace eval {

namespace {

// Percentile of v (0..1), v copied.
double
percentile(std::vector<double> v, double q)
{
  if (v.empty())
    return 0.0;
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

} // namespace

PseudoObjects
pseudoObjects(const filters::OrganizedXYZ& xyz, const SceneParams& scene,
              const PseudoObjectParams& p)
{
  PseudoObjects out;
  const std::size_t n = xyz.size();
  out.labels.assign(n, 0);
  const stages::SupportPlane plane = stages::findSupportPlane(xyz, scene);
  if (!plane.found) {
    out.why = "no support plane found";
    return out;
  }
  out.support_found = true;
  // Two axes in the plane, for its extent.
  const Eigen::Vector3d nrm = plane.normal;
  Eigen::Vector3d a = nrm.unitOrthogonal(), b = nrm.cross(a);
  std::vector<double> d(n, NAN);
  std::vector<double> ta, tb;
  for (std::size_t i = 0; i < n; ++i) {
    if (!xyz.finite(i))
      continue;
    const Eigen::Vector3d q(xyz.x[i], xyz.y[i], xyz.z[i]);
    d[i] = plane.distance(q);
    if (std::fabs(d[i]) <= stages::supportTolerance(q, scene)) {
      out.labels[i] = 1;
      ta.push_back(a.dot(q));
      tb.push_back(b.dot(q));
    }
  }
  // The support's extent in the plane, robustly (1st to 99th percentile).
  const double a0 = percentile(ta, 0.01) - p.extent_margin_m,
               a1 = percentile(ta, 0.99) + p.extent_margin_m,
               b0 = percentile(tb, 0.01) - p.extent_margin_m,
               b1 = percentile(tb, 0.99) + p.extent_margin_m;
  const auto candidate = [&](std::size_t i) {
    return std::isfinite(d[i]) && d[i] > p.min_height_m && d[i] < p.max_height_m;
  };
  // Connected regions of candidates, 4-neighbours without a depth jump.
  std::vector<int> comp(n, -1);
  std::vector<std::size_t> stack, members;
  int next_label = 0;
  const int w = xyz.width, h = xyz.height;
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (comp[seed] >= 0 || !candidate(seed))
      continue;
    const int id = static_cast<int>(seed); // provisional: the seed's index
    members.clear();
    stack.assign(1, seed);
    comp[seed] = id;
    double lowest = d[seed];
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      members.push_back(i);
      lowest = std::min(lowest, d[i]);
      sum += Eigen::Vector3d(xyz.x[i], xyz.y[i], xyz.z[i]);
      const int u = static_cast<int>(i % w), v = static_cast<int>(i / w);
      const int du[4] = {1, -1, 0, 0}, dv[4] = {0, 0, 1, -1};
      for (int k = 0; k < 4; ++k) {
        const int uu = u + du[k], vv = v + dv[k];
        if (uu < 0 || vv < 0 || uu >= w || vv >= h)
          continue;
        const std::size_t j = static_cast<std::size_t>(vv) * w + uu;
        if (comp[j] >= 0 || !candidate(j) ||
            std::fabs(xyz.z[j] - xyz.z[i]) > p.jump_ratio * xyz.z[i])
          continue;
        comp[j] = id;
        stack.push_back(j);
      }
    }
    // Regions near the plane's bottom of the region (any point within touch_m) stand on
    // it; their centre must project inside the support's extent.
    const Eigen::Vector3d c = sum / static_cast<double>(members.size());
    const bool inside =
        a.dot(c) >= a0 && a.dot(c) <= a1 && b.dot(c) >= b0 && b.dot(c) <= b1;
    if (static_cast<int>(members.size()) < p.min_pixels || lowest > p.touch_m ||
        !inside)
      continue;
    const std::uint32_t label = static_cast<std::uint32_t>(10 * (next_label + 2));
    ++next_label;
    for (const std::size_t i : members)
      out.labels[i] = label;
  }
  out.regions = next_label;
  return out;
}

} // namespace eval
} // namespace edgegrasp
