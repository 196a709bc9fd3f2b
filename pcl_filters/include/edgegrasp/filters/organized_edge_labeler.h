/**
 * \file organized_edge_labeler.h
 * \brief PCL-style labeller of depth- and curvature-discontinuity edges in organized
 * clouds.
 */
#pragma once

#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/filters/edge_params.h>

#include <pcl/PointIndices.h>
#include <pcl/pcl_base.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <string>
#include <vector>

namespace edgegrasp {
namespace filters {

/**
 * \brief Labels every pixel of an organized cloud as DD (with object side), occluded DD
 * side, CD convex, CD concave, NaN boundary, or no edge.
 *
 * DD: a 4-neighbour depth jump larger than max(depth_jump_ratio·z, depth_jump_min_m);
 * the nearer pixel is the object side and carries the direction from free space into
 * the object. Where depth is missing beside a valid pixel, the labeller looks across
 * the gap: a farther surface within shadow_search_px makes the pixel a shadowed DD
 * (object on this side, the METHOD's shadow rule); a gap with no return beyond the
 * pixel out to the frame's edge along its row or column makes it an open DD
 * (EdgeParams::open_gaps_are_dd); otherwise it is a NaN boundary and never a contact.
 *
 * CD: instead of the authors' Canny on a gradient-direction image (not scale-aware, and
 * its convex/concave decision needs a separate window test), the bend angle between the
 * 3D chords p−s..p and p..p+s of the edge-preserving smoothed surface is measured in
 * four directions; a non-maximum-suppressed, hysteresis-thresholded ridge of that angle
 * is a CD edge, convex when the chord midpoint lies behind p along the viewing ray,
 * concave otherwise. This is metric, one pass, and needs no normals.
 *
 * Unlike pcl::OrganizedEdgeBase::compute, outputs are cleared on every call and inputs
 * are checked: compute() returns false with one message (getLastError()) on bad input.
 */
template <typename PointT>
class OrganizedEdgeLabeler : public pcl::PCLBase<PointT> {
public:
  using PointCloud = pcl::PointCloud<PointT>;
  using PointCloudConstPtr = typename PointCloud::ConstPtr;
  using Ptr = pcl::shared_ptr<OrganizedEdgeLabeler<PointT>>;
  using ConstPtr = pcl::shared_ptr<const OrganizedEdgeLabeler<PointT>>;
  using Params = EdgeParams;

  OrganizedEdgeLabeler() = default;

  void
  setParams(const Params& params)
  {
    params_ = params;
  }
  const Params&
  getParams() const
  {
    return params_;
  }

  /** Label the input cloud. `labels` is organized like the input; `indices[t]` lists
   * the pixels of type index t (edgeTypeIndex: DD, DD_OCCLUDED, CD_CONVEX, CD_CONCAVE,
   * NAN_BOUNDARY). Returns false, with both outputs empty, on invalid input or
   * parameters. */
  bool
  compute(pcl::PointCloud<pcl::Label>& labels, std::vector<pcl::PointIndices>& indices);

  /** Label words only (see edge_label.h), row-major. Same checks as compute(). */
  bool
  computeLabels(std::vector<std::uint32_t>& labels);

  /** The message of the last failed call, empty after a successful one. */
  const std::string&
  getLastError() const
  {
    return last_error_;
  }

protected:
  using pcl::PCLBase<PointT>::input_;
  using pcl::PCLBase<PointT>::indices_;

  /** Checks in order: input set, organized, sizes match, parameters valid. */
  bool
  initCompute();

  bool
  fail(const std::string& message);

  Params params_;
  std::string last_error_;
  OrganizedXYZ xyz_;
};

} // namespace filters
} // namespace edgegrasp

#ifdef EDGEGRASP_NO_PRECOMPILE
#include <edgegrasp/filters/impl/organized_edge_labeler.hpp>
#endif
