target_sources(pcl_shape_motif PRIVATE
  segment_graph.cpp
  segment_graph_builder.cpp
  point_neighbourhoods.cpp
  over_segmentation.cpp
  segment_refinement.cpp
  object_segmentation.cpp
  candidate_extraction.cpp
  part_joining.cpp)
