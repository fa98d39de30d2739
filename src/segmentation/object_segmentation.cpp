#include <pcl_shape_motif/object_segmentation.h>
#include <pcl_shape_motif/impl/object_segmentation.hpp>

#ifndef PCL_NO_PRECOMPILE
#include <pcl/impl/instantiate.hpp>
PCL_INSTANTIATE (segmentObjectCandidate,
                 (pcl::PointXYZ) (pcl::PointXYZRGB) (pcl::PointXYZRGBA) (pcl::PointXYZRGBL) (pcl::PointNormal))
#endif
