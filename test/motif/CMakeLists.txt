shape_motif_add_gtest(test_motif
  test_motif.cpp
  test_motif_synthetic.cpp
  test_condensation.cpp)

# Timing tool for the report / eval (not run by CTest).
add_executable(bench_motif bench_motif.cpp)
target_link_libraries(bench_motif PRIVATE pcl_shape_motif pcl_shape_motif_internal)
target_include_directories(bench_motif PRIVATE ${PROJECT_SOURCE_DIR}/test)
