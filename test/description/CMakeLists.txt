shape_motif_add_gtest(test_segment_description test_segment_description.cpp)

# Measurement tool (not a test): descriptor cost and word separability for a
# few radii on the mOSD learn objects. Run by hand; see README.
add_executable(measure_segment_descriptions measure_segment_descriptions.cpp)
target_link_libraries(measure_segment_descriptions PRIVATE pcl_shape_motif pcl_shape_motif_internal)
target_include_directories(measure_segment_descriptions PRIVATE ${PROJECT_SOURCE_DIR}/test)
target_compile_definitions(measure_segment_descriptions PRIVATE
  PCL_SHAPE_MOTIF_MOSD_DEFAULT_DIR="${PCL_SHAPE_MOTIF_MOSD_DIR}")

shape_motif_add_gtest(test_shape_distribution test_shape_distribution.cpp EVALUATION)
