#include <pcl_shape_motif/hierarchical_dictionary.h>

#include "common/binary_io.h"
#include "common/description_rows.h"

#include <pcl/console/print.h>

#include <cmath>
#include <cstring>

namespace pcl
{
namespace shape_motif
{
namespace
{
constexpr std::uint32_t kMagic = 0x43494448u; // "HDIC"
// Version 2 stores words with normal scatter bins (and their number); the
// paper's words keep version 1.
constexpr std::uint32_t kFormatVersion = 2u;

/// SplitMix64: a tiny, fully specified generator, so that training gives the
/// same dictionary on every standard library (std distributions do not).
struct SplitMix64
{
  std::uint64_t state;

  std::uint64_t
  next ()
  {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

  /// Uniform in [0, 1).
  double
  uniform ()
  {
    return static_cast<double> (next () >> 11) * (1.0 / 9007199254740992.0);
  }
};

bool
isFiniteDescription (const Description& d)
{
  return d.allFinite ();
}

/// Result of splitting one node.
struct Split
{
  bool ok = false; // false: carry the node down
  Description centre[2];
  std::vector<std::uint32_t> members[2];
  double sse = 0.0; // sum of squared distances to the own centre
};

/// One run of k-means, k = 2, k-means++ seeding, on data[members] (members
/// ascending, at least 2 and not all identical).
Split
kMeansRun (const std::vector<Description>& data, const std::vector<std::uint32_t>& members, SplitMix64& rng,
           unsigned int max_iterations)
{
  Split out;
  const std::size_t n = members.size ();

  // k-means++: first centre uniform, second with probability ~ D^2.
  Description c[2];
  c[0] = data[members[static_cast<std::size_t> (rng.next () % n)]];
  std::vector<double> d2 (n);
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    total += d2[i] = (data[members[i]] - c[0]).squaredNorm ();
  if (!(total > 0.0))
    return out; // cannot happen for non-identical finite rows, but never divide by 0
  double r = rng.uniform () * total;
  std::size_t pick = n - 1;
  for (std::size_t i = 0; i < n; ++i)
  {
    if (d2[i] > 0.0 && r < d2[i])
    {
      pick = i;
      break;
    }
    r -= d2[i];
  }
  while (d2[pick] == 0.0) // rounding left r past the end: take the last distinct row
    --pick;
  c[1] = data[members[pick]];

  std::vector<std::uint8_t> label (n, 2);
  for (unsigned int it = 0; it < std::max (1u, max_iterations); ++it)
  {
    bool changed = false;
    std::size_t count[2] = {0, 0};
    for (std::size_t i = 0; i < n; ++i)
    {
      const auto& p = data[members[i]];
      const std::uint8_t l = (p - c[1]).squaredNorm () < (p - c[0]).squaredNorm () ? 1 : 0;
      changed |= l != label[i];
      label[i] = l;
      ++count[l];
    }
    for (int k = 0; k < 2; ++k)
      if (count[k] == 0)
      {
        // Re-seed the empty side with the member farthest from the other centre.
        const Description& other = c[1 - k];
        std::size_t far = 0;
        double best = -1.0;
        for (std::size_t i = 0; i < n; ++i)
        {
          const double d = (data[members[i]] - other).squaredNorm ();
          if (d > best)
          {
            best = d;
            far = i;
          }
        }
        if (!(best > 0.0))
          return out;
        --count[label[far]];
        label[far] = static_cast<std::uint8_t> (k);
        ++count[k];
        changed = true;
      }
    Description sum[2] = {Description::Zero (), Description::Zero ()};
    for (std::size_t i = 0; i < n; ++i)
      sum[label[i]] += data[members[i]];
    for (int k = 0; k < 2; ++k)
      c[k] = sum[k] / static_cast<double> (count[k]);
    if (!changed)
      break;
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    out.members[label[i]].push_back (members[i]);
    out.sse += (data[members[i]] - c[label[i]]).squaredNorm ();
  }
  if (out.members[0].empty () || out.members[1].empty ())
    return out;
  out.centre[0] = c[0];
  out.centre[1] = c[1];
  out.ok = true;
  return out;
}

/// Best (lowest SSE, first on ties) of \a restarts k-means runs; not ok when
/// the node is to be carried down.
Split
splitNode (const std::vector<Description>& data, const std::vector<std::uint32_t>& members, SplitMix64& rng,
           unsigned int max_iterations, unsigned int restarts)
{
  const std::size_t n = members.size ();
  if (n < 2)
    return {};
  const Description& first = data[members[0]];
  bool identical = true;
  for (std::size_t i = 1; i < n && identical; ++i)
    identical = data[members[i]] == first;
  if (identical)
    return {};
  Split best;
  for (unsigned int r = 0; r < std::max (1u, restarts); ++r)
  {
    Split s = kMeansRun (data, members, rng, max_iterations);
    if (s.ok && (!best.ok || s.sse < best.sse))
      best = std::move (s);
  }
  return best;
}

const std::vector<Description> kNoWords;
const std::vector<std::uint32_t> kNoSizes;
} // namespace

void
HierarchicalDictionary::clear ()
{
  words_.clear ();
  word_sizes_.clear ();
}

bool
HierarchicalDictionary::train (const std::vector<Description>& descriptions)
{
  clear ();
  if (levels_requested_ < 1 || levels_requested_ > kMaxLevels)
  {
    PCL_ERROR ("[pcl::shape_motif::%s::train] Number of levels %u outside 1..%u.\n", getClassName ().c_str (),
               levels_requested_, kMaxLevels);
    return false;
  }
  std::vector<std::uint32_t> root;
  root.reserve (descriptions.size ());
  for (std::size_t i = 0; i < descriptions.size (); ++i)
    if (isFiniteDescription (descriptions[i]))
      root.push_back (static_cast<std::uint32_t> (i));
  if (root.size () != descriptions.size ())
    PCL_WARN ("[pcl::shape_motif::%s::train] Ignoring %zu of %zu descriptions with non-finite values.\n",
              getClassName ().c_str (), descriptions.size () - root.size (), descriptions.size ());
  if (root.empty ())
  {
    PCL_ERROR ("[pcl::shape_motif::%s::train] No valid training description.\n", getClassName ().c_str ());
    return false;
  }

  Description mean = Description::Zero ();
  for (const auto i : root)
    mean += descriptions[i];
  mean /= static_cast<double> (root.size ());

  std::vector<std::vector<std::uint32_t>> nodes{std::move (root)};
  std::vector<Description> centres{mean};
  words_.reserve (levels_requested_);
  word_sizes_.reserve (levels_requested_);
  for (unsigned int f = 1; f <= levels_requested_; ++f)
  {
    const std::size_t parents = nodes.size ();
    std::vector<std::vector<std::uint32_t>> children (2 * parents);
    std::vector<Description> child_centres (2 * parents);
    std::vector<std::uint32_t> sizes (2 * parents, 0u);
    for (std::size_t j = 0; j < parents; ++j)
    {
      SplitMix64 rng{seed_ ^ (0xA24BAED4963EE407ull * (static_cast<std::uint64_t> (f) << 32 | j))};
      rng.next ();
      Split s = splitNode (descriptions, nodes[j], rng, max_iterations_, restarts_);
      if (s.ok)
      {
        for (int k = 0; k < 2; ++k)
        {
          child_centres[2 * j + k] = s.centre[k];
          children[2 * j + k] = std::move (s.members[k]);
        }
      }
      else
      {
        child_centres[2 * j] = child_centres[2 * j + 1] = centres[j];
        children[2 * j] = std::move (nodes[j]);
      }
      sizes[2 * j] = static_cast<std::uint32_t> (children[2 * j].size ());
      sizes[2 * j + 1] = static_cast<std::uint32_t> (children[2 * j + 1].size ());
    }
    words_.push_back (child_centres);
    word_sizes_.push_back (std::move (sizes));
    nodes = std::move (children);
    centres = std::move (child_centres);
  }
  return true;
}

const std::vector<Description>&
HierarchicalDictionary::getWords (unsigned int f) const
{
  return f >= 1 && f <= words_.size () ? words_[f - 1] : kNoWords;
}

const std::vector<std::uint32_t>&
HierarchicalDictionary::getWordSizes (unsigned int f) const
{
  return f >= 1 && f <= word_sizes_.size () ? word_sizes_[f - 1] : kNoSizes;
}

std::uint32_t
HierarchicalDictionary::nearest (const Description& p, unsigned int f) const
{
  const auto& w = words_[f - 1];
  std::uint32_t best = 0;
  double best_d = (p - w[0]).squaredNorm ();
  for (std::size_t k = 1; k < w.size (); ++k)
  {
    const double d = (p - w[k]).squaredNorm ();
    if (d < best_d)
    {
      best_d = d;
      best = static_cast<std::uint32_t> (k);
    }
  }
  return best;
}

std::uint32_t
HierarchicalDictionary::getWord (const Description& p, unsigned int f) const
{
  if (f < 1 || f > words_.size () || !isFiniteDescription (p))
    return kNoWord;
  if (assignment_ == WordAssignment::NEAREST)
    return nearest (p, f);
  std::uint32_t w = 0;
  for (unsigned int l = 1; l <= f; ++l)
  {
    const auto& level = words_[l - 1];
    const std::uint32_t a = l == 1 ? 0u : 2u * w;
    w = (p - level[a + 1]).squaredNorm () < (p - level[a]).squaredNorm () ? a + 1 : a;
  }
  return w;
}

std::vector<std::uint32_t>
HierarchicalDictionary::getWords (const Description& p) const
{
  std::vector<std::uint32_t> out (words_.size (), kNoWord);
  if (!isFiniteDescription (p))
    return out;
  if (assignment_ == WordAssignment::NEAREST)
  {
    for (unsigned int f = 1; f <= words_.size (); ++f)
      out[f - 1] = nearest (p, f);
    return out;
  }
  std::uint32_t w = 0;
  for (unsigned int l = 1; l <= words_.size (); ++l)
  {
    const auto& level = words_[l - 1];
    const std::uint32_t a = l == 1 ? 0u : 2u * w;
    w = (p - level[a + 1]).squaredNorm () < (p - level[a]).squaredNorm () ? a + 1 : a;
    out[l - 1] = w;
  }
  return out;
}

bool
HierarchicalDictionary::assign (ObjectGraph& graph) const
{
  graph.words.clear ();
  if (!isTrained ())
  {
    PCL_ERROR ("[pcl::shape_motif::%s::assign] The dictionary is not trained.\n", getClassName ().c_str ());
    return false;
  }
  const std::size_t n = graph.size ();
  if (graph.description_sums.size () != n || graph.point_counts.size () != n)
  {
    PCL_ERROR ("[pcl::shape_motif::%s::assign] Object graph with %zu segments has %zu sums and %zu counts.\n",
               getClassName ().c_str (), n, graph.description_sums.size (), graph.point_counts.size ());
    return false;
  }
  graph.words.assign (words_.size (), std::vector<std::uint32_t> (n, kNoWord));
  for (std::size_t s = 0; s < n; ++s)
  {
    Description p;
    if (graph.point_counts[s] == 0 || !graph.describe ({static_cast<std::uint32_t> (s)}, p))
      continue;
    const auto w = getWords (p);
    for (std::size_t f = 0; f < w.size (); ++f)
      graph.words[f][s] = w[f];
  }
  return true;
}

std::vector<std::vector<std::vector<std::size_t>>>
HierarchicalDictionary::categoryDistribution (const std::vector<Description>& descriptions,
                                              const std::vector<std::uint32_t>& labels, std::size_t num_categories,
                                              unsigned int max_level) const
{
  std::vector<std::vector<std::vector<std::size_t>>> out;
  if (!isTrained () || descriptions.size () != labels.size ())
  {
    PCL_ERROR ("[pcl::shape_motif::%s::categoryDistribution] %s.\n", getClassName ().c_str (),
               isTrained () ? "descriptions and labels differ in size" : "the dictionary is not trained");
    return out;
  }
  const unsigned int levels = std::min<unsigned int> (max_level, static_cast<unsigned int> (words_.size ()));
  out.resize (levels);
  for (unsigned int f = 1; f <= levels; ++f)
    out[f - 1].assign (words_[f - 1].size (), std::vector<std::size_t> (num_categories, 0));
  for (std::size_t i = 0; i < descriptions.size (); ++i)
  {
    if (labels[i] >= num_categories || !isFiniteDescription (descriptions[i]))
      continue;
    const auto w = getWords (descriptions[i]);
    for (unsigned int f = 1; f <= levels; ++f)
      ++out[f - 1][w[f - 1]][labels[i]];
  }
  return out;
}

std::string
HierarchicalDictionary::toBytes () const
{
  internal::BinaryWriter out;
  std::vector<double> all;
  for (const auto& level : words_)
    for (const auto& word : level)
      all.insert (all.end (), word.data (), word.data () + kDescriptionSize);
  const std::size_t bins = internal::storedBins (all);
  out.write<std::uint32_t> (kMagic);
  out.write<std::uint32_t> (bins == kFpfhBins ? 1u : kFormatVersion);
  if (bins != kFpfhBins)
    out.write<std::uint32_t> (static_cast<std::uint32_t> (bins));
  out.write<std::uint32_t> (static_cast<std::uint32_t> (words_.size ()));
  out.write<std::uint32_t> (levels_requested_);
  out.write<std::uint8_t> (static_cast<std::uint8_t> (assignment_));
  out.write<std::uint64_t> (seed_);
  out.write<std::uint32_t> (max_iterations_);
  out.write<std::uint32_t> (restarts_);
  for (std::size_t f = 0; f < words_.size (); ++f)
  {
    std::vector<double> flat (words_[f].size () * kDescriptionSize);
    for (std::size_t w = 0; w < words_[f].size (); ++w)
      std::memcpy (flat.data () + w * kDescriptionSize, words_[f][w].data (), kDescriptionSize * sizeof (double));
    out.writeVector (internal::resizeRows (flat, kDescriptionSize, bins));
    out.writeVector (word_sizes_[f]);
  }
  return out.bytes ();
}

bool
HierarchicalDictionary::fromBytes (const std::string& bytes, std::string* error)
{
  internal::BinaryReader in (bytes);
  auto fail = [&] (const std::string& msg) {
    if (error)
      *error = "HierarchicalDictionary: " + msg;
    return false;
  };
  try
  {
    if (in.read<std::uint32_t> ("dictionary magic") != kMagic)
      return fail ("not a dictionary (bad magic)");
    const auto version = in.read<std::uint32_t> ("dictionary version");
    if (version < 1 || version > kFormatVersion)
      return fail ("unsupported format version " + std::to_string (version));
    const std::size_t bins = version >= 2 ? in.read<std::uint32_t> ("description bins") : kFpfhBins;
    if (bins != kFpfhBins && bins != kDescriptionSize)
      return fail ("words of " + std::to_string (bins) + " bins");
    const auto levels = in.read<std::uint32_t> ("number of levels");
    const auto requested = in.read<std::uint32_t> ("requested number of levels");
    const auto assignment = in.read<std::uint8_t> ("word assignment");
    const auto seed = in.read<std::uint64_t> ("seed");
    const auto max_iterations = in.read<std::uint32_t> ("maximum iterations");
    const auto restarts = in.read<std::uint32_t> ("restarts");
    if (levels > kMaxLevels || requested < 1 || requested > kMaxLevels)
      return fail ("number of levels out of range");
    if (assignment > static_cast<std::uint8_t> (WordAssignment::TREE_DESCENT))
      return fail ("unknown word assignment " + std::to_string (assignment));
    std::vector<std::vector<Description>> words (levels);
    std::vector<std::vector<std::uint32_t>> sizes (levels);
    for (std::uint32_t f = 1; f <= levels; ++f)
    {
      const std::size_t count = std::size_t{1} << f;
      const auto stored = in.readVector<double> ("words");
      if (stored.size () != count * bins)
        return fail ("level " + std::to_string (f) + " does not hold 2^" + std::to_string (f) + " words");
      const auto flat = internal::resizeRows (stored, bins, kDescriptionSize);
      if (flat.size () != count * kDescriptionSize)
        return fail ("level " + std::to_string (f) + " does not hold 2^" + std::to_string (f) + " words");
      words[f - 1].resize (count);
      for (std::size_t w = 0; w < count; ++w)
      {
        std::memcpy (words[f - 1][w].data (), flat.data () + w * kDescriptionSize, kDescriptionSize * sizeof (double));
        if (!words[f - 1][w].allFinite ())
          return fail ("non-finite word at level " + std::to_string (f));
      }
      sizes[f - 1] = in.readVector<std::uint32_t> ("word sizes");
      if (sizes[f - 1].size () != count)
        return fail ("level " + std::to_string (f) + " has a wrong number of word sizes");
    }
    if (in.remaining () != 0)
      return fail ("trailing bytes after the dictionary");
    words_ = std::move (words);
    word_sizes_ = std::move (sizes);
    levels_requested_ = requested;
    assignment_ = static_cast<WordAssignment> (assignment);
    seed_ = seed;
    max_iterations_ = max_iterations;
    restarts_ = restarts;
    return true;
  }
  catch (const internal::FormatError& e)
  {
    return fail (e.what ());
  }
}

} // namespace shape_motif
} // namespace pcl
