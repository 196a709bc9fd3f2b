// The approach plane (METHOD step 10): PCL's SAC plane model with RANSAC through the
// contact regions and the surface between them.
#include <edgegrasp/planner_stages.h>

#include <Eigen/Eigenvalues>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_plane.h>

#include <cmath>

namespace edgegrasp {
namespace stages {

namespace {

// PCL's plane model, minus its error print for collinear samples: the rows of an
// organized cloud of a plane are exact 3D lines, so RANSAC draws collinear triples
// routinely, and rejecting them is normal operation, not an error.
class QuietPlaneModel : public pcl::SampleConsensusModelPlane<pcl::PointXYZ> {
public:
  using pcl::SampleConsensusModelPlane<pcl::PointXYZ>::SampleConsensusModelPlane;

protected:
  bool
  isSampleGood(const pcl::Indices& samples) const override
  {
    if (samples.size() != sample_size_)
      return false;
    const Eigen::Vector3f p0 = (*input_)[samples[0]].getVector3fMap();
    const Eigen::Vector3f p1 = (*input_)[samples[1]].getVector3fMap();
    const Eigen::Vector3f p2 = (*input_)[samples[2]].getVector3fMap();
    return (p1 - p0).cross(p2 - p0).stableNorm() >=
           Eigen::NumTraits<float>::dummy_precision();
  }
};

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
  pcl::SampleConsensusModelPlane<pcl::PointXYZ>::Ptr model(new QuietPlaneModel(pts));
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, p.inlier_m);
  ransac.setMaxIterations(p.ransac_max_iterations);
  if (!ransac.computeModel())
    return false;
  pcl::Indices inliers;
  ransac.getInliers(inliers);
  const double ratio = static_cast<double>(inliers.size()) / pts->size();
  if (ratio < p.min_inlier_ratio || inliers.size() < 3)
    return false;
  Eigen::VectorXf coeff, refined;
  ransac.getModelCoefficients(coeff);
  model->optimizeModelCoefficients(inliers, coeff, refined);
  Eigen::Vector3d normal(refined[0], refined[1], refined[2]);
  if (!(normal.norm() > 1e-9))
    return false;
  const double nn = normal.norm();
  normal /= nn;
  const double d0 = refined[3] / nn;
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
