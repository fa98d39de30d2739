target_sources(pcl_shape_motif PRIVATE
  segment_graph.cpp)
