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
  pcl::PointCloud<pcl::PointXYZ>::Ptr front(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& q : *pts)
    if (n.dot(Eigen::Vector3d(q.x, q.y, q.z)) + d > 2 * tol)
      front->push_back(q);
  if (front->size() * 100 < pts->size())
    return out;
  double found_ratio = ratio;
  // A table standing on a larger floor: the objects stand on the table, a plane
  // parallel to the floor (within 10°), at least 10 cm in front of it, that holds
  // support_min_inlier_ratio of the sample itself.
  detail::RansacPlane top;
  if (front->size() >= 50 &&
      detail::ransacPlane(front, tol, params.support_ransac_iterations, top) &&
      top.refined &&
      static_cast<double>(top.inliers.size()) / pts->size() >=
          params.support_min_inlier_ratio) {
    Eigen::Vector3d tn = top.normal;
    double td = top.offset;
    if (td < 0) {
      tn = -tn;
      td = -td;
    }
    Eigen::Vector3d c = Eigen::Vector3d::Zero(); // the top plane's inlier centroid
    for (const auto idx : top.inliers) {
      const auto& q = (*front)[static_cast<std::size_t>(idx)];
      c += Eigen::Vector3d(q.x, q.y, q.z);
    }
    c /= static_cast<double>(top.inliers.size());
    if (tn.dot(n) > std::cos(10.0 * M_PI / 180.0) && n.dot(c) + d > 0.10) {
      n = tn;
      d = td;
      found_ratio = static_cast<double>(top.inliers.size()) / pts->size();
    }
  }
  out.found = true;
  out.normal = n;
  out.offset = d;
  out.inlier_ratio = found_ratio;
  return out;
}

bool
onSupport(const Grasp& g, const SupportPlane& support, const SceneParams& params)
{
  if (!support.found)
    return false;
  // Behind the plane is beneath the support: the floor beyond a table's edge.
  for (const Contact& c : g.contacts)
    if (support.distance(c.point) >
        params.on_support_factor * supportTolerance(c.point, params))
      return false;
  return true;
}

bool
inWorkspace(const Grasp& g, const SceneParams& params)
{
  const double z = g.position.z();
  return z >= params.workspace_min_depth_m &&
         (params.workspace_max_depth_m <= 0 || z <= params.workspace_max_depth_m) &&
         params.robot.inWorkspace(g.position);
}

} // namespace stages
} // namespace edgegrasp
