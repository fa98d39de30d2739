# Sample apps. Exit codes (contract): 0 ok, 2 bad usage or bad input, 1 other failure.
# shape_motif_add_app(<name> <sources>...)
find_package(nlohmann_json 3 REQUIRED)

# What the apps share (command line, exit codes, progress, statistics,
# model and dataset description, the gap report): one static library,
# compiled once, not installed. The eval's method registry is a library of
# its own, so that only the apps that evaluate pull in the evaluation
# component.
add_library(shape_motif_apps_common STATIC
  common/app_util.cpp
  common/stats.cpp
  common/model_io.cpp
  common/gap_report.cpp
  common/work_floor.cpp)
# pcl_shape_motif_internal: the apps save through src/common/atomic_file.h.
target_link_libraries(shape_motif_apps_common PUBLIC pcl_shape_motif pcl_shape_motif_internal Boost::program_options
                      nlohmann_json::nlohmann_json PRIVATE OpenMP::OpenMP_CXX)
target_include_directories(shape_motif_apps_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
add_library(shape_motif_apps_eval STATIC
  common/shape_motif_method.cpp
  common/incremental_curve.cpp
  common/eval_methods.cpp)
target_link_libraries(shape_motif_apps_eval PUBLIC shape_motif_apps_common pcl_shape_motif::evaluation
                      PRIVATE OpenMP::OpenMP_CXX)
if(PCL_SHAPE_MOTIF_HAVE_DEEP)
  target_link_libraries(shape_motif_apps_eval PUBLIC pcl_shape_motif::deep)
  target_compile_definitions(shape_motif_apps_eval PRIVATE PCL_SHAPE_MOTIF_HAVE_DEEP)
endif()

# shape_motif_add_app(<name> <sources>... [LINK <libraries>...]): an app on
# top of shape_motif_apps_common, installed.
function(shape_motif_add_app name)
  cmake_parse_arguments(ARG "" "" "LINK" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE shape_motif_apps_common ${ARG_LINK})
  # Installed apps find the installed library next to them, from any prefix.
  set_target_properties(${name} PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

shape_motif_add_app(shape_motif_segment_demo shape_motif_segment_demo.cpp LINK pcl_shape_motif::synthetic)
shape_motif_add_app(shape_motif_synth shape_motif_synth.cpp LINK pcl_shape_motif::synthetic)
shape_motif_add_app(shape_motif_extract shape_motif_extract.cpp)
shape_motif_add_app(shape_motif_train shape_motif_train.cpp)
shape_motif_add_app(shape_motif_classify shape_motif_classify.cpp)
shape_motif_add_app(shape_motif_eval shape_motif_eval.cpp LINK shape_motif_apps_eval)
shape_motif_add_app(shape_motif_scene shape_motif_scene.cpp LINK pcl_shape_motif::evaluation)
shape_motif_add_app(shape_motif_merge shape_motif_merge.cpp)
shape_motif_add_app(shape_motif_bench shape_motif_bench.cpp LINK pcl_shape_motif::synthetic)
if(PCL_SHAPE_MOTIF_HAVE_DEEP)
  shape_motif_add_app(shape_motif_deep shape_motif_deep.cpp LINK pcl_shape_motif::deep)
endif()
shape_motif_add_app(shape_motif_gap shape_motif_gap.cpp)
