#pragma once
// Shared by the apps that read a dataset and train or use a model: parallel
// description of dataset objects and the training summary JSON.

#include "common/app_util.h"

#include <pcl_shape_motif/dataset.h>
#include <pcl_shape_motif/shape_motif_hierarchy.h>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace shape_motif_apps
{
using Classifier = pcl::shape_motif::ShapeMotifHierarchy<pcl::PointXYZ>;

/// The model flags shape_motif_train and shape_motif_eval share, with the
/// library's defaults.
struct ModelFlags
{
  double sigma = pcl::shape_motif::ShapeMotifParameters ().sigma;
  unsigned whole_object_levels = pcl::shape_motif::ShapeMotifParameters ().whole_object_levels;
  unsigned max_prototypes = pcl::shape_motif::ShapeMotifParameters ().max_prototypes;
  double condense_radius = pcl::shape_motif::ShapeMotifParameters ().condense_radius;
  double scatter_weight = pcl::shape_motif::ShapeMotifParameters ().scatter_weight;
  unsigned point_budget = pcl::shape_motif::ShapeMotifParameters ().point_budget;
  double shape_distribution_weight = pcl::shape_motif::ShapeMotifParameters ().shape_distribution_weight;
  unsigned shape_distribution_samples = pcl::shape_motif::ShapeMotifParameters ().shape_distribution_samples;
  double shape_distribution_floor = pcl::shape_motif::ShapeMotifParameters ().shape_distribution_floor;
  double shape_distribution_bound = pcl::shape_motif::ShapeMotifParameters ().shape_distribution_bound;
  double shape_distribution_single_segment_weight =
      pcl::shape_motif::ShapeMotifParameters ().shape_distribution_single_segment_weight;
  unsigned min_flat_border_points =
      pcl::shape_motif::ShapeMotifParameters ().segmentation.refinement.min_flat_border_points;
  double min_face_alignment = pcl::shape_motif::ShapeMotifParameters ().segmentation.refinement.min_face_alignment;
  double curvature_noise_factor =
      pcl::shape_motif::ShapeMotifParameters ().segmentation.refinement.curvature_noise_factor;
};

/// Sets \a flags on \a params and validates the whole (validateParameters).
/// Returns false with the library's sentence (naming the parameter) in \a why.
bool
setModelFlags (const ModelFlags& flags, pcl::shape_motif::ShapeMotifParameters& params, std::string& why);

/// setModelFlags for an app. Returns -1 to go on, or exit code 2 after a
/// one-line error of \a app naming the flag.
int
applyModelFlags (const char* app, const ModelFlags& flags, pcl::shape_motif::ShapeMotifParameters& params);

/// The responses r_y as the JSON object {category: r_y} the apps print (0
/// for a category without a response).
nlohmann::json
responsesJson (const std::vector<std::string>& categories, const std::vector<double>& responses);

/// Parses "1,2,3" into levels; false on anything else.
bool
parseLevels (const std::string& text, std::vector<unsigned>& levels);

/// Describes every object of \a dataset (pre-computed segments from the
/// `label` field when present) in parallel; ok[i] says whether object i could
/// be described. Results do not depend on the thread count.
///
/// Objects listed without a cloud (DatasetLoadOptions::load_clouds false) are
/// loaded here, one per thread at a time, and their clouds and segments
/// released once described (the graph and extents are what training needs):
/// memory then follows the descriptions, not the point clouds. A file that
/// cannot be loaded, or has fewer than \a min_points finite points, gets
/// ok[i] = 0 and its message in problems[i] (empty otherwise). An object the
/// front end cannot describe gets ok[i] = 0 and, in reasons[i] when given,
/// the library's sentence why.
std::vector<pcl::shape_motif::ObjectDescription>
describeDataset (const Classifier& model, const pcl::shape_motif::Dataset& dataset, unsigned threads,
                 std::vector<char>& ok, const char* label, std::vector<std::string>* problems = nullptr,
                 std::size_t min_points = 1, bool segments_from_label = false,
                 std::vector<std::string>* reasons = nullptr);

/// The training summary: categories, object count, word category
/// distributions per description level, hierarchy sizes per motif level.
nlohmann::json
trainingSummary (const Classifier& model, const std::vector<pcl::shape_motif::ObjectDescription>& objects,
                 const std::vector<int>& labels);
} // namespace shape_motif_apps
