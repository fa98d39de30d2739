#include <pcl_shape_motif/evaluation/scene_score.h>

#include <map>

namespace pcl
{
namespace shape_motif
{
namespace evaluation
{
SceneScore
scoreSceneCandidates (const std::vector<std::uint32_t>& labels, const std::vector<pcl::PointIndices>& candidates)
{
  SceneScore score;
  score.candidates = candidates.size ();
  std::map<std::uint32_t, std::size_t> object_points;
  for (const auto l : labels)
    if (const auto id = mosdObjectId (l))
      ++object_points[id];
  // overlap[c][object]: points of the object in candidate c.
  std::vector<std::map<std::uint32_t, std::size_t>> overlap (candidates.size ());
  for (std::size_t c = 0; c < candidates.size (); ++c)
    for (const auto i : candidates[c].indices)
      if (i >= 0 && static_cast<std::size_t> (i) < labels.size ())
        if (const auto id = mosdObjectId (labels[static_cast<std::size_t> (i)]))
          ++overlap[c][id];
  // Candidates holding half of two or more objects.
  std::vector<char> merging (candidates.size (), 0);
  for (std::size_t c = 0; c < candidates.size (); ++c)
  {
    std::size_t halves = 0;
    for (const auto& [id, n] : overlap[c])
      halves += 2 * n >= object_points[id];
    merging[c] = halves >= 2;
    score.merged_candidates += merging[c];
  }
  for (const auto& [id, points] : object_points)
  {
    SceneObjectScore o;
    o.object = id;
    o.points = points;
    std::size_t big_shares = 0;
    for (std::size_t c = 0; c < candidates.size (); ++c)
    {
      const auto it = overlap[c].find (id);
      if (it == overlap[c].end ())
        continue;
      const double inter = static_cast<double> (it->second);
      const double iou = inter / (static_cast<double> (points + candidates[c].indices.size ()) - inter);
      if (iou > o.iou)
        o.iou = iou;
      if (iou >= 0.5)
        o.candidate = static_cast<int> (c);
      big_shares += 5 * it->second >= points;
      o.under_segmented = o.under_segmented || (2 * it->second >= points && merging[c]);
    }
    o.over_segmented = big_shares >= 2;
    score.objects.push_back (o);
  }
  return score;
}
} // namespace evaluation
} // namespace shape_motif
} // namespace pcl
