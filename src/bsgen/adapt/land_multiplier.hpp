#pragma once
// The land multiplier of the interior density DMO (adapt_grid step 1): outside the water the target size h is
// inflated, which pulls elements from land into the water, so that less of the grid is masked.

#include "bsgen/fields/coastline.hpp"
#include "bsgen/fields/scalar_grid.hpp"

namespace bsgen {

/// The factor by which h is multiplied at p: 1 in the water and on the coast, 1 + (factor − 1)·min(1, sdf/h) on land
/// (sdf > 0), except on a small island (|area| < spared_area·h²), whose inflated elements would no longer resolve it:
/// there 1. Sampled on a grid over `size`'s box with about `target_nodes` nodes (at least 2 × 2, at most the size
/// grid's own), whose bilinear value is the multiplier used (it only has to resolve the block grid's elements, and one
/// signed distance per size-field node cost more than the DMO itself on fine fields).
/// Inputs: the size field h (non-empty), the coastline (non-empty), factor ≥ 1, spared_area ≥ 0.
/// Every node's value is the one the definition gives from its own nearest-coast query, but most nodes need none:
/// |sdf| is 1-Lipschitz, so the column's last queried node bounds sdf within the distance walked since. A node
/// surely in the water keeps 1; one surely κ·h onto land gets `factor`, since its land holds a disc of radius ≥ κ·h,
/// so an island there has an area ≥ π κ² h² = max(π, spared_area)·h² and is not spared (κ = max(1, √(spared/π))).
/// Deterministic whatever the thread count. Throws std::invalid_argument on an empty field or coastline or a factor
/// below 1 or a negative spared area.
ScalarGrid land_multiplier(const ScalarGrid& size, const Coastline& coast, double factor, double spared_area,
                           double target_nodes);

} // namespace bsgen
