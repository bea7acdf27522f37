#include "bsgen/report/grid_report.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <utility>

#include "bsgen/fields/signed_distance.hpp"
#include "bsgen/geometry/projection.hpp"
#include "bsgen/report/json_values.hpp"
#include "bsgen/report/utf8.hpp"

namespace bsgen {
namespace {

using detail::finite_or_null;

QualityStats subset_stats(const std::vector<double>& v, const std::vector<std::uint8_t>& keep) {
  std::vector<double> s;
  s.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    if (keep.empty() || keep[i]) s.push_back(v[i]);
  return quality_stats(s);
}

nlohmann::json distance_json(const DistanceStats& d) {
  return {{"max_m", finite_or_null(d.max)},
          {"mean_m", finite_or_null(d.mean)},
          {"p95_m", finite_or_null(d.p95)},
          {"max_rel", finite_or_null(d.max_relative)},
          {"mean_rel", finite_or_null(d.mean_relative)},
          {"p95_rel", finite_or_null(d.p95_relative)},
          {"samples", d.samples}};
}

/// A place of report.json (place_json) with `fields` added.
nlohmann::json place_with(Vec2 at, const GeneratedGrid& g,
                          std::initializer_list<std::pair<const char*, nlohmann::json>> fields) {
  nlohmann::json j = place_json(at, g);
  for (const auto& [key, value] : fields)
    j[key] = value;
  return j;
}

} // namespace

TopologyAudit measure_grid_topology(const GeneratedGrid& g) {
  return audit_topology(g.grid.xy, g.grid.triangles(), g.adapt.active, g.water, g.coast, {},
                        g.embedding ? &*g.embedding : nullptr);
}

nlohmann::json place_json(Vec2 p, const CoordinateSystem& crs) {
  nlohmann::json j = {{"x", p.x}, {"y", p.y}};
  if (crs.kind == CoordinateKind::ProjectedCpp) {
    const Vec2 ll = cpp_inverse(crs.projection, p);
    j["lon"] = ll.x;
    j["lat"] = ll.y;
  }
  return j;
}

nlohmann::json place_json(Vec2 p, const GeneratedGrid& g) { return place_json(p, g.grid.crs); }

nlohmann::json topology_json(const TopologyAudit& a, const GeneratedGrid& g) {
  const auto places = [&](const std::vector<AuditPlace>& v, const char* strength) {
    nlohmann::json arr = nlohmann::json::array();
    for (const AuditPlace& p : v) {
      nlohmann::json j = place_json(p.at, g);
      if (strength) j[strength] = p.strength;
      if (p.pairs > 1) j["pairs"] = p.pairs;
      arr.push_back(j);
    }
    return arr;
  };
  nlohmann::json topo = {{"overlapping_pairs", a.overlapping_pairs},
                         {"overlapping_pairs_all", a.overlapping_pairs_all},
                         {"overlap_examples", places(a.overlap_examples, nullptr)},
                         {"land_triangles", a.land_triangles},
                         {"land_examples", places(a.land_examples, "area_m2")},
                         {"shortcuts", a.shortcuts},
                         {"shortcut_pairs", a.shortcut_pairs},
                         {"shortcut_examples", places(a.shortcut_examples, "excess_h")},
                         {"path_ratio_min", finite_or_null(a.path_ratio_min)},
                         {"sources", a.sources},
                         {"spurious_holes", a.spurious_holes},
                         {"spurious_hole_examples", places(a.spurious_hole_examples, "area_m2")},
                         {"grid_holes", a.grid_holes},
                         {"input_islands", a.input_islands},
                         {"resolvable_islands", a.resolvable_islands},
                         {"covered_resolvable_islands", a.covered_islands},
                         {"clean", a.clean()}}; // its seconds are in timings_s (the one part that may differ)
  nlohmann::json covered = nlohmann::json::array();
  for (const AuditIsland& is : a.covered_examples)
    covered.push_back(place_with(is.at, g, {{"area_m2", is.area}, {"covered", is.covered}}));
  topo["covered_island_examples"] = covered;
  return topo;
}

nlohmann::json unrepresentable_json(const TopologyAudit& a, const GeneratedGrid& g) {
  const double nbu = static_cast<double>(g.grid.num_triangles());
  const auto needed = [&](double factor) { return static_cast<long long>(std::ceil(std::max(1.0, factor) * nbu)); };
  const std::vector<std::array<int, 3>> tris = g.grid.triangles();
  const auto mean_edge = [&](int t) {
    const auto& v = tris[t];
    return (distance(g.grid.xy[v[0]], g.grid.xy[v[1]]) + distance(g.grid.xy[v[1]], g.grid.xy[v[2]]) +
            distance(g.grid.xy[v[2]], g.grid.xy[v[0]])) /
           3.0;
  };
  // Barriers: land narrower than the triangles across it, kept closed by masking them (masking's bridges), as
  // places 2 h apart; the width is twice the distance from the place to the coast.
  nlohmann::json barriers = nlohmann::json::array();
  {
    const std::vector<std::uint8_t>& bridge = g.adapt.mask.bridge;
    std::vector<int> ts;
    for (std::size_t t = 0; t < bridge.size(); ++t)
      if (bridge[t]) ts.push_back(static_cast<int>(t));
    std::vector<std::uint8_t> used(ts.size(), 0);
    for (std::size_t i = 0; i < ts.size(); ++i) {
      if (used[i]) continue;
      used[i] = 1;
      const auto& v = tris[ts[i]];
      const Vec2 c = (g.grid.xy[v[0]] + g.grid.xy[v[1]] + g.grid.xy[v[2]]) / 3.0;
      const double h = mean_edge(ts[i]);
      int count = 1;
      for (std::size_t j = i + 1; j < ts.size(); ++j) {
        if (used[j]) continue;
        const auto& w = tris[ts[j]];
        if (distance(c, (g.grid.xy[w[0]] + g.grid.xy[w[1]] + g.grid.xy[w[2]]) / 3.0) <= 2.0 * h) used[j] = 1, ++count;
      }
      const double width = std::max(2.0 * std::fabs(signed_distance(g.coast, c)), 1e-3 * h);
      barriers.push_back(place_with(c, g,
                                    {{"width_m", width},
                                     {"element_m", h},
                                     {"triangles", count},
                                     {"nb_u_to_resolve", needed((h / width) * (h / width))}}));
    }
  }
  nlohmann::json straits = nlohmann::json::array();
  for (const AuditPlace& p : a.closed_strait_examples) {
    nlohmann::json j = place_with(p.at, g, {{"detour_h", p.strength}, {"pairs", p.pairs}, {"element_m", p.h}});
    // The input's own element there bounds the strait's width from above.
    const int t = g.water.locate(p.at);
    if (t >= 0) {
      const auto& c = g.water.corners(t);
      const double w = (distance(c[0], c[1]) + distance(c[1], c[2]) + distance(c[2], c[0])) / 3.0;
      j["width_m"] = w;
      j["nb_u_to_resolve"] = needed((p.h / w) * (p.h / w));
    }
    straits.push_back(j);
  }
  nlohmann::json islands = nlohmann::json::array();
  for (const AuditIsland& is : a.unresolvable)
    islands.push_back(place_with(is.at, g,
                                 {{"area_m2", is.area},
                                  {"width_m", is.width},
                                  {"elements", is.elements},
                                  {"nb_u_to_resolve", needed(is.needed_factor)}}));
  return {{"barriers", barriers.size()},     {"barrier_places", barriers},        {"closed_straits", a.closed_straits},
          {"closed_strait_places", straits}, {"islands", a.unresolvable_islands}, {"island_list", islands}};
}

Fidelity measure_grid_fidelity(const GeneratedGrid& g) {
  return measure_fidelity(g.grid.xy, g.grid.triangles(), g.adapt.active, g.coast, g.blocks.fields.size);
}

GridReport measure_grid(const GeneratedGrid& g, const OceanMesh& metric_input, bool fidelity) {
  GridReport r;
  const BlockGrid& grid = g.grid;
  r.blocks = grid.num_fragments();
  r.elements_per_block = grid.triangles_per_fragment();
  r.nodes_per_block_edge = grid.n;
  r.exastencils_compatible = exastencils_compatible(grid.n);
  r.triangles = grid.num_triangles();
  const std::vector<std::uint8_t>& active = g.adapt.active;
  r.active_triangles = 0;
  for (const std::uint8_t a : active)
    r.active_triangles += a != 0;
  r.masked_fraction = r.triangles ? double(r.triangles - r.active_triangles) / double(r.triangles) : 0.0;

  // Only the nodes, depths and triangles are measured here: to_ocean_mesh's boundary segments are not needed.
  OceanMesh mesh;
  mesh.crs = grid.crs;
  mesh.xy = grid.xy;
  mesh.depth = grid.depth;
  mesh.triangles = grid.triangles();
  r.quality = triangle_quality(mesh);
  r.cfl = cfl_quotients(mesh);
  r.active_quality = subset_stats(r.quality, active);
  r.all_quality = quality_stats(r.quality);
  {
    std::vector<double> c;
    for (std::size_t i = 0; i < r.cfl.size(); ++i) {
      if (!active[i] || std::isnan(r.cfl[i])) continue;
      c.push_back(r.cfl[i]);
      if (r.active_cfl_argmin < 0 || r.cfl[i] < r.cfl[static_cast<std::size_t>(r.active_cfl_argmin)])
        r.active_cfl_argmin = static_cast<int>(i);
      r.below_cfl_target += r.cfl[i] < g.cfl.target;
    }
    if (r.active_cfl_argmin >= 0) {
      const auto& t = mesh.triangles[static_cast<std::size_t>(r.active_cfl_argmin)];
      r.active_cfl_min_at = (mesh.xy[t[0]] + mesh.xy[t[1]] + mesh.xy[t[2]]) / 3.0;
    }
    r.active_cfl = cfl_stats(c);
    r.active_cfl.dry = 0;
    for (std::size_t i = 0; i < r.cfl.size(); ++i)
      r.active_cfl.dry += active[i] && std::isnan(r.cfl[i]);
    r.active_cfl_p001 = std::numeric_limits<double>::quiet_NaN();
    if (!c.empty()) {
      // The 0.1 % quantile: the value at rank floor(0.001 · (count − 1)) of the sorted quotients.
      const std::size_t k = static_cast<std::size_t>(0.001 * static_cast<double>(c.size() - 1));
      std::nth_element(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(k), c.end());
      r.active_cfl_p001 = c[k];
    }
  }
  r.input_nodes = metric_input.num_nodes();
  r.input_triangles = metric_input.num_triangles();
  r.input_quality = quality_stats(triangle_quality(metric_input));
  r.input_cfl = cfl_stats(cfl_quotients(metric_input));
  if (fidelity) r.fidelity = measure_grid_fidelity(g);
  return r;
}

nlohmann::json fidelity_json(const Fidelity& f) {
  return {{"grid_to_coast", distance_json(f.grid_to_coast)},
          {"coast_to_grid", distance_json(f.coast_to_grid)},
          {"hausdorff_m", finite_or_null(f.hausdorff)},
          {"hausdorff_rel", finite_or_null(f.hausdorff_relative)},
          {"islands",
           {{"total", f.islands.islands},
            {"resolvable", f.islands.resolvable},
            {"visible", f.islands.visible},
            {"missing", f.islands.missing},
            {"missing_area_m2", f.islands.missing_area},
            {"missing_elements", f.islands.missing_elements},
            {"missing_covered", f.islands.missing_covered}}}};
}

namespace {

/// report.json's `quality` object: over the active triangles, with the inverted ones and the minimum over all.
nlohmann::json grid_quality_json(const GridReport& r) {
  nlohmann::json q = detail::quality_summary_json(r.active_quality);
  q["inverted_all"] = r.all_quality.inverted;
  q["min_all"] = finite_or_null(r.all_quality.min);
  return q;
}

/// report.json's `cfl` object: the active triangles' quotients, the target and the raise towards it.
nlohmann::json grid_cfl_json(const GridReport& r, const GeneratedGrid& g) {
  nlohmann::json c = {{"min", finite_or_null(r.active_cfl.min)},
                      {"max", finite_or_null(r.active_cfl.max)},
                      {"dry", r.active_cfl.dry},
                      {"p001", finite_or_null(r.active_cfl_p001)},
                      {"target", finite_or_null(g.cfl.target)},
                      {"target_met", !(g.cfl.target > 0.0) || !(r.active_cfl.min < g.cfl.target)},
                      {"below_target", r.below_cfl_target},
                      {"raise",
                       {{"min_before", finite_or_null(g.cfl.min_before)},
                        {"below_before", g.cfl.below_before},
                        {"free_vertices", g.cfl.free_vertices},
                        {"moved_vertices", g.cfl.moved_vertices},
                        {"rounds", g.cfl.rounds}}}};
  if (r.active_cfl_argmin >= 0) {
    nlohmann::json at = place_json(r.active_cfl_min_at, g);
    at["triangle"] = r.active_cfl_argmin;
    c["min_at"] = at;
  }
  return c;
}

/// report.json's `boundary` object: the fitting of the active boundary and its edges by kind.
nlohmann::json boundary_json(const GeneratedGrid& g) {
  const AdaptStepsResult& a = g.adapt.report;
  nlohmann::json b = {{"vertices", a.boundary_vertices},
                      {"on_coastline", a.boundary_on_contour},
                      {"max_distance_m", a.boundary_max_distance},
                      {"max_distance_rel", a.boundary_max_relative},
                      {"mapped", a.fit.mapped},
                      {"partial", a.fit.partial},
                      {"rejected", a.fit.rejected},
                      {"smoothed", a.fit.smoothed},
                      {"slide_returned", a.slide_returned}};
  nlohmann::json kinds = nlohmann::json::object();
  for (int k = 1; k < kBoundaryKindCount; ++k)
    if (g.boundary.edge_counts[k])
      kinds[std::string(to_string(static_cast<BoundaryKind>(k)))] = g.boundary.edge_counts[k];
  b["edges_by_kind"] = kinds;
  return b;
}

nlohmann::json dmo_stats_json(const DmoResult& d) {
  return nlohmann::json{
      {"iterations", d.iterations}, {"updates", d.updates}, {"moves", d.moves}, {"converged", d.converged}};
}

/// report.json's `dmo` object: every DMO run of adapt, the polish and the pull.
nlohmann::json dmo_json(const AdaptStepsResult& a) {
  return {{"density", dmo_stats_json(a.density_before_mask)},
          {"density_coarse",
           {{"levels", a.density_coarse.levels},
            {"prolongated", a.density_coarse.prolongated},
            {"updates", a.density_coarse.updates}}},
          {"boundary", dmo_stats_json(a.boundary_before_mask)},
          {"slide", dmo_stats_json(a.slide)},
          {"density_final", dmo_stats_json(a.density_final)},
          {"masked", dmo_stats_json(a.masked)},
          {"polish", {{"rounds", a.polish_rounds}, {"vertices", a.polish_vertices}}},
          {"released_vertices", a.released_vertices},
          {"pull",
           {{"candidates", a.pull.candidates},
            {"pulled", a.pull.pulled},
            {"reached", a.pull.reached},
            {"margin_before_km", a.pull.before_m / 1e3},
            {"margin_after_km", a.pull.after_m / 1e3}}}};
}

/// The rank keys of report.json: ranks, fragments_per_rank, active_triangles_per_rank, rank_imbalance_active,
/// rank_shared_sides, rank_split_ranks, rank_method and (for the authors' assignment) index_order.
nlohmann::json ranks_json(const GeneratedGrid& g) {
  const RankPartition& p = g.partition;
  nlohmann::json j = {{"ranks", p.ranks},
                      {"fragments_per_rank", p.fragments_per_rank},
                      {"active_triangles_per_rank", p.active_per_rank},
                      {"rank_imbalance_active", p.active_imbalance},
                      {"rank_shared_sides", p.shared_sides},
                      {"rank_split_ranks", p.split_ranks},
                      {"rank_method", p.method}};
  if (g.index_partition.ranks > 0)
    j["index_order"] = {{"rank_shared_sides", g.index_partition.shared_sides},
                        {"rank_imbalance_active", g.index_partition.active_imbalance},
                        {"rank_split_ranks", g.index_partition.split_ranks}};
  return j;
}

/// report.json's `masking` object: the mask rules' counts and the closure after fitting.
nlohmann::json masking_json(const GeneratedGrid& g) {
  const MaskCounts& m = g.adapt.mask.counts;
  const AdaptStepsResult& a = g.adapt.report;
  return {{"enabled", !g.adapt.mask.active.empty()},
          {"outside", m.outside},
          {"major_outside", m.major_outside},
          {"vertex_rule", m.vertex_rule},
          {"manifold_masked", m.manifold_masked},
          {"manifold_unmasked", m.manifold_unmasked},
          {"zigzag", m.zigzag},
          {"strait_restored", m.strait_restored},
          {"slivers_clipped", m.slivers_clipped},
          {"closure",
           {{"bridges_found", m.bridges},
            {"conflict_edges_found", m.conflict_edges},
            {"masked", m.closure},
            {"manifold_forced", m.manifold_forced},
            {"after_fitting",
             {{"rounds", a.closure_rounds},
              {"bridges", a.closure.bridges},
              {"conflicts", a.closure.conflicts},
              {"land", a.closure.land},
              {"kept_land", a.closure.kept_land},
              {"manifold", a.closure.manifold}}}}}};
}

/// report.json's `simplification` object.
nlohmann::json simplification_json(const GeneratedGrid& g) {
  const SimplifyStats& sim = g.blocks.simplify;
  return {{"collapses", sim.collapses},
          {"bridges", sim.virtual_contractions},
          {"islands_closed", sim.islands_removed},
          {"channel_triangles_removed", sim.channel_triangles},
          {"channel_area_removed_km2", sim.channel_area * 1e-6},
          {"channels_reopened", g.blocks.channels_reopened},
          {"cut_vertices", sim.cut_vertices}};
}

/// report.json's `components` object: the separate water bodies of the input, how the blocks were shared (or which
/// body was kept).
nlohmann::json components_json(const GeneratedGrid& g) {
  nlohmann::json bodies = nlohmann::json::array();
  for (const BodyBlocks& b : g.blocks.bodies)
    bodies.push_back({{"area_km2", b.area_m2 * 1e-6}, {"input_triangles", b.triangles}, {"blocks", b.blocks}});
  const char* mode = g.blocks.bodies.size() <= 1                         ? "single"
                     : g.blocks.component_mode == ComponentMode::Largest ? "largest"
                                                                         : "shared_by_area";
  return {{"count", g.blocks.bodies.size()}, {"mode", mode}, {"bodies", bodies}};
}

} // namespace

nlohmann::json report_json(const GridReport& r, const GeneratedGrid& g) {
  nlohmann::json j = {{"blocks", r.blocks},
                      {"elements_per_block", r.elements_per_block},
                      {"nodes_per_block_edge", r.nodes_per_block_edge},
                      {"exastencils_compatible", r.exastencils_compatible},
                      {"triangles", r.triangles},
                      {"active_triangles", r.active_triangles},
                      {"masked_fraction", r.masked_fraction}};
  j["quality"] = grid_quality_json(r);
  j["cfl"] = grid_cfl_json(r, g);
  j["input"] = {
      {"nodes", r.input_nodes},
      {"triangles", r.input_triangles},
      {"quality", {{"min", finite_or_null(r.input_quality.min)}, {"mean", finite_or_null(r.input_quality.mean)}}},
      {"cfl",
       {{"min", finite_or_null(r.input_cfl.min)}, {"max", finite_or_null(r.input_cfl.max)}, {"dry", r.input_cfl.dry}}}};
  j["fidelity"] = fidelity_json(r.fidelity);
  j["boundary"] = boundary_json(g);
  j["dmo"] = dmo_json(g.adapt.report);
  nlohmann::json names = nlohmann::json::array(); // from the fort.15: any bytes, JSON needs UTF-8
  for (const auto& n : g.forcing.names)
    names.push_back(valid_utf8(n));
  j["forcing"] = {{"constituents", names}, {"open_nodes", g.forcing.open_nodes.size()}};
  j.update(ranks_json(g));
  j["masking"] = masking_json(g);
  j["simplification"] = simplification_json(g);
  j["components"] = components_json(g);
  j["refinement"] = {{"rotated", g.refinement.rotated_blocks},
                     {"repaired", g.refinement.repaired_blocks},
                     {"nonconvex", g.refinement.nonconvex_blocks}};
  nlohmann::json t = nlohmann::json::object();
  for (const StageTiming& s : g.timings)
    t[s.stage] = s.seconds;
  t["total"] = g.total_seconds;
  j["timings_s"] = t;
  return j;
}

} // namespace bsgen
