#include "bsgen/fields/water_pieces.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <utility>

#include <omp.h>

#include "bsgen/fields/signed_distance.hpp"
#include "bsgen/geometry/box_grid.hpp"
#include "bsgen/mesh/embedding.hpp"
#include "bsgen/mesh/topology.hpp"

namespace bsgen {
namespace {

/// Per-thread output: the pieces of the triangles one thread computed, flat, in the order it computed them.
struct ThreadPieces {
  std::vector<double> area;
  std::vector<int> body;
  std::vector<int> member_count, contact_count;
  std::vector<int> members;
  std::vector<WaterContact> contacts;
  // scratch
  std::vector<std::pair<int, double>> overlap;
  std::vector<int> query, parent, piece_of;
  std::vector<std::pair<int, WaterContact>> raw; // (piece, contact) before merging
};

int find_root(std::vector<int>& parent, int x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

/// Appends the pieces of triangle `tri` to `out`; returns how many.
int clip_pieces(const std::array<int, 3>& tri, std::span<const Vec2> nodes, const InputWater& water,
                ThreadPieces& out) {
  const Vec2 a = nodes[tri[0]], b = nodes[tri[1]], c = nodes[tri[2]];
  water.overlaps(a, b, c, out.overlap, out.query);
  const auto& ov = out.overlap;
  const int m = static_cast<int>(ov.size());
  if (m == 0) return 0;
  const auto local = [&](int t) {
    const auto it = std::lower_bound(ov.begin(), ov.end(), std::pair<int, double>{t, -1.0});
    return it != ov.end() && it->first == t ? static_cast<int>(it - ov.begin()) : -1;
  };
  out.parent.resize(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i)
    out.parent[i] = i;
  for (int i = 0; i < m; ++i) {
    const int t = ov[i].first;
    for (int k = 0; k < 3; ++k) {
      const int n = water.neighbour(t, k);
      if (n <= t) continue;
      const int j = local(n);
      if (j < 0) continue;
      const int ri = find_root(out.parent, i), rj = find_root(out.parent, j);
      if (ri == rj) continue;
      const auto& ct = water.corners(t);
      if (segment_meets_triangle_interior(ct[k], ct[(k + 1) % 3], a, b, c))
        out.parent[std::max(ri, rj)] = std::min(ri, rj);
    }
  }
  // Pieces in order of their smallest member (the roots are the smallest local indices, and members ascend).
  out.piece_of.assign(static_cast<std::size_t>(m), -1);
  const int first = static_cast<int>(out.area.size());
  int np = 0;
  for (int i = 0; i < m; ++i) {
    const int r = find_root(out.parent, i);
    if (out.piece_of[r] < 0) {
      out.piece_of[r] = np++;
      out.area.push_back(0.0);
      out.body.push_back(water.body(ov[i].first));
      out.member_count.push_back(0);
      out.contact_count.push_back(0);
    }
    out.piece_of[i] = out.piece_of[r];
    out.area[first + out.piece_of[i]] += ov[i].second;
  }
  // Members grouped by piece (stable: ascending within each).
  for (int p = 0; p < np; ++p)
    for (int i = 0; i < m; ++i)
      if (out.piece_of[i] == p) {
        out.members.push_back(ov[i].first);
        ++out.member_count[first + p];
      }
  // Contacts: each member clipped against each edge, in the edge's canonical direction, merged per piece and edge.
  out.raw.clear();
  for (int k = 0; k < 3; ++k) {
    const int u = tri[k], w = tri[(k + 1) % 3];
    const Vec2 p = nodes[std::min(u, w)], q = nodes[std::max(u, w)];
    for (int i = 0; i < m; ++i) {
      const auto iv = clip_segment_to_triangle(p, q, water.corners(ov[i].first));
      if (iv[1] - iv[0] > 1e-12) out.raw.push_back({out.piece_of[i], WaterContact{k, iv[0], iv[1]}});
    }
  }
  std::sort(out.raw.begin(), out.raw.end(), [](const auto& x, const auto& y) {
    if (x.first != y.first) return x.first < y.first;
    if (x.second.edge != y.second.edge) return x.second.edge < y.second.edge;
    return x.second.s0 < y.second.s0;
  });
  for (std::size_t i = 0; i < out.raw.size(); ++i) {
    const auto& [p, x] = out.raw[i];
    const bool merge = i > 0 && out.raw[i - 1].first == p && out.contacts.back().edge == x.edge &&
                       x.s0 <= out.contacts.back().s1 + 1e-12;
    if (merge) {
      out.contacts.back().s1 = std::max(out.contacts.back().s1, x.s1);
    } else {
      out.contacts.push_back(x);
      ++out.contact_count[first + p];
    }
  }
  return np;
}

} // namespace

WaterPieces water_pieces(std::span<const Vec2> nodes, std::span<const std::array<int, 3>> triangles,
                         const InputWater& water, std::span<const WaterHint> hint) {
  const int nt = static_cast<int>(triangles.size());
  // Each triangle's pieces go to the buffer of the thread that computes them (where: thread, first piece, count;
  // count −1 for a triangle all in water), then are copied out in triangle order.
  struct Slot {
    int thread = 0, first = 0, count = 0, body = 0;
  };
  std::vector<Slot> slot(static_cast<std::size_t>(nt));
  std::vector<ThreadPieces> buffers;
#pragma omp parallel
  {
#pragma omp single
    buffers.resize(static_cast<std::size_t>(omp_get_num_threads()));
    ThreadPieces& buf = buffers[static_cast<std::size_t>(omp_get_thread_num())];
    const int me = omp_get_thread_num();
#pragma omp for schedule(dynamic, 256)
    for (int t = 0; t < nt; ++t) {
      const WaterHint h = hint.empty() ? WaterHint::Unknown : hint[t];
      Slot& s = slot[t];
      s.thread = me;
      if (h == WaterHint::AllLand) continue;
      if (h == WaterHint::AllWater) {
        s.count = -1;
        if (water.num_bodies() > 1) {
          const auto& tr = triangles[t];
          const int at = water.locate((nodes[tr[0]] + nodes[tr[1]] + nodes[tr[2]]) / 3.0);
          s.body = at >= 0 ? water.body(at) : 0;
        }
        continue;
      }
      s.first = static_cast<int>(buf.area.size());
      s.count = clip_pieces(triangles[t], nodes, water, buf);
    }
  }
  // Prefix offsets of members and contacts within each buffer.
  std::vector<std::vector<int>> moff(buffers.size()), coff(buffers.size());
  for (std::size_t b = 0; b < buffers.size(); ++b) {
    const ThreadPieces& buf = buffers[b];
    moff[b].assign(buf.area.size() + 1, 0);
    coff[b].assign(buf.area.size() + 1, 0);
    for (std::size_t p = 0; p < buf.area.size(); ++p) {
      moff[b][p + 1] = moff[b][p] + buf.member_count[p];
      coff[b][p + 1] = coff[b][p] + buf.contact_count[p];
    }
  }
  // Where each triangle's pieces, members and contacts start in the result (prefix sums over the triangles), so that
  // every array is allocated once at its size and the triangles are copied out in parallel.
  WaterPieces w;
  w.piece_start.assign(static_cast<std::size_t>(nt) + 1, 0);
  std::vector<int> mstart(static_cast<std::size_t>(nt) + 1, 0), cstart(static_cast<std::size_t>(nt) + 1, 0);
  for (int t = 0; t < nt; ++t) {
    const Slot& s = slot[t];
    int pieces = 0, members = 0, contacts = 0;
    if (s.count < 0) {
      pieces = 1, contacts = 3;
    } else if (s.count > 0) {
      const auto& mo = moff[static_cast<std::size_t>(s.thread)];
      const auto& co = coff[static_cast<std::size_t>(s.thread)];
      pieces = s.count;
      members = mo[s.first + s.count] - mo[s.first];
      contacts = co[s.first + s.count] - co[s.first];
    }
    w.piece_start[t + 1] = w.piece_start[t] + pieces;
    mstart[t + 1] = mstart[t] + members;
    cstart[t + 1] = cstart[t] + contacts;
  }
  const std::size_t np = static_cast<std::size_t>(w.piece_start[nt]);
  w.area.resize(np);
  w.body.resize(np);
  w.member_start.resize(np + 1);
  w.contact_start.resize(np + 1);
  w.members.resize(static_cast<std::size_t>(mstart[nt]));
  w.contacts.resize(static_cast<std::size_t>(cstart[nt]));
  w.water_area.assign(static_cast<std::size_t>(nt), 0.0);
  w.member_start[0] = 0;
  w.contact_start[0] = 0;
#pragma omp parallel for schedule(static, 4096)
  for (int t = 0; t < nt; ++t) {
    const Slot& s = slot[t];
    int piece = w.piece_start[t], m = mstart[t], c = cstart[t];
    if (s.count < 0) {
      const auto& tr = triangles[t];
      const double area = 0.5 * orient2d(nodes[tr[0]], nodes[tr[1]], nodes[tr[2]]);
      w.area[piece] = area;
      w.body[piece] = s.body;
      for (int k = 0; k < 3; ++k)
        w.contacts[c++] = {k, 0.0, 1.0};
      w.member_start[piece + 1] = m;
      w.contact_start[piece + 1] = c;
      w.water_area[t] = area;
    } else if (s.count > 0) {
      const ThreadPieces& buf = buffers[static_cast<std::size_t>(s.thread)];
      const auto& mo = moff[static_cast<std::size_t>(s.thread)];
      const auto& co = coff[static_cast<std::size_t>(s.thread)];
      double sum = 0.0;
      for (int p = s.first; p < s.first + s.count; ++p, ++piece) {
        w.area[piece] = buf.area[p];
        w.body[piece] = buf.body[p];
        m = static_cast<int>(
            std::copy(buf.members.begin() + mo[p], buf.members.begin() + mo[p + 1], w.members.begin() + m) -
            w.members.begin());
        c = static_cast<int>(
            std::copy(buf.contacts.begin() + co[p], buf.contacts.begin() + co[p + 1], w.contacts.begin() + c) -
            w.contacts.begin());
        w.member_start[piece + 1] = m;
        w.contact_start[piece + 1] = c;
        sum += buf.area[p];
      }
      w.water_area[t] = sum;
    }
  }
  return w;
}

std::vector<double> water_areas(std::span<const Vec2> nodes, std::span<const std::array<int, 3>> triangles,
                                const InputWater& water, std::span<const WaterHint> hint) {
  const int nt = static_cast<int>(triangles.size());
  std::vector<double> area(triangles.size(), 0.0);
#pragma omp parallel
  {
    std::vector<std::pair<int, double>> overlap;
    std::vector<int> query;
#pragma omp for schedule(dynamic, 256)
    for (int t = 0; t < nt; ++t) {
      const WaterHint h = hint.empty() ? WaterHint::Unknown : hint[t];
      if (h == WaterHint::AllLand) continue;
      const Vec2 a = nodes[triangles[t][0]], b = nodes[triangles[t][1]], c = nodes[triangles[t][2]];
      if (h == WaterHint::AllWater) {
        area[t] = 0.5 * orient2d(a, b, c);
        continue;
      }
      water.overlaps(a, b, c, overlap, query);
      double sum = 0.0;
      for (const auto& [tau, x] : overlap)
        sum += x;
      area[t] = sum;
    }
  }
  return area;
}

std::vector<WaterHint> water_hints(std::span<const Vec2> nodes, std::span<const std::array<int, 3>> triangles,
                                   const Coastline& coast, std::span<const std::uint8_t> which,
                                   std::span<const std::array<int, 3>> neighbours) {
  const int nt = static_cast<int>(triangles.size());
  std::vector<WaterHint> hint(triangles.size(), WaterHint::AllLand);
  // 1. Which flagged triangles a contour segment meets (exact), from a bucket grid of the segments.
  std::vector<Box2> sboxes(coast.size());
  for (std::size_t k = 0; k < coast.size(); ++k)
    sboxes[k] = segment_box(coast.segments()[k].a, coast.segments()[k].b);
  const BoxGrid sgrid(sboxes, median_cell_size(sboxes), 4 * sboxes.size() + 16);
  std::vector<std::uint8_t> crossed(triangles.size(), 0);
#pragma omp parallel
  {
    std::vector<int> cand;
#pragma omp for schedule(dynamic, 1024)
    for (int t = 0; t < nt; ++t) {
      if (!which[t]) continue;
      const auto& v = triangles[t];
      const Vec2 a = nodes[v[0]], b = nodes[v[1]], c = nodes[v[2]];
      const Box2 box = triangle_box(a, b, c);
      sgrid.query(box, cand);
      for (const int k : cand) {
        const CoastSegment& seg = coast.segments()[k];
        if (boxes_meet(box, sboxes[k]) && segment_meets_closed_triangle(seg.a, seg.b, a, b, c)) {
          crossed[t] = 1;
          break;
        }
      }
    }
  }
  // 2. The others lie wholly on one side; triangles joined by an edge that no segment meets share it, so one point
  //    test per edge-connected group of them decides the group.
  std::vector<std::array<int, 3>> own;
  if (neighbours.empty()) {
    own = triangle_neighbours(static_cast<int>(nodes.size()), triangles);
    neighbours = own;
  }
  std::vector<int> group(triangles.size(), -1), stack;
  for (int t = 0; t < nt; ++t) {
    if (!which[t] || crossed[t] || group[t] >= 0) continue;
    const auto& v = triangles[t];
    const DomainSide side = domain_side(coast, (nodes[v[0]] + nodes[v[1]] + nodes[v[2]]) / 3.0);
    const WaterHint h = side == DomainSide::Outside ? WaterHint::AllLand : WaterHint::AllWater;
    group[t] = t;
    stack.assign(1, t);
    while (!stack.empty()) {
      const int u = stack.back();
      stack.pop_back();
      hint[u] = h;
      for (const int n : neighbours[u])
        if (n >= 0 && which[n] && !crossed[n] && group[n] < 0) group[n] = t, stack.push_back(n);
    }
  }
  for (int t = 0; t < nt; ++t)
    if (which[t] && crossed[t]) hint[t] = WaterHint::Unknown;
  return hint;
}

bool pieces_touch(const WaterPieces& w, int p, int k, int q, int kq, double tolerance) {
  for (const WaterContact& a : w.contacts_of(p)) {
    if (a.edge != k) continue;
    for (const WaterContact& b : w.contacts_of(q))
      if (b.edge == kq && std::min(a.s1, b.s1) - std::max(a.s0, b.s0) > tolerance) return true;
  }
  return false;
}

bool pieces_connected_within(const InputWater& water, std::span<const int> from, std::span<const int> to, double limit,
                             WaterSearchScratch& s) {
  if (from.empty() || to.empty()) return true;
  const std::size_t n = static_cast<std::size_t>(water.size());
  if (s.dist.size() != n) {
    s.dist.assign(n, std::numeric_limits<double>::infinity());
    s.target.assign(n, 0);
    s.touched.clear();
  }
  for (const int t : to)
    s.target[t] = 1;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> pq;
  for (const int t : from) {
    if (s.dist[t] == std::numeric_limits<double>::infinity()) s.touched.push_back(t);
    s.dist[t] = 0.0;
    pq.emplace(0.0, t);
  }
  bool found = false;
  while (!pq.empty()) {
    const auto [d, t] = pq.top();
    pq.pop();
    if (d > s.dist[t]) continue;
    if (s.target[t]) {
      found = true;
      break;
    }
    for (int k = 0; k < 3; ++k) {
      const int o = water.neighbour(t, k);
      if (o < 0) continue;
      const double nd = d + distance(water.centroid(t), water.centroid(o));
      if (nd > limit || !(nd < s.dist[o])) continue;
      if (s.dist[o] == std::numeric_limits<double>::infinity()) s.touched.push_back(o);
      s.dist[o] = nd;
      pq.emplace(nd, o);
    }
  }
  for (const int t : s.touched)
    s.dist[t] = std::numeric_limits<double>::infinity();
  s.touched.clear();
  for (const int t : to)
    s.target[t] = 0;
  return found;
}

} // namespace bsgen
