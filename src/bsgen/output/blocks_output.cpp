#include "bsgen/output/blocks_output.hpp"

#include <cmath>
#include <map>

#include "bsgen/core/version.hpp"
#include "bsgen/geometry/projection.hpp"
#include "bsgen/io/atomic_file.hpp"
#include "bsgen/metrics/quad_quality.hpp"
#include "bsgen/metrics/quality.hpp"
#include "bsgen/output/gmsh_blocks.hpp"
#include "bsgen/output/vtu.hpp"

namespace bsgen::output {

// The readers and format primitives of io/ (fort.14/15/17, atomic files, boundary codes).
using namespace bsgen::io;

namespace {

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

VtuData triangle_vtu(const OceanMesh& mesh) {
  VtuData d = vtu_from_mesh(mesh);
  std::vector<double> q = triangle_quality(mesh);
  q.resize(d.num_cells(), NAN); // boundary line cells carry no quality
  d.add_cell_scalars("mean_ratio", std::move(q));
  return d;
}

VtuData quad_vtu(const QuadMesh& qm) {
  VtuData d;
  d.points = qm.xy;
  const std::vector<double> eta = quad_blossom_quality(qm);
  std::vector<double> blossom, condition;
  std::vector<std::int32_t> convex, kind;
  for (std::size_t f = 0; f < qm.quads.size(); ++f) {
    const auto& q = qm.quads[f];
    d.add_cell({q[0], q[1], q[2], q[3]});
    const std::array<Vec2, 4> p{qm.xy[q[0]], qm.xy[q[1]], qm.xy[q[2]], qm.xy[q[3]]};
    blossom.push_back(eta[f]);
    condition.push_back(condition_quality(p));
    convex.push_back(is_convex(p) ? 1 : 0);
    kind.push_back(0);
  }
  for (const auto& e : qm.boundary) {
    d.add_cell({e.a, e.b});
    blossom.push_back(NAN);
    condition.push_back(NAN);
    convex.push_back(-1);
    kind.push_back(static_cast<std::int32_t>(e.kind));
  }
  d.add_point_scalars("depth", qm.depth);
  d.add_cell_scalars("blossom_quality", std::move(blossom));
  d.add_cell_scalars("condition_quality", std::move(condition));
  d.add_cell_ints("convex", std::move(convex));
  d.add_cell_ints("boundary_kind", std::move(kind));
  return d;
}

nlohmann::json tri_summary(const OceanMesh& m) {
  const QualityStats s = quality_stats(triangle_quality(m));
  return {{"triangles", m.num_triangles()},
          {"nodes", m.num_nodes()},
          {"quality", {{"min", number(s.min)}, {"mean", number(s.mean)}, {"inverted", s.inverted}}}};
}

} // namespace

nlohmann::json block_structure_json(const BlockStructure& bs) {
  const auto& q = bs.quad_smoothing.after; // the blocks as delivered (equals the raw Blossom-Quad result when
                                           // smoothing is disabled)
  const auto& raw = bs.blossom.quality;
  nlohmann::json j;
  j["quads"] = bs.quads.quads.size();
  j["quad_quality"] = {{"min", number(q.min_blossom)},
                       {"mean", number(q.mean_blossom)},
                       {"measure", "Blossom-Quad eta = max(0, 1 - 2/pi * max_k |pi/2 - angle_k|)"}};
  j["quad_condition"] = {{"min", number(q.min_condition)}, {"mean", number(q.mean_condition)}};
  j["nonconvex_quads"] = q.nonconvex;
  j["invalid_quads"] = q.invalid;
  j["before_smoothing"] = {
      {"quad_quality", {{"min", number(raw.min_blossom)}, {"mean", number(raw.mean_blossom)}}},
      {"quad_condition", {{"min", number(raw.min_condition)}, {"mean", number(raw.mean_condition)}}},
      {"nonconvex_quads", raw.nonconvex}};
  j["smoothing"] = {{"moves", bs.quad_smoothing.moves},
                    {"resplits", bs.quad_smoothing.resplits},
                    {"seconds", bs.quad_smoothing.seconds}};
  j["simplified"] = tri_summary(bs.simplified);
  j["simplified"]["collapses"] = bs.simplify.collapses;
  j["simplified"]["virtual_contractions"] = bs.simplify.virtual_contractions;
  j["simplified"]["islands_removed"] = bs.simplify.islands_removed;
  j["simplified"]["channel_triangles_removed"] = bs.simplify.channel_triangles;
  j["simplified"]["channel_area_removed_km2"] = bs.simplify.channel_area * 1e-6;
  j["remeshed"] = tri_summary(bs.remeshed);
  j["remeshed"]["iterations"] = bs.remesh.iterations;
  j["remeshed"]["converged"] = bs.remesh.converged;
  j["remeshed"]["relative_length_in_band"] = {{"before", bs.remesh.bands_before.inside},
                                              {"after", bs.remesh.bands_after.inside}};
  j["parity_splits"] = bs.parity_splits;
  j["matching"] = {{"external_pairs", bs.blossom.matching.external_pairs},
                   {"merge_steps", bs.blossom.merge.steps},
                   {"nonconvex_repairs", bs.blossom.repairs}};
  nlohmann::json t = nlohmann::json::object();
  double total = 0.0;
  for (const auto& s : bs.timings) {
    t[s.stage] = s.seconds;
    total += s.seconds;
  }
  t["total"] = total;
  j["timings_s"] = t;
  return j;
}

std::vector<std::string> write_block_structure(const std::filesystem::path& dir, const BlockStructure& bs,
                                               const CoordinateSystem& metric_crs, nlohmann::json summary,
                                               const OceanMesh* input) {
  std::filesystem::create_directories(dir);
  std::vector<std::string> files;
  auto path = [&](const char* name) {
    files.push_back(name);
    return (dir / name).string();
  };
  write_vtu(path("simplified.vtu"), triangle_vtu(bs.simplified));
  write_vtu(path("remeshed.vtu"), triangle_vtu(bs.remeshed));
  write_vtu(path("quads.vtu"), quad_vtu(bs.quads));
  {
    std::vector<BlockLineGroup> groups;
    std::vector<int> group_of;
    if (input) {
      group_of = block_line_groups(bs.quads, *input, groups);
    } else {
      std::map<int, std::string> names;
      for (const QuadBoundaryEdge& e : bs.quads.boundary) {
        group_of.push_back(1000 + static_cast<int>(e.kind));
        names.emplace(group_of.back(), std::string(to_string(e.kind)));
      }
      for (const auto& [tag, name] : names)
        groups.push_back({tag, name});
    }
    write_blocks_msh(path("quads.msh"), bs.quads, to_input_coordinates(metric_crs, bs.quads.xy), group_of, groups);
  }
  files.push_back("blocks.json");
  summary["bsgen_version"] = std::string(version());
  summary["files"] = files;
  summary["coordinates"] = {{"vtu", "metres"},
                            {"msh", metric_crs.kind != CoordinateKind::ProjectedCpp
                                        ? "metres (as the input)"
                                        : "lon/lat degrees (as the input)"}};
  write_text_atomically(dir / "blocks.json", summary.dump(2) + "\n");
  return files;
}

} // namespace bsgen::output
