cmake_minimum_required(VERSION 3.16)
# C is enabled on purpose: Debian 12's PCL config pulls VTK, whose config needs
# MPI::MPI_C ("language C is not enabled" with project(... CXX) alone).
project(pcl_shape_motif VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PCL_SHAPE_MOTIF_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PCL_SHAPE_MOTIF_BUILD_APPS "Build the sample apps" ON)
option(PCL_SHAPE_MOTIF_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PCL_SHAPE_MOTIF_FUZZ "Build the libFuzzer targets in test/fuzz (clang only; implies PCL_SHAPE_MOTIF_SANITIZE)" OFF)
option(PCL_SHAPE_MOTIF_WITH_PYTHON "Build the Python module (pybind11, numpy) when they are found" ON)
option(PCL_SHAPE_MOTIF_WITH_TORCH "Build the deep baselines (component deep: cnn_range, pointnet) when libtorch is found" ON)

set(PCL_SHAPE_MOTIF_PCL_COMPONENTS common io search kdtree features filters segmentation sample_consensus)
find_package(PCL 1.13 REQUIRED COMPONENTS ${PCL_SHAPE_MOTIF_PCL_COMPONENTS})
if(NOT "${PCL_VERSION_MAJOR}.${PCL_VERSION_MINOR}" VERSION_EQUAL "1.13")
  message(WARNING "pcl_shape_motif is developed against PCL 1.13, found ${PCL_VERSION}")
endif()
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(OpenMP REQUIRED COMPONENTS CXX)
# The Python module: Debian's pybind11-dev, python3-dev and python3-numpy, for
# Debian's own interpreter (/usr/bin/python3, which has python3-numpy) unless
# Python3_EXECUTABLE says otherwise.
set(PCL_SHAPE_MOTIF_HAVE_PYTHON OFF)
if(PCL_SHAPE_MOTIF_WITH_PYTHON AND PCL_SHAPE_MOTIF_BUILD_APPS)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module NumPy QUIET)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
  if(Python3_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND)
    set(PCL_SHAPE_MOTIF_HAVE_PYTHON ON)
  else()
    message(STATUS "pcl_shape_motif: no Python module (apt-get install pybind11-dev python3-dev python3-numpy)")
  endif()
endif()
# The deep baselines: Debian's libtorch-dev (PyTorch 1.13, CPU). Without it
# everything else builds, and the eval reports the two methods unavailable.
set(PCL_SHAPE_MOTIF_HAVE_DEEP OFF)
if(PCL_SHAPE_MOTIF_WITH_TORCH)
  find_package(Torch QUIET)
  if(Torch_FOUND)
    set(PCL_SHAPE_MOTIF_HAVE_DEEP ON)
  else()
    message(STATUS "pcl_shape_motif: libtorch not found (apt-get install libtorch-dev): no deep baselines")
  endif()
endif()

if(PCL_SHAPE_MOTIF_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PCL_SHAPE_MOTIF_FUZZ needs clang (e.g. CXX=clang++-14 CC=clang-14 from Debian's clang-14 and libclang-rt-14-dev)")
  endif()
  # Coverage instrumentation everywhere; only the fuzz targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
  set(PCL_SHAPE_MOTIF_SANITIZE ON)
endif()
if(PCL_SHAPE_MOTIF_SANITIZE)
  # Eigen picks another allocator under ASan (Memory.h tests __SANITIZE_ADDRESS__),
  # so memory allocated inside Debian's (uninstrumented) libpcl_* would be freed
  # by the wrong routine; pin Eigen's allocator to the one PCL was built with.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
include(GenerateExportHeader)

add_subdirectory(src)
if(PCL_SHAPE_MOTIF_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(PCL_SHAPE_MOTIF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
if(PCL_SHAPE_MOTIF_FUZZ)
  add_subdirectory(test/fuzz)
endif()

# ---- API documentation of the public headers: cmake --build build --target doc ----
# (Debian's doxygen; HTML in build/doc/html). Any Doxygen warning fails the
# build: CI builds it. Every public member is documented, every parameter of
# a documented function too (the internal namespace is left out).
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
  set(DOXYGEN_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/doc)
  set(DOXYGEN_GENERATE_LATEX NO)
  set(DOXYGEN_EXTRACT_ALL NO)
  set(DOXYGEN_WARN_IF_UNDOCUMENTED YES)
  set(DOXYGEN_WARN_NO_PARAMDOC YES)
  set(DOXYGEN_EXCLUDE_SYMBOLS "pcl::shape_motif::internal" "pcl::shape_motif::internal::*")
  set(DOXYGEN_WARN_AS_ERROR FAIL_ON_WARNINGS)
  set(DOXYGEN_JAVADOC_AUTOBRIEF YES)
  set(DOXYGEN_QT_AUTOBRIEF YES)
  set(DOXYGEN_HAVE_DOT NO)
  set(DOXYGEN_QUIET YES)
  set(DOXYGEN_RECURSIVE YES)
  set(DOXYGEN_FILE_PATTERNS *.h)
  set(DOXYGEN_EXCLUDE_PATTERNS */impl/*)
  set(DOXYGEN_MACRO_EXPANSION YES)
  set(DOXYGEN_PREDEFINED PCL_SHAPE_MOTIF_EXPORT=)
  # The main page and the usage page come from doc/.
  set(DOXYGEN_USE_MDFILE_AS_MAINPAGE ${PROJECT_SOURCE_DIR}/doc/mainpage.md)
  doxygen_add_docs(doc ${PROJECT_SOURCE_DIR}/doc/mainpage.md ${PROJECT_SOURCE_DIR}/doc/usage.md
    ${PROJECT_SOURCE_DIR}/include/pcl_shape_motif ${CMAKE_CURRENT_BINARY_DIR}/include/pcl_shape_motif
    COMMENT "API documentation of the public headers (build/doc/html)")
endif()

# ---- install and export (find_package(pcl_shape_motif)) ----
include(CMakePackageConfigHelpers)
set(PCL_SHAPE_MOTIF_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_shape_motif)
set(PCL_SHAPE_MOTIF_INSTALLED pcl_shape_motif pcl_shape_motif_synthetic pcl_shape_motif_evaluation)
set(PCL_SHAPE_MOTIF_NOT_INSTALLED_HEADERS)
if(PCL_SHAPE_MOTIF_HAVE_DEEP)
  list(APPEND PCL_SHAPE_MOTIF_INSTALLED pcl_shape_motif_deep)
else()
  set(PCL_SHAPE_MOTIF_NOT_INSTALLED_HEADERS PATTERN deep EXCLUDE)
endif()
install(TARGETS ${PCL_SHAPE_MOTIF_INSTALLED} EXPORT pcl_shape_motifTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/pcl_shape_motif DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} ${PCL_SHAPE_MOTIF_NOT_INSTALLED_HEADERS})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/pcl_shape_motif/export.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pcl_shape_motif)
install(EXPORT pcl_shape_motifTargets NAMESPACE pcl_shape_motif:: DESTINATION ${PCL_SHAPE_MOTIF_CMAKE_DIR})
configure_package_config_file(cmake/pcl_shape_motifConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/pcl_shape_motifConfig.cmake
  INSTALL_DESTINATION ${PCL_SHAPE_MOTIF_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/pcl_shape_motifConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/pcl_shape_motifConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/pcl_shape_motifConfigVersion.cmake
  DESTINATION ${PCL_SHAPE_MOTIF_CMAKE_DIR})

# ---- pkg-config files, for users without CMake (pkg-config --cflags --libs pcl_shape_motif) ----
# The core requires PCL's own .pc files (Debian's libpcl-dev ships them) and
# links OpenMP, as the CMake target does; each component requires the core.
set(PCL_SHAPE_MOTIF_PKGCONFIG_DIR ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
file(RELATIVE_PATH PC_RELATIVE_PREFIX "/prefix/${PCL_SHAPE_MOTIF_PKGCONFIG_DIR}" "/prefix")
string(REGEX REPLACE "/$" "" PC_RELATIVE_PREFIX "${PC_RELATIVE_PREFIX}")
foreach(pc core synthetic evaluation)
  if(pc STREQUAL "core")
    set(PC_NAME pcl_shape_motif)
    set(PC_DESCRIPTION "Shape categorization of object point clouds by hierarchical shape motifs (PCL plugin)")
    list(TRANSFORM PCL_SHAPE_MOTIF_PCL_COMPONENTS PREPEND "pcl_" OUTPUT_VARIABLE PC_REQUIRES)
    list(JOIN PC_REQUIRES " " PC_REQUIRES)
  else()
    set(PC_NAME pcl_shape_motif_${pc})
    set(PC_DESCRIPTION "pcl_shape_motif ${pc} component")
    set(PC_REQUIRES "pcl_shape_motif = ${PROJECT_VERSION}")
  endif()
  configure_file(cmake/pcl_shape_motif.pc.in ${CMAKE_CURRENT_BINARY_DIR}/${PC_NAME}.pc @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/${PC_NAME}.pc DESTINATION ${PCL_SHAPE_MOTIF_PKGCONFIG_DIR})
endforeach()

# ---- documentation, licence and the example under share/doc/pcl_shape_motif ----
install(FILES LICENSE README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY doc/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
