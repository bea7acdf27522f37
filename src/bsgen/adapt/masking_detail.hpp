#pragma once
// Internal to adapt/: the parts of mask_grid (masking.hpp), shared by its files.
//  - masking_topology.cpp: the triangle adjacency (Topo), components of the active triangles, the fans at a vertex;
//  - masking_classify.cpp: the sides of the triangles against the coast, their outside fractions and water bodies,
//    from samples or from the input's water (with the closure's bridges and conflicts);
//  - masking_area_fraction.cpp: rule 2's sampled outside fraction;
//  - masking_straits.cpp: Masker::apply, which masks one rule's triangles and then keeps the straits open (rule 6);
//  - masking_manifold.cpp: rule 4 (Masker::manifold);
//  - masking_rules.cpp: rules 0, 1, 2, 3 and 5;
//  - masking.cpp: mask_grid, the rules in their order.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "bsgen/adapt/masking.hpp"
#include "bsgen/fields/signed_distance.hpp"

namespace bsgen::masking_detail {

using Tri = std::array<int, 3>;

/// Triangle adjacency across edges and vertex → triangle incidence.
struct Topo {
  int nv = 0;
  int nt = 0;
  const std::vector<Tri>* tri = nullptr;
  std::vector<Tri> nbr; ///< nbr[t][k]: triangle across edge (tri[t][k], tri[t][(k+1)%3]), −1 on the grid boundary
  std::vector<int> off; ///< CSR vertex → triangles
  std::vector<int> list;
  std::span<const int> tris_of(int v) const {
    return {list.data() + off[v], static_cast<std::size_t>(off[v + 1] - off[v])};
  }
};

/// The topology of `tris` over `num_nodes` nodes. Throws std::invalid_argument as mask_grid (masking.hpp) does for a
/// bad triangulation, or for a grid too large for int indices. Parallel, deterministic.
Topo build_topo(std::size_t num_nodes, const std::vector<Tri>& tris);

/// Edge-connected components of the active triangles, labelled in order of their smallest triangle (the order a
/// search from each unlabelled triangle in index order gives); −1 for masked ones. Returns their number.
int components(const Topo& tp, const std::vector<std::uint8_t>& active, std::vector<int>& comp);

/// The fans (edge-connected groups around v) of the triangles at v with active[t] == want, each sorted, the groups
/// in order of their smallest triangle.
std::vector<std::vector<int>> fans_at(const Topo& tp, int v, const std::vector<std::uint8_t>& active, bool want);

/// The masking's state: the active flags and what the rules share. Every rule masks through apply(), which keeps the
/// straits open (rule 6); rule 4 is manifold().
struct Masker {
  const Topo& tp;
  const std::vector<Vec2>& xy;
  const Coastline& coast;
  const MaskOptions& opt;
  std::vector<std::uint8_t> active{}, locked{}, just{};
  std::vector<double> frac{};
  std::vector<int> body{};
  int num_bodies = 1;
  int restored_total = 0;

  /// The components of the current active set, kept from the last restore() for the next apply()'s `before`; only
  /// valid while `components_current` (anything else that changes `active` clears it). A full labelling of the grid
  /// per call was most of masking's sequential time.
  std::vector<int> current_components{};
  bool components_current = false;

  std::vector<double> dist{};       ///< Dijkstra scratch (reset through `touched`)
  std::vector<std::uint8_t> mark{}; ///< bounded-search scratch of stays_connected (all zero between calls)
  std::vector<int> pred{}, touched{};

  /// The local closure (rule 0), when the input's water is known: the pieces, and per triangle whether it may never
  /// be active (a bridge, or masked for good by rule 4) and which of its edges are conflicts (bit k).
  const WaterPieces* pieces = nullptr;
  std::vector<std::uint8_t> forbidden{}, conflict{};
  int forced_total = 0;

  bool closure() const { return pieces != nullptr; }
  /// Edge k of t may join two active triangles: both wet, neither forbidden, and no conflict (closure only).
  bool edge_ok(int t, int k) const {
    const int n = tp.nbr[t][k];
    return n >= 0 && body[t] >= 0 && body[n] >= 0 && !forbidden[t] && !forbidden[n] && !((conflict[t] >> k) & 1);
  }
  /// t has a conflict edge towards an active triangle.
  bool conflicts_with_active(int t) const {
    for (int k = 0; k < 3; ++k)
      if (((conflict[t] >> k) & 1) && tp.nbr[t][k] >= 0 && active[tp.nbr[t][k]]) return true;
    return false;
  }
  /// The closure allows t to become active now (always true without the input's water).
  bool may_unmask(int t) const {
    if (forbidden[t]) return false;
    return !closure() || (body[t] >= 0 && !conflicts_with_active(t));
  }

  /// Cheapest chain (Dijkstra; active triangles cost 0, just-masked ones of former component K cost 1 + 4·fraction)
  /// from the triangles `sources` to an active triangle whose component is flagged in `target`; unmasks and locks
  /// it. Returns the number of triangles unmasked (0 if none is reachable).
  int reconnect(const std::vector<int>& sources, const std::vector<int>& comp, const std::vector<std::uint8_t>& target,
                const std::vector<int>& before, int K);
  /// Rule 6 after a rule masked the triangles flagged in `just`: while the wet active triangles of one (former
  /// component, body) key lie in several components, every piece but the largest is joined to the nearest other
  /// piece of its key by reconnect(). Rounds repeat until no key is split (or nothing can be joined).
  /// Returns the number of triangles unmasked.
  int restore(const std::vector<int>& before);
  /// Masks the listed triangles (skipping locked or masked ones) as one rule step, then applies rule 6. Returns the
  /// net number masked.
  int apply(const std::vector<int>& to_mask);
  /// bvert: per vertex, 1 on the active boundary; *bedges_count (when given): per triangle, its active-boundary edges.
  void boundary_flags(std::vector<std::uint8_t>& bvert, std::vector<std::uint8_t>* bedges_count) const;
  /// True when the current active set splits a water body relative to the components `before`.
  bool splits(const std::vector<int>& before) const;
  /// True when masking `dropped` (already inactive) split no component: the active triangles next to the dropped
  /// ones are still mutually connected.
  bool stays_connected(const std::vector<int>& dropped);
  /// Unmasking `gap` (masked triangles at v, one fan of them) keeps the closure: each may be unmasked, and every edge
  /// at v that it makes active on both sides (towards an active triangle or within the gap) may join them.
  bool gap_allowed(int v, const std::vector<int>& gap) const;
  /// Rule 4 (masking.hpp) until no active vertex is non-manifold; adds to counts.manifold_masked / _unmasked.
  void manifold(MaskCounts& counts);
};

/// Midpoint-rule outside fraction of triangle (a, b, c) on 4^level samples (masking.hpp, rule 2); *inside_point gets
/// the first sample in the water (unchanged if none). Each sample's status is the centroid's status flipped by the
/// parity of the crossings of centroid → sample with the contour segments within the triangle's circumdisk around the
/// centroid (the only ones that can cross): a few segments per sample instead of a bucket cell's. Falls back to
/// domain_side when the centroid is on the contour. `centroid_side`, when given, is the centroid's side.
double sample_fraction(const Coastline& coast, Vec2 a, Vec2 b, Vec2 c, int level, Vec2* inside_point,
                       const DomainSide* centroid_side = nullptr);

/// Vertices outside beyond round-off: sdf > `tolerance` × their shortest incident edge.
std::vector<std::uint8_t> outside_vertices(const std::vector<Vec2>& nodes, const std::vector<Tri>& triangles,
                                           const std::vector<double>& sdf, double tolerance);

/// Per triangle: the signed distance of its centroid, the radius of the disk about the centroid through its farthest
/// vertex, and, with the input's water, the side it lies on when no contour segment meets it (−1 water, +1 land, 0
/// crossed).
struct TriangleSides {
  std::vector<double> centroid_sdf, radius;
  std::vector<std::int8_t> side_known;
};

/// The sides of every triangle (TriangleSides); without the input's water also its outside fraction (mk.frac, by
/// samples where the coast crosses it) and its water body (mk.body, from `loop_body`: water_body_of_loops). Parallel,
/// deterministic.
TriangleSides classify_triangles(Masker& mk, const std::vector<Vec2>& nodes, const std::vector<Tri>& triangles,
                                 const std::vector<double>& sdf, const std::vector<int>& loop_body, bool with_water);

/// With the input's water: the exact pieces of every triangle not known to lie on one side (res.pieces), the water
/// margins of the triangles wholly in the water, the outside fraction and body of every triangle from its pieces,
/// and for keep_land_closed the closure's bridges and conflict edges (mk.forbidden, mk.conflict, counted in
/// res.counts).
void classify_by_water(Masker& mk, MaskResult& res, const std::vector<Vec2>& nodes, const std::vector<Tri>& triangles,
                       const InputWater& water, const TriangleSides& sides);

/// Rule 0, the closure: every bridge, and of every conflict edge with both sides still in, the side with less water
/// (ties: the higher index). Returns the net number masked.
int mask_closure(Masker& mk, const WaterPieces& pieces);

/// Rule 1: triangles whose three vertices and centroid are outside. Returns the net number masked.
int mask_outside(Masker& mk, const std::vector<Tri>& triangles, const std::vector<std::uint8_t>& outside,
                 const std::vector<double>& centroid_sdf);

/// Rule 2: active triangles with more than `major_outside` of their area outside. Returns the net number masked.
int mask_major_outside(Masker& mk, double major_outside);

/// Rule 3, in Jacobi passes until stable: the active triangles of an outside active-boundary vertex farther from the
/// coast than all its active neighbours (only near islands with opt.vertex_rule_islands_only). Adds to
/// counts.vertex_rule and counts.vertices_masked.
void mask_by_vertex_rule(Masker& mk, const std::vector<Vec2>& nodes, const std::vector<Tri>& triangles,
                         const std::vector<std::uint8_t>& outside, const std::vector<double>& sdf, MaskCounts& counts);

/// Rule 5: active triangles with three active-boundary vertices and two or more active-boundary edges whose image on
/// the coast (each vertex at its nearest contour point) is worse than opt.zigzag_quality. Returns the net number
/// masked (rule 4 follows).
int mask_zigzags(Masker& mk, const std::vector<Vec2>& nodes, const std::vector<Tri>& triangles);

} // namespace bsgen::masking_detail
