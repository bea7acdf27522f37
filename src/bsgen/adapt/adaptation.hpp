#pragma once
// Internal to adapt/: the steps of adapt_grid (grid_adaptation.hpp) as the methods of one class, each step defined in
// the file named after it (adapt_density.cpp, adapt_pull.cpp, adapt_mask.cpp, adapt_fit.cpp, adapt_slide.cpp,
// adapt_polish.cpp, adapt_clip_release.cpp, adapt_closure.cpp; the set-up, the shared helpers and finish() in
// adaptation.cpp).
//
// Adaptation holds one grid's state across the steps: the grid's triangles and one-rings, the fan slots and the fold
// guard (built once), the positions (the grid's own node array, moved in place), the result with its active flags,
// and from prepare_fitting on the active boundary's chains, the vertex sets and the coast each chain vertex may be
// fitted to. The steps must run in this order, each exactly once (adapt_grid does so):
//   density_pass, pull_to_coast, mask, prepare_fitting, fit, slide, density_final, masked_part, polish, clip, release,
//   closure, finish.
// What each step guarantees is stated at its declaration below. Every move is quality-monotone for the moving vertex
// (DMO accepts only improvements) and a grid-boundary move that would fold the grid is undone (the fold guard), so
// the grid stays untangled. Each step that runs times itself under its name in the report (step()).

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "bsgen/adapt/adapt_metrics.hpp"
#include "bsgen/adapt/boundary_folds.hpp"
#include "bsgen/adapt/grid_adaptation.hpp"
#include "bsgen/core/stage_clock.hpp"
#include "bsgen/metrics/quality.hpp"

namespace bsgen::adapt_detail {

/// The size field at a point, and the size field times the land multiplier (for the passes before masking).
struct SizeAt {
  const ScalarGrid* size = nullptr;
  double operator()(Vec2 p) const { return size->value(p); }
};
struct SizeOnLandAt {
  const ScalarGrid* size = nullptr;
  const ScalarGrid* multiplier = nullptr;
  double operator()(Vec2 p) const {
    return multiplier->empty() ? size->value(p) : size->value(p) * multiplier->value(p);
  }
};

/// The steps of adapt_grid on one grid, sharing the fans, the active flags, the boundary chains and the solvers.
class Adaptation {
public:
  /// Builds the one-rings, fan slots and fold guard of `grid`, and the land multiplier when density.outside_size_factor
  /// > 1. The references must outlive the object; `grid.xy` is moved in place by the steps.
  Adaptation(BlockGrid& grid, const Coastline& coast, const ScalarGrid& size, const AdaptOptions& options,
             Progress* progress, const InputWater* water);

  /// 1. The interior vertices by density (from the coarse levels' start; size field inflated on land). Sets the
  /// interior and outer vertex lists and the interior solver that the later steps use.
  void density_pass();
  /// 1. The grid boundary towards the coast from outside: with masks the pull rounds (boundary_pull.hpp), then the
  /// boundary DMO that only approaches the coast, then one mean-ratio sweep of the interior.
  void pull_to_coast();

  /// 2. Masking (masking.hpp): res.active and res.mask; every triangle active without masks or coast.
  void mask();

  /// 3. The chains of the active boundary, the interior / masked-only vertex sets, and the coast each chain vertex may
  /// be fitted to (with the input's water). Must precede every later step.
  void prepare_fitting();
  /// 3. Rounds of mapping the chain vertices onto the coast, smoothing them along it and relaxing the active interior.
  void fit();
  /// 3. The chain vertices slide along the coast by DMO (density above slide.q_hat); coincident ones are separated.
  void slide();

  /// 4. The active interior by density again, then one mean-ratio sweep.
  void density_final();
  /// 4. The vertices with only masked triangles by mean ratio (keeps the masked part untangled).
  void masked_part();

  /// 5. Polish: the mean ratio alone around the worst active triangles. The density metric stops caring at q̂, and
  /// the slide ran before the final density pass moved the interior next to the coast, so the worst triangles of the
  /// grid sit at q̂ or on the coast; a few local mean-ratio sweeps lift them without touching the rest.
  void polish();

  /// 6. Ears below the floor: water tips the grid cannot resolve, their three vertices pinned on the coast; masked
  /// (sliver_clipping.hpp), the mask result updated.
  void clip();
  /// 6. Boundary vertices of active triangles still below the release floor may leave the coast a little.
  void release();

  /// 7. The closure at the fitted positions: what fitting moved onto land or across a jetty is masked, and the new
  /// boundary fitted (adapt/closure_repair.hpp).
  void closure();

  /// The distances of the final active boundary to the coast, and the result (moved out: call once, last).
  AdaptResult finish();

private:
  /// The state the closure step's rounds share (defined in adapt_closure.cpp).
  struct ClosureCheck;

  template <class F> void step(const char* name, F&& fn) {
    StageClock clock(progress, rep.timings, name);
    fn();
    clock.done("");
  }
  /// A step after masking masked `count` more triangles (res.active): the mask result follows, its active count
  /// and masked fraction with it.
  void record_masked(int count) {
    res.mask.active = res.active;
    res.mask.active_triangles -= count;
    res.mask.masked_fraction = double(res.active.size() - res.mask.active_triangles) / double(res.active.size());
  }
  /// slot_active from res.active, for every fan slot with a triangle.
  void refresh_slot_active() {
    for (std::size_t k = 0; k < slots.slot_triangle.size(); ++k)
      if (slots.slot_triangle[k] >= 0) slot_active[k] = res.active[slots.slot_triangle[k]];
  }
  /// How far each of `verts` may be fitted: fit.reach × its longest spoke.
  std::vector<double> fit_reach(std::span<const int> verts) const;
  /// An active triangle below mean ratio q (the polish and release steps collect the vertices of these).
  bool active_below(std::size_t t, double q) const {
    const auto& tr = tris[t];
    return res.active[t] && mean_ratio(xy[tr[0]], xy[tr[1]], xy[tr[2]]) < q;
  }
  /// Per chain vertex, its nearest coast segment: seeds the contour projection's queries (speed only).
  void refresh_contour_seeds(std::span<const int> verts);
  /// The polish, also after the closure repair: interior vertices (all their triangles active, not on the active
  /// boundary) by the mean ratio, active-boundary vertices along their allowed coast; around every active triangle
  /// below the floor, or only those flagged in `region`.
  void run_polish(const std::vector<std::uint8_t>* region);
  /// Without masks the grid boundary is the domain boundary: only near-degenerate triangles (below the mapping floor
  /// of that mode) free it.
  double release_below() const {
    return options.masks ? options.release.quality
                         : std::min(options.release.quality, options.fit.unmasked_min_quality);
  }
  /// The release, also after the closure repair when that fitted new boundary vertices.
  void run_release();
  /// One closure check: the active triangles moved since `c.last` and the neighbours of what the last check masked
  /// are repaired (repair_closure); `now` gets their pieces. Sums into the report and sets `c.last` to the positions.
  ClosureRepairResult check_closure(ClosureCheck& c, WaterPieces& now);
  /// After a closure round masked something: the new active boundary, and the vertices that joined it fitted onto
  /// the coast of their own water (`now`) and polished around.
  void fit_joined_boundary(const ClosureCheck& c, const WaterPieces& now);

  BlockGrid& grid;
  const Coastline& coast;
  const ScalarGrid& size;
  const AdaptOptions& options;
  Progress* progress;
  const InputWater* water;
  AdaptResult res;
  AdaptStepsResult& rep = res.report;
  const std::vector<std::array<int, 3>> tris;
  const int nv;
  const OneRings rings;
  const FanTriangles slots;
  const BoundaryFoldGuard fold_guard;
  std::vector<Vec2>& xy;
  ScalarGrid multiplier;
  const SizeAt h;
  const dmo::DensityMeanRatio<SizeAt> density;
  const SizeOnLandAt h_in;
  const dmo::DensityMeanRatio<SizeOnLandAt> density_in;
  std::vector<int> interior, outer;
  std::optional<DmoSolver> interior_solver;
  // From prepare_fitting on.
  BoundaryChains chains;
  std::vector<Vec2> xy_at_mask;
  std::vector<std::uint8_t> slot_active;
  std::vector<int> active_interior, masked_only;
  std::vector<std::uint8_t> on_chain;
  std::vector<int> contour_seed;
  CoastAllowance allowance;
  const CoastAllowance* allowed = nullptr;
  std::vector<int> edge_segment;
  std::optional<DmoSolver> active_solver;
  DmoParams relax;
};

} // namespace bsgen::adapt_detail
