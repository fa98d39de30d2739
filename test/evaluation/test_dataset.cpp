// Dataset loader (good and bad input) and the shape_motif_extract app.

#include <gtest/gtest.h>

#include "common/run_app.h"
#include "common/temp_dir.h"

#include <pcl_shape_motif/dataset.h>
#include <pcl_shape_motif/voxel_grid.h>

#include "common/test_shapes.h"
#include "test_utils.h"

#include <nlohmann/json.hpp>

#include <pcl/io/pcd_io.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sys/stat.h>

using namespace pcl::shape_motif;

namespace
{
using test::runForExitCode;

std::string
makeTempDir ()
{
  return pcl::shape_motif::test::makeTempDir ("shape_motif_dataset_");
}

void
mkdirs (const std::string& p)
{
  ::mkdir (p.c_str (), 0777);
}

void
writeText (const std::string& path, const std::string& text)
{
  std::ofstream f (path, std::ios::binary);
  f << text;
}

std::string
asciiPcd (const std::string& fields, const std::string& types, const std::string& sizes,
          const std::vector<std::string>& rows)
{
  std::size_t nf = 1;
  for (char c : fields)
    nf += c == ' ' ? 1 : 0;
  std::string counts;
  for (std::size_t i = 0; i < nf; ++i)
    counts += i ? " 1" : "1";
  std::string s = "# .PCD v0.7\nVERSION 0.7\nFIELDS " + fields + "\nSIZE " + sizes + "\nTYPE " + types + "\nCOUNT " +
                  counts + "\nWIDTH " + std::to_string (rows.size ()) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
                  std::to_string (rows.size ()) + "\nDATA ascii\n";
  for (const auto& r : rows)
    s += r + "\n";
  return s;
}

void
writeXyzBinary (const std::string& path, int n)
{
  pcl::PointCloud<pcl::PointXYZRGB> c;
  for (int i = 0; i < n; ++i)
  {
    pcl::PointXYZRGB p;
    p.x = 0.01f * i;
    p.y = 0.02f * i;
    p.z = 1.0f;
    c.push_back (p);
  }
  pcl::io::savePCDFileBinary (path, c);
}
} // namespace

TEST (Dataset, LoadsSortedWithLabelsAndAnyPointType)
{
  const std::string d = makeTempDir ();
  mkdirs (d + "/can");
  mkdirs (d + "/box");
  mkdirs (d + "/empty");
  writeXyzBinary (d + "/box/b.pcd", 10);
  writeText (d + "/box/a.pcd", asciiPcd ("x y z label", "F F F U", "4 4 4 4", {"0 0 1 20", "nan 0 1 21", "1 0 1 30"}));
  writeText (d + "/box/README.txt", "not a cloud");
  writeText (d + "/box/.hidden.pcd", "garbage");
  writeText (d + "/can/only.pcd", asciiPcd ("z y x", "F F F", "8 8 8", {"1.5 2 3"}));
  Dataset ds;
  std::string error;
  // By default a label field is not read as segments.
  ASSERT_TRUE (loadDataset (d, ds, DatasetLoadOptions (), &error)) << error;
  ASSERT_EQ (ds.objects.size (), 3u);
  for (const auto& o : ds.objects)
    EXPECT_TRUE (o.labels.empty ()) << o.path;
  DatasetLoadOptions with_labels;
  with_labels.segments_from_label = true;
  ASSERT_TRUE (loadDataset (d, ds, with_labels, &error)) << error;
  ASSERT_EQ (ds.categories, (std::vector<std::string>{"box", "can"}));
  ASSERT_EQ (ds.objects.size (), 3u);
  EXPECT_EQ (ds.objects[0].path, d + "/box/a.pcd");
  EXPECT_EQ (ds.objects[1].path, d + "/box/b.pcd");
  EXPECT_EQ (ds.objects[2].category, 1u);
  // NaN point dropped, labels kept aligned.
  ASSERT_EQ (ds.objects[0].cloud->size (), 2u);
  EXPECT_EQ (ds.objects[0].labels, (std::vector<std::uint32_t>{20, 30}));
  EXPECT_FLOAT_EQ ((*ds.objects[0].cloud)[1].x, 1.0f);
  EXPECT_TRUE (ds.objects[1].labels.empty ());
  EXPECT_EQ (ds.objects[1].cloud->size (), 10u);
  // Double-precision fields in any order.
  EXPECT_FLOAT_EQ ((*ds.objects[2].cloud)[0].x, 3.0f);
  EXPECT_FLOAT_EQ ((*ds.objects[2].cloud)[0].z, 1.5f);
  ASSERT_EQ (ds.warnings.size (), 1u);
  EXPECT_NE (ds.warnings[0].find ("empty"), std::string::npos);
  EXPECT_EQ (ds.getCategoryCounts (), (std::vector<std::size_t>{2, 1}));

  DatasetLoadOptions two;
  two.min_categories = 3;
  EXPECT_FALSE (loadDataset (d, ds, two, &error));
  EXPECT_TRUE (ds.objects.empty ());
}

TEST (Dataset, BadFilesNameTheFileAndTheProblem)
{
  struct Case
  {
    const char* name;
    std::string content;
    const char* problem;
  };
  std::string truncated;
  {
    const std::string d = makeTempDir ();
    writeXyzBinary (d + "/full.pcd", 200);
    std::ifstream f (d + "/full.pcd", std::ios::binary);
    truncated.assign (std::istreambuf_iterator<char> (f), std::istreambuf_iterator<char> ());
    truncated.resize (truncated.size () - 1000);
  }
  const std::vector<Case> cases = {
      {"text.pcd", "root:x:0:0:root:/root:/bin/bash\nhello\n", "not a PCD file"},
      {"empty.pcd", "", "not a PCD file"},
      {"truncated.pcd", truncated, "truncated"},
      {"noxyz.pcd", asciiPcd ("intensity", "F", "4", {"1", "2"}), "no x/y/z"},
      {"nopoints.pcd", asciiPcd ("x y z", "F F F", "4 4 4", {"nan nan nan"}), "finite points"},
  };
  for (const auto& c : cases)
  {
    const std::string d = makeTempDir ();
    mkdirs (d + "/box");
    mkdirs (d + "/can");
    writeXyzBinary (d + "/box/good.pcd", 20);
    writeXyzBinary (d + "/can/good.pcd", 20);
    writeText (d + "/can/" + c.name, c.content);
    Dataset ds;
    std::string error;
    EXPECT_FALSE (loadDataset (d, ds, DatasetLoadOptions (), &error)) << c.name;
    EXPECT_NE (error.find (d + "/can/" + c.name), std::string::npos) << error;
    EXPECT_NE (error.find (c.problem), std::string::npos) << c.name << ": " << error;
    EXPECT_TRUE (ds.objects.empty ());
    DatasetLoadOptions skip;
    skip.skip_bad_files = true;
    ASSERT_TRUE (loadDataset (d, ds, skip, &error)) << error;
    EXPECT_EQ (ds.objects.size (), 2u);
    ASSERT_EQ (ds.warnings.size (), 1u) << c.name;
    EXPECT_NE (ds.warnings[0].find (c.name), std::string::npos);
  }
}

TEST (Dataset, BadFolders)
{
  Dataset ds;
  std::string error;
  EXPECT_FALSE (loadDataset ("/nonexistent/shape_motif", ds, DatasetLoadOptions (), &error));
  EXPECT_NE (error.find ("not a folder"), std::string::npos);
  const std::string d = makeTempDir ();
  EXPECT_FALSE (loadDataset (d, ds, DatasetLoadOptions (), &error));
  EXPECT_NE (error.find ("no category folder"), std::string::npos) << error;
  mkdirs (d + "/box");
  writeXyzBinary (d + "/box/one.pcd", 5);
  ASSERT_TRUE (loadDataset (d, ds, DatasetLoadOptions (), &error)) << error; // single category: loads
  EXPECT_EQ (ds.categories.size (), 1u);
  DatasetLoadOptions opt;
  opt.min_categories = 2;
  EXPECT_FALSE (loadDataset (d, ds, opt, &error));
  EXPECT_NE (error.find ("at least 2"), std::string::npos) << error;
  opt.min_categories = 1;
  opt.min_points = 6;
  EXPECT_FALSE (loadDataset (d, ds, opt, &error));
  EXPECT_NE (error.find ("one.pcd"), std::string::npos) << error;
}

// ------------------------------------------------------------ extract app

namespace
{
std::string
extractApp ()
{
  return PCL_SHAPE_MOTIF_APP_EXTRACT;
}
} // namespace

TEST (ExtractApp, BadUsageExitsTwo)
{
  if (!test::fileExists (extractApp ()))
    GTEST_SKIP () << "shape_motif_extract not built";
  const std::string app = extractApp ();
  const std::string d = makeTempDir ();
  writeText (d + "/garbage.pcd", "hello\nworld\n");
  EXPECT_EQ (runForExitCode (app, {"--help"}), 0);
  EXPECT_EQ (runForExitCode (app), 2);
  EXPECT_EQ (runForExitCode (app, {"--out", d + "/o"}), 2);
  EXPECT_EQ (runForExitCode (app, {"--scene", d + "/missing.pcd", "--out", d + "/o"}), 2);
  EXPECT_EQ (runForExitCode (app, {"--scene", d + "/garbage.pcd", "--out", d + "/o"}), 2);
  EXPECT_EQ (runForExitCode (app, {"--scene", d + "/garbage.pcd", "--out", d + "/o", "--category", "../up"}), 2);
  EXPECT_EQ (runForExitCode (app, {"--scene", "a.pcd", "--scenes", d, "--out", d + "/o"}), 2);
  EXPECT_EQ (runForExitCode (app, {"--bogus"}), 2);
  EXPECT_FALSE (test::fileExists (d + "/o"));
}

TEST (ExtractApp, XyzOnlyAndVoxelGrid)
{
  SHAPE_MOTIF_REQUIRE_MOSD ();
  if (!test::fileExists (extractApp ()))
    GTEST_SKIP () << "shape_motif_extract not built";
  const std::string d = makeTempDir ();
  const std::string scene = test::mosdDir () + "/learn0.pcd";
  EXPECT_EQ (runForExitCode (extractApp (), {"--scene", scene, "--out", d + "/bad", "--leaf", "0.005"}),
             2); // labels not averaged
  EXPECT_EQ (runForExitCode (extractApp (), {"--scene", scene, "--out", d + "/bad", "--xyz-only", "--leaf", "-1"}), 2);
  EXPECT_FALSE (test::fileExists (d + "/bad"));
  ASSERT_EQ (runForExitCode (extractApp (), {"--scene", scene, "--out", d + "/full", "--category", "box"}), 0);
  ASSERT_EQ (runForExitCode (extractApp (), {"--scene", scene, "--out", d + "/xyz", "--category", "box", "--xyz-only"}),
             0);
  ASSERT_EQ (runForExitCode (extractApp (), {"--scene", scene, "--out", d + "/vox", "--category", "box", "--xyz-only",
                                             "--leaf", "0.005"}),
             0);
  DatasetLoadOptions with_labels;
  with_labels.segments_from_label = true;
  Dataset full, xyz, vox;
  std::string error;
  ASSERT_TRUE (loadDataset (d + "/full", full, with_labels, &error)) << error;
  ASSERT_TRUE (loadDataset (d + "/xyz", xyz, with_labels, &error)) << error;
  ASSERT_TRUE (loadDataset (d + "/vox", vox, with_labels, &error)) << error;
  ASSERT_EQ (full.objects.size (), xyz.objects.size ());
  ASSERT_EQ (full.objects.size (), vox.objects.size ());
  for (std::size_t i = 0; i < full.objects.size (); ++i)
  {
    EXPECT_TRUE (xyz.objects[i].labels.empty ()) << "x y z only: no label field";
    ASSERT_EQ (xyz.objects[i].cloud->size (), full.objects[i].cloud->size ());
    EXPECT_EQ ((*xyz.objects[i].cloud)[0].getVector3fMap (), (*full.objects[i].cloud)[0].getVector3fMap ());
    // Exactly the classifier's own 5 mm voxel grid of the object's points.
    EXPECT_LT (vox.objects[i].cloud->size (), full.objects[i].cloud->size () / 2);
    pcl::PointCloud<pcl::PointXYZ> expected;
    voxelGrid (*full.objects[i].cloud, nullptr, nullptr, 0.005f, expected);
    ASSERT_EQ (vox.objects[i].cloud->size (), expected.size ());
    for (std::size_t k = 0; k < expected.size (); ++k)
      ASSERT_EQ ((*vox.objects[i].cloud)[k].getVector3fMap (), expected[k].getVector3fMap ()) << "point " << k;
  }
}

TEST (ExtractApp, SplitsAnMosdLearnScene)
{
  SHAPE_MOTIF_REQUIRE_MOSD ();
  if (!test::fileExists (extractApp ()))
    GTEST_SKIP () << "shape_motif_extract not built";
  const std::string d = makeTempDir ();
  const std::string scene = test::mosdDir () + "/learn0.pcd";
  ASSERT_EQ (runForExitCode (extractApp (), {"--scene", scene, "--out", d, "--category", "box"}), 0);
  Dataset ds;
  std::string error;
  DatasetLoadOptions with_labels;
  with_labels.segments_from_label = true;
  ASSERT_TRUE (loadDataset (d, ds, with_labels, &error)) << error;
  ASSERT_EQ (ds.categories, (std::vector<std::string>{"box"}));
  ASSERT_GE (ds.objects.size (), 1u);
  for (const auto& o : ds.objects)
  {
    EXPECT_NE (o.path.find ("/box/learn0_"), std::string::npos) << o.path;
    EXPECT_GE (o.cloud->size (), 500u);
    ASSERT_EQ (o.labels.size (), o.cloud->size ());
    const std::uint32_t id = o.labels[0] / 10;
    for (auto l : o.labels)
    {
      EXPECT_GE (l, 20u);
      EXPECT_EQ (l / 10, id) << "one object per file";
    }
  }
  // Never clobbers: a second run into the same folder fails and changes nothing.
  struct stat before;
  ASSERT_EQ (::stat (ds.objects[0].path.c_str (), &before), 0);
  EXPECT_EQ (runForExitCode (extractApp (), {"--scene", scene, "--out", d, "--category", "box"}), 2);
  // Default category.
  ASSERT_EQ (runForExitCode (extractApp (), {"--scene", scene, "--out", d + "/u"}), 0);
  EXPECT_TRUE (test::fileExists (d + "/u/unknown/learn0_" + std::to_string (ds.objects[0].labels[0] / 10) + ".pcd"));
}

// ------------------------------------------------------------ eval app

namespace
{
std::string
evalApp ()
{
  return PCL_SHAPE_MOTIF_APP_EVAL;
}

/// DIR/{ball,box}/<i>.pcd of generated spheres and boxes.
std::string
makeShapeDataset (int per_class, unsigned seed)
{
  const std::string d = makeTempDir ();
  std::mt19937 rng (seed);
  const char* names[] = {"ball", "box"};
  for (int shape = 0; shape < 2; ++shape)
  {
    mkdirs (d + "/" + names[shape]);
    for (int i = 0; i < per_class; ++i)
      pcl::io::savePCDFileBinary (d + "/" + names[shape] + "/obj" + std::to_string (i) + ".pcd",
                                  *test::makeSampledObject (shape, rng, 800));
  }
  return d;
}
} // namespace

TEST (EvalApp, BaselinesEndToEndWithJsonAndHtml)
{
  if (!test::fileExists (evalApp ()))
    GTEST_SKIP () << "shape_motif_eval not built";
  const std::string d = makeShapeDataset (8, 3);
  const std::string out = makeTempDir ();
  ASSERT_EQ (runForExitCode (evalApp (), {"--dataset", d, "--repetitions", "2", "--extra-test", d, "--report",
                                          out + "/r.json", "--html", out + "/r.html"}),
             0);
  std::ifstream f (out + "/r.json");
  const auto j = nlohmann::json::parse (f);
  EXPECT_EQ (j["categories"], nlohmann::json ({"ball", "box"}));
  for (const char* m : {"vfh_nn", "esf_nn"})
  {
    ASSERT_TRUE (j["methods"].contains (m)) << m;
    const auto& r = j["methods"][m];
    for (const char* key : {"error_mean", "error_std", "per_category", "confusion", "seconds_per_object"})
      EXPECT_TRUE (r.contains (key)) << m << " " << key;
    EXPECT_LT (r["error_mean"].get<double> (), 0.3) << m;
    EXPECT_TRUE (j["extra_test"]["methods"].contains (m));
  }
  // Every method of the registry ran on the same splits, shape_motif with its
  // description level x motif level table.
  for (const char* m : {"shape_motif", "fpfh_nn", "vocabulary_tree", "sac_primitives"})
    EXPECT_TRUE (j["methods"].contains (m)) << m;
  EXPECT_TRUE (j["levels"].contains ("shape_motif"));
  EXPECT_TRUE (test::fileExists (out + "/r.html"));
}

TEST (EvalApp, BadUsageExitsTwo)
{
  if (!test::fileExists (evalApp ()))
    GTEST_SKIP () << "shape_motif_eval not built";
  const std::string d = makeShapeDataset (3, 4);
  EXPECT_EQ (runForExitCode (evalApp (), {"--help"}), 0);
  EXPECT_EQ (runForExitCode (evalApp ()), 2);
  EXPECT_EQ (runForExitCode (evalApp (), {"--dataset", "/nonexistent"}), 2);
  EXPECT_EQ (runForExitCode (evalApp (), {"--dataset", d + "/ball"}), 2); // no category folders
  EXPECT_EQ (runForExitCode (evalApp (), {"--dataset", d, "--methods", "shape_motif", "--description-levels", "8"}), 2);
  EXPECT_EQ (runForExitCode (evalApp (), {"--dataset", d, "--methods", "nope"}), 2);
  EXPECT_EQ (runForExitCode (evalApp (), {"--dataset", d, "--test-fraction", "1.5"}), 2);
  EXPECT_EQ (runForExitCode (evalApp (), {"--dataset", d, "--repetitions", "0"}), 2);
  EXPECT_EQ (runForExitCode (evalApp (), {"--dataset", d, "--k", "0"}), 2);
  writeText (d + "/box/bad.pcd", "not a cloud\n");
  EXPECT_EQ (runForExitCode (evalApp (), {"--dataset", d, "--methods", "esf_nn"}), 2);
  EXPECT_EQ (
      runForExitCode (evalApp (), {"--dataset", d, "--methods", "esf_nn", "--repetitions", "1", "--skip-bad-files"}),
      0);
}
