# Synthetic OSCD-like Kinect scans (issue 3): exact ray casting + Nguyen et al. 2012 noise.
find_package(ZLIB REQUIRED)
target_sources(pcl_shape_motif PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/ray_geometry.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/synthetic_scan.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/synthetic_dataset.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/png_writer.cpp)
target_link_libraries(pcl_shape_motif PRIVATE ZLIB::ZLIB)
