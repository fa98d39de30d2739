target_sources(pcl_shape_motif PRIVATE
  confidence_calibration.cpp
  familiarity_model.cpp
  front_end.cpp
  model_format.cpp
  shape_distribution_model.cpp
  shape_motif_model.cpp
  shape_motif_hierarchy.cpp
  voxel_grid.cpp)
