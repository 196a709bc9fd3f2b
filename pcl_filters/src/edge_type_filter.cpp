#include <edgegrasp/filters/impl/edge_type_filter.hpp>
#include <edgegrasp/filters/impl/organized_edge_labeler.hpp>

#include <pcl/filters/impl/filter_indices.hpp>

EDGEGRASP_INSTANTIATE_EdgeTypeFilter(pcl::PointXYZ)
    EDGEGRASP_INSTANTIATE_EdgeTypeFilter(pcl::PointXYZI)
        EDGEGRASP_INSTANTIATE_EdgeTypeFilter(pcl::PointXYZRGB)
            EDGEGRASP_INSTANTIATE_EdgeTypeFilter(pcl::PointXYZRGBA)
                EDGEGRASP_INSTANTIATE_EdgeTypeFilter(pcl::PointXYZRGBL)
                    EDGEGRASP_INSTANTIATE_EdgeTypeFilter(pcl::PointXYZL)
