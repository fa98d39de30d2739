# The deep baselines (component deep, builds with libtorch only).
if(TARGET pcl_shape_motif_deep)
  shape_motif_add_gtest(test_deep test_deep.cpp)
  target_link_libraries(test_deep PRIVATE pcl_shape_motif_deep)
endif()
