#pragma once
/// \file method.h
/// A categorization method as the evaluation sees it, and the runner that
/// evaluates several methods on the same splits.
///
/// Object ids: a method is bound at construction to a pool of objects (its
/// own per-object inputs: clouds, segment description sets, object graphs,
/// ...). The runner refers to objects only by their index in that pool. The
/// main dataset comes first (ids 0..N-1); the objects of a second ("extra
/// test") dataset may follow (ids N..N+M-1) so the same trained method can
/// classify them.

#include <pcl_shape_motif/evaluation/metrics.h>
#include <pcl_shape_motif/export.h>

#include <Eigen/Core>

#include <cstddef>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace pcl
{
namespace shape_motif
{
namespace evaluation
{
/// Interface of a method under evaluation.
class PCL_SHAPE_MOTIF_EXPORT Method
{
public:
  using Ptr = std::shared_ptr<Method>;            ///< Shared pointer to a method.
  using ConstPtr = std::shared_ptr<const Method>; ///< Shared pointer to a const method.

  virtual ~Method ();

  /// Name used in reports ("shape_motif", "vfh_nn", ...).
  /// \return the method's name, also the key of its results in the report
  virtual std::string
  getName () const = 0;

  /// Per-object work that does not depend on the training set (e.g. global
  /// descriptors), done once for all given objects before the repetitions.
  /// Its time is charged to seconds_per_object. Default: nothing.
  /// \param[in] objects ids of every object that will be trained on or scored
  /// \param[out] error set to a one-line message on failure (may be null)
  /// \return false when the objects cannot be prepared (the evaluation stops)
  virtual bool
  prepare (const std::vector<std::size_t>& objects, std::string* error);

  /// Trains on \a objects with category \a labels (same length, values <
  /// num_categories). Called once per repetition; must forget the previous
  /// training. Must be deterministic for the same inputs.
  /// \param[in] objects ids of the training objects
  /// \param[in] labels category of each training object, < num_categories
  /// \param[in] num_categories number of training categories
  /// \param[out] error set to a one-line message on failure (may be null)
  /// \return false when the method cannot be trained (the evaluation stops)
  virtual bool
  train (const std::vector<std::size_t>& objects, const std::vector<std::size_t>& labels, std::size_t num_categories,
         std::string* error) = 0;

  /// Scores of \a object over the training categories (size num_categories),
  /// higher = better. For soft-response methods (shape_motif) these are the
  /// category responses r_i (paper Eq. 6), used as the stimuli-response
  /// space. Returns false when the method has no result for the object
  /// (counted as an error, prediction "none").
  /// \param[in] object id of the object to classify
  /// \param[out] scores one score per training category
  /// \return true when \a scores holds a result (another size than
  /// num_categories also counts as no result)
  virtual bool
  score (std::size_t object, Eigen::VectorXd& scores) = 0;
  /// What a method can say about \a object besides its scores, asked right
  /// after a successful score() of it: its confidence in the label (e.g.
  /// calibrated), its familiarity (how much the object resembles the
  /// training objects, higher = more) and the threshold below which it would
  /// reject the object as unknown. NaN = not known; default: all NaN.
  struct Evidence
  {
    double confidence = std::numeric_limits<double>::quiet_NaN ();  ///< Confidence in the label.
    double familiarity = std::numeric_limits<double>::quiet_NaN (); ///< Resemblance to the training objects.
    double threshold = std::numeric_limits<double>::quiet_NaN ();   ///< Familiarity below which it rejects.
  };
  /// The Evidence of \a object; called by runEvaluation right after a
  /// successful score() of it. Default: all NaN.
  /// \param[in] object id of the object just scored
  /// \return its confidence, familiarity and rejection threshold (NaN = not known)
  virtual Evidence
  evidence (std::size_t object);
};

/// The outcome of one test object in one repetition.
struct TestRecord
{
  std::size_t repetition = 0; ///< Index of the repetition (split).
  std::size_t object = 0;     ///< Object id in the method's pool.
  /// True category; num_categories for an extra-test object whose category
  /// is not a training category.
  std::size_t truth = 0;
  /// argmaxScore of scores, -1 when the method gave no result.
  int predicted = -1;
  /// Empty when the method gave no result.
  Eigen::VectorXd scores;
  /// Method::evidence of the object (NaN when the method has none).
  double confidence = std::numeric_limits<double>::quiet_NaN ();
  double familiarity = std::numeric_limits<double>::quiet_NaN (); ///< Method::Evidence::familiarity of the object.
  double threshold = std::numeric_limits<double>::quiet_NaN ();   ///< Method::Evidence::threshold of the object.
  /// An extra-test object that belongs to no category at all (EvaluationSetup::extra_unknown).
  bool unknown = false;
};

/// \brief Whether the method rejected \a record's object as unfamiliar.
/// \param[in] record a test outcome
/// \return true when its familiarity is below its threshold; false for a
/// method without a familiarity (NaN)
inline bool
isRejected (const TestRecord& record)
{
  return record.familiarity < record.threshold;
}

/// Everything the report needs about one method.
struct MethodResult
{
  std::string name; ///< Method::getName of the method.
  /// Test error of each repetition (fraction).
  std::vector<double> errors;
  double error_mean = 0.0; ///< Mean of errors.
  double error_std = 0.0;  ///< Sample standard deviation of errors (see meanStd).
  /// Summed over repetitions.
  ConfusionMatrix confusion;
  /// Fraction of test outcomes (over all repetitions) whose true category is
  /// the best (rank 1) resp. among the two best (rank 2) scores.
  double rank1_rate = 0.0;
  double rank2_rate = 0.0; ///< Fraction of test outcomes with the true category among the two best.
  /// prepare time / prepared objects + mean score() time per test object.
  double seconds_per_object = 0.0;
  /// Mean train() time per repetition.
  double train_seconds = 0.0;
  std::vector<TestRecord> records; ///< Every test outcome of every repetition.

  /// Extra-test dataset (empty when none): classified by the model of each
  /// repetition; rows of the confusion are the extra-test categories mapped
  /// to training categories by name (see runEvaluation).
  ConfusionMatrix extra_confusion;
  std::vector<double> extra_errors;      ///< Extra-test error of each repetition (fraction).
  double extra_error_mean = 0.0;         ///< Mean of extra_errors.
  double extra_error_std = 0.0;          ///< Sample standard deviation of extra_errors.
  std::vector<TestRecord> extra_records; ///< Every extra-test outcome of every repetition.
};

/// Input of runEvaluation.
struct EvaluationSetup
{
  /// Category of each object of the main dataset (object ids 0..N-1).
  std::vector<std::size_t> labels;
  std::size_t num_categories = 0; ///< Number of training categories (labels are below it).
  std::vector<Split> splits;      ///< One split per repetition; indices are object ids < labels.size ().
  /// Extra-test objects: ids in the method's pool and the training-category
  /// index of each (or -1 when its category is not a training category: it
  /// is classified and recorded, but not counted in the extra error).
  std::vector<std::size_t> extra_objects;
  std::vector<int> extra_labels; ///< Training-category index per extra_objects entry, or -1.
  /// Optional, same size as extra_objects: 1 marks an object of no category
  /// at all (a wall, noise; label -1), for the rejection analysis.
  std::vector<char> extra_unknown;
  /// Called after each scored test object (for a progress bar); may be empty.
  std::function<void (std::size_t done, std::size_t total)> progress;
};

/// Evaluates \a method on every split of \a setup (prepare once on all
/// objects, then per repetition train + score every test object and every
/// extra-test object). Returns false with "<method>: <problem>" in \a error
/// when prepare or train fails; a failed score() is recorded as rejected.
/// \param[in,out] method the method under evaluation, bound to the object pool
/// \param[in] setup labels, splits and optional extra-test objects
/// \param[out] result outcomes, errors and timings (reset first)
/// \param[out] error "<method>: <problem>" on failure (may be null)
/// \return false for no splits, extra_objects and extra_labels of different
/// sizes, a split index beyond labels, or a failed prepare or train
PCL_SHAPE_MOTIF_EXPORT bool
runEvaluation (Method& method, const EvaluationSetup& setup, MethodResult& result, std::string* error = nullptr);

} // namespace evaluation
} // namespace shape_motif
} // namespace pcl
