#pragma once
/// \file labeled_scene.h
/// Object candidates of a labeled scene in the mOSD scheme (Richtsfeld et al.,
/// Object Segmentation Database): label 0 = invalid, 1..9 = supporting table,
/// labels >= 20 = parts of objects with object id = label / 10.

#include <pcl_shape_motif/export.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pcl
{
namespace shape_motif
{
/// One labeled object of a scene.
struct LabeledObject
{
  /// Object id (label / 10).
  std::uint32_t id = 0;
  /// Indices of the object's finite points in the scene cloud, ascending.
  pcl::Indices indices;
  /// Part label (the scene's label value) of each point in \a indices.
  std::vector<std::uint32_t> part_labels;
};

/// \brief Splits \a scene into its labeled objects (ascending id).
/// Drops table
/// labels 1..9, label 0 and non-finite points; objects with fewer than
/// \a min_points finite points are left out.
/// \param[in] scene the labeled scene (mOSD label scheme)
/// \param[in] min_points minimum number of finite points an object needs to be kept
/// \return the kept objects, ascending by id (empty if there are none)
PCL_SHAPE_MOTIF_EXPORT std::vector<LabeledObject>
extractLabeledObjects (const pcl::PointCloud<pcl::PointXYZRGBL>& scene, std::size_t min_points = 500);

/// \brief Loads a PCD scene with a label field (e.g. FIELDS label x y z rgba).
/// Its objects are then extracted with extractLabeledObjects(). Returns false
/// with a message in \a error when the
/// file cannot be read or lacks x/y/z or label fields.
/// \param[in] path the PCD file
/// \param[out] scene the loaded points (cleared first, so empty on failure)
/// \param[out] error if not null, receives the reason of a failure
/// \return true on success, false on failure
PCL_SHAPE_MOTIF_EXPORT bool
loadLabeledScene (const std::string& path, pcl::PointCloud<pcl::PointXYZRGBL>& scene, std::string* error = nullptr);

} // namespace shape_motif
} // namespace pcl
