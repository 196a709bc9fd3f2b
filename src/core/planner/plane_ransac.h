// RANSAC plane fitting shared by the approach plane and the support plane (internal,
// not installed: PCL types).
#pragma once

#include <Eigen/Core>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_plane.h>

namespace edgegrasp {
namespace stages {
namespace detail {

// PCL's plane model, minus its error print for collinear samples: the rows of an
// organized cloud of a plane are exact 3D lines, so RANSAC draws collinear triples
// routinely, and rejecting them is normal operation, not an error. Its inlier count,
// RANSAC's inner loop, is PCL's count vectorized (countNearPlane: the same count).
class QuietPlaneModel : public pcl::SampleConsensusModelPlane<pcl::PointXYZ> {
public:
  using pcl::SampleConsensusModelPlane<pcl::PointXYZ>::SampleConsensusModelPlane;

  std::size_t
  countWithinDistance(const Eigen::VectorXf& model_coefficients,
                      const double threshold) const override;

private:
  // Whether indices_ are 0 .. n−1, for the indices last checked (PCL replaces the
  // vector, not its contents, on setIndices and setInputCloud).
  mutable const pcl::Indices* checked_ = nullptr;
  mutable std::size_t checked_size_ = 0;
  mutable bool in_order_ = false;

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

struct RansacPlane {
  pcl::Indices inliers;
  /** Least-squares refinement on the inliers: unit normal and offset (n·p + offset =
   * 0); valid when `refined`. */
  bool refined = false;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0;
};

/** PCL's RANSAC (fixed seed) with the plane model, refined on its inliers. False when
 * RANSAC finds no model. */
bool
ransacPlane(const pcl::PointCloud<pcl::PointXYZ>::Ptr& pts, double inlier_m,
            int max_iterations, RansacPlane& fit);

} // namespace detail
} // namespace stages
} // namespace edgegrasp
