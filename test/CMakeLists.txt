find_package(GTest REQUIRED)
include(GoogleTest)

# Real-data tests read the mOSD learn scenes from ../shared beside the clone
# (or $PCL_SHAPE_MOTIF_MOSD_DIR) and skip with a message when they are absent.
set(PCL_SHAPE_MOTIF_MOSD_DIR "${PROJECT_SOURCE_DIR}/../shared/data/mOSD/learn"
  CACHE PATH "Folder of the mOSD learn scenes for real-data tests")

# shape_motif_add_gtest(<name> <sources>...): one GoogleTest executable, its
# tests discovered into CTest.
function(shape_motif_add_gtest name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE pcl_shape_motif pcl_shape_motif::synthetic pcl_shape_motif::evaluation
                        GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/test ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(${name} PRIVATE
    PCL_SHAPE_MOTIF_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/test/data"
    PCL_SHAPE_MOTIF_MOSD_DEFAULT_DIR="${PCL_SHAPE_MOTIF_MOSD_DIR}"
    PCL_SHAPE_MOTIF_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

shape_motif_add_gtest(test_common common/test_common.cpp)

foreach(stage segmentation description dictionary motif classifier synthetic evaluation apps reliability)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()

# shape_motif_bench: usage contract (the benchmark itself is run by hand, never timed in CI).
if(TARGET shape_motif_bench)
  foreach(case "help|--help|0" "no_args||2" "bad_option|--no-such-option|2"
               "missing_model|--model,/nonexistent/m.smh,--dataset,/tmp,--no-train|2"
               "missing_dataset|--model,/nonexistent/m.smh,--dataset,/nonexistent/dir|2"
               "bad_scaling|--model,x,--dataset,/tmp,--scaling,1x4|2")
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 name)
    list(GET parts 1 args)
    list(GET parts 2 code)
    add_test(NAME bench_app_${name}
      COMMAND ${CMAKE_COMMAND} -DAPP=$<TARGET_FILE:shape_motif_bench> "-DARGS=${args}" -DEXPECTED=${code}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/segmentation/expect_exit_code.cmake)
  endforeach()
endif()
