target_sources(pcl_shape_motif PRIVATE
  front_end.cpp
  shape_distribution_model.cpp
  shape_motif_model.cpp
  shape_motif_hierarchy.cpp
  voxel_grid.cpp)
