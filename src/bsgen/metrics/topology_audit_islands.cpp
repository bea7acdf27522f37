// The island part of the topology audit: the input's islands as polygons, which of them the grid could resolve, and
// which of those active triangles cover (metrics/topology_audit.hpp).

#include <algorithm>
#include <cmath>

#include "bsgen/geometry/point_in_polygon.hpp"
#include "bsgen/metrics/topology_audit_detail.hpp"

namespace bsgen::detail {
namespace {

double polygon_area(const std::vector<Vec2>& p) {
  double s = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    s += cross(p[i], p[(i + 1) % p.size()]);
  return 0.5 * s;
}

/// The islands measured against the active triangles near them, each on its own (in parallel).
class IslandAudit {
public:
  IslandAudit(const AuditGrid& g, const std::vector<IslandRing>& islands) : g_(g), islands_(islands) {
    const int na = g.size();
    tboxes_.resize(static_cast<std::size_t>(na));
    std::vector<Box2> cboxes(static_cast<std::size_t>(na));
    for (int i = 0; i < na; ++i) {
      tboxes_[i] = g.box(g.act[i]);
      cboxes[i] = {g.centre[i], g.centre[i]};
    }
    centres_ = BoxGrid(cboxes, median_cell_size(tboxes_), 4 * na + 16);
    tgrid_ = BoxGrid(tboxes_, median_cell_size(tboxes_), 8 * na + 16);
  }

  /// Island k's figures into `a`; whether it is resolvable and covered. `cand`, `near`: this thread's scratch.
  void measure(int k, AuditIsland& a, std::uint8_t& resolvable, std::uint8_t& covered, std::vector<int>& cand,
               std::vector<int>& near) const {
    const IslandRing& is = islands_[k];
    const std::size_t stride = std::max<std::size_t>(1, is.ring.size() / 400);
    const double h0 = island_h(is, stride, cand);
    nearby_triangles(is, stride, h0, cand, near);
    a.loop = is.loop;
    a.at = is.ring[0];
    a.area = is.area;
    a.width = 2.0 * is.area / is.perimeter;
    if (near.empty()) return;
    double amean = 0.0, hmean = 0.0;
    for (const int i : near)
      amean += g_.area[i], hmean += g_.h[i];
    amean /= static_cast<double>(near.size());
    hmean /= static_cast<double>(near.size());
    a.elements = is.area / amean;
    resolvable = is.area >= 4.0 * amean && a.width >= hmean;
    a.needed_factor = resolvable ? 1.0 : std::max({1.0, 4.0 * amean / is.area, std::pow(hmean / a.width, 2)});
    if (!resolvable) return;
    a.covered = std::min(1.0, covered_area(is, cand) / is.area);
    covered = a.covered >= 0.5;
  }

private:
  /// h at the island: the median size of the active triangles nearest to samples of its coast (every `stride`-th
  /// ring point).
  double island_h(const IslandRing& is, std::size_t stride, std::vector<int>& cand) const {
    const int na = g_.size();
    std::vector<double> hs;
    for (std::size_t p = 0; p < is.ring.size(); p += stride) {
      double best = kInf, hb = 0.0;
      for (double r = g_.h[0]; best == kInf && r < 1e12; r *= 4.0) {
        centres_.query({is.ring[p] - Vec2{r, r}, is.ring[p] + Vec2{r, r}}, cand);
        for (const int i : cand)
          if (distance(g_.centre[i], is.ring[p]) < best) best = distance(g_.centre[i], is.ring[p]), hb = g_.h[i];
        if (cand.size() >= static_cast<std::size_t>(na)) break;
      }
      hs.push_back(hb);
    }
    std::nth_element(hs.begin(), hs.begin() + static_cast<std::ptrdiff_t>(hs.size() / 2), hs.end());
    return hs[hs.size() / 2];
  }

  /// The active triangles near the island, ascending into `near`: centroids within 3·h0 of its coast samples (every
  /// stride/2-th ring point) or inside it.
  void nearby_triangles(const IslandRing& is, std::size_t stride, double h0, std::vector<int>& cand,
                        std::vector<int>& near) const {
    near.clear();
    for (std::size_t p = 0; p < is.ring.size(); p += std::max<std::size_t>(1, stride / 2)) {
      const double r = 3.0 * h0;
      centres_.query({is.ring[p] - Vec2{r, r}, is.ring[p] + Vec2{r, r}}, cand);
      for (const int i : cand)
        if (distance(g_.centre[i], is.ring[p]) <= r) near.push_back(i);
    }
    centres_.query(is.box, cand);
    for (const int i : cand)
      if (point_in_polygon(g_.centre[i], is.ring)) near.push_back(i);
    std::sort(near.begin(), near.end());
    near.erase(std::unique(near.begin(), near.end()), near.end());
  }

  /// The island's area under active triangles (clipped where the coast crosses them, whole where all land).
  double covered_area(const IslandRing& is, std::vector<int>& cand) const {
    double cov = 0.0;
    tgrid_.query(is.box, cand);
    for (const int i : cand) {
      const int t = g_.act[i];
      if (!boxes_meet(tboxes_[i], is.box) || g_.hint[t] == WaterHint::AllWater) continue;
      const Vec2 p = g_.nodes[g_.tris[t][0]], q = g_.nodes[g_.tris[t][1]], r = g_.nodes[g_.tris[t][2]];
      if (g_.hint[t] == WaterHint::AllLand)
        cov += point_in_polygon(g_.centre[i], is.ring) ? g_.area[i] : 0.0;
      else
        cov += polygon_in_triangle_area(is.ring, p, q, r);
    }
    return cov;
  }

  const AuditGrid& g_;
  const std::vector<IslandRing>& islands_;
  std::vector<Box2> tboxes_; ///< per active index: its triangle's box
  BoxGrid centres_;          ///< of the active centroids
  BoxGrid tgrid_;            ///< of the active triangles' boxes
};

} // namespace

std::vector<IslandRing> island_rings(const Coastline& coast) {
  std::vector<IslandRing> islands;
  for (int l = 0; l < static_cast<int>(coast.loops().size()); ++l) {
    const CoastLoop& L = coast.loops()[l];
    if (!L.is_island() || L.count < 3) continue;
    IslandRing is{l, {}, 0.0, 0.0, {}};
    for (int s = L.first; s < L.first + L.count; ++s) {
      is.ring.push_back(coast.segments()[s].a);
      is.perimeter += distance(coast.segments()[s].a, coast.segments()[s].b);
    }
    is.area = std::fabs(polygon_area(is.ring));
    is.box = {is.ring[0], is.ring[0]};
    for (const Vec2 p : is.ring)
      is.box = {Vec2{std::min(is.box[0].x, p.x), std::min(is.box[0].y, p.y)},
                Vec2{std::max(is.box[1].x, p.x), std::max(is.box[1].y, p.y)}};
    if (is.area > 0.0) islands.push_back(std::move(is));
  }
  return islands;
}

/// Sutherland–Hodgman against the triangle's three half-planes (valid for a non-convex subject against a convex clip
/// region), relative to the triangle's first corner for precision.
double polygon_in_triangle_area(const std::vector<Vec2>& poly, Vec2 a, Vec2 b, Vec2 c) {
  std::vector<Vec2> cur, next;
  cur.reserve(poly.size() + 8);
  for (const Vec2 p : poly)
    cur.push_back(p - a);
  const Vec2 t[3] = {Vec2{0, 0}, b - a, c - a};
  for (int e = 0; e < 3 && !cur.empty(); ++e) {
    const Vec2 p = t[e], q = t[(e + 1) % 3], d = q - p;
    const auto side = [&](Vec2 v) { return cross(d, v - p); };
    next.clear();
    for (std::size_t i = 0; i < cur.size(); ++i) {
      const Vec2 u = cur[i], w = cur[(i + 1) % cur.size()];
      const double su = side(u), sw = side(w);
      if (su >= 0.0) next.push_back(u);
      if ((su >= 0.0) != (sw >= 0.0)) next.push_back(u + (su / (su - sw)) * (w - u));
    }
    cur.swap(next);
  }
  return std::fabs(polygon_area(cur));
}

void audit_islands(const AuditGrid& grid, const std::vector<IslandRing>& islands, const TopologyAuditOptions& opt,
                   TopologyAudit& res) {
  const IslandAudit island_audit(grid, islands);
  std::vector<AuditIsland> audit(islands.size());
  std::vector<std::uint8_t> resolvable(islands.size(), 0), covered(islands.size(), 0);
#pragma omp parallel
  {
    std::vector<int> cand, near;
#pragma omp for schedule(dynamic, 1)
    for (int k = 0; k < static_cast<int>(islands.size()); ++k)
      island_audit.measure(k, audit[k], resolvable[k], covered[k], cand, near);
  }
  std::vector<AuditIsland> small;
  for (std::size_t k = 0; k < islands.size(); ++k) {
    if (resolvable[k]) {
      ++res.resolvable_islands;
      if (covered[k]) {
        ++res.covered_islands;
        if (static_cast<int>(res.covered_examples.size()) < opt.examples) res.covered_examples.push_back(audit[k]);
      }
    } else {
      small.push_back(audit[k]);
    }
  }
  res.unresolvable_islands = static_cast<int>(small.size());
  std::stable_sort(small.begin(), small.end(),
                   [](const AuditIsland& a, const AuditIsland& b) { return a.area > b.area; });
  for (int k = 0; k < static_cast<int>(small.size()) && k < opt.listed_islands; ++k)
    res.unresolvable.push_back(small[k]);
}

} // namespace bsgen::detail
