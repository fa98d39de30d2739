#include <pcl_shape_motif/segment_refinement.h>
#include <pcl_shape_motif/impl/segment_refinement.hpp>

#include "segmentation/segment_refinement.h"

#include <pcl/common/point_tests.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <map>
#include <set>
#include <tuple>

namespace pcl
{
namespace shape_motif
{
const char*
refinementModeName (RefinementMode mode)
{
  switch (mode)
  {
  case RefinementMode::BORDER_NORMALS:
    return "border";
  case RefinementMode::SEGMENT_NORMALS:
    return "segment";
  case RefinementMode::GUARDED_BORDER_NORMALS:
    return "guarded";
  }
  return "unknown";
}

bool
validateRefinementParameters (const RefinementParameters& params, std::string* why)
{
  char text[128];
  text[0] = '\0';
  if (std::string (refinementModeName (params.mode)) == "unknown")
    std::snprintf (text, sizeof text, "mode %d is not a refinement mode", static_cast<int> (params.mode));
  else if (!(params.merge_threshold >= 0.0 && params.merge_threshold <= 1.0))
    std::snprintf (text, sizeof text, "merge_threshold %g is outside [0, 1]", params.merge_threshold);
  else if (!(params.curvature_threshold >= 0.f))
    std::snprintf (text, sizeof text, "curvature_threshold %g is not >= 0",
                   static_cast<double> (params.curvature_threshold));
  else if (!(params.min_flat_border_share >= 0.0 && params.min_flat_border_share <= 1.0))
    std::snprintf (text, sizeof text, "min_flat_border_share %g is outside [0, 1]", params.min_flat_border_share);
  else if (!(params.min_face_alignment >= 0.0 && params.min_face_alignment <= 1.0))
    std::snprintf (text, sizeof text, "min_face_alignment %g is outside [0, 1]", params.min_face_alignment);
  else if (!(params.face_planarity >= 0.0 && params.face_planarity <= 1.0))
    std::snprintf (text, sizeof text, "face_planarity %g is outside [0, 1]", params.face_planarity);
  else if (!(params.curvature_noise_factor >= 0.0 && params.curvature_noise_factor <= 1e3))
    std::snprintf (text, sizeof text, "curvature_noise_factor %g is outside [0, 1000]", params.curvature_noise_factor);
  else if (!(params.curvature_noise_quantile >= 0.0 && params.curvature_noise_quantile <= 1.0))
    std::snprintf (text, sizeof text, "curvature_noise_quantile %g is outside [0, 1]", params.curvature_noise_quantile);
  if (why)
    *why = text;
  return text[0] == '\0';
}

namespace internal
{
namespace
{
/// Normal sums over all finite normals and over the "flat" ones (with the
/// flat normals' scatter, sum n n^T, for the face guard).
struct NormalSum
{
  Eigen::Vector3d all = Eigen::Vector3d::Zero ();
  Eigen::Vector3d flat = Eigen::Vector3d::Zero ();
  Eigen::Matrix3d flat_scatter = Eigen::Matrix3d::Zero ();
  std::size_t n_all = 0;
  std::size_t n_flat = 0;

  NormalSum&
  operator+= (const NormalSum& o)
  {
    all += o.all;
    flat += o.flat;
    flat_scatter += o.flat_scatter;
    n_all += o.n_all;
    n_flat += o.n_flat;
    return *this;
  }
};

struct Side
{
  pcl::Indices points;
  NormalSum sum;
};

/// Edge between segments key.first < key.second; side[0] belongs to key.first.
using Key = std::pair<std::uint32_t, std::uint32_t>;
/// Position in Gamma: (smaller size, larger size, lower id, higher id).
using Order = std::tuple<std::size_t, std::size_t, std::uint32_t, std::uint32_t>;

struct Edge
{
  Side side[2];
  /// Order under which the edge sits in the candidate set (if it does).
  Order order;
  bool candidate = false;
};

inline Key
makeKey (std::uint32_t a, std::uint32_t b)
{
  return a < b ? Key (a, b) : Key (b, a);
}

class Refiner
{
public:
  Refiner (const pcl::PointCloud<pcl::Normal>& normals, const RefinementParameters& params, float flat_threshold)
      : normals_ (normals), params_ (params), finite_ (normals.size (), 0), flat_ (normals.size (), 0)
  {
    for (std::size_t i = 0; i < normals.size (); ++i)
    {
      const auto& n = normals[i];
      finite_[i] = pcl::isNormalFinite (n);
      flat_[i] = finite_[i] && std::isfinite (n.curvature) && n.curvature <= flat_threshold;
    }
  }

  NormalSum
  accumulate (const pcl::Indices& pts) const
  {
    NormalSum s;
    for (const auto i : pts)
    {
      if (!finite_[i])
        continue;
      const Eigen::Vector3d n (normals_[i].normal_x, normals_[i].normal_y, normals_[i].normal_z);
      s.all += n;
      ++s.n_all;
      if (flat_[i])
      {
        s.flat += n;
        s.flat_scatter += n * n.transpose ();
        ++s.n_flat;
      }
    }
    return s;
  }

  void
  load (const SegmentGraph& g)
  {
    const std::size_t n = g.size ();
    points_.resize (n);
    sums_.resize (n);
    alive_.assign (n, 1);
    nbrs_.assign (n, {});
    for (std::uint32_t s = 0; s < n; ++s)
    {
      points_[s] = g.segment (s);
      std::sort (points_[s].begin (), points_[s].end ());
      sums_[s] = accumulate (points_[s]);
    }
    for (auto [it, end] = boost::edges (g.graph ()); it != end; ++it)
    {
      auto a = static_cast<std::uint32_t> (boost::source (*it, g.graph ()));
      auto b = static_cast<std::uint32_t> (boost::target (*it, g.graph ()));
      const SegmentEdge& e = g.graph ()[*it];
      // border_u is the side of min(a, b).
      Edge edge;
      edge.side[0].points = e.border_u;
      edge.side[1].points = e.border_v;
      for (auto& side : edge.side)
      {
        std::sort (side.points.begin (), side.points.end ());
        side.sum = accumulate (side.points);
      }
      edges_[makeKey (a, b)] = std::move (edge);
      nbrs_[a].insert (b);
      nbrs_[b].insert (a);
    }
  }

  /// mu of segment s on its side of an edge (see RefinementMode).
  Eigen::Vector3d
  mu (std::uint32_t s, const Side& side) const
  {
    switch (params_.mode)
    {
    case RefinementMode::BORDER_NORMALS:
      return side.sum.n_all > 0 ? side.sum.all : sums_[s].all;
    case RefinementMode::SEGMENT_NORMALS:
      return sums_[s].all;
    case RefinementMode::GUARDED_BORDER_NORMALS:
    default:
      // A border mean needs enough flat points to stand for its face.
      if (side.sum.n_flat >= minFlat (side.sum.n_all))
        return side.sum.flat;
      return sums_[s].n_flat > 0 ? sums_[s].flat : sums_[s].all;
    }
  }

  /// The fewest flat points a border region of \a n points needs.
  std::size_t
  minFlat (std::size_t n) const
  {
    const auto share = static_cast<std::size_t> (std::ceil (params_.min_flat_border_share * static_cast<double> (n)));
    return std::max<std::size_t> ({1, params_.min_flat_border_points, share});
  }

  double
  sigma (const Key& k, const Edge& e) const
  {
    const Eigen::Vector3d a = mu (k.first, e.side[0]);
    const Eigen::Vector3d b = mu (k.second, e.side[1]);
    const double na = a.norm (), nb = b.norm ();
    double c = 0.0; // undefined mean normal: treat as perpendicular
    if (na > 1e-12 && nb > 1e-12)
      c = std::max (-1.0, std::min (1.0, a.dot (b) / (na * nb)));
    return 0.5 * (1.0 - c);
  }

  /// Merges segment g into segment k and moves g's borders onto k.
  void
  uncandidate (Edge& e)
  {
    if (e.candidate)
      candidates_.erase (e.order);
    e.candidate = false;
  }

  /// Whether segment s is a plane face for the face guard.
  bool
  isFace (std::uint32_t s) const
  {
    const NormalSum& x = sums_[s];
    return x.n_flat > 0 && x.n_flat >= params_.min_face_points &&
           x.flat.norm () >= params_.face_planarity * static_cast<double> (x.n_flat);
  }

  /// Mean squared cosine between face f's normal and the flat normals of s.
  double
  alignment (std::uint32_t f, std::uint32_t s) const
  {
    const Eigen::Vector3d n = sums_[f].flat.normalized ();
    return n.dot (sums_[s].flat_scatter * n) / static_cast<double> (sums_[s].n_flat);
  }

  /// The face guard: a plane face merges only with a segment among whose
  /// flat normals its own normal lies, so that no chain of border steps
  /// joins a face to a surface turned away from it (a lid to its side).
  bool
  faceGuardBlocks (const Key& k) const
  {
    if (params_.mode != RefinementMode::GUARDED_BORDER_NORMALS || !(params_.min_face_alignment > 0.0))
      return false;
    const std::size_t least = std::max<std::size_t> (1, params_.min_flat_border_points);
    if (sums_[k.first].n_flat < least || sums_[k.second].n_flat < least)
      return false;
    return (isFace (k.first) && alignment (k.first, k.second) < params_.min_face_alignment) ||
           (isFace (k.second) && alignment (k.second, k.first) < params_.min_face_alignment);
  }

  /// Re-derives the edge's place in Gamma and whether it passes theta (and
  /// the face guard).
  void
  evaluate (const Key& key, Edge& e)
  {
    uncandidate (e);
    const std::size_t sa = points_[key.first].size (), sb = points_[key.second].size ();
    e.order = Order (std::min (sa, sb), std::max (sa, sb), key.first, key.second);
    if (sigma (key, e) < params_.merge_threshold && !faceGuardBlocks (key))
    {
      candidates_.insert (e.order);
      e.candidate = true;
    }
  }

  void
  merge (std::uint32_t k, std::uint32_t g)
  {
    for (const std::uint32_t c : nbrs_[k])
      uncandidate (edges_.at (makeKey (k, c)));
    for (const std::uint32_t c : nbrs_[g])
      uncandidate (edges_.at (makeKey (g, c)));
    edges_.erase (makeKey (k, g));
    nbrs_[k].erase (g);
    nbrs_[g].erase (k);
    for (const std::uint32_t c : nbrs_[g])
    {
      auto it_gc = edges_.find (makeKey (g, c));
      Side& side_g = it_gc->second.side[g < c ? 0 : 1];
      Side& side_cg = it_gc->second.side[g < c ? 1 : 0];
      auto it_kc = edges_.find (makeKey (k, c));
      if (it_kc != edges_.end ())
      {
        Side& side_k = it_kc->second.side[k < c ? 0 : 1];
        Side& side_ck = it_kc->second.side[k < c ? 1 : 0];
        // k's and g's points are disjoint: a sorted merge, sums add up.
        pcl::Indices merged;
        merged.reserve (side_k.points.size () + side_g.points.size ());
        std::merge (side_k.points.begin (), side_k.points.end (), side_g.points.begin (), side_g.points.end (),
                    std::back_inserter (merged));
        side_k.points.swap (merged);
        side_k.sum += side_g.sum;
        // c's points near k and near g may overlap: union, sum of the union.
        pcl::Indices united;
        united.reserve (side_ck.points.size () + side_cg.points.size ());
        std::set_union (side_ck.points.begin (), side_ck.points.end (), side_cg.points.begin (), side_cg.points.end (),
                        std::back_inserter (united));
        if (united.size () != side_ck.points.size () + side_cg.points.size ())
          side_ck.sum = accumulate (united);
        else
          side_ck.sum += side_cg.sum;
        side_ck.points.swap (united);
      }
      else
      {
        Edge e;
        e.side[k < c ? 0 : 1] = std::move (side_g);
        e.side[k < c ? 1 : 0] = std::move (side_cg);
        edges_.emplace (makeKey (k, c), std::move (e));
        nbrs_[k].insert (c);
        nbrs_[c].insert (k);
      }
      edges_.erase (it_gc);
      nbrs_[c].erase (g);
    }
    nbrs_[g].clear ();
    pcl::Indices merged;
    merged.reserve (points_[k].size () + points_[g].size ());
    std::merge (points_[k].begin (), points_[k].end (), points_[g].begin (), points_[g].end (),
                std::back_inserter (merged));
    points_[k].swap (merged);
    points_[g].clear ();
    sums_[k] += sums_[g];
    alive_[g] = 0;
    // Only edges at k changed size, borders or mean normals; all others keep
    // their place in Gamma and their verdict.
    for (const std::uint32_t c : nbrs_[k])
    {
      const Key key = makeKey (k, c);
      evaluate (key, edges_.at (key));
    }
  }

  /// Alg. 1. Walking Gamma (edges ascending by the smaller segment's size)
  /// from the start after every merge and taking the first edge with
  /// sigma < theta is the same as taking the smallest element of the set of
  /// passing edges in Gamma's order; a merge only changes the edges at the
  /// merged segment, so only those are re-evaluated.
  std::size_t
  run ()
  {
    candidates_.clear ();
    for (auto& kv : edges_)
      evaluate (kv.first, kv.second);
    std::size_t merges = 0;
    while (!candidates_.empty ())
    {
      const auto [smin, smax, a, b] = *candidates_.begin ();
      (void)smin;
      (void)smax;
      // The larger segment survives (ties: the lower id).
      const bool a_keeps = points_[a].size () >= points_[b].size ();
      merge (a_keeps ? a : b, a_keeps ? b : a);
      ++merges;
    }
    return merges;
  }

  void
  write (SegmentGraph& out) const
  {
    out.clear ();
    std::vector<std::uint32_t> live;
    for (std::uint32_t s = 0; s < alive_.size (); ++s)
      if (alive_[s] && !points_[s].empty ())
        live.push_back (s);
    std::sort (live.begin (), live.end (),
               [this] (std::uint32_t a, std::uint32_t b) { return points_[a].front () < points_[b].front (); });
    std::vector<std::uint32_t> new_id (alive_.size (), 0);
    for (std::uint32_t i = 0; i < live.size (); ++i)
    {
      new_id[live[i]] = i;
      out.addSegment (points_[live[i]]);
    }
    for (const auto& kv : edges_)
      out.addEdge (new_id[kv.first.first], new_id[kv.first.second], kv.second.side[0].points, kv.second.side[1].points);
  }

private:
  const pcl::PointCloud<pcl::Normal>& normals_;
  RefinementParameters params_;
  std::vector<char> finite_;
  std::vector<char> flat_;
  std::vector<pcl::Indices> points_;
  std::vector<NormalSum> sums_;
  std::vector<char> alive_;
  std::vector<std::set<std::uint32_t>> nbrs_;
  std::map<Key, Edge> edges_;
  std::set<Order> candidates_;
};
} // namespace

float
flatCurvatureThreshold (const pcl::PointCloud<pcl::Normal>& normals, const SegmentGraph& graph,
                        const RefinementParameters& params)
{
  if (!(params.curvature_noise_factor > 0.0))
    return params.curvature_threshold;
  std::vector<float> curvatures;
  for (std::uint32_t s = 0; s < graph.size (); ++s)
    for (const auto i : graph.segment (s))
    {
      const auto& n = normals[static_cast<std::size_t> (i)];
      if (pcl::isNormalFinite (n) && std::isfinite (n.curvature))
        curvatures.push_back (n.curvature);
    }
  if (curvatures.empty ())
    return params.curvature_threshold;
  const double q = std::clamp (params.curvature_noise_quantile, 0.0, 1.0);
  const auto k = static_cast<std::ptrdiff_t> (q * static_cast<double> (curvatures.size () - 1));
  std::nth_element (curvatures.begin (), curvatures.begin () + k, curvatures.end ());
  const double relative =
      params.curvature_noise_factor * static_cast<double> (curvatures[static_cast<std::size_t> (k)]);
  return std::max (params.curvature_threshold, static_cast<float> (relative));
}
} // namespace internal

bool
refineSegmentGraph (const pcl::PointCloud<pcl::Normal>& normals, const SegmentGraph& input,
                    const RefinementParameters& params, SegmentGraph& output, std::size_t* merges)
{
  output.clear ();
  if (merges)
    *merges = 0;
  if (input.empty ())
  {
    PCL_ERROR ("[pcl::shape_motif::refineSegmentGraph] Segment graph is empty.\n");
    return false;
  }
  std::string why;
  if (!validateRefinementParameters (params, &why))
  {
    PCL_ERROR ("[pcl::shape_motif::refineSegmentGraph] Invalid parameters: %s.\n", why.c_str ());
    return false;
  }
  auto in_range = [&normals] (const pcl::Indices& v) {
    return std::all_of (v.begin (), v.end (), [&normals] (pcl::index_t i) {
      return i >= 0 && static_cast<std::size_t> (i) < normals.size ();
    });
  };
  for (std::uint32_t s = 0; s < input.size (); ++s)
    if (!in_range (input.segment (s)))
    {
      PCL_ERROR ("[pcl::shape_motif::refineSegmentGraph] Segment %u has an index outside the %zu normals.\n", s,
                 normals.size ());
      return false;
    }
  for (auto [it, end] = boost::edges (input.graph ()); it != end; ++it)
    if (!in_range (input.graph ()[*it].border_u) || !in_range (input.graph ()[*it].border_v))
    {
      PCL_ERROR ("[pcl::shape_motif::refineSegmentGraph] A border region has an index outside the normals.\n");
      return false;
    }
  // Segments must be disjoint and every border point must lie in its own segment.
  std::vector<std::int64_t> owner (normals.size (), -1);
  for (std::uint32_t s = 0; s < input.size (); ++s)
    for (const auto i : input.segment (s))
    {
      if (owner[i] != -1)
      {
        PCL_ERROR ("[pcl::shape_motif::refineSegmentGraph] Point %d is in segments %ld and %u.\n", static_cast<int> (i),
                   static_cast<long> (owner[i]), s);
        return false;
      }
      owner[i] = s;
    }
  for (auto [it, end] = boost::edges (input.graph ()); it != end; ++it)
  {
    const auto a =
        static_cast<std::int64_t> (std::min (boost::source (*it, input.graph ()), boost::target (*it, input.graph ())));
    const auto b =
        static_cast<std::int64_t> (std::max (boost::source (*it, input.graph ()), boost::target (*it, input.graph ())));
    const auto& e = input.graph ()[*it];
    const bool ok_u =
        std::all_of (e.border_u.begin (), e.border_u.end (), [&] (pcl::index_t i) { return owner[i] == a; });
    const bool ok_v =
        std::all_of (e.border_v.begin (), e.border_v.end (), [&] (pcl::index_t i) { return owner[i] == b; });
    if (!ok_u || !ok_v)
    {
      PCL_ERROR (
          "[pcl::shape_motif::refineSegmentGraph] Border region of edge %ld-%ld holds points of other segments.\n",
          static_cast<long> (a), static_cast<long> (b));
      return false;
    }
  }
  bool any_finite = false;
  for (std::uint32_t s = 0; s < input.size () && !any_finite; ++s)
    for (const auto i : input.segment (s))
      if (pcl::isNormalFinite (normals[i]))
      {
        any_finite = true;
        break;
      }
  if (!any_finite)
  {
    PCL_ERROR ("[pcl::shape_motif::refineSegmentGraph] No segment point has a finite normal.\n");
    return false;
  }
  internal::Refiner refiner (normals, params, internal::flatCurvatureThreshold (normals, input, params));
  refiner.load (input);
  const std::size_t m = refiner.run ();
  refiner.write (output);
  if (merges)
    *merges = m;
  return true;
}
} // namespace shape_motif
} // namespace pcl

#ifndef PCL_NO_PRECOMPILE
#include <pcl_shape_motif/point_types.h>

#include <pcl/impl/instantiate.hpp>
PCL_INSTANTIATE_PRODUCT (SegmentRefinement, (PCL_SHAPE_MOTIF_POINT_TYPES)(PCL_SHAPE_MOTIF_NORMAL_TYPES))
#endif
