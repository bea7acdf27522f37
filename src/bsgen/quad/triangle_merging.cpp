#include "bsgen/quad/triangle_merging.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "bsgen/geometry/segment_intersection.hpp"
#include "bsgen/mesh/edge_key.hpp"
#include "bsgen/metrics/quad_quality.hpp"

namespace bsgen {

namespace {

std::uint64_t pair_key(int f, int g) { return f < g ? directed_key(f, g) : directed_key(g, f); }

int face_size(const HybridFace& f) { return f[3] < 0 ? 3 : 4; }

/// Directed side → owning face, kept up to date while faces are rewritten.
class FaceIndex {
public:
  FaceIndex(std::size_t num_nodes, const std::vector<HybridFace>& faces) : faces_(faces) {
    owner_.reserve(faces.size() * 8);
    for (std::size_t f = 0; f < faces.size(); ++f) {
      const int m = face_size(faces[f]);
      for (int k = 0; k < m; ++k) {
        const int a = faces[f][k];
        if (a < 0 || a >= static_cast<int>(num_nodes))
          throw std::invalid_argument("face " + std::to_string(f) + ": node index out of range");
        for (int j = 0; j < k; ++j)
          if (faces[f][j] == a) throw std::invalid_argument("face " + std::to_string(f) + " repeats a node");
      }
      add(static_cast<int>(f));
    }
  }
  void add(int f) {
    const auto& v = faces_[f];
    const int m = face_size(v);
    for (int k = 0; k < m; ++k)
      if (!owner_.try_emplace(directed_key(v[k], v[(k + 1) % m]), f).second)
        throw std::invalid_argument("side (" + std::to_string(v[k]) + ", " + std::to_string(v[(k + 1) % m]) +
                                    ") used twice in the same direction");
  }
  void remove(int f) {
    const auto& v = faces_[f];
    const int m = face_size(v);
    for (int k = 0; k < m; ++k)
      owner_.erase(directed_key(v[k], v[(k + 1) % m]));
  }
  /// The face that has the directed side a→b, or −1.
  int owner(int a, int b) const {
    auto it = owner_.find(directed_key(a, b));
    return it == owner_.end() ? -1 : it->second;
  }

private:
  const std::vector<HybridFace>& faces_;
  std::unordered_map<std::uint64_t, int> owner_;
};

/// Index of side (a, b) in face f (f[k] == a, f[k+1] == b), or −1.
int find_side(const HybridFace& f, int a, int b) {
  const int m = face_size(f);
  for (int k = 0; k < m; ++k)
    if (f[k] == a && f[(k + 1) % m] == b) return k;
  return -1;
}

/// Where a triangle meets a face g: the triangle's side u→v is g's side v→u, at index r of g; w is its third node.
struct TriangleContact {
  int u, v, w, r;
};

/// The contact of triangle `tri` with face g across the one side they share; nullopt when they share none or more
/// than one (a valence-2 node).
std::optional<TriangleContact> triangle_contact(const std::array<int, 3>& tri, const HybridFace& g) {
  int found = -1, count = 0;
  for (int s = 0; s < 3; ++s)
    if (find_side(g, tri[(s + 1) % 3], tri[s]) >= 0) {
      found = s;
      ++count;
    }
  if (count != 1) return std::nullopt;
  const int u = tri[found], v = tri[(found + 1) % 3], w = tri[(found + 2) % 3];
  return TriangleContact{u, v, w, find_side(g, v, u)};
}

bool point_in_closed_triangle(Vec2 p, Vec2 a, Vec2 b, Vec2 c) {
  return orient2d(a, b, p) >= 0.0 && orient2d(b, c, p) >= 0.0 && orient2d(c, a, p) >= 0.0;
}

/// The outcome of walking a triangle along a dual path, not yet applied.
struct Plan {
  std::vector<std::pair<int, HybridFace>> writes; ///< face slot → new quad
  int deleted = -1;                               ///< the slot of the partner triangle, removed
  int fail_at = -1;                               ///< on failure, i: the dual edge path[i]–path[i+1] to avoid
  int nonconvex = 0;                              ///< among the new quads
  double min_eta = std::numeric_limits<double>::infinity();
  bool ok() const { return fail_at < 0; }
  bool better_than(const Plan& o) const {
    if (nonconvex != o.nonconvex) return nonconvex < o.nonconvex;
    return min_eta > o.min_eta;
  }
};

class Merger {
public:
  Merger(const std::vector<Vec2>& xy, std::vector<HybridFace>& faces)
      : xy_(xy), faces_(faces), index_(xy.size(), faces), alive_(faces.size(), 1), stamp_(faces.size(), 0),
        parent_(faces.size(), -1) {}

  MergeResult run() {
    MergeResult stats;
    for (int t = 0; t < static_cast<int>(faces_.size()); ++t) {
      if (!alive_[t] || face_size(faces_[t]) != 3) continue;
      merge_one(t, stats);
    }
    // Compact: drop the deleted slots, keep the order of the others.
    std::size_t w = 0;
    for (std::size_t f = 0; f < faces_.size(); ++f)
      if (alive_[f]) faces_[w++] = faces_[f];
    faces_.resize(w);
    return stats;
  }

private:
  Vec2 p(int v) const { return xy_[v]; }

  /// Shortest dual path (through quads) from triangle t to the nearest other triangle, avoiding `blocked` dual
  /// edges. Empty if none.
  std::vector<int> find_path(int t, const std::unordered_set<std::uint64_t>& blocked) {
    ++stamp_counter_;
    std::vector<int> queue{t};
    stamp_[t] = stamp_counter_;
    parent_[t] = -1;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const int f = queue[head];
      const auto& v = faces_[f];
      const int m = face_size(v);
      for (int k = 0; k < m; ++k) {
        const int g = index_.owner(v[(k + 1) % m], v[k]);
        if (g < 0 || stamp_[g] == stamp_counter_ || blocked.count(pair_key(f, g))) continue;
        stamp_[g] = stamp_counter_;
        parent_[g] = f;
        if (face_size(faces_[g]) == 3) {
          std::vector<int> path;
          for (int x = g; x >= 0; x = parent_[x])
            path.push_back(x);
          std::reverse(path.begin(), path.end());
          return path;
        }
        queue.push_back(g);
      }
    }
    return {};
  }

  /// Whether nodes a, b are joined by an edge once the faces path[0..upto] are replaced by `plan.writes`.
  bool edge_exists(int a, int b, const std::vector<int>& path, std::size_t upto, const Plan& plan) const {
    for (int f : {index_.owner(a, b), index_.owner(b, a)})
      if (f >= 0 && std::find(path.begin(), path.begin() + upto + 1, f) == path.begin() + upto + 1) return true;
    for (const auto& [slot, q] : plan.writes)
      for (int k = 0; k < 4; ++k)
        if ((q[k] == a && q[(k + 1) % 4] == b) || (q[k] == b && q[(k + 1) % 4] == a)) return true;
    return false;
  }

  /// Walks triangle path[0] along `path` to triangle path.back() (faces as they are now) and merges them.
  Plan simulate(const std::vector<int>& path) const {
    Plan plan;
    const std::size_t k = path.size() - 1;
    std::array<int, 3> tri{faces_[path[0]][0], faces_[path[0]][1], faces_[path[0]][2]};
    auto record = [&](int slot, const HybridFace& q) {
      const auto c = std::array<Vec2, 4>{p(q[0]), p(q[1]), p(q[2]), p(q[3])};
      plan.writes.emplace_back(slot, q);
      plan.min_eta = std::min(plan.min_eta, blossom_quality(c));
      if (!is_convex(c)) ++plan.nonconvex;
    };
    // A failed walk: the dual edge path[at]–path[at + 1] is the one to avoid.
    auto fail = [&plan](std::size_t at) {
      plan.fail_at = static_cast<int>(at);
      return plan;
    };
    for (std::size_t i = 1; i < k; ++i) {
      // The side of `tri` shared with the quad: exactly one, else the step is degenerate (a valence-2 node).
      const HybridFace& quad = faces_[path[i]];
      const auto contact = triangle_contact(tri, quad);
      if (!contact) return fail(i - 1);
      const auto [u, v, w, r] = *contact;
      const int q2 = quad[(r + 2) % 4], q3 = quad[(r + 3) % 4];
      // The pentagon: tri's boundary v→w→u, then the quad's u→q2→q3→v.
      const std::array<int, 5> P{v, w, u, q2, q3};
      if (w == q2 || w == q3) return fail(i - 1);
      // The pentagon side shared with the next face; it must stay a side of the moving triangle.
      const HybridFace& next = faces_[path[i + 1]];
      int j = -1;
      for (int c = 2; c <= 4 && j < 0; ++c)
        if (find_side(next, P[(c + 1) % 5], P[c]) >= 0) j = c;
      if (j < 0) return fail(i);
      int best_ear = -1;
      double best_eta = -1.0, best_cond = -std::numeric_limits<double>::infinity();
      for (int e : {j, (j + 1) % 5}) {
        const int a = P[(e + 4) % 5], b = P[e], c = P[(e + 1) % 5];
        if (!(orient2d(p(a), p(b), p(c)) > 0.0)) continue;
        if (point_in_closed_triangle(p(P[(e + 2) % 5]), p(a), p(b), p(c)) ||
            point_in_closed_triangle(p(P[(e + 3) % 5]), p(a), p(b), p(c)))
          continue;
        const std::array<Vec2, 4> qc{p(c), p(P[(e + 2) % 5]), p(P[(e + 3) % 5]), p(a)};
        if (!is_simple_ccw_quad(qc) || edge_exists(a, c, path, i, plan)) continue;
        const double eta = blossom_quality(qc), cond = condition_quality(qc);
        if (eta > best_eta || (eta == best_eta && cond > best_cond)) {
          best_ear = e;
          best_eta = eta;
          best_cond = cond;
        }
      }
      if (best_ear < 0) return fail(i);
      const int e = best_ear;
      record(path[i - 1], {P[(e + 1) % 5], P[(e + 2) % 5], P[(e + 3) % 5], P[(e + 4) % 5]});
      tri = {P[(e + 4) % 5], P[e], P[(e + 1) % 5]};
    }
    // Final merge with the partner triangle across their shared side.
    const HybridFace& other = faces_[path[k]];
    const auto contact = triangle_contact(tri, other);
    if (!contact) return fail(k - 1);
    const auto [u, v, w, r] = *contact;
    const int x = other[(r + 2) % 3];
    const HybridFace q{v, w, u, x};
    if (x == w || !is_simple_ccw_quad({p(q[0]), p(q[1]), p(q[2]), p(q[3])})) return fail(k - 1);
    record(path[k - 1], q);
    plan.deleted = path[k];
    return plan;
  }

  void commit(const Plan& plan) {
    for (const auto& [slot, q] : plan.writes)
      index_.remove(slot);
    index_.remove(plan.deleted);
    for (const auto& [slot, q] : plan.writes) {
      faces_[slot] = q;
      index_.add(slot);
    }
    alive_[plan.deleted] = 0;
  }

  void merge_one(int t, MergeResult& stats) {
    std::unordered_set<std::uint64_t> blocked;
    // Each failure blocks one more dual edge, so this terminates; the cap bounds the work on hopeless input.
    constexpr int kMaxAttempts = 1024;
    for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
      const auto path = find_path(t, blocked);
      if (path.empty()) break;
      auto reversed = path;
      std::reverse(reversed.begin(), reversed.end());
      const Plan fwd = simulate(path);
      const Plan bwd = simulate(reversed);
      if (fwd.ok() || bwd.ok()) {
        const bool use_bwd = bwd.ok() && (!fwd.ok() || bwd.better_than(fwd));
        commit(use_bwd ? bwd : fwd);
        ++stats.pairs;
        stats.steps += static_cast<int>(path.size()) - 2;
        if (use_bwd) ++stats.reversed;
        return;
      }
      ++stats.retries;
      blocked.insert(pair_key(path[fwd.fail_at], path[fwd.fail_at + 1]));
      const std::size_t rb = reversed.size() - 2 - static_cast<std::size_t>(bwd.fail_at);
      blocked.insert(pair_key(path[rb], path[rb + 1]));
    }
    throw QuadConversionError("triangle merging: triangle " + std::to_string(t) + " (nodes " +
                              std::to_string(faces_[t][0]) + ", " + std::to_string(faces_[t][1]) + ", " +
                              std::to_string(faces_[t][2]) + ", near x " + std::to_string(p(faces_[t][0]).x) + " y " +
                              std::to_string(p(faces_[t][0]).y) +
                              ") has no partner triangle it can be walked to (odd component or blocked paths)");
  }

  const std::vector<Vec2>& xy_;
  std::vector<HybridFace>& faces_;
  FaceIndex index_;
  std::vector<char> alive_;
  std::vector<int> stamp_;
  std::vector<int> parent_;
  int stamp_counter_ = 0;
};

// ---- non-convex repair -------------------------------------------------------------------------------------------

/// O'Rourke's in-cone test: the segment from polygon vertex i towards point b starts inside the (CCW) polygon.
bool in_cone(Vec2 prev, Vec2 a, Vec2 next, Vec2 b) {
  if (orient2d(a, next, prev) >= 0.0) // convex (or flat) corner at a
    return orient2d(a, b, prev) > 0.0 && orient2d(b, a, next) > 0.0;
  return !(orient2d(a, b, next) >= 0.0 && orient2d(b, a, prev) >= 0.0);
}

} // namespace

MergeResult merge_triangles(const std::vector<Vec2>& xy, std::vector<HybridFace>& faces) {
  Merger merger(xy, faces);
  return merger.run();
}

int improve_nonconvex_quads(const std::vector<Vec2>& xy, std::vector<HybridFace>& faces, int max_passes) {
  FaceIndex index(xy.size(), faces);
  auto corners = [&](const HybridFace& q) { return std::array<Vec2, 4>{xy[q[0]], xy[q[1]], xy[q[2]], xy[q[3]]}; };
  auto score = [&](const HybridFace& a, const HybridFace& b) {
    const auto ca = corners(a), cb = corners(b);
    return std::pair<int, double>{int(is_convex(ca)) + int(is_convex(cb)),
                                  std::min(blossom_quality(ca), blossom_quality(cb))};
  };
  int changes = 0;
  for (int pass = 0; pass < max_passes; ++pass) {
    int changed_this_pass = 0;
    for (int q = 0; q < static_cast<int>(faces.size()); ++q) {
      if (is_convex(corners(faces[q]))) continue;
      for (int k = 0; k < 4; ++k) {
        const HybridFace Q = faces[q];
        const int a = Q[k], b = Q[(k + 1) % 4];
        const int r = index.owner(b, a);
        if (r < 0) continue;
        const HybridFace R = faces[r];
        const int m = find_side(R, b, a);
        // Hexagon CCW: Q from b round to a, then R from a round to b.
        const std::array<int, 6> H{b, Q[(k + 2) % 4], Q[(k + 3) % 4], a, R[(m + 2) % 4], R[(m + 3) % 4]};
        bool distinct = true;
        for (int i = 0; i < 6; ++i)
          for (int j = 0; j < i; ++j)
            if (H[i] == H[j]) distinct = false;
        if (!distinct) continue;
        auto best = score(Q, R);
        int best_i = -1;
        for (int i : {1, 2}) {
          const int d0 = H[i], d1 = H[i + 3];
          if (index.owner(d0, d1) >= 0 || index.owner(d1, d0) >= 0) continue;
          const Vec2 P0 = xy[d0], P1 = xy[d1];
          if (!in_cone(xy[H[i - 1]], P0, xy[H[i + 1]], P1) || !in_cone(xy[H[i + 2]], P1, xy[H[(i + 4) % 6]], P0))
            continue;
          if (segments_touch(P0, P1, xy[H[i + 1]], xy[H[i + 2]]) ||
              segments_touch(P0, P1, xy[H[(i + 4) % 6]], xy[H[(i + 5) % 6]]))
            continue;
          const HybridFace A{H[i], H[i + 1], H[i + 2], H[i + 3]};
          const HybridFace B{H[i + 3], H[(i + 4) % 6], H[(i + 5) % 6], H[i]};
          if (!is_simple_ccw_quad(corners(A)) || !is_simple_ccw_quad(corners(B))) continue;
          const auto s = score(A, B);
          if (s.first > best.first || (s.first == best.first && s.second > best.second + 1e-12)) {
            best = s;
            best_i = i;
          }
        }
        if (best_i < 0) continue;
        const int i = best_i;
        index.remove(q);
        index.remove(r);
        faces[q] = {H[i], H[i + 1], H[i + 2], H[i + 3]};
        faces[r] = {H[i + 3], H[(i + 4) % 6], H[(i + 5) % 6], H[i]};
        index.add(q);
        index.add(r);
        ++changed_this_pass;
        if (is_convex(corners(faces[q]))) break;
      }
    }
    changes += changed_this_pass;
    if (changed_this_pass == 0) break;
  }
  return changes;
}

} // namespace bsgen
