// The path part of the topology audit: shortcuts (water paths the active grid opens that the input does not have) and
// closed straits (input paths the active grid makes much longer or cuts), from Dijkstra searches in the dual graphs
// of the active grid and of the input (metrics/topology_audit.hpp).

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <queue>
#include <utility>

#include "bsgen/core/union_find.hpp"
#include "bsgen/fields/signed_distance.hpp"
#include "bsgen/geometry/predicates.hpp"
#include "bsgen/metrics/topology_audit_detail.hpp"

namespace bsgen::detail {
namespace {

/// A candidate place of one point pair: where, the local h, and its excess in units of h.
struct RawPlace {
  Vec2 at;
  double h = 0.0;
  double strength = 0.0;
};

/// Places closer than 2·max(h_i, h_j) are one (single linkage); returns the number of clusters and puts the
/// `examples` best supported ones (most pairs first) into `out`.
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

/// One Dijkstra search's distances and parents (kInf and −1 where not reached) and the nodes it reached, reusable.
struct ShortestPaths {
  std::vector<double> dist;
  std::vector<int> parent;
  std::vector<int> reached;
  explicit ShortestPaths(int n) : dist(static_cast<std::size_t>(n), kInf), parent(static_cast<std::size_t>(n), -1) {}
  /// Back to nothing reached (touching only what the last search reached).
  void reset() {
    for (const int i : reached)
      dist[i] = kInf, parent[i] = -1;
    reached.clear();
  }
};

/// Dijkstra from `start` up to distance `limit` into `sp` (reset). `neighbours(i, visit)` calls visit(j, step) for
/// every neighbour j of i with the step length between them, in a fixed order.
template <class Neighbours> void bounded_dijkstra(int start, double limit, ShortestPaths& sp, Neighbours&& neighbours) {
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> pq;
  sp.dist[start] = 0.0;
  sp.reached.push_back(start);
  pq.emplace(0.0, start);
  while (!pq.empty()) {
    const Item top = pq.top();
    pq.pop();
    const double d = top.first;
    const int i = top.second;
    if (d > sp.dist[i]) continue;
    neighbours(i, [&](int j, double step) {
      const double nd = d + step;
      if (nd > limit || !(nd < sp.dist[j])) return;
      if (sp.dist[j] == kInf) sp.reached.push_back(j);
      sp.dist[j] = nd;
      sp.parent[j] = i;
      pq.emplace(nd, j);
    });
  }
}

/// What the searches from one source found.
struct SourceFindings {
  bool used = false; ///< the source lies in both meshes
  int cut_pairs = 0, gap_pairs = 0;
  double rmin = 1.0;
  std::vector<RawPlace> cuts, gaps;
};

/// The searches from every source, on one grid and input: the maps between the two meshes, then per source a
/// search in each and the comparison of their distances.
class PathAudit {
public:
  PathAudit(const AuditGrid& grid, const InputWater& water, const Coastline& coast, const TopologyAuditOptions& opt)
      : g_(grid), water_(water), coast_(coast), opt_(opt), ni_(water.size()), locator_(grid.nodes, grid.tris, grid.act),
        i_cache_(static_cast<std::size_t>(grid.size())) {
    locate_input_centroids();
  }

  /// Every source's findings, summed and clustered into `res`.
  void run(TopologyAudit& res) {
    const std::vector<Vec2> src = sources();
    const int nsrc = static_cast<int>(src.size());
    std::vector<SourceFindings> found(src.size());
#pragma omp parallel
    {
      ShortestPaths in_grid(g_.size()), in_input(ni_);
#pragma omp for schedule(dynamic, 1)
      for (int s = 0; s < nsrc; ++s)
        search_from(src[s], in_grid, in_input, found[s]);
    }
    std::vector<RawPlace> cuts, gaps;
    for (int s = 0; s < nsrc; ++s) {
      res.sources += found[s].used;
      res.shortcut_pairs += found[s].cut_pairs;
      res.closed_strait_pairs += found[s].gap_pairs;
      res.path_ratio_min = std::min(res.path_ratio_min, found[s].rmin);
      cuts.insert(cuts.end(), found[s].cuts.begin(), found[s].cuts.end());
      gaps.insert(gaps.end(), found[s].gaps.begin(), found[s].gaps.end());
    }
    res.shortcuts = cluster_places(cuts, opt_.examples, res.shortcut_examples);
    res.closed_straits = cluster_places(gaps, opt_.examples, res.closed_strait_examples);
  }

private:
  /// One source's place in both meshes and its search radii.
  struct Source {
    double hs;     ///< h at the source (of its active grid triangle)
    double LG, LI; ///< the search radii in the grid and in the input
    double oG, oI; ///< from the source to the centroids of its grid and its input triangle
  };

  void locate_input_centroids();
  std::vector<Vec2> sources() const;
  void add_offshore_sources(std::vector<Vec2>& src) const;
  void search_from(Vec2 at, ShortestPaths& dG, ShortestPaths& dI, SourceFindings& out) const;
  void find_shortcuts(const Source& s, const ShortestPaths& G, const ShortestPaths& I, SourceFindings& out) const;
  void find_closed_straits(const Source& s, const ShortestPaths& G, const ShortestPaths& I, SourceFindings& out) const;

  /// The input triangle under grid centroid i, located when a search first needs it (a pure function of the
  /// triangle, so the threads that race to fill an entry store the same value).
  int input_of_grid(int i) const {
    int v = i_cache_[i].load(std::memory_order_relaxed);
    if (v == -2) {
      v = water_.locate(g_.centre[i]);
      i_cache_[i].store(v, std::memory_order_relaxed);
    }
    return v;
  }

  const AuditGrid& g_;
  const InputWater& water_;
  const Coastline& coast_;
  const TopologyAuditOptions& opt_;
  const int ni_;
  const ActiveLocator locator_;
  std::vector<int> g_of_t_;          ///< per input triangle: the active index holding its centroid, −1
  std::vector<int> inv_start_, inv_; ///< per active index: the input triangles whose centroid it holds (CSR)
  mutable std::vector<std::atomic<int>> i_cache_; ///< per active index: input_of_grid, −2 until located
};

/// g_of_t_, its inverse inv_start_/inv_, and i_cache_ emptied.
void PathAudit::locate_input_centroids() {
  const int ni = ni_, na = g_.size();
  g_of_t_.assign(static_cast<std::size_t>(ni), -1);
#pragma omp parallel for schedule(dynamic, 1024)
  for (int t = 0; t < ni; ++t)
    if (water_.area(t) > 0.0) g_of_t_[t] = locator_.locate(water_.centroid(t));
  for (auto& c : i_cache_)
    c.store(-2, std::memory_order_relaxed);
  inv_start_.assign(static_cast<std::size_t>(na) + 1, 0);
  for (int t = 0; t < ni; ++t)
    if (g_of_t_[t] >= 0) ++inv_start_[g_of_t_[t] + 1];
  for (int i = 0; i < na; ++i)
    inv_start_[i + 1] += inv_start_[i];
  inv_.resize(static_cast<std::size_t>(inv_start_[na]));
  std::vector<int> fill(inv_start_.begin(), inv_start_.end() - 1);
  for (int t = 0; t < ni; ++t)
    if (g_of_t_[t] >= 0) inv_[static_cast<std::size_t>(fill[g_of_t_[t]]++)] = t;
}

/// The sources: coast edges' midpoints moved into the water (two thirds), then input centroids 0.5–2 h off the coast.
std::vector<Vec2> PathAudit::sources() const {
  std::vector<Vec2> src;
  const int n_edge_src = (2 * opt_.sources + 2) / 3;
  const std::size_t ns = coast_.size();
  if (ns > 0 && n_edge_src > 0) {
    const std::size_t step = std::max<std::size_t>(1, (ns + n_edge_src - 1) / n_edge_src);
    for (std::size_t s = 0; s < ns; s += step) {
      const CoastSegment& sg = coast_.segments()[s];
      const Vec2 d = sg.b - sg.a;
      src.push_back(0.5 * (sg.a + sg.b) + 0.3 * Vec2{-d.y, d.x});
    }
  }
  add_offshore_sources(src);
  return src;
}

/// Appends the centroids of input triangles off the coast (no corner on it) at 0.5 to 2 h from it, evenly spread
/// over those found, up to opt_.sources in all.
void PathAudit::add_offshore_sources(std::vector<Vec2>& src) const {
  const int ni = ni_;
  // a triangle touches the coast when one of its corners is a coast node
  std::vector<std::uint8_t> coast_node;
  int max_node = 0;
  for (int t = 0; t < ni; ++t)
    for (const int n : water_.nodes(t))
      max_node = std::max(max_node, n + 1);
  coast_node.assign(static_cast<std::size_t>(max_node), 0);
  for (int t = 0; t < ni; ++t)
    for (int k = 0; k < 3; ++k)
      if (water_.neighbour(t, k) < 0) coast_node[water_.nodes(t)[k]] = coast_node[water_.nodes(t)[(k + 1) % 3]] = 1;
  // Candidates: every k-th input triangle (k so that about 30 per source are tried), queried for their distance.
  const int want_c = std::max(1, opt_.sources - static_cast<int>(src.size()));
  const int stride = std::max(1, ni / (30 * want_c));
  std::vector<std::uint8_t> ok(static_cast<std::size_t>(ni), 0);
#pragma omp parallel for schedule(dynamic, 256)
  for (int t = 0; t < ni; t += stride) {
    const auto& n = water_.nodes(t);
    if (g_of_t_[t] < 0 || coast_node[n[0]] || coast_node[n[1]] || coast_node[n[2]]) continue;
    const double h = g_.h[g_of_t_[t]];
    const double d = coast_.nearest(water_.centroid(t)).distance;
    ok[t] = d >= 0.5 * h && d <= 2.0 * h;
  }
  std::vector<int> coastal;
  for (int t = 0; t < ni; ++t)
    if (ok[t]) coastal.push_back(t);
  const int want = opt_.sources - static_cast<int>(src.size());
  if (!coastal.empty() && want > 0) {
    const std::size_t step = std::max<std::size_t>(1, (coastal.size() + want - 1) / want);
    for (std::size_t k = 0; k < coastal.size(); k += step)
      src.push_back(water_.centroid(coastal[k]));
  }
}

/// The searches from one source in the grid and in the input (`G`, `I`: this thread's, left reset), compared.
void PathAudit::search_from(Vec2 at, ShortestPaths& G, ShortestPaths& I, SourceFindings& out) const {
  const int gs = locator_.locate(at), is = water_.locate(at);
  if (gs < 0 || is < 0) return;
  out.used = true;
  const double hs = g_.h[gs], LG = opt_.radius * hs, LI = 2.0 * LG + 4.0 * hs;
  const Source s{hs, LG, LI, distance(at, g_.centre[gs]), distance(at, water_.centroid(is))};
  const std::vector<Vec2>& cG = g_.centre;
  bounded_dijkstra(gs, LG, G, [&](int i, auto&& visit) {
    for (const int n : g_.nbr[g_.act[i]]) {
      if (n < 0 || g_.slot[n] < 0) continue;
      const int j = g_.slot[n];
      visit(j, distance(cG[i], cG[j]));
    }
  });
  bounded_dijkstra(is, LI, I, [&](int t, auto&& visit) {
    for (int k = 0; k < 3; ++k) {
      const int o = water_.neighbour(t, k);
      if (o < 0) continue;
      visit(o, distance(water_.centroid(t), water_.centroid(o)));
    }
  });
  find_shortcuts(s, G, I, out);
  find_closed_straits(s, G, I, out);
  G.reset();
  I.reset();
}

/// Shortcuts: targets in the grid's reach (input centroids in the active triangles it reached) whose grid path is
/// below opt.ratio × their input path and more than opt.excess·h shorter; each placed where the excess (input minus
/// grid distance from the source) rises the most along the grid path.
void PathAudit::find_shortcuts(const Source& s, const ShortestPaths& G, const ShortestPaths& I,
                               SourceFindings& out) const {
  const std::vector<Vec2>& cG = g_.centre;
  const std::vector<double>& dG = G.dist;
  const std::vector<double>& dI = I.dist;
  const std::vector<int>& pG = G.parent;
  // The excess at grid triangle i, NaN where undefined.
  const auto excess_at = [&](int i) {
    const int it = input_of_grid(i);
    if (it < 0) return std::numeric_limits<double>::quiet_NaN();
    const double di = dI[it] < kInf ? s.oI + dI[it] + distance(cG[i], water_.centroid(it)) : s.oI + s.LI;
    return di - (s.oG + dG[i]);
  };
  for (const int g : G.reached)
    for (int k = inv_start_[g]; k < inv_start_[g + 1]; ++k) {
      const int t = inv_[k];
      const double dGe = s.oG + dG[g] + distance(cG[g], water_.centroid(t));
      const double dIe = dI[t] < kInf ? s.oI + dI[t] : s.oI + s.LI;
      const double hl = std::max(s.hs, g_.h[g]);
      if (!(dIe - dGe > opt_.excess * hl)) continue;
      out.rmin = std::min(out.rmin, dGe / dIe);
      if (!(dGe < opt_.ratio * dIe)) continue;
      ++out.cut_pairs;
      // Where: the largest rise of the excess along the grid path, the last step into the target included.
      double best = dIe - dGe - (std::isnan(excess_at(g)) ? 0.0 : excess_at(g));
      Vec2 at = 0.5 * (cG[g] + water_.centroid(t));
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
      out.cuts.push_back({at, hl, (dIe - dGe) / hl});
    }
}

/// Closed straits: water the input reaches quickly that lies in active triangles the grid reaches slowly (or not);
/// each placed where the input path first leaves the active grid, from the source.
void PathAudit::find_closed_straits(const Source& s, const ShortestPaths& G, const ShortestPaths& I,
                                    SourceFindings& out) const {
  const std::vector<double>& dG = G.dist;
  const std::vector<double>& dI = I.dist;
  const std::vector<int>& pI = I.parent;
  for (const int t : I.reached) {
    const int g = g_of_t_[t];
    if (g < 0) continue;
    const double dIe = s.oI + dI[t];
    if (dIe > opt_.ratio * s.LG) continue; // beyond what the grid search can compare
    const double dGe = dG[g] < kInf ? s.oG + dG[g] + distance(g_.centre[g], water_.centroid(t)) : kInf;
    const double hl = std::max(s.hs, g_.h[g]);
    if (!(dGe - dIe > opt_.excess * hl) || !(dGe > dIe / opt_.ratio)) continue;
    ++out.gap_pairs;
    Vec2 at = water_.centroid(t);
    for (int u = t; u >= 0; u = pI[u])
      if (g_of_t_[u] < 0) at = water_.centroid(u);
    out.gaps.push_back({at, hl, dGe < kInf ? (dGe - dIe) / hl : opt_.radius});
  }
}

} // namespace

void audit_paths(const AuditGrid& grid, const InputWater& water, const Coastline& coast,
                 const TopologyAuditOptions& opt, TopologyAudit& res) {
  PathAudit(grid, water, coast, opt).run(res);
}

} // namespace bsgen::detail
