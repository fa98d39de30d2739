// The deep baselines: their inputs, that both networks learn an easy split,
// determinism, the file round trip and bad input.
#include <gtest/gtest.h>

#include "common/test_shapes.h"

#include <pcl_shape_motif/deep/deep_classifier.h>
#include <pcl_shape_motif/deep/deep_inputs.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

using namespace pcl::shape_motif::deep;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

namespace
{
/// The half of a ball's surface a sensor at the origin sees.
Cloud::Ptr
visibleBall (const Eigen::Vector3f& centre, float radius, std::uint32_t seed)
{
  auto cloud = std::make_shared<Cloud> ();
  std::mt19937 rng (seed);
  std::normal_distribution<float> g (0.f, 1.f);
  for (int i = 0; i < 3000; ++i)
  {
    Eigen::Vector3f n (g (rng), g (rng), g (rng));
    n.normalize ();
    if (n.dot (-centre) <= 0.f)
      continue;
    const Eigen::Vector3f p = centre + radius * n + 0.001f * Eigen::Vector3f (g (rng), g (rng), g (rng));
    cloud->push_back (pcl::PointXYZ (p.x (), p.y (), p.z ()));
  }
  return cloud;
}

/// Object \a k of category \a c (0 box, 1 can, 2 ball), a little different each.
Cloud::Ptr
object (int c, int k)
{
  const float f = 1.f + 0.04f * static_cast<float> (k % 5);
  const Eigen::Vector3f at (0.02f * static_cast<float> (k % 3) - 0.02f, 0.f, 0.8f);
  auto cloud = std::make_shared<Cloud> ();
  const auto seed = static_cast<std::uint32_t> (100 * c + k);
  if (c == 0)
    pcl::shape_motif::test::makeNoisyBox (*cloud, at, f * Eigen::Vector3f (0.2f, 0.12f, 0.1f), 0.004f, 0.001f, seed);
  else if (c == 1)
    pcl::shape_motif::test::makeNoisyCan (*cloud, at, f * 0.05f, f * 0.16f, 0.004f, 0.001f, seed);
  else
    return visibleBall (at, f * 0.08f, seed);
  return cloud;
}

struct Split
{
  std::vector<Cloud::ConstPtr> train, test;
  std::vector<std::size_t> train_labels, test_labels;
  std::vector<std::string> categories{"box", "can", "ball"};
};

Split
easySplit ()
{
  Split s;
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < 16; ++k)
    {
      auto& clouds = k < 12 ? s.train : s.test;
      auto& labels = k < 12 ? s.train_labels : s.test_labels;
      clouds.push_back (object (c, k));
      labels.push_back (static_cast<std::size_t> (c));
    }
  return s;
}

DeepParameters
small (DeepNetwork network)
{
  DeepParameters p;
  p.network = network;
  p.epochs = 12;
  p.batch_size = 8;
  p.points = 128;
  p.image.size = 32;
  p.image.window = 0.4f;
  p.validation_fraction = 0.2;
  return p;
}

std::size_t
correct (const DeepClassifier& net, const Split& s)
{
  std::size_t right = 0;
  for (std::size_t i = 0; i < s.test.size (); ++i)
  {
    Eigen::VectorXd p;
    EXPECT_TRUE (net.classify (*s.test[i], p));
    EXPECT_EQ (p.size (), 3);
    EXPECT_NEAR (p.sum (), 1.0, 1e-5);
    Eigen::Index best = 0;
    p.maxCoeff (&best);
    right += static_cast<std::size_t> (best) == s.test_labels[i];
  }
  return right;
}
} // namespace

TEST (DeepInputs, RangeImageAndPoints)
{
  // A 20 x 20 cm plane facing the sensor at 0.8 m fills the middle of a
  // 0.48 m window, nothing in the corners; every covered pixel is near 1.
  Cloud plane;
  for (float x = -0.1f; x <= 0.1f; x += 0.004f)
    for (float y = -0.1f; y <= 0.1f; y += 0.004f)
      plane.push_back (pcl::PointXYZ (x + 0.3f, y, 0.8f)); // off the optical axis: the view frame centres it
  std::vector<Eigen::Vector3f> view;
  ASSERT_TRUE (viewFramePoints (plane, view));
  RangeImageParameters p;
  const auto image = renderRangeImage (view, p);
  ASSERT_EQ (image.size (), 64u * 64u);
  EXPECT_GT (image[32 * 64 + 32], 0.9f);
  EXPECT_EQ (image[0], 0.f);
  EXPECT_EQ (image[64 * 64 - 1], 0.f);
  // A mirror image of an L shape differs from it; mirrored twice it is itself.
  std::vector<Eigen::Vector3f> ell;
  for (const auto& v : view)
    if (v.x () < 0.f || v.y () < 0.f)
      ell.push_back (v);
  p.flip = true;
  const auto flipped = renderRangeImage (ell, p);
  p.flip = false;
  EXPECT_NE (flipped, renderRangeImage (ell, p));
  // Points: centred, metric (0.25 m per unit) or in the unit sphere.
  std::mt19937_64 rng (1);
  const auto metric = samplePoints (view, 500, PointNormalization::METRIC, 0.25f, rng);
  ASSERT_EQ (metric.size (), 1500u);
  double mean_x = 0.0, radius = 0.0;
  for (std::size_t i = 0; i < 500; ++i)
  {
    mean_x += metric[3 * i];
    radius = std::max<double> (radius, std::hypot (metric[3 * i], metric[3 * i + 1], metric[3 * i + 2]));
  }
  EXPECT_NEAR (mean_x / 500.0, 0.0, 0.05);
  EXPECT_NEAR (radius, std::hypot (0.1, 0.1) / 0.25, 0.05);
  const auto unit = samplePoints (view, 5000, PointNormalization::UNIT_SPHERE, 0.25f, rng); // with replacement
  ASSERT_EQ (unit.size (), 15000u);
  for (std::size_t i = 0; i < 5000; ++i)
    EXPECT_LE (std::hypot (unit[3 * i], unit[3 * i + 1], unit[3 * i + 2]), 1.0 + 1e-5);
  // No finite point: an error, not a crash.
  Cloud nan (10, 1, pcl::PointXYZ (NAN, NAN, NAN));
  std::string why;
  EXPECT_FALSE (viewFramePoints (nan, view, &why));
  EXPECT_NE (why.find ("no finite point"), std::string::npos) << why;
}

class DeepNetworks : public ::testing::TestWithParam<DeepNetwork>
{};

TEST_P (DeepNetworks, LearnAnEasySplitDeterministicallyAndRoundTrip)
{
  const Split s = easySplit ();
  DeepClassifier net;
  std::string error;
  ASSERT_TRUE (net.train (s.train, s.train_labels, s.categories, small (GetParam ()), &error)) << error;
  ASSERT_EQ (net.getTrainingLog ().size (), 12u);
  EXPECT_LT (net.getTrainingLog ().back ().train_loss, net.getTrainingLog ().front ().train_loss);
  const std::size_t right = correct (net, s);
  EXPECT_GE (right, 8u) << "of 12 test objects; chance is 4";
  EXPECT_GE (net.getRejectionThreshold (), 0.0);
  EXPECT_LE (net.getRejectionThreshold (), 1.0);

  // The same inputs and seed: the same probabilities, bit for bit.
  DeepClassifier again;
  ASSERT_TRUE (again.train (s.train, s.train_labels, s.categories, small (GetParam ())));
  Eigen::VectorXd a, b;
  for (const auto& cloud : s.test)
  {
    ASSERT_TRUE (net.classify (*cloud, a));
    ASSERT_TRUE (again.classify (*cloud, b));
    EXPECT_EQ (a, b);
  }

  // Saved and loaded: the same probabilities, parameters and threshold.
  const std::string path = testing::TempDir () + "/deep_" + networkName (GetParam ()) + ".smd";
  ASSERT_TRUE (net.save (path, &error)) << error;
  DeepClassifier loaded;
  ASSERT_TRUE (loaded.load (path, &error)) << error;
  EXPECT_EQ (loaded.getCategories (), s.categories);
  EXPECT_EQ (loaded.getParameters ().network, GetParam ());
  EXPECT_EQ (loaded.getRejectionThreshold (), net.getRejectionThreshold ());
  for (const auto& cloud : s.test)
  {
    ASSERT_TRUE (net.classify (*cloud, a));
    ASSERT_TRUE (loaded.classify (*cloud, b));
    EXPECT_EQ (a, b);
  }
  // A truncated file and a foreign one: errors naming the file; the loaded
  // classifier keeps its network.
  std::string bytes;
  {
    std::ifstream in (path, std::ios::binary);
    bytes.assign (std::istreambuf_iterator<char> (in), {});
  }
  const std::string cut = path + ".cut";
  {
    std::ofstream out (cut, std::ios::binary);
    out << bytes.substr (0, bytes.size () - 100);
  }
  EXPECT_FALSE (loaded.load (cut, &error));
  EXPECT_NE (error.find (cut), std::string::npos) << error;
  {
    std::ofstream out (cut, std::ios::binary);
    out << "not a network\n";
  }
  EXPECT_FALSE (loaded.load (cut, &error));
  EXPECT_FALSE (loaded.load (path + ".missing", &error));
  ASSERT_TRUE (loaded.classify (*s.test[0], b));
  std::remove (cut.c_str ());
  std::remove (path.c_str ());
}

INSTANTIATE_TEST_SUITE_P (Networks, DeepNetworks, ::testing::Values (DeepNetwork::CNN_RANGE, DeepNetwork::POINTNET),
                          [] (const auto& info) { return networkName (info.param); });

TEST (DeepClassifier, BadInputIsAnError)
{
  DeepClassifier net;
  Eigen::VectorXd p;
  std::string error;
  const Cloud::ConstPtr box = object (0, 0);
  EXPECT_FALSE (net.classify (*box, p, &error)) << "not trained";
  EXPECT_NE (error.find ("not trained"), std::string::npos) << error;
  EXPECT_FALSE (net.save (testing::TempDir () + "/never.smd", &error));
  const std::vector<std::string> two{"box", "can"};
  const DeepParameters p0 = small (DeepNetwork::POINTNET);
  EXPECT_FALSE (net.train ({}, {}, two, p0, &error));
  EXPECT_FALSE (net.train ({box}, {0, 1}, two, p0, &error));
  EXPECT_FALSE (net.train ({box}, {2}, two, p0, &error)) << "label out of range";
  EXPECT_NE (error.find ("label 2"), std::string::npos) << error;
  auto nan = std::make_shared<Cloud> (10, 1, pcl::PointXYZ (NAN, NAN, NAN));
  EXPECT_FALSE (net.train ({box, nan}, {0, 1}, two, p0, &error));
  EXPECT_NE (error.find ("training cloud 1"), std::string::npos) << error;
  DeepParameters bad = p0;
  bad.points = 3;
  EXPECT_FALSE (validateDeepParameters (bad, &error));
  EXPECT_NE (error.find ("points"), std::string::npos) << error;
  EXPECT_FALSE (net.train ({box, object (1, 0)}, {0, 1}, two, bad, &error));
  EXPECT_FALSE (net.isTrained ());

  // Trained: an empty candidate and one of NaN only are errors, not crashes.
  ASSERT_TRUE (net.train ({box, object (0, 1), object (1, 0), object (1, 1)}, {0, 0, 1, 1}, two, p0, &error)) << error;
  EXPECT_FALSE (net.classify (Cloud (), p, &error));
  EXPECT_FALSE (net.classify (*nan, p, &error));
  EXPECT_NE (error.find ("no finite point"), std::string::npos) << error;
  EXPECT_TRUE (net.classify (*box, p, &error)) << error;
}
