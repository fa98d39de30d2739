#pragma once
/// \file calibration.h
/// Does the confidence mean what it says, and does the method know when it
/// does not know: reliability diagram and expected calibration error of the
/// confidence, and the rejection of objects of no category by familiarity.
#include <pcl_shape_motif/evaluation/method.h>
#include <pcl_shape_motif/export.h>

#include <cstddef>
#include <utility>
#include <vector>

namespace pcl
{
namespace shape_motif
{
namespace evaluation
{
/// Reliability diagram: records with a result, a confidence and a
/// training-category truth, binned by confidence into equal-width bins over
/// [0, 1]. ece is NaN when no record has a confidence.
struct CalibrationSummary
{
  std::vector<std::size_t> count;      ///< records per bin
  std::vector<double> mean_confidence; ///< per bin (NaN when empty)
  std::vector<double> accuracy;        ///< per bin: share labelled right (NaN when empty)
  /// Expected calibration error: sum over bins of count / n * |accuracy - mean_confidence|.
  double ece = 0.0;
  std::size_t records = 0; ///< records binned (with a confidence)
};

/// Confidence of a record: the method's own (TestRecord::confidence) when it
/// gave one, else max score / sum of scores; NaN without a result or when
/// the scores are not a distribution (negative, e.g. distances).
/// \param[in] record one test outcome
/// \return the confidence, or NaN
PCL_SHAPE_MOTIF_EXPORT double
recordConfidence (const TestRecord& record);

/// Reliability of \a records (records without a result or whose truth is not
/// a training category, i.e. truth >= number of scores, are left out).
/// \param[in] records test outcomes, e.g. MethodResult::records
/// \param[in] bins number of confidence bins (at least 1 is used)
/// \return the reliability diagram and its expected calibration error
PCL_SHAPE_MOTIF_EXPORT CalibrationSummary
calibration (const std::vector<TestRecord>& records, std::size_t bins = 10);

/// Rejection by familiarity (methods that report one). Positives: records
/// labelled right -- of the test splits and, separately, of the extra-test
/// objects of a training category; negatives: extra-test objects of no
/// category (TestRecord::unknown). A record is rejected when its familiarity
/// is below its repetition's threshold.
struct RejectionSummary
{
  bool available = false; ///< false: the method reports no familiarity
  /// \var correct_test
  /// correct test records with a familiarity
  /// \var correct_extra
  /// correct extra-test records of a training category with a familiarity
  /// \var unknown
  /// extra-test records of no category (TestRecord::unknown) with a familiarity
  /// \var other
  /// extra-test records of a non-training category, not unknown, with a familiarity
  std::size_t correct_test = 0, correct_extra = 0, unknown = 0, other = 0;
  double accepted_correct_test = 0.0;  ///< share of correct test records kept
  double accepted_correct_extra = 0.0; ///< share of correct extra-test records kept
  double rejected_unknown = 0.0;       ///< share of unknown objects rejected
  /// Extra-test objects of a category the training does not have but not
  /// marked unknown (e.g. apples for a model without fruit): share rejected.
  double rejected_other = 0.0;
  /// ROC of familiarity as a score, unknown (negative) against correct test
  /// and extra records (positive): (false accept rate, true accept rate) from
  /// the strictest threshold to none, and its area (0.5 = chance).
  std::vector<std::pair<double, double>> roc;
  double auc = 0.0; ///< area under roc; 0 when there are no positives or no negatives
};

/// Rejection analysis of \a result (see RejectionSummary); records without a
/// familiarity are left out.
/// \param[in] result the outcomes of one method, with extra-test records
/// \return the summary; RejectionSummary::available is false when no record
/// has a familiarity
PCL_SHAPE_MOTIF_EXPORT RejectionSummary
rejection (const MethodResult& result);
} // namespace evaluation
} // namespace shape_motif
} // namespace pcl
