shape_motif_add_gtest(test_segmentation test_segmentation.cpp)
shape_motif_add_gtest(test_segmentation_mosd test_segmentation_mosd.cpp)
shape_motif_add_gtest(test_shared_neighbourhoods test_shared_neighbourhoods.cpp)

# find_package consumer: install this build into a staging prefix and build a
# downstream project against it (needs the whole build, as ctest after cmake --build).
add_test(NAME find_package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/test/find_package
    -DWORK_DIR=${PROJECT_BINARY_DIR}/find_package_consumer
    -P ${PROJECT_SOURCE_DIR}/test/find_package/run_consumer_test.cmake)
set_tests_properties(find_package_consumer PROPERTIES TIMEOUT 600)

# shape_motif_segment_demo: embedded default run and its exit-code contract (0 ok, 2 bad usage/input).
if(TARGET shape_motif_segment_demo)
  add_test(NAME segment_demo_default COMMAND shape_motif_segment_demo)
  set_tests_properties(segment_demo_default PROPERTIES
    PASS_REGULAR_EXPRESSION "after refinement \\(guarded, theta 0.30\\): 3 segments, 3 edges")
  foreach(case "help|--help|0" "missing_file|/nonexistent/cloud.pcd|2" "bad_option|--no-such-option|2"
               "bad_theta|--theta,2|2" "bad_mode|--mode,nope|2")
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 name)
    list(GET parts 1 args)
    list(GET parts 2 code)
    add_test(NAME segment_demo_${name}
      COMMAND ${CMAKE_COMMAND} -DAPP=$<TARGET_FILE:shape_motif_segment_demo> "-DARGS=${args}" -DEXPECTED=${code}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit_code.cmake)
  endforeach()
endif()
