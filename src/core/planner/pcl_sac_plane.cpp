// PCL's RANSAC and SAC plane model for pcl::PointXYZ, compiled here from PCL's own
// template sources (Debian's libpcl-dev ships them) rather than taken from
// libpcl_sample_consensus. That library binds its 25 000 symbols eagerly when a program
// starts (BIND_NOW), about 10 ms of every process on this project's 2-core machine, for
// the two classes the approach and support planes use. The code is PCL's, unchanged:
// the plane fits are the ones the shared library computes (same sources, same
// SSE2-only build, no fast-math).
#include <pcl/point_types.h>
#include <pcl/sample_consensus/impl/ransac.hpp>
#include <pcl/sample_consensus/impl/sac_model_plane.hpp>

template class pcl::SampleConsensusModelPlane<pcl::PointXYZ>;
template class pcl::RandomSampleConsensus<pcl::PointXYZ>;
