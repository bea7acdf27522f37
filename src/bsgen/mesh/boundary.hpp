#pragma once
// Boundary types of an ocean domain, and their mapping to ADCIRC IBTYPE codes and to the ExaStencils/GHODDESS codes.

#include <cstdint>
#include <string_view>

namespace bsgen {

/// What a boundary edge of the domain is. The order is stable: it is written as an integer into .vtu/UGRID files.
enum class BoundaryKind : std::uint8_t {
  Interior = 0,  ///< not a boundary edge
  OpenSea = 1,   ///< elevation-specified open boundary (ADCIRC NOPE segments)
  Land = 2,      ///< mainland / external no-flow boundary (IBTYPE 0, 10, 20, …)
  Island = 3,    ///< internal no-flow boundary around an island (IBTYPE 1, 11, 21)
  River = 4,     ///< specified normal flux (IBTYPE 2, 12, 22, 52; NOPE segment flagged 100)
  Radiation = 5, ///< radiation / outflow (IBTYPE 30, 32; fort.17 radiation edges)
  Barrier = 6,   ///< external or internal barrier / weir (IBTYPE 3, 13, 23, 4, 24, 5, 25, 64)
  Other = 7,     ///< any other listed type (e.g. generic boundaries)
};

inline constexpr int kBoundaryKindCount = 8;

std::string_view to_string(BoundaryKind kind);

/// Land and Island: the no-flow walls that stages may bridge, merge or cut (open sea, rivers and barriers carry
/// forcing or structure and stay as they are).
constexpr bool is_wall(BoundaryKind k) { return k == BoundaryKind::Land || k == BoundaryKind::Island; }

/// The kind of a wall that replaces walls a and b: Land if either is Land (a coast stays a coast), else Island.
constexpr BoundaryKind merged_wall_kind(BoundaryKind a, BoundaryKind b) {
  return a == BoundaryKind::Land || b == BoundaryKind::Land ? BoundaryKind::Land : BoundaryKind::Island;
}

/// Classifies an ADCIRC land-boundary IBTYPE (NBOU segments). Unknown codes map to Other.
BoundaryKind kind_from_ibtype(int ibtype);

/// Number of extra columns after the node id on each node line of a land segment with this IBTYPE
/// (3/13/23: BARLANHT BARLANCFSP; 4/24/64: IBCONN BARINHT BARINCFSB BARINCFSP; 5/25: + PIPEHT PIPECOEF PIPEDIAM).
int ibtype_extra_columns(int ibtype);

/// True for internal barriers whose node lines pair each node with a node on the other side (IBCONN).
bool ibtype_has_paired_node(int ibtype);

/// The boundary code the authors' code and ExaStencils/GHODDESS use (LAND −100, ISLAND −101, OPEN_SEA −1100, RIVER
/// −1101, RADIATION −1102); barriers and other land types are written as LAND, Interior as 0.
int exastencils_code(BoundaryKind kind);

/// The masked-element code of the ExaStencils mask files.
inline constexpr int kExastencilsMasked = -5000;

} // namespace bsgen
