#pragma once
// Clipping of sliver ears after boundary fitting (adapt_grid step 6).
//
// An "ear" is an active triangle with two of its edges on the active boundary. Its three vertices sit on the coast
// after fitting, so no vertex move can improve it: it is a tip of water (a bay end, a delta arm) narrower than the
// grid resolves. Below the quality floor it is masked; the active coast then cuts the tip's corner by one element.
// Masking an ear never makes a vertex non-manifold (its base vertices keep one boundary gap each, its apex leaves the
// active set) and never disconnects the active region (the ear hangs on its base edge alone).

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "bsgen/adapt/boundary_fitting.hpp"
#include "bsgen/dmo/dmo.hpp"
#include "bsgen/geometry/vec2.hpp"

namespace bsgen {

/// Masks every active ear whose mean ratio is below `floor`, then the ears that this uncovers, in FIFO order seeded
/// by ascending triangle index (deterministic). An ear stays when its base neighbour would be left without another
/// active neighbour (clipping would isolate it) or when a vertex's fan is not manifold.
/// Inputs: positions, the grid's CCW triangles, their one-rings and fan slots (build_one_rings, build_fan_triangles
/// on the same triangles), `active` per triangle (updated in place).
/// Returns the number of triangles masked. Throws nothing beyond std::bad_alloc.
int clip_sliver_ears(std::span<const Vec2> xy, std::span<const std::array<int, 3>> tris, const OneRings& rings,
                     const FanTriangles& slots, std::vector<std::uint8_t>& active, double floor);

} // namespace bsgen
