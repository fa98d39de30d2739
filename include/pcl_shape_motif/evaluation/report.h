#pragma once
/// \file report.h
/// The evaluation report: JSON in the schema of the eval app and one
/// self-contained HTML file (inline SVG, no network, no scripts).
///
/// JSON schema (errors and rates as fractions in [0, 1]; NaN as null):
/// {"categories": [...],
///  "protocol": {"repetitions", "test_fraction", "seed", "dataset", "notes"},
///  "methods": {"<name>": {"error_mean", "error_std", "errors": [per repetition],
///                        "per_category": {category: rate},
///                        "confusion": [[row-normalized rates, rows = true]],
///                        "confusion_counts": [[summed over repetitions]],
///                        "rank1_rate", "rank2_rate", "rejected",
///                        "mistakes": [{"repetition", "object", "truth", "predicted",
///                                      "confidence"}] (wrong or no answer; object =
///                                      its file when object_names has it, else its id;
///                                      predicted null = no result),
///                        "seconds_per_object", "train_seconds",
///                        "calibration": {"ece", "records", "bins": [{"count",
///                                        "mean_confidence", "accuracy"}]},
///                        "extra_calibration": {...} (with an extra-test dataset),
///                        "rejection": {"correct_test", "correct_extra", "unknown",
///                                      "other", "accepted_correct_test",
///                                      "accepted_correct_extra", "rejected_unknown",
///                                      "rejected_other", "auc", "roc": [[far, tar]]}
///                                     (methods with a familiarity only)}, ...},
///  "levels": {"<method>": {"description_levels": [...], "motif_levels": [...],
///                          "error": [[...]], "confidence": [[...]],
///                          "hierarchy_error": [...]}},
///  "extra_test": {} or {"dataset", "categories": [extra-test categories],
///                       "methods": {"<name>": {"error_mean", "error_std", "errors",
///                                  "confusion": [[rates over the training categories;
///                                                 extra objects mapped by category name,
///                                                 unmatched ones not counted]],
///                                  "confusion_counts": [[...]], "objects",
///                                  "mistakes": [...] (as above; objects of no
///                                                training category are not listed)}}},
///  "incremental": {} or {"objects_per_category": [k, ...], "runs", "categories": [...],
///                        "accuracy": {category: {"mean", "min", "max": [one per k]}},
///                        "overall": {"mean", "min", "max"}, "labels_changed": [one per k],
///                        "learn_objects": {category: n}, "held_out_objects"}}

#include <pcl_shape_motif/evaluation/calibration.h>
#include <pcl_shape_motif/evaluation/method.h>
#include <pcl_shape_motif/export.h>

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace pcl
{
namespace shape_motif
{
namespace evaluation
{
/// Error and mean confidence per description level x motif level (paper
/// Fig. 8); NaN = no result (drawn grey).
struct LevelTable
{
  std::vector<int> description_levels; ///< Description level of each row.
  std::vector<int> motif_levels;       ///< Motif level of each column.
  /// description_levels.size () x motif_levels.size ().
  Eigen::MatrixXd error;
  Eigen::MatrixXd confidence; ///< Mean confidence, same shape as error.
  /// Test error of each hierarchy alone (argmax gamma, Eq. 3), one per
  /// description level; the ensemble (Eq. 4) should beat every one of them.
  std::vector<double> hierarchy_error;
};

/// Counts of training segments per word per category for one description
/// level (paper Fig. 5a): counts[word][category].
struct WordDistribution
{
  int level = 0;                                ///< The description level.
  std::vector<std::vector<std::size_t>> counts; ///< counts[word][category].
};

/// Points of the stimuli-response space (paper Fig. 11): response vectors of
/// test objects (and of extra-test objects, drawn smaller), embedded by
/// t-SNE when the HTML is rendered.
struct ResponseSpace
{
  std::string title; ///< Heading of the plot.
  /// n x num_categories response (score) vectors.
  Eigen::MatrixXd responses;
  /// True category per row (index into EvaluationReport::categories), or -1
  /// for an extra-test object whose category is not a training category.
  std::vector<int> truth;
  /// Per row: true = extra-test object.
  std::vector<bool> extra;
};

/// Real accuracy against real objects added by incremental learning (the
/// paper's): in run r the model trained on repetition r's split learns k
/// extra-test objects per category, drawn from one half of the extra-test
/// scenes, and classifies the objects of the other half. k = 0 is the model
/// as trained; a larger k adds objects to the smaller k's.
struct IncrementalCurve
{
  /// k of each point, ascending, 0 first; empty = no curve.
  std::vector<std::size_t> objects_per_category;
  /// The curves: the training categories of the held-out objects.
  std::vector<std::string> categories;
  /// accuracy[c][p][r]: share of run r's held-out objects of categories[c]
  /// labelled right after objects_per_category[p] objects per category were added.
  std::vector<std::vector<std::vector<double>>> accuracy;
  /// overall[p][r]: the same over every held-out object of those categories.
  std::vector<std::vector<double>> overall;
  /// labels_changed[p]: held-out labels (all runs) that differ from those at k = 0.
  std::vector<std::size_t> labels_changed;
  /// learn_objects[c]: the fewest objects of categories[c] a run's learning
  /// half held (a larger k adds all of them).
  std::vector<std::size_t> learn_objects;
  std::size_t held_out_objects = 0; ///< Held-out objects, summed over the runs.
};

/// Mean, smallest and largest value of a figure over runs.
struct Spread
{
  double mean = std::numeric_limits<double>::quiet_NaN (); ///< Mean over the finite values.
  double min = std::numeric_limits<double>::quiet_NaN ();  ///< Smallest finite value.
  double max = std::numeric_limits<double>::quiet_NaN ();  ///< Largest finite value.
};

/// The Spread of \a runs; NaN entries (no object in that run) are skipped.
/// \param[in] runs one value per run
/// \return mean, min and max of the finite values (all NaN when there is none)
PCL_SHAPE_MOTIF_EXPORT Spread
spreadOverRuns (const std::vector<double>& runs);

/// Everything toJson and toHtml write: the protocol, the result of every
/// method and the optional figures.
struct EvaluationReport
{
  std::vector<std::string> categories;      ///< Names of the training categories (index = label).
  std::string dataset;                      ///< Name or path of the dataset.
  std::size_t repetitions = 0;              ///< Number of repetitions (splits).
  double test_fraction = 0.0;               ///< Share of each category's objects in the test set.
  std::uint64_t seed = 0;                   ///< Seed of the evaluation (splits and seeded methods).
  std::vector<MethodResult> methods;        ///< One result per evaluated method.
  std::map<std::string, LevelTable> levels; ///< Level tables by method name.
  /// Extra-test dataset; empty name = none.
  std::string extra_dataset;
  std::vector<std::string> extra_categories; ///< Category names of the extra-test dataset.
  /// File of each object id of the methods' pool (TestRecord::object); may be
  /// empty or shorter, then the JSON names an object by its id.
  std::vector<std::string> object_names;
  /// Incremental learning of extra-test objects (empty objects_per_category: none).
  IncrementalCurve incremental;
  /// HTML only.
  std::vector<WordDistribution> word_distributions;
  std::vector<ResponseSpace> response_spaces; ///< HTML only: the stimuli-response spaces to plot.
  /// Free-text lines shown at the top of the HTML (e.g. methods not run).
  std::vector<std::string> notes;
};

/// The JSON report (pretty-printed, 2 spaces).
/// \param[in] report the results to write
/// \return the JSON text in the schema above, ending with a newline
PCL_SHAPE_MOTIF_EXPORT std::string
toJson (const EvaluationReport& report);

/// The HTML report. t-SNE of each ResponseSpace is computed here
/// (perplexity 30; k of the region grid = 5 % of the points, at least 1).
/// \param[in] report the results to write
/// \return one self-contained HTML document
PCL_SHAPE_MOTIF_EXPORT std::string
toHtml (const EvaluationReport& report);

/// Fixed category palette (10 colours, then repeating), "#rrggbb".
/// \param[in] category category index (any value)
/// \return the colour of category % 10
PCL_SHAPE_MOTIF_EXPORT std::string
categoryColor (std::size_t category);

} // namespace evaluation
} // namespace shape_motif
} // namespace pcl
