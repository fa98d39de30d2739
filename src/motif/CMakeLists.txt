target_sources(pcl_shape_motif PRIVATE
  canonical_form.cpp
  propagation.cpp
  prototype_index.cpp
  motif_hierarchy.cpp
  motif_ensemble.cpp)
# The JS kernel is log2-bound; without errno handling the compiler inlines the
# libm fast path (measured 1.2x on the kernel loop, bit-identical results).
set_source_files_properties(prototype_index.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
