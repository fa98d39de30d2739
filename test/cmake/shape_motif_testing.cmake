# Test helpers of pcl_shape_motif, included from test/CMakeLists.txt (before
# its stage folders, which use them).

# Folder of this file and of the -P scripts beside it (expect_exit_code.cmake,
# run_consumer_test.cmake), for the functions below at call time.
set(SHAPE_MOTIF_TESTING_DIR "${CMAKE_CURRENT_LIST_DIR}")

# shape_motif_add_gtest(<name> <sources>... [EVALUATION] [COST <n>]): one
# GoogleTest executable on the core, its internals and the synthetic
# component, its tests discovered into CTest. EVALUATION: linked to the
# evaluation component too (the sanitizer build then builds it). COST: CTest
# under -j starts the costliest tests first, and a fresh build has no timing
# history, so a minutes-long test gets a cost instead of running alone at the end.
function(shape_motif_add_gtest name)
  cmake_parse_arguments(ARG "EVALUATION" "COST" "" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE pcl_shape_motif pcl_shape_motif_internal pcl_shape_motif::synthetic
                        GTest::gtest GTest::gtest_main)
  if(ARG_EVALUATION)
    target_link_libraries(${name} PRIVATE pcl_shape_motif::evaluation)
  endif()
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/test)
  target_compile_definitions(${name} PRIVATE
    PCL_SHAPE_MOTIF_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/test/data"
    PCL_SHAPE_MOTIF_MOSD_DEFAULT_DIR="${PCL_SHAPE_MOTIF_MOSD_DIR}"
    PCL_SHAPE_MOTIF_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set(properties TIMEOUT 600)
  if(ARG_COST)
    list(APPEND properties COST ${ARG_COST})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
endfunction()

# shape_motif_test_apps(<target> <app>...): the path of each app
# shape_motif_<app> for test/common/run_app.h users, as the compile definition
# PCL_SHAPE_MOTIF_APP_<APP> (upper case) = "$<TARGET_FILE:shape_motif_<app>>",
# and the app built before <target>. An app that is not a target (apps not
# built) gets "" (the test skips or fails on it, as it decides).
function(shape_motif_test_apps target)
  foreach(app ${ARGN})
    string(TOUPPER "${app}" upper)
    if(TARGET shape_motif_${app})
      target_compile_definitions(${target} PRIVATE PCL_SHAPE_MOTIF_APP_${upper}="$<TARGET_FILE:shape_motif_${app}>")
      add_dependencies(${target} shape_motif_${app})
    else()
      target_compile_definitions(${target} PRIVATE PCL_SHAPE_MOTIF_APP_${upper}="")
    endif()
  endforeach()
endfunction()

# shape_motif_add_exit_code_tests(<app target> <prefix> <case>...): one CTest
# test <prefix><name> per case "<name>|<comma-separated args>|<exit code>",
# passing when the app run with those arguments exits with that code
# (expect_exit_code.cmake). Nothing when <app target> is not a target.
function(shape_motif_add_exit_code_tests app prefix)
  if(NOT TARGET ${app})
    return()
  endif()
  foreach(case ${ARGN})
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 name)
    list(GET parts 1 args)
    list(GET parts 2 code)
    add_test(NAME ${prefix}${name}
      COMMAND ${CMAKE_COMMAND} -DAPP=$<TARGET_FILE:${app}> "-DARGS=${args}" -DEXPECTED=${code}
              -P ${SHAPE_MOTIF_TESTING_DIR}/expect_exit_code.cmake)
  endforeach()
endfunction()
