// The scene around the objects: the support plane (PCL's SAC plane model on a grid
// sample of the frame) and the workspace limits.
#include "plane_ransac.h"

#include <edgegrasp/planner_stages.h>

#include <cmath>

namespace edgegrasp {
namespace stages {

double
supportTolerance(const Eigen::Vector3d& p, const SceneParams& params)
{
  return std::max(params.support_min_distance_m,
                  params.support_distance_m * p.z() * p.z());
}

SupportPlane
findSupportPlane(const filters::OrganizedXYZ& xyz, const SceneParams& params)
{
  SupportPlane out;
  if (!params.support_plane)
    return out;
  pcl::PointCloud<pcl::PointXYZ>::Ptr pts(new pcl::PointCloud<pcl::PointXYZ>);
  const int step = params.support_sample_step_px;
  for (int v = step / 2; v < xyz.height; v += step)
    for (int u = step / 2; u < xyz.width; u += step) {
      const std::size_t i = static_cast<std::size_t>(v) * xyz.width + u;
      if (xyz.finite(i) && xyz.z[i] > 0)
        pts->push_back(pcl::PointXYZ(xyz.x[i], xyz.y[i], xyz.z[i]));
    }
  if (pts->size() < 50)
    return out;
  // The sample's median depth sets the inlier distance: axial noise grows as z².
  std::vector<float> zs;
  zs.reserve(pts->size());
  for (const auto& q : *pts)
    zs.push_back(q.z);
  std::nth_element(zs.begin(), zs.begin() + zs.size() / 2, zs.end());
  const double zm = zs[zs.size() / 2];
  const double tol =
      std::max(params.support_min_distance_m, params.support_distance_m * zm * zm);
  detail::RansacPlane fit;
  if (!detail::ransacPlane(pts, tol, params.support_ransac_iterations, fit))
    return out;
  const double ratio = static_cast<double>(fit.inliers.size()) / pts->size();
  if (ratio < params.support_min_inlier_ratio || fit.inliers.size() < 3 || !fit.refined)
    return out;
  Eigen::Vector3d n = fit.normal;
  double d = fit.offset;
  if (d < 0) { // the camera (origin) on the positive side
    n = -n;
    d = -d;
  }
  // A support has something standing on it, on the camera's side. Points behind it are
  // no objection: the room beyond a table's far edge lies below its extended plane.
  std::size_t front = 0;
  for (const auto& q : *pts)
    front += n.dot(Eigen::Vector3d(q.x, q.y, q.z)) + d > 2 * tol;
  if (front * 100 < pts->size())
    return out;
  out.found = true;
  out.normal = n;
  out.offset = d;
  out.inlier_ratio = ratio;
  return out;
}

bool
onSupport(const Grasp& g, const SupportPlane& support, const SceneParams& params)
{
  if (!support.found)
    return false;
  for (const Contact& c : g.contacts)
    if (std::fabs(support.distance(c.point)) >
        params.on_support_factor * supportTolerance(c.point, params))
      return false;
  return true;
}

bool
inWorkspace(const Grasp& g, const SceneParams& params)
{
  const double z = g.position.z();
  return z >= params.workspace_min_depth_m &&
         (params.workspace_max_depth_m <= 0 || z <= params.workspace_max_depth_m);
}

} // namespace stages
} // namespace edgegrasp
