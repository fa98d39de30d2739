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
  std::uint64_t seed = 42;
  int threads = 0;
  int k = 1;
};

struct MethodEntry
{
  std::string name;
  /// Returns the method, or null with the reason in \a why_not.
  std::function<ev::Method::Ptr (const EvalContext&, std::string& why_not)> make;
};

inline std::vector<MethodEntry>
registeredMethods ()
{
  std::vector<MethodEntry> m;
  m.push_back ({"shape_motif", [] (const EvalContext& ctx, std::string& why) -> ev::Method::Ptr {
                  if (!ctx.front || !ctx.main)
                  {
                    why = "the front end (segmentation and descriptions) was not run";
                    return nullptr;
                  }
                  return std::make_shared<ShapeMotifMethod> (ctx.front, ctx.main->getLabels (), ctx.main->categories,
                                                             static_cast<unsigned> (std::max (ctx.threads, 0)),
                                                             ctx.params);
                }});
  // fpfh_nn and vocabulary_tree take per-object sets of segment descriptions.
  m.push_back ({"fpfh_nn", [] (const EvalContext& ctx, std::string& why) -> ev::Method::Ptr {
                  if (ctx.descriptions)
                    return std::make_shared<ev::FpfhNN> (ctx.descriptions);
                  why = "needs segment descriptions; the shared front end (segmentation and descriptions) was not run";
                  return nullptr;
                }});
  m.push_back ({"vocabulary_tree", [] (const EvalContext& ctx, std::string& why) -> ev::Method::Ptr {
                  if (ctx.descriptions)
                  {
                    ev::VocabularyTree::Parameters p; // depth 6, branching 8 (paper)
                    p.seed = ctx.seed;
                    return std::make_shared<ev::VocabularyTreeMethod> (ctx.descriptions, p);
                  }
                  why = "needs segment descriptions; the shared front end (segmentation and descriptions) was not run";
                  return nullptr;
                }});
  auto global = [] (ev::GlobalDescriptorNN::Descriptor d) {
    return [d] (const EvalContext& ctx, std::string&) -> ev::Method::Ptr {
      auto m = std::make_shared<ev::GlobalDescriptorNN> (d, ctx.clouds);
      m->setK (ctx.k);
      m->setSeed (static_cast<std::uint32_t> (ctx.seed));
      m->setNumberOfThreads (ctx.threads);
      return m;
    };
  };
  m.push_back ({"vfh_nn", global (ev::GlobalDescriptorNN::Descriptor::VFH)});
  m.push_back ({"esf_nn", global (ev::GlobalDescriptorNN::Descriptor::ESF)});
  // sac_primitives answers only ball, box and can, matched by category name.
  m.push_back ({"sac_primitives", [] (const EvalContext& ctx, std::string& why) -> ev::Method::Ptr {
                  if (!ctx.main)
                  {
                    why = "no dataset";
                    return nullptr;
                  }
                  auto m = std::make_shared<ev::SacPrimitives> (ctx.clouds, ctx.main->categories);
                  if (!m->canAnswerAny ())
                  {
                    why = "the dataset has none of the categories it can answer (ball, box, can)";
                    return nullptr;
                  }
                  m->setNumberOfThreads (ctx.threads);
                  return m;
                }});
  return m;
}
} // namespace shape_motif_apps
