#pragma once
/// \file over_segmentation.h
/// Over-segmentation front-end: splits one object candidate into small surface
/// patches (the input of the segment graph and of SegmentRefinement, paper
/// Alg. 1). One interface, three back-ends:
///  - RegionGrowingOverSegmentation: pcl::RegionGrowing with a tight
///    smoothness angle (patches follow the surface normals);
///  - SupervoxelOverSegmentation: pcl::SupervoxelClustering (VCCS); the cloud
///    is copied to PointXYZ first, since PCL 1.13 precompiles supervoxels for
///    XYZ/XYZRGB/XYZRGBA only, and colour is not used (shape only);
///  - SeededGrowingOverSegmentation: VCCS's seeds and distance grown over the
///    shared point neighbourhoods (point_neighbourhoods.h), about 3x cheaper
///    than VCCS, slightly worse on the mOSD cans.
///
/// Defaults were chosen on the mOSD learn objects at a 5 mm voxel grid with
/// normals of radius 1.5 cm.
/// NaN policy: points with a non-finite position or normal are left out of
/// every patch.

#include <pcl_shape_motif/common.h>
#include <pcl_shape_motif/export.h>
#include <pcl_shape_motif/point_neighbourhoods.h>
#include <pcl_shape_motif/segment_graph.h>

#include <pcl/pcl_base.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <string>
#include <vector>

namespace pcl
{
namespace shape_motif
{
/// Which over-segmentation back-end to use (see ObjectSegmentationParameters).
enum class OverSegmentationMethod
{
  REGION_GROWING, ///< pcl::RegionGrowing; see RegionGrowingOverSegmentation.
  SUPERVOXELS,    ///< pcl::SupervoxelClustering (VCCS); see SupervoxelOverSegmentation.
  /// Seeded growing over the shared point neighbourhoods (VCCS's seeds and
  /// distance, without VCCS's own octree and voxel normals); see
  /// SeededGrowingOverSegmentation.
  SEEDED_GROWING
};

/// Parameters of the two back-ends (lengths in metres, angles in radians).
struct OverSegmentationParameters
{
  // pcl::RegionGrowing
  float rg_smoothness_angle = 0.0698f;  ///< 4 deg between neighbour normals
  float rg_curvature_threshold = 0.02f; ///< points above do not grow regions
  unsigned rg_neighbours = 12;          ///< k nearest neighbours of region growing (at least 1 is used)
  // pcl::SupervoxelClustering; the seeded growing uses the same seed
  // resolution and importances, and 2 x sv_voxel_resolution as its
  // neighbour radius (the 26-neighbourhood of a VCCS voxel is <= 1.73 x).
  float sv_voxel_resolution = 0.005f; ///< VCCS voxel resolution [m]
  float sv_seed_resolution = 0.02f;   ///< VCCS seed resolution [m]
  float sv_spatial_importance = 1.0f; ///< weight of the spatial distance in the VCCS distance
  float sv_normal_importance = 4.0f;  ///< weight of the normal difference in the VCCS distance
};

/// \brief pcl::NormalEstimation normals (KdTree, radius \a radius) of the
/// points \a valid of \a cloud, scattered back to one normal per point of
/// \a cloud (what OverSegmentation::segment computes when no normals are given
/// and no shared neighbourhoods cover the radius).
/// \param[in] cloud the cloud; the whole cloud is the search surface
/// \param[in] valid the points to estimate normals for
/// \param[in] radius normal estimation radius [m]
/// \param[out] normals cloud->size () normals, NaN for the points not in \a valid
PCL_SHAPE_MOTIF_EXPORT void
computeNormals (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, const pcl::Indices& valid, float radius,
                pcl::PointCloud<pcl::Normal>& normals);

/// \brief The back-end of RegionGrowingOverSegmentation: pcl::RegionGrowing
/// patches of the points \a valid.
/// \param[in] cloud the cloud
/// \param[in] normals one normal per point of \a cloud
/// \param[in] valid the points to split, with a finite position and normal
/// \param[in] params the rg_* parameters
/// \param[out] patches index lists into \a cloud (not canonicalized)
/// \return false if \a valid is empty or region growing yields no patch
PCL_SHAPE_MOTIF_EXPORT bool
regionGrowingPatches (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                      const pcl::PointCloud<pcl::Normal>::ConstPtr& normals, const pcl::Indices& valid,
                      const OverSegmentationParameters& params, std::vector<pcl::Indices>& patches);

/// \brief The back-end of SupervoxelOverSegmentation: supervoxel (VCCS)
/// patches of the points \a valid; points VCCS leaves unlabeled join the
/// patch of their nearest labeled point.
/// \param[in] cloud the cloud
/// \param[in] normals one normal per point of \a cloud
/// \param[in] valid the points to split, with a finite position and normal
/// \param[in] params the sv_* parameters
/// \param[out] patches index lists into \a cloud (not canonicalized)
/// \return false if \a valid is empty or VCCS labels no cloud
PCL_SHAPE_MOTIF_EXPORT bool
supervoxelPatches (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                   const pcl::PointCloud<pcl::Normal>::ConstPtr& normals, const pcl::Indices& valid,
                   const OverSegmentationParameters& params, std::vector<pcl::Indices>& patches);

/// \brief The back-end of SeededGrowingOverSegmentation: seeded-growing
/// patches of the points \a valid.
/// \param[in] cloud the cloud
/// \param[in] normals one normal per point of \a cloud
/// \param[in] valid the points to split, with a finite position and normal
/// \param[in] params the sv_* parameters (seed resolution, importances, voxel resolution)
/// \param[in] neighbourhoods lists over \a cloud of radius >= 2 x sv_voxel_resolution,
/// or null: then they are searched here
/// \param[out] patches index lists into \a cloud (not canonicalized)
/// \return false if \a valid is empty, the resolutions are not finite and > 0
/// (PCL_ERROR) or the neighbourhood search fails
PCL_SHAPE_MOTIF_EXPORT bool
seededGrowingPatches (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                      const pcl::PointCloud<pcl::Normal>::ConstPtr& normals, const pcl::Indices& valid,
                      const OverSegmentationParameters& params, const PointNeighbourhoods* neighbourhoods,
                      std::vector<pcl::Indices>& patches);

/// \brief Puts patches in the order OverSegmentation::segment returns them:
/// drops empty patches, sorts each patch, then the patches by their first index.
/// \param[in,out] patches the patches
PCL_SHAPE_MOTIF_EXPORT void
canonicalizePatches (std::vector<pcl::Indices>& patches);

/// \brief Abstract over-segmentation of an object candidate into patches.
///
/// Inputs: setInputCloud (N points), optional setIndices (the object's points),
/// optional setInputNormals (N normals, consistently oriented; computed with
/// pcl::NormalEstimation of radius getNormalRadius() when absent, which
/// orients them towards the sensor at the origin: pass camera-frame clouds).
/// Output of segment(): patches as sorted index lists into the input cloud,
/// ordered by their first index; or directly a SegmentGraph with borders.
template <typename PointT, typename PointNT = pcl::Normal>
class PCL_SHAPE_MOTIF_EXPORT OverSegmentation : public pcl::PCLBase<PointT>
{
public:
  using Ptr = std::shared_ptr<OverSegmentation<PointT, PointNT>>;            ///< Shared pointer.
  using ConstPtr = std::shared_ptr<const OverSegmentation<PointT, PointNT>>; ///< Shared pointer to const.
  using PointCloudN = pcl::PointCloud<PointNT>;                              ///< Cloud of input normals.
  using PointCloudNConstPtr = typename PointCloudN::ConstPtr;                ///< Shared pointer to const normals.

  /// Empty constructor.
  OverSegmentation () = default;
  /// Destructor.
  ~OverSegmentation () override = default;

  /// \brief Provide the normals of the input cloud (optional; computed when absent).
  /// \param[in] normals one consistently oriented normal per point of the input cloud
  void
  setInputNormals (const PointCloudNConstPtr& normals)
  {
    normals_ = normals;
  }

  /// \brief Get the normals given with setInputNormals.
  /// \return the given normals, or null if none were given
  PointCloudNConstPtr
  getInputNormals () const
  {
    return normals_;
  }

  /// Neighbourhoods of the input cloud's points (computePointNeighbourhoods on
  /// this input cloud, radius >= the normal and contact radii), shared with
  /// the later stages: the normals (when none are given), the adjacency graph
  /// and the back-ends that need neighbours read them instead of searching.
  /// Same results as without (see point_neighbourhoods.h). Default none.
  /// \param[in] neighbourhoods the shared neighbourhoods, or null to search
  void
  setInputNeighbourhoods (const PointNeighbourhoods::ConstPtr& neighbourhoods)
  {
    neighbourhoods_ = neighbourhoods;
  }

  /// \brief Get the neighbourhoods given with setInputNeighbourhoods.
  /// \return the shared neighbourhoods, or null if none were given
  PointNeighbourhoods::ConstPtr
  getInputNeighbourhoods () const
  {
    return neighbourhoods_;
  }

  /// \brief Radius of the normals computed when none are given (default 1.5 cm).
  /// \param[in] radius normal estimation radius [m], > 0 (segment() fails otherwise)
  void
  setNormalRadius (float radius)
  {
    normal_radius_ = radius;
  }

  /// \brief Get the normal estimation radius.
  /// \return the radius [m]
  float
  getNormalRadius () const
  {
    return normal_radius_;
  }

  /// \brief Contact radius of the adjacency graph built by segment(SegmentGraph&) (default 1 cm).
  /// \param[in] radius contact radius [m], > 0 (segment() fails otherwise)
  void
  setContactRadius (float radius)
  {
    contact_radius_ = radius;
  }

  /// \brief Get the contact radius.
  /// \return the radius [m]
  float
  getContactRadius () const
  {
    return contact_radius_;
  }

  /// \brief Set the parameters of the back-ends.
  /// \param[in] params the back-end parameters
  void
  setParameters (const OverSegmentationParameters& params)
  {
    params_ = params;
  }

  /// \brief Get the parameters of the back-ends.
  /// \return the back-end parameters
  const OverSegmentationParameters&
  getParameters () const
  {
    return params_;
  }

  /// \brief Splits the input into patches.
  /// Returns false (PCL_ERROR, patches
  /// cleared) on missing/empty input, indices out of range, normals of the
  /// wrong size, or no point with a finite position and normal.
  /// \param[out] patches sorted index lists into the input cloud, ordered by their first index
  /// \return true on success, false on bad input or if the back-end fails
  bool
  segment (std::vector<pcl::Indices>& patches);

  /// \brief Patches plus their adjacency graph (contact radius getContactRadius()).
  /// \param[out] graph one segment per patch, with the contact edges and borders (cleared first)
  /// \return true on success, false as for segment(std::vector<pcl::Indices>&) or if the graph cannot be built
  bool
  segment (SegmentGraph& graph);

  /// \brief Normals used by the last segment() call (given or computed), N entries.
  /// \return the normals, NaN where not computed or invalid (empty before segment())
  const pcl::PointCloud<pcl::Normal>&
  getUsedNormals () const
  {
    return used_normals_;
  }

  /// \brief The class name its error messages start with (as PCL's getClassName ()).
  /// \return the class name
  const std::string&
  getClassName () const
  {
    return class_name_;
  }

protected:
  /// \brief The back-end: splits the points \a valid into patches.
  /// \param[in] cloud the input cloud as PointXYZ
  /// \param[in] normals one normal per point of \a cloud
  /// \param[in] valid sorted indices of the points with a finite position and normal
  /// \param[out] patches the patches (canonicalized by segment() afterwards)
  /// \return true on success
  virtual bool
  applySegmentation (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                     const pcl::PointCloud<pcl::Normal>::ConstPtr& normals, const pcl::Indices& valid,
                     std::vector<pcl::Indices>& patches) = 0;

  using pcl::PCLBase<PointT>::input_;
  using pcl::PCLBase<PointT>::indices_;
  using pcl::PCLBase<PointT>::use_indices_;

  PointCloudNConstPtr normals_;                     ///< Given normals (may be null).
  PointNeighbourhoods::ConstPtr neighbourhoods_;    ///< Shared neighbourhoods (may be null).
  float normal_radius_ = defaults::kNormalRadius;   ///< Normal estimation radius [m].
  float contact_radius_ = defaults::kContactRadius; ///< Contact radius of the graph [m].
  std::string class_name_ = "OverSegmentation";     ///< Name used in error messages.
  OverSegmentationParameters params_;               ///< Back-end parameters.
  pcl::PointCloud<pcl::Normal> used_normals_;       ///< Normals of the last segment() call.
  pcl::PointCloud<pcl::PointXYZ>::Ptr xyz_;         ///< PointXYZ copy of the input of the last segment() call.

private:
  /// PointXYZ copy of \a in, index for index, with its header and sensor
  /// pose; not dense (kd-trees skip NaN points).
  static pcl::PointCloud<pcl::PointXYZ>::Ptr
  copyXYZ (const pcl::PointCloud<PointT>& in);
};

/// pcl::RegionGrowing back-end (min cluster size 1: every valid point ends in a patch).
template <typename PointT, typename PointNT = pcl::Normal>
class PCL_SHAPE_MOTIF_EXPORT RegionGrowingOverSegmentation : public OverSegmentation<PointT, PointNT>
{
public:
  using Ptr = std::shared_ptr<RegionGrowingOverSegmentation<PointT, PointNT>>;            ///< Shared pointer.
  using ConstPtr = std::shared_ptr<const RegionGrowingOverSegmentation<PointT, PointNT>>; ///< Shared pointer to const.

  /// Empty constructor.
  RegionGrowingOverSegmentation () { this->class_name_ = "RegionGrowingOverSegmentation"; }

protected:
  /// \brief The back-end: splits the points \a valid into patches.
  /// \param[in] cloud the input cloud as PointXYZ
  /// \param[in] normals one normal per point of \a cloud
  /// \param[in] valid sorted indices of the points with a finite position and normal
  /// \param[out] patches the patches
  /// \return true on success
  bool
  applySegmentation (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                     const pcl::PointCloud<pcl::Normal>::ConstPtr& normals, const pcl::Indices& valid,
                     std::vector<pcl::Indices>& patches) override
  {
    return regionGrowingPatches (cloud, normals, valid, this->params_, patches);
  }
};

/// pcl::SupervoxelClustering back-end on a PointXYZ copy (colour ignored).
template <typename PointT, typename PointNT = pcl::Normal>
class PCL_SHAPE_MOTIF_EXPORT SupervoxelOverSegmentation : public OverSegmentation<PointT, PointNT>
{
public:
  using Ptr = std::shared_ptr<SupervoxelOverSegmentation<PointT, PointNT>>;            ///< Shared pointer.
  using ConstPtr = std::shared_ptr<const SupervoxelOverSegmentation<PointT, PointNT>>; ///< Shared pointer to const.

  /// Empty constructor.
  SupervoxelOverSegmentation () { this->class_name_ = "SupervoxelOverSegmentation"; }

protected:
  /// \brief The back-end: splits the points \a valid into patches.
  /// \param[in] cloud the input cloud as PointXYZ
  /// \param[in] normals one normal per point of \a cloud
  /// \param[in] valid sorted indices of the points with a finite position and normal
  /// \param[out] patches the patches
  /// \return true on success
  bool
  applySegmentation (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                     const pcl::PointCloud<pcl::Normal>::ConstPtr& normals, const pcl::Indices& valid,
                     std::vector<pcl::Indices>& patches) override
  {
    return supervoxelPatches (cloud, normals, valid, this->params_, patches);
  }
};

/// Seeded growing over the point neighbourhoods: VCCS's idea on the cloud's
/// own points and normals, without VCCS's octree, voxel normals and voxel
/// adjacency (which cost most of SupervoxelClustering's time).
///  1. seeds: for every occupied cell of a grid of sv_seed_resolution, the
///     valid point nearest to the cell's centre (VCCS's rule; ties: lower
///     index; cells with the same nearest point share it);
///  2. growing: a priority flood; each patch grows from its own points to
///     their neighbours within 2 x sv_voxel_resolution, and a point joins the
///     patch that reaches it with the smallest VCCS distance to the seed,
///     D = sv_spatial_importance * |p - p_seed| / sv_seed_resolution
///       + sv_normal_importance * (1 - |n_p . n_seed|)
///     (ties: lower point index, then lower seed); a piece of the cloud that
///     no seed reaches starts a patch of its own at its lowest index.
/// Uses the neighbourhoods given with setInputNeighbourhoods, else searches.
/// Deterministic; every valid point is in exactly one patch. A second round
/// re-seeded at the patch centres (as VCCS re-centres) was measured and
/// gave no better refinement on the mOSD objects, so there is one round.
template <typename PointT, typename PointNT = pcl::Normal>
class PCL_SHAPE_MOTIF_EXPORT SeededGrowingOverSegmentation : public OverSegmentation<PointT, PointNT>
{
public:
  using Ptr = std::shared_ptr<SeededGrowingOverSegmentation<PointT, PointNT>>;            ///< Shared pointer.
  using ConstPtr = std::shared_ptr<const SeededGrowingOverSegmentation<PointT, PointNT>>; ///< Shared pointer to const.

  /// Empty constructor.
  SeededGrowingOverSegmentation () { this->class_name_ = "SeededGrowingOverSegmentation"; }

protected:
  /// \brief The back-end: splits the points \a valid into patches.
  /// \param[in] cloud the input cloud as PointXYZ
  /// \param[in] normals one normal per point of \a cloud
  /// \param[in] valid sorted indices of the points with a finite position and normal
  /// \param[out] patches the patches
  /// \return true on success
  bool
  applySegmentation (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                     const pcl::PointCloud<pcl::Normal>::ConstPtr& normals, const pcl::Indices& valid,
                     std::vector<pcl::Indices>& patches) override
  {
    return seededGrowingPatches (cloud, normals, valid, this->params_, this->neighbourhoods_.get (), patches);
  }
};

} // namespace shape_motif
} // namespace pcl

#ifdef PCL_NO_PRECOMPILE
#include <pcl_shape_motif/impl/over_segmentation.hpp>
#endif
