# A downstream project as a user writes it: find_package + imported targets.
cmake_minimum_required(VERSION 3.16)
# C is needed: PCL's config pulls VTK, whose config needs MPI::MPI_C.
project(pcl_shape_motif_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(pcl_shape_motif REQUIRED COMPONENTS synthetic evaluation)
# The core alone: no generator, no report code.
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE pcl_shape_motif::pcl_shape_motif)
# The templates instantiated from the installed headers (PCL_NO_PRECOMPILE)
# for a point type the package does not precompile.
# PCL_NO_PRECOMPILE compiles FLANN's header code (its LZ4 serialization)
# into the consumer itself, and Debian's FLANN target does not pass LZ4 on.
find_library(LZ4_LIBRARY lz4)
add_executable(consumer_templates templates.cpp)
target_link_libraries(consumer_templates PRIVATE pcl_shape_motif::pcl_shape_motif ${LZ4_LIBRARY})
# The generator component.
add_executable(consumer_synthetic synthetic.cpp)
target_link_libraries(consumer_synthetic PRIVATE pcl_shape_motif::synthetic)
