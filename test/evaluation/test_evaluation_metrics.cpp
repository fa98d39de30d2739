// Protocol, metrics, JSON schema, t-SNE.

#include <gtest/gtest.h>

#include <pcl_shape_motif/evaluation/method.h>
#include <pcl_shape_motif/evaluation/metrics.h>
#include <pcl_shape_motif/evaluation/report.h>
#include <pcl_shape_motif/evaluation/tsne.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <random>
#include <set>

using namespace pcl::shape_motif::evaluation;

namespace
{
std::vector<std::size_t>
makeLabels (const std::vector<std::size_t>& counts)
{
  std::vector<std::size_t> labels;
  for (std::size_t c = 0; c < counts.size (); ++c)
    labels.insert (labels.end (), counts[c], c);
  return labels;
}
} // namespace

TEST (StratifiedSplit, StratifiedDisjointAndComplete)
{
  const auto labels = makeLabels ({20, 8, 13, 2});
  std::vector<Split> splits;
  std::string error;
  ASSERT_TRUE (makeStratifiedSplits (labels, 4, 0.25, 5, 7, splits, &error)) << error;
  ASSERT_EQ (splits.size (), 5u);
  const std::size_t expected_test[] = {5, 2, 3, 1}; // round(0.25 n), at least 1, at most n-1
  for (const auto& s : splits)
  {
    std::vector<std::size_t> per (4, 0);
    std::set<std::size_t> all (s.train.begin (), s.train.end ());
    for (std::size_t i : s.test)
    {
      EXPECT_EQ (all.count (i), 0u) << "object in train and test";
      all.insert (i);
      ++per[labels[i]];
    }
    EXPECT_EQ (all.size (), labels.size ());
    for (std::size_t c = 0; c < 4; ++c)
      EXPECT_EQ (per[c], expected_test[c]) << "category " << c;
    EXPECT_TRUE (std::is_sorted (s.test.begin (), s.test.end ()));
  }
  EXPECT_NE (splits[0].test, splits[1].test) << "repetitions should differ";
}

TEST (StratifiedSplit, DeterministicPerSeed)
{
  const auto labels = makeLabels ({30, 30, 30});
  std::vector<Split> a, b, c;
  ASSERT_TRUE (makeStratifiedSplits (labels, 3, 0.25, 5, 42, a));
  ASSERT_TRUE (makeStratifiedSplits (labels, 3, 0.25, 5, 42, b));
  ASSERT_TRUE (makeStratifiedSplits (labels, 3, 0.25, 5, 43, c));
  for (std::size_t r = 0; r < 5; ++r)
  {
    EXPECT_EQ (a[r].test, b[r].test);
    EXPECT_EQ (a[r].train, b[r].train);
  }
  EXPECT_NE (a[0].test, c[0].test);
}

TEST (StratifiedSplit, BadInput)
{
  std::vector<Split> s;
  std::string error;
  std::vector<std::string> warnings;
  EXPECT_FALSE (makeStratifiedSplits (makeLabels ({10}), 1, 0.25, 5, 1, s, &error));
  EXPECT_NE (error.find ("at least 2 categories"), std::string::npos) << error;
  EXPECT_TRUE (s.empty ());
  EXPECT_FALSE (makeStratifiedSplits (makeLabels ({10, 10}), 2, 0.0, 5, 1, s, &error));
  EXPECT_FALSE (makeStratifiedSplits (makeLabels ({10, 10}), 2, 1.0, 5, 1, s, &error));
  EXPECT_FALSE (makeStratifiedSplits (makeLabels ({10, 10}), 2, 0.25, 0, 1, s, &error));
  EXPECT_FALSE (makeStratifiedSplits ({0, 5}, 2, 0.25, 1, 1, s, &error));
  // A category with one object: training only, with a warning.
  ASSERT_TRUE (makeStratifiedSplits (makeLabels ({10, 1}), 2, 0.25, 2, 1, s, &error, &warnings));
  ASSERT_EQ (warnings.size (), 1u);
  for (const auto& sp : s)
  {
    EXPECT_EQ (std::count (sp.train.begin (), sp.train.end (), 10u), 1);
    EXPECT_EQ (sp.test.size (), 3u);
  }
}

TEST (StratifiedSplit, GroupsStayTogether)
{
  // Category 0: groups 0..5 with 3 objects each; category 1: groups 10..13 with 2.
  std::vector<std::size_t> labels, groups;
  for (std::size_t g = 0; g < 6; ++g)
    for (int i = 0; i < 3; ++i)
    {
      labels.push_back (0);
      groups.push_back (g);
    }
  for (std::size_t g = 10; g < 14; ++g)
    for (int i = 0; i < 2; ++i)
    {
      labels.push_back (1);
      groups.push_back (g);
    }
  std::vector<Split> a, b;
  std::string error;
  ASSERT_TRUE (makeGroupedStratifiedSplits (labels, groups, 2, 0.25, 4, 3, a, &error)) << error;
  ASSERT_TRUE (makeGroupedStratifiedSplits (labels, groups, 2, 0.25, 4, 3, b, &error));
  for (std::size_t r = 0; r < a.size (); ++r)
  {
    EXPECT_EQ (a[r].test, b[r].test);
    std::set<std::size_t> test_groups, train_groups;
    std::size_t test_per[2] = {0, 0};
    for (std::size_t i : a[r].test)
    {
      test_groups.insert (groups[i]);
      ++test_per[labels[i]];
    }
    for (std::size_t i : a[r].train)
      train_groups.insert (groups[i]);
    for (std::size_t g : test_groups)
      EXPECT_EQ (train_groups.count (g), 0u) << "group " << g << " on both sides";
    EXPECT_EQ (a[r].test.size () + a[r].train.size (), labels.size ());
    EXPECT_EQ (test_per[0], 6u); // round(0.25 * 18) = 5 -> two groups of 3
    EXPECT_EQ (test_per[1], 2u); // round(0.25 * 8) = 2 -> one group of 2
  }
  // One group per category: nothing to test on.
  EXPECT_FALSE (makeGroupedStratifiedSplits ({0, 0, 1}, {1, 1, 2}, 2, 0.25, 1, 1, a, &error));
  EXPECT_FALSE (makeGroupedStratifiedSplits ({0, 1}, {1}, 2, 0.25, 1, 1, a, &error));
}

TEST (Metrics, ConfusionOnHandMadeData)
{
  ConfusionMatrix cm (3);
  // truth 0: 3 right, 1 -> 1; truth 1: 2 right, 1 rejected; truth 2: none.
  cm.add (0, 0);
  cm.add (0, 0);
  cm.add (0, 0);
  cm.add (0, 1);
  cm.add (1, 1);
  cm.add (1, 1);
  cm.add (1, -1);
  EXPECT_EQ (cm.getTotal (), 7u);
  EXPECT_NEAR (cm.getError (), 2.0 / 7.0, 1e-12);
  const auto rates = cm.getPerCategoryRates ();
  EXPECT_NEAR (rates[0], 0.75, 1e-12);
  EXPECT_NEAR (rates[1], 2.0 / 3.0, 1e-12);
  EXPECT_TRUE (std::isnan (rates[2]));
  const Eigen::MatrixXd r = cm.getRates ();
  EXPECT_NEAR (r (0, 1), 0.25, 1e-12);
  EXPECT_NEAR (r (1, 1), 2.0 / 3.0, 1e-12);
  EXPECT_TRUE (std::isnan (r (2, 2)));
  EXPECT_TRUE (std::isnan (ConfusionMatrix (2).getError ()));

  double mean, sd;
  meanStd ({0.1, 0.2, 0.3}, mean, sd);
  EXPECT_NEAR (mean, 0.2, 1e-12);
  EXPECT_NEAR (sd, 0.1, 1e-12);
  meanStd ({0.4}, mean, sd);
  EXPECT_EQ (sd, 0.0);
}

TEST (Metrics, RanksAndArgmax)
{
  Eigen::VectorXd s (4);
  s << 0.1, 0.7, 0.7, -std::numeric_limits<double>::infinity ();
  EXPECT_EQ (argmaxScore (s), 1); // tie -> lower index
  EXPECT_EQ (rankOf (s, 1), 1u);
  EXPECT_EQ (rankOf (s, 2), 2u);
  EXPECT_EQ (rankOf (s, 0), 3u);
  EXPECT_EQ (rankOf (s, 3), 4u);
  Eigen::VectorXd nan = Eigen::VectorXd::Constant (2, std::nan (""));
  EXPECT_EQ (argmaxScore (nan), -1);
}

namespace
{
/// A method that knows the truth for some objects: predicts the true
/// category of even object ids and category 0 for odd ones; rejects id 3.
class OracleMethod : public Method
{
public:
  explicit OracleMethod (std::vector<std::size_t> truth) : truth_ (std::move (truth)) {}
  std::string
  getName () const override
  {
    return "oracle";
  }
  bool
  train (const std::vector<std::size_t>& objects, const std::vector<std::size_t>&, std::size_t nc,
         std::string*) override
  {
    nc_ = nc;
    ++trained_;
    return !objects.empty ();
  }
  bool
  score (std::size_t object, Eigen::VectorXd& scores) override
  {
    if (object == 3)
      return false;
    scores = Eigen::VectorXd::Zero (static_cast<Eigen::Index> (nc_));
    scores[object % 2 == 0 ? truth_[object] : 0] = 1.0;
    return true;
  }
  int trained_ = 0;

private:
  std::vector<std::size_t> truth_;
  std::size_t nc_ = 0;
};
} // namespace

TEST (Runner, CountsAgreeWithRecords)
{
  EvaluationSetup setup;
  setup.labels = makeLabels ({12, 12});
  setup.num_categories = 2;
  ASSERT_TRUE (makeStratifiedSplits (setup.labels, 2, 0.25, 3, 5, setup.splits));
  OracleMethod m (setup.labels);
  MethodResult res;
  std::string error;
  ASSERT_TRUE (runEvaluation (m, setup, res, &error)) << error;
  EXPECT_EQ (m.trained_, 3);
  EXPECT_EQ (res.errors.size (), 3u);
  EXPECT_EQ (res.records.size (), 3u * 6u);
  std::size_t wrong = 0;
  for (const auto& r : res.records)
  {
    const bool expect_right = r.object != 3 && (r.object % 2 == 0 || setup.labels[r.object] == 0);
    EXPECT_EQ (r.predicted == static_cast<int> (r.truth), expect_right) << "object " << r.object;
    wrong += expect_right ? 0 : 1;
  }
  EXPECT_NEAR (res.confusion.getError (), static_cast<double> (wrong) / res.records.size (), 1e-12);
  EXPECT_NEAR (res.error_mean, (res.errors[0] + res.errors[1] + res.errors[2]) / 3.0, 1e-12);
  EXPECT_GE (res.rank2_rate, res.rank1_rate);
}

TEST (Report, JsonSchema)
{
  EvaluationReport rep;
  rep.categories = {"box", "can"};
  rep.dataset = "data";
  rep.repetitions = 2;
  rep.test_fraction = 0.25;
  rep.seed = 9;
  MethodResult m;
  m.name = "esf_nn";
  m.errors = {0.1, 0.3};
  m.error_mean = 0.2;
  m.error_std = std::sqrt (0.02);
  m.confusion = ConfusionMatrix (2);
  m.confusion.add (0, 0);
  m.confusion.add (1, 0);
  m.seconds_per_object = 0.01;
  // Records: object 0 right, object 1 wrong, object 2 without a result; an
  // extra-test object of no training category (truth 2) is never a mistake.
  auto record = [] (std::size_t rep_index, std::size_t object, std::size_t truth, int predicted) {
    TestRecord t;
    t.repetition = rep_index;
    t.object = object;
    t.truth = truth;
    t.predicted = predicted;
    t.confidence = 0.75;
    return t;
  };
  m.records = {record (0, 0, 0, 0), record (1, 1, 1, 0), record (1, 2, 0, -1)};
  m.extra_records = {record (0, 3, 2, 0), record (0, 4, 1, 0)};
  rep.methods.push_back (m);
  rep.object_names = {"box/a.pcd", "can/b.pcd", "box/c.pcd"};
  LevelTable lt;
  lt.description_levels = {1, 2};
  lt.motif_levels = {1};
  lt.error = Eigen::MatrixXd::Constant (2, 1, 0.5);
  lt.error (1, 0) = std::nan ("");
  lt.confidence = lt.error;
  rep.levels["shape_motif"] = lt;

  const auto j = nlohmann::json::parse (toJson (rep));
  ASSERT_TRUE (j.contains ("categories"));
  EXPECT_EQ (j["categories"], nlohmann::json ({"box", "can"}));
  const auto& e = j["methods"]["esf_nn"];
  for (const char* key : {"error_mean", "error_std", "per_category", "confusion", "seconds_per_object"})
    EXPECT_TRUE (e.contains (key)) << key;
  EXPECT_DOUBLE_EQ (e["error_mean"].get<double> (), 0.2);
  EXPECT_DOUBLE_EQ (e["per_category"]["box"].get<double> (), 1.0);
  EXPECT_DOUBLE_EQ (e["per_category"]["can"].get<double> (), 0.0);
  EXPECT_DOUBLE_EQ (e["confusion"][1][0].get<double> (), 1.0);
  EXPECT_TRUE (j["levels"]["shape_motif"]["error"][1][0].is_null ()) << "NaN must be null";
  EXPECT_TRUE (j.contains ("extra_test"));
  EXPECT_TRUE (j["extra_test"].empty ());
  // Mistakes: the wrong answer and the missing one, named by file; an
  // object beyond object_names by its id.
  const auto& mis = e["mistakes"];
  ASSERT_EQ (mis.size (), 2u);
  EXPECT_EQ (mis[0]["object"], "can/b.pcd");
  EXPECT_EQ (mis[0]["truth"], "can");
  EXPECT_EQ (mis[0]["predicted"], "box");
  EXPECT_EQ (mis[0]["repetition"], 1);
  EXPECT_DOUBLE_EQ (mis[0]["confidence"].get<double> (), 0.75);
  EXPECT_EQ (mis[1]["object"], "box/c.pcd");
  EXPECT_TRUE (mis[1]["predicted"].is_null ());
  rep.extra_dataset = "real";
  rep.extra_categories = {"can", "mug"};
  const auto k = nlohmann::json::parse (toJson (rep));
  const auto& extra = k["extra_test"]["methods"]["esf_nn"]["mistakes"];
  ASSERT_EQ (extra.size (), 1u) << "an object of no training category is not a mistake";
  EXPECT_EQ (extra[0]["object"], 4);
  EXPECT_EQ (extra[0]["truth"], "can");
  // The HTML lists the same objects, escaped, with how often each was wrong.
  rep.object_names[1] = "can/<b>.pcd";
  const std::string html = toHtml (rep);
  EXPECT_NE (html.find ("<td>can/&lt;b&gt;.pcd</td><td>can</td><td>1 of 1</td><td>box 1</td>"), std::string::npos);
  EXPECT_NE (html.find ("<td>box/c.pcd</td><td>box</td><td>1 of 1</td><td>no result 1</td>"), std::string::npos);
  EXPECT_EQ (html.find ("box/a.pcd"), std::string::npos) << "an object labelled right is not listed";
}

TEST (Tsne, SeparatesThreeGaussianClustersDeterministically)
{
  std::mt19937 rng (3);
  std::normal_distribution<double> noise (0.0, 0.3);
  const int per = 40;
  Eigen::MatrixXd x (3 * per, 5);
  std::vector<std::size_t> labels;
  for (int c = 0; c < 3; ++c)
    for (int i = 0; i < per; ++i)
    {
      for (int d = 0; d < 5; ++d)
        x (c * per + i, d) = (d == c ? 5.0 : 0.0) + noise (rng);
      labels.push_back (c);
    }
  Eigen::MatrixXd y1, y2;
  TsneParameters p;
  p.iterations = 500;
  std::string error;
  ASSERT_TRUE (computeTsne (x, y1, p, &error)) << error;
  ASSERT_TRUE (computeTsne (x, y2, p, &error));
  ASSERT_EQ (y1.rows (), 3 * per);
  ASSERT_EQ (y1.cols (), 2);
  EXPECT_TRUE (y1.allFinite ());
  EXPECT_EQ ((y1 - y2).cwiseAbs ().maxCoeff (), 0.0) << "not deterministic";
  EXPECT_GE (knnPurity (y1, labels, 5), 0.95);

  const RegionGrid g = computeRegionGrid (y1, labels, 3, 6, 20, 20);
  ASSERT_EQ (g.majority.size (), 400u);
  std::set<std::size_t> seen (g.majority.begin (), g.majority.end ());
  EXPECT_EQ (seen.size (), 3u);
}

TEST (Tsne, EdgeCases)
{
  Eigen::MatrixXd y;
  EXPECT_TRUE (computeTsne (Eigen::MatrixXd (0, 3), y));
  EXPECT_EQ (y.rows (), 0);
  EXPECT_TRUE (computeTsne (Eigen::MatrixXd::Ones (1, 3), y));
  EXPECT_EQ (y.rows (), 1);
  Eigen::MatrixXd bad = Eigen::MatrixXd::Zero (4, 2);
  bad (2, 1) = std::nan ("");
  std::string error;
  EXPECT_FALSE (computeTsne (bad, y, TsneParameters (), &error));
  EXPECT_FALSE (error.empty ());
  // Identical points and tiny n must not produce NaN.
  TsneParameters p;
  p.iterations = 100;
  ASSERT_TRUE (computeTsne (Eigen::MatrixXd::Ones (5, 3), y, p));
  EXPECT_TRUE (y.allFinite ());
}

TEST (Report, HtmlIsSelfContained)
{
  EvaluationReport rep;
  rep.categories = {"box", "can"};
  MethodResult m;
  m.name = "vfh_nn";
  m.confusion = ConfusionMatrix (2);
  m.confusion.add (0, 0);
  m.confusion.add (1, 1);
  rep.methods.push_back (m);
  WordDistribution wd;
  wd.level = 1;
  wd.counts = {{3, 1}, {0, 5}};
  rep.word_distributions.push_back (wd);
  ResponseSpace rs;
  rs.title = "vfh_nn";
  rs.responses = Eigen::MatrixXd::Random (12, 2);
  for (int i = 0; i < 12; ++i)
  {
    rs.truth.push_back (i % 2);
    rs.extra.push_back (i >= 10);
  }
  rep.response_spaces.push_back (rs);
  const std::string html = toHtml (rep);
  EXPECT_EQ (html.find ("<script"), std::string::npos);
  // No network: the only URLs are the SVG namespace.
  auto count = [&html] (const std::string& what) {
    std::size_t n = 0;
    for (std::size_t pos = html.find (what); pos != std::string::npos; pos = html.find (what, pos + 1))
      ++n;
    return n;
  };
  EXPECT_EQ (count ("http"), count ("http://www.w3.org/2000/svg"));
  EXPECT_NE (html.find ("<svg"), std::string::npos);
  EXPECT_NE (html.find ("<circle"), std::string::npos);
  EXPECT_NE (html.find ("</html>"), std::string::npos);
}

// Renders every section of the HTML report from synthetic inputs and writes
// it to the build folder, for looking at it in a browser
// (build/test_report_demo.html). Checks the structure only.
TEST (Report, HtmlDemoWithAllSections)
{
  EvaluationReport rep;
  rep.categories = {"amphora", "ball", "box", "can", "plate", "sack", "teddy"};
  rep.dataset = "synthetic test input";
  rep.repetitions = 5;
  rep.test_fraction = 0.25;
  rep.notes.push_back ("SYNTHETIC TEST INPUT (test_evaluation Report.HtmlDemoWithAllSections), not a measurement");
  std::mt19937 rng (5);
  std::uniform_real_distribution<double> u (0.0, 1.0);
  const int nc = 7;
  for (const char* name : {"method_a", "method_b"})
  {
    MethodResult m;
    m.name = name;
    m.confusion = ConfusionMatrix (nc);
    for (int rep_i = 0; rep_i < 5; ++rep_i)
      for (int c = 0; c < nc; ++c)
        for (int i = 0; i < 6; ++i)
          m.confusion.add (c, u (rng) < 0.8 ? c : static_cast<int> (u (rng) * nc));
    m.errors = {0.1, 0.2, 0.15, 0.12, 0.18};
    meanStd (m.errors, m.error_mean, m.error_std);
    rep.methods.push_back (m);
  }
  LevelTable lt;
  lt.description_levels = {1, 2, 3, 4};
  lt.motif_levels = {1, 2, 3, 4, 5};
  lt.error = Eigen::MatrixXd::Constant (4, 5, std::nan (""));
  lt.confidence = lt.error;
  for (int d = 0; d < 4; ++d)
    for (int l = 0; l < 5 - (d == 3 ? 2 : 0); ++l)
    {
      lt.error (d, l) = 0.5 - 0.08 * d - 0.03 * l;
      lt.confidence (d, l) = 0.3 + 0.1 * d;
    }
  rep.levels["method_a"] = lt;
  for (int level = 1; level <= 3; ++level)
  {
    WordDistribution wd;
    wd.level = level;
    wd.counts.resize (static_cast<std::size_t> (1) << level);
    for (auto& w : wd.counts)
      for (int c = 0; c < nc; ++c)
        w.push_back (static_cast<std::size_t> (u (rng) * u (rng) * 100));
    rep.word_distributions.push_back (wd);
  }
  ResponseSpace rs;
  rs.title = "method_a (synthetic responses)";
  const int n = 160;
  rs.responses.resize (n, nc);
  for (int i = 0; i < n; ++i)
  {
    const int c = i % nc;
    const bool extra = i >= 120;
    for (int k = 0; k < nc; ++k)
      rs.responses (i, k) = (k == c ? 0.7 : 0.05) + (extra ? 0.25 : 0.1) * u (rng);
    rs.truth.push_back (c);
    rs.extra.push_back (extra);
  }
  rep.response_spaces.push_back (rs);
  const std::string html = toHtml (rep);
  EXPECT_NE (html.find ("description level 3"), std::string::npos);
  EXPECT_NE (html.find ("#c8c8c8"), std::string::npos) << "NaN cells are drawn grey";
  EXPECT_EQ (html.find ("<script"), std::string::npos);
  std::ofstream (std::string (PCL_SHAPE_MOTIF_BINARY_DIR) + "/test_report_demo.html") << html;
}
