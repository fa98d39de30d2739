#include <gtest/gtest.h>

#include <pcl_shape_motif/hierarchical_dictionary.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <cmath>
#include <limits>
#include <random>
#include <set>

using namespace pcl::shape_motif;

namespace
{
/// n points of a Gaussian blob around \a centre (sigma per bin).
std::vector<Description>
blob (const Description& centre, double sigma, std::size_t n, std::uint32_t seed)
{
  std::mt19937 gen (seed);
  std::normal_distribution<double> noise (0.0, sigma);
  std::vector<Description> out (n);
  for (auto& d : out)
    for (int k = 0; k < d.size (); ++k)
      d[k] = centre[k] + noise (gen);
  return out;
}

/// Two well-separated blobs: first n around 0, next n around 1 in every bin.
std::vector<Description>
twoBlobs (std::size_t n)
{
  auto a = blob (Description::Zero (), 0.02, n, 1);
  const auto b = blob (Description::Ones (), 0.02, n, 2);
  a.insert (a.end (), b.begin (), b.end ());
  return a;
}
} // namespace

TEST (HierarchicalDictionary, TwoBlobsLevelOneSeparatesExactly)
{
  const auto data = twoBlobs (100);
  HierarchicalDictionary dict;
  dict.setNumberOfLevels (5);
  ASSERT_TRUE (dict.train (data));
  ASSERT_EQ (dict.getNumberOfLevels (), 5u);
  for (unsigned int f = 1; f <= 5; ++f)
  {
    EXPECT_EQ (dict.getWords (f).size (), std::size_t{1} << f);
    EXPECT_EQ (dict.getWordSizes (f).size (), std::size_t{1} << f);
    std::size_t total = 0;
    for (const auto s : dict.getWordSizes (f))
      total += s;
    EXPECT_EQ (total, data.size ());
  }
  EXPECT_TRUE (dict.getWords (0).empty ());
  EXPECT_TRUE (dict.getWords (6).empty ());
  const auto w0 = dict.getWord (data[0], 1);
  ASSERT_LT (w0, 2u);
  for (std::size_t i = 0; i < data.size (); ++i)
    EXPECT_EQ (dict.getWord (data[i], 1), i < 100 ? w0 : 1u - w0) << i;
  EXPECT_EQ (dict.getWordSizes (1)[0], 100u);
  EXPECT_EQ (dict.getWordSizes (1)[1], 100u);
  // Tree descent agrees with nearest at level 1 (same two words).
  dict.setWordAssignment (HierarchicalDictionary::WordAssignment::TREE_DESCENT);
  for (std::size_t i = 0; i < data.size (); ++i)
    EXPECT_EQ (dict.getWord (data[i], 1), i < 100 ? w0 : 1u - w0);
}

TEST (HierarchicalDictionary, TreeDescentStaysInSubtree)
{
  const auto data = twoBlobs (64);
  HierarchicalDictionary dict;
  dict.setNumberOfLevels (4);
  dict.setWordAssignment (HierarchicalDictionary::WordAssignment::TREE_DESCENT);
  ASSERT_TRUE (dict.train (data));
  for (const auto& d : data)
  {
    const auto w = dict.getWords (d);
    ASSERT_EQ (w.size (), 4u);
    for (std::size_t f = 1; f < w.size (); ++f)
      EXPECT_EQ (w[f] / 2, w[f - 1]); // child of the previous level's word
    for (unsigned int f = 1; f <= 4; ++f)
      EXPECT_EQ (dict.getWord (d, f), w[f - 1]);
  }
}

TEST (HierarchicalDictionary, TrainingMembersAreNearestAtTheirLevel)
{
  // On the training set, k-means converged: each member's own word is the
  // nearest of its sibling pair, so tree descent reproduces the training split.
  const auto data = twoBlobs (50);
  HierarchicalDictionary dict;
  dict.setNumberOfLevels (3);
  dict.setWordAssignment (HierarchicalDictionary::WordAssignment::TREE_DESCENT);
  ASSERT_TRUE (dict.train (data));
  std::vector<std::uint32_t> counts (8, 0);
  for (const auto& d : data)
    ++counts[dict.getWord (d, 3)];
  EXPECT_EQ (counts, dict.getWordSizes (3));
}

TEST (HierarchicalDictionary, SameSeedIdenticalDifferentSeedSamePartition)
{
  const auto data = twoBlobs (80);
  HierarchicalDictionary a, b, c;
  a.setSeed (7);
  b.setSeed (7);
  c.setSeed (12345);
  ASSERT_TRUE (a.train (data));
  ASSERT_TRUE (b.train (data));
  ASSERT_TRUE (c.train (data));
  for (unsigned int f = 1; f <= a.getNumberOfLevels (); ++f)
    for (std::size_t w = 0; w < a.getWords (f).size (); ++w)
      EXPECT_EQ (a.getWords (f)[w], b.getWords (f)[w]) << "level " << f << " word " << w;
  // Level-1 partition is the same up to the order of the two words.
  const bool swapped = c.getWord (data[0], 1) != a.getWord (data[0], 1);
  for (const auto& d : data)
    EXPECT_EQ (c.getWord (d, 1), swapped ? 1u - a.getWord (d, 1) : a.getWord (d, 1));
}

TEST (HierarchicalDictionary, FewerDescriptionsThanWordsAreCarriedDown)
{
  const auto data = blob (Description::Constant (0.5), 0.1, 5, 3);
  HierarchicalDictionary dict; // 7 levels, 128 words, 5 descriptions
  ASSERT_TRUE (dict.train (data));
  EXPECT_EQ (dict.getWords (7).size (), 128u);
  std::set<std::uint32_t> words;
  for (const auto& d : data)
  {
    const auto w = dict.getWord (d, 7);
    ASSERT_LT (w, 128u);
    EXPECT_NEAR ((dict.getWords (7)[w] - d).norm (), 0.0, 1e-12); // a singleton word is the point itself
    words.insert (w);
  }
  EXPECT_EQ (words.size (), 5u);
  std::size_t non_empty = 0;
  for (const auto s : dict.getWordSizes (7))
    non_empty += s > 0 ? 1 : 0;
  EXPECT_EQ (non_empty, 5u);
}

TEST (HierarchicalDictionary, IdenticalAndSingleDescriptions)
{
  std::vector<Description> same (20, Description::Constant (1.0 / 33.0));
  HierarchicalDictionary dict;
  dict.setNumberOfLevels (3);
  ASSERT_TRUE (dict.train (same));
  for (unsigned int f = 1; f <= 3; ++f)
  {
    for (const auto& w : dict.getWords (f))
      EXPECT_LT ((w - same[0]).norm (), 1e-15); // the mean of identical rows
    EXPECT_EQ (dict.getWord (same[0], f), 0u);  // ties go to the lowest index
    EXPECT_EQ (dict.getWordSizes (f)[0], 20u);
  }
  ASSERT_TRUE (dict.train ({same[0]}));
  EXPECT_EQ (dict.getWords (3).size (), 8u);
}

TEST (HierarchicalDictionary, NaNRowsIgnoredAndBadInputRejected)
{
  auto data = twoBlobs (30);
  HierarchicalDictionary clean;
  clean.setNumberOfLevels (3);
  ASSERT_TRUE (clean.train (data));
  auto dirty = data;
  Description nan_row = Description::Zero ();
  nan_row[4] = std::numeric_limits<double>::quiet_NaN ();
  Description inf_row = Description::Zero ();
  inf_row[0] = std::numeric_limits<double>::infinity ();
  dirty.insert (dirty.begin () + 10, nan_row);
  dirty.push_back (inf_row);
  HierarchicalDictionary dict;
  dict.setNumberOfLevels (3);
  ASSERT_TRUE (dict.train (dirty));
  // Same words as without the bad rows (rows are referenced by position, the
  // random draws differ only through member positions: compare partitions).
  for (const auto& d : data)
    EXPECT_EQ ((dict.getWords (1)[dict.getWord (d, 1)] - clean.getWords (1)[clean.getWord (d, 1)]).norm (), 0.0);
  EXPECT_EQ (dict.getWord (nan_row, 1), HierarchicalDictionary::kNoWord);

  EXPECT_FALSE (dict.train ({}));
  EXPECT_FALSE (dict.isTrained ());
  EXPECT_FALSE (dict.train ({nan_row, nan_row}));
  EXPECT_FALSE (dict.isTrained ());
  EXPECT_EQ (dict.getWord (data[0], 1), HierarchicalDictionary::kNoWord);
  dict.setNumberOfLevels (0);
  EXPECT_FALSE (dict.train (data));
  dict.setNumberOfLevels (HierarchicalDictionary::kMaxLevels + 1);
  EXPECT_FALSE (dict.train (data));
}

TEST (HierarchicalDictionary, AssignFillsObjectGraphWords)
{
  const auto data = twoBlobs (40);
  HierarchicalDictionary dict;
  dict.setNumberOfLevels (4);
  ObjectGraph g;
  g.adjacency = {{1}, {0, 2}, {1}};
  g.description_sums = {data[0] * 3.0, data[50] * 2.0, Description::Zero ()};
  g.point_counts = {3, 2, 0};
  EXPECT_FALSE (dict.assign (g)); // untrained
  EXPECT_TRUE (g.words.empty ());
  ASSERT_TRUE (dict.train (data));
  ASSERT_TRUE (dict.assign (g));
  ASSERT_EQ (g.words.size (), 4u);
  for (unsigned int f = 1; f <= 4; ++f)
  {
    ASSERT_EQ (g.words[f - 1].size (), 3u);
    EXPECT_EQ (g.words[f - 1][0], dict.getWord (data[0], f));
    EXPECT_EQ (g.words[f - 1][1], dict.getWord (data[50], f));
    EXPECT_EQ (g.words[f - 1][2], HierarchicalDictionary::kNoWord);
  }
  EXPECT_NE (g.words[0][0], g.words[0][1]);
  g.point_counts.pop_back ();
  EXPECT_FALSE (dict.assign (g));
  EXPECT_TRUE (g.words.empty ());
}

TEST (HierarchicalDictionary, CategoryDistribution)
{
  const auto data = twoBlobs (25);
  std::vector<std::uint32_t> labels (50);
  for (std::size_t i = 0; i < 50; ++i)
    labels[i] = i < 25 ? 0 : 1;
  labels[3] = 7; // out of range: not counted
  HierarchicalDictionary dict;
  dict.setNumberOfLevels (5);
  ASSERT_TRUE (dict.train (data));
  const auto dist = dict.categoryDistribution (data, labels, 2);
  ASSERT_EQ (dist.size (), 3u);
  for (unsigned int f = 1; f <= 3; ++f)
  {
    ASSERT_EQ (dist[f - 1].size (), std::size_t{1} << f);
    std::size_t total = 0;
    for (const auto& word : dist[f - 1])
    {
      ASSERT_EQ (word.size (), 2u);
      EXPECT_TRUE (word[0] == 0 || word[1] == 0); // every word is pure on separable data
      total += word[0] + word[1];
    }
    EXPECT_EQ (total, 49u);
  }
  EXPECT_TRUE (dict.categoryDistribution (data, {0, 1}, 2).empty ());
}

TEST (HierarchicalDictionary, ScatterWordsAreStoredWithAllBins)
{
  const auto data = twoBlobs (40); // every bin set, the normal scatter ones too
  HierarchicalDictionary dict;
  ASSERT_TRUE (dict.train (data));
  const std::string bytes = dict.toBytes ();
  EXPECT_EQ (static_cast<unsigned char> (bytes[4]), 2u); // version 2, after the magic
  HierarchicalDictionary back;
  std::string error;
  ASSERT_TRUE (back.fromBytes (bytes, &error)) << error;
  EXPECT_EQ (back.getWords (3), dict.getWords (3)); // bit-exact, all 36 bins
  EXPECT_EQ (back.toBytes (), bytes);
  std::string bad = bytes;
  bad[8] = 34; // the number of bins
  EXPECT_FALSE (back.fromBytes (bad, &error));
  EXPECT_NE (error.find ("34 bins"), std::string::npos) << error;

  // The paper's descriptions (scatter bins 0) keep version 1: 33 bins per word.
  auto paper = data;
  for (auto& d : paper)
    d.tail<kScatterBins> ().setZero ();
  HierarchicalDictionary p;
  ASSERT_TRUE (p.train (paper));
  const std::string pbytes = p.toBytes ();
  EXPECT_EQ (static_cast<unsigned char> (pbytes[4]), 1u);
  ASSERT_TRUE (back.fromBytes (pbytes, &error)) << error;
  EXPECT_EQ (back.getWords (2), p.getWords (2));
}

TEST (HierarchicalDictionary, SerializationRoundTripAndCorruption)
{
  // The paper's descriptions (no normal scatter): the version-1 layout whose
  // offsets the corruptions below name.
  auto data = twoBlobs (60);
  for (auto& d : data)
    d.tail<kScatterBins> ().setZero ();
  HierarchicalDictionary dict;
  dict.setSeed (99);
  dict.setNumberOfRestarts (3);
  dict.setWordAssignment (HierarchicalDictionary::WordAssignment::TREE_DESCENT);
  ASSERT_TRUE (dict.train (data));
  const std::string bytes = dict.toBytes ();

  HierarchicalDictionary back;
  std::string error;
  ASSERT_TRUE (back.fromBytes (bytes, &error)) << error;
  EXPECT_EQ (back.getNumberOfLevels (), dict.getNumberOfLevels ());
  EXPECT_EQ (back.getSeed (), 99u);
  EXPECT_EQ (back.getNumberOfRestarts (), 3u);
  EXPECT_EQ (back.getWordAssignment (), HierarchicalDictionary::WordAssignment::TREE_DESCENT);
  for (unsigned int f = 1; f <= dict.getNumberOfLevels (); ++f)
  {
    EXPECT_EQ (back.getWordSizes (f), dict.getWordSizes (f));
    for (std::size_t k = 0; k < dict.getWords (f).size (); ++k)
      EXPECT_EQ (back.getWords (f)[k], dict.getWords (f)[k]); // bit-exact
  }
  EXPECT_EQ (back.toBytes (), bytes);
  // Trailing bytes are damage too.
  {
    HierarchicalDictionary t;
    std::string e;
    EXPECT_FALSE (t.fromBytes (bytes + "x", &e));
    EXPECT_NE (e.find ("trailing"), std::string::npos) << e;
    EXPECT_FALSE (t.isTrained ());
  }

  // Every truncation fails cleanly and leaves the target unchanged.
  for (std::size_t len = 0; len < bytes.size (); len += 37)
  {
    HierarchicalDictionary t;
    std::string e;
    EXPECT_FALSE (t.fromBytes (bytes.substr (0, len), &e)) << len;
    EXPECT_FALSE (e.empty ());
    EXPECT_FALSE (t.isTrained ());
  }
  // Corrupted fields.
  auto corrupt = [&] (std::size_t offset, std::uint8_t value) {
    std::string b = bytes;
    b[offset] = static_cast<char> (value);
    HierarchicalDictionary t;
    ASSERT_TRUE (t.train (data));
    const auto before = t.getWords (2);
    std::string e;
    EXPECT_FALSE (t.fromBytes (b, &e)) << "offset " << offset;
    EXPECT_EQ (t.getWords (2), before); // unchanged on failure
  };
  corrupt (0, 0x00);  // magic
  corrupt (4, 0x09);  // version
  corrupt (8, 0x40);  // levels
  corrupt (16, 0x05); // assignment
  corrupt (40, 0xFF); // length of level-1 words: huge, checked against what remains
  corrupt (33, 0x01); // length: wrong word count
  // A NaN word is rejected.
  {
    std::string b = bytes;
    const double nan = std::numeric_limits<double>::quiet_NaN ();
    std::memcpy (&b[41], &nan, sizeof nan);
    HierarchicalDictionary t;
    std::string e;
    EXPECT_FALSE (t.fromBytes (b, &e));
    EXPECT_NE (e.find ("non-finite"), std::string::npos) << e;
  }
}

TEST (HierarchicalDictionary, TrainingIsFast)
{
  // A few thousand descriptions x 7 levels: reported, not asserted on time
  // (machines are noisy); assert only the result shape.
  std::vector<Description> data;
  std::mt19937 gen (5);
  std::uniform_real_distribution<double> u (0.0, 1.0);
  for (int c = 0; c < 8; ++c)
  {
    Description centre;
    for (int k = 0; k < centre.size (); ++k)
      centre[k] = u (gen);
    const auto b = blob (centre / centre.sum (), 0.01, 500, 10 + c);
    data.insert (data.end (), b.begin (), b.end ());
  }
  HierarchicalDictionary dict;
  const auto t0 = std::chrono::steady_clock::now ();
  ASSERT_TRUE (dict.train (data));
  const double ms = std::chrono::duration<double, std::milli> (std::chrono::steady_clock::now () - t0).count ();
  std::printf ("[ measure  ] train %zu descriptions x 7 levels: %.1f ms\n", data.size (), ms);
  EXPECT_EQ (dict.getWords (7).size (), 128u);
}
