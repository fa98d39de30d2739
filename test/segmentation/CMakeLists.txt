shape_motif_add_gtest(test_segmentation test_segmentation.cpp)
shape_motif_add_gtest(test_segmentation_mosd test_segmentation_mosd.cpp)
shape_motif_add_gtest(test_shared_neighbourhoods test_shared_neighbourhoods.cpp)
shape_motif_add_gtest(test_candidate_extraction test_candidate_extraction.cpp)

# find_package consumer: install this build into a staging prefix and build a
# downstream project against it (needs the whole build, as ctest after cmake --build).
add_test(NAME find_package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/test/find_package
    -DEXAMPLE_DIR=${PROJECT_SOURCE_DIR}/doc/examples/classify_object
    -DOBJECT=${PROJECT_SOURCE_DIR}/test/data/mosd_objects/box/learn8_2.pcd
    -DWORK_DIR=${PROJECT_BINARY_DIR}/find_package_consumer
    -P ${SHAPE_MOTIF_TESTING_DIR}/run_consumer_test.cmake)
set_tests_properties(find_package_consumer PROPERTIES TIMEOUT 600)

# shape_motif_segment_demo: embedded default run and its exit-code contract (0 ok, 2 bad usage/input).
if(TARGET shape_motif_segment_demo)
  add_test(NAME segment_demo_default COMMAND shape_motif_segment_demo)
  set_tests_properties(segment_demo_default PROPERTIES
    PASS_REGULAR_EXPRESSION "after refinement \\(guarded, theta 0.30, flat up to curvature 0.0100\\): 3 segments, 3 edges")
endif()
shape_motif_add_exit_code_tests(shape_motif_segment_demo segment_demo_
  "help|--help|0" "missing_file|/nonexistent/cloud.pcd|2" "bad_option|--no-such-option|2"
  "bad_theta|--theta,2|2" "bad_mode|--mode,nope|2")
