#include "bsgen/adapt/masking_detail.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "bsgen/adapt/water_closure.hpp"
#include "bsgen/geometry/point_in_polygon.hpp"
#include "bsgen/mesh/embedding.hpp"

namespace bsgen::masking_detail {
namespace {

/// Whether p lies inside the closed loop (crossing parity of a ray in +x).
bool point_in_loop(const Coastline& coast, const CoastLoop& loop, Vec2 p) {
  bool in = false;
  for (int s = loop.first; s < loop.first + loop.count; ++s) {
    if (crosses_ray_right(p, coast.segments()[s].a, coast.segments()[s].b)) in = !in;
  }
  return in;
}

} // namespace

std::vector<std::uint8_t> outside_vertices(const std::vector<Vec2>& nodes, const std::vector<Tri>& triangles,
                                           const std::vector<double>& sdf, double tolerance) {
  const int nv = static_cast<int>(nodes.size());
  std::vector<double> h(nv, std::numeric_limits<double>::infinity());
  for (const Tri& t : triangles)
    for (int k = 0; k < 3; ++k) {
      const double l = distance(nodes[t[k]], nodes[t[(k + 1) % 3]]);
      h[t[k]] = std::min(h[t[k]], l);
      h[t[(k + 1) % 3]] = std::min(h[t[(k + 1) % 3]], l);
    }
  std::vector<std::uint8_t> outside(nv, 0);
  for (int v = 0; v < nv; ++v)
    outside[v] = sdf[v] > tolerance * (std::isfinite(h[v]) ? h[v] : 0.0);
  return outside;
}

TriangleSides classify_triangles(Masker& mk, const std::vector<Vec2>& nodes, const std::vector<Tri>& triangles,
                                 const std::vector<double>& sdf, const std::vector<int>& loop_body, bool with_water) {
  const Coastline& coast = mk.coast;
  const int nt = static_cast<int>(triangles.size());
  // One water body (a single outer coast, all islands inside it: the Mediterranean, the Gulf of Mexico) names every
  // wet point without a nearest-coast query; that was one query per wet triangle, half of this classification.
  const bool one_body =
      !loop_body.empty() && std::all_of(loop_body.begin(), loop_body.end(), [&](int b) { return b == loop_body[0]; });
  // `seed`: the thread's previous answer, a segment near p (speed only; nearest() is exact).
  auto body_of = [&](Vec2 p, int& seed) {
    if (one_body) return loop_body[0];
    const int s = coast.nearest(p, seed).segment;
    if (s >= 0) seed = s;
    return s < 0 ? -1 : loop_body[coast.segments()[s].loop];
  };
  TriangleSides out;
  out.centroid_sdf.resize(nt);
  out.radius.resize(nt);
  out.side_known.assign(nt, 0);
#pragma omp parallel
  {
    int seed = -1;
#pragma omp for schedule(dynamic, 64)
    for (int t = 0; t < nt; ++t) {
      const Tri& v = triangles[t];
      const Vec2 a = nodes[v[0]], b = nodes[v[1]], c = nodes[v[2]];
      const Vec2 g = (a + b + c) / 3.0;
      const double r = std::max({distance(g, a), distance(g, b), distance(g, c)});
      // sdf is 1-Lipschitz: a vertex with |sdf_v| ≥ |g − v| + r puts g on its side with |sdf(g)| ≥ r, so the triangle
      // is wholly on that side and the centroid needs no query (most interior triangles).
      double s = 0.0;
      bool bounded = false;
      for (int k = 0; k < 3 && !bounded; ++k) {
        const double sv = sdf[v[k]], m = std::fabs(sv) - distance(g, nodes[v[k]]);
        if (sv != 0.0 && m >= r) {
          s = sv > 0.0 ? m : -m;
          bounded = true;
        }
      }
      if (!bounded) s = signed_distance(coast, g, seed);
      out.centroid_sdf[t] = s;
      out.radius[t] = r;
      if (with_water) {
        // The pieces below give the fraction and the body exactly; a triangle no contour segment meets is wholly on
        // its centroid's side and needs no clipping.
        if (std::fabs(s) < r) {
          bool crossed = false;
          for (const NearestHit& h : coast.within(g, r * (1.0 + 1e-9) + 1e-300)) {
            const CoastSegment& seg = coast.segments()[h.segment];
            if (segment_meets_closed_triangle(seg.a, seg.b, a, b, c)) {
              crossed = true;
              break;
            }
          }
          out.side_known[t] = crossed ? 0 : (s < 0.0 ? -1 : 1);
        } else {
          out.side_known[t] = s < 0.0 ? -1 : 1;
        }
        continue;
      }
      Vec2 wet_point = g;
      bool wet;
      if (std::fabs(s) >= r) { // the disk around g through the farthest vertex misses the coast: all in or all out
        mk.frac[t] = s > 0.0 ? 1.0 : 0.0;
        wet = s <= 0.0;
      } else {
        const DomainSide gs = s < 0.0 ? DomainSide::Inside : s > 0.0 ? DomainSide::Outside : DomainSide::OnContour;
        mk.frac[t] = sample_fraction(coast, a, b, c, mk.opt.area_sample_level, &wet_point, &gs);
        wet = mk.frac[t] < 1.0;
      }
      // Prefer the deepest vertex (or the centroid) as the point naming the water body.
      int deepest = 0;
      for (int k = 1; k < 3; ++k)
        if (sdf[v[k]] < sdf[v[deepest]]) deepest = k;
      if (sdf[v[deepest]] < 0.0 && sdf[v[deepest]] <= s) {
        wet = true;
        wet_point = nodes[v[deepest]];
      } else if (s < 0.0) {
        wet = true;
        wet_point = g;
      }
      if (wet) mk.body[t] = body_of(wet_point, seed);
    }
  }
  return out;
}

void classify_by_water(Masker& mk, MaskResult& res, const std::vector<Vec2>& nodes, const std::vector<Tri>& triangles,
                       const InputWater& water, const TriangleSides& sides) {
  const int nt = static_cast<int>(triangles.size());
  std::vector<WaterHint> hint(nt, WaterHint::Unknown);
  for (int t = 0; t < nt; ++t)
    if (sides.side_known[t]) hint[t] = sides.side_known[t] > 0 ? WaterHint::AllLand : WaterHint::AllWater;
  res.pieces = water_pieces(nodes, triangles, water, hint);
  res.water_margin.assign(nt, -1.0);
  for (int t = 0; t < nt; ++t)
    if (sides.centroid_sdf[t] < 0.0 && -sides.centroid_sdf[t] >= sides.radius[t])
      res.water_margin[t] = -sides.centroid_sdf[t] - sides.radius[t];
  mk.num_bodies = std::max(1, water.num_bodies());
  const WaterPieces& wp = res.pieces;
  for (int t = 0; t < nt; ++t) {
    const Tri& v = triangles[t];
    const double area = 0.5 * orient2d(nodes[v[0]], nodes[v[1]], nodes[v[2]]);
    mk.frac[t] = area > 0.0 ? std::clamp(1.0 - wp.water_area[t] / area, 0.0, 1.0) : (wp.num_pieces(t) ? 0.0 : 1.0);
    int largest = -1;
    for (int p = wp.piece_start[t]; p < wp.piece_start[t + 1]; ++p)
      if (largest < 0 || wp.area[p] > wp.area[largest]) largest = p;
    mk.body[t] = largest >= 0 ? wp.body[largest] : -1;
  }
  if (mk.opt.keep_land_closed) {
    mk.pieces = &res.pieces;
    WaterClosure wc = find_water_closure(nodes, triangles, mk.tp.nbr, water, wp, mk.opt.closure_distance);
    mk.forbidden = std::move(wc.bridge);
    mk.conflict = std::move(wc.conflict);
    res.counts.bridges = static_cast<int>(std::count(mk.forbidden.begin(), mk.forbidden.end(), 1));
    for (int t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k)
        res.counts.conflict_edges += ((mk.conflict[t] >> k) & 1) && mk.tp.nbr[t][k] > t;
  }
}

} // namespace bsgen::masking_detail

namespace bsgen {

std::vector<int> water_body_of_loops(const Coastline& coast) {
  const auto& loops = coast.loops();
  std::vector<int> body(loops.size());
  for (std::size_t l = 0; l < loops.size(); ++l) {
    body[l] = static_cast<int>(l);
    if (!loops[l].is_island() || loops[l].count == 0) continue;
    const Vec2 p = coast.segments()[loops[l].first].a;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t o = 0; o < loops.size(); ++o)
      if (!loops[o].is_island() && loops[o].signed_area < best && masking_detail::point_in_loop(coast, loops[o], p)) {
        best = loops[o].signed_area;
        body[l] = static_cast<int>(o);
      }
  }
  return body;
}

} // namespace bsgen
