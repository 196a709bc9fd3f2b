#pragma once

#include <edgegrasp/filters/organized_edge_labeler.h>

#include <pcl/console/print.h>

namespace edgegrasp {
namespace filters {

template <typename PointT>
bool
OrganizedEdgeLabeler<PointT>::fail(const std::string& message)
{
  last_error_ = "[edgegrasp::OrganizedEdgeLabeler::compute] " + message;
  PCL_ERROR("%s\n", last_error_.c_str());
  return false;
}

template <typename PointT>
bool
OrganizedEdgeLabeler<PointT>::initCompute()
{
  last_error_.clear();
  if (!input_)
    return fail("no input cloud set (call setInputCloud first)");
  if (!input_->isOrganized() || input_->height < 2)
    return fail("input cloud is not organized (height " +
                std::to_string(input_->height) +
                "); edge labelling needs an organized depth frame");
  if (static_cast<std::size_t>(input_->width) * input_->height != input_->size())
    return fail("input cloud has " + std::to_string(input_->size()) +
                " points but width x "
                "height is " +
                std::to_string(input_->width) + " x " + std::to_string(input_->height));
  const std::string bad = params_.validate();
  if (!bad.empty())
    return fail(bad);
  return true;
}

template <typename PointT>
bool
OrganizedEdgeLabeler<PointT>::computeLabels(std::vector<std::uint32_t>& labels)
{
  labels.clear();
  if (!initCompute())
    return false;
  toOrganizedXYZ(*input_, xyz_);
  std::string error;
  if (!labelEdges(xyz_, params_, labels, error))
    return fail(error);
  return true;
}

template <typename PointT>
bool
OrganizedEdgeLabeler<PointT>::compute(pcl::PointCloud<pcl::Label>& labels,
                                      std::vector<pcl::PointIndices>& indices)
{
  labels.clear();
  indices.clear();
  std::vector<std::uint32_t> words;
  if (!computeLabels(words))
    return false;
  labels.resize(input_->width, input_->height);
  labels.header = input_->header;
  indices.resize(EDGE_TYPE_COUNT);
  for (auto& ind : indices)
    ind.header = input_->header;
  const std::uint32_t singles[EDGE_TYPE_COUNT] = {
      EDGE_DD, EDGE_DD_OCCLUDED, EDGE_CD_CONVEX, EDGE_CD_CONCAVE, EDGE_NAN_BOUNDARY};
  for (std::size_t i = 0; i < words.size(); ++i) {
    labels[i].label = words[i];
    if (!(words[i] & EDGE_TYPE_MASK))
      continue;
    for (int t = 0; t < EDGE_TYPE_COUNT; ++t)
      if (words[i] & singles[t])
        indices[t].indices.push_back(static_cast<int>(i));
  }
  return true;
}

} // namespace filters
} // namespace edgegrasp

#define EDGEGRASP_INSTANTIATE_OrganizedEdgeLabeler(T) \
  template class edgegrasp::filters::OrganizedEdgeLabeler<T>;
