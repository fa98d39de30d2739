target_sources(pcl_shape_motif PRIVATE
  segment_description.cpp
  shape_distribution.cpp)
