#pragma once
/// \file voxel_grid.h
/// The voxel grid every object candidate goes through first
/// (ShapeMotifParameters::voxel_leaf), for tools that want the same points.

#include <pcl_shape_motif/export.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <vector>

namespace pcl
{
namespace shape_motif
{
/** \brief Voxel-grid downsampling by sorting 64-bit voxel keys (cell
 * floor(p / leaf) per axis). pcl::VoxelGrid packs voxel coordinates into
 * 32-bit ints and silently returns the input unchanged when a wide candidate
 * (a wall, a floor) overflows them at a 5 mm leaf; this keeps the cost bounded
 * for any extent. Points of one voxel (and, when \a labels is given, of one
 * label) are averaged in double precision; normals likewise, then
 * re-normalized (NaN when none is finite). Output order: by (label, voxel
 * key), hence deterministic. \a in must hold finite points only.
 * \param[in] in the points (finite)
 * \param[in] normals optional, one per point of \a in
 * \param[in] labels optional, one per point of \a in
 * \param[in] leaf voxel edge [m], > 0
 * \param[out] out the voxel centroids
 * \param[out] out_normals filled when given (and \a normals is given)
 * \param[out] out_labels filled when given
 */
PCL_SHAPE_MOTIF_EXPORT void
voxelGrid (const pcl::PointCloud<pcl::PointXYZ>& in, const pcl::PointCloud<pcl::Normal>* normals,
           const std::vector<std::uint32_t>* labels, float leaf, pcl::PointCloud<pcl::PointXYZ>& out,
           pcl::PointCloud<pcl::Normal>* out_normals = nullptr, std::vector<std::uint32_t>* out_labels = nullptr);

} // namespace shape_motif
} // namespace pcl
