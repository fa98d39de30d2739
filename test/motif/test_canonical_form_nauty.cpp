// The package's canonical form of word-labelled motif graphs against nauty's
// canonical labelling: on random connected graphs of 1-9 vertices, from one
// word (all vertices alike, the hardest case) to many, both give isomorphic
// copies the same key, and two graphs share a package key exactly when they
// share a nauty key.
#include "motif/canonical_form.h"
#include "motif_graphs.h"
#include "nauty_oracle.h"

#include <gtest/gtest.h>

#include <map>

using namespace pcl::shape_motif;
using namespace shape_motif_test;

TEST (MotifCanonicalFormNauty, SameIsomorphismClassesAsNauty)
{
  std::mt19937 rng (7);
  std::size_t pairs = 0, isomorphic_pairs = 0;
  for (std::uint32_t n = 1; n <= 9; ++n)
    for (const std::uint32_t alphabet : {1u, 2u, 4u, 128u})
      for (const double density : {0.0, 0.3, 0.7})
      {
        std::vector<internal::MotifKey> ours;
        std::vector<std::vector<std::uint64_t>> theirs;
        for (int i = 0; i < 30; ++i)
        {
          const LabelledGraph g = randomMotifGraph (n, alphabet, density, rng);
          const LabelledGraph h = relabelled (g, rng);
          ours.push_back (internal::canonicalLabeledGraph (g.words, g.adjacency));
          theirs.push_back (nautyKey (g.words, g.adjacency));
          ASSERT_EQ (internal::canonicalLabeledGraph (h.words, h.adjacency), ours.back ())
              << "n " << n << " alphabet " << alphabet << " density " << density;
          ASSERT_EQ (nautyKey (h.words, h.adjacency), theirs.back ());
        }
        for (std::size_t a = 0; a < ours.size (); ++a)
          for (std::size_t b = a + 1; b < ours.size (); ++b)
          {
            ++pairs;
            isomorphic_pairs += theirs[a] == theirs[b];
            ASSERT_EQ (ours[a] == ours[b], theirs[a] == theirs[b])
                << "n " << n << " alphabet " << alphabet << " density " << density << " graphs " << a << ", " << b;
          }
      }
  // The draw must hold isomorphic pairs that are not copies, or the check says little.
  EXPECT_GT (isomorphic_pairs, pairs / 50) << isomorphic_pairs << " of " << pairs;
}
