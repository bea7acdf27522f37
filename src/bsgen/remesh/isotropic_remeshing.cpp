#include "bsgen/remesh/isotropic_remeshing.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>

#include "bsgen/core/error.hpp"
#include "bsgen/metrics/quality.hpp"
#include "bsgen/remesh/edge_split.hpp"
#include "bsgen/remesh/exact_count.hpp"
#include "bsgen/simplify/collapse_rules.hpp"

namespace bsgen {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

void check_options(const ScalarGrid& size, int target_faces, const RemeshOptions& o) {
  if (target_faces < 1) throw OptionError("remeshing: the target face count must be >= 1");
  if (size.empty()) throw OptionError("remeshing: the size field is empty");
  if (!(o.collapse_factor > 0.0 && o.collapse_factor < 1.0 && o.split_factor > 1.0 && std::isfinite(o.split_factor)))
    throw OptionError("remeshing: need 0 < collapse_factor < 1 < split_factor");
  if (o.max_iterations < 1 || o.stable_iterations < 1)
    throw OptionError("remeshing: max_iterations and stable_iterations must be >= 1");
  if (o.smoothing_iterations < 0 || o.final_smoothing_iterations < 0)
    throw OptionError("remeshing: smoothing iterations must be >= 0");
  if (!(o.min_mean_ratio >= 0.0 && o.min_mean_ratio < 1.0))
    throw OptionError("remeshing: min_mean_ratio must lie in [0, 1)");
  if (o.size_samples < 1) throw OptionError("remeshing: size_samples must be >= 1");
  if (!(o.steer_tolerance >= 0.0)) throw OptionError("remeshing: steer_tolerance must be >= 0");
  if (o.flips.max_sweeps < 0) throw OptionError("remeshing: flip sweeps must be >= 0");
}

} // namespace

void triangle_quality_summary(const HalfedgeMesh& hm, double& min_q, double& mean_q) {
  const auto& m = hm.mesh;
  double lo = std::numeric_limits<double>::infinity(), sum = 0.0;
  std::size_t n = 0;
  for (auto f : m.faces()) {
    if (m.status(f).deleted()) continue;
    const auto p = face_points(hm, f);
    const double q = mean_ratio(p[0], p[1], p[2]);
    lo = std::min(lo, q);
    sum += q;
    ++n;
  }
  min_q = n ? lo : 0.0;
  mean_q = n ? sum / double(n) : 0.0;
}

LengthBands length_bands(const HalfedgeMesh& hm, const ScalarGrid& size, double collapse_factor, double split_factor,
                         int samples) {
  std::vector<double> r;
  for (auto e : hm.mesh.edges())
    if (!hm.mesh.status(e).deleted()) r.push_back(relative_edge_length(hm, size, e, samples));
  LengthBands b;
  if (r.empty()) return b;
  for (double x : r)
    b.mean += x;
  b.mean /= double(r.size());
  for (double x : r) {
    if (x < collapse_factor * b.mean)
      b.below += 1;
    else if (x > split_factor * b.mean)
      b.above += 1;
    else
      b.inside += 1;
  }
  b.below /= double(r.size());
  b.inside /= double(r.size());
  b.above /= double(r.size());
  return b;
}

DmoResult smooth_interior(HalfedgeMesh& hm, int iterations, double iso_threshold) {
  auto& m = hm.mesh;
  m.garbage_collection();
  DmoResult st;
  if (iterations <= 0) return st;
  const int n = static_cast<int>(m.n_vertices());
  std::vector<Vec2> pos(n);
  std::vector<std::array<int, 3>> tris;
  tris.reserve(m.n_faces());
  std::vector<int> free;
  for (auto v : m.vertices()) {
    pos[v.idx()] = hm.point(v);
    if (!m.is_boundary(v) && !m.is_isolated(v)) free.push_back(v.idx());
  }
  for (auto f : m.faces()) {
    std::array<int, 3> t{};
    int k = 0;
    for (auto v : m.fv_range(f))
      t[k++] = v.idx();
    tris.push_back(t);
  }
  if (free.empty()) return st;
  const OneRings rings = build_one_rings(n, tris);
  const DmoSolver solver(rings, free);
  DmoParams params;
  params.max_iterations = iterations;
  params.compute_stats = false;
  dmo::Iso metric;
  metric.threshold = iso_threshold;
  st = solver.optimize(std::span<Vec2>(pos), metric, params);
  for (int v : free)
    hm.set_point(OpenMesh::VertexHandle(v), pos[v]);
  return st;
}

RemeshResult remesh_to_faces(HalfedgeMesh& hm, const ScalarGrid& size, int target_faces, const RemeshOptions& options) {
  check_options(size, target_faces, options);
  const auto t_start = Clock::now();
  auto& m = hm.mesh;
  m.garbage_collection();
  RemeshResult res;
  res.input_faces = m.n_faces();
  if (res.input_faces == 0) throw OptionError("remeshing: the mesh has no triangles");
  const int samples = options.size_samples;
  triangle_quality_summary(hm, res.min_quality_before, res.mean_quality_before);
  res.bands_before = length_bands(hm, size, options.collapse_factor, options.split_factor, samples);

  CollapseRules rules;
  rules.min_mean_ratio = options.min_mean_ratio;
  rules.convex_angle_deg = options.convex_angle_deg;
  rules.max_turn_sum_deg = options.max_turn_sum_deg;

  double rbar = res.bands_before.mean;
  if (options.scale_mean_to_target) rbar *= std::sqrt(double(res.input_faces) / double(target_faces));
  res.target_mean = rbar;
  std::size_t previous = m.n_faces();
  int stable = 0, stagnant = 0;
  double least_churn = std::numeric_limits<double>::infinity();
  for (int it = 0; it < options.max_iterations; ++it) {
    RemeshIteration rec;
    const double off = std::fabs(double(m.n_faces()) - double(target_faces));
    if (options.steer_to_target && it > 0 && off > options.steer_tolerance * double(target_faces))
      rbar *= std::sqrt(double(m.n_faces()) / double(target_faces));
    const double hi = options.split_factor * rbar, lo = options.collapse_factor * rbar;
    auto t0 = Clock::now();
    rec.splits = split_long_edges(hm, size, hi, samples);
    res.split_s += seconds_since(t0);
    t0 = Clock::now();
    rec.collapses = collapse_short_edges(hm, size, lo, rules, std::numeric_limits<std::size_t>::max(), samples,
                                         options.guard_collapse_length ? hi : std::numeric_limits<double>::infinity());
    res.collapse_s += seconds_since(t0);
    t0 = Clock::now();
    rec.flips = valence_flip_pass(hm, options.flips);
    res.flip_s += seconds_since(t0);
    t0 = Clock::now();
    smooth_interior(hm, options.smoothing_iterations, options.iso_threshold);
    res.smooth_s += seconds_since(t0);
    rec.faces = m.n_faces();
    res.per_iteration.push_back(rec);
    ++res.iterations;
    stable = rec.faces == previous ? stable + 1 : 0;
    previous = rec.faces;
    res.target_mean = rbar;
    if (stable >= options.stable_iterations) {
      res.converged = true;
      break;
    }
    const double churn = double(rec.splits + rec.collapses);
    const bool in_band =
        std::fabs(double(rec.faces) - double(target_faces)) <= options.steer_tolerance * double(target_faces);
    // Only heavy churn (over 5 % of the faces changed per iteration) counts: a few operations per iteration on a
    // small mesh are left to the stable-count rule.
    if (!in_band || churn <= 0.05 * double(rec.faces)) {
      stagnant = 0;
    } else if (churn < 0.9 * least_churn) {
      least_churn = churn;
      stagnant = 0;
    } else if (options.stagnation_iterations > 0 && ++stagnant >= options.stagnation_iterations) {
      res.stagnated = true;
      break;
    }
  }

  if (options.exact_count) {
    const auto t0 = Clock::now();
    const ExactCountResult ex = force_face_count(hm, size, static_cast<std::size_t>(target_faces), rules, samples);
    res.exact_splits = ex.splits;
    res.exact_collapses = ex.collapses;
    res.parity_fallbacks = ex.parity_fallbacks;
    res.exact_s += seconds_since(t0);
  }
  // Final pass without count changes: flips (the same quality guard) and a longer smoothing.
  auto t0 = Clock::now();
  res.final_flips = valence_flip_pass(hm, options.flips);
  if (options.repair_quality_below > 0.0) res.final_flips += quality_flip_pass(hm, options.repair_quality_below);
  res.flip_s += seconds_since(t0);
  t0 = Clock::now();
  smooth_interior(hm, options.final_smoothing_iterations, options.iso_threshold);
  res.smooth_s += seconds_since(t0);

  m.garbage_collection();
  res.faces = m.n_faces();
  triangle_quality_summary(hm, res.min_quality_after, res.mean_quality_after);
  res.bands_after = length_bands(hm, size, options.collapse_factor, options.split_factor, samples);
  res.total_s = seconds_since(t_start);
  return res;
}

} // namespace bsgen
