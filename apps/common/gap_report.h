#pragma once
// The synthetic-to-real gap report of shape_motif_gap: per category, the
// front end's figures for synthetic scans and real objects side by side.

#include "common/model_io.h"

#include <nlohmann/json.hpp>

#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace shape_motif_apps
{
/// Figures of one object after the front end.
struct GapObjectStats
{
  double raw_points = 0, voxel_points = 0, patches = 0, segments = 0;
  double range = 0;             ///< centroid distance from the sensor origin [m]
  double extent[3] = {0, 0, 0}; ///< PCA extents (5-95 % span per axis, largest first) [m]
  double roughness_mm = 0;      ///< median RMS distance to the local plane [mm]
  double curvature = 0;         ///< median surface variation lambda0 / sum(lambda)
};

/// One side (synthetic or real) of one category.
struct GapSide
{
  std::vector<GapObjectStats> objects;
  /// Nearest-neighbour Hellinger distance of every segment description: for
  /// real segments to the nearest synthetic segment, for synthetic ones to
  /// the nearest segment of another synthetic object (the reference).
  std::vector<double> nn_distance;
  /// Category of the synthetic object holding the nearest segment (real side).
  std::map<std::string, std::size_t> nn_category;
  /// words[f - 1][w]: segments in word w of description level f (f = 1..3).
  std::vector<std::vector<std::size_t>> words;
};

struct GapCategory
{
  std::string name;
  GapSide synthetic, real;
};

struct GapReport
{
  std::vector<GapCategory> categories; ///< the shared categories, then the real_only ones
  std::vector<std::string> real_only;  ///< real categories without synthetic objects
  std::size_t undescribed_synthetic = 0, undescribed_real = 0;
  double normal_radius = 0, voxel_leaf = 0;
  bool model_dictionary = false; ///< words from the given model (else trained here)
};

/// Describes both datasets with \a model's front end (the defaults when it is
/// untrained) and fills \a report. False with a reason when no category is
/// shared or nothing can be described.
bool
computeGapReport (const Classifier& model, const pcl::shape_motif::Dataset& synthetic,
                  const pcl::shape_motif::Dataset& real, unsigned threads, GapReport& report, std::string* error);

void
printGapReport (const GapReport& report, std::ostream& out);

nlohmann::json
gapReportJson (const GapReport& report);

std::string
gapReportHtml (const GapReport& report);

} // namespace shape_motif_apps
