# Sample apps. Exit codes (contract): 0 ok, 2 bad usage or bad input, 1 other failure.
# shape_motif_add_app(<name> <sources>...)
find_package(nlohmann_json 3 REQUIRED)

function(shape_motif_add_app name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE pcl_shape_motif pcl_shape_motif::synthetic pcl_shape_motif::evaluation
                        Boost::program_options nlohmann_json::nlohmann_json)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # Installed apps find the installed library next to them, from any prefix.
  set_target_properties(${name} PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

shape_motif_add_app(shape_motif_segment_demo shape_motif_segment_demo.cpp)
shape_motif_add_app(shape_motif_synth shape_motif_synth.cpp)
shape_motif_add_app(shape_motif_extract shape_motif_extract.cpp)
shape_motif_add_app(shape_motif_train shape_motif_train.cpp)
shape_motif_add_app(shape_motif_classify shape_motif_classify.cpp)
shape_motif_add_app(shape_motif_eval shape_motif_eval.cpp)
shape_motif_add_app(shape_motif_scene shape_motif_scene.cpp)
shape_motif_add_app(shape_motif_merge shape_motif_merge.cpp)
shape_motif_add_app(shape_motif_bench shape_motif_bench.cpp)
shape_motif_add_app(shape_motif_gap shape_motif_gap.cpp common/gap_report.cpp)
