#pragma once
// The band of a DMO free set near some seed vertices (adapt_grid: the relax sweeps after the boundary pull and after
// each boundary-fitting round move only what the boundary's change can reach).

#include <span>
#include <vector>

#include "bsgen/dmo/dmo.hpp"

namespace bsgen {

/// The vertices of `candidates` at most `radius` ring steps from a vertex of `seeds` (a step goes from a vertex to
/// a neighbour in its fan, candidate or not, so isolated and non-manifold vertices are not passed through; a seed is
/// 0 steps from itself), in the order of `candidates`, duplicates kept. radius < 0 returns all candidates.
/// Inputs: the one-rings of the mesh, seeds and candidates as vertex indices. Deterministic (breadth-first,
/// sequential). Throws std::invalid_argument for an index outside [0, n_vertices).
std::vector<int> ring_band(const OneRings& rings, std::span<const int> seeds, std::span<const int> candidates,
                           int radius);

} // namespace bsgen
