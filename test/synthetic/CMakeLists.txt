find_package(ZLIB REQUIRED)
shape_motif_add_gtest(test_synthetic test_synthetic.cpp)
target_link_libraries(test_synthetic PRIVATE ZLIB::ZLIB)
# The app tests run the real binary (skipped when it is not built).
shape_motif_test_apps(test_synthetic synth)
