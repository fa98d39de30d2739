#pragma once
/// \file shape_motif_model.h
/// ShapeMotifModel, the non-template core of the classifier: parameters,
/// dictionary, motif hierarchy ensemble, what it learned about its training
/// objects, and persistence. ShapeMotifHierarchy (shape_motif_hierarchy.h)
/// is its front door for PCL point types.

#include <pcl_shape_motif/export.h>
#include <pcl_shape_motif/hierarchical_dictionary.h>
#include <pcl_shape_motif/motif_ensemble.h>
#include <pcl_shape_motif/object_description.h>
#include <pcl_shape_motif/shape_motif_parameters.h>
#include <pcl_shape_motif/shape_motif_result.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pcl
{
namespace shape_motif
{
/// Non-template core: parameters, dictionary, ensemble, persistence.
class PCL_SHAPE_MOTIF_EXPORT ShapeMotifModel
{
public:
  using Ptr = std::shared_ptr<ShapeMotifModel>;            ///< Shared pointer to a model.
  using ConstPtr = std::shared_ptr<const ShapeMotifModel>; ///< Shared pointer to a const model.

  /// What a model learned about its training objects besides its ensemble:
  /// the familiarity record, the confidence calibration and the shape
  /// distributions. Defined inside the library (opaque to users, who read it
  /// through the accessors below).
  struct LearnedState;

  /// \brief An untrained model with the default parameters.
  ShapeMotifModel ();
  /// \brief A copy of \a other (parameters, dictionary, ensemble and learned state).
  /// \param[in] other the model to copy
  ShapeMotifModel (const ShapeMotifModel& other);
  /// \brief Takes over \a other (left as a valid, untrained-or-not model).
  /// \param[in,out] other the model to move from
  ShapeMotifModel (ShapeMotifModel&& other);
  /// \brief Makes this a copy of \a other.
  /// \param[in] other the model to copy
  /// \return this model
  ShapeMotifModel&
  operator= (const ShapeMotifModel& other);
  /// \brief Takes over \a other.
  /// \param[in,out] other the model to move from
  /// \return this model
  ShapeMotifModel&
  operator= (ShapeMotifModel&& other);
  virtual ~ShapeMotifModel ();

  /// \brief Pipeline parameters; they are fixed once trained (false then).
  /// A trained model refuses any parameters that differ from its own.
  /// \param[in] params the parameters (checked as validateParameters does)
  /// \return true if set; false (PCL_ERROR naming the problem) if \a params
  /// are invalid or differ from those of a trained model
  bool
  setParameters (const ShapeMotifParameters& params);
  /// \brief The pipeline parameters.
  /// \return the parameters set, or those of the loaded model
  const ShapeMotifParameters&
  getParameters () const
  {
    return params_;
  }

  /// \brief Threads for batch work (training, batch classification); 0 = OpenMP default.
  /// Results do not depend on it.
  /// \param[in] threads number of threads, 0 for the OpenMP default
  void
  setNumberOfThreads (unsigned threads)
  {
    threads_ = threads;
  }
  /// \brief Threads for batch work.
  /// \return the number set with setNumberOfThreads (0 = OpenMP default)
  unsigned
  getNumberOfThreads () const
  {
    return threads_;
  }

  /// Largest extent [m] an object candidate may have: the largest side of
  /// the axis-aligned bounding box of its finite points. The pipeline works
  /// in metres; depth cameras see less than about 10 m, the categories'
  /// objects are 3 cm to 1 m, and a 10 cm object in millimetres is 100
  /// units across, so a larger candidate is taken for a cloud in other
  /// units (describe and classify fail on it, saying so).
  static constexpr float kMaxCandidateExtent = 10.0f;

  /// \brief Checks that \a cloud is no larger than kMaxCandidateExtent (the
  /// first check of describe).
  /// \param[in] cloud an object candidate (non-finite points are ignored)
  /// \param[out] error when given and the check fails, the reason (its size
  /// and the bound) as one sentence
  /// \return false (PCL_ERROR) if the largest side of the bounding box of its
  /// finite points exceeds kMaxCandidateExtent; true otherwise (also without
  /// any finite point)
  static bool
  checkCandidateExtent (const pcl::PointCloud<pcl::PointXYZ>& cloud, std::string* error = nullptr);

  /// \brief Front end on one candidate: voxel grid, segmentation, refinement,
  /// descriptions; words assigned too when the dictionary is trained.
  /// The candidate must be at most kMaxCandidateExtent across (checked
  /// first); non-finite points are dropped; at least 3 points must remain
  /// after the voxel grid and at least one segment must be described.
  /// \param[in] cloud the object candidate (plane removed)
  /// \param[in] normals optional (null: computed), one per point of \a cloud
  /// \param[in] segment_labels optional (null: over-segmentation) pre-computed
  /// segment label per point of \a cloud (same size)
  /// \param[out] out the description (reset first)
  /// \param[out] error when given and describing fails, the problem as one
  /// sentence with its numbers, e.g. "The object candidate is empty (0
  /// points)." (what PCL_ERROR prints, without its prefix)
  /// \return false (PCL_ERROR naming the problem) on bad input or when a
  /// stage fails
  bool
  describe (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
            const pcl::PointCloud<pcl::Normal>::ConstPtr& normals, const std::vector<std::uint32_t>* segment_labels,
            ObjectDescription& out, std::string* error = nullptr) const;

  /// \brief Trains dictionary and ensemble on described objects (labels index
  /// \a categories).
  /// The dictionary is trained on every described segment of \a objects, then
  /// the ensemble; finally the familiarity record and the confidence
  /// calibration are learned from the training objects, each classified
  /// leave one out. (Candidates that cannot be described are skipped by
  /// ShapeMotifHierarchy::train, before this.)
  ///
  /// The model stores the categories sorted by name (std::string's order)
  /// and the labels remapped to them, whatever order \a categories lists
  /// them in: getCategoryNames(), the labels and responses of results and the
  /// model file do not depend on it, so models trained on shards with their
  /// categories in different orders agree (and merge).
  /// \param[in,out] objects described training objects; their scatter weight
  /// and words are set to this model's
  /// \param[in] labels per object, an index into \a categories
  /// \param[in] categories the category names (distinct), in any order
  /// \return false (PCL_ERROR; dictionary and ensemble unchanged) on invalid
  /// parameters, no or mismatched objects and labels, no categories, a label
  /// that is not a category index, or when training a stage fails
  bool
  train (std::vector<ObjectDescription>& objects, const std::vector<int>& labels,
         const std::vector<std::string>& categories);

  /// \brief Trains the ensemble only, keeping the current dictionary (shards that
  /// will be merged must share one dictionary). The categories are stored
  /// sorted by name, as train does.
  /// \param[in,out] objects described training objects; their scatter weight
  /// and words are set to this model's
  /// \param[in] labels per object, an index into \a categories
  /// \param[in] categories the category names (distinct), in any order
  /// \return false (PCL_ERROR; ensemble unchanged) without a trained
  /// dictionary, with no or mismatched objects and labels, or when training
  /// the ensemble fails
  bool
  trainWithCurrentDictionary (std::vector<ObjectDescription>& objects, const std::vector<int>& labels,
                              const std::vector<std::string>& categories);

  /// \brief Incremental learning on a trained model: the dictionary stays fixed.
  /// The object is added to the ensemble and to the familiarity record; the
  /// confidence calibration is not refitted.
  /// \param[in,out] object a described object; its words are assigned here
  /// \param[in] label its category, an index into getCategoryNames()
  /// \return false (PCL_ERROR) on an untrained model, an invalid label or an
  /// object that cannot be used
  bool
  addTrainingInstance (ObjectDescription& object, int label);

  /// \brief Merges a model trained on another shard with the same dictionary and
  /// parameters. False (this model unchanged) with a reason otherwise.
  /// Ensemble, familiarity record and confidence calibration are combined.
  /// \param[in] other the trained model of the other shard
  /// \param[out] error when given, the reason of a failure
  /// \return false (PCL_ERROR, this model unchanged) if either model is
  /// untrained or parameters, dictionaries or ensembles do not match
  bool
  merge (const ShapeMotifModel& other, std::string* error = nullptr);

  /// \brief Copies the dictionary (and the pipeline parameters) of \a other; the
  /// ensemble is cleared. For training shards that will be merged.
  /// The familiarity record and the calibration are reset too (the
  /// rejection quantile is kept).
  /// \param[in] other a model with a trained dictionary
  /// \return false (PCL_ERROR, this model unchanged) if \a other has no dictionary
  bool
  adoptDictionary (const ShapeMotifModel& other);

  /// \brief Classifies a described object (words are assigned here). Const and
  /// thread-safe.
  /// \param[in,out] object a described object; gets this model's words (kept
  /// for later calls) and, in its timings, the classification stages
  /// \param[out] result label, calibrated confidence, familiarity and evidence
  /// \return false (PCL_ERROR) on an untrained model or an object whose
  /// words cannot be assigned or that the ensemble cannot classify
  bool
  classify (ObjectDescription& object, ShapeMotifResult& result) const;
  /// \brief The same without touching \a object (its words are assigned on a copy
  /// of the graph when they are not this model's); result.timings holds the
  /// description timings of \a object plus the classification stages.
  /// \param[in] object a described object
  /// \param[out] result label, calibrated confidence, familiarity and evidence
  /// \param[in] leave_out_label >= 0: \a object is a training object of that
  /// label; its familiarity is computed as if it had not been trained on (and
  /// the candidate is never rejected)
  /// \return false (PCL_ERROR) on an untrained model or an object whose
  /// words cannot be assigned or that the ensemble cannot classify
  bool
  classify (const ObjectDescription& object, ShapeMotifResult& result, int leave_out_label = -1) const;

  /// \brief Whether the model can classify.
  /// \return true when both the dictionary and the ensemble are trained
  bool
  isTrained () const
  {
    return dictionary_.isTrained () && ensemble_.isTrained ();
  }

  /// \brief The trained categories.
  /// \return the category names; labels index this list
  const std::vector<std::string>&
  getCategoryNames () const
  {
    return ensemble_.getCategoryNames ();
  }

  /// \brief The hierarchical dictionary of the model.
  /// \return the dictionary (untrained before training or loading)
  const HierarchicalDictionary&
  getDictionary () const
  {
    return dictionary_;
  }

  /// \brief The motif hierarchy ensemble of the model.
  /// \return the ensemble (untrained before training or loading)
  const MotifEnsemble&
  getEnsemble () const
  {
    return ensemble_;
  }

  /// Default share of the training objects the learned familiarity
  /// threshold rejects (see setRejectionQuantile).
  static constexpr double kDefaultRejectionQuantile = 0.04;
  /// Largest rejection quantile a model takes: rejecting more than half of
  /// its own training objects is no threshold of the unfamiliar.
  static constexpr double kMaxRejectionQuantile = 0.5;

  /// \brief Whether a rejection quantile may be set: in [0,
  /// kMaxRejectionQuantile] (the one check of setRejectionQuantile, the
  /// model reader and the apps).
  /// \param[in] quantile the share to check
  /// \return true when it is valid (NaN is not)
  static bool
  isValidRejectionQuantile (double quantile)
  {
    return quantile >= 0.0 && quantile <= kMaxRejectionQuantile;
  }

  /// Rejection of unfamiliar candidates. The threshold is learned in
  /// training (getLearnedFamiliarityThreshold); setFamiliarityThreshold
  /// overrides it for this object (0 rejects nothing; negative: back to the
  /// learned one). Not stored.
  /// \param[in] threshold familiarity threshold in [0, 1]; negative: use the
  /// learned one
  void
  setFamiliarityThreshold (double threshold)
  {
    threshold_override_ = threshold;
  }
  /// \brief The familiarity threshold in effect.
  /// \return the override of setFamiliarityThreshold when set (>= 0), else the
  /// learned one (getLearnedFamiliarityThreshold)
  double
  getFamiliarityThreshold () const;
  /// \brief The familiarity threshold learned in training.
  /// \return the rejection quantile of the training objects' leave-one-out
  /// description familiarity (lower edge of the histogram bin of 1000 where
  /// it falls), in [0, 1]; 0 (reject nothing) without training objects or
  /// with a quantile of 0
  double
  getLearnedFamiliarityThreshold () const;
  /// Share of the training objects the learned threshold rejects (default
  /// kDefaultRejectionQuantile, in [0, kMaxRejectionQuantile]); stored with
  /// the model. False if out of range. Takes effect at once: the learned
  /// threshold is computed from it.
  /// \param[in] quantile share of the training objects to reject, in [0, 0.5]
  /// \return false (PCL_ERROR, unchanged) if \a quantile is out of range
  bool
  setRejectionQuantile (double quantile);
  /// \brief The share of the training objects the learned threshold rejects.
  /// \return the quantile set or loaded (kDefaultRejectionQuantile by default)
  double
  getRejectionQuantile () const;
  /// \brief Number of training objects the model's familiarity record holds
  /// (those of training, of merged shards and of incremental learning).
  /// \return the count; 0 for an untrained model and for model files that
  /// keep no familiarity record
  std::uint64_t
  getTrainingObjectCount () const;
  /// \brief The temperature T of the confidence calibration: the confidence
  /// is s_y^(1/T) / sum_y' s_y'^(1/T) over the normalized Eq. 4 scores s.
  /// \return T (> 0); 1 (the paper's confidence) when not fitted
  double
  getConfidenceTemperature () const;
  /// \brief What the model learned about its training objects besides the
  /// ensemble; its type is opaque outside the library (for the library's
  /// own tools and tests).
  /// \return the learned state
  const LearnedState&
  getLearnedState () const;

  /// Single-file persistence (magic, format version, CRC-32). save() writes a
  /// temporary file and renames it, so a failed save never destroys an
  /// existing model. load() leaves the model unchanged on failure.
  /// \param[in] path the model file to write
  /// \param[out] error when given, the reason of a failure
  /// \return false if the model is untrained or the file cannot be written
  bool
  save (const std::string& path, std::string* error = nullptr) const;
  /// \brief Loads a model file written by save(); unchanged on failure.
  /// \param[in] path the model file to read
  /// \param[out] error when given, the reason of a failure (naming \a path)
  /// \return false if the file cannot be read or is not a valid model
  bool
  load (const std::string& path, std::string* error = nullptr);

  /// \brief The model file image (what save() writes) and its inverse.
  /// \return the bytes of the model file
  std::string
  toBytes () const;
  /// Parameters, dictionary, motif hierarchies and the training objects'
  /// shape distributions serialized, without the familiarity record, the
  /// calibration and the shape distributions' scale: what merge and
  /// incremental learning reproduce exactly. (The familiarity record differs:
  /// a shard's objects are left out of their shard's model, not of the
  /// union's, so after a merge they look less familiar than after training on
  /// the union -- the learned threshold is then lower, i.e. rejects less.
  /// Counts and extents are the same. The scale of merged shards is their
  /// scales' geometric mean, weighted by the objects each was measured on.)
  /// \return the serialized parameters, dictionary, motif hierarchies and shape distributions
  std::string
  learnedBytes () const;
  /// \brief Replaces the model by the one in \a bytes (a model file image as
  /// written by toBytes()); unchanged on failure.
  /// \param[in] bytes the model file image
  /// \param[out] error when given, the reason of a failure (damaged,
  /// truncated or unsupported data, invalid parameters)
  /// \return false if \a bytes is not a valid model
  bool
  fromBytes (const std::string& bytes, std::string* error = nullptr);

protected:
  /// \brief Assigns the words of \a objects with the current dictionary, trains
  /// a new ensemble on them and learns familiarity and calibration; the
  /// ensemble is replaced only on success. The ensemble gets the categories
  /// sorted by name, the labels remapped to them.
  /// \param[in,out] objects described training objects; their scatter weight
  /// and words are set to this model's
  /// \param[in] labels per object, an index into \a categories
  /// \param[in] categories the category names
  /// \return false (PCL_ERROR) if words cannot be assigned or ensemble
  /// training fails
  bool
  trainEnsemble (std::vector<ObjectDescription>& objects, const std::vector<int>& labels,
                 const std::vector<std::string>& categories);
  /// \brief Sets the ensemble parameters (levels, motif structure, kernel,
  /// pooling, voting, support unit, threads) from params_.
  /// \param[in,out] ensemble the untrained ensemble to configure
  void
  configureEnsemble (MotifEnsemble& ensemble) const;

  /// Recomputes dictionary_id_ after dictionary_ changed.
  void
  updateDictionaryId ();
  /// \brief Whether \a object's words can be used as they are.
  /// \param[in] object a described object
  /// \return true when \a object's words were assigned by this model's dictionary to
  /// descriptions of this model's scatter weight
  bool
  hasOurWords (const ObjectDescription& object) const;

  ShapeMotifParameters params_;       ///< pipeline parameters (stored in the model)
  unsigned threads_ = 0;              ///< threads for batch work (0: OpenMP default)
  HierarchicalDictionary dictionary_; ///< hierarchical dictionary of segment descriptions
  /// FNV-1a fingerprint of the serialized dictionary (0: untrained).
  std::uint64_t dictionary_id_ = 0;
  MotifEnsemble ensemble_;                ///< one motif hierarchy per description level
  std::unique_ptr<LearnedState> learned_; ///< familiarity record, calibration, shape distributions (never null)
  double threshold_override_ = -1.0;      ///< familiarity threshold override (negative: none)

private:
  /// Familiarity record and confidence calibration from the training
  /// objects, each classified leave one out (after the ensemble is trained).
  void
  learnFromTrainingObjects (const std::vector<ObjectDescription>& objects, const std::vector<int>& labels);
};

} // namespace shape_motif
} // namespace pcl
