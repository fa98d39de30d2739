// Time per motif key: the package's canonical form against nauty's canonical
// labelling (densenauty with word colours), on random connected motif graphs
// of the sizes a hierarchy creates. Not run by CTest; prints a table.
// Usage: bench_canonical_form [graphs per row, default 20000]
#include "motif/canonical_form.h"
#include "motif_graphs.h"
#include "nauty_oracle.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>

using namespace shape_motif_test;

namespace
{
/// Median over 5 runs of the mean time per key (ns) of \a key over \a graphs.
template <typename Key>
double
nsPerKey (const std::vector<LabelledGraph>& graphs, Key key)
{
  std::vector<double> runs;
  std::size_t sink = 0;
  for (int r = 0; r < 5; ++r)
  {
    const auto t0 = std::chrono::steady_clock::now ();
    for (const auto& g : graphs)
      sink += key (g).size ();
    runs.push_back (std::chrono::duration<double, std::nano> (std::chrono::steady_clock::now () - t0).count () /
                    static_cast<double> (graphs.size ()));
  }
  std::sort (runs.begin (), runs.end ());
  if (sink == 0)
    std::printf ("(no keys)\n");
  return runs[2];
}
} // namespace

int
main (int argc, char** argv)
{
  const int count = argc > 1 ? std::atoi (argv[1]) : 20000;
  if (count <= 0)
  {
    std::fprintf (stderr, "usage: bench_canonical_form [graphs per row > 0]\n");
    return 2;
  }
  std::printf ("vertices  words  ours_ns  nauty_ns  nauty/ours\n");
  std::mt19937 rng (1);
  for (std::uint32_t n = 1; n <= 8; ++n)
    for (const std::uint32_t alphabet : {2u, 128u})
    {
      std::vector<LabelledGraph> graphs;
      for (int i = 0; i < count; ++i)
        graphs.push_back (randomMotifGraph (n, alphabet, 0.3, rng));
      const double ours = nsPerKey (graphs, [] (const LabelledGraph& g) {
        return pcl::shape_motif::internal::canonicalLabeledGraph (g.words, g.adjacency);
      });
      const double theirs = nsPerKey (graphs, [] (const LabelledGraph& g) { return nautyKey (g.words, g.adjacency); });
      std::printf ("%8u  %5u  %7.0f  %8.0f  %10.2f\n", n, alphabet, ours, theirs, theirs / ours);
    }
  return 0;
}
