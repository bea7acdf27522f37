#pragma once
// The water inside each triangle of a grid: the connected components ("pieces") of triangle ∩ Ω, with their areas,
// their water bodies, the input triangles they consist of, and where they touch the triangle's edges. Two pieces of
// neighbouring triangles are the same water exactly when they touch their shared edge along a common interval, so
// the pieces and these contacts form the input's water connectivity as the grid sees it (exact: a strait narrower
// than any element is a chain of pieces, a jetty narrower than any element separates two).
//
// A piece of triangle t is a set of input triangles τ overlapping t, joined when they share an input edge that passes
// through t's interior (τ ∩ t is convex, so each τ belongs to one piece). Its contact with edge k of t is the union of
// the intervals τ ∩ edge k of its members, as parameters along the edge from its smaller node index to its larger,
// so the two triangles of an edge compute the same numbers.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "bsgen/fields/coastline.hpp"
#include "bsgen/fields/input_water.hpp"
#include "bsgen/geometry/vec2.hpp"

namespace bsgen {

/// How a triangle lies against the water, when known without clipping (from a signed distance bound).
enum class WaterHint : std::int8_t { Unknown = 0, AllWater = -1, AllLand = 1 };

struct WaterContact {
  int edge = 0;  ///< edge k of the triangle: corners k → k+1
  double s0 = 0; ///< interval along the edge (canonical direction, see above), 0 ≤ s0 < s1 ≤ 1
  double s1 = 0;
};

struct WaterPieces {
  std::vector<int> piece_start;   ///< per triangle t: its pieces are [piece_start[t], piece_start[t+1])
  std::vector<double> area;       ///< per piece: area of the water (m²)
  std::vector<int> body;          ///< per piece: water body (InputWater::body)
  std::vector<int> member_start;  ///< per piece: its input triangles are members[member_start[p] .. [p+1]);
  std::vector<int> members;       ///<   empty for the single piece of a triangle given as AllWater
  std::vector<int> contact_start; ///< per piece: contacts[contact_start[p] .. [p+1]), by edge, then s0
  std::vector<WaterContact> contacts;
  std::vector<double> water_area; ///< per triangle: sum of its pieces' areas

  int num_pieces(int t) const { return piece_start[t + 1] - piece_start[t]; }
  std::span<const int> members_of(int p) const {
    return {members.data() + member_start[p], static_cast<std::size_t>(member_start[p + 1] - member_start[p])};
  }
  std::span<const WaterContact> contacts_of(int p) const {
    return {contacts.data() + contact_start[p], static_cast<std::size_t>(contact_start[p + 1] - contact_start[p])};
  }
};

/// The pieces of every triangle (counter-clockwise, over `nodes`). `hint`, empty or one per triangle, skips the
/// clipping where it is known that a triangle is all water (one piece, touching its three edges along their whole
/// length, body from the input triangle at its centroid) or all land (no piece). Parallel (OpenMP), deterministic.
WaterPieces water_pieces(std::span<const Vec2> nodes, std::span<const std::array<int, 3>> triangles,
                         const InputWater& water, std::span<const WaterHint> hint = {});

/// The water area of every triangle (m²): water_pieces(…).water_area without the pieces (no grouping, no contacts),
/// for callers that need only how much of each triangle is wet. `hint` as for water_pieces. Parallel, deterministic.
std::vector<double> water_areas(std::span<const Vec2> nodes, std::span<const std::array<int, 3>> triangles,
                                const InputWater& water, std::span<const WaterHint> hint = {});

/// Hints for the triangles flagged in `which` (others AllLand, i.e. skipped): Unknown where a contour segment meets the
/// closed triangle (exact), else AllWater or AllLand by the side of its centroid, decided once for every group of
/// such triangles joined by edges (`neighbours` as triangle_neighbours; computed when empty). Parallel, deterministic.
std::vector<WaterHint> water_hints(std::span<const Vec2> nodes, std::span<const std::array<int, 3>> triangles,
                                   const Coastline& coast, std::span<const std::uint8_t> which,
                                   std::span<const std::array<int, 3>> neighbours = {});

/// Whether piece p of triangle t and piece q of the triangle across t's edge k (which is that triangle's edge kq)
/// touch along an interval longer than `tolerance` (a fraction of the edge).
bool pieces_touch(const WaterPieces& w, int p, int k, int q, int kq, double tolerance = 1e-9);

/// Dijkstra over the input's triangles (joined across shared edges, steps weighted by centroid distance) from every
/// member of `from` at distance 0: true when a member of `to` is reached within `limit` metres. `scratch` is per
/// thread (sized and reset by the call). A piece without members (an all-water triangle) is treated as connected to
/// everything it is compared with.
struct WaterSearchScratch {
  std::vector<double> dist;
  std::vector<int> touched;
  std::vector<std::uint8_t> target;
};
bool pieces_connected_within(const InputWater& water, std::span<const int> from, std::span<const int> to, double limit,
                             WaterSearchScratch& scratch);

} // namespace bsgen
