// The approach plane (METHOD step 10): PCL's SAC plane model with RANSAC through the
// contact regions and the surface between them.
#include "plane_count.h"
#include "plane_ransac.h"

#include <edgegrasp/planner_stages.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <vector>

namespace edgegrasp {
namespace stages {

namespace {

// True when the points span no plane (second principal spread under 2 mm): RANSAC would
// only draw degenerate samples.
bool
nearlyCollinear(const pcl::PointCloud<pcl::PointXYZ>& pts)
{
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& q : pts)
    mean += Eigen::Vector3d(q.x, q.y, q.z);
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& q : pts) {
    const Eigen::Vector3d d = Eigen::Vector3d(q.x, q.y, q.z) - mean;
    cov += d * d.transpose();
  }
  cov /= static_cast<double>(pts.size());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov, Eigen::EigenvaluesOnly);
  return es.eigenvalues()[1] < 0.002 * 0.002;
}

} // namespace

namespace detail {

std::size_t
QuietPlaneModel::countWithinDistance(const Eigen::VectorXf& model_coefficients,
                                     const double threshold) const
{
  if (!isModelValid(model_coefficients))
    return 0;
  // The vectorized count reads the cloud in order: it applies while the model has
  // its cloud and indices of construction (0 .. n−1); else PCL's own count.
  if (!whole())
    return SampleConsensusModelPlane::countWithinDistance(model_coefficients,
                                                          threshold);
  const float c[4] = {model_coefficients[0], model_coefficients[1],
                      model_coefficients[2], model_coefficients[3]};
  static_assert(sizeof(pcl::PointXYZ) == 4 * sizeof(float),
                "pcl::PointXYZ is x, y, z and a pad");
  return countNearPlane(reinterpret_cast<const float*>(input_->data()), input_->size(),
                        c, threshold);
}

void
QuietPlaneModel::selectWithinDistance(const Eigen::VectorXf& model_coefficients,
                                      const double threshold, pcl::Indices& inliers)
{
  if (!isModelValid(model_coefficients) || !whole()) {
    SampleConsensusModelPlane::selectWithinDistance(model_coefficients, threshold,
                                                    inliers);
    return;
  }
  const float c[4] = {model_coefficients[0], model_coefficients[1],
                      model_coefficients[2], model_coefficients[3]};
  const std::size_t n = input_->size();
  thread_local std::vector<float> dist;
  dist.resize(n);
  planeDistances(reinterpret_cast<const float*>(input_->data()), n, c, dist.data());
  const float t = floatBelowBound(threshold);
  inliers.clear();
  error_sqr_dists_.clear();
  inliers.reserve(n);
  error_sqr_dists_.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    if (dist[i] < t) { // false for every point when t is NaN, as PCL's compare
      inliers.push_back(static_cast<pcl::index_t>(i));
      error_sqr_dists_.push_back(static_cast<double>(dist[i]));
    }
}

bool
ransacPlane(const pcl::PointCloud<pcl::PointXYZ>::Ptr& pts, double inlier_m,
            int max_iterations, RansacPlane& fit)
{
  pcl::SampleConsensusModelPlane<pcl::PointXYZ>::Ptr model(new QuietPlaneModel(pts));
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, inlier_m);
  ransac.setMaxIterations(max_iterations);
  if (!ransac.computeModel())
    return false;
  ransac.getInliers(fit.inliers);
  fit.refined = false;
  if (fit.inliers.size() < 3)
    return true;
  Eigen::VectorXf coeff, refined;
  ransac.getModelCoefficients(coeff);
  model->optimizeModelCoefficients(fit.inliers, coeff, refined);
  const Eigen::Vector3d n(refined[0], refined[1], refined[2]);
  const double nn = n.norm();
  if (!(nn > 1e-9))
    return true;
  fit.normal = n / nn;
  fit.offset = refined[3] / nn;
  fit.refined = true;
  return true;
}

} // namespace detail

bool
fitApproachPlane(const filters::OrganizedXYZ& xyz, const std::vector<int>& pixels,
                 const PlaneParams& p, ApproachPlane& plane)
{
  pcl::PointCloud<pcl::PointXYZ>::Ptr pts(new pcl::PointCloud<pcl::PointXYZ>);
  pts->reserve(pixels.size());
  for (const int idx : pixels)
    pts->push_back(pcl::PointXYZ(xyz.x[idx], xyz.y[idx], xyz.z[idx]));
  if (pts->size() < 3 || nearlyCollinear(*pts))
    return false;
  detail::RansacPlane fit;
  if (!detail::ransacPlane(pts, p.inlier_m, p.ransac_max_iterations, fit))
    return false;
  const pcl::Indices& inliers = fit.inliers;
  const double ratio = static_cast<double>(inliers.size()) / pts->size();
  if (ratio < p.min_inlier_ratio || inliers.size() < 3 || !fit.refined)
    return false;
  const Eigen::Vector3d normal = fit.normal;
  const double d0 = fit.offset;
  double ss = 0;
  for (const auto idx : inliers) {
    const auto& q = (*pts)[idx];
    const double dist = normal.dot(Eigen::Vector3d(q.x, q.y, q.z)) + d0;
    ss += dist * dist;
  }
  plane.normal = normal;
  plane.offset = d0;
  plane.rms_m = std::sqrt(ss / inliers.size());
  plane.inlier_ratio = ratio;
  return true;
}

} // namespace stages
} // namespace edgegrasp
