# The library mirrors the pipeline; each stage adds its sources from its own folder:
#   segmentation/  over-segmentation, segment graph, SegmentRefinement (paper Alg. 1),
#                  scene candidates (CandidateExtraction, joining parts of one object)
#   description/   per-point FPFH once, per-segment sums -> segment descriptions kappa
#   dictionary/    HierarchicalDictionary (divisive binary k-means, words per level)
#   motif/         motif hierarchies (Alg. 2, Eqs. 1-3) and the ensemble (Eqs. 4-5)
#   classifier/    ShapeMotifHierarchy: the whole pipeline, familiarity, calibration
# Three components, each a library of its own (find_package(pcl_shape_motif
# COMPONENTS synthetic evaluation)); the core pulls in neither:
#   pcl_shape_motif::pcl_shape_motif  the classifier: the stages above, model
#                                     files, datasets of PCD folders
#   pcl_shape_motif::synthetic        synthetic/: the depth-camera scan generator
#   pcl_shape_motif::evaluation       evaluation/: the paper's protocol, the
#                                     baselines, calibration, t-SNE, JSON/HTML reports
add_library(pcl_shape_motif SHARED
  common/version.cpp
  common/atomic_file.cpp
  common/dataset.cpp
  common/labeled_scene.cpp
  common/model_container.cpp)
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

foreach(stage segmentation description dictionary motif classifier)
  add_subdirectory(${stage})
endforeach()

# The internal headers of src/ (binary reader and writer, model container,
# atomic file output, front end, stage internals) for the apps, the
# white-box tests and measurement tools: not installed, not exported; their
# functions are exported from the core.
add_library(pcl_shape_motif_internal INTERFACE)
target_include_directories(pcl_shape_motif_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pcl_shape_motif_internal INTERFACE pcl_shape_motif)

# shape_motif_add_component(<name> <sources>...): library pcl_shape_motif_<name>,
# exported as pcl_shape_motif::<name>, on top of the core.
function(shape_motif_add_component name)
  add_library(pcl_shape_motif_${name} SHARED ${ARGN})
  add_library(pcl_shape_motif::${name} ALIAS pcl_shape_motif_${name})
  set_target_properties(pcl_shape_motif_${name} PROPERTIES
    EXPORT_NAME ${name}
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
    DEFINE_SYMBOL pcl_shape_motif_EXPORTS
    # The core is installed next to it: found from any prefix.
    INSTALL_RPATH "$ORIGIN")
  target_include_directories(pcl_shape_motif_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(pcl_shape_motif_${name} PUBLIC pcl_shape_motif)
endfunction()
add_subdirectory(synthetic)
add_subdirectory(evaluation)
if(PCL_SHAPE_MOTIF_HAVE_DEEP)
  add_subdirectory(deep)
endif()
if(PCL_SHAPE_MOTIF_HAVE_PYTHON)
  add_subdirectory(python)
endif()
