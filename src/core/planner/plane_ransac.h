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
