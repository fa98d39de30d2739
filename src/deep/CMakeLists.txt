# Component pcl_shape_motif::deep: the evaluation's deep baselines (cnn_range,
# pointnet) on Debian's libtorch. Built when torch is found and
# PCL_SHAPE_MOTIF_WITH_TORCH is ON; torch's headers are in deep_classifier.cpp
# only, and the public headers need none of them.
shape_motif_add_component(deep
  deep_inputs.cpp
  deep_classifier.cpp
  deep_method.cpp)
target_link_libraries(pcl_shape_motif_deep PUBLIC pcl_shape_motif_evaluation PRIVATE ${TORCH_LIBRARIES})
# Torch's own flags (its ABI define) for its one translation unit only.
set_source_files_properties(deep_classifier.cpp PROPERTIES COMPILE_OPTIONS "${TORCH_CXX_FLAGS}")
