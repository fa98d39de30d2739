#pragma once
// The work of the FPFH pass counted and timed alone: per object the points,
// the neighbour visits of the normals and the pair features of the FPFH, and
// a tight loop that does only their arithmetic on lists searched beforehand
// (the floor a faster front end is read against, "x the floor").
#include <pcl_shape_motif/point_neighbourhoods.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstddef>

namespace shape_motif_apps
{
struct WorkFloor
{
  std::size_t points = 0;        ///< points of the candidate (5 mm voxels)
  std::size_t normal_visits = 0; ///< neighbours visited by the normals (within the normal radius, self included)
  std::size_t pair_features = 0; ///< point pairs within the FPFH radius (self excluded): one SPFH feature each,
                                 ///< and one weighted sum of the FPFH each
  double floor_ms = 0.0;         ///< the arithmetic alone, fastest of the repeats [ms]
};

/// \brief Counts and times the normals + SPFH + FPFH arithmetic of \a cloud on
/// \a neighbourhoods (made with a radius of at least \a fpfh_radius and
/// \a normal_radius), \a repeats times, one thread.
WorkFloor
measureWorkFloor (const pcl::PointCloud<pcl::PointXYZ>& cloud,
                  const pcl::shape_motif::PointNeighbourhoods& neighbourhoods, double normal_radius, double fpfh_radius,
                  int repeats);
} // namespace shape_motif_apps
