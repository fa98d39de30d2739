# The Python module pcl_shape_motif (pybind11, numpy), on Debian's
# pybind11-dev, python3-dev and python3-numpy. Built into
# <build>/python/pcl_shape_motif (put <build>/python on PYTHONPATH to use it
# from the build tree) and installed into the prefix's
# lib/python3/dist-packages, Debian's folder for Python 3 modules.
# NO_EXTRAS: no link-time optimization (a serial LTO link costs minutes on 2 cores).
pybind11_add_module(pcl_shape_motif_python NO_EXTRAS module.cpp)
set_target_properties(pcl_shape_motif_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/pcl_shape_motif
  # Installed beside the other Python modules: the library from the prefix's lib.
  INSTALL_RPATH "$ORIGIN/../../..")
target_include_directories(pcl_shape_motif_python PRIVATE ${PROJECT_SOURCE_DIR}/apps)
target_link_libraries(pcl_shape_motif_python PRIVATE shape_motif_apps_common pcl_shape_motif::synthetic
                      OpenMP::OpenMP_CXX)
configure_file(pcl_shape_motif/__init__.py ${PROJECT_BINARY_DIR}/python/pcl_shape_motif/__init__.py COPYONLY)
set(PCL_SHAPE_MOTIF_PYTHON_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages CACHE STRING
  "Where the Python module is installed, relative to the prefix")
install(TARGETS pcl_shape_motif_python LIBRARY DESTINATION ${PCL_SHAPE_MOTIF_PYTHON_DIR}/pcl_shape_motif)
install(FILES pcl_shape_motif/__init__.py DESTINATION ${PCL_SHAPE_MOTIF_PYTHON_DIR}/pcl_shape_motif)
