#pragma once
// Object candidates of a scene whose support plane is removed: Euclidean
// clusters, each split where its surfaces meet concavely (LCCP on supervoxels),
// so that objects that touch or stand close become candidates of their own;
// then the parts of one object (a container's inside and outside, the pieces
// of a box hidden in between by a nearer one) are joined again.

#include <pcl_shape_motif/export.h>

#include <pcl/PointIndices.h>
#include <pcl/pcl_base.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pcl
{
namespace shape_motif
{
/// How CandidateExtraction splits the points off the plane into candidates.
enum class CandidateMethod : std::uint8_t
{
  /// Euclidean clusters, each cut at concave boundaries between its
  /// supervoxels (pcl::LCCPSegmentation): the default.
  CONVEXITY,
  /// Euclidean clusters alone (pcl::EuclideanClusterExtraction), as a plain
  /// PCL pipeline makes them: touching objects stay one candidate.
  EUCLIDEAN
};

/// Parameters of CandidateExtraction; the defaults are the ones measured on
/// the mOSD learn scenes (doc/scenes.md).
struct CandidateExtractionParameters
{
  CandidateMethod method = CandidateMethod::CONVEXITY; ///< how clusters are split
  float cluster_tolerance = 0.015f;                    ///< Euclidean clustering distance [m]
  std::size_t min_points = 500;                        ///< smallest candidate (points)
  std::size_t max_points = 200000;                     ///< largest cluster kept (points); larger ones are dropped
  float voxel_resolution = 0.0075f;                    ///< supervoxels' voxel leaf [m]
  float seed_resolution = 0.03f;                       ///< supervoxels' seed spacing [m]
  float concavity_tolerance = 28.0f;                   ///< LCCP: a joint concave by more than this (degrees) cuts
  /// LCCP's extended convexity: a convex joint holds only when the two
  /// supervoxels also share this many convexly joined neighbours (0: the plain
  /// criterion, which noisy normals at a joint's ends let through).
  std::uint32_t k_factor = 1;
  /// LCCP's smallest segment (supervoxels); smaller ones join a neighbour.
  std::uint32_t min_segment_supervoxels = 3;
  /// Interiors: a part whose surface is hollow toward the sensor (the inside
  /// of a bowl or a pot seen over its rim) joins the nearest part that is
  /// nearer to the sensor, when one is within interior_max_gap. A container's
  /// inside and outside meet only at the rim, convexly at a fold that LCCP
  /// cannot see, or not at all when the rim hides the joint.
  bool merge_interiors = true;
  /// Hollowness from which a part is an interior, in (0, 1]: the mean of
  /// n . (c - x) / rms |c - x| over its points (normals toward the sensor,
  /// c its centroid); convex surfaces score below 0, flat ones about 0.
  float interior_min_hollowness = 0.15f;
  float interior_max_gap = 0.06f; ///< largest distance from an interior to its part [m]
  /// Occluded surfaces: two parts with faces on one plane join when the plane
  /// between them is hidden from the sensor by something nearer (a box seen
  /// on both sides of a box standing on it or in front of it).
  bool merge_occluded = true;
  float occlusion_max_gap = 0.25f; ///< widest hidden stretch of plane between the two [m]
};

/// \brief Checks \a params: positive distances and resolutions, seed
/// resolution above the voxel resolution, 1 <= min_points <= max_points,
/// concavity tolerance in [0, 90], interior hollowness in (0, 1] and a gap >= 0.
/// \param[in] params the parameters to check
/// \param[out] why when given and the check fails, the problem in one sentence
/// \return true when the parameters can be used
PCL_SHAPE_MOTIF_EXPORT bool
validateCandidateParameters (const CandidateExtractionParameters& params, std::string* why = nullptr);

/** \brief Object candidates of a scene whose support plane has been removed
 * (give the indices of the points off the plane with setIndices, or a cloud
 * without it).
 *
 * The points are clustered with pcl::EuclideanClusterExtraction; with
 * CandidateMethod::CONVEXITY (the default) each cluster is then
 * over-segmented into supervoxels (pcl::SupervoxelClustering) and cut where
 * neighbouring supervoxels meet concavely (pcl::LCCPSegmentation): two cans
 * standing side by side, a box on a box. With merge_interiors (the default)
 * the inside of a container seen over its rim then joins the part in front
 * of it (its outside), seen from the input cloud's sensor_origin_.
 * Candidates come largest first
 * (ties: smallest first index), each with sorted indices into the input
 * cloud; the result does not depend on the thread count.
 */
template <typename PointT>
class CandidateExtraction : public pcl::PCLBase<PointT>
{
public:
  using PointCloudConstPtr = typename pcl::PointCloud<PointT>::ConstPtr; ///< the input cloud

  CandidateExtraction () = default;

  /// \brief The parameters (checked by extract, see validateCandidateParameters).
  /// \param[in] params the parameters to use
  void
  setParameters (const CandidateExtractionParameters& params)
  {
    params_ = params;
  }

  /// \brief The parameters in use.
  /// \return the parameters
  const CandidateExtractionParameters&
  getParameters () const
  {
    return params_;
  }

  /// \brief Splits the input (its indices, when set) into object candidates.
  /// Non-finite points are left out.
  /// \param[out] candidates the candidates, largest first (cleared first)
  /// \return false (PCL_ERROR naming the problem) without an input cloud,
  /// with invalid parameters or indices out of range; true otherwise, also
  /// when no candidate was found
  bool
  extract (std::vector<pcl::PointIndices>& candidates);

  /// \brief The class name its error messages start with (as PCL's getClassName ()).
  /// \return "CandidateExtraction"
  const char*
  getClassName () const
  {
    return "CandidateExtraction";
  }

protected:
  using pcl::PCLBase<PointT>::input_;
  using pcl::PCLBase<PointT>::indices_;
  using pcl::PCLBase<PointT>::use_indices_;

  CandidateExtractionParameters params_; ///< the parameters
};

/// \brief The work of CandidateExtraction on x y z points (every template
/// instance copies its points and calls it).
/// \param[in] cloud the points
/// \param[in] indices the points to split (all finite)
/// \param[in] params checked parameters
/// \param[in] sensor the sensor's position in the cloud's frame (interiors face it)
/// \param[out] candidates the candidates, largest first
PCL_SHAPE_MOTIF_EXPORT void
extractCandidates (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, const pcl::Indices& indices,
                   const CandidateExtractionParameters& params, const Eigen::Vector3f& sensor,
                   std::vector<pcl::PointIndices>& candidates);
} // namespace shape_motif
} // namespace pcl

#ifdef PCL_NO_PRECOMPILE
#include <pcl_shape_motif/impl/candidate_extraction.hpp>
#endif
