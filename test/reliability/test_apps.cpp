// Reliability of the apps: bad input exits 2 with one stderr line naming the file
// and the problem, nothing is written besides the output path, a training run
// killed during its save keeps the previous model, and training and
// classification are byte-identical with 1 and 2 threads.
#include <gtest/gtest.h>

#include "common/run_app.h"
#include "common/temp_dir.h"

#include "common/atomic_file.h"

#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <dirent.h>
#include <fstream>
#include <random>
#include <set>
#include <sys/stat.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace
{
using pcl::shape_motif::test::AppRun;
using pcl::shape_motif::test::runApp;
using pcl::shape_motif::test::spawnApp;

std::string
slurp (const std::string& path)
{
  std::string b;
  pcl::shape_motif::readFile (path, b);
  return b;
}

std::size_t
lines (const std::string& s)
{
  return static_cast<std::size_t> (std::count (s.begin (), s.end (), '\n'));
}

/// Names in \a dir (not starting with '.').
std::set<std::string>
listDir (const std::string& dir)
{
  std::set<std::string> names;
  if (DIR* d = ::opendir (dir.c_str ()))
  {
    while (const dirent* e = ::readdir (d))
      if (e->d_name[0] != '.')
        names.insert (e->d_name);
    ::closedir (d);
  }
  return names;
}

void
writeText (const std::string& path, const std::string& text)
{
  std::ofstream f (path, std::ios::binary);
  f << text;
}

void
copyFile (const std::string& from, const std::string& to)
{
  writeText (to, slurp (from));
}

const std::string kSynth = PCL_SHAPE_MOTIF_APP_SYNTH;
const std::string kTrain = PCL_SHAPE_MOTIF_APP_TRAIN;
const std::string kClassify = PCL_SHAPE_MOTIF_APP_CLASSIFY;
const std::string kEval = PCL_SHAPE_MOTIF_APP_EVAL;
const std::string kDeep = PCL_SHAPE_MOTIF_APP_DEEP;

class Apps : public ::testing::Test
{
protected:
  static void
  SetUpTestSuite ()
  {
    root_ = pcl::shape_motif::test::makeTempDir ("shape_motif_apps_");
    dataset_ = root_ + "/dataset";
    // Tiny dataset: 2 categories x 3 scans.
    const AppRun s =
        runApp (kSynth, {"--out", dataset_, "--categories", "box,ball", "--scans-per-category", "3",
                         "--instances-per-category", "2", "--occlusion", "0", "--seed", "3", "--threads", "1"});
    ASSERT_EQ (s.code, 0) << s.err;
    for (const auto& c : listDir (dataset_))
      for (const auto& f : listDir (dataset_ + "/" + c))
        if (f.size () > 4 && f.substr (f.size () - 4) == ".pcd")
          files_.push_back (dataset_ + "/" + c + "/" + f);
    ASSERT_GE (files_.size (), 6u);
    model_ = root_ + "/model.smh";
    const AppRun t = runApp (kTrain, {"--dataset", dataset_, "--model", model_, "--threads", "2"});
    ASSERT_EQ (t.code, 0) << t.err;
  }
  static void
  TearDownTestSuite ()
  {
    pcl::shape_motif::test::removeTree (root_);
  }

  static std::vector<std::string>
  classifyArgs (const std::string& model, const std::vector<std::string>& files, const std::string& threads)
  {
    std::vector<std::string> a{"--model", model, "--json", "--threads", threads};
    a.insert (a.end (), files.begin (), files.end ());
    return a;
  }

  /// A fresh empty folder under the suite's root.
  static std::string
  freshDir (const std::string& name)
  {
    const std::string d = root_ + "/" + name;
    pcl::shape_motif::test::removeTree (d);
    ::mkdir (d.c_str (), 0755);
    return d;
  }

  static std::string root_, dataset_, model_;
  static std::vector<std::string> files_;
};
std::string Apps::root_, Apps::dataset_, Apps::model_;
std::vector<std::string> Apps::files_;

void
expectBadInput (const AppRun& r, const std::string& names, const char* what)
{
  EXPECT_EQ (r.code, 2) << what << ": " << r.err;
  EXPECT_EQ (lines (r.err), 1u) << what << ": " << r.err;
  EXPECT_NE (r.err.find (names), std::string::npos) << what << ": " << r.err;
}
} // namespace

TEST_F (Apps, DeepBaselinesRunOrSayWhyNot)
{
  // With libtorch the two networks train and test on a split; without it
  // (-DPCL_SHAPE_MOTIF_WITH_TORCH=OFF, as CI's sanitizer build) asking for
  // one exits 2 naming the reason, and the default run notes both as not run.
  const std::vector<std::string> base{"--dataset",     dataset_, "--repetitions", "1", "--test-fraction", "0.34",
                                      "--deep-epochs", "1",      "--threads",     "1"};
  auto with = [&base] (std::vector<std::string> more) {
    more.insert (more.begin (), base.begin (), base.end ());
    return more;
  };
#ifdef PCL_SHAPE_MOTIF_HAVE_DEEP
  const AppRun r = runApp (kEval, with ({"--methods", "cnn_range,pointnet"}));
  ASSERT_EQ (r.code, 0) << r.err;
  EXPECT_NE (r.out.find ("cnn_range"), std::string::npos) << r.out;
  EXPECT_NE (r.out.find ("pointnet"), std::string::npos) << r.out;
  EXPECT_NE (r.out.find ("BLAS"), std::string::npos) << "the report names the BLAS: " << r.out;
  // shape_motif_deep: train, save, classify in shape_motif_classify's lines;
  // a missing or foreign network file exits 2 naming it.
  const std::string net = root_ + "/pointnet.smd";
  const AppRun t = runApp (kDeep, {"--dataset", dataset_, "--network", "pointnet", "--model", net, "--epochs", "2"});
  ASSERT_EQ (t.code, 0) << t.err;
  std::vector<std::string> args{"--model", net};
  args.insert (args.end (), files_.begin (), files_.end ());
  const AppRun c = runApp (kDeep, args);
  ASSERT_EQ (c.code, 0) << c.err;
  EXPECT_EQ (lines (c.out), files_.size ()) << c.out;
  EXPECT_NE (c.out.find ("familiarity="), std::string::npos) << c.out;
  expectBadInput (runApp (kDeep, {"--model", root_ + "/none.smd", files_[0]}), "none.smd", "missing network");
  expectBadInput (runApp (kDeep, {"--model", model_, files_[0]}), "model.smh", "a shape_motif model");
  expectBadInput (runApp (kDeep, {"--dataset", dataset_, "--network", "alexnet", "--model", net}), "alexnet",
                  "unknown network");
#else
  for (const char* name : {"cnn_range", "pointnet"})
  {
    const AppRun r = runApp (kEval, with ({"--methods", name}));
    expectBadInput (r, name, name);
    EXPECT_NE (r.err.find ("libtorch"), std::string::npos) << r.err;
  }
  const AppRun r = runApp (kEval, with ({"--methods", "esf_nn,pointnet"}));
  EXPECT_EQ (r.code, 2) << r.err;
  const AppRun all = runApp (kEval, base);
  ASSERT_EQ (all.code, 0) << all.err;
  EXPECT_NE (all.err.find ("not run: cnn_range"), std::string::npos) << all.err;
  EXPECT_NE (all.err.find ("not run: pointnet"), std::string::npos) << all.err;
#endif
}

TEST_F (Apps, TrainingAndClassificationAreIdenticalWithOneAndTwoThreads)
{
  const std::string dir = freshDir ("determinism");
  const AppRun t1 = runApp (kTrain, {"--dataset", dataset_, "--model", dir + "/t1.smh", "--threads", "1"});
  const AppRun t2 = runApp (kTrain, {"--dataset", dataset_, "--model", dir + "/t2.smh", "--threads", "2"});
  ASSERT_EQ (t1.code, 0) << t1.err;
  ASSERT_EQ (t2.code, 0) << t2.err;
  const std::string m1 = slurp (dir + "/t1.smh"), m2 = slurp (dir + "/t2.smh");
  ASSERT_FALSE (m1.empty ());
  EXPECT_TRUE (m1 == m2) << "model files differ between 1 and 2 threads";
  EXPECT_TRUE (m1 == slurp (model_)) << "model differs from the suite's 2-thread model";
  const AppRun c1 = runApp (kClassify, classifyArgs (dir + "/t1.smh", files_, "1"));
  const AppRun c2 = runApp (kClassify, classifyArgs (dir + "/t1.smh", files_, "2"));
  ASSERT_EQ (c1.code, 0) << c1.err;
  ASSERT_EQ (c2.code, 0) << c2.err;
  EXPECT_EQ (lines (c1.out), files_.size ());
  EXPECT_EQ (c1.out, c2.out);
  EXPECT_EQ (listDir (dir), (std::set<std::string>{"t1.smh", "t2.smh"})); // no temporaries left
}

TEST_F (Apps, BadDatasetsExitTwoAndWriteNothing)
{
  const std::string dir = freshDir ("bad_datasets");
  const std::string out = dir + "/out";
  ::mkdir (out.c_str (), 0755);
  const std::string model = out + "/m.smh";
  auto datasetWith = [&] (const std::string& name, const std::string& file, const std::string& bytes) {
    const std::string ds = dir + "/" + name;
    ::mkdir (ds.c_str (), 0755);
    ::mkdir ((ds + "/box").c_str (), 0755);
    ::mkdir ((ds + "/ball").c_str (), 0755);
    copyFile (files_.front (), ds + "/box/a.pcd");
    copyFile (files_.back (), ds + "/ball/a.pcd");
    if (!file.empty ())
      writeText (ds + "/" + file, bytes);
    return ds;
  };
  const std::string good = slurp (files_.front ());
  pcl::PointCloud<pcl::Normal> normals (20, 1);
  pcl::io::savePCDFileASCII (dir + "/noxyz.tmp", normals);
  struct Case
  {
    const char* what;
    std::string dataset, names;
  };
  const std::vector<Case> cases{
      {"missing folder", dir + "/no_such_dataset", "no_such_dataset"},
      {"non-PCD file", datasetWith ("text", "box/notes.pcd", "just some text\n"), "notes.pcd"},
      {"truncated PCD", datasetWith ("trunc", "box/cut.pcd", good.substr (0, good.size () * 2 / 3)), "cut.pcd"},
      {"PCD without x/y/z", datasetWith ("noxyz", "ball/normals.pcd", slurp (dir + "/noxyz.tmp")), "normals.pcd"},
  };
  // A folder whose only category is empty.
  const std::string empties = dir + "/empties";
  ::mkdir (empties.c_str (), 0755);
  ::mkdir ((empties + "/box").c_str (), 0755);
  for (const auto& c : cases)
  {
    const AppRun r = runApp (kTrain, {"--dataset", c.dataset, "--model", model});
    expectBadInput (r, c.names, c.what);
    EXPECT_TRUE (listDir (out).empty ()) << c.what;
  }
  const AppRun e = runApp (kTrain, {"--dataset", empties, "--model", model});
  EXPECT_EQ (e.code, 2) << e.err;
  EXPECT_NE (e.err.find ("empties"), std::string::npos) << e.err;
  EXPECT_TRUE (listDir (out).empty ());
  const AppRun u = runApp (kTrain, {"--dataset", dataset_});
  EXPECT_EQ (u.code, 2);
  EXPECT_EQ (lines (u.err), 1u) << u.err;

  // An empty category beside good ones: skipped with a warning, training
  // succeeds, a category of one object is fine.
  const std::string ds = datasetWith ("with_empty", "", "");
  ::mkdir ((ds + "/zz_empty").c_str (), 0755);
  const AppRun w = runApp (kTrain, {"--dataset", ds, "--model", model, "--threads", "1"});
  EXPECT_EQ (w.code, 0) << w.err;
  EXPECT_NE (w.err.find ("zz_empty"), std::string::npos) << w.err;
  EXPECT_EQ (listDir (out), std::set<std::string>{"m.smh"});
}

TEST_F (Apps, BadModelsAndBadCloudsExitTwoNamingTheFile)
{
  const std::string dir = freshDir ("bad_classify");
  const std::string model = slurp (model_);
  writeText (dir + "/empty.smh", "");
  writeText (dir + "/half.smh", model.substr (0, model.size () / 2));
  std::string flipped = model;
  flipped[flipped.size () / 2] ^= 0x04;
  writeText (dir + "/flipped.smh", flipped);
  writeText (dir + "/magic.smh", "NOTAMODEL" + model.substr (9));
  writeText (dir + "/notes.txt", "hello\n");
  for (const char* name : {"empty.smh", "half.smh", "flipped.smh", "magic.smh", "notes.txt", "missing.smh"})
  {
    const AppRun r = runApp (kClassify, classifyArgs (dir + "/" + name, {files_.front ()}, "1"));
    expectBadInput (r, name, name);
    EXPECT_TRUE (r.out.empty ()) << name;
  }
  const AppRun z = runApp (kClassify, classifyArgs ("/dev/zero", {files_.front ()}, "1"));
  expectBadInput (z, "/dev/zero", "/dev/zero");

  // Bad clouds: one line each, the good file still classified.
  const std::string good = slurp (files_.front ());
  writeText (dir + "/text.pcd", "not a point cloud\n");
  writeText (dir + "/cut.pcd", good.substr (0, good.size () / 2));
  pcl::PointCloud<pcl::Normal> normals (20, 1);
  pcl::io::savePCDFileASCII (dir + "/noxyz.pcd", normals);
  pcl::PointCloud<pcl::PointXYZ> nan (50, 1, pcl::PointXYZ (NAN, NAN, NAN));
  nan.is_dense = false;
  pcl::io::savePCDFileBinary (dir + "/nan.pcd", nan);
  pcl::PointCloud<pcl::PointXYZ> two;
  two.push_back (pcl::PointXYZ (0, 0, 1));
  two.push_back (pcl::PointXYZ (0.01f, 0, 1));
  pcl::io::savePCDFileBinary (dir + "/two.pcd", two);
  writeText (dir + "/zero.pcd", "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                                "WIDTH 0\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 0\nDATA ascii\n");
  for (const char* name : {"text.pcd", "cut.pcd", "noxyz.pcd", "nan.pcd", "two.pcd", "zero.pcd", "missing.pcd"})
  {
    const AppRun r = runApp (kClassify, classifyArgs (model_, {dir + "/" + name, files_.front ()}, "1"));
    expectBadInput (r, name, name);
    // --json: one record per input, in input order; the failed one says why.
    ASSERT_EQ (lines (r.out), 2u) << name << ": " << r.out;
    const std::string first = r.out.substr (0, r.out.find ('\n'));
    EXPECT_EQ (first.rfind ("{\"error\":", 0), 0u) << name << ": " << first;
    EXPECT_NE (first.find ("\"file\":\"" + dir + "/" + name + "\""), std::string::npos) << first;
    EXPECT_NE (r.out.find ("\"label\":"), std::string::npos) << name << ": the good file is still classified";
  }
}

TEST_F (Apps, OutputPathsAreCheckedBeforeAnyWork)
{
  const std::string dir = freshDir ("bad_outputs");
  const std::string nowhere = dir + "/no_such_folder/m.smh";
  writeText (dir + "/a_file", "x");
  // Training: the model and the summary path, before the dataset is described.
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"--dataset", dataset_, "--model", nowhere},
           {"--dataset", dataset_, "--model", dir + "/m.smh", "--summary", dir + "/a_file/s.json"},
           {"--dataset", dataset_, "--model", dir}})
  {
    const AppRun r = runApp (kTrain, args);
    EXPECT_EQ (r.code, 2) << r.err;
    EXPECT_EQ (lines (r.err), 1u) << r.err;
    EXPECT_NE (r.err.find ("cannot be written"), std::string::npos) << r.err;
    EXPECT_TRUE (r.out.empty ()) << "trained before refusing: " << r.out;
  }
  EXPECT_EQ (listDir (dir), std::set<std::string>{"a_file"});
  // The generator: --out must be a folder (or creatable), --preview writable.
  const AppRun s = runApp (kSynth, {"--out", dir + "/a_file", "--scans-per-category", "1"});
  EXPECT_EQ (s.code, 2) << s.err;
  EXPECT_NE (s.err.find ("not a folder"), std::string::npos) << s.err;
  const AppRun p = runApp (kSynth, {"--out", dir + "/ds", "--scans-per-category", "1", "--preview", nowhere});
  EXPECT_EQ (p.code, 2) << p.err;
  EXPECT_NE (p.err.find ("--preview"), std::string::npos) << p.err;
  EXPECT_EQ (listDir (dir), std::set<std::string>{"a_file"});
}

TEST_F (Apps, TrainingKilledDuringTheSaveKeepsThePreviousModel)
{
  const std::string dir = freshDir ("kill");
  const std::string model = dir + "/model.smh";
  copyFile (model_, model);
  const std::string before = slurp (model);
  const AppRun ref = runApp (kClassify, classifyArgs (model, files_, "1"));
  ASSERT_EQ (ref.code, 0) << ref.err;

  // 1. Exactly between the complete temporary and the rename (test hook).
  const pid_t pid = spawnApp (kTrain, {"--dataset", dataset_, "--model", model, "--seed", "2", "--threads", "1"},
                              {"PCL_SHAPE_MOTIF_TEST_SAVE_PAUSE_MS=20000"});
  std::string tmp;
  const auto t0 = std::chrono::steady_clock::now ();
  while (tmp.empty () && std::chrono::steady_clock::now () - t0 < std::chrono::seconds (120))
  {
    for (const auto& n : listDir (dir))
      if (n.rfind ("model.smh.tmp.", 0) == 0)
        tmp = dir + "/" + n;
    std::this_thread::sleep_for (std::chrono::milliseconds (20));
  }
  ASSERT_FALSE (tmp.empty ()) << "the save never started";
  // Wait until the temporary is complete (fsynced, same size for a while).
  std::size_t last = 0;
  for (int stable = 0; stable < 5;)
  {
    std::this_thread::sleep_for (std::chrono::milliseconds (50));
    const std::size_t now = slurp (tmp).size ();
    stable = now == last && now > 0 ? stable + 1 : 0;
    last = now;
  }
  ::kill (pid, SIGKILL);
  int status = 0;
  ::waitpid (pid, &status, 0);
  ASSERT_TRUE (WIFSIGNALED (status));
  EXPECT_TRUE (slurp (model) == before) << "the previous model was changed";
  const AppRun after = runApp (kClassify, classifyArgs (model, files_, "1"));
  ASSERT_EQ (after.code, 0) << after.err;
  EXPECT_EQ (after.out, ref.out);
  ::unlink (tmp.c_str ()); // the leftover temporary of the killed run

  // 2. Killed at random times of a whole run: the model file is always the
  // old one or a complete new one, never a broken one.
  const auto s0 = std::chrono::steady_clock::now ();
  const AppRun full =
      runApp (kTrain, {"--dataset", dataset_, "--model", dir + "/new.smh", "--seed", "2", "--threads", "1"});
  ASSERT_EQ (full.code, 0) << full.err;
  const auto run_ms =
      std::chrono::duration_cast<std::chrono::milliseconds> (std::chrono::steady_clock::now () - s0).count ();
  const std::string fresh = slurp (dir + "/new.smh");
  ASSERT_FALSE (fresh == before) << "seed 2 must give another model, else the kill above proves nothing";
  std::mt19937 rng (1);
  std::uniform_int_distribution<long> when (0, run_ms + 50);
  for (int i = 0; i < 4; ++i)
  {
    const pid_t p =
        spawnApp (kTrain, {"--dataset", dataset_, "--model", model, "--seed", i % 2 ? "1" : "2", "--threads", "1"});
    std::this_thread::sleep_for (std::chrono::milliseconds (when (rng)));
    ::kill (p, SIGKILL);
    ::waitpid (p, &status, 0);
    const std::string now = slurp (model);
    EXPECT_TRUE (now == before || now == fresh) << "kill " << i << ": a model that is neither the old nor the new";
  }
}
