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
  /** The model of every point of `cloud` (PCL sets the indices 0 .. n−1). */
  explicit QuietPlaneModel(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud)
  : SampleConsensusModelPlane(cloud), whole_input_(input_), whole_indices_(indices_),
    whole_n_(indices_->size())
  {}

  std::size_t
  countWithinDistance(const Eigen::VectorXf& model_coefficients,
                      const double threshold) const override;

  /** PCL's selection (the inliers in index order, their distances in
   * error_sqr_dists_), its distances computed by a vectorized kernel: the same floats,
   * so the same inliers. */
  void
  selectWithinDistance(const Eigen::VectorXf& model_coefficients,
                       const double threshold, pcl::Indices& inliers) override;

private:
  // Whether the model still has its cloud and indices of construction (0 .. n−1), so
  // that the vectorized kernels, which read the cloud in order, apply.
  bool
  whole() const
  {
    return input_ == whole_input_ && indices_ == whole_indices_ &&
           indices_->size() == whole_n_ && input_->size() == whole_n_;
  }

  // The cloud and the index vector of construction, held so that their addresses are
  // never reused: while both are still the model's, the indices are 0 .. n−1 (PCL's
  // setInputCloud and setIndices replace the vector; only an edit in place through
  // getIndices() would go unseen) and the vectorized count applies. Set once, so the
  // model stays as safe to share between RANSAC threads as PCL's.
  const pcl::PointCloud<pcl::PointXYZ>::ConstPtr whole_input_;
  const pcl::IndicesPtr whole_indices_;
  const std::size_t whole_n_;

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
