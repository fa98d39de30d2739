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

#include <pcl_shape_motif/export.h>
#include <pcl_shape_motif/hierarchical_dictionary.h>
#include <pcl_shape_motif/motif_ensemble.h>
#include <pcl_shape_motif/object_graph.h>
#include <pcl_shape_motif/object_segmentation.h>
#include <pcl_shape_motif/segment_graph.h>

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
/// Every parameter of the pipeline. All of it is stored in the model file, so
/// a loaded model describes queries exactly as its training objects were.
struct ShapeMotifParameters
{
  /// Voxel grid leaf [m] applied to every candidate first; 0 disables it.
  /// The segmentation and description defaults were measured at 5 mm.
  float voxel_leaf = defaults::kVoxelLeaf;
  /// Over-segmentation, contact radius, normals and Alg. 1.
  ObjectSegmentationParameters segmentation;
  /// Refine pre-computed segments (a label field) with Alg. 1 too.
  bool refine_given_segments = true;
  /// FPFH radius [m] of the per-point descriptors.
  double fpfh_radius = defaults::kFpfhRadius;
  /// Share w in [0, 1) of every segment description given to the segment's
  /// normal scatter eigenvalues (addNormalScatter): the curvature of the
  /// whole segment, which the 3 cm FPFH does not see on a large can. 0: the
  /// paper's mean FPFH alone (models of formats 1-4). 0.6 measured (README,
  /// "Synthetic to real").
  double scatter_weight = defaults::kScatterWeight;
  /// Paper-literal descriptions of segment unions (FPFH recomputed on the
  /// merged cloud) instead of the O(33) sums. Much slower.
  bool literal_unions = false;
  /// Description levels of the dictionary (level f has 2^f words).
  unsigned dictionary_levels = 7;
  HierarchicalDictionary::WordAssignment word_assignment = HierarchicalDictionary::WordAssignment::NEAREST;
  /// One motif hierarchy per description level listed here.
  std::vector<unsigned> description_levels{1, 2, 3};
  unsigned max_motif_level = defaults::kMaxMotifLevel;
  unsigned max_occurrences_per_level = defaults::kMaxOccurrencesPerLevel;
  MotifIdentity identity = MotifIdentity::LABELED_GRAPH;
  /// Whole-object motifs at motif levels 1..whole_object_levels (0: the
  /// paper's hierarchy). 1 measured: a one-segment candidate is compared with
  /// training objects that were one segment (see MotifHierarchy::setWholeObjectLevels
  /// and the README).
  unsigned whole_object_levels = defaults::kWholeObjectLevels;
  /// Condensation of the prototypes per motif vertex and category: a
  /// budget (0: none) and a radius in Jensen-Shannon distance (0: none);
  /// both 0 keep every training description (the paper). See
  /// MotifHierarchy::setMaxPrototypes.
  unsigned max_prototypes = 0;
  double condense_radius = 0.0;
  /// Kernel bandwidth of Eq. 1; 0.005 measured (the paper's 0.025 gives
  /// 18.2 % instead of 4.9 % error on the default synthetic data, 4.8 % instead
  /// of 0.8 % on mOSD boxes/cans): see MotifHierarchy::setSigma.
  double sigma = defaults::kSigma;
  ActivationPooling pooling = ActivationPooling::MAX;
  EnsembleVoting voting = EnsembleVoting::SUM;
  /// Seed of the dictionary's k-means++.
  std::uint64_t seed = 1;
};

/// \brief Checks every parameter against the values it may take (one list
/// in the library drives this, the model file and the comparison of models).
/// \param[in] params the parameters to check
/// \param[out] why when given, what is wrong, naming the member, e.g.
/// "scatter_weight must be in [0, 1)"
/// \return true when ShapeMotifModel::setParameters accepts \a params
PCL_SHAPE_MOTIF_EXPORT bool
validateParameters (const ShapeMotifParameters& params, std::string* why = nullptr);

/// Wall time of the stages for one object [ms].
struct ShapeMotifTimings
{
  double downsample_ms = 0.0;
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
};

/// One object candidate as the front end describes it.
struct ObjectDescription
{
  /// The downsampled cloud the segments index.
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud;
  /// Number of over-segmentation patches before Alg. 1.
  std::size_t patches = 0;
  /// Refined segments g^os.
  SegmentGraph segments;
  /// The symbolic graph g^o: adjacency, FPFH sums; words once assigned.
  ObjectGraph graph;
  /// Fingerprint of the dictionary whose words graph.words holds (0: none).
  /// A model classifying an object described by another model (another
  /// dictionary) re-assigns the words instead of trusting foreign ones.
  std::uint64_t words_dictionary = 0;
  /// PCA extents of \a cloud [m], largest first (the size the familiarity
  /// check compares with the training objects').
  Eigen::Vector3f extents = Eigen::Vector3f::Zero ();
  ShapeMotifTimings timings;
};

/// What a model keeps about its own training objects to tell a candidate
/// unlike all of them (stored in the model file, merged with it).
struct PCL_SHAPE_MOTIF_EXPORT FamiliarityModel
{
  static constexpr std::size_t kBins = 1000;
  /// Histogram over [0, 1] (kBins bins) of the training objects'
  /// leave-one-out description familiarity; empty for models that predate it.
  std::vector<std::uint64_t> histogram;
  /// Smallest and largest PCA extents of the training objects [m], per
  /// axis (largest first); zero for models that predate it.
  Eigen::Vector3f min_extents = Eigen::Vector3f::Zero ();
  Eigen::Vector3f max_extents = Eigen::Vector3f::Zero ();
  /// Smallest ratio of the second to the largest extent of the training
  /// objects (how elongated they get); 0 for models that predate it.
  float min_elongation = 0.f;
  /// Share of the training objects the learned threshold rejects.
  double rejection_quantile = 0.02;

  /// The learned threshold: the rejection_quantile of the histogram (lower
  /// edge of the bin where it falls); 0 (reject nothing) without a histogram.
  double
  threshold () const;
  /// Size familiarity of extents in [0, 1]: 1 inside [min / 2, 1.1 max] on
  /// every axis and no more elongated than half the training objects'
  /// smallest second-to-largest extent ratio, falling as exp(-x / 0.1) with x
  /// the largest log-ratio by which it lies outside; 1 when nothing is known.
  double
  sizeFamiliarity (const Eigen::Vector3f& extents) const;
  /// Adds one training object.
  void
  add (double description_familiarity, const Eigen::Vector3f& extents);
  /// Adds the training objects of another model.
  void
  merge (const FamiliarityModel& other);
  std::uint64_t
  count () const;
};

/// Calibration of the confidence: p_y = s_y^(1/T) / sum_y' s_y'^(1/T) over the
/// normalized Eq. 4 scores s (T = 1: the paper's confidence). T is fitted at
/// training time to the training objects' leave-one-out scores (least
/// negative log-likelihood of the true category, scores floored at 1e-6).
struct PCL_SHAPE_MOTIF_EXPORT ConfidenceCalibration
{
  double temperature = 1.0;
  /// Training objects T was fitted on (0: not fitted).
  std::uint64_t objects = 0;

  /// Calibrated probability of \a label given the scores (0 if none is positive).
  double
  probability (const std::vector<double>& scores, std::size_t label) const;
  /// Fits T to leave-one-out \a scores and true \a labels (a grid of 241
  /// log-spaced values in [0.05, 5]); objects without a positive score are left out.
  void
  fit (const std::vector<std::vector<double>>& scores, const std::vector<int>& labels);
  /// Combines the calibration of another shard (object-weighted mean of log T).
  void
  merge (const ConfidenceCalibration& other);
};

/// Classification of one object candidate.
struct PCL_SHAPE_MOTIF_EXPORT ShapeMotifResult : MotifEnsembleResult
{
  /// Number of refined segments of the candidate.
  std::size_t segments = 0;
  /// confidence (inherited) is the calibrated probability of the label
  /// (ConfidenceCalibration); this is the paper's, the normalized Eq. 4 score.
  double uncalibrated_confidence = 0.0;
  /// Size familiarity (FamiliarityModel::sizeFamiliarity of the candidate's extents).
  double size_familiarity = 1.0;
  /// Familiarity in [0, 1]: description_familiarity x size_familiarity.
  double familiarity = 0.0;
  /// The candidate's familiarity is below the model's threshold: label -1,
  /// name "unknown", confidence 0; scores and responses are still reported
  /// and \a rejected_name says which category they favour (empty when the
  /// candidate activated nothing at all).
  bool rejected = false;
  std::string rejected_name;
  ShapeMotifTimings timings;
};

/// Non-template core: parameters, dictionary, ensemble, persistence.
class PCL_SHAPE_MOTIF_EXPORT ShapeMotifModel
{
public:
  using Ptr = std::shared_ptr<ShapeMotifModel>;
  using ConstPtr = std::shared_ptr<const ShapeMotifModel>;

  ShapeMotifModel () = default;
  virtual ~ShapeMotifModel () = default;

  /// Pipeline parameters; structural ones are fixed once trained (false then).
  bool
  setParameters (const ShapeMotifParameters& params);
  const ShapeMotifParameters&
  getParameters () const
  {
    return params_;
  }

  /// Threads for batch work (training, batch classification); 0 = OpenMP default.
  /// Results do not depend on it.
  void
  setNumberOfThreads (unsigned threads)
  {
    threads_ = threads;
  }
  unsigned
  getNumberOfThreads () const
  {
    return threads_;
  }

  /// Front end on one candidate: voxel grid, segmentation, refinement,
  /// descriptions; words assigned too when the dictionary is trained.
  /// \a segment_labels: optional pre-computed segment label per point of
  /// \a cloud (same size); \a normals: optional, one per point.
  /// Returns false (PCL_ERROR naming the problem) on bad input.
  bool
  describe (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
            const pcl::PointCloud<pcl::Normal>::ConstPtr& normals, const std::vector<std::uint32_t>* segment_labels,
            ObjectDescription& out) const;

  /// Trains dictionary and ensemble on described objects (labels index
  /// \a categories). Objects that cannot be described are reported and
  /// skipped; false if fewer than one usable object per given label remains
  /// or on invalid labels.
  bool
  train (std::vector<ObjectDescription>& objects, const std::vector<int>& labels,
         const std::vector<std::string>& categories);

  /// Trains the ensemble only, keeping the current dictionary (shards that
  /// will be merged must share one dictionary).
  bool
  trainWithCurrentDictionary (std::vector<ObjectDescription>& objects, const std::vector<int>& labels,
                              const std::vector<std::string>& categories);

  /// Incremental learning on a trained model: the dictionary stays fixed.
  bool
  addTrainingInstance (ObjectDescription& object, int label);

  /// Merges a model trained on another shard with the same dictionary and
  /// parameters. False (this model unchanged) with a reason otherwise.
  bool
  merge (const ShapeMotifModel& other, std::string* error = nullptr);

  /// Copies the dictionary (and the pipeline parameters) of \a other; the
  /// ensemble is cleared. For training shards that will be merged.
  bool
  adoptDictionary (const ShapeMotifModel& other);

  /// Classifies a described object (words are assigned here). Const and
  /// thread-safe.
  bool
  classify (ObjectDescription& object, ShapeMotifResult& result) const;
  /// The same without touching \a object (its words are assigned on a copy
  /// of the graph when they are not this model's); result.timings holds the
  /// description timings of \a object plus the classification stages.
  /// \a leave_out_label >= 0: \a object is a training object of that label;
  /// its familiarity is computed as if it had not been trained on.
  bool
  classify (const ObjectDescription& object, ShapeMotifResult& result, int leave_out_label = -1) const;

  bool
  isTrained () const
  {
    return dictionary_.isTrained () && ensemble_.isTrained ();
  }

  const std::vector<std::string>&
  getCategoryNames () const
  {
    return ensemble_.getCategoryNames ();
  }

  const HierarchicalDictionary&
  getDictionary () const
  {
    return dictionary_;
  }

  const MotifEnsemble&
  getEnsemble () const
  {
    return ensemble_;
  }

  /// Rejection of unfamiliar candidates. The threshold is learned in
  /// training (FamiliarityModel::threshold); setFamiliarityThreshold
  /// overrides it for this object (0 rejects nothing; negative: back to the
  /// learned one). Not stored.
  void
  setFamiliarityThreshold (double threshold)
  {
    threshold_override_ = threshold;
  }
  double
  getFamiliarityThreshold () const
  {
    return threshold_override_ >= 0.0 ? threshold_override_ : familiarity_.threshold ();
  }
  /// Share of the training objects the learned threshold rejects (default
  /// 0.02, in [0, 0.5]); stored with the model. False if out of range.
  bool
  setRejectionQuantile (double quantile);
  const FamiliarityModel&
  getFamiliarityModel () const
  {
    return familiarity_;
  }
  const ConfidenceCalibration&
  getConfidenceCalibration () const
  {
    return calibration_;
  }

  /// Single-file persistence (magic, format version, CRC-32). save() writes a
  /// temporary file and renames it, so a failed save never destroys an
  /// existing model. load() leaves the model unchanged on failure.
  bool
  save (const std::string& path, std::string* error = nullptr) const;
  bool
  load (const std::string& path, std::string* error = nullptr);

  /// The model file image (what save() writes) and its inverse.
  std::string
  toBytes () const;
  /// Parameters, dictionary and motif hierarchies serialized, without the
  /// familiarity record: what merge and incremental learning reproduce
  /// exactly. (The familiarity record differs: a shard's objects are left out
  /// of their shard's model, not of the union's, so after a merge they look
  /// less familiar than after training on the union -- the learned threshold
  /// is then lower, i.e. rejects less. Counts and extents are the same.)
  std::string
  learnedBytes () const;
  bool
  fromBytes (const std::string& bytes, std::string* error = nullptr);

protected:
  bool
  trainEnsemble (std::vector<ObjectDescription>& objects, const std::vector<int>& labels,
                 const std::vector<std::string>& categories);
  void
  configureEnsemble (MotifEnsemble& ensemble) const;

  /// Recomputes dictionary_id_ after dictionary_ changed.
  void
  updateDictionaryId ();
  /// true when \a object's words were assigned by this model's dictionary to
  /// descriptions of this model's scatter weight.
  bool
  hasOurWords (const ObjectDescription& object) const;

  ShapeMotifParameters params_;
  unsigned threads_ = 0;
  HierarchicalDictionary dictionary_;
  /// FNV-1a fingerprint of the serialized dictionary (0: untrained).
  std::uint64_t dictionary_id_ = 0;
  MotifEnsemble ensemble_;
  FamiliarityModel familiarity_;
  ConfidenceCalibration calibration_;
  double threshold_override_ = -1.0;

private:
  /// Familiarity record and confidence calibration from the training
  /// objects, each classified leave one out (after the ensemble is trained).
  void
  learnFromTrainingObjects (const std::vector<ObjectDescription>& objects, const std::vector<int>& labels);
};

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
  using Ptr = std::shared_ptr<ShapeMotifHierarchy<PointT>>;
  using ConstPtr = std::shared_ptr<const ShapeMotifHierarchy<PointT>>;
  using PointCloud = pcl::PointCloud<PointT>;
  using PointCloudConstPtr = typename PointCloud::ConstPtr;
  using NormalCloudConstPtr = pcl::PointCloud<pcl::Normal>::ConstPtr;
  using SegmentLabels = std::vector<std::uint32_t>;
  using SegmentLabelsConstPtr = std::shared_ptr<const SegmentLabels>;

  ShapeMotifHierarchy () = default;

  /// Normals of the input cloud (same size), optional.
  void
  setInputNormals (const NormalCloudConstPtr& normals)
  {
    normals_ = normals;
  }
  /// Pre-computed segments: one label per input point (same size), optional.
  void
  setInputSegments (const SegmentLabelsConstPtr& labels)
  {
    segment_labels_ = labels;
  }

  /// Classifies the input candidate. False (result "unknown") on bad input or
  /// an untrained model, with a PCL_ERROR naming the problem.
  bool
  classify (ShapeMotifResult& result);

  /// Const, thread-safe: classifies \a cloud (all its points).
  bool
  classify (const PointCloudConstPtr& cloud, ShapeMotifResult& result, const NormalCloudConstPtr& normals = nullptr,
            const SegmentLabelsConstPtr& segment_labels = nullptr) const;
  using ShapeMotifModel::classify;

  /// Describes \a cloud (front end only; words assigned if trained).
  bool
  describe (const PointCloudConstPtr& cloud, ObjectDescription& out, const NormalCloudConstPtr& normals = nullptr,
            const SegmentLabelsConstPtr& segment_labels = nullptr) const;
  using ShapeMotifModel::describe;

  /// Trains on labeled candidates (labels index \a categories), in parallel
  /// over objects; the model does not depend on the thread count.
  bool
  train (const std::vector<PointCloudConstPtr>& clouds, const std::vector<int>& labels,
         const std::vector<std::string>& categories);
  using ShapeMotifModel::train;

  /// Incremental learning of one more labeled candidate.
  bool
  addTrainingInstance (const PointCloudConstPtr& cloud, int label);
  using ShapeMotifModel::addTrainingInstance;

  /// \brief The class name its error messages start with (as PCL's getClassName ()).
  const std::string&
  getClassName () const
  {
    return class_name_;
  }

protected:
  using pcl::PCLBase<PointT>::input_;
  using pcl::PCLBase<PointT>::indices_;

  NormalCloudConstPtr normals_;
  SegmentLabelsConstPtr segment_labels_;
  std::string class_name_ = "ShapeMotifHierarchy";
};

} // namespace shape_motif
} // namespace pcl

#ifdef PCL_NO_PRECOMPILE
#include <pcl_shape_motif/impl/shape_motif_hierarchy.hpp>
#endif
