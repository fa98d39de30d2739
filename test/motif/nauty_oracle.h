#pragma once
// nauty's canonical labelling (Debian's libnauty2-dev) of a word-labelled
// graph, as an oracle for the package's own canonical form: two graphs have
// equal nauty keys iff they are isomorphic as labelled graphs.

#include <cstdint>
#include <vector>

namespace shape_motif_test
{
/// [n, words in canonical order, the canonical adjacency matrix's set words]
/// from nauty's densenauty with the vertices coloured by word (one cell per
/// distinct word, cells in word order).
std::vector<std::uint64_t>
nautyKey (const std::vector<std::uint32_t>& words, const std::vector<std::vector<std::uint32_t>>& adjacency);
} // namespace shape_motif_test
