#include <edgegrasp/filters/impl/organized_edge_labeler.hpp>

EDGEGRASP_INSTANTIATE_OrganizedEdgeLabeler(pcl::PointXYZ)
    EDGEGRASP_INSTANTIATE_OrganizedEdgeLabeler(pcl::PointXYZI)
        EDGEGRASP_INSTANTIATE_OrganizedEdgeLabeler(pcl::PointXYZRGB)
            EDGEGRASP_INSTANTIATE_OrganizedEdgeLabeler(pcl::PointXYZRGBA)
                EDGEGRASP_INSTANTIATE_OrganizedEdgeLabeler(pcl::PointXYZRGBL)
                    EDGEGRASP_INSTANTIATE_OrganizedEdgeLabeler(pcl::PointXYZL)
