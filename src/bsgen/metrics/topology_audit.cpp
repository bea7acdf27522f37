#include "bsgen/metrics/topology_audit.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <queue>
#include <utility>

#include "bsgen/core/union_find.hpp"
#include "bsgen/fields/signed_distance.hpp"
#include "bsgen/fields/water_pieces.hpp"
#include "bsgen/geometry/box_grid.hpp"
#include "bsgen/geometry/predicates.hpp"
#include "bsgen/mesh/embedding.hpp"
#include "bsgen/mesh/topology.hpp"

namespace bsgen {
namespace {

using Tri = std::array<int, 3>;
constexpr double kInf = std::numeric_limits<double>::infinity();

double polygon_area(const std::vector<Vec2>& p) {
  double s = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    s += cross(p[i], p[(i + 1) % p.size()]);
  return 0.5 * s;
}

/// Area of a simple polygon (either orientation) inside the counter-clockwise triangle (Sutherland–Hodgman against
/// the triangle's three half-planes; valid for a non-convex subject against a convex clip region). Relative to the
/// triangle's first corner for precision.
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

bool point_in_polygon(const std::vector<Vec2>& poly, Vec2 p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2 a = poly[i], b = poly[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y)) in = !in;
  }
  return in;
}

/// Places closer than 2·max(h_i, h_j) are one (single linkage); returns the clusters' supports (pairs) and examples.
struct RawPlace {
  Vec2 at;
  double h = 0.0;
  double strength = 0.0;
};
int cluster_places(const std::vector<RawPlace>& given, int examples, std::vector<AuditPlace>& out) {
  out.clear();
  if (given.empty()) return 0;
  // Pairs often share their place exactly: one entry per position (the largest h and strength), its pairs counted.
  std::vector<RawPlace> raw(given);
  std::sort(raw.begin(), raw.end(), [](const RawPlace& a, const RawPlace& b) {
    return a.at.x != b.at.x ? a.at.x < b.at.x : (a.at.y != b.at.y ? a.at.y < b.at.y : a.strength > b.strength);
  });
  std::vector<int> weight;
  std::size_t w = 0;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (w > 0 && raw[i].at == raw[w - 1].at) {
      raw[w - 1].h = std::max(raw[w - 1].h, raw[i].h);
      ++weight.back();
      continue;
    }
    raw[w++] = raw[i];
    weight.push_back(1);
  }
  raw.resize(w);
  double hmax = 0.0;
  std::vector<Box2> boxes(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) {
    hmax = std::max(hmax, raw[i].h);
    boxes[i] = {raw[i].at, raw[i].at};
  }
  const BoxGrid grid(boxes, 2.0 * hmax + 1e-9, 4 * raw.size() + 16);
  UnionFind sets(raw.size());
  std::vector<int> cand;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const double r = 2.0 * hmax;
    grid.query({raw[i].at - Vec2{r, r}, raw[i].at + Vec2{r, r}}, cand);
    for (const int j : cand)
      if (static_cast<std::size_t>(j) > i &&
          distance(raw[i].at, raw[j].at) <= 2.0 * std::max(raw[i].h, raw[static_cast<std::size_t>(j)].h))
        sets.unite(static_cast<int>(i), j);
  }
  std::map<int, AuditPlace> cl;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    AuditPlace& p = cl[sets.find(static_cast<int>(i))];
    if (p.pairs == 0 || raw[i].strength > p.strength) {
      p.at = raw[i].at;
      p.strength = raw[i].strength;
      p.h = raw[i].h;
    }
    p.pairs += weight[i];
  }
  std::vector<AuditPlace> all;
  for (const auto& [root, p] : cl)
    all.push_back(p);
  std::stable_sort(all.begin(), all.end(), [](const AuditPlace& a, const AuditPlace& b) { return a.pairs > b.pairs; });
  for (int i = 0; i < static_cast<int>(all.size()) && i < examples; ++i)
    out.push_back(all[i]);
  return static_cast<int>(all.size());
}

/// Point location among the active grid triangles (the smallest index containing p, −1 if none).
class ActiveLocator {
public:
  ActiveLocator(std::span<const Vec2> xy, std::span<const Tri> tris, const std::vector<int>& act)
      : xy_(xy), tris_(tris), act_(act) {
    std::vector<Box2> boxes(act.size());
    for (std::size_t i = 0; i < act.size(); ++i)
      boxes[i] = triangle_box(xy[tris[act[i]][0]], xy[tris[act[i]][1]], xy[tris[act[i]][2]]);
    grid_ = BoxGrid(boxes, median_cell_size(boxes), 8 * act.size() + 16);
  }
  /// Index into `act` of the triangle containing p, or −1.
  int locate(Vec2 p) const {
    int found = -1;
    grid_.visit({p, p}, [&](int i) {
      if (found >= 0 && i >= found) return;
      const Tri& t = tris_[act_[i]];
      if (orient2d_sign(xy_[t[0]], xy_[t[1]], p) >= 0 && orient2d_sign(xy_[t[1]], xy_[t[2]], p) >= 0 &&
          orient2d_sign(xy_[t[2]], xy_[t[0]], p) >= 0)
        found = i;
    });
    return found;
  }

private:
  std::span<const Vec2> xy_;
  std::span<const Tri> tris_;
  const std::vector<int>& act_;
  BoxGrid grid_;
};

} // namespace

TopologyAudit audit_topology(std::span<const Vec2> nodes, std::span<const Tri> tris,
                             std::span<const std::uint8_t> active, const InputWater& water, const Coastline& coast,
                             const TopologyAuditOptions& opt, const EmbeddingCheck* embedding) {
  const auto t0 = std::chrono::steady_clock::now();
  TopologyAudit res;
  const int nt = static_cast<int>(tris.size());
  const int nv = static_cast<int>(nodes.size());
  const auto centroid = [&](int t) { return (nodes[tris[t][0]] + nodes[tris[t][1]] + nodes[tris[t][2]]) / 3.0; };
  const auto area_of = [&](int t) { return 0.5 * orient2d(nodes[tris[t][0]], nodes[tris[t][1]], nodes[tris[t][2]]); };

  // Folds.
  {
    EmbeddingCheck own;
    if (!embedding) own = check_embedding(nodes, tris);
    const EmbeddingCheck& ec = embedding ? *embedding : own;
    res.overlapping_pairs_all = static_cast<int>(ec.overlapping.size());
    for (const auto& [i, j] : ec.overlapping)
      if (active[i] && active[j]) {
        ++res.overlapping_pairs;
        if (static_cast<int>(res.overlap_examples.size()) < opt.examples)
          res.overlap_examples.push_back({0.5 * (centroid(i) + centroid(j)), 0.0, 1});
      }
  }

  // Active triangles, their centroids and sizes.
  std::vector<int> act;
  std::vector<int> slot(static_cast<std::size_t>(nt), -1);
  for (int t = 0; t < nt; ++t)
    if (active[t]) slot[t] = static_cast<int>(act.size()), act.push_back(t);
  const int na = static_cast<int>(act.size());
  std::vector<Vec2> cG(static_cast<std::size_t>(na));
  std::vector<double> hG(static_cast<std::size_t>(na)), aG(static_cast<std::size_t>(na));
  for (int i = 0; i < na; ++i) {
    const Tri& v = tris[act[i]];
    cG[i] = centroid(act[i]);
    hG[i] =
        (distance(nodes[v[0]], nodes[v[1]]) + distance(nodes[v[1]], nodes[v[2]]) + distance(nodes[v[2]], nodes[v[0]])) /
        3.0;
    aG[i] = area_of(act[i]);
  }

  // Land triangles (and the water of every active triangle, for the islands below).
  const std::vector<std::array<int, 3>> nbr = triangle_neighbours(nv, tris);
  const std::vector<WaterHint> hint = water_hints(nodes, tris, coast, active, nbr);
  const std::vector<double> wet = water_areas(nodes, tris, water, hint);
  {
    std::vector<std::pair<double, int>> land;
    for (int i = 0; i < na; ++i)
      if (wet[act[i]] < opt.land_fraction * aG[i]) land.push_back({-aG[i], i});
    res.land_triangles = static_cast<int>(land.size());
    std::sort(land.begin(), land.end());
    for (int k = 0; k < static_cast<int>(land.size()) && k < opt.examples; ++k)
      res.land_examples.push_back({cG[land[k].second], -land[k].first, 1});
  }

  const ActiveLocator locator(nodes, tris, act);

  // Shortcuts and closed straits.
  if (opt.shortcuts && na > 0 && !water.empty()) {
    const int ni = water.size();
    std::vector<int> g_of_t(static_cast<std::size_t>(ni), -1);
#pragma omp parallel for schedule(dynamic, 1024)
    for (int t = 0; t < ni; ++t)
      if (water.area(t) > 0.0) g_of_t[t] = locator.locate(water.centroid(t));
    // The input triangle under each grid centroid, located when a search first needs it (a pure function of the
    // triangle, so the threads that race to fill an entry store the same value).
    std::vector<std::atomic<int>> i_cache(static_cast<std::size_t>(na));
    for (auto& c : i_cache)
      c.store(-2, std::memory_order_relaxed);
    const auto i_of_g = [&](int i) {
      int v = i_cache[i].load(std::memory_order_relaxed);
      if (v == -2) {
        v = water.locate(cG[i]);
        i_cache[i].store(v, std::memory_order_relaxed);
      }
      return v;
    };
    // grid triangle → input triangles whose centroid it holds (CSR)
    std::vector<int> inv_start(static_cast<std::size_t>(na) + 1, 0), inv;
    for (int t = 0; t < ni; ++t)
      if (g_of_t[t] >= 0) ++inv_start[g_of_t[t] + 1];
    for (int i = 0; i < na; ++i)
      inv_start[i + 1] += inv_start[i];
    inv.resize(static_cast<std::size_t>(inv_start[na]));
    {
      std::vector<int> fill(inv_start.begin(), inv_start.end() - 1);
      for (int t = 0; t < ni; ++t)
        if (g_of_t[t] >= 0) inv[static_cast<std::size_t>(fill[g_of_t[t]]++)] = t;
    }
    // Sources: coast edges (two thirds) and input centroids 0.5–2 h off the coast (one third).
    std::vector<Vec2> src;
    const int n_edge_src = (2 * opt.sources + 2) / 3;
    const std::size_t ns = coast.size();
    if (ns > 0 && n_edge_src > 0) {
      const std::size_t step = std::max<std::size_t>(1, (ns + n_edge_src - 1) / n_edge_src);
      for (std::size_t s = 0; s < ns; s += step) {
        const CoastSegment& sg = coast.segments()[s];
        const Vec2 d = sg.b - sg.a;
        src.push_back(0.5 * (sg.a + sg.b) + 0.3 * Vec2{-d.y, d.x});
      }
    }
    {
      // a triangle touches the coast when one of its corners is a coast node
      std::vector<std::uint8_t> coast_node;
      int max_node = 0;
      for (int t = 0; t < ni; ++t)
        for (const int n : water.nodes(t))
          max_node = std::max(max_node, n + 1);
      coast_node.assign(static_cast<std::size_t>(max_node), 0);
      for (int t = 0; t < ni; ++t)
        for (int k = 0; k < 3; ++k)
          if (water.neighbour(t, k) < 0) coast_node[water.nodes(t)[k]] = coast_node[water.nodes(t)[(k + 1) % 3]] = 1;
      // Candidates: every k-th input triangle (k so that about 30 per source are tried), queried for their distance.
      const int want_c = std::max(1, opt.sources - static_cast<int>(src.size()));
      const int stride = std::max(1, ni / (30 * want_c));
      std::vector<std::uint8_t> ok(static_cast<std::size_t>(ni), 0);
#pragma omp parallel for schedule(dynamic, 256)
      for (int t = 0; t < ni; t += stride) {
        const auto& n = water.nodes(t);
        if (g_of_t[t] < 0 || coast_node[n[0]] || coast_node[n[1]] || coast_node[n[2]]) continue;
        const double h = hG[g_of_t[t]];
        const double d = coast.nearest(water.centroid(t)).distance;
        ok[t] = d >= 0.5 * h && d <= 2.0 * h;
      }
      std::vector<int> coastal;
      for (int t = 0; t < ni; ++t)
        if (ok[t]) coastal.push_back(t);
      const int want = opt.sources - static_cast<int>(src.size());
      if (!coastal.empty() && want > 0) {
        const std::size_t step = std::max<std::size_t>(1, (coastal.size() + want - 1) / want);
        for (std::size_t k = 0; k < coastal.size(); k += step)
          src.push_back(water.centroid(coastal[k]));
      }
    }
    const int nsrc = static_cast<int>(src.size());
    std::vector<std::vector<RawPlace>> cut_places(static_cast<std::size_t>(nsrc)), gap_places(src.size());
    std::vector<int> cut_pairs(src.size(), 0), gap_pairs(src.size(), 0), used(src.size(), 0);
    std::vector<double> rmin(src.size(), 1.0);
#pragma omp parallel
    {
      std::vector<double> dG(static_cast<std::size_t>(na), kInf), dI(static_cast<std::size_t>(ni), kInf);
      std::vector<int> pG(static_cast<std::size_t>(na), -1), pI(static_cast<std::size_t>(ni), -1);
      std::vector<int> rG, rI;
      using Item = std::pair<double, int>;
#pragma omp for schedule(dynamic, 1)
      for (int s = 0; s < nsrc; ++s) {
        const int gs = locator.locate(src[s]), is = water.locate(src[s]);
        if (gs < 0 || is < 0) continue;
        used[s] = 1;
        const double hs = hG[gs], LG = opt.radius * hs, LI = 2.0 * LG + 4.0 * hs;
        const double oG = distance(src[s], cG[gs]), oI = distance(src[s], water.centroid(is));
        // Grid search.
        {
          std::priority_queue<Item, std::vector<Item>, std::greater<>> pq;
          dG[gs] = 0.0;
          rG.push_back(gs);
          pq.emplace(0.0, gs);
          while (!pq.empty()) {
            const auto [d, i] = pq.top();
            pq.pop();
            if (d > dG[i]) continue;
            for (const int n : nbr[act[i]]) {
              if (n < 0 || slot[n] < 0) continue;
              const int j = slot[n];
              const double nd = d + distance(cG[i], cG[j]);
              if (nd > LG || !(nd < dG[j])) continue;
              if (dG[j] == kInf) rG.push_back(j);
              dG[j] = nd;
              pG[j] = i;
              pq.emplace(nd, j);
            }
          }
        }
        // Input search.
        {
          std::priority_queue<Item, std::vector<Item>, std::greater<>> pq;
          dI[is] = 0.0;
          rI.push_back(is);
          pq.emplace(0.0, is);
          while (!pq.empty()) {
            const auto [d, t] = pq.top();
            pq.pop();
            if (d > dI[t]) continue;
            for (int k = 0; k < 3; ++k) {
              const int o = water.neighbour(t, k);
              if (o < 0) continue;
              const double nd = d + distance(water.centroid(t), water.centroid(o));
              if (nd > LI || !(nd < dI[o])) continue;
              if (dI[o] == kInf) rI.push_back(o);
              dI[o] = nd;
              pI[o] = t;
              pq.emplace(nd, o);
            }
          }
        }
        // The excess (input minus grid distance from the source) at grid triangle i, NaN where undefined.
        const auto excess_at = [&](int i) {
          const int it = i_of_g(i);
          if (it < 0) return std::numeric_limits<double>::quiet_NaN();
          const double di = dI[it] < kInf ? oI + dI[it] + distance(cG[i], water.centroid(it)) : oI + LI;
          return di - (oG + dG[i]);
        };
        // Shortcuts: targets in the grid's reach.
        for (const int g : rG)
          for (int k = inv_start[g]; k < inv_start[g + 1]; ++k) {
            const int t = inv[k];
            const double dGe = oG + dG[g] + distance(cG[g], water.centroid(t));
            const double dIe = dI[t] < kInf ? oI + dI[t] : oI + LI;
            const double hl = std::max(hs, hG[g]);
            if (!(dIe - dGe > opt.excess * hl)) continue;
            rmin[s] = std::min(rmin[s], dGe / dIe);
            if (!(dGe < opt.ratio * dIe)) continue;
            ++cut_pairs[s];
            // Where: the largest rise of the excess along the grid path, the last step into the target included.
            double best = dIe - dGe - (std::isnan(excess_at(g)) ? 0.0 : excess_at(g));
            Vec2 at = 0.5 * (cG[g] + water.centroid(t));
            int child = g;
            double ex_child = excess_at(g);
            for (int u = pG[g]; u >= 0; u = pG[u]) {
              const double ex_u = excess_at(u);
              if (!std::isnan(ex_child) && !std::isnan(ex_u) && ex_child - ex_u > best) {
                best = ex_child - ex_u;
                at = 0.5 * (cG[child] + cG[u]);
              }
              if (!std::isnan(ex_u)) {
                child = u;
                ex_child = ex_u;
              }
            }
            cut_places[s].push_back({at, hl, (dIe - dGe) / hl});
          }
        // Closed straits: water the input reaches quickly that lies in active triangles the grid reaches slowly.
        for (const int t : rI) {
          const int g = g_of_t[t];
          if (g < 0) continue;
          const double dIe = oI + dI[t];
          if (dIe > opt.ratio * LG) continue; // beyond what the grid search can compare
          const double dGe = dG[g] < kInf ? oG + dG[g] + distance(cG[g], water.centroid(t)) : kInf;
          const double hl = std::max(hs, hG[g]);
          if (!(dGe - dIe > opt.excess * hl) || !(dGe > dIe / opt.ratio)) continue;
          ++gap_pairs[s];
          // Where the input path first leaves the active grid, from the source.
          Vec2 at = water.centroid(t);
          for (int u = t; u >= 0; u = pI[u])
            if (g_of_t[u] < 0) at = water.centroid(u);
          gap_places[s].push_back({at, hl, dGe < kInf ? (dGe - dIe) / hl : opt.radius});
        }
        for (const int i : rG)
          dG[i] = kInf, pG[i] = -1;
        for (const int t : rI)
          dI[t] = kInf, pI[t] = -1;
        rG.clear();
        rI.clear();
      }
    }
    std::vector<RawPlace> cuts, gaps;
    for (int s = 0; s < nsrc; ++s) {
      res.sources += used[s];
      res.shortcut_pairs += cut_pairs[s];
      res.closed_strait_pairs += gap_pairs[s];
      res.path_ratio_min = std::min(res.path_ratio_min, rmin[s]);
      cuts.insert(cuts.end(), cut_places[s].begin(), cut_places[s].end());
      gaps.insert(gaps.end(), gap_places[s].begin(), gap_places[s].end());
    }
    res.shortcuts = cluster_places(cuts, opt.examples, res.shortcut_examples);
    res.closed_straits = cluster_places(gaps, opt.examples, res.closed_strait_examples);
  }

  // Island polygons of the input contour.
  struct Island {
    int loop;
    std::vector<Vec2> ring;
    double area, perimeter;
    Box2 box;
  };
  std::vector<Island> islands;
  for (int l = 0; l < static_cast<int>(coast.loops().size()); ++l) {
    const CoastLoop& L = coast.loops()[l];
    if (!L.is_island() || L.count < 3) continue;
    Island is{l, {}, 0.0, 0.0, {}};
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
  res.input_islands = static_cast<int>(islands.size());
  std::vector<Box2> island_boxes;
  for (const Island& is : islands)
    island_boxes.push_back(is.box);
  const BoxGrid island_grid(island_boxes, 2.0 * mean_box_extent(island_boxes) + 1e-9, 4 * islands.size() + 16);

  // Holes: masked components and the grid's own hole loops, joined where they touch; those without an outer loop of
  // the grid are holes of the active region.
  {
    std::vector<int> comp(static_cast<std::size_t>(nt), -1);
    int nc = 0;
    for (int t = 0; t < nt; ++t) {
      if (active[t] || comp[t] >= 0) continue;
      std::vector<int> stack{t};
      comp[t] = nc;
      while (!stack.empty()) {
        const int u = stack.back();
        stack.pop_back();
        for (const int n : nbr[u])
          if (n >= 0 && !active[n] && comp[n] < 0) comp[n] = nc, stack.push_back(n);
      }
      ++nc;
    }
    // The grid's boundary loops (directed edges with the grid on their left) and their signed areas.
    std::vector<int> next(static_cast<std::size_t>(nv), -1), edge_tri(static_cast<std::size_t>(nv), -1);
    for (int t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k)
        if (nbr[t][k] < 0) next[tris[t][k]] = tris[t][(k + 1) % 3], edge_tri[tris[t][k]] = t;
    std::vector<int> loop_of(static_cast<std::size_t>(nv), -1);
    std::vector<double> loop_area;
    for (int v = 0; v < nv; ++v) {
      if (next[v] < 0 || loop_of[v] >= 0) continue;
      const int l = static_cast<int>(loop_area.size());
      double a = 0.0;
      for (int u = v; u >= 0 && loop_of[u] < 0; u = next[u]) {
        loop_of[u] = l;
        a += cross(nodes[u], nodes[next[u]]);
      }
      loop_area.push_back(0.5 * a);
    }
    const int nl = static_cast<int>(loop_area.size());
    UnionFind regions(static_cast<std::size_t>(nc + nl));
    for (int v = 0; v < nv; ++v) {
      if (next[v] < 0 || loop_of[v] < 0) continue;
      const int t = edge_tri[v];
      if (comp[t] >= 0) regions.unite(comp[t], nc + loop_of[v]);
    }
    std::vector<std::uint8_t> outer(static_cast<std::size_t>(nc + nl), 0), grid_hole(outer.size(), 0);
    for (int l = 0; l < nl; ++l) {
      const int r = regions.find(nc + l);
      if (loop_area[l] > 0.0)
        outer[r] = 1;
      else
        grid_hole[r] = 1;
    }
    // Per region: its masked triangles.
    std::map<int, std::vector<int>> members;
    for (int t = 0; t < nt; ++t)
      if (comp[t] >= 0) members[regions.find(comp[t])].push_back(t);
    std::vector<std::uint8_t> seen(static_cast<std::size_t>(nc + nl), 0);
    std::vector<std::pair<double, Vec2>> spurious;
    const auto consider = [&](int r) {
      if (seen[r] || outer[r]) return;
      seen[r] = 1;
      ++res.grid_holes;
      if (grid_hole[r]) return; // holds the island the block structure kept as a hole
      const auto it = members.find(r);
      if (it == members.end()) return;
      const std::vector<int>& ts = it->second;
      double hole_area = 0.0;
      Box2 box = triangle_box(nodes[tris[ts[0]][0]], nodes[tris[ts[0]][1]], nodes[tris[ts[0]][2]]);
      for (const int t : ts) {
        hole_area += area_of(t);
        const Box2 b = triangle_box(nodes[tris[t][0]], nodes[tris[t][1]], nodes[tris[t][2]]);
        box = {Vec2{std::min(box[0].x, b[0].x), std::min(box[0].y, b[0].y)},
               Vec2{std::max(box[1].x, b[1].x), std::max(box[1].y, b[1].y)}};
      }
      std::vector<int> cand;
      island_grid.query(box, cand);
      for (const int i : cand) {
        const Island& is = islands[i];
        if (!boxes_meet(box, is.box)) continue;
        double overlap = 0.0;
        for (const int t : ts) {
          const Vec2 a = nodes[tris[t][0]], b = nodes[tris[t][1]], c = nodes[tris[t][2]];
          if (boxes_meet(triangle_box(a, b, c), is.box)) overlap += polygon_in_triangle_area(is.ring, a, b, c);
        }
        if (overlap > 0.01 * std::min(hole_area, is.area)) return;
      }
      int big = ts[0];
      for (const int t : ts)
        if (area_of(t) > area_of(big)) big = t;
      spurious.push_back({hole_area, centroid(big)});
    };
    for (int t = 0; t < nt; ++t)
      if (comp[t] >= 0) consider(regions.find(comp[t]));
    for (int l = 0; l < nl; ++l)
      consider(regions.find(nc + l));
    res.spurious_holes = static_cast<int>(spurious.size());
    std::stable_sort(spurious.begin(), spurious.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    for (int k = 0; k < static_cast<int>(spurious.size()) && k < opt.examples; ++k)
      res.spurious_hole_examples.push_back({spurious[k].second, spurious[k].first, 0});
  }

  // Islands: resolvable, covered, or listed as too small.
  if (na > 0 && !islands.empty()) {
    std::vector<Box2> tboxes(static_cast<std::size_t>(na)), cboxes(static_cast<std::size_t>(na));
    for (int i = 0; i < na; ++i) {
      tboxes[i] = triangle_box(nodes[tris[act[i]][0]], nodes[tris[act[i]][1]], nodes[tris[act[i]][2]]);
      cboxes[i] = {cG[i], cG[i]};
    }
    const BoxGrid centres(cboxes, median_cell_size(tboxes), 4 * na + 16);
    const BoxGrid tgrid(tboxes, median_cell_size(tboxes), 8 * na + 16);
    std::vector<AuditIsland> audit(islands.size());
    std::vector<std::uint8_t> resolvable(islands.size(), 0), covered(islands.size(), 0);
#pragma omp parallel
    {
      std::vector<int> cand, near;
#pragma omp for schedule(dynamic, 1)
      for (int k = 0; k < static_cast<int>(islands.size()); ++k) {
        const Island& is = islands[k];
        // h at the island: the median size of the active triangles nearest to samples of its coast.
        const std::size_t stride = std::max<std::size_t>(1, is.ring.size() / 400);
        std::vector<double> hs;
        for (std::size_t p = 0; p < is.ring.size(); p += stride) {
          double best = kInf, hb = 0.0;
          for (double r = hG[0]; best == kInf && r < 1e12; r *= 4.0) {
            centres.query({is.ring[p] - Vec2{r, r}, is.ring[p] + Vec2{r, r}}, cand);
            for (const int i : cand)
              if (distance(cG[i], is.ring[p]) < best) best = distance(cG[i], is.ring[p]), hb = hG[i];
            if (cand.size() >= static_cast<std::size_t>(na)) break;
          }
          hs.push_back(hb);
        }
        std::nth_element(hs.begin(), hs.begin() + static_cast<std::ptrdiff_t>(hs.size() / 2), hs.end());
        const double h0 = hs[hs.size() / 2];
        near.clear();
        for (std::size_t p = 0; p < is.ring.size(); p += std::max<std::size_t>(1, stride / 2)) {
          const double r = 3.0 * h0;
          centres.query({is.ring[p] - Vec2{r, r}, is.ring[p] + Vec2{r, r}}, cand);
          for (const int i : cand)
            if (distance(cG[i], is.ring[p]) <= r) near.push_back(i);
        }
        centres.query(is.box, cand);
        for (const int i : cand)
          if (point_in_polygon(is.ring, cG[i])) near.push_back(i);
        std::sort(near.begin(), near.end());
        near.erase(std::unique(near.begin(), near.end()), near.end());
        AuditIsland& a = audit[k];
        a.loop = is.loop;
        a.at = is.ring[0];
        a.area = is.area;
        a.width = 2.0 * is.area / is.perimeter;
        if (near.empty()) continue;
        double amean = 0.0, hmean = 0.0;
        for (const int i : near)
          amean += aG[i], hmean += hG[i];
        amean /= static_cast<double>(near.size());
        hmean /= static_cast<double>(near.size());
        a.elements = is.area / amean;
        resolvable[k] = is.area >= 4.0 * amean && a.width >= hmean;
        a.needed_factor = resolvable[k] ? 1.0 : std::max({1.0, 4.0 * amean / is.area, std::pow(hmean / a.width, 2)});
        if (!resolvable[k]) continue;
        // Covered area: active triangles over it (clipped where the coast crosses them, whole where all land).
        double cov = 0.0;
        tgrid.query(is.box, cand);
        for (const int i : cand) {
          const int t = act[i];
          if (!boxes_meet(tboxes[i], is.box) || hint[t] == WaterHint::AllWater) continue;
          const Vec2 p = nodes[tris[t][0]], q = nodes[tris[t][1]], r = nodes[tris[t][2]];
          if (hint[t] == WaterHint::AllLand)
            cov += point_in_polygon(is.ring, cG[i]) ? aG[i] : 0.0;
          else
            cov += polygon_in_triangle_area(is.ring, p, q, r);
        }
        a.covered = std::min(1.0, cov / is.area);
        covered[k] = a.covered >= 0.5;
      }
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
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

} // namespace bsgen
