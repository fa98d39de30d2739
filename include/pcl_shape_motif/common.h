#pragma once
/// \file common.h
/// Types shared by every stage of the pipeline, kept free of heavy PCL headers.

#include <pcl_shape_motif/export.h>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <string>

namespace pcl
{
namespace shape_motif
{
/// Number of bins of a PCL FPFH signature (3 sub-histograms of 11 bins).
constexpr std::size_t kFpfhBins = 33;
/// Bins of the normal scatter part of a description: the eigenvalues of the
/// segment's mean n n^T, largest first.
constexpr std::size_t kScatterBins = 3;
/// Number of entries of a Description: the FPFH bins followed by the scatter bins.
constexpr std::size_t kDescriptionSize = kFpfhBins + kScatterBins;

/// A segment description kappa (paper Sec. "Hierarchical Description"): the mean
/// FPFH histogram of a segment's points, normalized to sum 1 so that the
/// Jensen-Shannon divergence is defined, in bins 0..32. Bins 33..35 hold the
/// normal scatter eigenvalues when a scatter weight w > 0 is set: the
/// description is then [(1 - w) mean FPFH, w eigenvalues], still of sum 1;
/// with w = 0 they are 0 and the description is the paper's. Also used for
/// the per-segment sums of per-point histograms from which descriptions of
/// segment unions are derived.
using Description = Eigen::Matrix<double, static_cast<int> (kDescriptionSize), 1>;

/// Defaults shared by several stages, each defined once here (every value
/// was measured; the README says how). The structs and classes that take
/// these parameters initialize from them.
namespace defaults
{
/// Radius [m] of the normals and curvature of segmentation and refinement.
constexpr float kNormalRadius = 0.015f;
/// Crease guard of the refinement: the fewest flat points a border region
/// needs for its mean normal to count (else the segment's flat mean counts).
/// Older model files read with 1 (any flat point); 3 keeps more real cans'
/// lids apart from their sides.
constexpr std::uint32_t kMinFlatBorderPoints = 3;
/// Crease guard of the refinement: the least share of a border region's
/// points that must be flat for its mean normal to count (0: none).
constexpr double kMinFlatBorderShare = 0.0;
/// Face guard of the refinement: a merge with a plane face also needs the
/// mean squared cosine between the face's normal and the other segment's
/// flat normals to be at least this (0.2: an RMS angle below about 63 deg;
/// 0: no guard, as older model files read). Border means alone
/// let a chain of small steps round a rounded rim carry a can's lid into its
/// side.
constexpr double kMinFaceAlignment = 0.2;
/// Face guard: the fewest flat points a segment needs to count as a face.
constexpr std::uint32_t kMinFacePoints = 30;
/// Face guard: the least mean resultant length |sum n| / n of a face's flat
/// normals (0.95: their spread is below about 18 deg).
constexpr double kFacePlanarity = 0.95;
/// Noise-relative flatness of the refinement: a point is flat when its
/// curvature is at most the larger of the absolute curvature threshold and
/// this factor times kCurvatureNoiseQuantile of the candidate's curvatures
/// (0: the absolute threshold alone, as older model files read).
/// On a noisier sensor's candidate the flattest of its points set what flat
/// means, so the crease and face guards keep working.
constexpr double kCurvatureNoiseFactor = 3.0;
/// Noise-relative flatness: the quantile of the candidate's curvatures that
/// kCurvatureNoiseFactor multiplies (0.1: the flattest tenth of its points,
/// a lid or a face where there is one, so that a small can's curved side
/// does not raise the threshold).
constexpr double kCurvatureNoiseQuantile = 0.1;
/// Contact radius [m]: two segments touch where points of both lie this close.
constexpr float kContactRadius = 0.01f;
/// Radius [m] of the FPFH of the segment descriptions (the paper's 3 cm).
constexpr double kFpfhRadius = 0.03;
/// Leaf [m] of the voxel grid every candidate is sampled with first.
constexpr float kVoxelLeaf = 0.005f;
/// Point budget of a candidate after the voxel grid: 1.6 x the largest
/// training scan of the default dataset (about 10 000 points at 5 mm).
constexpr unsigned kPointBudget = 16384;
/// Kernel bandwidth sigma of Eq. 1 (the paper: 0.025; see MotifHierarchy::setSigma).
constexpr double kSigma = 0.005;
/// Deepest motif level m (the paper's deepest).
constexpr unsigned kMaxMotifLevel = 5;
/// Occurrences kept per motif level K (bounded combinatorics).
constexpr unsigned kMaxOccurrencesPerLevel = 256;
/// Motif levels with whole-object motifs (0: the paper's hierarchy; a value
/// beyond the deepest level means every level).
constexpr unsigned kWholeObjectLevels = kMaxMotifLevel;
/// Share w of a description given to its normal scatter eigenvalues (0: the
/// paper's mean FPFH alone).
constexpr double kScatterWeight = 0.6;
/// Weight of the shape distribution evidence beside the motif hierarchies
/// (0: the paper's ensemble alone); see ShapeMotifParameters.
constexpr double kShapeDistributionWeight = 3.0;
/// Point triples sampled for an object's shape distribution (PCL's ESF: 20 000).
constexpr unsigned kShapeDistributionSamples = 5000;
/// Floor of the ensemble's scores before the shape distribution weighs them
/// (0: the scores as they are); see ShapeMotifParameters.
constexpr double kShapeDistributionFloor = 0.01;
/// Shape distribution familiarity bound, in units of the scale s (0: none);
/// see ShapeMotifParameters.
constexpr double kShapeDistributionBound = 3.5;
/// Weight of the shape distribution evidence for objects refined into one
/// segment (0: shape_distribution_weight); see ShapeMotifParameters.
constexpr double kShapeDistributionSingleSegmentWeight = 8.0;
} // namespace defaults

/// \brief Version of the library as "major.minor.patch".
/// \return the version string the library was built with
PCL_SHAPE_MOTIF_EXPORT std::string
getVersionString ();

} // namespace shape_motif
} // namespace pcl
