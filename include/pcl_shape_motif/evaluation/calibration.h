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
  std::size_t records = 0;
};

/// Confidence of a record: the method's own (TestRecord::confidence) when it
/// gave one, else max score / sum of scores; NaN without a result or when
/// the scores are not a distribution (negative, e.g. distances).
PCL_SHAPE_MOTIF_EXPORT double
recordConfidence (const TestRecord& record);

/// Reliability of \a records (records without a result or whose truth is not
/// a training category, i.e. truth >= number of scores, are left out).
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
  double auc = 0.0;
};

PCL_SHAPE_MOTIF_EXPORT RejectionSummary
rejection (const MethodResult& result);
} // namespace evaluation
} // namespace shape_motif
} // namespace pcl
