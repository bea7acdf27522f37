#include "bsgen/attributes/grid_attributes.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>
#include <nanoflann.hpp>

#include "bsgen/geometry/segment_distance.hpp"
#include "bsgen/mesh/topology.hpp"

namespace bsgen {

namespace {

using Complex = std::complex<double>;

void check_triangles(const std::vector<std::array<int, 3>>& triangles, std::size_t num_nodes, const char* where) {
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (int v : triangles[t])
      if (v < 0 || static_cast<std::size_t>(v) >= num_nodes)
        throw std::invalid_argument(std::string(where) + ": triangle " + std::to_string(t) + " names node " +
                                    std::to_string(v) + " outside [0, " + std::to_string(num_nodes) + ")");
}

std::size_t node_bound(const std::vector<std::array<int, 3>>& triangles) {
  int m = -1;
  for (const auto& t : triangles)
    for (int v : t) {
      if (v < 0) throw std::invalid_argument("exastencils_mask_codes: negative node index");
      m = std::max(m, v);
    }
  return static_cast<std::size_t>(m + 1);
}

BoundaryKind better(BoundaryKind a, BoundaryKind b) { return boundary_kind_rank(a) <= boundary_kind_rank(b) ? a : b; }

Complex phasor(double amplitude, double phase_deg) {
  return std::polar(amplitude, phase_deg * (std::numbers::pi / 180.0));
}

/// Phase of z in degrees in [0, 360): a tiny negative angle would round to 360 after the shift.
double phase_of(Complex z) {
  double ph = std::atan2(z.imag(), z.real()) * (180.0 / std::numbers::pi);
  if (ph < 0.0) ph += 360.0;
  if (ph >= 360.0) ph = 0.0;
  return ph;
}

struct NodeCloud {
  const std::vector<Vec2>* pts = nullptr;
  std::size_t kdtree_get_point_count() const { return pts->size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return dim == 0 ? (*pts)[i].x : (*pts)[i].y; }
  template <class B> bool kdtree_get_bbox(B&) const { return false; }
};
using NodeTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, NodeCloud>, NodeCloud, 2, std::uint32_t>;

/// Per-input-node complex forcing values: sums then means; `count` 0 = no value.
struct NodeValues {
  std::vector<std::vector<Complex>> z; ///< [constituent][input node]
  std::vector<int> count;              ///< per input node
  void init(std::size_t constituents, std::size_t nodes) {
    z.assign(constituents, std::vector<Complex>(nodes, Complex{}));
    count.assign(nodes, 0);
  }
  void finish() {
    for (auto& zc : z)
      for (std::size_t v = 0; v < zc.size(); ++v)
        if (count[v] > 1) zc[v] /= static_cast<double>(count[v]);
  }
};

} // namespace

int boundary_kind_rank(BoundaryKind kind) {
  switch (kind) {
  case BoundaryKind::OpenSea: return 0;
  case BoundaryKind::River: return 1;
  case BoundaryKind::Radiation: return 2;
  case BoundaryKind::Island: return 3;
  case BoundaryKind::Land: return 4;
  case BoundaryKind::Barrier: return 5;
  case BoundaryKind::Other: return 6;
  case BoundaryKind::Interior: return 7;
  }
  return 7;
}

BoundaryKind majority_kind(const std::array<int, kBoundaryKindCount>& votes) {
  BoundaryKind best = BoundaryKind::Interior;
  int best_votes = 0;
  for (int k = 0; k < kBoundaryKindCount; ++k) {
    const auto kind = static_cast<BoundaryKind>(k);
    const int v = votes[k];
    if (v > best_votes || (v == best_votes && v > 0 && boundary_kind_rank(kind) < boundary_kind_rank(best))) {
      best = kind;
      best_votes = v;
    }
  }
  return best;
}

BoundaryKind classify_edge(Vec2 a, Vec2 b, const Coastline& coast) {
  if (coast.empty()) return BoundaryKind::Land;
  std::array<int, kBoundaryKindCount> votes{};
  for (int i = 0; i < kEdgeSamples; ++i) {
    const double s = (2.0 * i + 1.0) / (2.0 * kEdgeSamples);
    const NearestHit hit = coast.classify(a + (b - a) * s);
    ++votes[static_cast<int>(hit.kind)];
  }
  return majority_kind(votes);
}

ActiveBoundary classify_active_boundary(const std::vector<Vec2>& nodes,
                                        const std::vector<std::array<int, 3>>& triangles,
                                        const std::vector<std::uint8_t>& active, const Coastline& coast) {
  if (active.size() != triangles.size())
    throw std::invalid_argument("classify_active_boundary: " + std::to_string(active.size()) + " active flags for " +
                                std::to_string(triangles.size()) + " triangles");
  check_triangles(triangles, nodes.size(), "classify_active_boundary");

  ActiveBoundary res;
  res.edge_kind.assign(triangles.size(), {BoundaryKind::Interior, BoundaryKind::Interior, BoundaryKind::Interior});
  res.node_kind.assign(nodes.size(), BoundaryKind::Interior);

  // An undirected edge with exactly one active half-edge bounds the active region.
  const EdgeGroups groups = group_edges(triangles, nodes.size());
  std::vector<int> half; // h = 3·t + k, sorted below → (triangle, local) order
  for (std::size_t g = 0; g < groups.groups(); ++g) {
    int n_active = 0, h_active = -1;
    for (int i = groups.start[g]; i < groups.start[g + 1]; ++i) {
      const int h = groups.half[i].h;
      if (active[h / 3]) {
        ++n_active;
        h_active = h;
      }
    }
    if (n_active == 1) half.push_back(h_active);
  }
  std::sort(half.begin(), half.end());

  res.edges.resize(half.size());
  const long long m = static_cast<long long>(half.size());
#pragma omp parallel for schedule(dynamic, 64)
  for (long long i = 0; i < m; ++i) {
    const int h = half[i];
    const int t = h / 3, k = h % 3;
    ActiveBoundaryEdge& e = res.edges[i];
    e.a = triangles[t][k];
    e.b = triangles[t][(k + 1) % 3];
    e.triangle = t;
    e.local = k;
    e.kind = classify_edge(nodes[e.a], nodes[e.b], coast);
  }

  for (const auto& e : res.edges) {
    res.edge_kind[e.triangle][e.local] = e.kind;
    ++res.edge_counts[static_cast<int>(e.kind)];
    res.node_kind[e.a] = better(res.node_kind[e.a], e.kind);
    res.node_kind[e.b] = better(res.node_kind[e.b], e.kind);
  }
  for (BoundaryKind k : res.node_kind)
    ++res.node_counts[static_cast<int>(k)];
  return res;
}

std::vector<int> exastencils_mask_codes(const std::vector<std::array<int, 3>>& triangles,
                                        const std::vector<std::uint8_t>& active, const ActiveBoundary& boundary) {
  if (active.size() != triangles.size() || boundary.edge_kind.size() != triangles.size())
    throw std::invalid_argument("exastencils_mask_codes: " + std::to_string(triangles.size()) + " triangles, " +
                                std::to_string(active.size()) + " active flags, " +
                                std::to_string(boundary.edge_kind.size()) + " boundary entries");
  std::vector<int> codes(triangles.size(), 0);
  std::vector<BoundaryKind> adjacent(triangles.size(), BoundaryKind::Interior);
  const EdgeGroups groups = group_edges(triangles, node_bound(triangles));
  for (std::size_t g = 0; g < groups.groups(); ++g) {
    // The best kind the active side gives this edge, then handed to every masked triangle on it.
    BoundaryKind kind = BoundaryKind::Interior;
    for (int i = groups.start[g]; i < groups.start[g + 1]; ++i) {
      const int h = groups.half[i].h;
      if (active[h / 3]) kind = better(kind, boundary.edge_kind[h / 3][h % 3]);
    }
    if (kind == BoundaryKind::Interior) continue;
    for (int i = groups.start[g]; i < groups.start[g + 1]; ++i) {
      const int t = groups.half[i].h / 3;
      if (!active[t]) adjacent[t] = better(adjacent[t], kind);
    }
  }
  for (std::size_t t = 0; t < triangles.size(); ++t)
    if (!active[t])
      codes[t] = adjacent[t] == BoundaryKind::Interior ? kExastencilsMasked : exastencils_code(adjacent[t]);
  return codes;
}

std::vector<std::array<BoundaryKind, 4>> fragment_side_kinds(const BlockGrid& grid, const Coastline& coast) {
  const std::size_t F = grid.fragments.size();
  if (grid.n < 2 || grid.fragment_nodes.size() != F * grid.n * grid.n)
    throw std::invalid_argument("fragment_side_kinds: fragment_nodes has " +
                                std::to_string(grid.fragment_nodes.size()) + " entries for " + std::to_string(F) +
                                " fragments of n = " + std::to_string(grid.n));
  for (int v : grid.fragment_nodes)
    if (v < 0 || v >= grid.num_nodes())
      throw std::invalid_argument("fragment_side_kinds: fragment node " + std::to_string(v) + " outside xy");

  std::vector<std::array<BoundaryKind, 4>> out(
      F, {BoundaryKind::Interior, BoundaryKind::Interior, BoundaryKind::Interior, BoundaryKind::Interior});
  const long long nf = static_cast<long long>(F);
#pragma omp parallel for schedule(dynamic, 4)
  for (long long f = 0; f < nf; ++f)
    for (int s = 0; s < 4; ++s) {
      if (grid.fragments[f].sides[s].neighbour >= 0) continue;
      const std::vector<int> v = grid.side_nodes(static_cast<int>(f), static_cast<Side>(s));
      std::array<int, kBoundaryKindCount> votes{};
      for (std::size_t i = 0; i + 1 < v.size(); ++i)
        ++votes[static_cast<int>(classify_edge(grid.xy[v[i]], grid.xy[v[i + 1]], coast))];
      out[f][s] = majority_kind(votes);
    }
  return out;
}

double interpolate_depth_at(Vec2 p, const OceanMesh& metric_input, const TriangleLocator& locator,
                            const ScalarGrid* fallback) {
  const TriangleLocation loc = locator.locate_barycentric(p);
  if (loc.triangle < 0) return fallback ? fallback->value(p) : std::numeric_limits<double>::quiet_NaN();
  const auto& t = metric_input.triangles[loc.triangle];
  return loc.bary[0] * metric_input.depth[t[0]] + loc.bary[1] * metric_input.depth[t[1]] +
         loc.bary[2] * metric_input.depth[t[2]];
}

std::vector<double> interpolate_depth(const std::vector<Vec2>& points, const OceanMesh& metric_input,
                                      const TriangleLocator& locator, const ScalarGrid* fallback) {
  if (metric_input.depth.size() != metric_input.xy.size())
    throw std::invalid_argument("interpolate_depth: " + std::to_string(metric_input.depth.size()) + " depths for " +
                                std::to_string(metric_input.xy.size()) + " nodes");
  if (locator.num_triangles() != metric_input.num_triangles())
    throw std::invalid_argument("interpolate_depth: the locator indexes " + std::to_string(locator.num_triangles()) +
                                " triangles, the mesh has " + std::to_string(metric_input.num_triangles()));
  if (fallback && fallback->empty()) fallback = nullptr;

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const long long np = static_cast<long long>(points.size());
  std::vector<double> out(points.size(), nan);
  std::vector<std::uint8_t> outside(points.size(), 0);
#pragma omp parallel for schedule(dynamic, 256)
  for (long long i = 0; i < np; ++i) {
    const Vec2 p = points[i];
    if (!is_finite(p)) continue;
    out[i] = interpolate_depth_at(p, metric_input, locator, fallback);
    // Input depths are finite (the readers refuse others): NaN here means outside the input without a fallback.
    outside[i] = !fallback && std::isnan(out[i]);
  }

  // Nearest input node for the rest; the tree is built only when needed.
  if (std::find(outside.begin(), outside.end(), std::uint8_t{1}) == outside.end() || metric_input.xy.empty())
    return out;
  NodeCloud cloud{&metric_input.xy};
  NodeTree tree(2, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
#pragma omp parallel for schedule(dynamic, 256)
  for (long long i = 0; i < np; ++i) {
    if (!outside[i]) continue;
    const double q[2] = {points[i].x, points[i].y};
    std::uint32_t idx = 0;
    double d2 = 0.0;
    if (tree.knnSearch(q, 1, &idx, &d2) == 1) out[i] = metric_input.depth[idx];
  }
  return out;
}

namespace {

/// Whether the fort.15 `f15` (may be null) carries EMO/EFA tables; std::invalid_argument when only some of its
/// constituents have one.
bool has_fort15_tables(const io::Fort15* f15) {
  if (!f15) return false;
  std::size_t with = 0;
  for (const auto& c : f15->boundary_forcing)
    if (!c.amplitude.empty() || !c.phase_deg.empty()) ++with;
  if (with != 0 && with != f15->boundary_forcing.size())
    throw std::invalid_argument("interpolate_open_forcing: only " + std::to_string(with) + " of " +
                                std::to_string(f15->boundary_forcing.size()) +
                                " fort.15 constituents have EMO/EFA tables");
  return with != 0;
}

/// The forcing per input node from the fort.15 tables, whose rows follow the OpenList nodes of `metric_input` in
/// fort.14 NETA order; the constituents' names and frequencies go to `out`.
NodeValues values_from_fort15(const io::Fort15& f15, const OceanMesh& metric_input, NodeForcing& out) {
  const std::size_t N = metric_input.num_nodes();
  std::vector<int> neta; // fort.14 NETA order
  for (const auto& s : metric_input.segments)
    if (s.source == SegmentSource::OpenList) neta.insert(neta.end(), s.nodes.begin(), s.nodes.end());
  for (int v : neta)
    if (v < 0 || static_cast<std::size_t>(v) >= N)
      throw std::invalid_argument("interpolate_open_forcing: open-boundary node " + std::to_string(v) +
                                  " outside the input mesh");
  const auto& bf = f15.boundary_forcing;
  NodeValues values;
  values.init(bf.size(), N);
  for (std::size_t c = 0; c < bf.size(); ++c) {
    if (bf[c].amplitude.size() != neta.size() || bf[c].phase_deg.size() != neta.size())
      throw std::invalid_argument("interpolate_open_forcing: fort.15 table of " + bf[c].name + " has " +
                                  std::to_string(bf[c].amplitude.size()) + " EMO and " +
                                  std::to_string(bf[c].phase_deg.size()) + " EFA values for " +
                                  std::to_string(neta.size()) + " open-boundary nodes");
    for (std::size_t r = 0; r < neta.size(); ++r)
      values.z[c][neta[r]] += phasor(bf[c].amplitude[r], bf[c].phase_deg[r]);
  }
  for (int v : neta)
    ++values.count[v];
  for (const auto& c : bf) {
    out.names.push_back(c.name);
    out.frequency.push_back(c.frequency);
  }
  return values;
}

/// The forcing per input node (of `N`) from the fort.17's sea edges, each edge's value going to both of its nodes;
/// names and frequencies from `f15` (may be null) when it has as many constituents, else "c0", "c1", … and 0, go to
/// `out`.
NodeValues values_from_fort17(const io::Fort17& f17, const io::Fort15* f15, std::size_t N, NodeForcing& out) {
  const auto& cs = f17.constituents;
  NodeValues values;
  values.init(cs.size(), N);
  for (int e : f17.sea) {
    if (e < 0 || static_cast<std::size_t>(e) >= f17.edges.size())
      throw std::invalid_argument("interpolate_open_forcing: fort.17 sea edge " + std::to_string(e) +
                                  " outside its edge list");
    for (int v : f17.edges[e].nodes)
      if (v < 0 || static_cast<std::size_t>(v) >= N)
        throw std::invalid_argument("interpolate_open_forcing: fort.17 sea edge " + std::to_string(e) + " names node " +
                                    std::to_string(v) + " outside the input mesh");
  }
  for (std::size_t c = 0; c < cs.size(); ++c) {
    if (cs[c].emo.size() != f17.sea.size() || cs[c].efa.size() != f17.sea.size())
      throw std::invalid_argument("interpolate_open_forcing: fort.17 constituent " + std::to_string(c) + " has " +
                                  std::to_string(cs[c].emo.size()) + " EMO and " + std::to_string(cs[c].efa.size()) +
                                  " EFA values for " + std::to_string(f17.sea.size()) + " sea edges");
    for (std::size_t r = 0; r < f17.sea.size(); ++r) {
      const Complex z = phasor(cs[c].emo[r], cs[c].efa[r]);
      for (int v : f17.edges[f17.sea[r]].nodes)
        values.z[c][v] += z;
    }
  }
  for (int e : f17.sea)
    for (int v : f17.edges[e].nodes)
      ++values.count[v];
  const bool named = f15 && f15->boundary_forcing.size() == cs.size();
  for (std::size_t c = 0; c < cs.size(); ++c) {
    // fmt::format avoids GCC 12's false -Wrestrict on "c" + std::to_string(c).
    out.names.push_back(named ? f15->boundary_forcing[c].name : fmt::format("c{}", c));
    out.frequency.push_back(named ? f15->boundary_forcing[c].frequency : 0.0);
  }
  return values;
}

/// The OpenSea segments of `coast`; std::invalid_argument for one naming a node outside the `N` input nodes.
std::vector<int> open_contour_segments(const Coastline& coast, std::size_t N) {
  std::vector<int> open_segments;
  const auto& segs = coast.segments();
  for (std::size_t s = 0; s < segs.size(); ++s) {
    if (segs[s].kind != BoundaryKind::OpenSea) continue;
    for (int v : {segs[s].node_a, segs[s].node_b})
      if (v >= 0 && static_cast<std::size_t>(v) >= N)
        throw std::invalid_argument("interpolate_open_forcing: contour segment " + std::to_string(s) + " names node " +
                                    std::to_string(v) + " outside the input mesh");
    open_segments.push_back(static_cast<int>(s));
  }
  return open_segments;
}

/// Each open node of `out` with finite coordinates takes the values at the nearest point of the `open_segments` of
/// `segs`, interpolated between the segment's end nodes that have one (OpenMP-parallel over the open nodes).
void interpolate_along_contour(const std::vector<Vec2>& nodes, const std::vector<CoastSegment>& segs,
                               const std::vector<int>& open_segments, const NodeValues& values, NodeForcing& out) {
  const std::size_t C = values.z.size();
  const auto has_value = [&](int v) { return v >= 0 && values.count[v] > 0; };
  const long long no = static_cast<long long>(out.open_nodes.size());
#pragma omp parallel for schedule(dynamic, 16)
  for (long long i = 0; i < no; ++i) {
    const int node = out.open_nodes[i];
    const Vec2 p = nodes[node];
    if (!is_finite(p)) continue;
    // Nearest point on the open contour; open boundaries have few segments, so a scan is cheap and exact.
    int best = -1;
    SegmentProjection bp;
    for (int s : open_segments) {
      const SegmentProjection pr = project_to_segment(p, segs[s].a, segs[s].b);
      if (best < 0 || pr.distance2 < bp.distance2) {
        best = s;
        bp = pr;
      }
    }
    const int va = segs[best].node_a, vb = segs[best].node_b;
    const bool ha = has_value(va), hb = has_value(vb);
    if (!ha && !hb) continue;
    const double wa = ha && hb ? 1.0 - bp.t : (ha ? 1.0 : 0.0);
    const double wb = ha && hb ? bp.t : (hb ? 1.0 : 0.0);
    for (std::size_t c = 0; c < C; ++c) {
      // An exact end keeps that node's value untouched (no 0·z rounding of the other end).
      Complex z;
      if (wb == 0.0)
        z = values.z[c][va];
      else if (wa == 0.0)
        z = values.z[c][vb];
      else
        z = wa * values.z[c][va] + wb * values.z[c][vb];
      out.amplitude[c][node] = std::abs(z);
      out.phase_deg[c][node] = phase_of(z);
    }
  }
}

} // namespace

NodeForcing interpolate_open_forcing(const std::vector<Vec2>& nodes, const ActiveBoundary& boundary,
                                     const OceanMesh& metric_input, const Coastline& coast, const io::Fort15* f15,
                                     const io::Fort17* f17) {
  if (nodes.size() != boundary.node_kind.size())
    throw std::invalid_argument("interpolate_open_forcing: " + std::to_string(nodes.size()) + " nodes but " +
                                std::to_string(boundary.node_kind.size()) + " node kinds");
  NodeForcing out;
  for (std::size_t v = 0; v < nodes.size(); ++v)
    if (boundary.node_kind[v] == BoundaryKind::OpenSea) out.open_nodes.push_back(static_cast<int>(v));

  const std::size_t N = metric_input.num_nodes();
  NodeValues values;
  if (has_fort15_tables(f15))
    values = values_from_fort15(*f15, metric_input, out);
  else if (f17 && !f17->constituents.empty())
    values = values_from_fort17(*f17, f15, N, out);
  else
    return out; // no forcing source
  values.finish();

  const std::size_t C = values.z.size();
  out.amplitude.assign(C, std::vector<double>(nodes.size(), 0.0));
  out.phase_deg.assign(C, std::vector<double>(nodes.size(), 0.0));
  const std::vector<int> open_segments = open_contour_segments(coast, N);
  if (open_segments.empty()) return out;
  interpolate_along_contour(nodes, coast.segments(), open_segments, values, out);
  return out;
}

} // namespace bsgen
