# Component pcl_shape_motif::synthetic: OSCD-like depth-camera scans, exact ray
# casting + Nguyen et al. 2012 noise (or active stereo), and candidates of no category.
find_package(ZLIB REQUIRED)
shape_motif_add_component(synthetic
  ray_geometry.cpp
  synthetic_scan.cpp
  synthetic_dataset.cpp
  png_writer.cpp)
target_link_libraries(pcl_shape_motif_synthetic PRIVATE ZLIB::ZLIB)
