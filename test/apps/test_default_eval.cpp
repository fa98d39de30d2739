// The paper's claim on the embedded default, end to end through the apps:
// generate the default synthetic seven-category dataset (7 x 264 scans, seed 1),
// run shape_motif_eval (5 stratified splits, seed 42) and check that the
// ensemble (Eq. 4) beats every one of its hierarchies alone (Eq. 3), and that
// its error stays far below the 18 % the paper's sigma = 0.025 gave here, and
// below the best baseline's (esf_nn) in the same run.
// The same models classify the committed real fixture (96 mOSD Kinect objects,
// x y z only): the synthetic-to-real figure must not regress, nor the
// incremental-learning curve on it.
// About 4 minutes on 2 cores: the front end describes 2 014 objects.
#include <gtest/gtest.h>

#include "common/run_app.h"
#include "common/temp_dir.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>
#include <unistd.h>

namespace
{
/// Exit code of \a app run with \a args; its stdout and stderr are written to \a log.
int
run (const std::string& app, const std::vector<std::string>& args, const std::string& log)
{
  const auto r = pcl::shape_motif::test::runApp (app, args);
  std::ofstream (log) << r.out << r.err;
  return r.code;
}
} // namespace

TEST (DefaultEvaluation, EnsembleBeatsEverySingleHierarchy)
{
  const std::string work = std::string (SHAPE_MOTIF_DEFAULT_EVAL_WORK_DIR) + "/" + std::to_string (::getpid ());
  ASSERT_TRUE (pcl::shape_motif::test::freshDir (work));
  ASSERT_EQ (run (PCL_SHAPE_MOTIF_APP_SYNTH, {"--out", work + "/ds", "--threads", "2"}, work + "/synth.log"), 0);
  ASSERT_EQ (run (PCL_SHAPE_MOTIF_APP_SYNTH, {"--out", work + "/unknown", "--unknown", "10", "--threads", "2"},
                  work + "/synth.log"),
             0);
  ASSERT_EQ (run (PCL_SHAPE_MOTIF_APP_EVAL,
                  {"--dataset", work + "/ds", "--methods", "shape_motif,esf_nn", "--threads", "2", "--extra-test",
                   SHAPE_MOTIF_REAL_FIXTURE, "--unknown", work + "/unknown", "--incremental-curve", "1,3,10",
                   "--report", work + "/report.json"},
                  work + "/eval.log"),
             0);
  std::ifstream in (work + "/report.json");
  const auto report = nlohmann::json::parse (in);
  const auto& counts = report.at ("methods").at ("shape_motif").at ("confusion_counts");
  double total = 0.0, right = 0.0;
  for (std::size_t i = 0; i < counts.size (); ++i)
    for (std::size_t j = 0; j < counts[i].size (); ++j)
    {
      total += counts[i][j].get<double> ();
      right += i == j ? counts[i][j].get<double> () : 0.0;
    }
  ASSERT_GT (total, 0.0);
  const double ensemble = 1.0 - right / total; // pooled over all repetitions, like hierarchy_error
  const auto& levels = report.at ("levels").at ("shape_motif");
  const auto singles = levels.at ("hierarchy_error").get<std::vector<double>> ();
  const auto description_levels = levels.at ("description_levels").get<std::vector<int>> ();
  ASSERT_EQ (singles.size (), 3u);
  ASSERT_EQ (description_levels, (std::vector<int>{1, 2, 3}));
  for (std::size_t h = 0; h < singles.size (); ++h)
    EXPECT_LT (ensemble, singles[h]) << "H" << description_levels[h] << " alone: " << singles[h]
                                     << ", ensemble: " << ensemble;
  // Measured 2.1 % (README, "Evaluation on the default dataset"); esf_nn 5.5 %.
  EXPECT_LT (ensemble, 0.03);
  EXPECT_LT (report.at ("methods").at ("shape_motif").at ("error_mean").get<double> (),
             report.at ("methods").at ("esf_nn").at ("error_mean").get<double> ());

  // Real objects, trained on synthetic scans only: thresholds just under the
  // measured rates, 100 % and 96.8 % (README, "The real fixture in the main
  // job").
  const auto categories = report.at ("categories").get<std::vector<std::string>> ();
  const auto& extra = report.at ("extra_test").at ("methods").at ("shape_motif").at ("confusion_counts");
  auto rate = [&] (const std::string& name) {
    const auto it = std::find (categories.begin (), categories.end (), name);
    EXPECT_NE (it, categories.end ()) << name;
    const auto c = static_cast<std::size_t> (it - categories.begin ());
    double n = 0.0;
    for (const auto& v : extra[c])
      n += v.get<double> ();
    EXPECT_GT (n, 0.0) << name;
    return n > 0.0 ? extra[c][c].get<double> () / n : 0.0;
  };
  EXPECT_GE (rate ("box"), 0.99);
  EXPECT_GE (rate ("can"), 0.95);

  // Rejection and calibration (README, "Knowing when it does not know"):
  // thresholds just under the measured figures. Candidates of no category
  // rejected: 95.7 % measured (92.9 % without the shape distribution bound of
  // format-14 models); the 350 are 5 repetitions of the same 70, so one
  // candidate is 1.4 points. The target is 95 %.
  const auto& sm = report.at ("methods").at ("shape_motif");
  const auto& rejection = sm.at ("rejection");
  EXPECT_GE (rejection.at ("accepted_correct_test").get<double> (), 0.95);
  EXPECT_GE (rejection.at ("accepted_correct_extra").get<double> (), 0.95);
  EXPECT_GE (rejection.at ("rejected_unknown").get<double> (), 0.95);
  EXPECT_GE (rejection.at ("auc").get<double> (), 0.97);
  EXPECT_LE (sm.at ("calibration").at ("ece").get<double> (), 0.05);

  // The incremental-learning curve on the fixture (README, "Real objects
  // added to training"): the synthetic models on held-out halves, and real
  // objects learned never cost more than 2 points.
  const auto& curve = report.at ("incremental");
  ASSERT_EQ (curve.at ("objects_per_category"), nlohmann::json ({0, 1, 3, 10}));
  EXPECT_EQ (curve.at ("runs"), 5);
  EXPECT_EQ (curve.at ("categories"), nlohmann::json ({"box", "can"}));
  EXPECT_GE (curve.at ("accuracy").at ("box").at ("mean")[0].get<double> (), 0.99); // measured 100 %
  EXPECT_GE (curve.at ("accuracy").at ("can").at ("mean")[0].get<double> (), 0.97); // measured 98.0 %
  const auto& overall = curve.at ("overall").at ("mean");
  for (std::size_t p = 1; p < overall.size (); ++p)
    EXPECT_GE (overall[p].get<double> (), overall[0].get<double> () - 0.02)
        << "after learning " << curve["objects_per_category"][p];
  // The objects of no training category: the printed line of shape_motif says
  // how many were rejected before it says what the others were called.
  std::ifstream log (work + "/eval.log");
  std::string line;
  bool section = false, printed = false;
  while (std::getline (log, line))
  {
    section = section || line.rfind ("extra-test objects of no training category", 0) == 0;
    if (section && line.rfind ("  shape_motif ", 0) == 0)
    {
      printed = true;
      EXPECT_NE (line.find ("unknown:wall:rejected "), std::string::npos) << line;
    }
  }
  EXPECT_TRUE (printed) << "no line for shape_motif under the objects of no training category";
  pcl::shape_motif::test::removeTree (work);
}
