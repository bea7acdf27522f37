#include "bsgen/fields/signed_distance.hpp"

#include <cmath>
#include <stdexcept>

#include "bsgen/geometry/predicates.hpp"

namespace bsgen {

namespace {

// Exact sign of orient2d (geometry/predicates.hpp).
inline bool in_box(Vec2 p, Vec2 a, Vec2 b) {
  return p.x >= std::fmin(a.x, b.x) && p.x <= std::fmax(a.x, b.x) && p.y >= std::fmin(a.y, b.y) &&
         p.y <= std::fmax(a.y, b.y);
}

// Whether contour segment [a, b] crosses the segment r → p, with r on no contour segment and p not on [a, b].
// Symbolic rule for vertices on the line rp: they count as lying on its left, applied identically to both segments
// sharing the vertex, so a coast passing through the line counts once and a coast touching it counts 0 or 2 times.
inline bool crosses(Vec2 r, Vec2 p, Vec2 a, Vec2 b, int op) {
  const bool la = orient2d_sign(r, p, a) >= 0, lb = orient2d_sign(r, p, b) >= 0;
  if (la == lb) return false;
  // [a, b] meets the line rp; the meeting point is between r and p iff r and p are strictly on opposite sides of ab
  // (neither is on the line ab: r by the reference choice, p because op == 0 here would put p on [a, b]).
  const int orr = orient2d_sign(a, b, r);
  return orr != 0 && op != 0 && orr != op;
}

// Parity of the crossings of r → p with the contour segments listed in cell c of the grid. Returns −1 when p lies on
// one of them.
int cell_parity(const std::vector<CoastSegment>& segs, const CoastGrid& g, int c, Vec2 r, Vec2 p) {
  int parity = 0;
  for (int k = g.start[c]; k < g.start[c + 1]; ++k) {
    const auto& s = segs[g.items[k]];
    const int op = orient2d_sign(s.a, s.b, p);
    if (op == 0 && in_box(p, s.a, s.b)) return -1;
    if (crosses(r, p, s.a, s.b, op)) parity ^= 1;
  }
  return parity;
}

} // namespace

bool on_segment_exact(Vec2 p, Vec2 a, Vec2 b) { return orient2d_sign(a, b, p) == 0 && in_box(p, a, b); }

namespace detail {

void compute_grid_references(const std::vector<CoastSegment>& segs, CoastGrid& g) {
  const std::size_t cells = static_cast<std::size_t>(g.nx) * g.ny;
  g.ref.assign(cells, Vec2{});
  g.ref_inside.assign(cells, 0);
  // Candidate offsets (fractions of the cell, relative to its centre), tried in order until one is on no segment.
  static constexpr double kOffsets[][2] = {{0.0, 0.0},         {0.1234, 0.0567},  {-0.2718, 0.3141}, {0.3819, -0.1618},
                                           {-0.4142, -0.2236}, {0.0707, -0.4472}, {0.2646, 0.4123}};
  const long ny = g.ny;
  int failed = 0; // exceptions must not leave an OpenMP region
#pragma omp parallel for schedule(dynamic, 4) reduction(| : failed)
  for (long j = 0; j < ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t c = static_cast<std::size_t>(j) * g.nx + i;
      const Vec2 centre{g.origin.x + (i + 0.5) * g.cell.x, g.origin.y + (j + 0.5) * g.cell.y};
      bool found = false;
      for (const auto& off : kOffsets) {
        const Vec2 r{centre.x + off[0] * g.cell.x, centre.y + off[1] * g.cell.y};
        bool clear = true;
        for (int k = g.start[c]; k < g.start[c + 1] && clear; ++k)
          clear = !on_segment_exact(r, segs[g.items[k]].a, segs[g.items[k]].b);
        if (clear) {
          g.ref[c] = r;
          found = true;
          break;
        }
      }
      if (!found) failed = 1;
    }
    // Column 0 is an empty margin cell left of the bounding box: outside. Walk right: the segment between two
    // neighbouring reference points lies in the union of their two cells, so only those cells' segments can cross
    // it; each segment is counted once (the sorted lists are merged).
    for (int i = 1; i < g.nx; ++i) {
      const int c0 = static_cast<int>(j * g.nx + i - 1), c1 = c0 + 1;
      const Vec2 r = g.ref[c0], p = g.ref[c1];
      int parity = 0;
      int a = g.start[c0], ae = g.start[c0 + 1], b = g.start[c1], be = g.start[c1 + 1];
      while (a < ae || b < be) {
        int id;
        if (b >= be || (a < ae && g.items[a] < g.items[b])) {
          id = g.items[a++];
        } else if (a >= ae || g.items[b] < g.items[a]) {
          id = g.items[b++];
        } else {
          id = g.items[a++];
          ++b;
        }
        const auto& s = segs[id];
        if (crosses(r, p, s.a, s.b, orient2d_sign(s.a, s.b, p))) parity ^= 1;
      }
      g.ref_inside[c1] = static_cast<std::uint8_t>(g.ref_inside[c0] ^ parity);
    }
  }
  if (failed) throw std::logic_error("coastline grid: no reference point off the contour");
}

} // namespace detail

DomainSide domain_side(const Coastline& coast, Vec2 p) {
  const CoastGrid& g = coast.grid();
  if (coast.empty() || !g.covers(p)) return DomainSide::Outside;
  const int c = g.cell_of(p);
  const int parity = cell_parity(coast.segments(), g, c, g.ref[c], p);
  if (parity < 0) return DomainSide::OnContour;
  return (g.ref_inside[c] ^ parity) ? DomainSide::Inside : DomainSide::Outside;
}

namespace {
inline double signed_from(const Coastline& coast, Vec2 p, const NearestHit& hit) {
  const DomainSide side = domain_side(coast, p);
  if (side == DomainSide::OnContour) return 0.0;
  return side == DomainSide::Inside ? -hit.distance : hit.distance;
}
} // namespace

double signed_distance(const Coastline& coast, Vec2 p, int seed) {
  if (coast.empty()) return INFINITY;
  return signed_from(coast, p, coast.nearest(p, seed));
}

SignedHit signed_nearest(const Coastline& coast, Vec2 p, int seed) {
  SignedHit r;
  r.hit = coast.nearest(p, seed);
  r.sdf = coast.empty() ? INFINITY : signed_from(coast, p, r.hit);
  if (r.sdf == 0.0 && !coast.empty()) {
    // On the contour: the projection is the point itself.
    r.hit.distance = 0.0;
    r.hit.point = p;
  }
  return r;
}

std::vector<double> signed_distance(const Coastline& coast, std::span<const Vec2> points) {
  std::vector<double> out(points.size(), INFINITY);
  if (coast.empty()) return out;
  const long n = static_cast<long>(points.size());
#pragma omp parallel
  {
    int seed = -1;
#pragma omp for schedule(dynamic, 256)
    for (long i = 0; i < n; ++i) {
      const NearestHit hit = coast.nearest(points[i], seed);
      seed = hit.segment;
      out[i] = signed_from(coast, points[i], hit);
    }
  }
  return out;
}

} // namespace bsgen
