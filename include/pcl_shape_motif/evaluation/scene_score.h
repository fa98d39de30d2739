#pragma once
// Scoring object candidates of a labelled scene against its ground truth:
// which objects were found as a candidate of their own, which were split
// over several candidates, and which share a candidate with another object.

#include <pcl_shape_motif/export.h>

#include <pcl/PointIndices.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pcl
{
namespace shape_motif
{
namespace evaluation
{
/// What became of one ground-truth object.
struct SceneObjectScore
{
  std::uint32_t object = 0; ///< object id (mOSD: label / 10)
  std::size_t points = 0;   ///< its points in the scored cloud
  /// The candidate that overlaps it with IoU >= 0.5 (at most one can), -1 if none.
  int candidate = -1;
  double iou = 0.0; ///< best IoU of any candidate with it
  /// At least two candidates hold 20 % or more of its points each.
  bool over_segmented = false;
  /// The candidate that holds half of its points or more holds half or more
  /// of another object's points too.
  bool under_segmented = false;
};

/// The scored scene.
struct SceneScore
{
  std::vector<SceneObjectScore> objects; ///< by object id
  std::size_t candidates = 0;            ///< candidates scored
  /// Candidates holding half or more of the points of two or more objects.
  std::size_t merged_candidates = 0;
};

/// \brief The object id of a point's label in the mOSD scheme: label / 10
/// for labels >= 20 (20-29 object 2, 30-39 object 3, ...), 0 (no object: the
/// table, NaN points) otherwise.
/// \param[in] label the point's label field
/// \return the object id, 0 for none
inline std::uint32_t
mosdObjectId (std::uint32_t label)
{
  return label >= 20 ? label / 10 : 0;
}

/// \brief Scores \a candidates against the objects of \a labels (one label
/// per point of the cloud the candidates index, mOSD scheme, see mosdObjectId).
/// \param[in] labels ground-truth label of every point
/// \param[in] candidates the candidates (indices into the same points)
/// \return per object: found (IoU >= 0.5), over- and under-segmented; the
/// number of candidates that merge objects. Indices out of range are ignored.
PCL_SHAPE_MOTIF_EXPORT SceneScore
scoreSceneCandidates (const std::vector<std::uint32_t>& labels, const std::vector<pcl::PointIndices>& candidates);
} // namespace evaluation
} // namespace shape_motif
} // namespace pcl
