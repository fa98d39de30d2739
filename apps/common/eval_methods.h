#pragma once
// The method registry of shape_motif_eval: one entry per method name. A
// method that needs inputs this build cannot produce reports why instead of
// pretending (the app then exits 2 if it was asked for explicitly, and
// leaves it out of the default list).
//
// To add a method: append a MethodEntry in registeredMethods() whose
// factory builds an evaluation::Method bound to the object pool of the
// context (object id i < main->objects.size () is main->objects[i]; the
// extra-test objects follow).

#include "common/shape_motif_method.h"

#include <pcl_shape_motif/dataset.h>
#include <pcl_shape_motif/evaluation/baselines.h>
#include <pcl_shape_motif/evaluation/method.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace shape_motif_apps
{
namespace ev = pcl::shape_motif::evaluation;

struct EvalContext
{
  const pcl::shape_motif::Dataset* main = nullptr;
  /// May be null (no --extra-test).
  const pcl::shape_motif::Dataset* extra = nullptr;
  /// Clouds of main then extra objects.
  std::shared_ptr<const ev::CloudPool> clouds;
  /// Segment description sets of main then extra objects (same ids as
  /// clouds), e.g. the mean FPFH of every segment; null when this build has
  /// no description stage wired in (fpfh_nn and vocabulary_tree then report
  /// themselves unavailable).
  std::shared_ptr<const ev::DescriptionPool> descriptions;
  /// The shared front end (segments, descriptions) of main then extra
  /// objects; null when no method needing it was asked for.
  std::shared_ptr<const FrontEnd> front;
  /// Pipeline parameters of shape_motif.
  pcl::shape_motif::ShapeMotifParameters params;
  /// Share of its training objects shape_motif's familiarity threshold rejects.
  double rejection_quantile = pcl::shape_motif::ShapeMotifModel::kDefaultRejectionQuantile;
  std::uint64_t seed = 42;
  int threads = 0;
  int k = 1;
  /// The deep baselines (cnn_range, pointnet): epochs (0: each network's
  /// default), pointnet's points per candidate and normalization.
  int deep_epochs = 0;
  int deep_points = 256;
  bool deep_unit_sphere = false;
};

struct MethodEntry
{
  std::string name;
  /// Returns the method, or null with the reason in \a why_not.
  std::function<ev::Method::Ptr (const EvalContext&, std::string& why_not)> make;
};

/// Every method of shape_motif_eval, in the default order.
std::vector<MethodEntry>
registeredMethods ();

/// Lines for the report's notes about \a method after its evaluation (the
/// deep baselines' schedule, training curve, threads and BLAS); empty for
/// the others.
std::vector<std::string>
methodNotes (const ev::Method& method, const ev::MethodResult& result);
} // namespace shape_motif_apps
