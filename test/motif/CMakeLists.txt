# canonical_form.cpp is compiled in as well: its functions are internal
# (hidden in the shared library) but tested directly.
shape_motif_add_gtest(test_motif
  test_motif.cpp
  test_motif_synthetic.cpp
  ${PROJECT_SOURCE_DIR}/src/motif/canonical_form.cpp)
