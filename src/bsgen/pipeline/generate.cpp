#include "bsgen/pipeline/generate.hpp"

#include <algorithm>
#include <chrono>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "bsgen/core/stage_clock.hpp"
#include "bsgen/fields/input_water.hpp"
#include "bsgen/fields/triangle_locator.hpp"
#include "bsgen/mesh/mesh_parts.hpp"
#include "bsgen/mesh/topology.hpp"
#include "bsgen/metrics/cfl.hpp"
#include "bsgen/pipeline/component_blocks.hpp"

namespace bsgen {

namespace {

/// The steps of one stage shown as progress of that stage: adapt_grid's steps (each a begin/update/end of its own)
/// move the stage's bar by their usual share of its time (a step that does not run is skipped over). Lines are not printed per step: the stage's own end reports it.
class StepsAsProgress final : public Progress {
public:
  StepsAsProgress(Progress* outer, std::vector<std::pair<std::string_view, double>> weights)
      : outer_(outer), weights_(std::move(weights)) {
    double total = 0.0;
    for (const auto& w : weights_)
      total += w.second;
    for (auto& w : weights_)
      w.second /= total;
  }
  void begin(std::string_view step) override {
    double before = 0.0;
    weight_ = 0.0;
    for (const auto& [name, w] : weights_) {
      if (name == step) {
        weight_ = w;
        break;
      }
      before += w;
    }
    start_ = std::max(start_, before);
    outer_->update(start_);
  }
  void update(double fraction) override { outer_->update(start_ + std::clamp(fraction, 0.0, 1.0) * weight_); }
  void end(double, std::string_view) override {
    start_ += weight_;
    weight_ = 0.0;
    outer_->update(start_);
  }

private:
  Progress* outer_;
  std::vector<std::pair<std::string_view, double>> weights_;
  double start_ = 0.0, weight_ = 0.0;
};

/// --component largest on a mesh of several bodies: the largest body, its forcing restricted to it, and the list of
/// bodies with their block shares. Leaves everything empty (and `forcing` untouched) when the whole mesh is gridded.
struct LargestBody {
  std::vector<BodyBlocks> bodies;
  OceanMesh mesh;
  std::optional<io::Fort15> fort15;
  std::optional<io::Fort17> fort17;
};

void select_largest_body(const OceanMesh& whole_mesh, const Options& options, const ForcingSources& whole_forcing,
                         LargestBody& body, ForcingSources& forcing) {
  if (options.components != ComponentMode::Largest || connected_components(whole_mesh).count <= 1) return;
  std::vector<MeshPart> parts = split_into_parts(whole_mesh);
  const std::size_t keep = largest_part(parts);
  for (std::size_t i = 0; i < parts.size(); ++i)
    body.bodies.push_back({parts[i].area, parts[i].mesh.num_triangles(), i == keep ? options.blocks : 0});
  if (whole_forcing.fort15) body.fort15 = *whole_forcing.fort15;
  if (whole_forcing.fort17) body.fort17 = *whole_forcing.fort17;
  restrict_forcing(whole_mesh, parts[keep], body.fort15 ? &*body.fort15 : nullptr,
                   body.fort17 ? &*body.fort17 : nullptr);
  forcing = {body.fort15 ? &*body.fort15 : nullptr, body.fort17 ? &*body.fort17 : nullptr};
  body.mesh = std::move(parts[keep].mesh);
}

/// §3 (block structure) with the coastline, the input's triangle index and its water built beside the size field's
/// extension, which takes longer than the half-edge mesh built there too. The coastline's progress line follows the
/// block structure's.
void build_blocks_and_coast(const OceanMesh& mesh, const Options& options, Progress* progress, GeneratedGrid& out,
                            std::optional<TriangleLocator>& locator) {
  double coast_seconds = 0.0;
  out.blocks = build_block_structure(mesh, options, progress, nullptr, &out.coast, [&] {
    const auto c0 = std::chrono::steady_clock::now();
    out.coast = build_coastline(mesh);
    coast_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
    locator.emplace(mesh);
    out.water = InputWater(mesh);
  });
  out.timings.push_back({"coastline", coast_seconds});
  if (progress) {
    progress->begin("coastline");
    progress->end(coast_seconds, fmt::format("{} segments, {} loops (built beside the size field)", out.coast.size(),
                                             out.coast.loops().size()));
  }
  out.timings.insert(out.timings.end(), out.blocks.timings.begin(), out.blocks.timings.end());
}

/// §4: adapt_grid on the refined grid, its steps shown as the stage's progress.
void adapt_stage(const Options& options, Progress* progress, GeneratedGrid& out) {
  StageClock clock(progress, out.timings, "adapt");
  std::optional<StepsAsProgress> steps;
  if (progress)
    steps.emplace(progress, std::vector<std::pair<std::string_view, double>>{{"density", 0.22},
                                                                             {"boundary", 0.2},
                                                                             {"mask", 0.08},
                                                                             {"fit", 0.3},
                                                                             {"slide", 0.07},
                                                                             {"density_final", 0.08},
                                                                             {"masked", 0.01},
                                                                             {"polish", 0.03},
                                                                             {"clip", 0.005},
                                                                             {"release", 0.005},
                                                                             {"closure", 0.04}});
  out.adapt =
      adapt_grid(out.grid, out.coast, out.blocks.fields.size, options.adapt, steps ? &*steps : nullptr, &out.water);
  for (const StageTiming& t : out.adapt.report.timings)
    out.timings.push_back({"adapt." + t.stage, t.seconds});
  clock.done(fmt::format("{} of {} triangles active",
                         out.adapt.mask.active.empty() ? out.grid.num_triangles() : out.adapt.mask.active_triangles,
                         out.grid.num_triangles()));
}

/// Depth by linear interpolation in the input mesh; nodes outside it (masked land, or a boundary vertex that could
/// not reach the coast) take the harmonically extended depth field. Then the interior vertices around the active
/// triangles whose CFL quotient is below the target move (adapt/cfl_raise.hpp), their depth with them.
void depth_and_cfl_stage(const OceanMesh& mesh, const TriangleLocator& locator, const Options& options,
                         const std::vector<std::array<int, 3>>& tris, Progress* progress, GeneratedGrid& out) {
  StageClock clock(progress, out.timings, "cfl");
  const ScalarGrid* fallback = out.blocks.fields.depth.empty() ? nullptr : &out.blocks.fields.depth;
  out.grid.depth = interpolate_depth(out.grid.xy, mesh, locator, fallback);
  const double target =
      cfl_target(options.cfl, cfl_stats(cfl_quotients(mesh)).min, mesh.num_triangles(), out.grid.num_triangles());
  const auto depth_at = [&](Vec2 p) { return interpolate_depth_at(p, mesh, locator, fallback); };
  CflWaterGuard guard;
  if (options.adapt.masks && !out.water.empty()) {
    guard.water = &out.water;
    guard.coast = &out.coast;
    guard.closure_distance = options.adapt.mask.closure_distance;
    guard.land_fraction = options.adapt.closure.land_fraction;
  }
  out.cfl = raise_cfl(out.grid.xy, tris, out.adapt.active, out.grid.depth, depth_at, target, options.cfl, &guard);
  clock.done(out.cfl.target > 0.0
                 ? fmt::format("target {:.1f}: min {:.1f} -> {:.1f}, {} -> {} triangles below, {} vertices moved",
                               out.cfl.target, out.cfl.min_before, out.cfl.min_after, out.cfl.below_before,
                               out.cfl.below_after, out.cfl.moved_vertices)
                 : std::string("no target"));
}

/// Boundary kinds of the active boundary, ExaStencils mask codes, fragment side kinds and open-sea forcing.
void attributes_stage(const OceanMesh& mesh, const ForcingSources& forcing, const std::vector<std::array<int, 3>>& tris,
                      Progress* progress, GeneratedGrid& out) {
  StageClock clock(progress, out.timings, "attributes");
  out.boundary = classify_active_boundary(out.grid.xy, tris, out.adapt.active, out.coast);
  out.mask_codes = exastencils_mask_codes(tris, out.adapt.active, out.boundary);
  out.side_kinds = fragment_side_kinds(out.grid, out.coast);
  out.forcing = interpolate_open_forcing(out.grid.xy, out.boundary, mesh, out.coast, forcing.fort15, forcing.fort17);
  clock.done(fmt::format("{} boundary edges, {} open-sea nodes, {} tidal constituents", out.boundary.edges.size(),
                         out.forcing.open_nodes.size(), out.forcing.names.size()));
}

/// Fragments to ranks, and the authors' index-order assignment beside it for comparison (Fragments mode).
void partition_stage(const Options& options, Progress* progress, GeneratedGrid& out) {
  StageClock clock(progress, out.timings, "partition");
  out.partition = partition_ranks(out.grid, out.adapt.active, options.partition);
  if (options.partition.balance == BalanceMode::Fragments)
    out.index_partition = index_order_partition(out.grid, out.adapt.active, options.partition.ranks);
  clock.done(fmt::format("{} ranks, {} shared block sides (index order: {}), active imbalance {:.3f}",
                         out.partition.ranks, out.partition.shared_sides, out.index_partition.shared_sides,
                         out.partition.active_imbalance));
}

} // namespace

GeneratedGrid generate_grid(const OceanMesh& whole_mesh, const Options& options, Progress* progress,
                            const ForcingSources& whole_forcing) {
  const auto t0 = std::chrono::steady_clock::now();
  options.validate();
  // --component largest on a mesh of several bodies: everything from here on sees only the largest body (its coast,
  // depths and open-boundary forcing); the bodies left out are listed in the report.
  LargestBody largest;
  ForcingSources forcing = whole_forcing;
  select_largest_body(whole_mesh, options, whole_forcing, largest, forcing);
  const OceanMesh& metric_mesh = largest.bodies.empty() ? whole_mesh : largest.mesh;
  GeneratedGrid out;
  std::optional<TriangleLocator> locator;
  build_blocks_and_coast(metric_mesh, options, progress, out, locator);
  if (!largest.bodies.empty()) {
    out.blocks.component_mode = ComponentMode::Largest;
    out.blocks.bodies = std::move(largest.bodies);
  }
  {
    StageClock clock(progress, out.timings, "refine");
    out.grid = refine_blocks(out.blocks.quads, options.refine, &out.refinement);
    clock.done(fmt::format("{} blocks × {} triangles, q min {:.3f}", out.grid.num_fragments(),
                           out.grid.triangles_per_fragment(), out.refinement.quality.min));
  }
  adapt_stage(options, progress, out);
  const auto tris = out.grid.triangles(); // connectivity is fixed from here on
  depth_and_cfl_stage(metric_mesh, *locator, options, tris, progress, out);
  attributes_stage(metric_mesh, forcing, tris, progress, out);
  partition_stage(options, progress, out);
  out.embedding.emplace();
  if (const std::string problem = check_block_grid(out.grid, &*out.embedding); !problem.empty())
    throw std::runtime_error("generate: the final grid is invalid: " + problem);
  out.total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

} // namespace bsgen
