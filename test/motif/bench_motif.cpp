// Timing of the motif engine on synthetic object graphs (not a test):
//   bench_motif [noise=0.3] [base_per_category=40] [factors=1,4,16]
// Trains on base * factor objects per category, classifies 90 held-out
// objects one by one, prints CPU time, JS evaluations, accuracy and sizes.

#include <pcl_shape_motif/motif_ensemble.h>

#include "motif_test_utils.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <sstream>

using namespace pcl::shape_motif;

int
main (int argc, char** argv)
{
  const double noise = argc > 1 ? std::atof (argv[1]) : 0.3;
  const std::size_t base = argc > 2 ? std::strtoul (argv[2], nullptr, 10) : 40;
  std::vector<std::size_t> factors{1, 4, 16};
  if (argc > 3)
  {
    factors.clear ();
    std::stringstream ss (argv[3]);
    std::string f;
    while (std::getline (ss, f, ','))
      factors.push_back (std::strtoul (f.c_str (), nullptr, 10));
  }
  test::SyntheticWorld world (11);
  world.noise = noise;
  std::mt19937 test_rng (200);
  std::vector<ObjectGraph> queries;
  std::vector<int> truth;
  for (int i = 0; i < 30; ++i)
    for (int c = 0; c < 3; ++c)
    {
      queries.push_back (world.sample (c, test_rng));
      truth.push_back (c);
    }
  for (const auto f : factors)
  {
    std::mt19937 rng (100);
    std::vector<ObjectGraph> objects;
    std::vector<int> labels;
    for (std::size_t i = 0; i < base * f; ++i)
      for (int c = 0; c < 3; ++c)
      {
        objects.push_back (world.sample (c, rng));
        labels.push_back (c);
      }
    MotifEnsemble e;
    e.setCategoryNames ({"a", "b", "c"});
    const auto w0 = std::chrono::steady_clock::now ();
    const std::clock_t t0 = std::clock ();
    if (!e.train (objects, labels))
      return 1;
    const double train_cpu = 1000.0 * (std::clock () - t0) / CLOCKS_PER_SEC;
    const double train_wall =
        std::chrono::duration<double, std::milli> (std::chrono::steady_clock::now () - w0).count ();
    const std::string blob = e.toBytes ();
    std::size_t correct = 0;
    std::uint64_t evals = 0;
    const std::clock_t c0 = std::clock ();
    for (std::size_t i = 0; i < queries.size (); ++i)
    {
      MotifEnsembleResult r;
      e.classify (queries[i], r);
      correct += r.label == truth[i];
      for (const auto& h : r.hierarchies)
        evals += h.kernel_evaluations;
    }
    const double classify_cpu = 1000.0 * (std::clock () - c0) / CLOCKS_PER_SEC / queries.size ();
    std::size_t prototypes = 0, vertices = 0, edges = 0;
    for (std::size_t h = 0; h < e.getNumberOfHierarchies (); ++h)
      for (std::size_t l = 1; l <= e.getHierarchy (h).getNumberOfLevels (); ++l)
      {
        const auto s = e.getHierarchy (h).getLevelSize (l);
        prototypes += s.prototypes;
        vertices += s.vertices;
        edges += s.edges;
      }
    std::printf (
        "noise %.2f train %zu objects: train %.0f ms wall / %.0f ms CPU, model %.2f MB (%zu vertices, %zu edges, "
        "%zu prototypes); classify %.2f ms CPU/object, %.0f JS evals/object, accuracy %.3f\n",
        noise, objects.size (), train_wall, train_cpu, blob.size () / 1048576.0, vertices, edges, prototypes,
        classify_cpu, static_cast<double> (evals) / queries.size (), static_cast<double> (correct) / queries.size ());
    std::fflush (stdout);
  }
  return 0;
}
