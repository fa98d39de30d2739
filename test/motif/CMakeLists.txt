shape_motif_add_gtest(test_motif
  test_motif.cpp
  test_motif_synthetic.cpp
  test_condensation.cpp)

# Timing tool for the report / eval (not run by CTest).
add_executable(bench_motif bench_motif.cpp)
target_link_libraries(bench_motif PRIVATE pcl_shape_motif pcl_shape_motif_internal)
target_include_directories(bench_motif PRIVATE ${PROJECT_SOURCE_DIR}/test)

# Cross-check and timing of the canonical form against nauty's canonical
# labelling, when Debian's libnauty2-dev is installed (a test dependency only).
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(NAUTY IMPORTED_TARGET nauty)
endif()
if(NAUTY_FOUND)
  add_library(nauty_oracle STATIC nauty_oracle.cpp)
  target_link_libraries(nauty_oracle PUBLIC PkgConfig::NAUTY)
  shape_motif_add_gtest(test_canonical_form_nauty test_canonical_form_nauty.cpp)
  target_link_libraries(test_canonical_form_nauty PRIVATE nauty_oracle pcl_shape_motif_internal)
  add_executable(bench_canonical_form bench_canonical_form.cpp)
  target_link_libraries(bench_canonical_form PRIVATE nauty_oracle pcl_shape_motif pcl_shape_motif_internal)
else()
  message(STATUS "nauty (libnauty2-dev) not found: the canonical form is not cross-checked against nauty")
endif()
