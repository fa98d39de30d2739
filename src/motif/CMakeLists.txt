target_sources(pcl_shape_motif PRIVATE
  canonical_form.cpp
  propagation.cpp
  prototype_index.cpp
  motif_hierarchy.cpp
  motif_ensemble.cpp)
