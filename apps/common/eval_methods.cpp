#include "common/eval_methods.h"

#ifdef PCL_SHAPE_MOTIF_HAVE_DEEP
#include <pcl_shape_motif/deep/deep_method.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace shape_motif_apps
{
std::vector<MethodEntry>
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
                                                             ctx.params, ctx.rejection_quantile);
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
  // The deep baselines, trained from scratch on every split.
  for (const char* name : {"cnn_range", "pointnet"})
    m.push_back ({name, [name] (const EvalContext& ctx, std::string& why) -> ev::Method::Ptr {
#ifdef PCL_SHAPE_MOTIF_HAVE_DEEP
                    if (!ctx.main)
                    {
                      why = "no dataset";
                      return nullptr;
                    }
                    pcl::shape_motif::deep::DeepParameters p;
                    p.epochs = ctx.deep_epochs;
                    p.points = ctx.deep_points;
                    p.normalization = ctx.deep_unit_sphere ? pcl::shape_motif::deep::PointNormalization::UNIT_SPHERE
                                                           : pcl::shape_motif::deep::PointNormalization::METRIC;
                    p.seed = ctx.seed;
                    p.threads = std::max (ctx.threads, 1);
                    p.rejection_quantile = ctx.rejection_quantile;
                    p.network = std::string (name) == "cnn_range" ? pcl::shape_motif::deep::DeepNetwork::CNN_RANGE
                                                                  : pcl::shape_motif::deep::DeepNetwork::POINTNET;
                    return std::make_shared<pcl::shape_motif::deep::DeepMethod> (ctx.clouds, ctx.main->categories, p);
#else
                    (void) ctx;
                    (void) name;
                    why = "this build has no libtorch (install libtorch-dev and configure with "
                          "-DPCL_SHAPE_MOTIF_WITH_TORCH=ON)";
                    return nullptr;
#endif
                  }});
  return m;
}

std::vector<std::string>
methodNotes (const ev::Method& method, const ev::MethodResult& result)
{
  std::vector<std::string> lines;
#ifdef PCL_SHAPE_MOTIF_HAVE_DEEP
  namespace dp = pcl::shape_motif::deep;
  const auto* deep = dynamic_cast<const dp::DeepMethod*> (&method);
  if (!deep || deep->getTrainingLogs ().empty ())
    return lines;
  const auto& logs = deep->getTrainingLogs ();
  const std::size_t epochs = logs.front ().size ();
  std::string curve;
  for (std::size_t e = 0; e < epochs; ++e)
  {
    double train = 0.0, validation = 0.0, error = 0.0;
    for (const auto& log : logs)
    {
      train += log[e].train_loss;
      validation += log[e].validation_loss;
      error += log[e].validation_error;
    }
    const double n = static_cast<double> (logs.size ());
    char text[96];
    std::snprintf (text, sizeof (text), "%s%zu: %.3f/%.3f/%.1f%%", e ? ", " : "", e + 1, train / n, validation / n,
                   100.0 * error / n);
    curve += text;
  }
  char head[256];
  std::snprintf (head, sizeof (head),
                 "%s: %zu epochs, batch %d, Adam %.g halved at 50 %% and 75 %%, %.1f s training per split, "
                 "torch threads %d, BLAS %s",
                 result.name.c_str (), epochs, deep->getParameters ().batch_size, deep->getParameters ().learning_rate,
                 result.train_seconds, deep->getParameters ().threads, dp::blasLibrary ().c_str ());
  lines.emplace_back (head);
  lines.push_back (result.name +
                   " training loss / validation loss / validation error per epoch (mean over splits): " + curve);
#else
  (void)method;
  (void)result;
#endif
  return lines;
}
} // namespace shape_motif_apps
