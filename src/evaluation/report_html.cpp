// The HTML report: one self-contained file, inline SVG and CSS, no scripts,
// no network.

#include <pcl_shape_motif/evaluation/report.h>
#include <pcl_shape_motif/evaluation/tsne.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

namespace pcl
{
namespace shape_motif
{
namespace evaluation
{
namespace
{
std::string
esc (const std::string& s)
{
  std::string o;
  for (char c : s)
    switch (c)
    {
    case '&':
      o += "&amp;";
      break;
    case '<':
      o += "&lt;";
      break;
    case '>':
      o += "&gt;";
      break;
    case '"':
      o += "&quot;";
      break;
    default:
      o += c;
    }
  return o;
}

std::string
fmt (const char* f, double v)
{
  char buf[64];
  std::snprintf (buf, sizeof buf, f, v);
  return buf;
}

std::string
pct (double v)
{
  return std::isfinite (v) ? fmt ("%.1f", 100.0 * v) + " %" : "&ndash;";
}

/// Sequential white -> dark blue for v in [0, 1]; grey for NaN.
std::string
heat (double v)
{
  if (!std::isfinite (v))
    return "#c8c8c8";
  v = std::min (1.0, std::max (0.0, v));
  const int r = static_cast<int> (std::lround (247 - v * (247 - 8)));
  const int g = static_cast<int> (std::lround (251 - v * (251 - 48)));
  const int b = static_cast<int> (std::lround (255 - v * (255 - 107)));
  char buf[8];
  std::snprintf (buf, sizeof buf, "#%02x%02x%02x", r, g, b);
  return buf;
}

std::string
textOn (double v)
{
  return std::isfinite (v) && v > 0.55 ? "#ffffff" : "#111111";
}

/// A heat-map matrix with row and column labels.
std::string
heatMap (const Eigen::MatrixXd& m, const std::vector<std::string>& row_labels,
         const std::vector<std::string>& col_labels, const std::string& row_title, const std::string& col_title,
         bool percent, double scale_max = 1.0)
{
  const int cell = 46, left = 100, top = 58;
  const int w = left + cell * static_cast<int> (m.cols ()) + 10;
  const int h = top + cell * static_cast<int> (m.rows ()) + 10;
  std::ostringstream s;
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << w << "' height='" << h << "' font-family='sans-serif'>";
  s << "<text x='" << left + cell * m.cols () / 2 << "' y='12' font-size='12' text-anchor='middle' fill='#444'>"
    << esc (col_title) << " &#8594;</text>";
  s << "<text x='12' y='" << top + cell * m.rows () / 2
    << "' font-size='12' text-anchor='middle' fill='#444' transform='rotate(-90 12 " << top + cell * m.rows () / 2
    << ")'>" << esc (row_title) << " &#8594;</text>";
  for (Eigen::Index c = 0; c < m.cols (); ++c)
  {
    const int x = left + static_cast<int> (c) * cell + cell / 2;
    s << "<text x='" << x << "' y='" << top - 6 << "' font-size='11' text-anchor='start' transform='rotate(-40 " << x
      << ' ' << top - 6 << ")'>" << esc (c < static_cast<Eigen::Index> (col_labels.size ()) ? col_labels[c] : "")
      << "</text>";
  }
  for (Eigen::Index r = 0; r < m.rows (); ++r)
  {
    const int y = top + static_cast<int> (r) * cell;
    s << "<text x='" << left - 6 << "' y='" << y + cell / 2 + 4 << "' font-size='11' text-anchor='end'>"
      << esc (r < static_cast<Eigen::Index> (row_labels.size ()) ? row_labels[r] : "") << "</text>";
    for (Eigen::Index c = 0; c < m.cols (); ++c)
    {
      const double v = m (r, c);
      const double t = std::isfinite (v) ? v / scale_max : v;
      const int x = left + static_cast<int> (c) * cell;
      s << "<rect x='" << x << "' y='" << y << "' width='" << cell << "' height='" << cell << "' fill='" << heat (t)
        << "' stroke='#fff'/>";
      const std::string label = !std::isfinite (v) ? "" : percent ? fmt ("%.0f", 100.0 * v) : fmt ("%.2f", v);
      s << "<text x='" << x + cell / 2 << "' y='" << y + cell / 2 + 4 << "' font-size='11' text-anchor='middle' fill='"
        << textOn (t) << "'>" << label << "</text>";
    }
  }
  s << "</svg>";
  return s.str ();
}

std::string
legend (const std::vector<std::string>& categories)
{
  std::ostringstream s;
  s << "<div class='legend'>";
  for (std::size_t c = 0; c < categories.size (); ++c)
    s << "<span><i style='background:" << categoryColor (c) << "'></i>" << esc (categories[c]) << "</span>";
  s << "</div>";
  return s.str ();
}

/// Horizontal bars of the mean error with a +-std whisker.
std::string
errorBars (const std::vector<MethodResult>& methods)
{
  const int left = 140, bar_h = 22, gap = 8, width = 420;
  const int h = 30 + static_cast<int> (methods.size ()) * (bar_h + gap);
  double max_e = 0.0;
  for (const auto& m : methods)
    if (std::isfinite (m.error_mean))
      max_e = std::max (max_e, m.error_mean + (std::isfinite (m.error_std) ? m.error_std : 0.0));
  max_e = max_e > 0.0 ? std::min (1.0, std::ceil (max_e * 10.0 + 1e-9) / 10.0) : 0.1;
  std::ostringstream s;
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << left + width + 80 << "' height='" << h + 20
    << "' font-family='sans-serif' font-size='12'>";
  for (int t = 0; t <= 5; ++t)
  {
    const double v = max_e * t / 5.0;
    const int x = left + static_cast<int> (width * t / 5.0);
    s << "<line x1='" << x << "' y1='20' x2='" << x << "' y2='" << h << "' stroke='#ddd'/>";
    s << "<text x='" << x << "' y='14' text-anchor='middle' fill='#555'>" << fmt ("%.0f", 100 * v) << " %</text>";
  }
  for (std::size_t i = 0; i < methods.size (); ++i)
  {
    const auto& m = methods[i];
    const int y = 26 + static_cast<int> (i) * (bar_h + gap);
    s << "<text x='" << left - 8 << "' y='" << y + bar_h / 2 + 4 << "' text-anchor='end'>" << esc (m.name) << "</text>";
    if (!std::isfinite (m.error_mean))
      continue;
    const double bw = width * m.error_mean / max_e;
    s << "<rect x='" << left << "' y='" << y << "' width='" << fmt ("%.1f", bw) << "' height='" << bar_h
      << "' fill='#3b6fb6'/>";
    const double sd = std::isfinite (m.error_std) ? m.error_std : 0.0;
    const double x0 = left + width * std::max (0.0, m.error_mean - sd) / max_e;
    const double x1 = left + width * std::min (1.0, m.error_mean + sd) / max_e;
    const int yc = y + bar_h / 2;
    s << "<line x1='" << fmt ("%.1f", x0) << "' y1='" << yc << "' x2='" << fmt ("%.1f", x1) << "' y2='" << yc
      << "' stroke='#111' stroke-width='1.5'/>";
    s << "<line x1='" << fmt ("%.1f", x0) << "' y1='" << yc - 5 << "' x2='" << fmt ("%.1f", x0) << "' y2='" << yc + 5
      << "' stroke='#111'/>";
    s << "<line x1='" << fmt ("%.1f", x1) << "' y1='" << yc - 5 << "' x2='" << fmt ("%.1f", x1) << "' y2='" << yc + 5
      << "' stroke='#111'/>";
    s << "<text x='" << fmt ("%.1f", x1 + 6) << "' y='" << yc + 4 << "'>" << pct (m.error_mean) << "</text>";
  }
  s << "</svg>";
  return s.str ();
}

/// Stacked bars per word: the category distribution of its training segments.
/// A unit-square plot (both axes 0..1, 200 px) with axis labels, grid and a
/// diagonal; \a body draws into it (x, y in [0, 1] map to px by X and Y).
struct UnitPlot
{
  static constexpr int kLeft = 44, kTop = 12, kSize = 200;
  static double
  X (double x)
  {
    return kLeft + kSize * x;
  }
  static double
  Y (double y)
  {
    return kTop + kSize * (1.0 - y);
  }
  static std::string
  frame (const std::string& x_label, const std::string& y_label, const std::string& body)
  {
    std::ostringstream s;
    s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << kLeft + kSize + 16 << "' height='" << kTop + kSize + 40
      << "' font-family='sans-serif' font-size='11'>";
    for (int t = 0; t <= 4; ++t)
    {
      const double v = t / 4.0;
      s << "<line x1='" << fmt ("%.1f", X (v)) << "' y1='" << kTop << "' x2='" << fmt ("%.1f", X (v)) << "' y2='"
        << kTop + kSize << "' stroke='#eee'/><line x1='" << kLeft << "' y1='" << fmt ("%.1f", Y (v)) << "' x2='"
        << kLeft + kSize << "' y2='" << fmt ("%.1f", Y (v)) << "' stroke='#eee'/>";
      s << "<text x='" << fmt ("%.1f", X (v)) << "' y='" << kTop + kSize + 13 << "' text-anchor='middle' fill='#555'>"
        << fmt ("%.2g", v) << "</text><text x='" << kLeft - 4 << "' y='" << fmt ("%.1f", Y (v) + 4)
        << "' text-anchor='end' fill='#555'>" << fmt ("%.2g", v) << "</text>";
    }
    s << "<line x1='" << X (0) << "' y1='" << Y (0) << "' x2='" << X (1) << "' y2='" << Y (1)
      << "' stroke='#999' stroke-dasharray='4 3'/>";
    s << "<rect x='" << kLeft << "' y='" << kTop << "' width='" << kSize << "' height='" << kSize
      << "' fill='none' stroke='#888'/>";
    s << body;
    s << "<text x='" << kLeft + kSize / 2 << "' y='" << kTop + kSize + 30 << "' text-anchor='middle'>" << esc (x_label)
      << "</text><text x='12' y='" << kTop + kSize / 2 << "' text-anchor='middle' transform='rotate(-90 12 "
      << kTop + kSize / 2 << ")'>" << esc (y_label) << "</text></svg>";
    return s.str ();
  }
};

/// Reliability diagram: accuracy per confidence bin (bars) against the diagonal.
std::string
reliabilityDiagram (const CalibrationSummary& c)
{
  std::ostringstream body;
  const std::size_t bins = c.count.size ();
  for (std::size_t b = 0; b < bins; ++b)
  {
    if (c.count[b] == 0)
      continue;
    const double x0 = static_cast<double> (b) / bins, x1 = static_cast<double> (b + 1) / bins;
    body << "<rect x='" << fmt ("%.1f", UnitPlot::X (x0) + 1) << "' y='" << fmt ("%.1f", UnitPlot::Y (c.accuracy[b]))
         << "' width='" << fmt ("%.1f", UnitPlot::X (x1) - UnitPlot::X (x0) - 2) << "' height='"
         << fmt ("%.1f", UnitPlot::Y (0) - UnitPlot::Y (c.accuracy[b])) << "' fill='#3b6fb6' fill-opacity='0.8'><title>"
         << c.count[b] << " objects, confidence " << fmt ("%.2f", c.mean_confidence[b]) << ", accuracy "
         << fmt ("%.2f", c.accuracy[b]) << "</title></rect>";
    body << "<circle cx='" << fmt ("%.1f", UnitPlot::X (c.mean_confidence[b])) << "' cy='"
         << fmt ("%.1f", UnitPlot::Y (c.accuracy[b])) << "' r='2.5' fill='#c0392b'/>";
  }
  return UnitPlot::frame ("confidence", "accuracy", body.str ());
}

/// ROC of the familiarity: unknown objects accepted (x) against correctly labelled ones accepted (y).
std::string
rocCurve (const RejectionSummary& r)
{
  std::ostringstream body, pts;
  for (const auto& p : r.roc)
    pts << fmt ("%.1f", UnitPlot::X (p.first)) << "," << fmt ("%.1f", UnitPlot::Y (p.second)) << " ";
  body << "<polyline points='" << pts.str () << "' fill='none' stroke='#3b6fb6' stroke-width='2'/>";
  // The learned threshold's operating point.
  const double far = 1.0 - r.rejected_unknown;
  const std::size_t n = r.correct_test + r.correct_extra;
  const double tar =
      n ? (r.accepted_correct_test * r.correct_test + r.accepted_correct_extra * r.correct_extra) / n : 0;
  body << "<circle cx='" << fmt ("%.1f", UnitPlot::X (far)) << "' cy='" << fmt ("%.1f", UnitPlot::Y (tar))
       << "' r='4' fill='#c0392b'><title>learned threshold</title></circle>";
  return UnitPlot::frame ("unknown objects accepted", "correctly labelled accepted", body.str ());
}

/// Accuracy (mean line, min-max bar over the runs) per category against the
/// objects added per category; the points are evenly spaced, labelled by k.
std::string
incrementalPlot (const IncrementalCurve& curve, const std::vector<std::string>& categories)
{
  constexpr int kLeft = 44, kTop = 12, kWidth = 260, kHeight = 200;
  const std::size_t points = curve.objects_per_category.size ();
  auto x = [&] (std::size_t p) {
    return kLeft + 20.0 + (kWidth - 40.0) * (points > 1 ? double (p) / (points - 1) : 0.5);
  };
  auto y = [&] (double v) { return kTop + kHeight * (1.0 - v); };
  std::ostringstream s;
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << kLeft + kWidth + 16 << "' height='" << kTop + kHeight + 40
    << "' font-family='sans-serif' font-size='11'>";
  for (int t = 0; t <= 4; ++t)
    s << "<line x1='" << kLeft << "' y1='" << fmt ("%.1f", y (t / 4.0)) << "' x2='" << kLeft + kWidth << "' y2='"
      << fmt ("%.1f", y (t / 4.0)) << "' stroke='#eee'/><text x='" << kLeft - 4 << "' y='"
      << fmt ("%.1f", y (t / 4.0) + 4) << "' text-anchor='end' fill='#555'>" << fmt ("%.2g", t / 4.0) << "</text>";
  for (std::size_t p = 0; p < points; ++p)
    s << "<text x='" << fmt ("%.1f", x (p)) << "' y='" << kTop + kHeight + 13 << "' text-anchor='middle' fill='#555'>"
      << curve.objects_per_category[p] << "</text>";
  s << "<rect x='" << kLeft << "' y='" << kTop << "' width='" << kWidth << "' height='" << kHeight
    << "' fill='none' stroke='#888'/>";
  auto line = [&] (const std::vector<std::vector<double>>& runs, const std::string& colour, const std::string& name,
                   double dx, bool dashed) {
    std::ostringstream pts;
    for (std::size_t p = 0; p < points && p < runs.size (); ++p)
    {
      const Spread sp = spreadOverRuns (runs[p]);
      if (!std::isfinite (sp.mean))
        continue;
      pts << fmt ("%.1f", x (p) + dx) << "," << fmt ("%.1f", y (sp.mean)) << " ";
      s << "<line x1='" << fmt ("%.1f", x (p) + dx) << "' y1='" << fmt ("%.1f", y (sp.min)) << "' x2='"
        << fmt ("%.1f", x (p) + dx) << "' y2='" << fmt ("%.1f", y (sp.max)) << "' stroke='" << colour
        << "' stroke-width='2' stroke-opacity='0.5'/><circle cx='" << fmt ("%.1f", x (p) + dx) << "' cy='"
        << fmt ("%.1f", y (sp.mean)) << "' r='3' fill='" << colour << "'><title>" << esc (name) << ", "
        << curve.objects_per_category[p] << " added: " << pct (sp.mean) << " (" << pct (sp.min) << " - " << pct (sp.max)
        << ")</title></circle>";
    }
    s << "<polyline points='" << pts.str () << "' fill='none' stroke='" << colour << "' stroke-width='1.5'"
      << (dashed ? " stroke-dasharray='4 3'" : "") << "/>";
  };
  for (std::size_t c = 0; c < curve.categories.size () && c < curve.accuracy.size (); ++c)
  {
    const auto it = std::find (categories.begin (), categories.end (), curve.categories[c]);
    const std::size_t index = static_cast<std::size_t> (it - categories.begin ());
    line (curve.accuracy[c], categoryColor (index), curve.categories[c], 3.0 * (double (c) + 1.0), false);
  }
  line (curve.overall, "#222", "all", 0.0, true);
  s << "<text x='" << kLeft + kWidth / 2 << "' y='" << kTop + kHeight + 30
    << "' text-anchor='middle'>real objects added per category</text><text x='12' y='" << kTop + kHeight / 2
    << "' text-anchor='middle' transform='rotate(-90 12 " << kTop + kHeight / 2 << ")'>held-out accuracy</text></svg>";
  return s.str ();
}

std::string
wordBars (const WordDistribution& wd, std::size_t num_categories)
{
  const std::size_t nw = wd.counts.size ();
  const int bar_w = nw > 40 ? 8 : nw > 16 ? 16 : 44, gap = 4, h = 160, left = 40, top = 10;
  const int w = left + static_cast<int> (nw) * (bar_w + gap) + 20;
  std::ostringstream s;
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << std::max (w, 200) << "' height='" << h + top + 40
    << "' font-family='sans-serif' font-size='10'>";
  for (int t = 0; t <= 4; ++t)
  {
    const int y = top + h - h * t / 4;
    s << "<line x1='" << left - 3 << "' y1='" << y << "' x2='" << w - 15 << "' y2='" << y << "' stroke='#e4e4e4'/>";
    s << "<text x='" << left - 5 << "' y='" << y + 3 << "' text-anchor='end' fill='#555'>" << 25 * t << "%</text>";
  }
  for (std::size_t wi = 0; wi < nw; ++wi)
  {
    const auto& cnt = wd.counts[wi];
    std::size_t total = 0;
    for (auto c : cnt)
      total += c;
    const int x = left + static_cast<int> (wi) * (bar_w + gap);
    double acc = 0.0;
    if (total > 0)
      for (std::size_t c = 0; c < cnt.size () && c < num_categories; ++c)
      {
        const double frac = static_cast<double> (cnt[c]) / static_cast<double> (total);
        if (frac <= 0.0)
          continue;
        const double y0 = top + h - h * (acc + frac);
        s << "<rect x='" << x << "' y='" << fmt ("%.2f", y0) << "' width='" << bar_w << "' height='"
          << fmt ("%.2f", h * frac) << "' fill='" << categoryColor (c) << "'><title>word " << wi << ": " << cnt[c]
          << " of " << total << "</title></rect>";
        acc += frac;
      }
    else
      s << "<rect x='" << x << "' y='" << top << "' width='" << bar_w << "' height='" << h << "' fill='#c8c8c8'/>";
    if (nw <= 40 || wi % 5 == 0)
      s << "<text x='" << x + bar_w / 2 << "' y='" << top + h + 12 << "' text-anchor='middle'>" << wi << "</text>";
    if (nw <= 16)
      s << "<text x='" << x + bar_w / 2 << "' y='" << top + h + 24 << "' text-anchor='middle' fill='#777'>n=" << total
        << "</text>";
  }
  s << "<text x='" << left << "' y='" << top + h + 36 << "' fill='#444'>word index (n = training segments)</text>";
  s << "</svg>";
  return s.str ();
}

/// The stimuli-response space (paper Fig. 11).
std::string
responseSpace (const ResponseSpace& rs, std::size_t num_categories, std::string& note)
{
  const Eigen::Index n = rs.responses.rows ();
  Eigen::MatrixXd data = rs.responses;
  // -inf scores (no neighbour of a category) would break t-SNE: clamp to the
  // smallest finite value of the whole matrix.
  double lo = std::numeric_limits<double>::infinity ();
  for (Eigen::Index i = 0; i < data.size (); ++i)
    if (std::isfinite (data.data ()[i]))
      lo = std::min (lo, data.data ()[i]);
  for (Eigen::Index i = 0; i < data.size (); ++i)
    if (!std::isfinite (data.data ()[i]))
      data.data ()[i] = std::isfinite (lo) ? lo : 0.0;
  Eigen::MatrixXd y;
  std::string err;
  if (n < 2 || !computeTsne (data, y, TsneParameters (), &err))
  {
    note = n < 2 ? "fewer than 2 objects" : err;
    return "";
  }
  std::vector<std::size_t> labels (static_cast<std::size_t> (n));
  // Regions from the objects with a known training category only.
  std::vector<Eigen::Index> known;
  for (Eigen::Index i = 0; i < n; ++i)
  {
    const int t = i < static_cast<Eigen::Index> (rs.truth.size ()) ? rs.truth[i] : -1;
    labels[i] = t < 0 ? num_categories : static_cast<std::size_t> (t);
    if (t >= 0 && static_cast<std::size_t> (t) < num_categories)
      known.push_back (i);
  }
  Eigen::MatrixXd yk (static_cast<Eigen::Index> (known.size ()), 2);
  std::vector<std::size_t> lk;
  for (std::size_t a = 0; a < known.size (); ++a)
  {
    yk.row (static_cast<Eigen::Index> (a)) = y.row (known[a]);
    lk.push_back (labels[known[a]]);
  }
  const std::size_t k = std::max<std::size_t> (1, static_cast<std::size_t> (std::lround (0.05 * known.size ())));
  const int grid = 50;
  RegionGrid g = computeRegionGrid (yk, lk, num_categories, k, grid, grid);

  const int size = 560, pad = 20;
  const Eigen::Vector2d ylo = y.colwise ().minCoeff ().transpose ();
  const Eigen::Vector2d yhi = y.colwise ().maxCoeff ().transpose ();
  const Eigen::Vector2d span = (yhi - ylo).cwiseMax (1e-9);
  const double bx = ylo.x () - 0.05 * span.x (), by = ylo.y () - 0.05 * span.y ();
  const double sx = (size - 2 * pad) / (1.1 * span.x ()), sy = (size - 2 * pad) / (1.1 * span.y ());
  auto px = [&] (double x) { return pad + (x - bx) * sx; };
  auto py = [&] (double v) { return size - pad - (v - by) * sy; };
  std::ostringstream s;
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << size << "' height='" << size
    << "' font-family='sans-serif' font-size='11'>";
  s << "<rect x='0' y='0' width='" << size << "' height='" << size << "' fill='#ffffff' stroke='#999'/>";
  s << "<g shape-rendering='crispEdges'>";
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c)
    {
      const std::size_t cell = static_cast<std::size_t> (r) * g.cols + c;
      const double x0 = px (g.min_x + c * g.cell_w), x1 = px (g.min_x + (c + 1) * g.cell_w);
      const double y0 = py (g.min_y + (r + 1) * g.cell_h), y1 = py (g.min_y + r * g.cell_h);
      s << "<rect x='" << fmt ("%.1f", x0) << "' y='" << fmt ("%.1f", y0) << "' width='" << fmt ("%.1f", x1 - x0 + 1.0)
        << "' height='" << fmt ("%.1f", y1 - y0 + 1.0) << "' fill='" << categoryColor (g.majority[cell])
        << "' fill-opacity='" << fmt ("%.2f", 0.45 * g.share[cell]) << "'/>";
    }
  s << "</g>";
  for (Eigen::Index i = 0; i < n; ++i)
  {
    const bool extra = i < static_cast<Eigen::Index> (rs.extra.size ()) && rs.extra[i];
    const std::string fill = labels[i] < num_categories ? categoryColor (labels[i]) : "#777777";
    s << "<circle cx='" << fmt ("%.1f", px (y (i, 0))) << "' cy='" << fmt ("%.1f", py (y (i, 1))) << "' r='"
      << (extra ? 3 : 5) << "' fill='" << fill << "' stroke='" << (extra ? "#000" : "#fff") << "' stroke-width='"
      << (extra ? 0.8 : 1.2) << "'/>";
  }
  s << "</svg>";
  return s.str ();
}
} // namespace

std::string
categoryColor (std::size_t category)
{
  // Tableau 10: distinguishable, colour-blind friendlier than primaries.
  static const char* palette[] = {"#4e79a7", "#f28e2b", "#e15759", "#76b7b2", "#59a14f",
                                  "#edc948", "#b07aa1", "#ff9da7", "#9c755f", "#bab0ac"};
  return palette[category % 10];
}

/// The objects a method labelled wrongly (or not at all) in at least one
/// repetition, the most often wrong first (ties: by name or id), at most
/// \a max_rows rows: object, true category, wrong repetitions and the answers given.
std::string
mistakeTable (const std::vector<TestRecord>& records, const EvaluationReport& report, std::size_t max_rows)
{
  struct Row
  {
    std::size_t object = 0, truth = 0, wrong = 0, seen = 0;
    std::map<std::string, std::size_t> answers;
  };
  std::map<std::size_t, Row> rows;
  for (const auto& t : records)
  {
    if (t.truth >= report.categories.size ())
      continue;
    Row& r = rows[t.object];
    r.object = t.object;
    r.truth = t.truth;
    ++r.seen;
    if (t.predicted == static_cast<int> (t.truth))
      continue;
    ++r.wrong;
    ++r.answers[t.predicted >= 0 && static_cast<std::size_t> (t.predicted) < report.categories.size ()
                    ? report.categories[static_cast<std::size_t> (t.predicted)]
                    : std::string ("no result")];
  }
  auto name = [&] (std::size_t object) {
    return object < report.object_names.size () ? report.object_names[object] : "object " + std::to_string (object);
  };
  std::vector<const Row*> wrong;
  for (const auto& kv : rows)
    if (kv.second.wrong > 0)
      wrong.push_back (&kv.second);
  if (wrong.empty ())
    return "<p class='note'>none</p>";
  std::sort (wrong.begin (), wrong.end (), [&] (const Row* a, const Row* b) {
    return a->wrong != b->wrong ? a->wrong > b->wrong : name (a->object) < name (b->object);
  });
  std::ostringstream h;
  h << "<table class='t'><tr><th>object</th><th>true</th><th>wrong</th><th>answered</th></tr>\n";
  for (std::size_t i = 0; i < wrong.size () && i < max_rows; ++i)
  {
    const Row& r = *wrong[i];
    std::string answers;
    for (const auto& a : r.answers)
      answers += (answers.empty () ? "" : ", ") + a.first + " " + std::to_string (a.second);
    h << "<tr><td>" << esc (name (r.object)) << "</td><td>" << esc (report.categories[r.truth]) << "</td><td>"
      << r.wrong << " of " << r.seen << "</td><td>" << esc (answers) << "</td></tr>\n";
  }
  h << "</table>";
  if (wrong.size () > max_rows)
    h << "<p class='note'>and " << wrong.size () - max_rows << " more objects (all of them in the JSON report)</p>";
  return h.str ();
}
namespace
{
/// The page head with its style sheet, the title, the protocol, the report's notes and the category legend.
void
writeHeader (std::ostringstream& h, const EvaluationReport& report)
{
  h << "<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'><title>pcl_shape_motif evaluation</title>\n"
       "<style>body{font-family:sans-serif;margin:24px;color:#111;max-width:1300px}"
       "h1{font-size:22px}h2{font-size:18px;margin-top:32px;border-bottom:1px solid #ccc}"
       "h3{font-size:14px;margin:8px 0}table.t{border-collapse:collapse;font-size:13px}"
       "table.t td,table.t th{border:1px solid #ccc;padding:4px 10px;text-align:right}"
       "table.t th{background:#f0f0f0}table.t td:first-child{text-align:left}"
       ".row{display:flex;flex-wrap:wrap;gap:28px}.legend span{margin-right:16px;font-size:13px}"
       ".legend i{display:inline-block;width:12px;height:12px;margin-right:5px;vertical-align:-1px;border-radius:2px}"
       ".note{color:#555;font-size:13px}.warn{color:#9a4a00;font-size:13px}</style></head><body>\n";
  h << "<h1>pcl_shape_motif &mdash; evaluation report</h1>\n";
  h << "<p class='note'>Dataset <b>" << esc (report.dataset) << "</b>: " << report.categories.size () << " categories; "
    << report.repetitions << " stratified random splits, test fraction " << fmt ("%.2f", report.test_fraction)
    << ", seed " << report.seed << ". Errors are the mean &plusmn; std over the repetitions.</p>\n";
  for (const auto& n : report.notes)
    h << "<p class='warn'>" << esc (n) << "</p>\n";
  h << legend (report.categories) << "\n";
}

/// The test error table (one row per method) and its error bars.
void
writeTestErrors (std::ostringstream& h, const EvaluationReport& report)
{
  h << "<h2>Test error</h2>\n<table class='t'><tr><th>method</th><th>error</th><th>rank-1 rate</th><th>rank-2 rate</th>"
       "<th>rejected</th><th>s / object</th><th>train s / split</th>";
  if (!report.extra_dataset.empty ())
    h << "<th>extra-test error</th>";
  h << "</tr>\n";
  for (const auto& m : report.methods)
  {
    std::size_t rej = 0;
    for (auto r : m.confusion.rejected)
      rej += r;
    h << "<tr><td>" << esc (m.name) << "</td><td>" << pct (m.error_mean) << " &plusmn; " << pct (m.error_std)
      << "</td><td>" << pct (m.rank1_rate) << "</td><td>" << pct (m.rank2_rate) << "</td><td>" << rej << "</td><td>"
      << fmt ("%.4f", m.seconds_per_object) << "</td><td>" << fmt ("%.3f", m.train_seconds) << "</td>";
    if (!report.extra_dataset.empty ())
      h << "<td>" << pct (m.extra_error_mean) << " &plusmn; " << pct (m.extra_error_std) << "</td>";
    h << "</tr>\n";
  }
  h << "</table>\n" << errorBars (report.methods) << "\n";
}

/// Every method's confusion matrix on the test splits.
void
writeConfusions (std::ostringstream& h, const EvaluationReport& report)
{
  h << "<h2>Confusion matrices</h2>\n<p class='note'>Rows: true category, columns: predicted; cells: % of the row's "
       "test objects over all repetitions (grey: no test object).</p>\n<div class='row'>";
  for (const auto& m : report.methods)
    h << "<div><h3>" << esc (m.name) << " (error " << pct (m.error_mean) << ")</h3>"
      << heatMap (m.confusion.getRates (), report.categories, report.categories, "true", "predicted", true) << "</div>";
  h << "</div>\n";
}

/// The rate of every category (rows) for every method (columns).
void
writePerCategoryRates (std::ostringstream& h, const EvaluationReport& report)
{
  h << "<h2>Per-category rates</h2>\n<table class='t'><tr><th>category</th>";
  for (const auto& m : report.methods)
    h << "<th>" << esc (m.name) << "</th>";
  h << "</tr>\n";
  for (std::size_t c = 0; c < report.categories.size (); ++c)
  {
    h << "<tr><td><i style='display:inline-block;width:10px;height:10px;background:" << categoryColor (c) << "'></i> "
      << esc (report.categories[c]) << "</td>";
    for (const auto& m : report.methods)
    {
      const auto r = m.confusion.getPerCategoryRates ();
      h << "<td>" << pct (c < r.size () ? r[c] : NAN) << "</td>";
    }
    h << "</tr>\n";
  }
  h << "</table>\n";
}

/// The objects every method labelled wrongly, on the test splits and the extra test.
void
writeMistakes (std::ostringstream& h, const EvaluationReport& report)
{
  h << "<h2>Objects labelled wrongly</h2>\n<p class='note'>Test objects a method labelled wrongly in at least "
       "one repetition (wrong: in how many of the repetitions that tested it), the most often wrong first; "
       "extra-test objects of a training category likewise.</p><div class='row'>";
  for (const auto& m : report.methods)
  {
    h << "<div><h3>" << esc (m.name) << ": test</h3>" << mistakeTable (m.records, report, 15);
    if (!report.extra_dataset.empty ())
      h << "<h3>" << esc (m.name) << ": extra test</h3>" << mistakeTable (m.extra_records, report, 15);
    h << "</div>";
  }
  h << "</div>\n";
}

/// The extra test's confusion matrices (if there is an extra test).
void
writeExtraTest (std::ostringstream& h, const EvaluationReport& report)
{
  if (report.extra_dataset.empty ())
    return;
  h << "<h2>Extra test: " << esc (report.extra_dataset)
    << "</h2>\n<p class='note'>Classified by the models of "
       "each repetition; rows: true category mapped to the training categories by name.</p><div class='row'>";
  for (const auto& m : report.methods)
    h << "<div><h3>" << esc (m.name) << " (error " << pct (m.extra_error_mean) << ")</h3>"
      << heatMap (m.extra_confusion.getRates (), report.categories, report.categories, "true", "predicted", true)
      << "</div>";
  h << "</div>\n";
}

/// Every method's reliability diagram and ECE (a method without confidences says so).
void
writeCalibration (std::ostringstream& h, const EvaluationReport& report)
{
  h << "<h2>Calibration</h2>\n<p class='note'>Reliability of the confidence (largest score over the sum of the "
       "scores) on the test splits: bars = share labelled right per confidence bin, dots at the bins' mean "
       "confidence; a calibrated method follows the diagonal. ECE = expected calibration error.</p><div class='row'>";
  for (const auto& m : report.methods)
  {
    const CalibrationSummary c = calibration (m.records);
    if (c.records == 0)
    {
      h << "<div><h3>" << esc (m.name) << "</h3><p class='note'>no confidence: its scores are not a "
        << "distribution</p></div>";
      continue;
    }
    h << "<div><h3>" << esc (m.name) << " (ECE " << fmt ("%.3f", c.ece) << ")</h3>" << reliabilityDiagram (c);
    if (!m.extra_records.empty ())
    {
      const CalibrationSummary e = calibration (m.extra_records);
      if (e.records > 0)
        h << "<p class='note'>extra test: ECE " << fmt ("%.3f", e.ece) << " over " << e.records << " objects</p>";
    }
    h << "</div>";
  }
  h << "</div>\n";
}

/// The rejection of unknown objects by the methods that have a familiarity score: ROC curve and kept shares.
void
writeRejection (std::ostringstream& h, const EvaluationReport& report)
{
  std::vector<std::pair<const MethodResult*, RejectionSummary>> rejections;
  for (const auto& m : report.methods)
  {
    RejectionSummary r = rejection (m);
    if (r.available)
      rejections.emplace_back (&m, std::move (r));
  }
  if (rejections.empty ())
    return;
  h << "<h2>Rejection of unknown objects</h2>\n<p class='note'>Familiarity as a score: objects of no category "
       "(extra-test objects marked unknown) against correctly labelled test and extra-test objects; the dot is "
       "the threshold each model learned from its training objects.</p><div class='row'>";
  for (const auto& [m, r] : rejections)
  {
    h << "<div><h3>" << esc (m->name) << (r.roc.empty () ? "" : " (AUC " + fmt ("%.3f", r.auc) + ")") << "</h3>";
    if (!r.roc.empty ())
      h << rocCurve (r);
    h << "<table class='t'><tr><th></th><th>objects</th><th>kept</th></tr>"
      << "<tr><td>correct, test splits</td><td>" << r.correct_test << "</td><td>" << pct (r.accepted_correct_test)
      << "</td></tr><tr><td>correct, extra test</td><td>" << r.correct_extra << "</td><td>"
      << pct (r.accepted_correct_extra) << "</td></tr><tr><td>unknown</td><td>" << r.unknown << "</td><td>"
      << pct (1.0 - r.rejected_unknown) << "</td></tr><tr><td>other categories</td><td>" << r.other << "</td><td>"
      << pct (1.0 - r.rejected_other) << "</td></tr></table></div>";
  }
  h << "</div>\n";
}

/// The incremental learning curve: the plot, then the table of accuracies per added objects (if it was measured).
void
writeIncremental (std::ostringstream& h, const EvaluationReport& report)
{
  const IncrementalCurve& inc = report.incremental;
  if (inc.objects_per_category.empty ())
    return;
  const std::size_t runs = inc.overall.empty () ? 0 : inc.overall.front ().size ();
  h << "<h2>Extra-test objects added by incremental learning</h2>\n<p class='note'>In each of " << runs
    << " runs the model of one repetition learns k extra-test objects per category (the paper's incremental "
       "learning) from one half of the extra-test scenes and labels the objects of the other half ("
    << inc.held_out_objects
    << " held-out objects over all runs). Lines: mean accuracy; bars: smallest to largest run; dashed: all "
       "categories.</p><div class='row'><div>"
    << incrementalPlot (inc, report.categories) << "</div><div><table class='t'><tr><th>added per category</th>";
  for (const auto& c : inc.categories)
    h << "<th>" << esc (c) << "</th>";
  h << "<th>all</th><th>labels changed</th></tr>";
  for (std::size_t p = 0; p < inc.objects_per_category.size (); ++p)
  {
    h << "<tr><td>" << inc.objects_per_category[p] << "</td>";
    for (std::size_t c = 0; c < inc.accuracy.size (); ++c)
      h << "<td>" << pct (p < inc.accuracy[c].size () ? spreadOverRuns (inc.accuracy[c][p]).mean : NAN) << "</td>";
    h << "<td>" << pct (p < inc.overall.size () ? spreadOverRuns (inc.overall[p]).mean : NAN) << "</td><td>"
      << (p < inc.labels_changed.size () ? inc.labels_changed[p] : 0) << "</td></tr>";
  }
  h << "</table>";
  for (std::size_t c = 0; c < inc.learn_objects.size () && c < inc.categories.size (); ++c)
    if (inc.learn_objects[c] < inc.objects_per_category.back ())
      h << "<p class='warn'>" << esc (inc.categories[c]) << ": a learning half held only " << inc.learn_objects[c]
        << " objects; larger k add them all</p>";
  h << "</div></div>\n";
}

/// One method's description level x motif level maps: error, mean confidence, each hierarchy alone.
void
writeLevelMaps (std::ostringstream& h, const std::string& method, const LevelTable& grid)
{
  std::vector<std::string> rl, cl;
  for (int l : grid.description_levels)
    rl.push_back (std::to_string (l));
  for (int l : grid.motif_levels)
    cl.push_back (std::to_string (l));
  h << "<div><h3>" << esc (method) << ": error</h3>"
    << heatMap (grid.error, rl, cl, "description level", "motif level", true) << "</div>";
  if (grid.confidence.size () > 0)
    h << "<div><h3>" << esc (method) << ": mean confidence</h3>"
      << heatMap (grid.confidence, rl, cl, "description level", "motif level", false) << "</div>";
  if (grid.hierarchy_error.size () == rl.size () && !rl.empty ())
  {
    // Each hierarchy alone (Eq. 3), next to the ensemble's error in the table above.
    Eigen::MatrixXd alone (static_cast<Eigen::Index> (rl.size ()), 1);
    for (std::size_t i = 0; i < rl.size (); ++i)
      alone (static_cast<Eigen::Index> (i), 0) = grid.hierarchy_error[i];
    h << "<div><h3>" << esc (method) << ": each hierarchy alone</h3>"
      << heatMap (alone, rl, {"error"}, "description level", "", true) << "</div>";
  }
}

/// The description level x motif level maps of every method that has them.
void
writeLevels (std::ostringstream& h, const EvaluationReport& report)
{
  if (report.levels.empty ())
    return;
  h << "<h2>Description level &times; motif level</h2>\n<p class='note'>Grey: no result.</p><div class='row'>";
  for (const auto& kv : report.levels)
    writeLevelMaps (h, kv.first, kv.second);
  h << "</div>\n";
}

/// The word-category distributions of every description level (if measured).
void
writeWordDistributions (std::ostringstream& h, const EvaluationReport& report)
{
  if (report.word_distributions.empty ())
    return;
  h << "<h2>Word&ndash;category distributions (paper Fig. 5a)</h2>\n<p class='note'>For every word of a description "
       "level: the share of its training segments per category.</p>\n";
  for (const auto& wd : report.word_distributions)
    h << "<h3>description level " << wd.level << " (" << wd.counts.size () << " words)</h3>"
      << wordBars (wd, report.categories.size ()) << "\n";
}

/// Every stimuli-response space, drawn by t-SNE (or why it was not drawn).
void
writeResponseSpaces (std::ostringstream& h, const EvaluationReport& report)
{
  for (const auto& rs : report.response_spaces)
  {
    h << "<h2>Stimuli-response space: " << esc (rs.title)
      << "</h2>\n<p class='note'>t-SNE (perplexity 30) of the "
         "score vectors; points: test objects coloured by true category (small, black-rimmed: extra-test objects); "
         "background: majority category of the 5 % nearest objects, opacity = majority share.</p>\n";
    std::string note;
    const std::string svg = responseSpace (rs, report.categories.size (), note);
    if (svg.empty ())
      h << "<p class='warn'>not drawn: " << esc (note) << "</p>\n";
    else
      h << svg << legend (report.categories) << "\n";
  }
}
} // namespace

std::string
toHtml (const EvaluationReport& report)
{
  std::ostringstream h;
  writeHeader (h, report);
  writeTestErrors (h, report);
  writeConfusions (h, report);
  writePerCategoryRates (h, report);
  writeMistakes (h, report);
  writeExtraTest (h, report);
  writeCalibration (h, report);
  writeRejection (h, report);
  writeIncremental (h, report);
  writeLevels (h, report);
  writeWordDistributions (h, report);
  writeResponseSpaces (h, report);
  h << "<p class='note'>Generated by pcl_shape_motif.</p></body></html>\n";
  return h.str ();
}

} // namespace evaluation
} // namespace shape_motif
} // namespace pcl
