#include <pcl_shape_motif/evaluation/tsne.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace pcl
{
namespace shape_motif
{
namespace evaluation
{
namespace
{
/// Row i of the input affinities: Gaussian with the precision found by
/// bisection so that the entropy matches log(perplexity).
void
conditionalRow (const Eigen::MatrixXd& d2, Eigen::Index i, double log_perp, Eigen::RowVectorXd& p)
{
  const Eigen::Index n = d2.rows ();
  p.setZero (n);
  double beta = 1.0, lo = 0.0, hi = std::numeric_limits<double>::infinity ();
  // Shift by the smallest distance so that exp() does not underflow for
  // far-apart data (the row is normalized anyway).
  double dmin = std::numeric_limits<double>::infinity ();
  for (Eigen::Index j = 0; j < n; ++j)
    if (j != i)
      dmin = std::min (dmin, d2 (i, j));
  for (int it = 0; it < 200; ++it)
  {
    double sum = 0.0, sum_dp = 0.0;
    for (Eigen::Index j = 0; j < n; ++j)
    {
      if (j == i)
      {
        p[j] = 0.0;
        continue;
      }
      const double v = std::exp (-(d2 (i, j) - dmin) * beta);
      p[j] = v;
      sum += v;
      sum_dp += (d2 (i, j) - dmin) * v;
    }
    const double h = std::log (sum) + beta * sum_dp / sum;
    const double diff = h - log_perp;
    if (std::abs (diff) < 1e-5)
      break;
    if (diff > 0.0)
    {
      lo = beta;
      beta = std::isinf (hi) ? beta * 2.0 : (beta + hi) / 2.0;
    }
    else
    {
      hi = beta;
      beta = (beta + lo) / 2.0;
    }
  }
  p /= p.sum ();
}
} // namespace

bool
computeTsne (const Eigen::MatrixXd& data, Eigen::MatrixXd& embedding, const TsneParameters& params, std::string* error)
{
  const Eigen::Index n = data.rows ();
  embedding = Eigen::MatrixXd::Zero (n, 2);
  if (!data.allFinite ())
  {
    if (error)
      *error = "computeTsne: the data has non-finite values";
    embedding.resize (0, 2);
    return false;
  }
  if (n <= 1)
    return true;
  if (!(params.perplexity > 0.0) || params.iterations < 1 || !(params.learning_rate > 0.0))
  {
    if (error)
      *error = "computeTsne: perplexity, iterations and learning rate must be positive";
    embedding.resize (0, 2);
    return false;
  }
  const double perp = std::max (1.0, std::min (params.perplexity, (static_cast<double> (n) - 1.0) / 3.0));

  // Squared distances.
  const Eigen::VectorXd sq = data.rowwise ().squaredNorm ();
  Eigen::MatrixXd d2 = (-2.0 * data * data.transpose ()).colwise () + sq;
  d2.rowwise () += sq.transpose ();
  d2 = d2.cwiseMax (0.0);

  Eigen::MatrixXd p (n, n);
  const double log_perp = std::log (perp);
  Eigen::RowVectorXd row;
  for (Eigen::Index i = 0; i < n; ++i)
  {
    conditionalRow (d2, i, log_perp, row);
    p.row (i) = row;
  }
  p = (p + p.transpose ()) / (2.0 * static_cast<double> (n));
  p = p.cwiseMax (1e-12);
  p.diagonal ().setZero ();

  // PCA initialization, scaled to std 1e-4 along the first axis; the sign of
  // each axis is fixed (largest loading positive) and a tiny deterministic
  // jitter separates coincident points and 1-D data.
  const Eigen::RowVectorXd mean = data.colwise ().mean ();
  const Eigen::MatrixXd centered = data.rowwise () - mean;
  Eigen::MatrixXd y = Eigen::MatrixXd::Zero (n, 2);
  if (data.cols () > 0)
  {
    const Eigen::MatrixXd cov = centered.transpose () * centered;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es (cov);
    const Eigen::Index d = data.cols ();
    for (int a = 0; a < 2 && a < d; ++a)
    {
      Eigen::VectorXd v = es.eigenvectors ().col (d - 1 - a);
      Eigen::Index arg;
      v.cwiseAbs ().maxCoeff (&arg);
      if (v[arg] < 0.0)
        v = -v;
      y.col (a) = centered * v;
    }
  }
  double sd = std::sqrt ((y.col (0).array () - y.col (0).mean ()).square ().mean ());
  if (!(sd > 0.0))
    sd = 1.0;
  y *= 1e-4 / sd;
  for (Eigen::Index i = 0; i < n; ++i)
  {
    const double t = static_cast<double> (i);
    y (i, 0) += 1e-6 * (std::fmod (t * 0.6180339887498949, 1.0) - 0.5);
    y (i, 1) += 1e-6 * (std::fmod (t * 0.7548776662466927, 1.0) - 0.5);
  }

  Eigen::MatrixXd update = Eigen::MatrixXd::Zero (n, 2);
  Eigen::MatrixXd gains = Eigen::MatrixXd::Ones (n, 2);
  Eigen::MatrixXd num (n, n);
  Eigen::MatrixXd grad (n, 2);
  for (int it = 0; it < params.iterations; ++it)
  {
    const double exag = it < params.exaggeration_iterations ? params.early_exaggeration : 1.0;
    const double momentum = it < params.exaggeration_iterations ? 0.5 : 0.8;
    double z = 0.0;
    for (Eigen::Index i = 0; i < n; ++i)
    {
      num (i, i) = 0.0;
      for (Eigen::Index j = i + 1; j < n; ++j)
      {
        const double dx = y (i, 0) - y (j, 0), dy = y (i, 1) - y (j, 1);
        const double v = 1.0 / (1.0 + dx * dx + dy * dy);
        num (i, j) = v;
        num (j, i) = v;
        z += 2.0 * v;
      }
    }
    grad.setZero ();
    for (Eigen::Index i = 0; i < n; ++i)
    {
      double gx = 0.0, gy = 0.0;
      for (Eigen::Index j = 0; j < n; ++j)
      {
        if (j == i)
          continue;
        const double m = (exag * p (i, j) - num (i, j) / z) * num (i, j);
        gx += m * (y (i, 0) - y (j, 0));
        gy += m * (y (i, 1) - y (j, 1));
      }
      grad (i, 0) = 4.0 * gx;
      grad (i, 1) = 4.0 * gy;
    }
    for (Eigen::Index i = 0; i < n; ++i)
      for (int a = 0; a < 2; ++a)
      {
        double& g = gains (i, a);
        g = (grad (i, a) > 0.0) != (update (i, a) > 0.0) ? g + 0.2 : g * 0.8;
        g = std::max (g, 0.01);
        update (i, a) = momentum * update (i, a) - params.learning_rate * g * grad (i, a);
        y (i, a) += update (i, a);
      }
    y.rowwise () -= y.colwise ().mean ();
  }
  embedding = y;
  return true;
}

double
knnPurity (const Eigen::MatrixXd& embedding, const std::vector<std::size_t>& labels, std::size_t k)
{
  const std::size_t n = static_cast<std::size_t> (embedding.rows ());
  if (n < 2 || labels.size () != n || k == 0)
    return std::numeric_limits<double>::quiet_NaN ();
  k = std::min (k, n - 1);
  const std::size_t nl = *std::max_element (labels.begin (), labels.end ()) + 1;
  std::size_t pure = 0;
  std::vector<std::pair<double, std::size_t>> d;
  for (std::size_t i = 0; i < n; ++i)
  {
    d.clear ();
    for (std::size_t j = 0; j < n; ++j)
      if (j != i)
        d.emplace_back ((embedding.row (i) - embedding.row (j)).squaredNorm (), j);
    std::partial_sort (d.begin (), d.begin () + k, d.end ());
    std::vector<std::size_t> count (nl, 0);
    for (std::size_t a = 0; a < k; ++a)
      ++count[labels[d[a].second]];
    bool strict = true;
    for (std::size_t l = 0; l < nl; ++l)
      if (l != labels[i] && count[l] >= count[labels[i]])
        strict = false;
    pure += strict ? 1 : 0;
  }
  return static_cast<double> (pure) / static_cast<double> (n);
}

RegionGrid
computeRegionGrid (const Eigen::MatrixXd& embedding, const std::vector<std::size_t>& labels, std::size_t num_labels,
                   std::size_t k, int cols, int rows)
{
  RegionGrid g;
  const std::size_t n = static_cast<std::size_t> (embedding.rows ());
  if (n == 0 || labels.size () != n || cols < 1 || rows < 1 || num_labels == 0 || embedding.cols () != 2)
    return g;
  k = std::max<std::size_t> (1, std::min (k, n));
  const Eigen::Vector2d lo = embedding.colwise ().minCoeff ().transpose ();
  const Eigen::Vector2d hi = embedding.colwise ().maxCoeff ().transpose ();
  // A margin of 5 % so that border points sit inside coloured cells.
  const Eigen::Vector2d span = (hi - lo).cwiseMax (1e-9);
  g.min_x = lo.x () - 0.05 * span.x ();
  g.min_y = lo.y () - 0.05 * span.y ();
  g.cell_w = 1.1 * span.x () / cols;
  g.cell_h = 1.1 * span.y () / rows;
  g.cols = cols;
  g.rows = rows;
  g.majority.assign (static_cast<std::size_t> (cols) * rows, 0);
  g.share.assign (static_cast<std::size_t> (cols) * rows, 0.0);
  std::vector<std::pair<double, std::size_t>> d (n);
  std::vector<std::size_t> count (num_labels);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
    {
      const Eigen::Vector2d centre (g.min_x + (c + 0.5) * g.cell_w, g.min_y + (r + 0.5) * g.cell_h);
      for (std::size_t j = 0; j < n; ++j)
        d[j] = {(embedding.row (j).transpose () - centre).squaredNorm (), j};
      std::partial_sort (d.begin (), d.begin () + k, d.end ());
      std::fill (count.begin (), count.end (), 0);
      for (std::size_t a = 0; a < k; ++a)
        if (labels[d[a].second] < num_labels)
          ++count[labels[d[a].second]];
      const std::size_t best =
          static_cast<std::size_t> (std::max_element (count.begin (), count.end ()) - count.begin ());
      const std::size_t cell = static_cast<std::size_t> (r) * cols + c;
      g.majority[cell] = best;
      g.share[cell] = static_cast<double> (count[best]) / static_cast<double> (k);
    }
  return g;
}

} // namespace evaluation
} // namespace shape_motif
} // namespace pcl
