#include "bsgen/adapt/closure_repair.hpp"

#include <algorithm>
#include <map>

#include "bsgen/adapt/water_closure.hpp"
#include "bsgen/core/union_find.hpp"
#include "bsgen/mesh/topology.hpp"

namespace bsgen {

namespace {

/// Whether the active triangles next to `t` (already masked) are still connected through active triangles, by a
/// breadth-first search of at most `limit` triangles; false when undecided.
bool neighbours_stay_connected(std::span<const std::array<int, 3>> nb, const std::vector<std::uint8_t>& active, int t,
                               std::vector<std::uint8_t>& mark, std::size_t limit = 4096) {
  std::vector<int> seeds;
  for (const int n : nb[t])
    if (n >= 0 && active[n]) seeds.push_back(n);
  if (seeds.size() <= 1) return true;
  std::vector<int> visited{seeds[0]};
  mark[seeds[0]] = 1;
  std::size_t found = 1;
  for (std::size_t head = 0; head < visited.size() && found < seeds.size() && visited.size() < limit; ++head)
    for (const int n : nb[visited[head]])
      if (n >= 0 && active[n] && !mark[n]) {
        mark[n] = 1;
        visited.push_back(n);
        found += std::find(seeds.begin(), seeds.end(), n) != seeds.end();
      }
  for (const int v : visited)
    mark[v] = 0;
  if (found == seeds.size()) return true;
  if (visited.size() < limit) return false; // the search ended: cut for sure
  // Undecided within the bound: a search over the whole active grid from the first seed.
  std::vector<int> stack{seeds[0]};
  std::vector<int> seen{seeds[0]};
  mark[seeds[0]] = 1;
  found = 1;
  while (!stack.empty() && found < seeds.size()) {
    const int u = stack.back();
    stack.pop_back();
    for (const int n : nb[u])
      if (n >= 0 && active[n] && !mark[n]) {
        mark[n] = 1;
        seen.push_back(n);
        stack.push_back(n);
        found += std::find(seeds.begin(), seeds.end(), n) != seeds.end();
      }
  }
  for (const int v : seen)
    mark[v] = 0;
  return found == seeds.size();
}

/// The triangles the repair decides for: the active ones flagged in `check` (all active ones when it is empty), as
/// `active` is at the time of the question.
struct RepairChecked {
  const std::vector<std::uint8_t>& active;
  std::span<const std::uint8_t> check;
  bool operator()(int t) const { return active[t] && (check.empty() || check[t]); }
};

/// The hints for the water clipping: those of `hint` (Unknown when it is empty) for the checked triangles and their
/// active neighbours, AllLand (no pieces) for the others.
std::vector<WaterHint> repair_hints(std::span<const std::array<int, 3>> tris, std::span<const std::array<int, 3>> nb,
                                    const std::vector<std::uint8_t>& active, std::span<const WaterHint> hint,
                                    const RepairChecked& checked) {
  const int nt = static_cast<int>(tris.size());
  std::vector<WaterHint> h(tris.size(), WaterHint::AllLand);
  for (int t = 0; t < nt; ++t) {
    if (!checked(t)) continue;
    h[t] = hint.empty() ? WaterHint::Unknown : hint[t];
    for (const int n : nb[t])
      if (n >= 0 && active[n] && h[n] == WaterHint::AllLand) h[n] = hint.empty() ? WaterHint::Unknown : hint[n];
  }
  return h;
}

/// The checked bridges, then of every conflict edge from a checked triangle to an active one the side with less
/// water (ties: the higher index): masked and appended to `dropped`.
void mask_bridges_and_conflicts(std::span<const std::array<int, 3>> tris, std::span<const std::array<int, 3>> nb,
                                std::vector<std::uint8_t>& active, const RepairChecked& checked, const WaterClosure& wc,
                                const WaterPieces& pieces, std::vector<int>& dropped, ClosureRepairResult& st) {
  const int nt = static_cast<int>(tris.size());
  const auto drop = [&](int t) {
    active[t] = 0;
    dropped.push_back(t);
  };
  for (int t = 0; t < nt; ++t)
    if (checked(t) && wc.bridge[t]) {
      drop(t);
      ++st.bridges;
    }
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3 && checked(t); ++k) {
      const int u = nb[t][k];
      if (!((wc.conflict[t] >> k) & 1) || u < 0 || !active[u]) continue;
      const double wt = pieces.water_area[t], wu = pieces.water_area[u];
      drop(wt < wu || (wt == wu && t > u) ? t : u);
      ++st.conflicts;
    }
}

/// A piece of t carries water from one active neighbour to another: it touches two of t's edges where the
/// neighbour's water touches back (a strait narrower than the triangle).
bool carries_strait(std::span<const std::array<int, 3>> nb, const std::vector<std::uint8_t>& active,
                    const WaterPieces& pieces, int t) {
  for (int p = pieces.piece_start[t]; p < pieces.piece_start[t + 1]; ++p) {
    int links = 0;
    for (int k = 0; k < 3; ++k) {
      const int u = nb[t][k];
      if (u < 0 || !active[u]) continue;
      int ku = 0;
      while (ku < 3 && nb[u][ku] != t)
        ++ku;
      bool touch = false;
      for (int q = pieces.piece_start[u]; q < pieces.piece_start[u + 1] && !touch && ku < 3; ++q)
        touch = pieces_touch(pieces, p, k, q, ku);
      links += touch;
    }
    if (links >= 2) return true;
  }
  return false;
}

/// The checked triangles with less than land_fraction of their area in the water, masked and appended to `dropped`,
/// except a strait carrier that holds strait_fraction of water and whose masking would cut the active grid.
void mask_land(std::span<const Vec2> xy, std::span<const std::array<int, 3>> tris,
               std::span<const std::array<int, 3>> nb, std::vector<std::uint8_t>& active, const RepairChecked& checked,
               const WaterPieces& pieces, const ClosureRepairOptions& options, std::vector<int>& dropped,
               ClosureRepairResult& st) {
  const int nt = static_cast<int>(tris.size());
  std::vector<std::uint8_t> mark(tris.size(), 0);
  for (int t = 0; t < nt; ++t) {
    if (!checked(t)) continue;
    const auto& v = tris[t];
    const double area = 0.5 * orient2d(xy[v[0]], xy[v[1]], xy[v[2]]);
    if (!(pieces.water_area[t] < options.land_fraction * area)) continue;
    // A strait carrier stays while it holds at least `strait_fraction` of water (the audit's land triangles hold less).
    const bool link = pieces.water_area[t] >= options.strait_fraction * area && carries_strait(nb, active, pieces, t);
    active[t] = 0;
    if (!link || neighbours_stay_connected(nb, active, t, mark)) {
      dropped.push_back(t);
      ++st.land;
    } else {
      active[t] = 1;
      ++st.kept_land;
    }
  }
}

/// Every vertex of a dropped triangle keeps its largest active fan (edge-connected around it); ties: the fan with the
/// smallest triangle index. The triangles of the other fans are masked and appended to `dropped`, and their vertices
/// checked in turn.
void keep_largest_fans(std::span<const std::array<int, 3>> tris, std::span<const std::array<int, 3>> nb,
                       std::vector<std::uint8_t>& active, std::vector<int>& dropped, ClosureRepairResult& st) {
  std::vector<int> verts;
  for (const int t : dropped)
    for (const int v : tris[t])
      verts.push_back(v);
  std::sort(verts.begin(), verts.end());
  verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
  if (verts.empty()) return;
  int nv = 0;
  for (const auto& t : tris)
    nv = std::max({nv, t[0] + 1, t[1] + 1, t[2] + 1});
  const VertexTriangles vt = vertex_triangles(nv, tris);
  const std::vector<int>& off = vt.offsets;
  const std::vector<int>& list = vt.triangles;
  std::vector<int> queue(verts.begin(), verts.end());
  std::vector<int> act;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const int v = queue[head];
    act.clear();
    for (int i = off[v]; i < off[v + 1]; ++i)
      if (active[list[i]]) act.push_back(list[i]);
    if (act.size() < 2) continue;
    UnionFind fans(act.size());
    for (std::size_t i = 0; i < act.size(); ++i)
      for (const int n : nb[act[i]]) {
        const auto it = std::find(act.begin(), act.end(), n);
        if (it != act.end()) fans.unite(static_cast<int>(i), static_cast<int>(it - act.begin()));
      }
    std::map<int, int> size;
    for (std::size_t i = 0; i < act.size(); ++i)
      ++size[fans.find(static_cast<int>(i))];
    if (size.size() < 2) continue;
    int keep = size.begin()->first;
    for (const auto& [root, n] : size)
      if (n > size[keep]) keep = root;
    for (std::size_t i = 0; i < act.size(); ++i)
      if (fans.find(static_cast<int>(i)) != keep) {
        active[act[i]] = 0;
        dropped.push_back(act[i]);
        ++st.manifold;
        for (const int u : tris[act[i]])
          if (u != v) queue.push_back(u);
      }
  }
}

} // namespace

ClosureRepairResult repair_closure(std::span<const Vec2> xy, std::span<const std::array<int, 3>> tris,
                                  std::span<const std::array<int, 3>> nb, std::vector<std::uint8_t>& active,
                                  const InputWater& water, std::span<const WaterHint> hint,
                                  std::span<const std::uint8_t> check, const ClosureRepairOptions& options,
                                  WaterPieces* pieces_out, std::vector<int>* masked_out) {
  ClosureRepairResult st;
  const RepairChecked checked{active, check};
  // The water of the checked triangles and of their active neighbours.
  WaterPieces pieces = water_pieces(xy, tris, water, repair_hints(tris, nb, active, hint, checked));
  const WaterClosure wc = find_water_closure(xy, tris, nb, water, pieces, options.closure_distance);
  std::vector<int> dropped;
  mask_bridges_and_conflicts(tris, nb, active, checked, wc, pieces, dropped, st);
  mask_land(xy, tris, nb, active, checked, pieces, options, dropped, st);
  keep_largest_fans(tris, nb, active, dropped, st);
  if (masked_out) {
    std::sort(dropped.begin(), dropped.end());
    dropped.erase(std::unique(dropped.begin(), dropped.end()), dropped.end());
    *masked_out = dropped;
  }
  if (pieces_out) *pieces_out = std::move(pieces);
  return st;
}

} // namespace bsgen
