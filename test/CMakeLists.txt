find_package(GTest REQUIRED)
include(GoogleTest)

# Real-data tests read the mOSD learn scenes from ../shared beside the clone
# (or $PCL_SHAPE_MOTIF_MOSD_DIR) and skip with a message when they are absent.
set(PCL_SHAPE_MOTIF_MOSD_DIR "${PROJECT_SOURCE_DIR}/../shared/data/mOSD/learn"
  CACHE PATH "Folder of the mOSD learn scenes for real-data tests")

# shape_motif_add_gtest, shape_motif_test_apps, shape_motif_add_exit_code_tests.
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/shape_motif_testing.cmake)

shape_motif_add_gtest(test_common common/test_common.cpp)

# README: at most 300 lines, its example the committed doc/examples/classify_object.
add_test(NAME readme_example
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_readme.cmake)

foreach(stage segmentation description dictionary motif classifier synthetic evaluation deep apps reliability python)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()

# shape_motif_bench: usage contract (the benchmark itself is run by hand, never timed in CI).
shape_motif_add_exit_code_tests(shape_motif_bench bench_app_
  "help|--help|0" "no_args||2" "bad_option|--no-such-option|2"
  "missing_model|--model,/nonexistent/m.smh,--dataset,/tmp,--no-train|2"
  "missing_dataset|--model,/nonexistent/m.smh,--dataset,/nonexistent/dir|2"
  "bad_scaling|--model,x,--dataset,/tmp,--scaling,1x4|2")
