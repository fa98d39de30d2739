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
# The generator component.
add_executable(consumer_synthetic synthetic.cpp)
target_link_libraries(consumer_synthetic PRIVATE pcl_shape_motif::synthetic)
