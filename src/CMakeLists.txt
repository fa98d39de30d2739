# The library mirrors the pipeline; each stage adds its sources from its own folder:
#   segmentation/  over-segmentation, segment graph, SegmentRefinement (paper Alg. 1)
#   description/   per-point FPFH once, per-segment sums -> segment descriptions kappa
#   dictionary/    HierarchicalDictionary (divisive binary k-means, words per level)
#   motif/         motif hierarchies (Alg. 2, Eqs. 1-3) and the ensemble (Eqs. 4-5)
#   synthetic/     Kinect-noise 2.5D scans of the seven shape categories
add_library(pcl_shape_motif SHARED
  common/version.cpp
  common/atomic_file.cpp
  common/labeled_scene.cpp)
add_library(pcl_shape_motif::pcl_shape_motif ALIAS pcl_shape_motif)
set_target_properties(pcl_shape_motif PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
generate_export_header(pcl_shape_motif
  BASE_NAME PCL_SHAPE_MOTIF
  EXPORT_FILE_NAME ${PROJECT_BINARY_DIR}/include/pcl_shape_motif/export.h)
target_include_directories(pcl_shape_motif
  PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# PCL 1.13 exports plain (non-namespaced) imported targets carrying includes,
# Boost, FLANN and Eigen; linking them keeps PCL's compile flags (Eigen alignment).
target_link_libraries(pcl_shape_motif
  PUBLIC pcl_common pcl_io pcl_search pcl_kdtree pcl_features pcl_filters
         pcl_segmentation pcl_sample_consensus OpenMP::OpenMP_CXX)
target_compile_definitions(pcl_shape_motif PRIVATE PCL_SHAPE_MOTIF_VERSION_STRING="${PROJECT_VERSION}")

foreach(stage segmentation description dictionary motif synthetic evaluation)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()
