#pragma once
/// \file shape_motif_hierarchy.h
/// The shape motif hierarchy ensemble classifier of Mueller & Birk, as one
/// PCL stage: an object candidate (cloud, optional normals, optional
/// pre-computed segments) -> voxel grid -> over-segmentation -> SegmentRefinement
/// (Alg. 1) -> per-point FPFH once, per-segment sums (kappa) -> words of the
/// HierarchicalDictionary -> one motif hierarchy per description level
/// (Alg. 2, Eqs. 1-3) -> ensemble (Alg. 3, Eqs. 4-5): label, confidence and
/// soft responses over the trained categories.
///
/// Usage:
/// \code
///   pcl::shape_motif::ShapeMotifHierarchy<pcl::PointXYZ> smh;
///   smh.train (clouds, labels, {"sack", "can", "box", ...});
///   smh.save ("model.smh");
///   smh.setInputCloud (candidate);
///   pcl::shape_motif::ShapeMotifResult result;
///   if (smh.classify (result))
///     std::cout << result.name << " " << result.confidence << "\n";
/// \endcode
///
/// The template is a thin front door: the point type only matters for
/// reading x, y, z (and the normals, when given). Everything else is the
/// non-template ShapeMotifModel, so instantiating a new point type is cheap.
///
/// This header includes the classifier's other public headers, one per
/// type: shape_motif_parameters.h (ShapeMotifParameters,
/// validateParameters), shape_motif_timings.h (ShapeMotifTimings),
/// object_description.h (ObjectDescription), shape_motif_result.h
/// (ShapeMotifResult) and shape_motif_model.h (ShapeMotifModel).

#include <pcl_shape_motif/object_description.h>
#include <pcl_shape_motif/shape_motif_model.h>
#include <pcl_shape_motif/shape_motif_parameters.h>
#include <pcl_shape_motif/shape_motif_result.h>
#include <pcl_shape_motif/shape_motif_timings.h>

#include <pcl/pcl_base.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pcl
{
namespace shape_motif
{
/** \brief PCL front door of the classifier for point type \a PointT.
 *
 * Input: setInputCloud (one object candidate, plane removed), optional
 * setIndices, setInputNormals (one per point) and setInputSegments
 * (pre-computed segment label per point). classify() runs the whole
 * pipeline; the overload taking a cloud is const and thread-safe.
 */
template <typename PointT>
class ShapeMotifHierarchy : public pcl::PCLBase<PointT>, public ShapeMotifModel
{
public:
  using Ptr = std::shared_ptr<ShapeMotifHierarchy<PointT>>;            ///< Shared pointer.
  using ConstPtr = std::shared_ptr<const ShapeMotifHierarchy<PointT>>; ///< Shared pointer to const.
  using PointCloud = pcl::PointCloud<PointT>;                          ///< Input cloud type.
  using PointCloudPtr = typename PointCloud::Ptr;                      ///< Pointer to an input cloud.
  using PointCloudConstPtr = typename PointCloud::ConstPtr;            ///< Pointer to a const input cloud.
  using NormalCloudConstPtr = pcl::PointCloud<pcl::Normal>::ConstPtr;  ///< Pointer to const normals.
  using SegmentLabels = std::vector<std::uint32_t>;                    ///< One segment label per point.
  using SegmentLabelsConstPtr = std::shared_ptr<const SegmentLabels>;  ///< Pointer to const segment labels.

  ShapeMotifHierarchy () = default;

  /// \brief Normals of the input cloud (same size), optional.
  /// \param[in] normals one normal per input point; null: normals are computed
  void
  setInputNormals (const NormalCloudConstPtr& normals)
  {
    normals_ = normals;
  }
  /// \brief Pre-computed segments: one label per input point (same size), optional.
  /// \param[in] labels one segment label per input point; null: over-segmentation
  void
  setInputSegments (const SegmentLabelsConstPtr& labels)
  {
    segment_labels_ = labels;
  }

  /// \brief Classifies the input candidate. False (result "unknown") on bad input or
  /// an untrained model, with a PCL_ERROR naming the problem.
  /// Uses the indices of setIndices when given, and the input normals and
  /// segments when set.
  /// \param[out] result label, calibrated confidence, familiarity and evidence
  /// \param[out] error when given and classifying fails, the problem as one
  /// sentence (what PCL_ERROR prints, without its prefix; see
  /// ShapeMotifModel::describe)
  /// \return false on an untrained model, no input cloud, normals, segments
  /// or indices that do not fit the cloud, or when a stage fails
  bool
  classify (ShapeMotifResult& result, std::string* error = nullptr);

  /// \brief Const, thread-safe: classifies \a cloud (all its points).
  /// \param[in] cloud the object candidate (plane removed)
  /// \param[out] result label, calibrated confidence, familiarity and evidence
  /// \param[in] normals optional, one per point of \a cloud (null: computed)
  /// \param[in] segment_labels optional pre-computed segment label per point
  /// (null: over-segmentation)
  /// \param[out] error when given and classifying fails, the problem as one
  /// sentence (what PCL_ERROR prints, without its prefix; see
  /// ShapeMotifModel::describe)
  /// \return false (PCL_ERROR) on an untrained model, bad input or when a
  /// stage fails
  bool
  classify (const PointCloudConstPtr& cloud, ShapeMotifResult& result, const NormalCloudConstPtr& normals = nullptr,
            const SegmentLabelsConstPtr& segment_labels = nullptr, std::string* error = nullptr) const;
  using ShapeMotifModel::classify;

  /// \brief Describes \a cloud (front end only; words assigned if trained).
  /// \param[in] cloud the object candidate (plane removed)
  /// \param[out] out the description
  /// \param[in] normals optional, one per point of \a cloud (null: computed)
  /// \param[in] segment_labels optional pre-computed segment label per point
  /// (null: over-segmentation)
  /// \param[out] error when given and describing fails, the problem as one
  /// sentence (see ShapeMotifModel::describe)
  /// \return false (PCL_ERROR) on a null cloud, bad input or when a stage fails
  bool
  describe (const PointCloudConstPtr& cloud, ObjectDescription& out, const NormalCloudConstPtr& normals = nullptr,
            const SegmentLabelsConstPtr& segment_labels = nullptr, std::string* error = nullptr) const;
  using ShapeMotifModel::describe;

  /// \brief Trains on labeled candidates (labels index \a categories), in parallel
  /// over objects; the model does not depend on the thread count.
  /// Candidates that cannot be described are skipped with a PCL_WARN.
  /// The model stores the categories sorted by name, the labels remapped
  /// (see ShapeMotifModel::train): it does not depend on the order of
  /// \a categories.
  /// \param[in] clouds the training candidates
  /// \param[in] labels per candidate, an index into \a categories
  /// \param[in] categories the category names (distinct), in any order
  /// \return false (PCL_ERROR) if clouds and labels are empty or differ in
  /// size, no candidate could be described, or ShapeMotifModel::train fails
  bool
  train (const std::vector<PointCloudConstPtr>& clouds, const std::vector<int>& labels,
         const std::vector<std::string>& categories);
  /// \brief The same for clouds held by non-const pointers (the model is the
  /// same as with the clouds as const pointers).
  /// \param[in] clouds the training candidates
  /// \param[in] labels per candidate, an index into \a categories
  /// \param[in] categories the category names (distinct), in any order
  /// \return false (PCL_ERROR) as the overload taking const pointers
  bool
  train (const std::vector<PointCloudPtr>& clouds, const std::vector<int>& labels,
         const std::vector<std::string>& categories)
  {
    return train (std::vector<PointCloudConstPtr> (clouds.begin (), clouds.end ()), labels, categories);
  }
  using ShapeMotifModel::train;

  /// \brief Incremental learning of one more labeled candidate.
  /// \param[in] cloud the candidate (all its points)
  /// \param[in] label its category, an index into getCategoryNames()
  /// \return false (PCL_ERROR) if it cannot be described or
  /// ShapeMotifModel::addTrainingInstance fails
  bool
  addTrainingInstance (const PointCloudConstPtr& cloud, int label);
  using ShapeMotifModel::addTrainingInstance;

  /// \brief The class name its error messages start with (as PCL's getClassName ()).
  /// \return "ShapeMotifHierarchy"
  const std::string&
  getClassName () const
  {
    return class_name_;
  }

protected:
  /// \brief ShapeMotifModel::classify of a described candidate, with a
  /// sentence on failure.
  /// \param[in,out] object the described candidate
  /// \param[out] result label, calibrated confidence, familiarity and evidence
  /// \param[out] error when given and classifying fails, the problem as one sentence
  /// \return false (PCL_ERROR) when the model cannot classify \a object
  bool
  classifyDescribed (ObjectDescription& object, ShapeMotifResult& result, std::string* error) const;

  /// \brief The x y z of \a cloud (of its \a indices when given), with its
  /// header and sensor pose; all other fields are ignored.
  /// \param[in] cloud the points
  /// \param[in] indices the points to copy, or null for all of them
  /// \return the copy
  static pcl::PointCloud<pcl::PointXYZ>::Ptr
  copyXYZ (const pcl::PointCloud<PointT>& cloud, const pcl::Indices* indices);

  /// \brief PCL_ERROR ("[pcl::shape_motif::<class>::<method>] <why>") and
  /// \a why into *\a error when given.
  /// \param[in] method the failing method's name
  /// \param[in] why the problem as one sentence
  /// \param[out] error when given, receives \a why
  /// \return false
  bool
  reportFailure (const char* method, const std::string& why, std::string* error) const;

  using pcl::PCLBase<PointT>::input_;
  using pcl::PCLBase<PointT>::indices_;

  NormalCloudConstPtr normals_;                    ///< input normals (optional)
  SegmentLabelsConstPtr segment_labels_;           ///< input segment labels (optional)
  std::string class_name_ = "ShapeMotifHierarchy"; ///< name used in error messages
};

} // namespace shape_motif
} // namespace pcl

#ifdef PCL_NO_PRECOMPILE
#include <pcl_shape_motif/impl/shape_motif_hierarchy.hpp>
#endif
