#pragma once
/// \file shape_motif_parameters.h
/// ShapeMotifParameters, every parameter of the classifier's pipeline (stored
/// in the model file), and validateParameters, the check of their values.

#include <pcl_shape_motif/common.h>
#include <pcl_shape_motif/export.h>
#include <pcl_shape_motif/hierarchical_dictionary.h>
#include <pcl_shape_motif/motif_ensemble.h>
#include <pcl_shape_motif/motif_hierarchy.h>
#include <pcl_shape_motif/object_segmentation.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pcl
{
namespace shape_motif
{
/// Every parameter of the pipeline. All of it is stored in the model file, so
/// a loaded model describes queries exactly as its training objects were.
struct ShapeMotifParameters
{
  /// Voxel grid leaf [m] applied to every candidate first; 0 disables it.
  /// The segmentation and description defaults were measured at 5 mm.
  float voxel_leaf = defaults::kVoxelLeaf;
  /// Point budget after the voxel grid (0: none; needs voxel_leaf > 0). A
  /// candidate the grid leaves with more points (a wall, a room corner) is
  /// gridded again with the leaf grown by sqrt(points / point_budget) until it
  /// fits: its cost stays that of the largest objects, its extents (and so
  /// its size familiarity) are kept; the radii are not scaled. Objects of
  /// the seven categories stay far below the default.
  unsigned point_budget = defaults::kPointBudget;
  /// Over-segmentation, contact radius, normals and Alg. 1 (radii in [m];
  /// see ObjectSegmentationParameters).
  ObjectSegmentationParameters segmentation;
  /// Refine pre-computed segments (a label field) with Alg. 1 too; false:
  /// the given segments are used as they are.
  bool refine_given_segments = true;
  /// FPFH radius [m] of the per-point descriptors, in (0, 0.2] and larger
  /// than segmentation.normal_radius.
  double fpfh_radius = defaults::kFpfhRadius;
  /// Share w in [0, 1) of every segment description given to the segment's
  /// normal scatter eigenvalues (addNormalScatter): the curvature of the
  /// whole segment, which the 3 cm FPFH does not see on a large can. 0: the
  /// paper's mean FPFH alone. The default was measured on synthetic and real
  /// objects.
  double scatter_weight = defaults::kScatterWeight;
  /// Size familiarity against the training objects of the category a
  /// candidate is labelled too, not only against all of them: a wall piece
  /// labelled plate but larger than every training plate is unfamiliar
  /// (ShapeMotifResult::size_familiarity). false: all training objects only.
  bool category_size_familiarity = true;
  /// Paper-literal descriptions of segment unions (FPFH recomputed on the
  /// merged cloud) instead of the O(33) sums. Much slower.
  bool literal_unions = false;
  /// Description levels of the dictionary (level f has 2^f words), in
  /// 1..HierarchicalDictionary::kMaxLevels.
  unsigned dictionary_levels = 7;
  /// How a segment description gets its word at each level
  /// (HierarchicalDictionary::setWordAssignment).
  HierarchicalDictionary::WordAssignment word_assignment = HierarchicalDictionary::WordAssignment::NEAREST;
  /// One motif hierarchy per description level listed here (not empty,
  /// distinct, each in 1..dictionary_levels).
  std::vector<unsigned> description_levels{1, 2, 3};
  /// Deepest motif level m of every hierarchy (>= 1; MotifHierarchy::setMaxLevel).
  unsigned max_motif_level = defaults::kMaxMotifLevel;
  /// Occurrences kept per motif level K (>= 1; MotifHierarchy::setMaxOccurrencesPerLevel).
  unsigned max_occurrences_per_level = defaults::kMaxOccurrencesPerLevel;
  /// When two occurrences share a motif vertex (MotifHierarchy::setIdentity).
  MotifIdentity identity = MotifIdentity::LABELED_GRAPH;
  /// Whole-object motifs at motif levels 1..whole_object_levels (0: the
  /// paper's hierarchy; more than max_motif_level: every level): a
  /// candidate of n segments is compared with training objects that were n
  /// segments (see MotifHierarchy::setWholeObjectLevels).
  unsigned whole_object_levels = defaults::kWholeObjectLevels;
  /// Condensation of the prototypes per motif vertex and category: a
  /// budget (0: none) and a radius in Jensen-Shannon distance (0: none);
  /// both 0 keep every training description (the paper). See
  /// MotifHierarchy::setMaxPrototypes.
  unsigned max_prototypes = 0;
  /// Condensation radius in Jensen-Shannon distance, in [0, 1) (0: none);
  /// see max_prototypes and MotifHierarchy::setCondenseRadius.
  double condense_radius = 0.0;
  /// Kernel bandwidth of Eq. 1; 0.005 measured (the paper's 0.025 gives
  /// 18.2 % instead of 4.9 % error on the default synthetic data, 4.8 % instead
  /// of 0.8 % on mOSD boxes/cans): see MotifHierarchy::setSigma.
  double sigma = defaults::kSigma;
  /// How the alphas of several query occurrences activating one motif vertex
  /// are combined (MotifHierarchy::setPooling).
  ActivationPooling pooling = ActivationPooling::MAX;
  /// How the hierarchies' gamma are fused into the label (MotifEnsemble::setVoting).
  EnsembleVoting voting = EnsembleVoting::SUM;
  /// Seed of the dictionary's k-means++.
  std::uint64_t seed = 1;
  /// Weight w of the shape distribution evidence (0: the paper's ensemble
  /// alone). Every object also gets a whole-object shape distribution (PCL's
  /// ESF of its voxel grid points); the ensemble's scores are multiplied by
  /// exp(-w d_c / s), d_c the L1 distance to the nearest training object of
  /// category c, s the training objects' median distance to their nearest
  /// same-category neighbour.
  double shape_distribution_weight = defaults::kShapeDistributionWeight;
  /// Point triples sampled for a shape distribution (> 0; PCL's ESF samples
  /// 20 000, which costs about 8 ms per object).
  unsigned shape_distribution_samples = defaults::kShapeDistributionSamples;
  /// Floor f of the ensemble's normalized scores before the shape
  /// distribution weighs them, S_c -> (S_c + f) / (1 + C f) (C categories):
  /// the hierarchies alone can favour one category over another at most
  /// about 1/f : 1, so a clear shape distribution can overrule a confident
  /// but wrong ensemble. In [0, 1]; 0: no floor.
  double shape_distribution_floor = defaults::kShapeDistributionFloor;
  /// Shape distribution familiarity bound b, in units of the scale s: a
  /// candidate whose nearest training signature of the category it is
  /// labelled lies farther than b s is less familiar (see
  /// ShapeMotifResult::shape_distribution_familiarity), so a heap of clutter that the
  /// part descriptions find familiar is still rejected. In [0, 1000]; 0: no
  /// bound (nor is there one without shape distribution evidence, whose
  /// models keep no signatures).
  double shape_distribution_bound = defaults::kShapeDistributionBound;
  /// Weight of the shape distribution evidence, in place of
  /// shape_distribution_weight, for an object refined into a single segment.
  /// Its motif evidence is then one word at level 1, with no constellation
  /// to tell, say, a small ball from a teddy's head, while its whole-object
  /// shape distribution sees as much as that of any object. In [0, 1000];
  /// 0: shape_distribution_weight for every object.
  double shape_distribution_single_segment_weight = defaults::kShapeDistributionSingleSegmentWeight;
};

/// \brief Checks every parameter against the values it may take (one list
/// in the library drives this, the model file and the comparison of models).
/// \param[in] params the parameters to check
/// \param[out] why when given, what is wrong, naming the member, e.g.
/// "scatter_weight must be in [0, 1)"
/// \return true when ShapeMotifModel::setParameters accepts \a params
PCL_SHAPE_MOTIF_EXPORT bool
validateParameters (const ShapeMotifParameters& params, std::string* why = nullptr);

} // namespace shape_motif
} // namespace pcl
