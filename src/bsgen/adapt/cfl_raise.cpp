#include "bsgen/adapt/cfl_raise.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "bsgen/adapt/water_closure.hpp"
#include "bsgen/core/error.hpp"
#include "bsgen/dmo/dmo.hpp"
#include "bsgen/fields/water_pieces.hpp"
#include "bsgen/mesh/topology.hpp"
#include "bsgen/metrics/cfl.hpp"
#include "bsgen/metrics/quality.hpp"

namespace bsgen {

void CflRaiseOptions::validate() const {
  if (!std::isfinite(target_factor)) throw OptionError("cfl raise: target factor must be a number");
  if (!(element_ratio > 0.0) || !std::isfinite(element_ratio))
    throw OptionError("cfl raise: element ratio must be positive, got " + std::to_string(element_ratio));
  if (rings < 1) throw OptionError("cfl raise: rings must be >= 1, got " + std::to_string(rings));
  if (rounds < 1) throw OptionError("cfl raise: rounds must be >= 1, got " + std::to_string(rounds));
  if (grid < 2 || grid > 16) throw OptionError("cfl raise: grid must be in 2 ... 16, got " + std::to_string(grid));
  if (levels < 1) throw OptionError("cfl raise: levels must be >= 1, got " + std::to_string(levels));
  if (!(quality_floor >= 0.0 && quality_floor <= 1.0))
    throw OptionError("cfl raise: quality floor must be in [0, 1], got " + std::to_string(quality_floor));
}

double cfl_target(const CflRaiseOptions& options, double input_min, std::size_t input_triangles,
                  std::size_t grid_triangles) {
  if (!(options.target_factor > 0.0) || !(input_min > 0.0) || !std::isfinite(input_min) || grid_triangles == 0)
    return 0.0;
  const double ratio =
      options.element_ratio * static_cast<double>(input_triangles) / static_cast<double>(grid_triangles);
  return options.target_factor * input_min * std::min(1.0, std::sqrt(ratio));
}

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

/// The fan of one vertex judged at a position: the smallest min(1, c/target) (1 where no triangle is wet) and the
/// smallest mean ratio; valid is false if a fan triangle is not counter-clockwise.
struct FanValue {
  bool valid = false;
  double cfl = 1.0;
  double quality = 1.0;
};

/// The lexicographic objective: the higher smallest quotient, then the higher smallest mean ratio.
bool better_fan(const FanValue& a, const FanValue& b) {
  return a.cfl > b.cfl || (a.cfl == b.cfl && a.quality > b.quality);
}

/// The closure of the triangles flagged in `look` at positions `xy`: per flagged triangle whether it is a bridge, its
/// conflict bits, and its water fraction (computed for them and their edge neighbours; others are left out).
struct ClosureState {
  std::vector<std::uint8_t> bridge, conflict;
  std::vector<double> fraction;
};

ClosureState closure_state(std::span<const Vec2> xy, std::span<const std::array<int, 3>> triangles,
                           std::span<const std::array<int, 3>> neighbours, const std::vector<std::uint8_t>& active,
                           const std::vector<std::uint8_t>& look, const CflWaterGuard& guard) {
  const std::size_t nt = triangles.size();
  // The flagged triangles and their active neighbours are clipped against the water (few: no hints needed, whose
  // coast bucket grid would cost more than the clipping); the others have no pieces.
  std::vector<WaterHint> hint(nt, WaterHint::AllLand);
  for (std::size_t t = 0; t < nt; ++t) {
    if (!look[t]) continue;
    hint[t] = WaterHint::Unknown;
    for (const int u : neighbours[t])
      if (u >= 0 && active[static_cast<std::size_t>(u)]) hint[static_cast<std::size_t>(u)] = WaterHint::Unknown;
  }
  const WaterPieces pieces = water_pieces(xy, triangles, *guard.water, hint);
  const WaterClosure closure =
      find_water_closure(xy, triangles, neighbours, *guard.water, pieces, guard.closure_distance);
  ClosureState s;
  s.bridge = closure.bridge;
  s.conflict = closure.conflict;
  s.fraction.assign(nt, 1.0);
  for (std::size_t t = 0; t < nt; ++t) {
    if (!look[t]) continue;
    const auto& v = triangles[t];
    const double area = 0.5 * orient2d(xy[v[0]], xy[v[1]], xy[v[2]]);
    s.fraction[t] = area > 0.0 ? pieces.water_area[t] / area : 0.0;
  }
  return s;
}

/// The active triangles' smallest quotient into `lowest` (NaN without a wet one); returns how many are below `target`,
/// and appends those to *below when given.
int scan_quotients(const std::vector<Vec2>& xy, std::span<const std::array<int, 3>> triangles,
                   const std::vector<std::uint8_t>& active, const std::vector<double>& depth, double target,
                   double& lowest, std::vector<int>* below) {
  const int nt = static_cast<int>(triangles.size());
  lowest = kNan;
  int n = 0;
  for (int t = 0; t < nt; ++t) {
    if (!active[t]) continue;
    const auto& v = triangles[static_cast<std::size_t>(t)];
    const double c = cfl_min_edge(xy[v[0]], xy[v[1]], xy[v[2]], depth[v[0]], depth[v[1]], depth[v[2]]);
    if (std::isnan(c)) continue;
    lowest = std::isnan(lowest) ? c : std::min(lowest, c);
    if (c < target) {
      ++n;
      if (below) below->push_back(t);
    }
  }
  return n;
}

/// The positions, depths and coast points at the start of a round (what the water guard returns vertices to).
struct RoundStart {
  std::vector<Vec2> xy;
  std::vector<double> depth;
  std::vector<NearestHit> on_coast;
};

/// The rounds of raise_cfl (cfl_raise.hpp) once a triangle is below the target: the grid's fans, which vertices may
/// move (interior ones) or slide (active-boundary ones on the coast, with the guard), and the rounds' scratch.
class CflRaiser {
public:
  /// Builds the fans and the movable and slidable vertices; all references must outlive the object.
  CflRaiser(std::vector<Vec2>& xy, std::span<const std::array<int, 3>> triangles,
            const std::vector<std::uint8_t>& active, std::vector<double>& depth,
            const std::function<double(Vec2)>& depth_at, const CflRaiseOptions& options, const CflWaterGuard* guard,
            CflRaiseResult& rep);
  /// Round `round` over the free vertices of the triangles in `below`, which it replaces by those below the target
  /// afterwards (rep.min_after updated). Returns false when the rounds are done (nothing moved, or no progress).
  bool run_round(int round, std::vector<int>& below);
  /// Distinct vertices that were free in some round.
  int free_vertex_count() const {
    return static_cast<int>(std::count(was_free.begin(), was_free.end(), std::uint8_t{1}));
  }

private:
  void find_movable();
  void find_slidable();
  std::optional<NearestHit> walk(const NearestHit& from, double distance) const;
  FanValue fan_value(int v, Vec2 p, double dp) const;
  void collect_free(int round, const std::vector<int>& below);
  bool move_vertex(int v);
  void keep_closure(const std::vector<int>& moved_now, const RoundStart& start);
  void send_back(std::vector<int>& back, const RoundStart& start);

  std::vector<Vec2>& xy;
  const std::span<const std::array<int, 3>> triangles;
  const std::vector<std::uint8_t>& active;
  std::vector<double>& depth;
  const std::function<double(Vec2)>& depth_at;
  const CflRaiseOptions& options;
  const CflWaterGuard* guard;
  CflRaiseResult& rep;
  const int nv;
  const int nt;
  /// Vertex → triangles (first[v] … first[v + 1] in star) and the one-rings.
  const VertexTriangles vt;
  const std::vector<int>& first;
  const std::vector<int>& star;
  const OneRings rings;
  double quality_floor = 1.0;
  const bool guarded;
  std::vector<std::array<int, 3>> neighbours;
  std::vector<std::uint8_t> movable;
  std::vector<NearestHit> on_coast;
  std::vector<std::uint8_t> slidable;
  const std::vector<CoastSegment>* coast_segments;
  std::vector<std::uint8_t> was_free;
  std::vector<int> mark;
  std::vector<int> frontier, next, free_list;
};

CflRaiser::CflRaiser(std::vector<Vec2>& xy, std::span<const std::array<int, 3>> triangles,
                     const std::vector<std::uint8_t>& active, std::vector<double>& depth,
                     const std::function<double(Vec2)>& depth_at, const CflRaiseOptions& options,
                     const CflWaterGuard* guard, CflRaiseResult& rep)
    : xy(xy), triangles(triangles), active(active), depth(depth), depth_at(depth_at), options(options), guard(guard),
      rep(rep), nv(static_cast<int>(xy.size())), nt(static_cast<int>(triangles.size())),
      vt(vertex_triangles(nv, triangles)), first(vt.offsets), star(vt.triangles), rings(build_one_rings(nv, triangles)),
      guarded(guard && guard->water && guard->coast) {
  double grid_quality = 1.0;
  for (int t = 0; t < nt; ++t)
    if (active[t]) {
      const auto& v = triangles[static_cast<std::size_t>(t)];
      grid_quality = std::min(grid_quality, mean_ratio(xy[v[0]], xy[v[1]], xy[v[2]]));
    }
  quality_floor = std::max(options.quality_floor, grid_quality);
  if (guarded) neighbours = triangle_neighbours(nv, triangles);
  find_movable();
  on_coast.resize(static_cast<std::size_t>(nv));
  slidable.assign(static_cast<std::size_t>(nv), 0);
  if (guarded && options.slide) find_slidable();
  coast_segments = guarded ? &guard->coast->segments() : nullptr;
  was_free.assign(static_cast<std::size_t>(nv), 0);
  mark.assign(static_cast<std::size_t>(nv), -1);
}

/// The movable vertices: closed fan, every triangle of it active.
void CflRaiser::find_movable() {
  movable.assign(static_cast<std::size_t>(nv), 0);
  for (int v = 0; v < nv; ++v) {
    if (rings.kind[v] != OneRings::Closed) continue;
    bool all_active = true;
    for (int k = first[v]; k < first[v + 1] && all_active; ++k)
      all_active = active[star[k]] != 0;
    movable[v] = all_active;
  }
}

/// Active-boundary vertices on the coast may slide along it (with the guard only: it needs the coast, and a boundary
/// move needs the closure check): a closed fan with active and masked triangles, on a contour segment.
void CflRaiser::find_slidable() {
  for (int v = 0; v < nv; ++v) {
    if (rings.kind[v] != OneRings::Closed || movable[v]) continue;
    bool any_active = false;
    for (int k = first[v]; k < first[v + 1] && !any_active; ++k)
      any_active = active[star[k]] != 0;
    if (!any_active) continue;
    const auto [ex, ey] = dmo::detail::ring_extent(rings, xy.data(), v);
    const NearestHit hit = guard->coast->nearest(xy[v]);
    if (hit.segment < 0 || !(hit.distance <= 1e-9 * std::max(ex, ey))) continue;
    const BoundaryKind kind = guard->coast->segments()[static_cast<std::size_t>(hit.segment)].kind;
    if (kind != BoundaryKind::Land && kind != BoundaryKind::Island) continue;
    on_coast[v] = hit;
    slidable[v] = 1;
  }
}

/// The contour point `distance` metres from `from` along the loop (forward for distance > 0), staying on segments of
/// the starting segment's kind; the walk stops at a change of kind (nullopt).
std::optional<NearestHit> CflRaiser::walk(const NearestHit& from, double distance) const {
  const std::vector<CoastSegment>& segs = *coast_segments;
  int sg = from.segment;
  double t = from.t;
  const BoundaryKind kind = segs[static_cast<std::size_t>(sg)].kind;
  for (int steps = 0; steps < 64; ++steps) {
    const CoastSegment& cs = segs[static_cast<std::size_t>(sg)];
    const double len = std::sqrt(norm2(cs.b - cs.a));
    const double room = distance > 0.0 ? (1.0 - t) * len : t * len;
    if (std::fabs(distance) <= room && len > 0.0) {
      NearestHit h = from;
      h.segment = sg;
      h.t = t + distance / len;
      h.point = cs.a + (cs.b - cs.a) * h.t;
      return h;
    }
    distance += distance > 0.0 ? -room : room;
    sg = distance > 0.0 ? cs.next : cs.prev;
    if (sg < 0 || segs[static_cast<std::size_t>(sg)].kind != kind) return std::nullopt;
    t = distance > 0.0 ? 0.0 : 1.0;
  }
  return std::nullopt;
}

/// The fan of v with v at p (depth dp).
FanValue CflRaiser::fan_value(int v, Vec2 p, double dp) const {
  FanValue f;
  for (int k = first[v]; k < first[v + 1]; ++k) {
    const auto& t = triangles[static_cast<std::size_t>(star[k])];
    Vec2 a = xy[t[0]], b = xy[t[1]], c = xy[t[2]];
    double da = depth[t[0]], db = depth[t[1]], dc = depth[t[2]];
    if (t[0] == v) a = p, da = dp;
    if (t[1] == v) b = p, db = dp;
    if (t[2] == v) c = p, dc = dp;
    if (!(orient2d(a, b, c) > 0.0)) return f;
    if (!active[star[k]]) continue; // a masked triangle only has to stay counter-clockwise
    f.quality = std::min(f.quality, mean_ratio(a, b, c));
    const double q = cfl_min_edge(a, b, c, da, db, dc);
    if (!std::isnan(q)) f.cfl = std::min(f.cfl, q / rep.target);
  }
  f.valid = true;
  return f;
}

/// The free vertices of this round (free_list, ascending): breadth-first from the vertices of the triangles below
/// the target, `options.rings` rings out.
void CflRaiser::collect_free(int round, const std::vector<int>& below) {
  frontier.clear();
  free_list.clear();
  for (const int t : below)
    for (const int v : triangles[static_cast<std::size_t>(t)])
      if (mark[v] != round) mark[v] = round, frontier.push_back(v);
  free_list = frontier;
  for (int ring = 0; ring < options.rings; ++ring) {
    next.clear();
    for (const int v : frontier)
      for (const int w : rings.fan(v))
        if (mark[w] != round) mark[w] = round, next.push_back(w);
    free_list.insert(free_list.end(), next.begin(), next.end());
    frontier.swap(next);
  }
  std::sort(free_list.begin(), free_list.end());
}

bool CflRaiser::run_round(int round, std::vector<int>& below) {
  collect_free(round, below);
  int moves = 0;
  const RoundStart start{xy, depth, on_coast};
  std::vector<int> moved_now;
  for (const int v : free_list) {
    if (!slidable[v] && !movable[v]) continue;
    was_free[v] = 1;
    if (!move_vertex(v)) continue;
    moved_now.push_back(v);
    ++moves;
  }
  if (guarded && !moved_now.empty()) keep_closure(moved_now, start);
  const double min_was = rep.min_after;
  const std::size_t below_was = below.size();
  below.clear();
  scan_quotients(xy, triangles, active, depth, rep.target, rep.min_after, &below);
  // Done when nothing moved, or when a round neither raised the minimum nor took a triangle above the target.
  return !(moves == 0 || (!(rep.min_after > min_was + 1e-6 * rep.target) && below.size() >= below_was));
}

/// Moves v to its best candidate (along the coast when slidable, else on a shrinking box) if that raises its fan's
/// smallest quotient; returns whether it moved.
bool CflRaiser::move_vertex(int v) {
  const FanValue now = fan_value(v, xy[v], depth[v]);
  if (!now.valid || now.cfl >= 1.0) return false;
  const double floor = std::min(quality_floor, now.quality);
  FanValue best = now;
  Vec2 best_p = xy[v];
  double best_d = depth[v];
  // One candidate position: taken if its depth is wet (a dry or unknown depth would hide the fan's quotients),
  // its fan valid and above the floor, and it beats the best so far.
  const auto consider = [&](Vec2 p) {
    const double dp = depth_at(p);
    if (!(dp > 0.0)) return false;
    const FanValue f = fan_value(v, p, dp);
    if (!f.valid || f.quality < floor || !better_fan(f, best)) return false;
    best = f, best_p = p, best_d = dp;
    return true;
  };
  std::optional<NearestHit> best_hit;
  if (slidable[v]) {
    // Along the coast, up to half the shortest spoke either way.
    double reach = std::numeric_limits<double>::infinity();
    for (const int w : rings.fan(v))
      reach = std::min(reach, distance(xy[v], xy[w]));
    reach *= 0.5;
    const int m = 4 * options.grid;
    for (int i = -m; i <= m; ++i) {
      if (i == 0) continue;
      const std::optional<NearestHit> h = walk(on_coast[v], reach * i / m);
      if (h && consider(h->point)) best_hit = h;
    }
  } else {
    // On a box round the vertex that shrinks over the levels, recentred on the best candidate.
    const int g = options.grid;
    const auto [ex, ey] = dmo::detail::ring_extent(rings, xy.data(), v);
    Vec2 centre = xy[v];
    double sx = 0.5 * ex, sy = 0.5 * ey;
    for (int level = 0; level < options.levels; ++level) {
      for (int i = 0; i < g; ++i)
        for (int j = 0; j < g; ++j)
          consider({centre.x + sx * (2.0 * i / (g - 1) - 1.0), centre.y + sy * (2.0 * j / (g - 1) - 1.0)});
      centre = best_p;
      sx *= 2.0 / (g - 1);
      sy *= 2.0 / (g - 1);
    }
  }
  if (!(best.cfl > now.cfl + 1e-9)) return false;
  xy[v] = best_p;
  depth[v] = best_d;
  if (best_hit) on_coast[v] = *best_hit;
  return true;
}

/// The closure before and after this round's moves, on the triangles they touch; a triangle that got worse sends
/// its moved vertices back, and a triangle that the return inverts sends its own back too.
void CflRaiser::keep_closure(const std::vector<int>& moved_now, const RoundStart& start) {
  std::vector<std::uint8_t> look(static_cast<std::size_t>(nt), 0);
  for (const int v : moved_now)
    for (int k = first[v]; k < first[v + 1]; ++k)
      look[static_cast<std::size_t>(star[k])] = 1;
  const ClosureState old_state = closure_state(start.xy, triangles, neighbours, active, look, *guard);
  bool settled = false;
  for (int pass = 0; pass < 8 && !settled; ++pass) {
    const ClosureState now_state = closure_state(xy, triangles, neighbours, active, look, *guard);
    std::vector<int> back;
    for (int t = 0; t < nt; ++t) {
      if (!look[t] || !active[t]) continue;
      const bool worse =
          (now_state.bridge[t] && !old_state.bridge[t]) || (now_state.conflict[t] & ~old_state.conflict[t]) != 0 ||
          (now_state.fraction[t] < guard->land_fraction && now_state.fraction[t] < old_state.fraction[t] - 1e-9);
      if (!worse) continue;
      for (const int v : triangles[static_cast<std::size_t>(t)])
        if (xy[v] != start.xy[v]) back.push_back(v);
    }
    if (back.empty()) {
      settled = true;
      break;
    }
    send_back(back, start);
  }
  if (!settled) { // still worse somewhere after the passes: the whole round goes back
    for (const int v : moved_now) {
      rep.returned += xy[v] != start.xy[v];
      xy[v] = start.xy[v];
      depth[v] = start.depth[v];
      on_coast[v] = start.on_coast[v];
    }
  }
}

/// Returns the vertices in `back` (emptied) to the round's start, and with them every moved vertex of a triangle that
/// the return inverts or, if active, leaves below the floor and below where it was before the round.
void CflRaiser::send_back(std::vector<int>& back, const RoundStart& start) {
  while (!back.empty()) {
    const int v = back.back();
    back.pop_back();
    if (xy[v] == start.xy[v]) continue;
    xy[v] = start.xy[v];
    depth[v] = start.depth[v];
    on_coast[v] = start.on_coast[v];
    ++rep.returned;
    for (int k = first[v]; k < first[v + 1]; ++k) {
      // A neighbour's move was judged with v where v was: with v back, the triangles they share must still be
      // counter-clockwise and, if active, no worse than the floor or than they were before the round.
      const auto& t = triangles[static_cast<std::size_t>(star[k])];
      const double q = mean_ratio(xy[t[0]], xy[t[1]], xy[t[2]]);
      const bool fine = orient2d(xy[t[0]], xy[t[1]], xy[t[2]]) > 0.0 &&
                        (!active[star[k]] ||
                         q >= std::min(quality_floor, mean_ratio(start.xy[t[0]], start.xy[t[1]], start.xy[t[2]])));
      if (fine) continue;
      for (const int w : t)
        if (xy[w] != start.xy[w]) back.push_back(w);
    }
  }
}

} // namespace

CflRaiseResult raise_cfl(std::vector<Vec2>& xy, std::span<const std::array<int, 3>> triangles,
                         const std::vector<std::uint8_t>& active, std::vector<double>& depth,
                         const std::function<double(Vec2)>& depth_at, double target, const CflRaiseOptions& options,
                         const CflWaterGuard* guard) {
  options.validate();
  const auto t0 = std::chrono::steady_clock::now();
  const int nv = static_cast<int>(xy.size());
  const int nt = static_cast<int>(triangles.size());
  if (active.size() != triangles.size())
    throw std::invalid_argument("raise_cfl: " + std::to_string(active.size()) + " flags for " + std::to_string(nt) +
                                " triangles");
  if (depth.size() != xy.size())
    throw std::invalid_argument("raise_cfl: " + std::to_string(depth.size()) + " depths for " + std::to_string(nv) +
                                " vertices");

  CflRaiseResult rep;
  rep.target = target > 0.0 && std::isfinite(target) ? target : 0.0;
  std::vector<int> below;
  rep.below_before = scan_quotients(xy, triangles, active, depth, rep.target, rep.min_before, &below);
  rep.min_after = rep.min_before;
  rep.below_after = rep.below_before;
  if (!options.enabled || rep.target <= 0.0 || below.empty()) {
    rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return rep;
  }

  CflRaiser raiser(xy, triangles, active, depth, depth_at, options, guard, rep);
  const std::vector<Vec2> xy_start = xy;
  for (int round = 0; round < options.rounds && !below.empty(); ++round) {
    rep.rounds = round + 1;
    if (!raiser.run_round(round, below)) break;
  }
  rep.below_after = static_cast<int>(below.size()); // the last round's scan is of the final positions
  rep.free_vertices = raiser.free_vertex_count();
  for (int v = 0; v < nv; ++v)
    rep.moved_vertices += xy[v] != xy_start[v];
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

} // namespace bsgen
