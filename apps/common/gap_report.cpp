#include "common/gap_report.h"
#include "common/stats.h"

#include <pcl/common/centroid.h>
#include <pcl/kdtree/kdtree_flann.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace shape_motif_apps
{
namespace
{
namespace sm = pcl::shape_motif;
constexpr unsigned kWordLevels = 3;

/// Extents, range and local surface noise of the downsampled cloud.
void
geometryStats (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, double radius, GapObjectStats& st)
{
  Eigen::Vector4f c;
  pcl::compute3DCentroid (*cloud, c);
  st.range = (c.head<3> () - cloud->sensor_origin_.head<3> ()).norm ();
  Eigen::Matrix3f cov;
  pcl::computeCovarianceMatrixNormalized (*cloud, c, cov);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> es (cov);
  for (int a = 0; a < 3; ++a)
  {
    const Eigen::Vector3f axis = es.eigenvectors ().col (2 - a);
    std::vector<double> proj;
    proj.reserve (cloud->size ());
    for (const auto& p : *cloud)
      proj.push_back ((p.getVector3fMap () - c.head<3> ()).dot (axis));
    std::sort (proj.begin (), proj.end ());
    const std::size_t k = proj.size () / 20;
    st.extent[a] = proj[proj.size () - 1 - k] - proj[k];
  }
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud (cloud);
  pcl::Indices nb;
  std::vector<float> d2;
  std::vector<double> rough, curv;
  for (std::size_t i = 0; i < cloud->size (); ++i)
  {
    if (tree.radiusSearch ((*cloud)[i], radius, nb, d2) < 8)
      continue;
    Eigen::Matrix3f m;
    Eigen::Vector4f mc;
    pcl::computeMeanAndCovarianceMatrix (*cloud, nb, m, mc);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> e (m);
    const Eigen::Vector3f ev = e.eigenvalues ().cwiseMax (0.f);
    const float sum = ev.sum ();
    if (!(sum > 0.f))
      continue;
    rough.push_back (1000.0 * std::sqrt (static_cast<double> (ev (0))));
    curv.push_back (static_cast<double> (ev (0) / sum));
  }
  st.roughness_mm = median (rough);
  st.curvature = median (curv);
}

/// sqrt of a description: the Hellinger distance is then half the L2 norm of the difference.
using Root = sm::Description;

struct Described
{
  std::vector<GapObjectStats> stats;
  std::vector<std::vector<Root>> roots;            ///< per object, per segment
  std::vector<std::vector<sm::Description>> descs; ///< per object, per segment
  std::size_t undescribed = 0;
};

Described
describeAll (const Classifier& model, const sm::Dataset& ds, unsigned threads, const char* label)
{
  std::vector<char> ok;
  auto described = describeDataset (model, ds, threads, ok, label);
  Described out;
  out.stats.resize (ds.objects.size ());
  out.roots.resize (ds.objects.size ());
  out.descs.resize (ds.objects.size ());
  const double radius = model.getParameters ().segmentation.normal_radius;
  const int n = static_cast<int> (ds.objects.size ());
#pragma omp parallel for schedule(dynamic) num_threads(threads > 0 ? static_cast <int> (threads) : 2)
  for (int i = 0; i < n; ++i)
  {
    const auto k = static_cast<std::size_t> (i);
    if (!ok[k])
      continue;
    const sm::ObjectDescription& d = described[k];
    GapObjectStats& st = out.stats[k];
    st.raw_points = static_cast<double> (ds.objects[k].cloud->size ());
    st.voxel_points = static_cast<double> (d.cloud->size ());
    st.patches = static_cast<double> (d.patches);
    st.segments = static_cast<double> (d.graph.size ());
    geometryStats (d.cloud, radius, st);
    for (std::size_t s = 0; s < d.graph.size (); ++s)
    {
      sm::Description p;
      if (d.graph.point_counts[s] == 0 || !d.graph.describe ({static_cast<std::uint32_t> (s)}, p))
        continue;
      out.descs[k].push_back (p);
      out.roots[k].push_back (p.cwiseMax (0.0).cwiseSqrt ());
    }
  }
  for (std::size_t k = 0; k < ok.size (); ++k)
    out.undescribed += ok[k] ? 0 : 1;
  return out;
}

std::map<std::string, std::size_t>
categoryIndex (const sm::Dataset& ds)
{
  std::map<std::string, std::size_t> m;
  for (std::size_t c = 0; c < ds.categories.size (); ++c)
    m[ds.categories[c]] = c;
  return m;
}

/// Nearest synthetic segment of \a q outside object \a skip: (distance, object).
std::pair<double, std::size_t>
nearest (const Root& q, const Described& syn, std::size_t skip)
{
  double best = std::numeric_limits<double>::infinity ();
  std::size_t where = 0;
  for (std::size_t o = 0; o < syn.roots.size (); ++o)
  {
    if (o == skip)
      continue;
    for (const Root& r : syn.roots[o])
    {
      const double d2 = (r - q).squaredNorm ();
      if (d2 < best)
      {
        best = d2;
        where = o;
      }
    }
  }
  return {std::sqrt (0.5 * best), where};
}

void
addWords (const sm::HierarchicalDictionary& dict, const std::vector<sm::Description>& descs, GapSide& side)
{
  if (side.words.empty ())
    for (unsigned f = 1; f <= kWordLevels; ++f)
      side.words.emplace_back (std::size_t{1} << f, 0);
  for (const auto& p : descs)
    for (unsigned f = 1; f <= kWordLevels; ++f)
    {
      const std::uint32_t w = dict.getWord (p, f);
      if (w < side.words[f - 1].size ())
        ++side.words[f - 1][w];
    }
}

/// Total variation distance of two count histograms (0: same shares, 1: disjoint).
double
totalVariation (const std::vector<std::size_t>& a, const std::vector<std::size_t>& b)
{
  double na = 0, nb = 0, tv = 0;
  for (std::size_t i = 0; i < a.size (); ++i)
  {
    na += static_cast<double> (a[i]);
    nb += static_cast<double> (b[i]);
  }
  if (na == 0 || nb == 0)
    return std::numeric_limits<double>::quiet_NaN ();
  for (std::size_t i = 0; i < a.size (); ++i)
    tv += std::abs (static_cast<double> (a[i]) / na - static_cast<double> (b[i]) / nb);
  return 0.5 * tv;
}

using StatFn = double (*) (const GapObjectStats&);
struct StatRow
{
  const char* key;
  const char* title;
  StatFn get;
};
const std::vector<StatRow>&
statRows ()
{
  static const std::vector<StatRow> rows = {
      {"raw_points", "raw points", [] (const GapObjectStats& s) { return s.raw_points; }},
      {"voxel_points", "points after voxel grid", [] (const GapObjectStats& s) { return s.voxel_points; }},
      {"patches", "over-segmentation patches", [] (const GapObjectStats& s) { return s.patches; }},
      {"segments", "segments after refinement", [] (const GapObjectStats& s) { return s.segments; }},
      {"roughness_mm", "surface noise: RMS to local plane [mm]",
       [] (const GapObjectStats& s) { return s.roughness_mm; }},
      {"curvature", "surface variation (median)", [] (const GapObjectStats& s) { return s.curvature; }},
      {"extent_1", "PCA extent 1 [m]", [] (const GapObjectStats& s) { return s.extent[0]; }},
      {"extent_2", "PCA extent 2 [m]", [] (const GapObjectStats& s) { return s.extent[1]; }},
      {"extent_3", "PCA extent 3 [m]", [] (const GapObjectStats& s) { return s.extent[2]; }},
      {"range", "range [m]", [] (const GapObjectStats& s) { return s.range; }},
  };
  return rows;
}

double
sideMedian (const GapSide& side, StatFn f)
{
  std::vector<double> v;
  for (const auto& o : side.objects)
    if (std::isfinite (f (o)))
      v.push_back (f (o));
  return median (v);
}

std::string
html_escape (const std::string& s)
{
  std::string o;
  for (char ch : s)
    o += ch == '<' ? "&lt;" : ch == '>' ? "&gt;" : ch == '&' ? "&amp;" : std::string (1, ch);
  return o;
}

/// Two overlaid histograms (synthetic blue, real orange) of \a a and \a b on [0, hi].
std::string
svgHistograms (const std::vector<double>& a, const std::vector<double>& b, double hi, const std::string& xlabel)
{
  const int bins = 30, w = 420, h = 140, left = 40, bottom = 30;
  auto hist = [&] (const std::vector<double>& v) {
    std::vector<double> c (bins, 0.0);
    for (double x : v)
      c[static_cast<std::size_t> (std::clamp (static_cast<int> (x / hi * bins), 0, bins - 1))] += 1.0;
    for (double& x : c)
      x /= std::max<double> (1.0, static_cast<double> (v.size ()));
    return c;
  };
  const auto ha = hist (a), hb = hist (b);
  const double top = std::max (*std::max_element (ha.begin (), ha.end ()), *std::max_element (hb.begin (), hb.end ()));
  std::ostringstream s;
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << w + left + 10 << "' height='" << h + bottom + 10
    << "' font-family='sans-serif' font-size='11'>";
  const double bw = static_cast<double> (w) / bins;
  for (int k = 0; k < bins; ++k)
    for (int side = 0; side < 2; ++side)
    {
      const double v = (side ? hb : ha)[static_cast<std::size_t> (k)];
      const double bh = top > 0 ? v / top * h : 0.0;
      s << "<rect x='" << left + k * bw + side * bw / 2 << "' y='" << 5 + h - bh << "' width='" << bw / 2
        << "' height='" << bh << "' fill='" << (side ? "#e6862b" : "#3b75af") << "'/>";
    }
  s << "<line x1='" << left << "' y1='" << h + 5 << "' x2='" << left + w << "' y2='" << h + 5 << "' stroke='black'/>";
  for (int t = 0; t <= 4; ++t)
    s << "<text x='" << left + t * w / 4 << "' y='" << h + 18 << "' text-anchor='middle'>" << std::setprecision (3)
      << hi * t / 4 << "</text>";
  s << "<text x='" << left + w / 2 << "' y='" << h + bottom + 5 << "' text-anchor='middle'>" << html_escape (xlabel)
    << "</text></svg>";
  return s.str ();
}

/// Side-by-side bars of the word shares of one level.
std::string
svgWords (const std::vector<std::size_t>& a, const std::vector<std::size_t>& b)
{
  const int w = 420, h = 100, left = 10;
  double na = 0, nb = 0;
  for (std::size_t i = 0; i < a.size (); ++i)
  {
    na += static_cast<double> (a[i]);
    nb += static_cast<double> (b[i]);
  }
  std::ostringstream s;
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << w + 2 * left << "' height='" << h + 10 << "'>";
  const double bw = static_cast<double> (w) / static_cast<double> (a.size ());
  for (std::size_t i = 0; i < a.size (); ++i)
    for (int side = 0; side < 2; ++side)
    {
      const double n = side ? nb : na;
      const double v = n > 0 ? static_cast<double> ((side ? b : a)[i]) / n : 0.0;
      s << "<rect x='" << left + static_cast<double> (i) * bw + side * bw / 2 << "' y='" << 5 + h * (1 - v)
        << "' width='" << bw / 2 << "' height='" << h * v << "' fill='" << (side ? "#e6862b" : "#3b75af") << "'/>";
    }
  s << "<line x1='" << left << "' y1='" << h + 5 << "' x2='" << left + w << "' y2='" << h + 5
    << "' stroke='black'/></svg>";
  return s.str ();
}
} // namespace

bool
computeGapReport (const Classifier& model, const sm::Dataset& synthetic, const sm::Dataset& real, unsigned threads,
                  GapReport& report, std::string* error)
{
  report = GapReport ();
  report.normal_radius = model.getParameters ().segmentation.normal_radius;
  report.voxel_leaf = model.getParameters ().voxel_leaf;
  const auto syn_index = categoryIndex (synthetic);
  const auto real_index = categoryIndex (real);
  // The shared categories first, then the real ones without synthetic
  // counterpart (they still get their nearest-segment categories).
  for (const auto& name : real.categories)
    if (syn_index.count (name))
      report.categories.push_back ({name, {}, {}});
    else
      report.real_only.push_back (name);
  for (const auto& name : report.real_only)
    report.categories.push_back ({name, {}, {}});
  if (report.categories.empty ())
  {
    if (error)
      *error = "the real dataset has no category";
    return false;
  }
  const Described syn = describeAll (model, synthetic, threads, "describing synthetic");
  const Described rea = describeAll (model, real, threads, "describing real");
  report.undescribed_synthetic = syn.undescribed;
  report.undescribed_real = rea.undescribed;
  std::size_t syn_segments = 0;
  for (const auto& r : syn.roots)
    syn_segments += r.size ();
  if (syn_segments == 0)
  {
    if (error)
      *error = "no synthetic object could be described";
    return false;
  }

  sm::HierarchicalDictionary trained;
  const sm::HierarchicalDictionary* dict = &model.getDictionary ();
  report.model_dictionary = dict->isTrained ();
  if (!dict->isTrained ())
  {
    std::vector<sm::Description> all;
    for (const auto& d : syn.descs)
      all.insert (all.end (), d.begin (), d.end ());
    trained.setSeed (model.getParameters ().seed);
    if (!trained.train (all))
    {
      if (error)
        *error = "the dictionary could not be trained on the synthetic segments";
      return false;
    }
    dict = &trained;
  }

  for (GapCategory& cat : report.categories)
  {
    const auto real_c = real_index.at (cat.name);
    const bool has_syn = syn_index.count (cat.name) > 0;
    for (std::size_t o = 0; o < real.objects.size (); ++o)
    {
      if (real.objects[o].category != real_c || rea.roots[o].empty ())
        continue;
      cat.real.objects.push_back (rea.stats[o]);
      addWords (*dict, rea.descs[o], cat.real);
      for (const Root& q : rea.roots[o])
      {
        const auto nn = nearest (q, syn, std::numeric_limits<std::size_t>::max ());
        cat.real.nn_distance.push_back (nn.first);
        ++cat.real.nn_category[synthetic.categories[synthetic.objects[nn.second].category]];
      }
    }
    if (!has_syn)
      continue;
    const auto syn_c = syn_index.at (cat.name);
    for (std::size_t o = 0; o < synthetic.objects.size (); ++o)
    {
      if (synthetic.objects[o].category != syn_c || syn.roots[o].empty ())
        continue;
      cat.synthetic.objects.push_back (syn.stats[o]);
      addWords (*dict, syn.descs[o], cat.synthetic);
      for (const Root& q : syn.roots[o])
      {
        const auto nn = nearest (q, syn, o);
        cat.synthetic.nn_distance.push_back (nn.first);
        ++cat.synthetic.nn_category[synthetic.categories[synthetic.objects[nn.second].category]];
      }
    }
  }
  return true;
}

void
printGapReport (const GapReport& report, std::ostream& out)
{
  out << std::fixed;
  for (const auto& cat : report.categories)
  {
    const bool syn = !cat.synthetic.objects.empty ();
    out << "== " << cat.name << ": " << cat.synthetic.objects.size () << " synthetic, " << cat.real.objects.size ()
        << " real objects (medians)" << (syn ? "" : " -- no synthetic category of this name") << "\n";
    out << std::left << std::setw (42) << "" << std::right << std::setw (12) << "synthetic" << std::setw (12) << "real"
        << "\n";
    for (const auto& row : statRows ())
      out << std::left << std::setw (42) << row.title << std::right << std::setprecision (4) << std::setw (12)
          << sideMedian (cat.synthetic, row.get) << std::setw (12) << sideMedian (cat.real, row.get) << "\n";
    out << std::left << std::setw (42) << "nearest-segment Hellinger distance" << std::right << std::setw (12)
        << median (cat.synthetic.nn_distance) << std::setw (12) << median (cat.real.nn_distance) << "\n";
    out << "  real segments' nearest synthetic segment is of:";
    for (const auto& kv : cat.real.nn_category)
      out << " " << kv.first << " " << kv.second;
    out << "\n";
    if (syn)
      for (unsigned f = 1; f <= kWordLevels && f <= cat.real.words.size (); ++f)
        out << "  words level " << f << ": total variation distance synthetic vs real " << std::setprecision (3)
            << totalVariation (cat.synthetic.words[f - 1], cat.real.words[f - 1]) << "\n";
  }
}

nlohmann::json
gapReportJson (const GapReport& report)
{
  nlohmann::json j;
  j["voxel_leaf"] = report.voxel_leaf;
  j["normal_radius"] = report.normal_radius;
  j["dictionary"] = report.model_dictionary ? "model" : "trained on the synthetic segments";
  j["undescribed"] = {{"synthetic", report.undescribed_synthetic}, {"real", report.undescribed_real}};
  j["categories"] = nlohmann::json::object ();
  for (const auto& cat : report.categories)
  {
    nlohmann::json c;
    for (int side = 0; side < 2; ++side)
    {
      const GapSide& s = side ? cat.real : cat.synthetic;
      nlohmann::json o;
      o["objects"] = s.objects.size ();
      nlohmann::json med;
      for (const auto& row : statRows ())
      {
        const double v = sideMedian (s, row.get);
        med[row.key] = std::isfinite (v) ? nlohmann::json (v) : nlohmann::json (nullptr);
      }
      o["medians"] = med;
      const double nn = median (s.nn_distance);
      o["nn_distance_median"] = std::isfinite (nn) ? nlohmann::json (nn) : nlohmann::json (nullptr);
      o["nn_distance"] = s.nn_distance;
      o["nn_category"] = s.nn_category;
      o["words"] = s.words;
      c[side ? "real" : "synthetic"] = o;
    }
    nlohmann::json tv = nlohmann::json::array ();
    for (std::size_t f = 0; f < cat.real.words.size () && f < cat.synthetic.words.size (); ++f)
    {
      const double v = totalVariation (cat.synthetic.words[f], cat.real.words[f]);
      tv.push_back (std::isfinite (v) ? nlohmann::json (v) : nlohmann::json (nullptr));
    }
    c["words_total_variation"] = tv;
    j["categories"][cat.name] = c;
  }
  return j;
}

std::string
gapReportHtml (const GapReport& report)
{
  std::ostringstream h;
  h << "<!DOCTYPE html><html><head><meta charset='utf-8'><title>pcl_shape_motif: synthetic-to-real gap</title>"
       "<style>body{font-family:sans-serif;margin:2em;max-width:70em}table{border-collapse:collapse}"
       "td,th{border:1px solid #ccc;padding:2px 8px;text-align:right}th{background:#eee}"
       ".s{color:#3b75af}.r{color:#e6862b}</style></head><body>"
       "<h1>Synthetic-to-real gap, stage by stage</h1><p>Voxel grid "
    << report.voxel_leaf * 1000 << " mm, normal radius " << report.normal_radius * 100 << " cm; words: "
    << (report.model_dictionary ? "the model's dictionary" : "a dictionary trained on the synthetic segments")
    << ". <span class='s'>&#9632; synthetic</span> <span class='r'>&#9632; real</span>. Objects that could not be "
       "described: "
    << report.undescribed_synthetic << " synthetic, " << report.undescribed_real << " real.</p>";
  h << std::setprecision (4);
  for (const auto& cat : report.categories)
  {
    h << "<h2>" << html_escape (cat.name) << "</h2><table><tr><th>median</th><th class='s'>synthetic ("
      << cat.synthetic.objects.size () << ")</th><th class='r'>real (" << cat.real.objects.size () << ")</th></tr>";
    for (const auto& row : statRows ())
      h << "<tr><td style='text-align:left'>" << row.title << "</td><td>" << sideMedian (cat.synthetic, row.get)
        << "</td><td>" << sideMedian (cat.real, row.get) << "</td></tr>";
    h << "<tr><td style='text-align:left'>nearest-segment Hellinger distance</td><td>"
      << median (cat.synthetic.nn_distance) << "</td><td>" << median (cat.real.nn_distance) << "</td></tr></table>";
    h << "<p>Category of the nearest synthetic segment, real segments:";
    for (const auto& kv : cat.real.nn_category)
      h << " " << html_escape (kv.first) << " " << kv.second << ";";
    h << "</p><h3>Nearest-segment distance</h3><p>Real: to the nearest synthetic segment. Synthetic (reference): to "
         "the nearest segment of another synthetic object.</p>";
    double hi = 1e-6;
    for (double d : cat.synthetic.nn_distance)
      hi = std::max (hi, d);
    for (double d : cat.real.nn_distance)
      hi = std::max (hi, d);
    h << svgHistograms (cat.synthetic.nn_distance, cat.real.nn_distance, hi, "Hellinger distance");
    for (std::size_t f = 0; f < cat.real.words.size () && f < cat.synthetic.words.size (); ++f)
      h << "<h3>Words of description level " << f + 1 << " (total variation "
        << totalVariation (cat.synthetic.words[f], cat.real.words[f]) << ")</h3>"
        << svgWords (cat.synthetic.words[f], cat.real.words[f]);
  }
  h << "</body></html>\n";
  return h.str ();
}

} // namespace shape_motif_apps
