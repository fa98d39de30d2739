#include "common/eval_methods.h"

#include <algorithm>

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
  return m;
}
} // namespace shape_motif_apps
