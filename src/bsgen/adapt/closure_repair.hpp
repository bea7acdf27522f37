#pragma once
// The local closure checked again after the boundary has moved (adapt_grid, after fitting and polish). Masking
// decides on the refined grid before any vertex reaches the coast; fitting then moves the active boundary onto it,
// and a triangle that held water on one side of a jetty can end up spanning it, or a triangle at a headland can end
// up wholly on land with its three vertices on the coast around the tip. At the current positions this masks every
// active triangle that is a bridge (adapt/water_closure.hpp), that holds less than `land_fraction` of its area in the
// input's water, and the side with less water of every conflict edge between two active triangles; a land triangle
// stays only where its water carries a strait from one active neighbour to another, masking it would cut the active
// grid there, and it still holds `strait_fraction` of water (a strait narrower than that closes, and the report says
// so).
// Then every vertex keeps its largest active fan (masking never makes a vertex non-manifold in the result). Masking
// moves nothing, so the grid stays as untangled as it was.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "bsgen/fields/input_water.hpp"
#include "bsgen/fields/water_pieces.hpp"
#include "bsgen/geometry/vec2.hpp"

namespace bsgen {

struct ClosureRepairOptions {
  double closure_distance = 2.0; ///< as MaskOptions::closure_distance
  /// Active triangles with less of their area in the water than this are masked (the topology audit counts those
  /// under 10 % as land triangles).
  double land_fraction = 0.15;
  /// ... except a triangle whose water carries a strait that masking it would cut: it stays down to this fraction.
  double strait_fraction = 0.11;
};

struct ClosureRepairResult {
  int bridges = 0;   ///< active bridges masked
  int conflicts = 0; ///< triangles masked for conflict edges
  int land = 0;      ///< land triangles masked
  int kept_land = 0; ///< land triangles kept: they carry a strait that masking them would cut
  int manifold = 0;  ///< triangles of smaller fans masked afterwards
  int masked() const { return bridges + conflicts + land + manifold; }
};

/// One repair pass (see above) on `active` (per triangle of `tris`, updated), deciding for the active triangles flagged
/// in `check` (all active ones when empty); their active neighbours' water is computed too, for the edges between
/// them. `neighbours[t][k]` is the triangle across edge k (−1 on the grid boundary); `hint` (one per triangle, or
/// empty) marks what is known without clipping (water_hints). `pieces`, when given, receives the pieces at the
/// current positions of the triangles looked at (the others have none). Deterministic.
ClosureRepairResult repair_closure(std::span<const Vec2> xy, std::span<const std::array<int, 3>> tris,
                                  std::span<const std::array<int, 3>> neighbours, std::vector<std::uint8_t>& active,
                                  const InputWater& water, std::span<const WaterHint> hint,
                                  std::span<const std::uint8_t> check, const ClosureRepairOptions& options = {},
                                  WaterPieces* pieces = nullptr, std::vector<int>* masked = nullptr);
// `masked`, when given, receives the triangles this pass masked, ascending.

} // namespace bsgen
