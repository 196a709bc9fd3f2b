#pragma once

#include <edgegrasp/filters/edge_type_filter.h>
#include <edgegrasp/filters/organized_edge_labeler.h>

#include <pcl/console/print.h>

namespace edgegrasp {
namespace filters {

template <typename PointT>
void
EdgeTypeFilter<PointT>::applyFilter(pcl::Indices& indices)
{
  indices.clear();
  labels_.clear();
  last_error_.clear();
  if (removed_indices_)
    removed_indices_->clear();
  OrganizedEdgeLabeler<PointT> labeler;
  labeler.setInputCloud(input_);
  labeler.setParams(params_);
  if (!labeler.computeLabels(labels_)) {
    last_error_ = "[edgegrasp::EdgeTypeFilter::filter] " + labeler.getLastError();
    // Nothing is kept; with keep-organized every point is reported removed.
    if (extract_removed_indices_ && removed_indices_ && input_)
      for (std::size_t i = 0; i < input_->size(); ++i)
        removed_indices_->push_back(static_cast<pcl::index_t>(i));
    return;
  }
  indices.reserve(indices_->size());
  for (const auto i : *indices_) {
    const bool is_type = (labels_[static_cast<std::size_t>(i)] & edge_types_) != 0;
    if (is_type != negative_)
      indices.push_back(i);
    else if (extract_removed_indices_)
      removed_indices_->push_back(i);
  }
}

} // namespace filters
} // namespace edgegrasp

#define EDGEGRASP_INSTANTIATE_EdgeTypeFilter(T) \
  template class edgegrasp::filters::EdgeTypeFilter<T>;
