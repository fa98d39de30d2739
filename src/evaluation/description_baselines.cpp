// fpfh_nn and vocabulary_tree: the paper's alternative methods on per-object
// sets of segment descriptions.

#include <pcl_shape_motif/evaluation/baselines.h>

#include "evaluation/error_support.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <utility>

namespace pcl
{
namespace shape_motif
{
namespace evaluation
{
namespace
{
using detail::fail;

constexpr int kDim = static_cast<int> (kDescriptionSize);
} // namespace

// ---------------------------------------------------------------- fpfh_nn

FpfhNN::FpfhNN (std::shared_ptr<const DescriptionPool> descriptions) : descriptions_ (std::move (descriptions)) {}

FpfhNN::~FpfhNN () = default;

bool
FpfhNN::train (const std::vector<std::size_t>& objects, const std::vector<std::size_t>& labels,
               std::size_t num_categories, std::string* error)
{
  train_.assign (num_categories, Eigen::MatrixXd ());
  train_sq_norms_.assign (num_categories, Eigen::VectorXd ());
  if (!descriptions_)
    return fail (error, "fpfh_nn: no description pool");
  if (objects.size () != labels.size ())
    return fail (error, "fpfh_nn: objects and labels differ in size");
  std::vector<std::size_t> count (num_categories, 0);
  for (std::size_t i = 0; i < objects.size (); ++i)
  {
    if (labels[i] >= num_categories || objects[i] >= descriptions_->size ())
      return fail (error, "fpfh_nn: object or label out of range");
    count[labels[i]] += (*descriptions_)[objects[i]].size ();
  }
  std::size_t total = 0;
  for (std::size_t c = 0; c < num_categories; ++c)
  {
    train_[c].resize (kDim, static_cast<Eigen::Index> (count[c]));
    total += count[c];
  }
  if (total == 0)
    return fail (error, "fpfh_nn: the training objects have no descriptions");
  std::vector<Eigen::Index> fill (num_categories, 0);
  for (std::size_t i = 0; i < objects.size (); ++i)
    for (const Description& d : (*descriptions_)[objects[i]])
      train_[labels[i]].col (fill[labels[i]]++) = d;
  for (std::size_t c = 0; c < num_categories; ++c)
    train_sq_norms_[c] = train_[c].colwise ().squaredNorm ().transpose ();
  return true;
}

bool
FpfhNN::score (std::size_t object, Eigen::VectorXd& scores)
{
  scores.resize (0);
  if (!descriptions_ || object >= descriptions_->size () || (*descriptions_)[object].empty () || train_.empty ())
    return false;
  const DescriptionSet& set = (*descriptions_)[object];
  Eigen::MatrixXd q (kDim, static_cast<Eigen::Index> (set.size ()));
  for (std::size_t i = 0; i < set.size (); ++i)
    q.col (static_cast<Eigen::Index> (i)) = set[i];
  const Eigen::VectorXd q_sq = q.colwise ().squaredNorm ().transpose ();
  scores =
      Eigen::VectorXd::Constant (static_cast<Eigen::Index> (train_.size ()), -std::numeric_limits<double>::infinity ());
  for (std::size_t c = 0; c < train_.size (); ++c)
  {
    if (train_[c].cols () == 0)
      continue;
    // |q - t|^2 = |q|^2 + |t|^2 - 2 q.t for all pairs in one product;
    // lazyProduct: Eigen's GEMM would spawn OpenMP threads for these small
    // products (slow on a busy machine) and the inner size is only 33.
    const Eigen::MatrixXd cross = train_[c].transpose ().lazyProduct (q);
    double sum = 0.0;
    for (Eigen::Index i = 0; i < cross.cols (); ++i)
    {
      const double best = (train_sq_norms_[c] - 2.0 * cross.col (i)).minCoeff () + q_sq[i];
      sum += std::sqrt (std::max (0.0, best));
    }
    scores[static_cast<Eigen::Index> (c)] = -sum / static_cast<double> (cross.cols ());
  }
  return true;
}

// -------------------------------------------------------- vocabulary tree

struct VocabularyTree::Impl
{
  struct Node
  {
    Description center;
    std::vector<int> children;
    double weight = 0.0;
  };
  std::vector<Node> nodes;
  std::size_t leaves = 0;
  /// Sparse, L1-normalized BoW vector per database object, sorted by node.
  std::vector<std::vector<std::pair<int, double>>> database;

  /// Node ids on the path of \a d from the root (root excluded).
  void
  path (const Description& d, std::vector<int>& out) const
  {
    out.clear ();
    int n = 0;
    while (!nodes[n].children.empty ())
    {
      int best = -1;
      double best_d = std::numeric_limits<double>::infinity ();
      for (int c : nodes[n].children)
      {
        const double dist = (nodes[c].center - d).squaredNorm ();
        if (dist < best_d)
        {
          best_d = dist;
          best = c;
        }
      }
      n = best;
      out.push_back (n);
    }
  }

  std::vector<std::pair<int, double>>
  bow (const DescriptionSet& set, bool weighted) const
  {
    std::vector<double> counts (nodes.size (), 0.0);
    std::vector<int> p;
    for (const Description& d : set)
    {
      path (d, p);
      for (int n : p)
        counts[n] += 1.0;
    }
    std::vector<std::pair<int, double>> v;
    double norm = 0.0;
    for (std::size_t n = 0; n < counts.size (); ++n)
      if (counts[n] > 0.0)
      {
        const double x = weighted ? counts[n] * nodes[n].weight : counts[n];
        v.emplace_back (static_cast<int> (n), x);
        norm += std::abs (x);
      }
    if (norm > 0.0)
      for (auto& e : v)
        e.second /= norm;
    return v;
  }
};

namespace
{
/// Uniform double in [0, 1) from a 64-bit engine (fixed across libraries).
double
uniform01 (std::mt19937_64& rng)
{
  return static_cast<double> (rng () >> 11) * (1.0 / 9007199254740992.0);
}

/// k-means++ + Lloyd on the columns \a idx of \a data; returns the centres of
/// the non-empty clusters and the members of each.
void
kmeans (const std::vector<const Description*>& data, const std::vector<int>& idx, int k, int max_iterations,
        std::mt19937_64& rng, std::vector<Description>& centers, std::vector<std::vector<int>>& members)
{
  const std::size_t n = idx.size ();
  centers.clear ();
  std::vector<double> d2 (n, std::numeric_limits<double>::infinity ());
  centers.push_back (*data[idx[static_cast<std::size_t> (rng () % n)]]);
  while (static_cast<int> (centers.size ()) < k)
  {
    double total = 0.0;
    for (std::size_t i = 0; i < n; ++i)
    {
      d2[i] = std::min (d2[i], (*data[idx[i]] - centers.back ()).squaredNorm ());
      total += d2[i];
    }
    if (!(total > 0.0))
      break; // all remaining points coincide with a centre
    double r = uniform01 (rng) * total;
    std::size_t pick = n - 1;
    for (std::size_t i = 0; i < n; ++i)
    {
      r -= d2[i];
      if (r < 0.0)
      {
        pick = i;
        break;
      }
    }
    centers.push_back (*data[idx[pick]]);
  }
  const std::size_t kk = centers.size ();
  std::vector<int> assign (n, -1);
  for (int it = 0; it < max_iterations; ++it)
  {
    bool changed = false;
    for (std::size_t i = 0; i < n; ++i)
    {
      int best = 0;
      double best_d = std::numeric_limits<double>::infinity ();
      for (std::size_t c = 0; c < kk; ++c)
      {
        const double dist = (*data[idx[i]] - centers[c]).squaredNorm ();
        if (dist < best_d)
        {
          best_d = dist;
          best = static_cast<int> (c);
        }
      }
      if (assign[i] != best)
      {
        assign[i] = best;
        changed = true;
      }
    }
    if (!changed)
      break;
    std::vector<Description> sums (kk, Description::Zero ());
    std::vector<std::size_t> cnt (kk, 0);
    for (std::size_t i = 0; i < n; ++i)
    {
      sums[assign[i]] += *data[idx[i]];
      ++cnt[assign[i]];
    }
    for (std::size_t c = 0; c < kk; ++c)
      if (cnt[c] > 0)
        centers[c] = sums[c] / static_cast<double> (cnt[c]);
  }
  std::vector<std::vector<int>> groups (kk);
  for (std::size_t i = 0; i < n; ++i)
    groups[assign[i]].push_back (idx[i]);
  std::vector<Description> kept;
  members.clear ();
  for (std::size_t c = 0; c < kk; ++c)
    if (!groups[c].empty ())
    {
      kept.push_back (centers[c]);
      members.push_back (std::move (groups[c]));
    }
  centers = std::move (kept);
}
} // namespace

VocabularyTree::VocabularyTree () : impl_ (new Impl) {}
VocabularyTree::~VocabularyTree () = default;
VocabularyTree::VocabularyTree (VocabularyTree&&) noexcept = default;
VocabularyTree&
VocabularyTree::operator= (VocabularyTree&&) noexcept = default;

std::size_t
VocabularyTree::getNumNodes () const
{
  return impl_->nodes.size ();
}

std::size_t
VocabularyTree::getNumLeaves () const
{
  return impl_->leaves;
}

bool
VocabularyTree::build (const std::vector<const DescriptionSet*>& database, const Parameters& p, std::string* error)
{
  impl_.reset (new Impl);
  if (p.branching < 2 || p.depth < 1 || p.max_iterations < 1)
    return fail (error, "VocabularyTree::build: needs branching >= 2, depth >= 1, max_iterations >= 1");
  std::vector<const Description*> data;
  for (const DescriptionSet* s : database)
    if (s)
      for (const Description& d : *s)
        if (d.allFinite ())
          data.push_back (&d);
  if (data.empty ())
    return fail (error, "VocabularyTree::build: no finite descriptions in the database");

  Impl& m = *impl_;
  std::mt19937_64 rng (p.seed);
  m.nodes.emplace_back ();
  Description mean = Description::Zero ();
  for (const Description* d : data)
    mean += *d;
  m.nodes[0].center = mean / static_cast<double> (data.size ());
  // Breadth-first so that node ids (and the generator's use) follow a fixed order.
  struct Pending
  {
    int node;
    int depth;
    std::vector<int> members;
  };
  std::vector<Pending> queue;
  std::vector<int> all (data.size ());
  for (std::size_t i = 0; i < all.size (); ++i)
    all[i] = static_cast<int> (i);
  queue.push_back ({0, 0, std::move (all)});
  for (std::size_t q = 0; q < queue.size (); ++q)
  {
    const int node = queue[q].node;
    const int depth = queue[q].depth;
    std::vector<int> members = std::move (queue[q].members);
    if (depth >= p.depth || static_cast<int> (members.size ()) < std::max (p.min_node_size, p.branching))
    {
      ++m.leaves;
      continue;
    }
    std::vector<Description> centers;
    std::vector<std::vector<int>> groups;
    kmeans (data, members, p.branching, p.max_iterations, rng, centers, groups);
    if (centers.size () < 2)
    {
      ++m.leaves;
      continue;
    }
    for (std::size_t c = 0; c < centers.size (); ++c)
    {
      const int child = static_cast<int> (m.nodes.size ());
      m.nodes.emplace_back ();
      m.nodes[child].center = centers[c];
      m.nodes[node].children.push_back (child);
      queue.push_back ({child, depth + 1, std::move (groups[c])});
    }
  }

  // idf weights w_i = ln(N / N_i) over the database objects.
  std::vector<std::size_t> n_i (m.nodes.size (), 0);
  std::vector<int> path;
  std::size_t n_objects = 0;
  for (const DescriptionSet* s : database)
  {
    if (!s || s->empty ())
      continue;
    ++n_objects;
    std::vector<char> seen (m.nodes.size (), 0);
    for (const Description& d : *s)
    {
      m.path (d, path);
      for (int n : path)
        seen[n] = 1;
    }
    for (std::size_t n = 0; n < seen.size (); ++n)
      n_i[n] += seen[n];
  }
  for (std::size_t n = 0; n < m.nodes.size (); ++n)
    m.nodes[n].weight = n_i[n] > 0 ? std::log (static_cast<double> (n_objects) / static_cast<double> (n_i[n])) : 0.0;
  m.database.reserve (database.size ());
  for (const DescriptionSet* s : database)
    m.database.push_back (s ? m.bow (*s, true) : std::vector<std::pair<int, double>> ());
  return true;
}

bool
VocabularyTree::queryDistances (const DescriptionSet& query, std::vector<double>& distances) const
{
  distances.clear ();
  const Impl& m = *impl_;
  if (query.empty () || m.nodes.empty ())
    return false;
  const auto q = m.bow (query, true);
  distances.reserve (m.database.size ());
  for (const auto& d : m.database)
  {
    // Sparse L1 of the difference by merging the sorted vectors.
    double sum = 0.0;
    std::size_t i = 0, j = 0;
    while (i < q.size () || j < d.size ())
    {
      if (j >= d.size () || (i < q.size () && q[i].first < d[j].first))
        sum += std::abs (q[i++].second);
      else if (i >= q.size () || d[j].first < q[i].first)
        sum += std::abs (d[j++].second);
      else
        sum += std::abs (q[i++].second - d[j++].second);
    }
    distances.push_back (sum);
  }
  return true;
}

VocabularyTreeMethod::VocabularyTreeMethod (std::shared_ptr<const DescriptionPool> descriptions,
                                            const VocabularyTree::Parameters& parameters)
    : descriptions_ (std::move (descriptions)), parameters_ (parameters)
{}

bool
VocabularyTreeMethod::train (const std::vector<std::size_t>& objects, const std::vector<std::size_t>& labels,
                             std::size_t num_categories, std::string* error)
{
  train_labels_.clear ();
  train_empty_.clear ();
  num_categories_ = num_categories;
  if (!descriptions_)
    return fail (error, "vocabulary_tree: no description pool");
  if (objects.size () != labels.size ())
    return fail (error, "vocabulary_tree: objects and labels differ in size");
  std::vector<const DescriptionSet*> db;
  for (std::size_t i = 0; i < objects.size (); ++i)
  {
    if (objects[i] >= descriptions_->size () || labels[i] >= num_categories)
      return fail (error, "vocabulary_tree: object or label out of range");
    db.push_back (&(*descriptions_)[objects[i]]);
    train_empty_.push_back (db.back ()->empty () ? 1 : 0);
  }
  std::string problem;
  if (!tree_.build (db, parameters_, &problem))
    return fail (error, "vocabulary_tree: " + problem);
  train_labels_ = labels;
  return true;
}

bool
VocabularyTreeMethod::score (std::size_t object, Eigen::VectorXd& scores)
{
  scores.resize (0);
  if (!descriptions_ || object >= descriptions_->size () || train_labels_.empty ())
    return false;
  std::vector<double> dist;
  if (!tree_.queryDistances ((*descriptions_)[object], dist))
    return false;
  scores = Eigen::VectorXd::Constant (static_cast<Eigen::Index> (num_categories_),
                                      -std::numeric_limits<double>::infinity ());
  for (std::size_t i = 0; i < dist.size (); ++i)
  {
    // A training object without descriptions is not a neighbour of anything.
    if (train_empty_[i])
      continue;
    auto& s = scores[static_cast<Eigen::Index> (train_labels_[i])];
    s = std::max (s, -dist[i]);
  }
  return true;
}

} // namespace evaluation
} // namespace shape_motif
} // namespace pcl
