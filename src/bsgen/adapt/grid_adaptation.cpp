#include "bsgen/adapt/grid_adaptation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "bsgen/adapt/adapt_metrics.hpp"
#include "bsgen/adapt/boundary_folds.hpp"
#include "bsgen/adapt/closure_repair.hpp"
#include "bsgen/adapt/coarse_level_start.hpp"
#include "bsgen/adapt/land_multiplier.hpp"
#include "bsgen/adapt/ring_band.hpp"
#include "bsgen/adapt/sliver_clipping.hpp"
#include "bsgen/core/error.hpp"
#include "bsgen/fields/signed_distance.hpp"
#include "bsgen/mesh/topology.hpp"
#include "bsgen/metrics/quality.hpp"

namespace bsgen {

void AdaptOptions::validate() const {
  if (!(outside_size_factor >= 1.0 && outside_size_factor <= 100.0))
    throw OptionError("adapt: outside_size_factor must be in [1, 100]");
  if (!(spared_island_area >= 0.0) || !std::isfinite(spared_island_area))
    throw OptionError("adapt: spared_island_area must be ≥ 0");
  if (!(q_hat >= 0.0 && q_hat < 1.0)) throw OptionError("adapt: q_hat must be in [0, 1)");
  if (!(slide_q_hat >= 0.0 && slide_q_hat < 1.0)) throw OptionError("adapt: slide_q_hat must be in [0, 1)");
  if (fit_rounds < 0) throw OptionError("adapt: fit_rounds must be ≥ 0");
  if (!(fit_reach > 0.0) || !std::isfinite(fit_reach)) throw OptionError("adapt: fit_reach must be > 0");
  if (max_fit_rounds < fit_rounds) throw OptionError("adapt: max_fit_rounds must be ≥ fit_rounds");
  if (!(unmasked_min_quality >= 0.0 && unmasked_min_quality < 1.0))
    throw OptionError("adapt: unmasked_min_quality must be in [0, 1)");
  if (relax_iterations < 0) throw OptionError("adapt: relax_iterations must be ≥ 0");
  if (pull_relax_rings < -1) throw OptionError("adapt: pull_relax_rings must be ≥ −1");
  if (fit_relax_rings < -1) throw OptionError("adapt: fit_relax_rings must be ≥ −1");
  if (pull_rounds < 0) throw OptionError("adapt: pull_rounds must be ≥ 0");
  if (!(pull.min_quality >= 0.0 && pull.min_quality < 1.0))
    throw OptionError("adapt: pull.min_quality must be in [0, 1)");
  if (!(fit.min_quality >= 0.0 && fit.min_quality < 1.0)) throw OptionError("adapt: fit.min_quality must be in [0, 1)");
  if (!(fit.max_path_ratio >= 1.0)) throw OptionError("adapt: fit.max_path_ratio must be ≥ 1");
  if (!(fit.on_contour_tolerance >= 0.0)) throw OptionError("adapt: fit.on_contour_tolerance must be ≥ 0");
  if (!(polish_quality >= 0.0 && polish_quality < 1.0)) throw OptionError("adapt: polish_quality must be in [0, 1)");
  if (polish_rounds < 0) throw OptionError("adapt: polish_rounds must be ≥ 0");
  if (closure_rounds < 0) throw OptionError("adapt: closure_rounds must be ≥ 0");
  if (!(closure_land_fraction >= 0.0 && closure_land_fraction < 1.0))
    throw OptionError("adapt: closure_land_fraction must be in [0, 1)");
  if (!(clip_quality >= 0.0 && clip_quality < 1.0)) throw OptionError("adapt: clip_quality must be in [0, 1)");
  if (!(release_quality >= 0.0 && release_quality < 1.0)) throw OptionError("adapt: release_quality must be in [0, 1)");
  if (!(release_reach >= 0.0) || !std::isfinite(release_reach)) throw OptionError("adapt: release_reach must be >= 0");
  if (density_coarse_levels < 0) throw OptionError("adapt: density_coarse_levels must be ≥ 0");
  for (const DmoParams* p : {&density_dmo, &density_coarse_dmo, &density_final_dmo, &pull_relax_dmo, &wiggle_dmo,
                             &boundary_dmo, &slide_dmo, &masked_dmo, &polish_dmo, &release_dmo})
    dmo::detail::check_params(*p);
}

namespace {

void accumulate(BoundaryFitStats& total, const BoundaryFitStats& s) {
  total.mapped += s.mapped;
  total.partial += s.partial;
  total.rejected += s.rejected;
  total.smoothed += s.smoothed;
  total.boundary_vertices = s.boundary_vertices;
  total.on_contour = s.on_contour;
  total.max_distance = s.max_distance;
  total.max_relative = s.max_relative;
}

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

/// The steps of adapt_grid (grid_adaptation.hpp) on one grid, in the order adapt_grid calls them, sharing the fans,
/// the active flags, the boundary chains and the solvers. Each step times itself under its name in the report.
class Adaptation {
public:
  Adaptation(BlockGrid& grid, const Coastline& coast, const ScalarGrid& size, const AdaptOptions& options,
             Progress* progress, const InputWater* water)
      : grid(grid), coast(coast), size(size), options(options), progress(progress), water(water),
        tris(grid.triangles()), nv(grid.num_nodes()), rings(build_one_rings(nv, tris)),
        slots(build_fan_triangles(rings, tris)), fold_guard(rings),
        xy(grid.xy), h{&size}, density{h, options.q_hat}, h_in{&size, &multiplier}, density_in{h_in, options.q_hat} {
    // The land multiplier lives on its own grid of about 4 nodes per grid vertex (adapt/land_multiplier.hpp).
    if (options.outside_size_factor > 1.0 && !coast.empty())
      multiplier = land_multiplier(size, coast, options.outside_size_factor, options.spared_island_area, 4.0 * nv);
  }

  /// 1. The interior by density; then the grid boundary towards the coast from outside.
  void density_pass() {
    for (int v = 0; v < nv; ++v)
      (rings.kind[v] == OneRings::Closed ? interior : outer).push_back(v);
    interior_solver.emplace(rings, interior);
    step("density", [&] {
      rep.density_coarse =
          start_from_coarse_levels(grid, rings, options.density_coarse_levels, options.density_coarse_dmo, density_in);
      if (progress) progress->update(0.3);
      ProgressRange part(progress, 0.3, 1.0);
      DmoParams params = options.density_dmo;
      params.progress = part.get();
      rep.density_before_mask = interior_solver->optimize(std::span<Vec2>(xy), density_in, params);
    });
  }
  void pull_to_coast() {
    step("boundary", [&] {
      if (outer.empty() || coast.empty()) return;
      if (options.masks && options.pull_rounds > 0) {
        std::optional<DmoSolver> band; // with rings = −1 the band is the whole interior: its solver as it is
        const DmoSolver& pull_relax_solver =
            options.pull_relax_rings < 0
                ? *interior_solver
                : band.emplace(rings, ring_band(rings, outer, interior, options.pull_relax_rings));
        for (int r = 0; r < options.pull_rounds; ++r) {
          const std::vector<Vec2> before = xy;
          const BoundaryPullStats ps = pull_boundary_to_coast(xy, rings, outer, coast, options.pull);
          rep.fold_returned += fold_guard.revert(xy, before);
          if (r == 0) {
            rep.pull.candidates = ps.candidates;
            rep.pull.before_m = ps.before_m;
          }
          rep.pull.pulled += ps.pulled;
          rep.pull.reached += ps.reached;
          rep.pull.after_m = ps.after_m; // vertices that reached the coast earlier are no longer candidates
          if (progress) progress->update(0.5 * (r + 1) / options.pull_rounds);
          if (ps.pulled == 0) break;
          pull_relax_solver.optimize(std::span<Vec2>(xy), density_in, options.pull_relax_dmo);
        }
      }
      const DmoSolver outer_solver(rings, outer);
      std::vector<double> d0(nv, 0.0), allowance(nv, 0.0);
      std::vector<int> seg0(nv, -1);
      DmoParams one = options.boundary_dmo;
      one.max_iterations = 1;
      const TowardsCoast metric{&coast, d0.data(), seg0.data(), options.masks ? allowance.data() : nullptr,
                                options.q_hat};
      for (int it = 0; it < options.boundary_dmo.max_iterations; ++it) {
#pragma omp parallel for schedule(static)
        for (std::size_t i = 0; i < outer.size(); ++i) {
          const int v = outer[i];
          const NearestHit hit = coast.nearest(xy[v], seg0[v]);
          d0[v] = hit.distance;
          seg0[v] = hit.segment;
          double sum = 0.0;
          const auto fan = rings.fan(v);
          for (const int w : fan)
            sum += distance(xy[v], xy[w]);
          allowance[v] = fan.empty() ? 0.0 : sum / static_cast<double>(fan.size());
        }
        const std::vector<Vec2> before = xy;
        const DmoStats st = outer_solver.optimize(std::span<Vec2>(xy), metric, one);
        rep.fold_returned += fold_guard.revert(xy, before);
        rep.boundary_before_mask.iterations += 1;
        rep.boundary_before_mask.updates += st.updates;
        rep.boundary_before_mask.moves += st.moves;
        if (progress) progress->update(0.5 + 0.5 * (it + 1) / options.boundary_dmo.max_iterations);
        if (st.moves == 0) break;
      }
      // The mean ratio is improved per vertex; a wiggle sweep of the interior keeps both sides consistent.
      interior_solver->optimize(std::span<Vec2>(xy), dmo::MeanRatio{}, options.wiggle_dmo);
    });
  }

  /// 2. Masking.
  void mask() {
    res.active.assign(tris.size(), 1);
    if (!options.masks || coast.empty()) return;
    step("mask", [&] {
      res.mask = mask_grid(xy, tris, coast, options.mask, water, progress);
      res.active = res.mask.active;
    });
  }

  /// 3. Boundary adaptation: the chains of the active boundary, the vertex sets and the coast each chain vertex may
  /// be fitted to; then fitting and sliding.
  void prepare_fitting() {
    chains = trace_active_boundary(nv, tris, res.active);
    if (water) xy_at_mask = xy;
    slot_active.assign(rings.ring.size(), 0);
    refresh_slot_active();
    on_chain.assign(nv, 0);
    for (const int v : chains.vertices)
      on_chain[v] = 1;
    for (int v = 0; v < nv; ++v) {
      if (rings.kind[v] != OneRings::Closed || on_chain[v]) continue;
      bool any = false, all = true;
      for (int k = rings.offsets[v]; k + 1 < rings.offsets[v + 1]; ++k) {
        any = any || slot_active[k];
        all = all && slot_active[k];
      }
      if (all)
        active_interior.push_back(v);
      else if (!any)
        masked_only.push_back(v);
    }
    contour_seed.assign(nv, -1);
    // The coast each active-boundary vertex may be fitted to: that of the water its active triangles hold.
    if (water && !res.mask.pieces.piece_start.empty()) edge_segment = coast_segments_of_edges(*water, coast);
    if (water && !res.mask.pieces.piece_start.empty() && !chains.vertices.empty()) {
      const std::vector<double> reach = fit_reach(chains.vertices);
      allowance = coast_allowance(xy, tris, res.active, chains.vertices, reach, res.mask.pieces, *water, edge_segment);
      allowed = &allowance;
    }
    active_solver.emplace(rings, active_interior);
    relax = options.wiggle_dmo;
    relax.max_iterations = options.relax_iterations;
  }
  void fit() {
    if (coast.empty() || chains.vertices.empty()) return;
    step("fit", [&] {
      BoundaryFitOptions fit = options.fit;
      if (!options.masks) fit.min_quality = std::min(fit.min_quality, options.unmasked_min_quality);
      const int rounds = options.masks ? options.fit_rounds : options.max_fit_rounds;
      std::optional<DmoSolver> band; // with rings = −1 the band is the whole active interior: its solver as it is
      const DmoSolver& fit_relax_solver =
          options.fit_relax_rings < 0
              ? *active_solver
              : band.emplace(rings, ring_band(rings, chains.vertices, active_interior, options.fit_relax_rings));
      for (int r = 0; r < rounds; ++r) {
        std::vector<Vec2> before = xy;
        const BoundaryFitStats m = map_boundary_to_contour(xy, rings, slots, res.active, chains, coast, fit, allowed);
        rep.fold_returned += fold_guard.revert(xy, before);
        accumulate(rep.fit, m);
        before = xy;
        accumulate(rep.fit, smooth_boundary_on_contour(xy, rings, slots, res.active, chains, coast, fit, allowed));
        rep.fold_returned += fold_guard.revert(xy, before);
        if (relax.max_iterations > 0) fit_relax_solver.optimize(std::span<Vec2>(xy), dmo::MeanRatio{}, relax);
        if (progress) progress->update(double(r + 1) / rounds);
        if (r + 1 >= options.fit_rounds && (m.on_contour == m.boundary_vertices || m.mapped + m.partial == 0)) break;
      }
    });
  }
  void slide() {
    if (coast.empty() || chains.vertices.empty()) return;
    step("slide", [&] {
      const DmoSolver slide_solver(rings, chains.vertices);
      const ActiveFanDensity<SizeAt> metric{{rings.ring.data(), slot_active.data()}, h, options.slide_q_hat};
      const std::vector<Vec2> before = xy;
      refresh_contour_seeds(chains.vertices);
      DmoParams params = options.slide_dmo;
      params.progress = progress;
      rep.slide = slide_solver.optimize(std::span<Vec2>(xy), metric, params,
                                        ContourProjection{&coast, contour_seed.data(), allowed});
      rep.slide_returned = separate_coincident_vertices(xy, before, rings, chains);
      rep.fold_returned += fold_guard.revert(xy, before);
    });
  }

  /// 4. The interior again, then the masked part.
  void density_final() {
    step("density_final", [&] {
      ProgressRange part(progress, 0.0, 0.8);
      DmoParams params = options.density_final_dmo;
      params.progress = part.get();
      rep.density_final = active_solver->optimize(std::span<Vec2>(xy), density, params);
      active_solver->optimize(std::span<Vec2>(xy), dmo::MeanRatio{}, options.wiggle_dmo);
    });
  }
  void masked_part() {
    if (masked_only.empty()) return;
    step("masked", [&] {
      const DmoSolver masked_solver(rings, masked_only);
      rep.masked = masked_solver.optimize(std::span<Vec2>(xy), dmo::MeanRatio{}, options.masked_dmo);
    });
  }

  /// 5. Polish: the mean ratio alone around the worst active triangles. The density metric stops caring at q̂, and
  /// the slide ran before the final density pass moved the interior next to the coast, so the worst triangles of the
  /// grid sit at q̂ or on the coast; a few local mean-ratio sweeps lift them without touching the rest.
  void polish() {
    if (options.polish_quality > 0.0 && options.polish_rounds > 0) step("polish", [&] { run_polish(nullptr); });
  }

  /// 6. Ears below the floor: water tips the grid cannot resolve, their three vertices pinned on the coast.
  void clip() {
    if (!options.masks || coast.empty() || !(options.clip_quality > 0.0) || res.mask.active.empty()) return;
    step("clip", [&] {
      const int clipped = clip_sliver_ears(xy, tris, rings, slots, res.active, options.clip_quality);
      if (clipped > 0) {
        res.mask.counts.slivers_clipped = clipped;
        record_masked(clipped);
      }
    });
  }

  /// Boundary vertices of active triangles still below the release floor may leave the coast a little.
  void release() {
    if (release_below() > 0.0 && !coast.empty() && !chains.vertices.empty()) step("release", [&] { run_release(); });
  }

  /// 7. The closure at the fitted positions: what fitting moved onto land or across a jetty is masked, and the new
  /// boundary fitted (adapt/closure_repair.hpp).
  void closure() {
    if (!options.masks || !water || res.mask.pieces.piece_start.empty() || options.closure_rounds <= 0) return;
    step("closure", [&] {
      const auto nbrs = triangle_neighbours(nv, tris);
      // Round 1 looks at the active triangles that moved since masking, later rounds at those the last round's
      // fitting moved and the neighbours of what it masked. A triangle that was all water at masking with a margin
      // larger than its vertices' moves still is; the others get the exact hint (water_hints).
      std::vector<std::uint8_t> check(tris.size(), 0), need_hint(tris.size(), 0);
      std::vector<WaterHint> hint(tris.size(), WaterHint::AllLand);
      std::vector<Vec2> last = xy_at_mask;
      ClosureRepairOptions copt;
      copt.closure_distance = options.mask.closure_distance;
      copt.land_fraction = options.closure_land_fraction;
      std::vector<int> masked_last;
      // One check: the active triangles moved since `last` and the neighbours of what the last check masked.
      const auto check_round = [&](WaterPieces& now) {
        const int nt = static_cast<int>(tris.size());
        std::vector<double> moved(nv), since_mask(nv);
#pragma omp parallel for schedule(static)
        for (int v = 0; v < nv; ++v) {
          moved[v] = distance(xy[v], last[v]);
          since_mask[v] = distance(xy[v], xy_at_mask[v]);
        }
#pragma omp parallel for schedule(static)
        for (int t = 0; t < nt; ++t) {
          need_hint[t] = 0;
          check[t] = res.active[t] && std::max({moved[tris[t][0]], moved[tris[t][1]], moved[tris[t][2]]}) > 0.0;
        }
        for (const int t : masked_last)
          for (const int n : nbrs[t])
            if (n >= 0 && res.active[n]) check[n] = 1;
#pragma omp parallel for schedule(static)
        for (int t = 0; t < nt; ++t) {
          bool look = res.active[t] && check[t];
          for (const int n : nbrs[t])
            look = look || (n >= 0 && check[n] && res.active[t]);
          if (!look) continue;
          const double m = std::max({since_mask[tris[t][0]], since_mask[tris[t][1]], since_mask[tris[t][2]]});
          if (res.mask.water_margin[t] >= 0.0 && m < res.mask.water_margin[t])
            hint[t] = WaterHint::AllWater;
          else
            need_hint[t] = 1;
        }
        {
          const std::vector<WaterHint> exact = water_hints(xy, tris, coast, need_hint, nbrs);
#pragma omp parallel for schedule(static)
          for (int t = 0; t < nt; ++t)
            if (need_hint[t]) hint[t] = exact[t];
        }
        const ClosureRepairStats cs =
            repair_closure(xy, tris, nbrs, res.active, *water, hint, check, copt, &now, &masked_last);
        rep.closure.bridges += cs.bridges;
        rep.closure.conflicts += cs.conflicts;
        rep.closure.land += cs.land;
        rep.closure.kept_land = cs.kept_land;
        rep.closure.manifold += cs.manifold;
        last = xy;
        return cs;
      };
      for (int r = 0; r < options.closure_rounds; ++r) {
        WaterPieces now;
        const ClosureRepairStats cs = check_round(now);
        if (cs.masked() == 0) break;
        ++rep.closure_rounds;
        // The new active boundary onto the coast of its own water: the vertices that joined it are fitted.
        refresh_slot_active();
        chains = trace_active_boundary(nv, tris, res.active, nbrs);
        BoundaryChains joined;
        for (const int v : chains.vertices)
          if (!on_chain[v]) joined.vertices.push_back(v);
        std::fill(on_chain.begin(), on_chain.end(), 0);
        for (const int v : chains.vertices)
          on_chain[v] = 1;
        if (joined.vertices.empty()) continue;
        const std::vector<double> reach = fit_reach(joined.vertices);
        allowance = coast_allowance(xy, tris, res.active, joined.vertices, reach, now, *water, edge_segment,
                                    allowed ? &allowance : nullptr);
        allowed = &allowance;
        const std::vector<Vec2> before = xy;
        map_boundary_to_contour(xy, rings, slots, res.active, chains, coast, options.fit, allowed, joined.vertices);
        rep.fold_returned += fold_guard.revert(xy, before);
        if (options.polish_quality > 0.0 && options.polish_rounds > 0) {
          // Around the vertices just fitted: the triangles of their 2-rings.
          std::vector<std::uint8_t> near(nv, 0), region(tris.size(), 0);
          for (const int v : joined.vertices) {
            near[v] = 1;
            for (const int w : rings.fan(v))
              near[w] = 1;
          }
          for (std::size_t t = 0; t < tris.size(); ++t)
            region[t] = near[tris[t][0]] || near[tris[t][1]] || near[tris[t][2]];
          run_polish(&region);
        }
      }
      if (rep.closure_rounds > 0) {
        if (release_below() > 0.0 && !chains.vertices.empty()) run_release();
        // The release and the last round's fitting and polish are checked once more; what they moved onto land or
        // across a barrier is masked, its new boundary left where it is (no fitting follows).
        WaterPieces now;
        if (check_round(now).masked() > 0) ++rep.closure_rounds;
        refresh_slot_active();
      }
      int masked_now = 0;
      for (std::size_t t = 0; t < tris.size(); ++t)
        masked_now += res.mask.active[t] && !res.active[t];
      if (masked_now > 0) {
        res.mask.counts.closure_repaired += masked_now;
        record_masked(masked_now);
      }
    });
  }

  /// The distances of the final active boundary to the coast, and the result.
  AdaptResult finish() {
    const BoundaryFitStats fin =
        res.mask.counts.slivers_clipped > 0 || res.mask.counts.closure_repaired > 0
            ? boundary_distance_stats(xy, rings, trace_active_boundary(nv, tris, res.active), coast, options.fit)
            : boundary_distance_stats(xy, rings, chains, coast, options.fit);
    rep.boundary_vertices = fin.boundary_vertices;
    rep.boundary_on_contour = fin.on_contour;
    rep.boundary_max_distance = fin.max_distance;
    rep.boundary_max_relative = fin.max_relative;
    return std::move(res);
  }

private:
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
  void refresh_slot_active() {
    for (std::size_t k = 0; k < slots.slot_triangle.size(); ++k)
      if (slots.slot_triangle[k] >= 0) slot_active[k] = res.active[slots.slot_triangle[k]];
  }
  /// How far each of `verts` may be fitted: fit_reach × its longest spoke.
  std::vector<double> fit_reach(std::span<const int> verts) const {
    std::vector<double> reach(verts.size());
    for (std::size_t i = 0; i < verts.size(); ++i) {
      double longest = 0.0;
      for (const int w : rings.fan(verts[i]))
        longest = std::max(longest, distance(xy[verts[i]], xy[w]));
      reach[i] = options.fit_reach * longest;
    }
    return reach;
  }
  /// An active triangle below mean ratio q (the polish and release steps collect the vertices of these).
  bool active_below(std::size_t t, double q) const {
    const auto& tr = tris[t];
    return res.active[t] && mean_ratio(xy[tr[0]], xy[tr[1]], xy[tr[2]]) < q;
  }
  /// Per chain vertex, its nearest coast segment: seeds the contour projection's queries (speed only).
  void refresh_contour_seeds(std::span<const int> verts) {
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < verts.size(); ++i)
      contour_seed[verts[i]] = coast.nearest(xy[verts[i]], contour_seed[verts[i]]).segment;
  }
  /// The polish, also after the closure repair: interior vertices (all their triangles active, not on the active
  /// boundary) by the mean ratio, active-boundary vertices along their allowed coast; around every active triangle
  /// below the floor, or only those flagged in `region`.
  void run_polish(const std::vector<std::uint8_t>* region) {
    std::vector<std::uint8_t> polished(nv, 0), mark(nv, 0);
    DmoParams slide = options.polish_dmo;
    slide.grid_size = options.slide_dmo.grid_size;
    const ActiveFanMeanRatio active_metric{rings.ring.data(), slot_active.data()};
    std::vector<std::uint8_t> low(tris.size());
    const auto interior_ok = [&](int v) {
      if (rings.kind[v] != OneRings::Closed || on_chain[v]) return false;
      for (int k = rings.offsets[v]; k + 1 < rings.offsets[v + 1]; ++k)
        if (!slot_active[k]) return false;
      return true;
    };
    for (int r = 0; r < options.polish_rounds; ++r) {
      if (progress && !region) progress->update(double(r) / options.polish_rounds);
      std::vector<int> inner, edge;
      std::fill(mark.begin(), mark.end(), 0);
#pragma omp parallel for schedule(static)
      for (std::size_t t = 0; t < tris.size(); ++t)
        low[t] = (!region || (*region)[t]) && active_below(t, options.polish_quality);
      for (std::size_t t = 0; t < tris.size(); ++t) {
        if (!low[t]) continue;
        for (const int v : tris[t]) {
          mark[v] = 1;
          for (const int w : rings.fan(v))
            mark[w] = 1;
        }
      }
      for (int v = 0; v < nv; ++v) {
        if (!mark[v]) continue;
        if (interior_ok(v))
          inner.push_back(v);
        else if (on_chain[v] && !coast.empty())
          edge.push_back(v);
        else
          continue;
        polished[v] = 1;
      }
      if (inner.empty() && edge.empty()) break;
      ++rep.polish_rounds;
      std::int64_t moves = 0;
      if (!inner.empty())
        moves += DmoSolver(rings, inner).optimize(std::span<Vec2>(xy), dmo::MeanRatio{}, options.polish_dmo).moves;
      if (!edge.empty()) {
        const std::vector<Vec2> before = xy;
        refresh_contour_seeds(edge);
        moves += DmoSolver(rings, edge)
                     .optimize(std::span<Vec2>(xy), active_metric, slide,
                               ContourProjection{&coast, contour_seed.data(), allowed})
                     .moves;
        rep.slide_returned += separate_coincident_vertices(xy, before, rings, chains);
        rep.fold_returned += fold_guard.revert(xy, before);
      }
      if (moves == 0) break;
    }
    rep.polish_vertices += static_cast<int>(std::count(polished.begin(), polished.end(), 1));
  }
  /// Without masks the grid boundary is the domain boundary: only near-degenerate triangles (below the mapping floor
  /// of that mode) free it.
  double release_below() const {
    return options.masks ? options.release_quality : std::min(options.release_quality, options.unmasked_min_quality);
  }
  /// The release, also after the closure repair when that fitted new boundary vertices.
  void run_release() {
    std::vector<std::uint8_t> mark(nv, 0);
    refresh_slot_active(); // clipping may have masked ears
    // A poor triangle's coast vertices; for one without any (its vertices are inside, hemmed in by fans that
    // reach the coast: the Danube delta at 8000 × 32, q 0.349), also its own vertices and the coast vertices of
    // their rings, since the polish could not lift it with the coast held.
    for (std::size_t t = 0; t < tris.size(); ++t) {
      if (!active_below(t, release_below())) continue;
      const auto& tr = tris[t];
      if (on_chain[tr[0]] || on_chain[tr[1]] || on_chain[tr[2]]) {
        for (const int v : tr)
          mark[v] = mark[v] || on_chain[v];
        continue;
      }
      for (const int v : tr) {
        mark[v] = mark[v] || rings.kind[v] == OneRings::Closed;
        for (const int w : rings.fan(v))
          mark[w] = mark[w] || on_chain[w];
      }
    }
    std::vector<int> free;
    for (int v = 0; v < nv; ++v)
      if (mark[v]) free.push_back(v);
    rep.released_vertices += static_cast<int>(free.size());
    if (free.empty()) return;
    const ActiveFanMeanRatio fan_metric{rings.ring.data(), slot_active.data()};
    const std::vector<Vec2> before = xy;
    // At most release_reach local element sizes from the coast, or as far as the vertex is now.
    std::vector<double> reach(nv, 0.0);
    for (const int v : free)
      reach[v] = std::max(coast.nearest(xy[v]).distance, options.release_reach * size.value(xy[v]));
    std::vector<std::uint8_t> stay;
    if (water && options.masks) {
      // Only vertices in the water or on the coast now: a vertex still on land keeps its position admissible.
      stay.assign(nv, 0);
      for (const int v : free)
        stay[v] = on_chain[v] && domain_side(coast, xy[v]) != DomainSide::Outside;
    }
    const OffLand<ActiveFanMeanRatio> metric{fan_metric, &coast, stay.empty() ? nullptr : stay.data(), reach.data()};
    DmoSolver(rings, free).optimize(std::span<Vec2>(xy), metric, options.release_dmo);
    rep.fold_returned += fold_guard.revert(xy, before);
  }

  BlockGrid& grid;
  const Coastline& coast;
  const ScalarGrid& size;
  const AdaptOptions& options;
  Progress* progress;
  const InputWater* water;
  AdaptResult res;
  AdaptReport& rep = res.report;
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

} // namespace

AdaptResult adapt_grid(BlockGrid& grid, const Coastline& coast, const ScalarGrid& size, const AdaptOptions& options,
                       Progress* progress, const InputWater* water) {
  options.validate();
  if (size.empty()) throw std::invalid_argument("adapt_grid: empty size field");
  Adaptation a(grid, coast, size, options, progress, water);
  a.density_pass();
  a.pull_to_coast();
  a.mask();
  a.prepare_fitting();
  a.fit();
  a.slide();
  a.density_final();
  a.masked_part();
  a.polish();
  a.clip();
  a.release();
  a.closure();
  return a.finish();
}

} // namespace bsgen
