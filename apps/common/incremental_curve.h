#pragma once
// The incremental-learning curve of shape_motif_eval (--incremental-curve):
// how the synthetic-trained models do on real objects when they learn a few
// of them, the paper's incremental learning (addTrainingInstance).

#include "common/shape_motif_method.h"

#include <pcl_shape_motif/evaluation/metrics.h>
#include <pcl_shape_motif/evaluation/report.h>

#include <cstdint>
#include <string>
#include <vector>

namespace shape_motif_apps
{
/// What the curve is computed on.
struct IncrementalSetup
{
  /// k of the curve's points, ascending, without 0 (0 is always the first point).
  std::vector<std::size_t> objects_per_category;
  /// Object ids (in the front end) of the extra-test objects of a training category.
  std::vector<std::size_t> objects;
  std::vector<std::size_t> labels; ///< Training category of each object.
  std::vector<std::size_t> scenes; ///< Scene id of each object: a scene falls on one side.
  std::size_t num_categories = 0;  ///< Number of training categories.
  std::uint64_t seed = 42;         ///< Seed of the halves and of the order objects are learned in.
};

/// The learning and held-out halves of each run: scene-disjoint, stratified
/// per category (makeGroupedStratifiedSplits with test fraction 0.5; train =
/// the learning half, test = the held-out half), indices into setup.objects.
/// False with a message when the objects do not allow it (fewer than two
/// categories with two or more scenes).
bool
incrementalHalves (const IncrementalSetup& setup, std::size_t runs,
                   std::vector<pcl::shape_motif::evaluation::Split>& halves, std::string* error);

/// The objects run \a run learns, in order: the learning half's objects of
/// each category shuffled (seeded by setup.seed and the run), then taken
/// round-robin over the categories, the i-th of each category in round i,
/// so that the first k rounds hold k objects per category (fewer when the
/// half has fewer). \a order holds indices into setup.objects.
void
learningOrder (const IncrementalSetup& setup, const pcl::shape_motif::evaluation::Split& half, std::size_t run,
               std::vector<std::size_t>& order, std::vector<std::size_t>& round_of);

/// Run r copies repetition r's model (\a models: toBytes of each), learns
/// the first k rounds of its learning order for every k of the curve and
/// labels the held-out half (familiarity threshold 0: the labels are what is
/// measured). One run per model. False with a message when a model cannot
/// be read or learning fails.
bool
incrementalCurve (const std::vector<std::string>& models, const FrontEnd& front, const IncrementalSetup& setup,
                  const std::vector<std::string>& category_names, pcl::shape_motif::evaluation::IncrementalCurve& curve,
                  std::string* error);
} // namespace shape_motif_apps
