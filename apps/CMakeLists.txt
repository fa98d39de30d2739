# Sample apps. Exit codes (contract): 0 ok, 2 bad usage or bad input, 1 other failure.
# shape_motif_add_app(<name> <sources>...)
function(shape_motif_add_app name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE pcl_shape_motif Boost::program_options)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

shape_motif_add_app(shape_motif_extract shape_motif_extract.cpp)
shape_motif_add_app(shape_motif_eval shape_motif_eval.cpp)
