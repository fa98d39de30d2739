#pragma once

#include <pcl_shape_motif/shape_motif_hierarchy.h>

#include <pcl/console/print.h>

#include <algorithm>
#include <string>
#ifdef _OPENMP
#include <omp.h>
#endif
#include <cstddef>

namespace pcl
{
namespace shape_motif
{
/// x, y, z of any PCL point type (all other fields are ignored).
template <typename PointT>
pcl::PointCloud<pcl::PointXYZ>::Ptr
ShapeMotifHierarchy<PointT>::copyXYZ (const pcl::PointCloud<PointT>& cloud, const pcl::Indices* indices)
{
  auto out = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  const std::size_t n = indices ? indices->size () : cloud.size ();
  out->resize (n);
  for (std::size_t i = 0; i < n; ++i)
  {
    const auto& p = cloud[indices ? static_cast<std::size_t> ((*indices)[i]) : i];
    (*out)[i].x = p.x;
    (*out)[i].y = p.y;
    (*out)[i].z = p.z;
  }
  out->is_dense = false;
  out->header = cloud.header;
  out->sensor_origin_ = cloud.sensor_origin_; // normals face the sensor
  out->sensor_orientation_ = cloud.sensor_orientation_;
  return out;
}

template <typename PointT>
bool
ShapeMotifHierarchy<PointT>::reportFailure (const char* method, const std::string& why, std::string* error) const
{
  if (error)
    *error = why;
  PCL_ERROR ("[pcl::shape_motif::%s::%s] %s\n", class_name_.c_str (), method, why.c_str ());
  return false;
}

template <typename PointT>
bool
ShapeMotifHierarchy<PointT>::describe (const PointCloudConstPtr& cloud, ObjectDescription& out,
                                       const NormalCloudConstPtr& normals, const SegmentLabelsConstPtr& segment_labels,
                                       std::string* error) const
{
  if (!cloud)
  {
    out = ObjectDescription ();
    return reportFailure ("describe", "No input cloud given (a null cloud).", error);
  }
  return ShapeMotifModel::describe (copyXYZ (*cloud, nullptr), normals, segment_labels.get (), out, error);
}

template <typename PointT>
bool
ShapeMotifHierarchy<PointT>::classify (const PointCloudConstPtr& cloud, ShapeMotifResult& result,
                                       const NormalCloudConstPtr& normals, const SegmentLabelsConstPtr& segment_labels,
                                       std::string* error) const
{
  result = ShapeMotifResult ();
  if (!isTrained ())
    return reportFailure ("classify", "The model is not trained (train or load one).", error);
  ObjectDescription object;
  if (!describe (cloud, object, normals, segment_labels, error))
    return false;
  return classifyDescribed (object, result, error);
}

template <typename PointT>
bool
ShapeMotifHierarchy<PointT>::classify (ShapeMotifResult& result, std::string* error)
{
  result = ShapeMotifResult ();
  auto fail = [&] (const std::string& why) { return reportFailure ("classify", why, error); };
  // The model first: an untrained one cannot classify whatever the input is.
  if (!isTrained ())
    return fail ("The model is not trained (train or load one).");
  if (!input_)
    return fail ("No input cloud given (setInputCloud).");
  const std::size_t n = input_->size ();
  if (normals_ && normals_->size () != n)
    return fail (std::to_string (normals_->size ()) + " normals given for " + std::to_string (n) + " points.");
  if (segment_labels_ && segment_labels_->size () != n)
    return fail (std::to_string (segment_labels_->size ()) + " segment labels given for " + std::to_string (n) +
                 " points.");
  const pcl::Indices* indices = nullptr;
  if (indices_) // set only through setIndices (initCompute is not used here)
  {
    for (const auto i : *indices_)
      if (i < 0 || static_cast<std::size_t> (i) >= n)
        return fail ("Index " + std::to_string (i) + " is out of range for " + std::to_string (n) + " points.");
    indices = indices_.get ();
  }
  auto xyz = copyXYZ (*input_, indices);
  pcl::PointCloud<pcl::Normal>::Ptr normals;
  std::shared_ptr<SegmentLabels> labels;
  if (normals_)
  {
    normals = std::make_shared<pcl::PointCloud<pcl::Normal>> ();
    for (std::size_t i = 0; i < xyz->size (); ++i)
      normals->push_back ((*normals_)[indices ? static_cast<std::size_t> ((*indices)[i]) : i]);
  }
  if (segment_labels_)
  {
    labels = std::make_shared<SegmentLabels> ();
    for (std::size_t i = 0; i < xyz->size (); ++i)
      labels->push_back ((*segment_labels_)[indices ? static_cast<std::size_t> ((*indices)[i]) : i]);
  }
  ObjectDescription object;
  if (!ShapeMotifModel::describe (xyz, normals, labels.get (), object, error))
    return false;
  return classifyDescribed (object, result, error);
}

template <typename PointT>
bool
ShapeMotifHierarchy<PointT>::classifyDescribed (ObjectDescription& object, ShapeMotifResult& result,
                                                std::string* error) const
{
  if (ShapeMotifModel::classify (object, result))
    return true;
  return reportFailure ("classify",
                        "The motif hierarchies could not classify the object candidate (" +
                            std::to_string (object.graph.size ()) + " described segments).",
                        error);
}

template <typename PointT>
bool
ShapeMotifHierarchy<PointT>::train (const std::vector<PointCloudConstPtr>& clouds, const std::vector<int>& labels,
                                    const std::vector<std::string>& categories)
{
  if (clouds.size () != labels.size () || clouds.empty ())
  {
    PCL_ERROR ("[pcl::shape_motif::%s::train] %zu clouds and %zu labels given.\n", class_name_.c_str (), clouds.size (),
               labels.size ());
    return false;
  }
  // Describe in parallel; each object is described independently and stored
  // at its own index, so the model does not depend on the thread count.
  std::vector<ObjectDescription> objects (clouds.size ());
  std::vector<char> ok (clouds.size (), 0);
  const int n = static_cast<int> (clouds.size ());
  int threads = static_cast<int> (threads_);
#ifdef _OPENMP
  if (threads <= 0)
    threads = omp_get_max_threads ();
#endif
  threads = std::max (threads, 1);
#pragma omp parallel for schedule(dynamic) num_threads(threads)
  for (int i = 0; i < n; ++i)
    ok[static_cast<std::size_t> (i)] =
        describe (clouds[static_cast<std::size_t> (i)], objects[static_cast<std::size_t> (i)]) ? 1 : 0;
  std::vector<ObjectDescription> usable;
  std::vector<int> usable_labels;
  for (std::size_t i = 0; i < objects.size (); ++i)
  {
    if (!ok[i])
    {
      PCL_WARN ("[pcl::shape_motif::%s::train] Training object %zu could not be described; skipped.\n",
                class_name_.c_str (), i);
      continue;
    }
    usable.push_back (std::move (objects[i]));
    usable_labels.push_back (labels[i]);
  }
  if (usable.empty ())
  {
    PCL_ERROR ("[pcl::shape_motif::%s::train] No training object could be described.\n", class_name_.c_str ());
    return false;
  }
  return ShapeMotifModel::train (usable, usable_labels, categories);
}

template <typename PointT>
bool
ShapeMotifHierarchy<PointT>::addTrainingInstance (const PointCloudConstPtr& cloud, int label)
{
  ObjectDescription object;
  if (!describe (cloud, object))
    return false;
  return ShapeMotifModel::addTrainingInstance (object, label);
}

} // namespace shape_motif
} // namespace pcl

#define PCL_INSTANTIATE_ShapeMotifHierarchy(T)                                                                         \
  template class PCL_SHAPE_MOTIF_EXPORT pcl::shape_motif::ShapeMotifHierarchy<T>;
