#include "bsgen/geometry/projection.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <utility>

#include "bsgen/core/error.hpp"

namespace bsgen {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// R·cos φ0, the x scale of the projection, after checking the projection is invertible.
double x_scale(const CppProjection& p) {
  if (!(std::abs(p.lat0_deg) < 90.0) || !(p.radius > 0.0) || !std::isfinite(p.lon0_deg))
    throw OptionError("CPP projection needs |SFEA0| < 90 degrees, finite SLAM0 and a positive radius (got SLAM0 " +
                      std::to_string(p.lon0_deg) + ", SFEA0 " + std::to_string(p.lat0_deg) + ")");
  return p.radius * std::cos(p.lat0_deg * kDegToRad);
}

} // namespace

Vec2 cpp_forward(const CppProjection& projection, Vec2 lonlat_deg) {
  const double sx = x_scale(projection);
  double d = lonlat_deg.x - projection.lon0_deg;
  if (std::isfinite(projection.lon_wrap_min)) d -= 360.0 * std::floor((d + 180.0) / 360.0);
  return {sx * d * kDegToRad, projection.radius * lonlat_deg.y * kDegToRad};
}

Vec2 cpp_inverse(const CppProjection& projection, Vec2 xy_m) {
  const double sx = x_scale(projection);
  double lon = projection.lon0_deg + xy_m.x / sx / kDegToRad;
  if (std::isfinite(projection.lon_wrap_min)) {
    lon -= 360.0 * std::floor((lon - projection.lon_wrap_min) / 360.0);
    if (lon >= projection.lon_wrap_min + 360.0) lon -= 360.0; // rounding at the upper end
  }
  return {lon, xy_m.y / projection.radius / kDegToRad};
}

namespace {

/// x in one longitude convention and y a latitude.
bool lonlat_range(const std::vector<Vec2>& xy, double& convention_min) {
  if (xy.empty()) return false;
  const BBox box = BBox::of(xy);
  if (!(box.lo.y >= -90.0 && box.hi.y <= 90.0)) return false;
  if (box.lo.x >= -180.0 && box.hi.x <= 180.0 && box.lo.x < 0.0) {
    convention_min = -180.0;
    return true;
  }
  convention_min = 0.0;
  return box.lo.x >= 0.0 && box.hi.x <= 360.0;
}

double short_way(double d) { return std::abs(d) > 180.0 ? 360.0 - std::abs(d) : std::abs(d); }

/// For lon/lat coordinates `xy`: whether the mesh may cross the seam (some edge spans more than 180 degrees of x, or
/// the mesh is wider than 180 degrees) and its edges are short enough to be a lon/lat mesh (mean below 5 degrees,
/// measured the short way round).
bool seam_candidate(const std::vector<Vec2>& xy, const std::vector<std::array<int, 3>>& triangles) {
  bool long_edge = false;
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k)
      long_edge |= std::abs(xy[t[(k + 1) % 3]].x - xy[t[k]].x) > 180.0;
  const BBox box = BBox::of(xy);
  // Without a long edge, only parts of the mesh on both sides of the seam can need moving.
  if (!long_edge && box.size().x <= 180.0) return false;
  double sum = 0.0;
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) {
      const Vec2 a = xy[t[k]], b = xy[t[(k + 1) % 3]];
      const double sx = short_way(b.x - a.x), dy = b.y - a.y;
      sum += std::sqrt(sx * sx + dy * dy);
    }
  return sum / (3.0 * static_cast<double>(triangles.size())) < 5.0;
}

/// Node adjacency in compressed rows: the neighbours of node v are adj[start[v] .. start[v + 1]), one per triangle
/// edge at v, in triangle order.
struct NodeAdjacency {
  std::vector<int> start, adj;
};

NodeAdjacency node_adjacency(std::size_t n, const std::vector<std::array<int, 3>>& triangles) {
  NodeAdjacency g;
  g.start.assign(n + 1, 0);
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) {
      ++g.start[t[k] + 1];
      ++g.start[t[(k + 1) % 3] + 1];
    }
  for (std::size_t i = 0; i < n; ++i)
    g.start[i + 1] += g.start[i];
  g.adj.resize(static_cast<std::size_t>(g.start[n]));
  std::vector<int> fill(g.start.begin(), g.start.end() - 1);
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      g.adj[fill[a]++] = b;
      g.adj[fill[b]++] = a;
    }
  return g;
}

/// A connected part of the mesh: the range of its continued longitudes, and the turns it is moved by to lie together
/// with the other parts.
struct Part {
  double lo = INFINITY, hi = -INFINITY;
  int shift = 0;
};

/// The continuation: per node its turns k (λ = x + 360 k, integers so that the check is exact) within its part and
/// its part (−1: no triangle uses it), and the parts.
struct Continuation {
  static constexpr int kUnset = INT32_MIN;
  std::vector<int> turns;
  std::vector<int> part_of;
  std::vector<Part> parts;
};

/// Keeps most of the nodes `queue` of part `part` where they are: shifts their turns by the most common turn (the
/// smallest among ties), then records the part's longitude range.
void recentre_part(const std::vector<Vec2>& xy, const std::vector<int>& queue, Continuation& c, int part) {
  std::vector<std::pair<int, int>> counts; // (turn, count)
  for (int v : queue) {
    auto it = std::find_if(counts.begin(), counts.end(), [&](auto& e) { return e.first == c.turns[v]; });
    if (it == counts.end())
      counts.emplace_back(c.turns[v], 1);
    else
      ++it->second;
  }
  std::sort(counts.begin(), counts.end());
  auto best = counts.begin();
  for (auto it = counts.begin(); it != counts.end(); ++it)
    if (it->second > best->second) best = it;
  for (int v : queue) {
    c.turns[v] -= best->first;
    const double lon = xy[v].x + 360.0 * c.turns[v];
    c.parts[part].lo = std::min(c.parts[part].lo, lon);
    c.parts[part].hi = std::max(c.parts[part].hi, lon);
  }
}

/// Breadth-first continuation of the longitudes per connected part, in node order. Returns false when the turns of
/// some node disagree, i.e. the mesh wraps all the way round the globe.
bool continue_parts(const std::vector<Vec2>& xy, const NodeAdjacency& g, Continuation& c) {
  const std::size_t n = xy.size();
  c.turns.assign(n, Continuation::kUnset);
  c.part_of.assign(n, -1);
  std::vector<int> queue;
  for (std::size_t s = 0; s < n; ++s) {
    if (c.turns[s] != Continuation::kUnset || g.start[s] == g.start[s + 1]) continue;
    const int part = static_cast<int>(c.parts.size());
    c.parts.emplace_back();
    queue.assign(1, static_cast<int>(s));
    c.turns[s] = 0;
    c.part_of[s] = part;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const int u = queue[q];
      for (int e = g.start[u]; e < g.start[u + 1]; ++e) {
        const int v = g.adj[e];
        const double d = xy[v].x - xy[u].x;
        const int k = c.turns[u] + (d > 180.0 ? -1 : d < -180.0 ? 1 : 0);
        if (c.turns[v] == Continuation::kUnset) {
          c.turns[v] = k;
          c.part_of[v] = part;
          queue.push_back(v);
        } else if (c.turns[v] != k) {
          return false;
        }
      }
    }
    recentre_part(xy, queue, c, part);
  }
  return true;
}

/// Parts on both sides of the seam (together wider than 180 degrees): cuts the circle in the widest gap between the
/// parts' centres and sets each part's shift so that they lie together, keeping the representation with more nodes
/// unshifted.
void place_parts_together(Continuation& c, double convention_min) {
  std::vector<Part>& parts = c.parts;
  double lo = INFINITY, hi = -INFINITY;
  for (const Part& p : parts) {
    lo = std::min(lo, p.lo);
    hi = std::max(hi, p.hi);
  }
  if (!(parts.size() > 1 && hi - lo > 180.0)) return;
  std::vector<int> order(parts.size());
  for (std::size_t i = 0; i < order.size(); ++i)
    order[i] = static_cast<int>(i);
  auto centre = [&](int p) {
    const double m = 0.5 * (parts[p].lo + parts[p].hi);
    return m - 360.0 * std::floor((m - convention_min) / 360.0);
  };
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return centre(a) < centre(b) || (centre(a) == centre(b) && a < b); });
  std::size_t cut = 0; // the part after the widest gap comes first
  double widest = -1.0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const int prev = order[(i + order.size() - 1) % order.size()];
    double gap = centre(order[i]) - centre(prev);
    if (i == 0) gap += 360.0;
    if (gap > widest) {
      widest = gap;
      cut = i;
    }
  }
  // Place the parts from `cut` on, each within 360 degrees above the first one's centre.
  const double base = centre(order[cut]);
  for (std::size_t i = 0; i < order.size(); ++i) {
    Part& p = parts[order[(cut + i) % order.size()]];
    const double m = 0.5 * (p.lo + p.hi);
    double target = m - 360.0 * std::floor((m - base) / 360.0);
    p.shift = static_cast<int>(std::lround((target - m) / 360.0));
  }
  // Of the two representations (as placed, or all moved by one turn), keep the one with more nodes unshifted.
  long long unshifted = 0, unshifted_down = 0;
  for (std::size_t v = 0; v < c.turns.size(); ++v) {
    if (c.part_of[v] < 0) continue;
    const int k = c.turns[v] + parts[c.part_of[v]].shift;
    unshifted += k == 0;
    unshifted_down += k == 1;
  }
  const int all = unshifted_down > unshifted ? -1 : 0;
  for (Part& p : parts)
    p.shift += all;
}

} // namespace

LongitudeUnwrap unwrap_longitudes(const std::vector<Vec2>& xy, const std::vector<std::array<int, 3>>& triangles) {
  LongitudeUnwrap out;
  const std::size_t n = xy.size();
  if (triangles.empty() || !lonlat_range(xy, out.convention_min)) return out;
  if (!seam_candidate(xy, triangles)) return out;
  Continuation c;
  if (!continue_parts(xy, node_adjacency(n, triangles), c)) {
    out.crosses_seam = true;
    out.wraps_globe = true;
    return out;
  }
  place_parts_together(c, out.convention_min);
  bool moved = false;
  out.lon.resize(n);
  for (std::size_t v = 0; v < n; ++v) {
    const int k = c.part_of[v] < 0 ? 0 : c.turns[v] + c.parts[c.part_of[v]].shift;
    moved |= k != 0;
    out.lon[v] = k == 0 ? xy[v].x : xy[v].x + 360.0 * k;
  }
  if (!moved) {
    out.lon.clear();
    return out;
  }
  out.crosses_seam = true;
  return out;
}

std::vector<Vec2> to_input_coordinates(const CoordinateSystem& crs, const std::vector<Vec2>& points) {
  if (crs.kind != CoordinateKind::ProjectedCpp) return points;
  std::vector<Vec2> out;
  out.reserve(points.size());
  for (Vec2 p : points)
    out.push_back(cpp_inverse(crs.projection, p));
  return out;
}

} // namespace bsgen
