// nauty's macros (TRUE, FALSE, set, graph, ...) stay in this file.
#include "nauty_oracle.h"

#include <algorithm>
#include <numeric>

#include <nauty.h>

namespace shape_motif_test
{
std::vector<std::uint64_t>
nautyKey (const std::vector<std::uint32_t>& words, const std::vector<std::vector<std::uint32_t>>& adjacency)
{
  const int n = static_cast<int> (words.size ());
  if (n == 0)
    return {0};
  const int m = SETWORDSNEEDED (n);
  std::vector<graph> g (static_cast<std::size_t> (m) * n), canon (g.size ());
  EMPTYGRAPH (g.data (), m, n);
  for (int a = 0; a < n; ++a)
    for (const auto b : adjacency[static_cast<std::size_t> (a)])
      ADDONEEDGE (g.data (), a, static_cast<int> (b), m);
  // Colour cells: the vertices sorted by word, a cell per distinct word.
  std::vector<int> lab (static_cast<std::size_t> (n)), ptn (lab.size ()), orbits (lab.size ());
  std::iota (lab.begin (), lab.end (), 0);
  std::stable_sort (lab.begin (), lab.end (), [&] (int a, int b) { return words[a] < words[b]; });
  for (int i = 0; i < n; ++i)
    ptn[i] = i + 1 < n && words[lab[i]] == words[lab[i + 1]] ? 1 : 0;
  DEFAULTOPTIONS_GRAPH (options);
  options.getcanon = TRUE;
  options.defaultptn = FALSE;
  statsblk stats;
  densenauty (g.data (), lab.data (), ptn.data (), orbits.data (), &options, &stats, m, n, canon.data ());
  std::vector<std::uint64_t> key{static_cast<std::uint64_t> (n)};
  for (int i = 0; i < n; ++i)
    key.push_back (words[lab[i]]);
  for (const auto w : canon)
    key.push_back (static_cast<std::uint64_t> (w));
  return key;
}
} // namespace shape_motif_test
