#pragma once
// The point types the library's templates are compiled for. A PCL_INSTANTIATE
// list: ShapeMotifHierarchy, SegmentRefinement, OverSegmentation,
// SegmentDescriptionEstimation and segmentObjectCandidate link for each of
// them; any other type needs PCL_NO_PRECOMPILE defined before the first
// pcl_shape_motif include (the templates are then compiled in your code).

/// Point types with x y z, explicitly instantiated by the library.
#define PCL_SHAPE_MOTIF_POINT_TYPES                                                                                    \
  (pcl::PointXYZ) (pcl::PointXYZI) (pcl::PointXYZRGB) (pcl::PointXYZRGBA) (pcl::PointXYZRGBL) (pcl::PointNormal) (     \
      pcl::PointXYZRGBNormal)

/// Normal types the refinement and over-segmentation are instantiated with.
#define PCL_SHAPE_MOTIF_NORMAL_TYPES (pcl::Normal) (pcl::PointNormal)
