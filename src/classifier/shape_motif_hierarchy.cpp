#include <pcl_shape_motif/shape_motif_hierarchy.h>

#ifndef PCL_NO_PRECOMPILE
#include <pcl_shape_motif/impl/shape_motif_hierarchy.hpp>

#include <pcl_shape_motif/point_types.h>

#include <pcl/impl/instantiate.hpp>
#include <pcl/point_types.h>

PCL_INSTANTIATE (ShapeMotifHierarchy, PCL_SHAPE_MOTIF_POINT_TYPES)
#endif
