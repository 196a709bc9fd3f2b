/**
 * \file edge_type_filter.h
 * \brief pcl::FilterIndices that keeps the points of chosen edge types, so edge
 * labelling composes with PCL's own filters (PassThrough -> EdgeTypeFilter -> VoxelGrid
 * ...).
 */
#pragma once

#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/filters/edge_params.h>

#include <pcl/filters/filter_indices.h>

#include <cstdint>
#include <string>
#include <vector>

namespace edgegrasp {
namespace filters {

/**
 * \brief Keeps the points whose edge label has any of the chosen type bits.
 *
 * The input must be organized (labelling needs the pixel grid); user indices
 * (setIndices) restrict which points may be kept, but the whole frame is labelled.
 * setNegative inverts the selection, setKeepOrganized keeps the grid and writes the
 * user filter value (NaN by default) into removed points. pcl::Filter::filter() returns
 * void; when the input or parameters are bad the output is empty and getLastError()
 * says why (also printed through PCL_ERROR).
 */
template <typename PointT>
class EdgeTypeFilter : public pcl::FilterIndices<PointT> {
public:
  using Ptr = pcl::shared_ptr<EdgeTypeFilter<PointT>>;
  using ConstPtr = pcl::shared_ptr<const EdgeTypeFilter<PointT>>;
  using Params = EdgeParams;

  explicit EdgeTypeFilter(bool extract_removed_indices = false)
  : pcl::FilterIndices<PointT>(extract_removed_indices)
  {
    this->filter_name_ = "EdgeTypeFilter";
  }

  /** Bit mask of EdgeType flags to keep; default EDGE_REACHABLE (DD | CD_CONVEX). */
  void
  setEdgeTypes(std::uint32_t mask)
  {
    edge_types_ = mask & EDGE_TYPE_MASK;
  }
  std::uint32_t
  getEdgeTypes() const
  {
    return edge_types_;
  }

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

  /** Label words of the whole frame from the last run (row-major), empty after a
   * failure. */
  const std::vector<std::uint32_t>&
  getLabels() const
  {
    return labels_;
  }

  const std::string&
  getLastError() const
  {
    return last_error_;
  }

protected:
  using pcl::FilterIndices<PointT>::input_;
  using pcl::FilterIndices<PointT>::indices_;
  using pcl::FilterIndices<PointT>::negative_;
  using pcl::FilterIndices<PointT>::removed_indices_;
  using pcl::FilterIndices<PointT>::extract_removed_indices_;

  void
  applyFilter(pcl::Indices& indices) override;

  std::uint32_t edge_types_ = EDGE_REACHABLE;
  Params params_;
  std::vector<std::uint32_t> labels_;
  std::string last_error_;
};

} // namespace filters
} // namespace edgegrasp

#ifdef EDGEGRASP_NO_PRECOMPILE
#include <edgegrasp/filters/impl/edge_type_filter.hpp>
#endif
