// shape_motif_merge: merge models trained on disjoint shards with the same
// dictionary (shape_motif_train --dictionary-from MODEL) into one model that
// gives the responses of training on the union of the shards.

#include "common/model_io.h"

#include <pcl/console/print.h>

#include <boost/program_options.hpp>

#include <iostream>

namespace po = boost::program_options;
using namespace shape_motif_apps;

int
main (int argc, char** argv)
{
  const char* kApp = "shape_motif_merge";
  std::string out_path;
  std::vector<std::string> models;
  po::options_description opts (
      "Usage: shape_motif_merge --out FILE MODEL MODEL...\n"
      "Merges shard models that share one dictionary and the same parameters\n"
      "(train shards with shape_motif_train --dictionary-from MODEL). The result\n"
      "equals training on the union of the shards, in the order given.\n"
      "Exit codes: 0 ok, 2 bad usage or input (unreadable or incompatible model), 1 other.\nOptions");
  // clang-format off
  opts.add_options ()
    ("help,h", "show this help")
    ("out", po::value (&out_path), "merged model (written atomically)");
  // clang-format on
  po::variables_map vm;
  if (const int code = parseCommandLine (argc, argv, kApp, opts, vm, models); code >= 0)
    return code;
  if (out_path.empty () || models.empty ())
    return fail (kApp, "--out and at least one model are required (see --help)", kExitBadInput);
  if (const int code = checkOutputFile (kApp, "--out", out_path); code >= 0)
    return code;
  pcl::console::setVerbosityLevel (pcl::console::L_ALWAYS);
  Classifier merged;
  std::string err;
  if (!merged.load (models[0], &err))
    return fail (kApp, err, kExitBadInput);
  for (std::size_t i = 1; i < models.size (); ++i)
  {
    Classifier shard;
    if (!shard.load (models[i], &err))
      return fail (kApp, err, kExitBadInput);
    if (!merged.merge (shard, &err))
      return fail (kApp, "'" + models[i] + "' cannot be merged into '" + models[0] + "': " + err, kExitBadInput);
  }
  if (!merged.save (out_path, &err))
    return fail (kApp, err, kExitFailure);
  std::cout << "merged " << models.size () << " models into " << out_path << "\n";
  return kExitOk;
}
