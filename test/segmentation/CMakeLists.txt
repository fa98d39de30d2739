shape_motif_add_gtest(test_segmentation test_segmentation.cpp)
shape_motif_add_gtest(test_segmentation_mosd test_segmentation_mosd.cpp)

# find_package consumer: install this build into a staging prefix and build a
# downstream project against it (needs the whole build, as ctest after cmake --build).
add_test(NAME find_package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/test/find_package
    -DWORK_DIR=${PROJECT_BINARY_DIR}/find_package_consumer
    -P ${PROJECT_SOURCE_DIR}/test/find_package/run_consumer_test.cmake)
set_tests_properties(find_package_consumer PROPERTIES TIMEOUT 600)
