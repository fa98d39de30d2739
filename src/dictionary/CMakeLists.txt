target_sources(pcl_shape_motif PRIVATE
  hierarchical_dictionary.cpp)
