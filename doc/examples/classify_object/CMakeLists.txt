cmake_minimum_required(VERSION 3.16)
# C as well as CXX: Debian's PCL config pulls in VTK, whose config needs MPI's C target.
project(classify_object LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(pcl_shape_motif REQUIRED)
add_executable(classify_object main.cpp)
target_link_libraries(classify_object PRIVATE pcl_shape_motif::pcl_shape_motif)
