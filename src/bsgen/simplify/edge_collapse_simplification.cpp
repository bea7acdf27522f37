#include "bsgen/simplify/edge_collapse_simplification.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "bsgen/core/error.hpp"
#include "bsgen/core/side_by_side.hpp"
#include "bsgen/metrics/quality.hpp"
#include "bsgen/simplify/channel_closing.hpp"
#include "bsgen/simplify/mesh_halves.hpp"
#include "bsgen/simplify/simplifier_detail.hpp"

namespace bsgen {

using OpenMesh::HalfedgeHandle;
using simplify_detail::RunRole;
using simplify_detail::Simplifier;

namespace {

/// Σ area / h² over the live faces: proportional to the number of faces of size h that cover them.
double size_measure(const HalfedgeMesh& hm, const ScalarGrid& size) {
  const auto& m = hm.mesh;
  double sum = 0.0;
  for (auto f : m.faces()) {
    if (m.status(f).deleted()) continue;
    const auto p = face_points(hm, f);
    const double h = size.value((p[0] + p[1] + p[2]) / 3.0);
    if (h > 0.0) sum += 0.5 * std::fabs(orient2d(p[0], p[1], p[2])) / (h * h);
  }
  return sum;
}

/// The halves side by side with their cut frozen, each to split_slack × its share of the target; then the joined
/// mesh, with the halves' V_c, to the target. `hm` becomes the result.
SimplifyStats simplify_in_halves(HalfedgeMesh& hm, MeshHalves& halves, const ScalarGrid& size,
                                 const SimplifyOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const double w[2] = {size_measure(halves.part[0], size), size_measure(halves.part[1], size)};
  const double total = w[0] + w[1] > 0.0 ? w[0] + w[1] : 1.0;
  std::array<SimplifyOptions, 2> half_options{options, options};
  for (int p = 0; p < 2; ++p)
    half_options[p].target_faces =
        std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(options.split_slack * double(options.target_faces) *
                                                                    (w[p] > 0.0 ? w[p] / total : 0.5))));
  std::array<SimplifyStats, 2> half_stats;
  std::array<std::vector<std::vector<Vec2>>, 2> vc;
  const auto half = [&](int p) {
    RunRole role;
    role.frozen = &halves.frozen[p];
    role.finish = false;
    Simplifier s(halves.part[p], size, half_options[p], std::move(role));
    half_stats[p] = s.run();
    vc[p] = s.take_vc();
  };
  run_side_by_side([&] { half(0); }, [&] { half(1); });

  std::vector<std::pair<int, int>> origin_of;
  HalfedgeMesh joined = stitch_halves(halves, origin_of);
  RunRole role;
  role.vc.resize(origin_of.size());
  for (std::size_t i = 0; i < origin_of.size(); ++i)
    role.vc[i] = std::move(vc[origin_of[i].first][origin_of[i].second]);
  role.bridges_from_start = true;
  SimplifyStats st = Simplifier(joined, size, options, std::move(role)).run();
  hm = joined; // a copy (OpenMesh has no move), but of the small result
  st.input_faces = halves.faces[0] + halves.faces[1];
  st.cut_vertices = halves.cut_vertices;
  for (const SimplifyStats& h : half_stats) {
    st.collapses += h.collapses;
    st.boundary_collapses += h.boundary_collapses;
    st.virtual_contractions += h.virtual_contractions;
    st.islands_removed += h.islands_removed;
    st.index_rebuilds += h.index_rebuilds;
    st.poor_closures += h.poor_closures;
  }
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

} // namespace

SimplifyStats simplify_mesh(HalfedgeMesh& hm, const ScalarGrid& size, const SimplifyOptions& options) {
  if (options.target_faces == 0) throw OptionError("simplification needs a target face count ≥ 1");
  if (options.size_samples < 1) throw OptionError("simplification needs at least one size-field sample");
  if (!(options.min_mean_ratio >= 0.0 && options.min_mean_ratio < 1.0))
    throw OptionError("simplification min mean ratio must lie in [0, 1)");
  if (!(options.split_slack >= 1.0)) throw OptionError("simplification split_slack must be ≥ 1");
  if (size.empty()) throw OptionError("simplification needs a size field");
  if (options.split_min_faces > 0) {
    std::size_t faces = 0;
    for (auto f : hm.mesh.faces())
      faces += !hm.mesh.status(f).deleted();
    if (faces >= options.split_min_faces && faces >= 4 * options.target_faces) {
      MeshHalves halves;
      // The joined mesh must be able to coarsen the band along the cut: archipelago with 47 cut vertices, at 200
      // faces half of them survived, at 400 a tenth (as many as elsewhere).
      if (split_in_halves(hm, halves) && 8 * halves.cut_vertices <= options.target_faces)
        return simplify_in_halves(hm, halves, size, options);
    }
  }
  Simplifier s(hm, size, options);
  return s.run();
}

SimplifyResult simplify_to_faces(const OceanMesh& metric_mesh, const ScalarGrid& size, const SimplifyOptions& options,
                                 const Coastline* coast) {
  if (metric_mesh.crs.kind == CoordinateKind::Geographic)
    throw OptionError("simplification needs metric coordinates (project the mesh first)");
  SimplifyResult r{to_halfedge(metric_mesh), {}}; // built in place: OpenMesh has no move
  r.stats = simplify_to_faces(r.mesh, metric_mesh, size, options, coast);
  return r;
}

SimplifyStats simplify_to_faces(HalfedgeMesh& hm, const OceanMesh& metric_mesh, const ScalarGrid& size,
                                const SimplifyOptions& options, const Coastline* coast) {
  if (metric_mesh.crs.kind == CoordinateKind::Geographic)
    throw OptionError("simplification needs metric coordinates (project the mesh first)");
  ChannelClosingResult closed;
  if (options.close_channels_elements > 0.0 && options.block_edge_elements > 0 && options.target_faces > 0 &&
      !size.empty()) {
    // c² = Σ area / (√3/4 · h²) / (2·N_B): the scale that makes 2·N_B equilateral triangles of edge c·h fill the
    // domain.
    double equilateral = 0.0;
    for (const auto& t : metric_mesh.triangles) {
      const Vec2 a = metric_mesh.xy[t[0]], b = metric_mesh.xy[t[1]], c = metric_mesh.xy[t[2]];
      const double h = size.value((a + b + c) / 3.0);
      if (h > 0.0) equilateral += 0.5 * std::fabs(orient2d(a, b, c)) / (0.25 * std::sqrt(3.0) * h * h);
    }
    const double scale = std::sqrt(equilateral / double(options.target_faces));
    const double factor = options.close_channels_elements * scale / options.block_edge_elements;
    ChannelClosingOptions co;
    co.max_width = [&size, factor](Vec2 p) { return factor * size.value(p); };
    co.merge_distance = [&size, scale](Vec2 p) { return 3.0 * scale * size.value(p); };
    Coastline own;
    if (!coast) {
      own = build_coastline(metric_mesh);
      coast = &own;
    }
    closed = close_dead_end_channels(hm, *coast, co);
  }
  SimplifyStats st = simplify_mesh(hm, size, options);
  st.channel_triangles = closed.triangles_removed;
  st.channel_area = closed.area_removed;
  return st;
}

MeshCheck check_mesh(const HalfedgeMesh& hm, double min_mean_ratio) {
  const auto& m = hm.mesh;
  MeshCheck c;
  c.min_quality = std::numeric_limits<double>::infinity();
  for (auto f : m.faces()) {
    if (m.status(f).deleted()) continue;
    ++c.faces;
    const auto p = face_points(hm, f);
    const double q = mean_ratio(p[0], p[1], p[2]);
    c.min_quality = std::fmin(c.min_quality, q);
    if (q <= 0.0) ++c.inverted;
    if (q < min_mean_ratio) ++c.below_quality;
  }
  for (auto v : m.vertices()) {
    if (m.status(v).deleted()) continue;
    int gaps = 0;
    for (auto h : m.voh_range(v))
      if (m.is_boundary(h)) ++gaps;
    if (gaps > 1 || m.is_isolated(v)) ++c.nonmanifold_vertices;
  }
  std::vector<char> seen(m.n_halfedges(), 0);
  for (auto h : m.halfedges()) {
    if (m.status(h).deleted() || !m.is_boundary(h) || seen[h.idx()]) continue;
    double area2 = 0.0;
    HalfedgeHandle g = h;
    std::size_t guard = 0;
    do {
      seen[g.idx()] = 1;
      area2 += cross(hm.point(m.from_vertex_handle(g)), hm.point(m.to_vertex_handle(g)));
      g = m.next_halfedge_handle(g);
    } while (g != h && ++guard <= m.n_halfedges());
    ++c.boundary_loops;
    if (area2 > 0.0) ++c.holes; // boundary halfedges run CCW around holes, CW around outer loops
  }
  if (c.faces == 0) c.min_quality = 0.0;
  return c;
}

} // namespace bsgen
