#include "bsgen/adapt/masking_detail.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "bsgen/metrics/quality.hpp"

namespace bsgen::masking_detail {

void Masker::boundary_flags(std::vector<std::uint8_t>& bvert, std::vector<std::uint8_t>* bedges_count) const {
  bvert.assign(tp.nv, 0);
  if (bedges_count) bedges_count->assign(tp.nt, 0);
  for (int t = 0; t < tp.nt; ++t) {
    if (!active[t]) continue;
    for (int k = 0; k < 3; ++k) {
      const int n = tp.nbr[t][k];
      if (n < 0 || !active[n]) {
        bvert[(*tp.tri)[t][k]] = 1;
        bvert[(*tp.tri)[t][(k + 1) % 3]] = 1;
        if (bedges_count) ++(*bedges_count)[t];
      }
    }
  }
}

int mask_closure(Masker& mk, const WaterPieces& pieces) {
  const int nt = static_cast<int>(mk.active.size());
  std::vector<std::uint8_t> drop(mk.forbidden);
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3 && !drop[t]; ++k) {
      const int u = mk.tp.nbr[t][k];
      if (!((mk.conflict[t] >> k) & 1) || u < 0 || drop[u]) continue;
      const double wt = pieces.water_area[t], wu = pieces.water_area[u];
      drop[wt < wu || (wt == wu && t > u) ? t : u] = 1;
    }
  std::vector<int> list;
  for (int t = 0; t < nt; ++t)
    if (drop[t]) list.push_back(t);
  return mk.apply(list);
}

int mask_outside(Masker& mk, const std::vector<Tri>& triangles, const std::vector<std::uint8_t>& outside,
                 const std::vector<double>& centroid_sdf) {
  std::vector<int> list;
  for (int t = 0; t < static_cast<int>(triangles.size()); ++t) {
    const Tri& v = triangles[t];
    if (outside[v[0]] && outside[v[1]] && outside[v[2]] && centroid_sdf[t] > 0.0) list.push_back(t);
  }
  return mk.apply(list);
}

int mask_major_outside(Masker& mk, double major_outside) {
  std::vector<int> list;
  for (int t = 0; t < static_cast<int>(mk.active.size()); ++t)
    if (mk.active[t] && mk.frac[t] > major_outside) list.push_back(t);
  return mk.apply(list);
}

void mask_by_vertex_rule(Masker& mk, const std::vector<Vec2>& nodes, const std::vector<Tri>& triangles,
                         const std::vector<std::uint8_t>& outside, const std::vector<double>& sdf, MaskCounts& counts) {
  const int nv = static_cast<int>(nodes.size());
  const Coastline& coast = mk.coast;
  std::vector<std::uint8_t> candidate(outside);
  if (mk.opt.vertex_rule_islands_only)
#pragma omp parallel for schedule(dynamic, 256)
    for (int v = 0; v < nv; ++v)
      if (candidate[v]) {
        const int s = coast.nearest(nodes[v]).segment;
        candidate[v] = s >= 0 && coast.loops()[coast.segments()[s].loop].is_island();
      }
  std::vector<std::uint8_t> bvert;
  for (;;) {
    mk.boundary_flags(bvert, nullptr);
    std::vector<int> list;
    int nverts = 0;
    for (int v = 0; v < nv; ++v) {
      if (!bvert[v] || !candidate[v]) continue;
      bool all_closer = true;
      bool any_active = false;
      for (int t : mk.tp.tris_of(v)) {
        if (!mk.active[t]) continue;
        any_active = true;
        for (int u : triangles[t])
          if (u != v && !(std::fabs(sdf[u]) < sdf[v])) all_closer = false;
      }
      if (!any_active || !all_closer) continue;
      ++nverts;
      for (int t : mk.tp.tris_of(v))
        if (mk.active[t] && !mk.locked[t]) list.push_back(t);
    }
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    const int net = mk.apply(list);
    if (net <= 0) break;
    counts.vertex_rule += net;
    counts.vertices_masked += nverts;
  }
}

int mask_zigzags(Masker& mk, const std::vector<Vec2>& nodes, const std::vector<Tri>& triangles) {
  const int nt = static_cast<int>(triangles.size());
  std::vector<std::uint8_t> bvert, bedges;
  mk.boundary_flags(bvert, &bedges);
  // Three nearest-coast queries per candidate: flagged in parallel, listed in index order.
  std::vector<std::uint8_t> zigzag(nt, 0);
#pragma omp parallel
  {
    int seed = -1; // the thread's previous answer (speed only; nearest() is exact)
#pragma omp for schedule(dynamic, 1024)
    for (int t = 0; t < nt; ++t) {
      const Tri& v = triangles[t];
      if (!mk.active[t] || mk.locked[t] || bedges[t] < 2 || !bvert[v[0]] || !bvert[v[1]] || !bvert[v[2]]) continue;
      Vec2 q[3];
      for (int k = 0; k < 3; ++k) {
        const NearestHit hit = mk.coast.nearest(nodes[v[k]], seed);
        seed = hit.segment;
        q[k] = hit.point;
      }
      zigzag[t] = mean_ratio(q[0], q[1], q[2]) < mk.opt.zigzag_quality;
    }
  }
  std::vector<int> list;
  for (int t = 0; t < nt; ++t)
    if (zigzag[t]) list.push_back(t);
  return mk.apply(list);
}

} // namespace bsgen::masking_detail
