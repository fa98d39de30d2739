// Measurement (not a test): descriptor cost per object and the separability
// of the resulting words for a few normal / FPFH radii, on the mOSD learn box
// and can objects segmented by region growing.
//
//   measure_segment_descriptions [MOSD_LEARN_DIR] [--quick] [--default-only]
//
// Prints, per radius pair: median compute() time per object with 1 and 2
// threads, and the purity of dictionary words at levels 1..3 w.r.t. the
// category (box/can) and w.r.t. a geometric planar/curved label; for the
// default radii also the level-1..3 category distributions and what the
// literal mode (FPFH recomputed per union) costs.

#include <pcl_shape_motif/hierarchical_dictionary.h>
#include <pcl_shape_motif/segment_description.h>

#include "description/mosd_objects.h"

#include <pcl/common/time.h> // pcl::StopWatch
#include <pcl/console/print.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

using namespace pcl::shape_motif;

namespace
{
double
median (std::vector<double> v)
{
  if (v.empty ())
    return 0.0;
  std::sort (v.begin (), v.end ());
  const std::size_t n = v.size ();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Purity of the words of level f: sum over words of the majority count / total.
double
purity (const std::vector<std::vector<std::size_t>>& level)
{
  std::size_t total = 0, major = 0;
  for (const auto& w : level)
  {
    std::size_t m = 0;
    for (const auto c : w)
    {
      total += c;
      m = std::max (m, c);
    }
    major += m;
  }
  return total ? static_cast<double> (major) / static_cast<double> (total) : 0.0;
}

/// Balanced accuracy of the words of a level: each word votes for the class
/// with the largest share of that class's members; mean per-class recall.
/// Chance level is 1/K for two words.
double
balanced (const std::vector<std::vector<std::size_t>>& level)
{
  if (level.empty ())
    return 0.0;
  const std::size_t k = level[0].size ();
  std::vector<double> total (k, 0.0), hit (k, 0.0);
  for (const auto& w : level)
    for (std::size_t c = 0; c < k; ++c)
      total[c] += static_cast<double> (w[c]);
  for (const auto& w : level)
  {
    std::size_t best = 0;
    for (std::size_t c = 1; c < k; ++c)
      if (total[c] > 0 && (total[best] == 0 || w[c] / total[c] > w[best] / total[best]))
        best = c;
    hit[best] += static_cast<double> (w[best]);
  }
  double sum = 0.0;
  std::size_t classes = 0;
  for (std::size_t c = 0; c < k; ++c)
    if (total[c] > 0)
    {
      sum += hit[c] / total[c];
      ++classes;
    }
  return classes ? sum / static_cast<double> (classes) : 0.0;
}

double
cpuMs ()
{
  timespec t;
  clock_gettime (CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double> (t.tv_sec) * 1e3 + static_cast<double> (t.tv_nsec) * 1e-6;
}

double
majorityFraction (const std::vector<std::uint32_t>& labels, std::size_t k)
{
  std::vector<std::size_t> c (k, 0);
  for (const auto l : labels)
    ++c[l];
  return labels.empty ()
             ? 0.0
             : static_cast<double> (*std::max_element (c.begin (), c.end ())) / static_cast<double> (labels.size ());
}

void
printDistribution (const char* title, const std::vector<std::vector<std::vector<std::size_t>>>& dist,
                   const char* const* names)
{
  std::printf ("%s\n", title);
  for (std::size_t f = 0; f < dist.size (); ++f)
  {
    std::printf ("  level %zu:", f + 1);
    for (const auto& w : dist[f])
    {
      std::printf (" [");
      for (std::size_t c = 0; c < w.size (); ++c)
        std::printf ("%s%s %zu", c ? ", " : "", names[c], w[c]);
      std::printf ("]");
    }
    std::printf ("\n");
  }
}
} // namespace

int
main (int argc, char** argv)
{
  std::string dir = PCL_SHAPE_MOTIF_MOSD_DEFAULT_DIR;
  bool quick = false, default_only = false;
  for (int i = 1; i < argc; ++i)
  {
    if (std::strcmp (argv[i], "--quick") == 0)
      quick = true;
    else if (std::strcmp (argv[i], "--default-only") == 0)
      default_only = true;
    else
      dir = argv[i];
  }
  pcl::console::setVerbosityLevel (pcl::console::L_ERROR);
  std::vector<int> scenes;
  for (int s = 0; s <= 44; s += quick ? 4 : 1)
    scenes.push_back (s);
  const pcl::StopWatch load_watch;
  const auto objects = test::loadMosdObjects (dir, scenes);
  if (objects.empty ())
  {
    std::fprintf (stderr, "no mOSD objects found in '%s'\n", dir.c_str ());
    return 2;
  }
  std::size_t n_seg = 0, n_pts = 0;
  std::vector<double> seg_per_obj, pts_per_obj;
  for (const auto& o : objects)
  {
    n_seg += o.graph->size ();
    n_pts += o.cloud->size ();
    seg_per_obj.push_back (static_cast<double> (o.graph->size ()));
    pts_per_obj.push_back (static_cast<double> (o.cloud->size ()));
  }
  std::printf ("%zu objects (box/can learn scenes, 5 mm voxels, region growing), %zu segments, median %.0f "
               "segments and %.0f points per object; load+segment %.1f s\n",
               objects.size (), n_seg, median (seg_per_obj), median (pts_per_obj), load_watch.getTime () / 1000.0);

  // Geometric label of each segment, independent of the radii.
  std::vector<std::vector<bool>> planar (objects.size ());
  for (std::size_t o = 0; o < objects.size (); ++o)
    for (std::uint32_t s = 0; s < objects[o].graph->size (); ++s)
      planar[o].push_back (test::isPlanarSegment (*objects[o].cloud, objects[o].graph->segment (s)));

  struct Radii
  {
    double normal, fpfh;
  };
  std::vector<Radii> radii = {{0.01, 0.02}, {0.015, 0.02}, {0.015, 0.03}, {0.015, 0.04}, {0.02, 0.04}};
  if (default_only)
    radii = {{SegmentDescriptionEstimation<pcl::PointXYZ>::kDefaultNormalRadius,
              SegmentDescriptionEstimation<pcl::PointXYZ>::kDefaultFPFHRadius}};
  const char* cat_names[] = {"box", "can"};
  const char* geo_names[] = {"planar", "curved"};
  std::printf ("\n| normal r | FPFH r | ms/object 1 thr, CPU (median) | 1 thr wall | 2 thr wall | undescribed segs | "
               "purity cat L1 L2 L3 | balanced acc cat L1 | purity planar/curved L1 L2 L3 | balanced acc planar/curved "
               "L1 |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& r : radii)
  {
    std::vector<double> t1, t2, c1;
    std::vector<Description> descriptions;
    std::vector<std::uint32_t> cat, geo;
    std::size_t undescribed = 0;
    std::vector<ObjectGraph> graphs (objects.size ());
    for (std::size_t o = 0; o < objects.size (); ++o)
    {
      SegmentDescriptionEstimation<pcl::PointXYZ> est;
      est.setInputCloud (objects[o].cloud);
      est.setSegmentGraph (objects[o].graph);
      est.setNormalRadius (r.normal);
      est.setFPFHRadius (r.fpfh);
      est.setNumberOfThreads (2);
      pcl::StopWatch watch;
      est.compute (graphs[o]);
      t2.push_back (watch.getTime ());
      est.setNumberOfThreads (1);
      watch.reset ();
      const double cpu0 = cpuMs ();
      est.compute (graphs[o]);
      c1.push_back (cpuMs () - cpu0);
      t1.push_back (watch.getTime ());
      undescribed += est.getUndescribedSegments ().size ();
      for (std::uint32_t s = 0; s < graphs[o].size (); ++s)
      {
        Description d;
        if (!graphs[o].describe ({s}, d))
          continue;
        descriptions.push_back (d);
        cat.push_back (objects[o].category);
        geo.push_back (planar[o][s] ? 0u : 1u);
      }
    }
    HierarchicalDictionary dict;
    dict.train (descriptions);
    const auto dc = dict.categoryDistribution (descriptions, cat, 2);
    const auto dg = dict.categoryDistribution (descriptions, geo, 2);
    std::printf ("| %.1f cm | %.1f cm | %.1f | %.1f | %.1f | %zu | %.3f %.3f %.3f | %.3f | %.3f %.3f %.3f | %.3f |\n",
                 r.normal * 100, r.fpfh * 100, median (c1), median (t1), median (t2), undescribed, purity (dc[0]),
                 purity (dc[1]), purity (dc[2]), balanced (dc[0]), purity (dg[0]), purity (dg[1]), purity (dg[2]),
                 balanced (dg[0]));
    std::fflush (stdout);
    if (r.normal == SegmentDescriptionEstimation<pcl::PointXYZ>::kDefaultNormalRadius &&
        r.fpfh == SegmentDescriptionEstimation<pcl::PointXYZ>::kDefaultFPFHRadius)
    {
      std::printf ("\n  default radii: %zu described segments, chance (majority) cat %.3f, planar/curved %.3f\n",
                   descriptions.size (), majorityFraction (cat, 2), majorityFraction (geo, 2));
      printDistribution ("  category distribution (segments per word):", dc, cat_names);
      printDistribution ("  planar/curved distribution:", dg, geo_names);
      dict.setWordAssignment (HierarchicalDictionary::WordAssignment::TREE_DESCENT);
      const auto dt = dict.categoryDistribution (descriptions, cat, 2);
      const auto dtg = dict.categoryDistribution (descriptions, geo, 2);
      std::printf ("  tree descent: purity cat L1 L2 L3 %.3f %.3f %.3f, planar/curved %.3f %.3f %.3f\n", purity (dt[0]),
                   purity (dt[1]), purity (dt[2]), purity (dtg[0]), purity (dtg[1]), purity (dtg[2]));
      HierarchicalDictionary single;
      single.setNumberOfRestarts (1);
      const pcl::StopWatch train_watch;
      single.train (descriptions);
      const double ms_single = train_watch.getTime ();
      const auto ds = single.categoryDistribution (descriptions, cat, 2);
      const auto dsg = single.categoryDistribution (descriptions, geo, 2);
      std::printf ("  1 k-means run per split (instead of %u): purity cat L1 L2 L3 %.3f %.3f %.3f, balanced L1 "
                   "%.3f; planar/curved %.3f %.3f %.3f, balanced L1 %.3f; train %.1f ms\n",
                   HierarchicalDictionary::kDefaultRestarts, purity (ds[0]), purity (ds[1]), purity (ds[2]),
                   balanced (ds[0]), purity (dsg[0]), purity (dsg[1]), purity (dsg[2]), balanced (dsg[0]), ms_single);
      const pcl::StopWatch train10_watch;
      dict.train (descriptions);
      std::printf ("  train %zu descriptions x 7 levels, %u runs per split: %.1f ms\n", descriptions.size (),
                   HierarchicalDictionary::kDefaultRestarts, train10_watch.getTime ());

      // Literal mode vs sums on every single segment and adjacent pair.
      double t_sum = 0.0, t_lit = 0.0, l1 = 0.0;
      std::size_t unions = 0;
      for (std::size_t o = 0; o < objects.size (); ++o)
      {
        SegmentDescriptionEstimation<pcl::PointXYZ> est;
        est.setInputCloud (objects[o].cloud);
        est.setSegmentGraph (objects[o].graph);
        est.setLiteralUnions (true);
        ObjectGraph lit;
        est.compute (lit);
        std::vector<std::vector<std::uint32_t>> sets;
        for (std::uint32_t s = 0; s < lit.size (); ++s)
        {
          sets.push_back ({s});
          for (const auto n : lit.adjacency[s])
            if (n > s)
              sets.push_back ({s, n});
        }
        for (const auto& u : sets)
        {
          Description a, b;
          pcl::StopWatch watch;
          const bool ok_a = graphs[o].describe (u, a);
          t_sum += watch.getTime ();
          watch.reset ();
          const bool ok_b = lit.describe (u, b);
          t_lit += watch.getTime ();
          if (ok_a && ok_b)
          {
            l1 += (a - b).cwiseAbs ().sum ();
            ++unions;
          }
        }
      }
      std::printf ("  literal mode: %zu unions (segments + adjacent pairs): sums %.3f ms total, literal %.1f ms "
                   "total (%.2f ms/union); mean L1 difference %.4f (of 2)\n\n",
                   unions, t_sum, t_lit, unions ? t_lit / static_cast<double> (unions) : 0.0,
                   unions ? l1 / static_cast<double> (unions) : 0.0);
    }
  }
  return 0;
}
