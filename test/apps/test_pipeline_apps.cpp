// End to end through the apps on a tiny synthetic dataset: synth -> train
// (summary JSON schema) -> classify (JSON lines) -> shards + merge -> eval
// (JSON report schema, HTML), and the bad-usage exit codes of each.
#include <pcl_shape_motif/shape_motif_hierarchy.h>

#include <gtest/gtest.h>

#include "common/run_app.h"
#include "common/temp_dir.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <glob.h>
#include <sys/stat.h>
#include <unistd.h>

namespace
{
using pcl::shape_motif::test::runForExitCode;

// One folder per test process: ctest runs the tests of this file as separate
// processes, possibly at the same time.
const std::string kWork = std::string (SHAPE_MOTIF_PIPELINE_WORK_DIR) + "/" + std::to_string (::getpid ());

std::string
slurp (const std::string& path)
{
  std::ifstream in (path);
  std::stringstream ss;
  ss << in.rdbuf ();
  return ss.str ();
}

bool
exists (const std::string& path)
{
  struct stat st;
  return ::stat (path.c_str (), &st) == 0;
}

const std::string kSynth = PCL_SHAPE_MOTIF_APP_SYNTH;
const std::string kTrain = PCL_SHAPE_MOTIF_APP_TRAIN;
const std::string kClassify = PCL_SHAPE_MOTIF_APP_CLASSIFY;
const std::string kMerge = PCL_SHAPE_MOTIF_APP_MERGE;
const std::string kEval = PCL_SHAPE_MOTIF_APP_EVAL;
const std::string kGap = PCL_SHAPE_MOTIF_APP_GAP;

/// The paths matching \a pattern, sorted; the pattern itself if none does (as a shell expands it).
std::vector<std::string>
globbed (const std::string& pattern)
{
  std::vector<std::string> paths;
  glob_t g;
  if (::glob (pattern.c_str (), GLOB_NOCHECK, nullptr, &g) == 0)
    paths.assign (g.gl_pathv, g.gl_pathv + g.gl_pathc);
  ::globfree (&g);
  return paths;
}

class PipelineApps : public ::testing::Test
{
protected:
  static void
  SetUpTestSuite ()
  {
    pcl::shape_motif::test::freshDir (kWork);
    ASSERT_EQ (runForExitCode (kSynth, {"--out", kWork + "/ds", "--scans-per-category", "8", "--categories",
                                        "box,ball,can", "--threads", "2"}),
               0);
  }
};
} // namespace

TEST_F (PipelineApps, TrainClassifyMergeEval)
{
  const std::string ds = kWork + "/ds";
  std::string out, err;
  ASSERT_EQ (runForExitCode (
                 kTrain,
                 {"--dataset", ds, "--model", kWork + "/m.smh", "--summary", kWork + "/summary.json", "--threads", "2"},
                 &out, &err),
             0)
      << err;
  EXPECT_NE (out.find ("word category distribution"), std::string::npos);
  const auto summary = nlohmann::json::parse (slurp (kWork + "/summary.json"));
  EXPECT_EQ (summary["categories"], nlohmann::json ({"ball", "box", "can"}));
  EXPECT_EQ (summary["training_objects"], 24);
  ASSERT_GE (summary["description_levels"].size (), 3u);
  for (unsigned f = 1; f <= 3; ++f)
  {
    const auto& level = summary["description_levels"][f - 1];
    EXPECT_EQ (level["level"], f);
    EXPECT_EQ (level["words"], 1u << f);
    EXPECT_EQ (level["category_distribution"].size (), 1u << f);
    EXPECT_EQ (level["category_distribution"][0].size (), 3u);
  }
  ASSERT_EQ (summary["hierarchies"].size (), 3u);
  EXPECT_GE (summary["hierarchies"][0]["motif_levels"].size (), 1u);
  EXPECT_TRUE (summary["hierarchies"][0]["motif_levels"][0].contains ("vertices"));
  EXPECT_TRUE (summary["hierarchies"][0]["motif_levels"][0].contains ("edges"));

  // classify --json: one object per input with the documented keys.
  const std::string box0 = ds + "/box/box_0_0.pcd", ball1 = ds + "/ball/ball_1_0.pcd";
  ASSERT_EQ (runForExitCode (kClassify, {"--model", kWork + "/m.smh", "--json", box0, ball1}, &out, &err), 0) << err;
  std::stringstream lines (out);
  std::string line;
  int n = 0;
  while (std::getline (lines, line))
  {
    const auto j = nlohmann::json::parse (line);
    for (const char* key : {"file", "label", "confidence", "responses", "segments"})
      EXPECT_TRUE (j.contains (key)) << key;
    EXPECT_EQ (j["responses"].size (), 3u);
    ++n;
  }
  EXPECT_EQ (n, 2);
  // Same output with 1 thread.
  std::string out1;
  ASSERT_EQ (runForExitCode (kClassify, {"--model", kWork + "/m.smh", "--json", "--threads", "1", box0, ball1}, &out1),
             0);
  EXPECT_EQ (out1, out);

  // Shards with the dictionary of m.smh, merged.
  for (const char* shard : {"a", "b"})
  {
    const std::string sd = kWork + "/shard_" + shard;
    namespace fs = std::filesystem;
    std::error_code ec; // like mkdir -p and cp in a shell: a failure shows in the training below
    for (const char* c : {"box", "ball", "can"})
      fs::create_directories (sd + "/" + c, ec);
    for (const char* c : {"box", "ball", "can"})
      for (int i = std::string (shard) == "a" ? 0 : 4; i < (std::string (shard) == "a" ? 4 : 8); ++i)
      {
        const std::string name =
            std::string (c) + "_" + std::to_string (i % 10) + "_" + std::to_string (i / 10) + ".pcd";
        fs::copy_file (ds + "/" + c + "/" + name, sd + "/" + c + "/" + name, fs::copy_options::overwrite_existing, ec);
      }
    ASSERT_EQ (runForExitCode (kTrain,
                               {"--dataset", sd, "--model", kWork + "/" + shard + ".smh", "--dictionary-from",
                                kWork + "/m.smh", "--threads", "2"},
                               &out, &err),
               0)
        << err;
  }
  ASSERT_EQ (runForExitCode (kMerge, {"--out", kWork + "/merged.smh", kWork + "/a.smh", kWork + "/b.smh"}, &out, &err),
             0)
      << err;
  ASSERT_EQ (runForExitCode (kClassify, {"--model", kWork + "/merged.smh", box0, ball1}, &out, &err), 0) << err;
  // A model with another dictionary does not merge.
  ASSERT_EQ (
      runForExitCode (kTrain, {"--dataset", ds, "--model", kWork + "/other.smh", "--seed", "5", "--threads", "2"}), 0);
  EXPECT_EQ (runForExitCode (kMerge, {"--out", kWork + "/bad.smh", kWork + "/a.smh", kWork + "/other.smh"}, &out, &err),
             2);
  EXPECT_FALSE (exists (kWork + "/bad.smh"));
  EXPECT_NE (err.find ("cannot be merged"), std::string::npos) << err;

  // eval: the JSON report schema, and an HTML file.
  ASSERT_EQ (runForExitCode (kEval,
                             {"--dataset", ds, "--repetitions", "1", "--methods", "shape_motif,fpfh_nn,esf_nn",
                              "--threads", "2", "--report", kWork + "/report.json", "--html", kWork + "/report.html"},
                             &out, &err),
             0)
      << err;
  EXPECT_NE (out.find ("shape_motif"), std::string::npos);
  const auto report = nlohmann::json::parse (slurp (kWork + "/report.json"));
  EXPECT_EQ (report["categories"].size (), 3u);
  for (const char* m : {"shape_motif", "fpfh_nn", "esf_nn"})
  {
    ASSERT_TRUE (report["methods"].contains (m)) << m;
    const auto& r = report["methods"][m];
    for (const char* key : {"error_mean", "error_std", "per_category", "confusion", "seconds_per_object"})
      EXPECT_TRUE (r.contains (key)) << m << " " << key;
    EXPECT_GE (r["error_mean"].get<double> (), 0.0);
    EXPECT_LE (r["error_mean"].get<double> (), 1.0);
  }
  EXPECT_TRUE (report["levels"].contains ("shape_motif"));
  const std::string html = slurp (kWork + "/report.html");
  EXPECT_NE (html.find ("<svg"), std::string::npos);
  // Self-contained: no external script, style sheet or image.
  EXPECT_EQ (html.find ("<script src"), std::string::npos);
  EXPECT_EQ (html.find ("<link"), std::string::npos);
  EXPECT_EQ (html.find ("<img src=\"http"), std::string::npos);
}

TEST_F (PipelineApps, BadUsageExitsTwo)
{
  std::string out, err;
  EXPECT_EQ (runForExitCode (kTrain, {"--model", kWork + "/x.smh"}, &out, &err), 2);
  EXPECT_EQ (runForExitCode (kTrain, {"--dataset", kWork + "/no_such_dir", "--model", kWork + "/x.smh"}, &out, &err),
             2);
  EXPECT_NE (err.find ("no_such_dir"), std::string::npos) << err;
  EXPECT_FALSE (exists (kWork + "/x.smh"));
  EXPECT_EQ (runForExitCode (kTrain,
                             {"--dataset", kWork + "/ds", "--model", kWork + "/x.smh", "--description-levels", "1,9"},
                             &out, &err),
             2);
  std::ofstream (kWork + "/corrupt.smh") << "PCLSMOTF garbage";
  EXPECT_EQ (runForExitCode (kClassify, {"--model", kWork + "/corrupt.smh", kWork + "/ds/box/box_0_0.pcd"}, &out, &err),
             2);
  EXPECT_NE (err.find ("corrupt.smh"), std::string::npos) << err;
  EXPECT_EQ (runForExitCode (kClassify, {"--model", kWork + "/corrupt.smh"}, &out, &err), 2);
  EXPECT_EQ (runForExitCode (kMerge, {kWork + "/corrupt.smh"}, &out, &err), 2);
  EXPECT_EQ (runForExitCode (kEval, {"--dataset", kWork + "/ds", "--methods", "nope"}, &out, &err), 2);
  EXPECT_EQ (runForExitCode (kEval, {"--dataset", kWork + "/ds", "--description-levels", "0"}, &out, &err), 2);
  for (const char* bad : {"-0.1", "0.7", "nan"})
  {
    EXPECT_EQ (runForExitCode (kEval, {"--dataset", kWork + "/ds", "--rejection-quantile", bad}, &out, &err), 2) << bad;
    EXPECT_NE (err.find ("--rejection-quantile"), std::string::npos) << err;
  }
  for (const std::string& app : {kTrain, kClassify, kMerge, kEval})
    EXPECT_EQ (runForExitCode (app, {"--help"}, &out, &err), 0) << app;
}

namespace
{
/// Copies a binary x y z PCD (as shape_motif_synth writes) to an ASCII PCD with
/// an extra `label` field: label = point index / 10 (strips of pixels, like an
/// instance or class id that has nothing to do with the object's parts).
bool
addLabelField (const std::string& in_path, const std::string& out_path)
{
  std::ifstream in (in_path, std::ios::binary);
  std::string line;
  std::size_t points = 0;
  while (std::getline (in, line) && line.rfind ("DATA", 0) != 0)
    if (line.rfind ("POINTS ", 0) == 0)
      points = std::stoul (line.substr (7));
  if (line != "DATA binary" || points == 0)
    return false;
  std::vector<float> xyz (3 * points);
  in.read (reinterpret_cast<char*> (xyz.data ()), static_cast<std::streamsize> (xyz.size () * sizeof (float)));
  if (!in)
    return false;
  std::ofstream out (out_path);
  out << "VERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH " << points
      << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << points << "\nDATA ascii\n";
  out.precision (9);
  for (std::size_t i = 0; i < points; ++i)
    out << xyz[3 * i] << " " << xyz[3 * i + 1] << " " << xyz[3 * i + 2] << " " << i / 10 << "\n";
  return static_cast<bool> (out);
}
} // namespace

TEST_F (PipelineApps, LabelFieldIsSegmentsOnlyOnRequest)
{
  const std::string ds = kWork + "/ds", model = kWork + "/labels.smh";
  std::string out, err;
  ASSERT_EQ (runForExitCode (kTrain, {"--dataset", ds, "--model", model, "--threads", "2"}, &out, &err), 0) << err;
  const std::string plain = ds + "/box/box_1_0.pcd", labeled = kWork + "/labeled_box.pcd";
  ASSERT_TRUE (addLabelField (plain, labeled));
  std::string out_plain, out_default, out_flag;
  ASSERT_EQ (runForExitCode (kClassify, {"--model", model, "--json", plain}, &out_plain, &err), 0) << err;
  ASSERT_EQ (runForExitCode (kClassify, {"--model", model, "--json", labeled}, &out_default, &err), 0) << err;
  ASSERT_EQ (
      runForExitCode (kClassify, {"--model", model, "--json", "--segments-from-label", labeled}, &out_flag, &err), 0)
      << err;
  auto j_plain = nlohmann::json::parse (out_plain), j_default = nlohmann::json::parse (out_default),
       j_flag = nlohmann::json::parse (out_flag);
  // By default the label field is ignored: the same result as x y z only.
  j_plain.erase ("file");
  j_default.erase ("file");
  j_flag.erase ("file");
  EXPECT_EQ (j_default, j_plain);
  // With the flag the labels are the segments (refined by Alg. 1): another result.
  EXPECT_NE (j_flag, j_plain);
  ASSERT_EQ (runForExitCode (kClassify, {"--help"}, &out, &err), 0);
  EXPECT_NE (out.find ("--segments-from-label"), std::string::npos);
}

TEST_F (PipelineApps, GapReport)
{
  const std::string ds = kWork + "/ds", real = kWork + "/gap_real";
  std::string out, err;
  // "Real" objects: a second synthetic dataset of another seed and no ball category.
  ASSERT_EQ (
      runForExitCode (kSynth, {"--out", real, "--scans-per-category", "3", "--categories", "box,can", "--seed", "5"}),
      0);
  ASSERT_EQ (
      runForExitCode (kGap,
                      {"--synthetic", ds, "--real", real, "--json", kWork + "/gap.json", "--html", kWork + "/gap.html"},
                      &out, &err),
      0)
      << err;
  EXPECT_NE (out.find ("== box"), std::string::npos) << out;
  const auto j = nlohmann::json::parse (slurp (kWork + "/gap.json"));
  ASSERT_TRUE (j["categories"].contains ("box"));
  ASSERT_TRUE (j["categories"].contains ("can"));
  EXPECT_FALSE (j["categories"].contains ("ball"));
  const auto& box = j["categories"]["box"];
  EXPECT_EQ (box["synthetic"]["objects"], 8);
  EXPECT_EQ (box["real"]["objects"], 3);
  EXPECT_GT (box["real"]["medians"]["voxel_points"].get<double> (), 0.0);
  EXPECT_EQ (box["words_total_variation"].size (), 3u);
  EXPECT_FALSE (box["real"]["nn_distance"].empty ());
  EXPECT_NE (slurp (kWork + "/gap.html").find ("<svg"), std::string::npos);
  // Bad usage and bad input: exit 2, nothing written.
  EXPECT_EQ (runForExitCode (kGap, {"--synthetic", ds}, &out, &err), 2);
  EXPECT_EQ (runForExitCode (kGap, {"--synthetic", ds, "--real", kWork + "/missing"}, &out, &err), 2);
  EXPECT_EQ (runForExitCode (kGap, {"--synthetic", ds, "--real", real, "--json", kWork + "/no/dir/g.json"}, &out, &err),
             2);
  EXPECT_FALSE (exists (kWork + "/no"));
}

TEST_F (PipelineApps, EvalExtraTrainJoinsTheTrainingSideOnly)
{
  const std::string ds = kWork + "/ds", more = kWork + "/extra_train";
  std::string out, err;
  ASSERT_EQ (runForExitCode (kSynth,
                             {"--out", more, "--scans-per-category", "3", "--categories", "plate,ball", "--seed", "9"}),
             0);
  ASSERT_EQ (
      runForExitCode (kEval, {"--dataset", ds, "--methods", "esf_nn", "--report", kWork + "/plain.json"}, &out, &err),
      0)
      << err;
  ASSERT_EQ (runForExitCode (
                 kEval, {"--dataset", ds, "--methods", "esf_nn", "--extra-train", more, "--report", kWork + "/xt.json"},
                 &out, &err),
             0)
      << err;
  const auto plain = nlohmann::json::parse (slurp (kWork + "/plain.json"));
  const auto xt = nlohmann::json::parse (slurp (kWork + "/xt.json"));
  // Categories: the union, sorted; the new one (plate) is never a test category.
  EXPECT_EQ (xt["categories"], nlohmann::json ({"ball", "box", "can", "plate"}));
  const auto& counts = xt["methods"]["esf_nn"]["confusion_counts"];
  ASSERT_EQ (counts.size (), 4u);
  double tested = 0.0, plate_row = 0.0, plain_tested = 0.0;
  for (std::size_t i = 0; i < 4; ++i)
    for (const auto& v : counts[i])
    {
      tested += v.get<double> ();
      plate_row += i == 3 ? v.get<double> () : 0.0;
    }
  for (const auto& row : plain["methods"]["esf_nn"]["confusion_counts"])
    for (const auto& v : row)
      plain_tested += v.get<double> ();
  EXPECT_EQ (plate_row, 0.0);
  EXPECT_EQ (tested, plain_tested) << "the same test objects with and without --extra-train";
  bool noted = false;
  for (const auto& n : xt["protocol"]["notes"])
    noted = noted || n.get<std::string> ().find ("--extra-train") != std::string::npos;
  EXPECT_TRUE (noted);
  EXPECT_EQ (runForExitCode (kEval, {"--dataset", ds, "--extra-train", kWork + "/missing"}, &out, &err), 2);
}

TEST_F (PipelineApps, EvalIncrementalCurveLearnsExtraTestObjects)
{
  // Extra-test objects: other instances of the same categories (another
  // seed), 4 scenes (instances) of 3 views each per category.
  const std::string ds = kWork + "/ds", real = kWork + "/curve_real";
  std::string out, err;
  ASSERT_EQ (runForExitCode (kSynth, {"--out", real, "--scans-per-category", "12", "--instances-per-category", "4",
                                      "--categories", "box,ball,can", "--seed", "5", "--threads", "2"}),
             0);
  // The paper's ensemble alone (no shape distributions): with them the small
  // model labels nearly every held-out object right, leaving learning no
  // label to move, and this test checks that learning moves labels.
  auto curveOf = [&] (const std::string& threads, const std::string& name) {
    EXPECT_EQ (runForExitCode (kEval,
                               {"--dataset", ds, "--methods", "shape_motif", "--repetitions", "2", "--extra-test", real,
                                "--incremental-curve", "4,1", "--threads", threads, "--report", kWork + "/" + name,
                                "--html", kWork + "/" + name + ".html", "--shape-distribution-weight", "0"},
                               &out, &err),
               0)
        << err;
    return nlohmann::json::parse (slurp (kWork + "/" + name))["incremental"];
  };
  const auto curve = curveOf ("2", "curve.json");
  ASSERT_FALSE (curve.empty ());
  EXPECT_EQ (curve["objects_per_category"], nlohmann::json ({0, 1, 4}));
  EXPECT_EQ (curve["runs"], 2);
  EXPECT_EQ (curve["categories"], nlohmann::json ({"ball", "box", "can"}));
  // Half of the 36 objects (by scene) are held out in each of the 2 runs.
  EXPECT_GE (curve["held_out_objects"].get<int> (), 2 * 12);
  EXPECT_LE (curve["held_out_objects"].get<int> (), 2 * 24);
  for (const auto& c : {"ball", "box", "can"})
  {
    EXPECT_EQ (curve["learn_objects"][c].get<int> () % 3, 0) << "whole scenes of 3 views";
    for (const auto& v : curve["accuracy"][c]["mean"])
      EXPECT_TRUE (v.get<double> () >= 0.0 && v.get<double> () <= 1.0);
  }
  EXPECT_EQ (curve["labels_changed"][0], 0);
  // The learned objects move labels: without learning every point would be
  // the first (the model is trained on 6 objects per category; 4 more of other
  // instances change some held-out labels, deterministically).
  EXPECT_GT (curve["labels_changed"][2].get<int> (), 0);
  EXPECT_NE (curve["overall"]["mean"][0], curve["overall"]["mean"][2]);
  // Deterministic whatever the thread count.
  EXPECT_EQ (curveOf ("1", "curve1.json"), curve);
  EXPECT_NE (slurp (kWork + "/curve.json.html").find ("added by incremental learning"), std::string::npos);
  EXPECT_NE (out.find ("incremental learning of extra-test objects"), std::string::npos);

  // Bad usage: exit 2 before any method runs, nothing written.
  for (const auto& bad :
       {std::vector<std::string>{"--incremental-curve", "1,3"},
        std::vector<std::string>{"--extra-test", real, "--incremental-curve", "0,3"},
        std::vector<std::string>{"--extra-test", real, "--incremental-curve", "three"},
        std::vector<std::string>{"--extra-test", real, "--incremental-curve", "1,1"},
        std::vector<std::string>{"--extra-test", real, "--incremental-curve", "1", "--methods", "esf_nn"}})
  {
    std::vector<std::string> args{"--dataset", ds, "--report", kWork + "/bad_curve.json"};
    args.insert (args.end (), bad.begin (), bad.end ());
    EXPECT_EQ (runForExitCode (kEval, args, &out, &err), 2) << bad.back ();
    EXPECT_NE (err.find ("--incremental-curve"), std::string::npos) << err;
    EXPECT_FALSE (exists (kWork + "/bad_curve.json"));
  }
}

TEST_F (PipelineApps, IncrementalLearningEqualsMergingAShard)
{
  // train(A) + incremental(B) must give the model merge(train(A), shard(B)) gives:
  // the paper's incremental learning keeps the dictionary and adds prototypes.
  // Exactly so for exact prototypes (condensed ones group in another order:
  // CondensedModelsTrainMergeAndClassify).
  const std::string ds = kWork + "/ds", more = kWork + "/more", base = kWork + "/base.smh";
  std::string out, err;
  ASSERT_EQ (runForExitCode (
                 kSynth, {"--out", more, "--scans-per-category", "2", "--categories", "ball,box,can", "--seed", "3"}),
             0);
  ASSERT_EQ (runForExitCode (kTrain, {"--dataset", ds, "--model", base, "--condense-radius", "0"}, &out, &err), 0)
      << err;
  ASSERT_EQ (runForExitCode (kTrain, {"--dataset", more, "--model", kWork + "/incr.smh", "--incremental-from", base},
                             &out, &err),
             0)
      << err;
  ASSERT_EQ (runForExitCode (kTrain, {"--dataset", more, "--model", kWork + "/shard.smh", "--dictionary-from", base},
                             &out, &err),
             0)
      << err;
  ASSERT_EQ (runForExitCode (kMerge, {"--out", kWork + "/merged_incr.smh", base, kWork + "/shard.smh"}, &out, &err), 0)
      << err;
  // Same learned model; the familiarity records differ (see ShapeMotifModel::learnedBytes).
  pcl::shape_motif::ShapeMotifModel incr, merged, before;
  ASSERT_TRUE (incr.load (kWork + "/incr.smh"));
  ASSERT_TRUE (merged.load (kWork + "/merged_incr.smh"));
  ASSERT_TRUE (before.load (base));
  EXPECT_NE (incr.learnedBytes (), before.learnedBytes ()) << "nothing was learned";
  EXPECT_EQ (incr.learnedBytes (), merged.learnedBytes ());
  EXPECT_EQ (incr.getTrainingObjectCount (), merged.getTrainingObjectCount ());
  // A category the model does not know, or parameters given with it: exit 2, nothing written.
  ASSERT_EQ (
      runForExitCode (kSynth, {"--out", kWork + "/plates", "--scans-per-category", "1", "--categories", "plate"}), 0);
  EXPECT_EQ (runForExitCode (kTrain,
                             {"--dataset", kWork + "/plates", "--model", kWork + "/x.smh", "--incremental-from", base},
                             &out, &err),
             2);
  EXPECT_NE (err.find ("plate"), std::string::npos) << err;
  EXPECT_EQ (
      runForExitCode (kTrain,
                      {"--dataset", more, "--model", kWork + "/x.smh", "--sigma", "0.01", "--incremental-from", base},
                      &out, &err),
      2);
  EXPECT_FALSE (exists (kWork + "/x.smh"));
}

TEST_F (PipelineApps, CondensedModelsTrainMergeAndClassify)
{
  // --condense-radius through train, merge and classify: the summary reports
  // the kept prototypes and the stated bound, shards merge into a model with
  // the union's counts, and a bad radius is bad usage.
  const std::string ds = kWork + "/ds", more = kWork + "/more_c", model = kWork + "/condensed.smh";
  std::string out, err;
  ASSERT_EQ (runForExitCode (kTrain,
                             {"--dataset", ds, "--model", model, "--condense-radius", "0.08", "--summary",
                              kWork + "/condensed.json"},
                             &out, &err),
             0)
      << err;
  EXPECT_NE (out.find ("prototypes for"), std::string::npos) << out;
  const auto summary = nlohmann::json::parse (slurp (kWork + "/condensed.json"));
  EXPECT_GT (summary["kernel_error_bound"].get<double> (), 0.0);
  EXPECT_LE (summary["kernel_error_bound"].get<double> (), 1.0);
  std::size_t prototypes = 0, descriptions = 0;
  for (const auto& h : summary["hierarchies"])
    for (const auto& l : h["motif_levels"])
    {
      prototypes += l["prototypes"].get<std::size_t> ();
      descriptions += l["descriptions"].get<std::size_t> ();
    }
  EXPECT_LT (prototypes, descriptions);
  // The file stores each distinct prototype once; singleton groups are shared
  // by the hierarchies.
  const auto distinct = summary["distinct_prototypes"].get<std::size_t> ();
  EXPECT_GT (distinct, 0u);
  EXPECT_LT (distinct, prototypes);
  EXPECT_NE (out.find (std::to_string (distinct) + " distinct prototypes stored"), std::string::npos) << out;
  pcl::shape_motif::ShapeMotifModel m;
  ASSERT_TRUE (m.load (model));
  EXPECT_EQ (m.getParameters ().condense_radius, 0.08);
  EXPECT_EQ (m.getEnsemble ().getNumberOfDistinctPrototypes (), distinct);

  ASSERT_EQ (runForExitCode (
                 kSynth, {"--out", more, "--scans-per-category", "2", "--categories", "ball,box,can", "--seed", "5"}),
             0);
  ASSERT_EQ (runForExitCode (kTrain, {"--dataset", more, "--model", kWork + "/shard_c.smh", "--dictionary-from", model},
                             &out, &err),
             0)
      << err;
  ASSERT_EQ (runForExitCode (kMerge, {"--out", kWork + "/merged_c.smh", model, kWork + "/shard_c.smh"}, &out, &err), 0)
      << err;
  pcl::shape_motif::ShapeMotifModel merged, shard;
  ASSERT_TRUE (merged.load (kWork + "/merged_c.smh"));
  ASSERT_TRUE (shard.load (kWork + "/shard_c.smh"));
  const auto& me = merged.getEnsemble ();
  for (std::size_t h = 0; h < me.getNumberOfHierarchies (); ++h)
  {
    std::size_t a = 0, b = 0, c = 0;
    for (std::size_t l = 1; l <= 5; ++l)
    {
      a += m.getEnsemble ().getHierarchy (h).getLevelSize (l).descriptions;
      b += shard.getEnsemble ().getHierarchy (h).getLevelSize (l).descriptions;
      c += me.getHierarchy (h).getLevelSize (l).descriptions;
    }
    EXPECT_EQ (c, a + b) << "hierarchy " << h;
  }
  std::vector<std::string> classify{"--model", kWork + "/merged_c.smh", "--json"};
  const auto balls = globbed (more + "/ball/*.pcd");
  classify.insert (classify.end (), balls.begin (), balls.end ());
  ASSERT_EQ (runForExitCode (kClassify, classify, &out, &err), 0) << err;
  EXPECT_NE (out.find ("\"label\""), std::string::npos);

  for (const char* bad : {"-0.1", "1.5", "nan"})
  {
    EXPECT_EQ (runForExitCode (kTrain, {"--dataset", ds, "--model", kWork + "/bad_c.smh", "--condense-radius", bad},
                               &out, &err),
               2)
        << bad;
    EXPECT_FALSE (exists (kWork + "/bad_c.smh"));
  }
  // The shape distribution flags: bad values exit 2 naming the flag, nothing written.
  for (const auto& bad : {std::vector<std::string>{"--shape-distribution-weight", "-1"},
                          std::vector<std::string>{"--shape-distribution-weight", "nan"},
                          std::vector<std::string>{"--shape-distribution-samples", "0"},
                          std::vector<std::string>{"--shape-distribution-floor", "1.5"},
                          std::vector<std::string>{"--shape-distribution-floor", "-0.1"},
                          std::vector<std::string>{"--shape-distribution-bound", "-1"},
                          std::vector<std::string>{"--shape-distribution-bound", "5000"},
                          std::vector<std::string>{"--shape-distribution-single-segment-weight", "-1"},
                          std::vector<std::string>{"--shape-distribution-single-segment-weight", "5000"}})
  {
    std::vector<std::string> args{"--dataset", ds, "--model", kWork + "/bad_sd.smh"};
    args.insert (args.end (), bad.begin (), bad.end ());
    EXPECT_EQ (runForExitCode (kTrain, args, &out, &err), 2) << bad[0] << " " << bad[1];
    EXPECT_NE (err.find (bad[0]), std::string::npos) << err;
    EXPECT_FALSE (exists (kWork + "/bad_sd.smh"));
  }
}
