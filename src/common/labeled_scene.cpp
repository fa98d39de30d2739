#include <pcl_shape_motif/dataset.h>
#include <pcl_shape_motif/labeled_scene.h>

#include "pcd_viewpoint.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>

#include <cmath>
#include <map>

namespace pcl
{
namespace shape_motif
{
std::vector<LabeledObject>
extractLabeledObjects (const pcl::PointCloud<pcl::PointXYZRGBL>& scene, std::size_t min_points)
{
  std::map<std::uint32_t, LabeledObject> objects;
  for (std::size_t i = 0; i < scene.size (); ++i)
  {
    const auto& p = scene[i];
    if (p.label < 20 || !std::isfinite (p.x) || !std::isfinite (p.y) || !std::isfinite (p.z))
      continue;
    auto& obj = objects[p.label / 10];
    obj.id = p.label / 10;
    obj.indices.push_back (static_cast<pcl::index_t> (i));
    obj.part_labels.push_back (p.label);
  }
  std::vector<LabeledObject> out;
  for (auto& kv : objects)
    if (kv.second.indices.size () >= min_points)
      out.push_back (std::move (kv.second));
  return out;
}

bool
loadLabeledScene (const std::string& path, pcl::PointCloud<pcl::PointXYZRGBL>& scene, std::string* error)
{
  scene.clear ();
  // PCDReader 1.13 accepts some non-PCD text files and then crashes in read():
  // check the header first.
  if (!checkPcdFile (path, error))
    return false;
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  // Read the header first: PCDReader logs and fails on garbage, but it does not
  // say which fields are missing.
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  if (reader.read (path, blob, origin, orientation, version) < 0)
  {
    if (error)
      *error = "'" + path + "' is not a readable PCD file";
    return false;
  }
  if (!internal::usableViewpoint (origin, orientation))
  {
    if (error)
      *error = "'" + path + "': the VIEWPOINT position is not finite";
    return false;
  }
  bool has_x = false, has_y = false, has_z = false, has_label = false;
  for (const auto& f : blob.fields)
  {
    has_x |= f.name == "x";
    has_y |= f.name == "y";
    has_z |= f.name == "z";
    has_label |= f.name == "label";
  }
  if (!has_x || !has_y || !has_z || !has_label)
  {
    if (error)
      *error = "'" + path + "' lacks the " + std::string (!has_label ? "label" : "x/y/z") + " field";
    return false;
  }
  pcl::fromPCLPointCloud2 (blob, scene);
  // The sensor pose in the scene's frame: the objects cut from it keep it.
  scene.sensor_origin_ = origin;
  scene.sensor_orientation_ = orientation;
  return true;
}

} // namespace shape_motif
} // namespace pcl
