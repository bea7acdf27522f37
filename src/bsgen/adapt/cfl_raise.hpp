#pragma once
// Raising the smallest CFL quotients of the active grid (after adapt_grid, before the attributes). An explicit
// solver's time step follows the smallest Δx/√H of all active triangles (metrics/cfl.hpp, rule MinEdge), so a few
// squeezed triangles (a block laid across a river narrower than itself, the rows of a block bent round a harbour
// entrance) set it for the whole run. The density DMO does not see depth, and the mean ratio does not see size.
//
// Here only the vertices near triangles below the target move: every interior vertex (closed fan, all its triangles
// active) within `rings` rings of an active triangle whose quotient is under the target is moved, one after the
// other in index order, to the best of grid×grid candidates on a box that shrinks over `levels` levels (like DMO), by
// the lexicographic objective (smallest min(1, c/target) over its fan, then smallest mean ratio), with the depth at
// each candidate from `depth_at`. A move is taken only if it raises the fan's smallest quotient, keeps every fan
// triangle counter-clockwise and keeps the fan's smallest mean ratio at or above min(quality_floor, its value before).
// With the input's water and coast (CflWaterGuard), the active-boundary vertices on a Land or Island contour among
// them slide along it instead, to the best of the points up to half their shortest spoke either way that keeps
// their whole fan (masked triangles included) counter-clockwise: crowded fitted vertices are short edges along the
// coast that no interior move lengthens.
// Rounds repeat with the triangles below the target at the new positions until none is left or nothing moves.
// A vertex whose closed fan stays counter-clockwise cannot fold the grid, and a slid vertex stays on its contour, so
// masks and the fitted coast stay as they were. The water topology could still change where an active triangle lies
// over land the grid does not resolve (a jetty under the active grid, an unresolved island) or where a slid vertex
// passes a narrow neck: with the input's water (CflWaterGuard), every round's moves are checked with masking's own
// closure rule (adapt/water_closure.hpp) on the triangles they touch, and the vertices of a triangle that became a
// bridge, gained a conflict edge or lost water below `land_fraction` go back (with any neighbour whose triangle the
// return inverts).
//
// Sequential and in index order: the result does not depend on the thread count.

#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "bsgen/fields/coastline.hpp"
#include "bsgen/fields/input_water.hpp"
#include "bsgen/geometry/vec2.hpp"

namespace bsgen {

struct CflRaiseOptions {
  /// Raise the quotients at all (`--no-cfl-raise` turns it off).
  bool enabled = true;
  /// The target as a factor on the input's smallest quotient, scaled by min(1, √(element_ratio × input triangles /
  /// (N_B·U))): the input's time step up to element_ratio times its element count, beyond it the drop that the
  /// extra resolution itself implies. ≤ 0: no target (nothing moves).
  double target_factor = 0.9;
  double element_ratio = 3.0;
  /// Free vertices: those within this many vertex rings of a triangle below the target. ≥ 1.
  int rings = 3;
  /// Rounds over the free vertices, at most. ≥ 1.
  int rounds = 12;
  /// Also slide active-boundary vertices along the coast they are on (Land and Island contours, with a water guard
  /// only): fitted vertices crowded together along a coast are short edges no interior move can lengthen.
  bool slide = true;
  /// Candidates per axis and levels of box refinement per vertex update (as DmoParams grid_size and depth).
  int grid = 7;
  int levels = 3;
  /// A move never leaves a fan triangle below min(q, the fan's smallest mean ratio before the move), q the larger of
  /// quality_floor and the smallest mean ratio of all active triangles (so the grid's minimum never drops).
  double quality_floor = 0.4;
  /// Throws OptionError naming the first impossible value.
  void validate() const;
};

/// The target quotient for an input whose smallest wet quotient is `input_min` over `input_triangles` triangles and a
/// grid of `grid_triangles` = N_B·U (0 where options.target_factor ≤ 0 or input_min is not a positive number).
double cfl_target(const CflRaiseOptions& options, double input_min, std::size_t input_triangles,
                  std::size_t grid_triangles);

/// The input's water, to keep the closure (see above); the thresholds as masking's (MaskOptions::closure_distance,
/// AdaptClosureOptions::land_fraction).
struct CflWaterGuard {
  const InputWater* water = nullptr;
  const Coastline* coast = nullptr;
  double closure_distance = 2.0;
  double land_fraction = 0.15;
};

struct CflRaiseResult {
  double target = 0.0;     ///< c* (0: none)
  double min_before = 0.0; ///< smallest active quotient before (NaN without wet active triangles)
  double min_after = 0.0;
  int below_before = 0; ///< active triangles under the target, before and after
  int below_after = 0;
  int free_vertices = 0;  ///< distinct vertices that were free in some round
  int moved_vertices = 0; ///< distinct vertices moved (and kept)
  int returned = 0;       ///< vertex moves undone by the water guard
  int rounds = 0;
  double seconds = 0.0;
};

/// Moves interior vertices of `xy` (see above) so that the active triangles' smallest CFL quotient rises towards
/// `target`; `depth` (one per vertex, metres, positive down; ≤ 0 is dry) is updated with depth_at for every moved
/// vertex. `active` has one flag per triangle. Triangles with a dry vertex are not raised (their quotient is NaN) but
/// must stay counter-clockwise like the others. Precondition: the grid is untangled (check_block_grid); it stays so.
/// `guard`, when given with a water and a coast, keeps the water closure (above).
/// Throws OptionError for invalid options; std::invalid_argument for inconsistent sizes.
CflRaiseResult raise_cfl(std::vector<Vec2>& xy, std::span<const std::array<int, 3>> triangles,
                         const std::vector<std::uint8_t>& active, std::vector<double>& depth,
                         const std::function<double(Vec2)>& depth_at, double target,
                         const CflRaiseOptions& options = {}, const CflWaterGuard* guard = nullptr);

} // namespace bsgen
