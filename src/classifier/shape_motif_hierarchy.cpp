#include <pcl_shape_motif/shape_motif_hierarchy.h>

#ifndef PCL_NO_PRECOMPILE
#include <pcl_shape_motif/impl/shape_motif_hierarchy.hpp>

#include <pcl/impl/instantiate.hpp>
#include <pcl/point_types.h>

PCL_INSTANTIATE (ShapeMotifHierarchy,
                 (pcl::PointXYZ) (pcl::PointXYZRGB) (pcl::PointXYZRGBA) (pcl::PointXYZRGBL) (pcl::PointNormal))
#endif
