#include "bsgen/adapt/masking.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <span>
#include <utility>

#include "bsgen/adapt/masking_detail.hpp"
#include "bsgen/core/error.hpp"

namespace bsgen {
namespace {

/// Throws OptionError for the first option out of range (masking.hpp).
void check_mask_options(const MaskOptions& opt) {
  if (!(opt.major_outside > 0.0 && opt.major_outside <= 1.0))
    throw OptionError("masking: major_outside must be in (0, 1]");
  if (opt.area_sample_level < 0 || opt.area_sample_level > 8)
    throw OptionError("masking: area_sample_level must be in 0..8");
  if (!(opt.coast_tolerance >= 0.0) || !std::isfinite(opt.zigzag_quality) || opt.manifold_passes < 0)
    throw OptionError("masking: coast_tolerance must be >= 0, zigzag_quality finite, manifold_passes >= 0");
  if (!(opt.closure_distance > 0.0) || !std::isfinite(opt.closure_distance))
    throw OptionError("masking: closure_distance must be > 0");
}

/// After the rules: the masker's flags, fractions, bodies and totals into `res` (mk's vectors moved out), the
/// active count, μ and the non-manifold vertices of the result.
void collect_mask_result(masking_detail::Masker& mk, MaskResult& res) {
  const masking_detail::Topo& tp = mk.tp;
  const int nt = tp.nt, nv = tp.nv;
  res.counts.strait_restored = mk.restored_total;
  res.counts.manifold_forced = mk.forced_total;
  if (mk.closure()) {
    res.bridge.assign(nt, 0);
    for (int t = 0; t < nt; ++t)
      res.bridge[t] = mk.forbidden[t] && res.pieces.num_pieces(t) > 1; // the bridges, not rule 4's forced ones
    res.conflict = mk.conflict;
  }
  res.active = std::move(mk.active);
  res.outside_fraction = std::move(mk.frac);
  res.body = std::move(mk.body);
  res.active_triangles = static_cast<int>(std::count(res.active.begin(), res.active.end(), 1));
  res.masked_fraction = nt > 0 ? static_cast<double>(nt - res.active_triangles) / nt : 0.0;
  int non_manifold = 0;
#pragma omp parallel for schedule(dynamic, 4096) reduction(+ : non_manifold)
  for (int v = 0; v < nv; ++v) {
    const auto inc = tp.tris_of(v);
    if (std::any_of(inc.begin(), inc.end(), [&](int t) { return res.active[t] != 0; }))
      non_manifold += masking_detail::fans_at(tp, v, res.active, true).size() > 1;
  }
  res.non_manifold_vertices = non_manifold;
}

} // namespace

void MaskOptions::validate() const { check_mask_options(*this); }

MaskResult mask_grid(const std::vector<Vec2>& nodes, const std::vector<std::array<int, 3>>& triangles,
                     const Coastline& coast, const MaskOptions& opt, const InputWater* water, Progress* progress) {
  using namespace masking_detail;
  const auto t0 = std::chrono::steady_clock::now();
  const auto report = [progress](double fraction) {
    if (progress) progress->update(fraction);
  };
  check_mask_options(opt);
  if (water && water->empty()) water = nullptr;
  const Topo tp = build_topo(nodes.size(), triangles);
  const int nt = tp.nt;

  MaskResult res;
  res.sdf = signed_distance(coast, std::span<const Vec2>(nodes));
  report(0.2);
  const std::vector<std::uint8_t> outside = outside_vertices(nodes, triangles, res.sdf, opt.coast_tolerance);

  const std::vector<int> loop_body = water_body_of_loops(coast);
  Masker mk{.tp = tp,
            .xy = nodes,
            .coast = coast,
            .opt = opt,
            .num_bodies = std::max<int>(1, static_cast<int>(loop_body.size()))};
  mk.active.assign(nt, 1);
  mk.locked.assign(nt, 0);
  mk.just.assign(nt, 0);
  mk.frac.assign(nt, 0.0);
  mk.body.assign(nt, -1);
  const TriangleSides sides = classify_triangles(mk, nodes, triangles, res.sdf, loop_body, water != nullptr);
  res.counts = {};
  report(0.6); // the signed distances and the area fractions: most of the work
  mk.forbidden.assign(nt, 0);
  mk.conflict.assign(nt, 0);
  if (water) classify_by_water(mk, res, nodes, triangles, *water, sides);
  // The rules in their order (masking.hpp), each seeing the result of the ones before.
  if (mk.closure()) res.counts.closure = mask_closure(mk, res.pieces);
  res.counts.outside = mask_outside(mk, triangles, outside, sides.centroid_sdf);
  res.counts.major_outside = mask_major_outside(mk, opt.major_outside);
  if (opt.vertex_rule) mask_by_vertex_rule(mk, nodes, triangles, outside, res.sdf, res.counts);
  report(0.8);
  mk.manifold(res.counts); // rule 4
  report(0.85);
  if (opt.zigzag_rule) {
    res.counts.zigzag = mask_zigzags(mk, nodes, triangles);
    mk.manifold(res.counts);
  }
  collect_mask_result(mk, res);
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

} // namespace bsgen
