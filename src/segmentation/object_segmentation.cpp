#include <pcl_shape_motif/object_segmentation.h>
#include <pcl_shape_motif/impl/object_segmentation.hpp>

#ifndef PCL_NO_PRECOMPILE
#include <pcl_shape_motif/point_types.h>

#include <pcl/impl/instantiate.hpp>
PCL_INSTANTIATE (segmentObjectCandidate, PCL_SHAPE_MOTIF_POINT_TYPES)
#endif
