#pragma once
/// \file shape_motif_timings.h
/// ShapeMotifTimings, the wall time of the classifier's stages for one object.

namespace pcl
{
namespace shape_motif
{
/// Wall time of the stages for one object [ms].
struct ShapeMotifTimings
{
  double downsample_ms = 0.0;   ///< finite-point filter + voxel grid
  double segmentation_ms = 0.0; ///< normals + over-segmentation + graph
  double refinement_ms = 0.0;   ///< Alg. 1
  double description_ms = 0.0;  ///< per-point FPFH + per-segment sums
  double words_ms = 0.0;        ///< dictionary assignment
  double motif_ms = 0.0;        ///< propagation, stimuli and fusion
  // Finer split of the above (cost breakdown of the benchmark).
  double normals_ms = 0.0;           ///< part of segmentation_ms: normal estimation
  double over_segmentation_ms = 0.0; ///< part of segmentation_ms: patches + segment graph
  double fpfh_ms = 0.0;              ///< part of description_ms: the one per-point FPFH pass, including its
                                     ///< radius search (done first and shared with normals and graphs)
  double propagation_ms = 0.0;       ///< part of motif_ms: occurrences of the query (shared by all H)
  double stimulus_ms = 0.0;          ///< part of motif_ms: word motif keys, Eq. 1 stimuli, Eqs. 2-3
  double fusion_ms = 0.0;            ///< part of motif_ms: Eqs. 4-5 over the hierarchies
  /// Shape distribution: the signature (front end) plus the nearest
  /// training signatures (classification); not part of the stages above.
  double shape_distribution_ms = 0.0;
};

} // namespace shape_motif
} // namespace pcl
