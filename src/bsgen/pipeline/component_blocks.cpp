#include "bsgen/pipeline/component_blocks.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include <fmt/format.h>

#include "bsgen/core/error.hpp"
#include "bsgen/core/side_by_side.hpp"
#include "bsgen/core/stage_clock.hpp"

namespace bsgen {

std::vector<int> share_blocks_by_area(const std::vector<double>& areas, int blocks, const std::vector<int>& minimum) {
  const std::size_t k = areas.size();
  if (k == 0) throw std::invalid_argument("share_blocks_by_area: no bodies");
  if (!minimum.empty() && minimum.size() != k)
    throw std::invalid_argument("share_blocks_by_area: one minimum per body expected");
  double total = 0.0;
  for (double a : areas) {
    if (!(a > 0.0) || !std::isfinite(a)) throw std::invalid_argument("share_blocks_by_area: areas must be positive");
    total += a;
  }
  std::vector<int> low(k, 1);
  long long need = 0;
  for (std::size_t i = 0; i < k; ++i) {
    if (!minimum.empty()) low[i] = std::max(1, minimum[i]);
    need += low[i];
  }
  if (blocks < need)
    throw FeasibilityError(
        fmt::format("--blocks {}: the mesh has {} separate water bodies that need at least {} blocks "
                    "together (one per body, more where a body's islands or straits ask for it); "
                    "nearest feasible: --blocks {}, or --component largest",
                    blocks, k, need, need),
        need);
  // Proportional quotas, floored but never below the minimum; then the blocks still missing (or in excess) go by the
  // largest remainder (taken from the smallest).
  std::vector<double> quota(k);
  std::vector<int> share(k);
  long long sum = 0;
  for (std::size_t i = 0; i < k; ++i) {
    quota[i] = static_cast<double>(blocks) * areas[i] / total;
    share[i] = std::max(low[i], static_cast<int>(std::floor(quota[i])));
    sum += share[i];
  }
  while (sum < blocks) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < k; ++i)
      if (quota[i] - share[i] > quota[best] - share[best]) best = i;
    ++share[best];
    ++sum;
  }
  while (sum > blocks) {
    std::size_t best = k;
    for (std::size_t i = 0; i < k; ++i)
      if (share[i] > low[i] && (best == k || quota[i] - share[i] < quota[best] - share[best])) best = i;
    --share[best]; // exists: blocks ≥ need
    --sum;
  }
  return share;
}

namespace {

void add_quality(QuadQualityStats& into, const QuadQualityStats& q) {
  if (q.count == 0) return;
  if (into.count == 0) {
    into = q;
    return;
  }
  const double n0 = static_cast<double>(into.count), n1 = static_cast<double>(q.count);
  into.mean_blossom = (into.mean_blossom * n0 + q.mean_blossom * n1) / (n0 + n1);
  into.mean_condition = (into.mean_condition * n0 + q.mean_condition * n1) / (n0 + n1);
  into.min_blossom = std::min(into.min_blossom, q.min_blossom);
  into.min_condition = std::min(into.min_condition, q.min_condition);
  into.count += q.count;
  into.nonconvex += q.nonconvex;
  into.invalid += q.invalid;
}

/// `b`'s nodes and depths appended to `a` (which takes b's title and coordinates when empty); returns a's node count
/// before, the shift of b's node indices.
template <class Mesh> int append_nodes(Mesh& a, const Mesh& b) {
  const int off = static_cast<int>(a.xy.size());
  if (a.xy.empty()) {
    a.title = b.title;
    a.crs = b.crs;
  }
  a.xy.insert(a.xy.end(), b.xy.begin(), b.xy.end());
  a.depth.insert(a.depth.end(), b.depth.begin(), b.depth.end());
  return off;
}

/// `b`'s nodes, triangles and segments appended to `a` (b's node indices shifted by a's node count).
void append_mesh(OceanMesh& a, const OceanMesh& b) {
  const int off = append_nodes(a, b);
  for (auto t : b.triangles)
    a.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
  for (BoundarySegment s : b.segments) {
    for (int& v : s.nodes)
      v += off;
    for (int& v : s.paired)
      v += off;
    a.segments.push_back(std::move(s));
  }
}

void append_quads(QuadMesh& a, const QuadMesh& b) {
  const int qoff = static_cast<int>(a.quads.size());
  const int off = append_nodes(a, b);
  for (auto q : b.quads)
    a.quads.push_back({q[0] + off, q[1] + off, q[2] + off, q[3] + off});
  for (QuadBoundaryEdge e : b.boundary) {
    e.a += off;
    e.b += off;
    e.quad += qoff;
    a.boundary.push_back(e);
  }
}

/// The sum of `b`'s figures into `a` (means weighted by the counts they are over).
void join(BlockStructure& a, const BlockStructure& b, bool first) {
  append_mesh(a.simplified, b.simplified);
  append_mesh(a.remeshed, b.remeshed);
  append_quads(a.quads, b.quads);
  SimplifyStats& s = a.simplify;
  const SimplifyStats& t = b.simplify;
  if (first) {
    s = t;
  } else {
    s.input_faces += t.input_faces;
    s.faces += t.faces;
    s.vertices += t.vertices;
    s.collapses += t.collapses;
    s.boundary_collapses += t.boundary_collapses;
    s.virtual_contractions += t.virtual_contractions;
    s.islands_removed += t.islands_removed;
    s.channel_triangles += t.channel_triangles;
    s.channel_area += t.channel_area;
    s.index_rebuilds += t.index_rebuilds;
    s.cut_vertices += t.cut_vertices;
    s.poor_closures += t.poor_closures;
    s.below_quality += t.below_quality;
    s.reached_target = s.reached_target && t.reached_target;
    s.min_quality = std::min(s.min_quality, t.min_quality);
    s.seconds += t.seconds;
  }
  a.channels_reopened = a.channels_reopened || b.channels_reopened;
  RemeshResult& r = a.remesh;
  const RemeshResult& u = b.remesh;
  if (first) {
    r = u;
  } else {
    const double n0 = static_cast<double>(r.faces), n1 = static_cast<double>(u.faces);
    const double w = n0 + n1 > 0 ? n1 / (n0 + n1) : 0.0;
    r.mean_quality_before += w * (u.mean_quality_before - r.mean_quality_before);
    r.mean_quality_after += w * (u.mean_quality_after - r.mean_quality_after);
    r.bands_before.inside += w * (u.bands_before.inside - r.bands_before.inside);
    r.bands_after.inside += w * (u.bands_after.inside - r.bands_after.inside);
    r.input_faces += u.input_faces;
    r.faces += u.faces;
    r.iterations = std::max(r.iterations, u.iterations);
    r.converged = r.converged && u.converged;
    r.stagnated = r.stagnated || u.stagnated;
    r.exact_splits += u.exact_splits;
    r.exact_collapses += u.exact_collapses;
    r.final_flips += u.final_flips;
    r.parity_fallbacks += u.parity_fallbacks;
    r.min_quality_before = std::min(r.min_quality_before, u.min_quality_before);
    r.min_quality_after = std::min(r.min_quality_after, u.min_quality_after);
    r.split_s += u.split_s;
    r.collapse_s += u.collapse_s;
    r.flip_s += u.flip_s;
    r.smooth_s += u.smooth_s;
    r.exact_s += u.exact_s;
    r.total_s += u.total_s;
  }
  BlossomQuadResult& q = a.blossom;
  const BlossomQuadResult& p = b.blossom;
  if (first) {
    q = p;
  } else {
    q.matching.interior_edges += p.matching.interior_edges;
    q.matching.external_edges += p.matching.external_edges;
    q.matching.external_pairs += p.matching.external_pairs;
    q.matching.used_vertex_fallback = q.matching.used_vertex_fallback || p.matching.used_vertex_fallback;
    q.matching.total_cost += p.matching.total_cost;
    q.matching.pairs.clear(); // triangle indices of different bodies: not kept
    q.matching.shares_edge.clear();
    q.merge.pairs += p.merge.pairs;
    q.merge.steps += p.merge.steps;
    q.merge.retries += p.merge.retries;
    q.merge.reversed += p.merge.reversed;
    q.repairs += p.repairs;
    add_quality(q.quality, p.quality);
    q.matching_s += p.matching_s;
    q.merging_s += p.merging_s;
  }
  QuadSmoothingResult& m = a.quad_smoothing;
  const QuadSmoothingResult& n = b.quad_smoothing;
  if (first) {
    m = n;
  } else {
    add_quality(m.before, n.before);
    add_quality(m.after, n.after);
    m.metric_min_before = std::min(m.metric_min_before, n.metric_min_before);
    m.metric_min_after = std::min(m.metric_min_after, n.metric_min_after);
    m.free_vertices += n.free_vertices;
    m.sweeps = std::max(m.sweeps, n.sweeps);
    m.converged = m.converged && n.converged;
    m.updates += n.updates;
    m.moves += n.moves;
    m.moved_vertices += n.moved_vertices;
    m.resplits += n.resplits;
    m.seconds += n.seconds;
  }
  a.parity_splits += b.parity_splits;
  // Stage times summed by name, in first-seen order.
  for (const StageTiming& st : b.timings) {
    auto it =
        std::find_if(a.timings.begin(), a.timings.end(), [&](const StageTiming& x) { return x.stage == st.stage; });
    if (it == a.timings.end())
      a.timings.push_back(st);
    else
      it->seconds += st.seconds;
  }
}

} // namespace

BlockStructure build_body_blocks(const OceanMesh& whole, const std::vector<MeshPart>& parts, const Options& options,
                                 Progress* progress, const MeshFields* given_fields, const Coastline* coast,
                                 const std::function<void()>& beside_fields) {
  options.validate();
  BlockStructure out;
  // The fields of the whole mesh, shared by every body (one background grid, as for a connected mesh).
  MeshFields fields;
  if (given_fields) {
    fields = *given_fields;
    if (beside_fields) beside_fields();
  } else {
    StageClock clock(progress, out.timings, "fields");
    RasterisedFields raster = rasterise_fields(whole, options.fields);
    fields = std::move(raster.fields);
    run_side_by_side([&] { harmonic_extension(fields.size, raster.fixed, options.fields.harmonic); },
                     [&] {
                       if (beside_fields) beside_fields();
                     });
    clock.done(fmt::format("{} x {} grid nodes", fields.size.nx(), fields.size.ny()));
    const auto t0 = std::chrono::steady_clock::now();
    harmonic_extension(fields.depth, raster.fixed, options.fields.harmonic);
    out.timings.push_back(
        {"fields.depth", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()});
  }

  std::vector<double> areas;
  for (const MeshPart& p : parts)
    areas.push_back(p.area);
  std::vector<int> minimum(parts.size(), 1);
  std::vector<BlockStructure> built(parts.size());
  std::vector<int> built_with(parts.size(), 0);
  for (;;) {
    const std::vector<int> share = share_blocks_by_area(areas, options.blocks, minimum);
    bool again = false;
    for (std::size_t i = 0; i < parts.size() && !again; ++i) {
      if (built_with[i] == share[i]) continue;
      Options o = options;
      o.blocks = share[i];
      o.partition.ranks = 1; // ranks are assigned to the joined blocks
      try {
        built[i] = build_block_structure(parts[i].mesh, o, progress, &fields, coast);
        built_with[i] = share[i];
      } catch (const FeasibilityError& e) {
        if (e.nearest() <= share[i]) throw;
        minimum[i] = static_cast<int>(e.nearest());
        again = true; // share again with the new minimum (throws when the bodies need more than options.blocks)
      }
    }
    if (!again) break;
  }

  const std::vector<StageTiming> field_timings = out.timings;
  out.timings.clear();
  for (std::size_t i = 0; i < parts.size(); ++i)
    join(out, built[i], i == 0);
  out.timings.insert(out.timings.begin(), field_timings.begin(), field_timings.end());
  out.fields = std::move(fields);
  out.component_mode = options.components;
  for (std::size_t i = 0; i < parts.size(); ++i)
    out.bodies.push_back({parts[i].area, parts[i].mesh.num_triangles(), built_with[i]});
  if (static_cast<int>(out.quads.quads.size()) != options.blocks)
    throw std::runtime_error(
        fmt::format("joining the bodies' blocks gave {} quads instead of {}", out.quads.quads.size(), options.blocks));
  return out;
}

void restrict_forcing(const OceanMesh& whole, const MeshPart& part, io::Fort15* fort15, io::Fort17* fort17) {
  std::unordered_map<int, int> local;
  for (std::size_t i = 0; i < part.nodes.size(); ++i)
    local.emplace(part.nodes[i], static_cast<int>(i));
  if (fort15) {
    std::vector<char> keep;
    for (const auto& s : whole.segments)
      if (s.source == SegmentSource::OpenList)
        for (int v : s.nodes)
          keep.push_back(local.count(v) ? 1 : 0);
    for (auto& c : fort15->boundary_forcing) {
      if (c.amplitude.size() != keep.size() || c.phase_deg.size() != keep.size()) continue;
      std::size_t out = 0;
      for (std::size_t r = 0; r < keep.size(); ++r)
        if (keep[r]) {
          c.amplitude[out] = c.amplitude[r];
          c.phase_deg[out] = c.phase_deg[r];
          ++out;
        }
      c.amplitude.resize(out);
      c.phase_deg.resize(out);
    }
    if (fort15->forcing_nodes > 0)
      fort15->forcing_nodes = static_cast<std::size_t>(std::count(keep.begin(), keep.end(), 1));
  }
  if (fort17) {
    io::Fort17 r;
    std::vector<std::size_t> kept_rows;
    for (std::size_t row = 0; row < fort17->sea.size(); ++row) {
      const int e = fort17->sea[row];
      if (e < 0 || static_cast<std::size_t>(e) >= fort17->edges.size()) continue;
      io::Fort17Edge edge = fort17->edges[static_cast<std::size_t>(e)];
      auto a = local.find(edge.nodes[0]), b = local.find(edge.nodes[1]);
      if (a == local.end() || b == local.end()) continue;
      edge.nodes = {a->second, b->second};
      edge.elements = {-1, -1};
      r.sea.push_back(static_cast<int>(r.edges.size()));
      r.edges.push_back(edge);
      kept_rows.push_back(row);
    }
    for (const auto& c : fort17->constituents) {
      io::Fort17Constituent k;
      for (std::size_t row : kept_rows) {
        if (row < c.emo.size()) k.emo.push_back(c.emo[row]);
        if (row < c.efa.size()) k.efa.push_back(c.efa[row]);
      }
      r.constituents.push_back(std::move(k));
    }
    *fort17 = std::move(r);
  }
}

} // namespace bsgen
