# libFuzzer targets, built with -DPCL_SHAPE_MOTIF_FUZZ=ON (clang
# only; implies PCL_SHAPE_MOTIF_SANITIZE). Run, e.g. for 60 s each:
#   build/test/fuzz/fuzz_model_loader -max_total_time=60 test/fuzz/corpus/model
#   build/test/fuzz/fuzz_object_graph -max_total_time=60 test/fuzz/corpus/cloud
# (pass a scratch folder first to keep new inputs out of the repository:
#   fuzz_x -max_total_time=60 /tmp/new_corpus test/fuzz/corpus/x)
foreach(target fuzz_model_loader fuzz_object_graph)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE pcl_shape_motif pcl_shape_motif_internal)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/test)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(shape_motif_fuzzers DEPENDS fuzz_model_loader fuzz_object_graph)

# Regenerates the seed corpus: make_seeds test/fuzz/corpus
add_executable(make_seeds make_seeds.cpp)
target_link_libraries(make_seeds PRIVATE pcl_shape_motif pcl_shape_motif_internal)
target_include_directories(make_seeds PRIVATE ${PROJECT_SOURCE_DIR}/test)
