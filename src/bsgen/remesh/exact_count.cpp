#include "bsgen/remesh/exact_count.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <queue>
#include <string>
#include <vector>

#include "bsgen/core/error.hpp"
#include "bsgen/remesh/edge_split.hpp"
#include "bsgen/simplify/boundary_crossing.hpp"

namespace bsgen {

using OpenMesh::EdgeHandle;
using OpenMesh::VertexHandle;

namespace {

struct Entry {
  double r;
  int edge;
  std::uint32_t version;
};
// Min-heap order (shortest first, ties by edge index) and max-heap order (longest first, ties by edge index).
struct ShorterFirst {
  bool operator()(const Entry& a, const Entry& b) const { return a.r != b.r ? a.r > b.r : a.edge > b.edge; }
};
struct LongerFirst {
  bool operator()(const Entry& a, const Entry& b) const { return a.r != b.r ? a.r < b.r : a.edge > b.edge; }
};

// Lazy priority queues of edges, one for interior and one for boundary edges: re-pushing an edge bumps its
// version, which makes every older entry stale.
template <class Order> class EdgeQueues {
public:
  EdgeQueues(const HalfedgeMesh& hm, const ScalarGrid& size, int samples) : hm_(hm), size_(size), samples_(samples) {}

  // Re-ranks `e`; it is queued only when `accept(r)`.
  template <class Accept> void push(EdgeHandle e, Accept accept) {
    const auto& m = hm_.mesh;
    if (static_cast<std::size_t>(e.idx()) >= version_.size()) version_.resize(m.n_edges() + 64, 0);
    const std::uint32_t v = ++version_[e.idx()];
    if (m.status(e).deleted()) return;
    const double r = relative_edge_length(hm_, size_, e, samples_);
    if (!std::isfinite(r) || !accept(r)) return;
    (m.is_boundary(e) ? boundary_ : interior_).push({r, e.idx(), v});
  }
  // The first live entry of a queue for which `ok(edge)` holds; entries failing it are discarded (their edge comes
  // back when its neighbourhood changes and it is pushed again).
  template <class Ok> const Entry* top(bool boundary, Ok ok) {
    auto& q = boundary ? boundary_ : interior_;
    while (!q.empty()) {
      const Entry& t = q.top();
      if (t.version == version_[t.edge] && !hm_.mesh.status(EdgeHandle(t.edge)).deleted() &&
          hm_.mesh.is_boundary(EdgeHandle(t.edge)) == boundary && ok(EdgeHandle(t.edge)))
        return &t;
      q.pop();
    }
    return nullptr;
  }
  void pop(bool boundary) { (boundary ? boundary_ : interior_).pop(); }

private:
  const HalfedgeMesh& hm_;
  const ScalarGrid& size_;
  int samples_;
  std::vector<std::uint32_t> version_;
  std::priority_queue<Entry, std::vector<Entry>, Order> interior_, boundary_;
};

void check_samples(int samples) {
  if (samples < 1) throw OptionError("remeshing: size samples per edge must be >= 1");
}

// Collapses as collapse_short_edges, at most `max_ops` of them.
// Longest relative length of the edges the survivor of `plan` gets.
double longest_new_edge(const HalfedgeMesh& hm, const ScalarGrid& size, const CollapsePlan& plan, int samples) {
  const auto& m = hm.mesh;
  const VertexHandle a = m.from_vertex_handle(plan.halfedge), b = m.to_vertex_handle(plan.halfedge);
  double worst = 0.0;
  for (VertexHandle v : {a, b})
    for (auto u : m.vv_range(v)) {
      if (u == a || u == b) continue;
      const Vec2 p = hm.point(u);
      const double len = distance(p, plan.position);
      if (len == 0.0) continue;
      const double hbar = size.mean_along(p, plan.position, samples);
      worst = std::max(worst, hbar > 0.0 ? len / hbar : INFINITY);
    }
  return worst;
}

std::size_t collapse_impl(HalfedgeMesh& hm, const ScalarGrid& size, double threshold, const CollapseRules& rules,
                          std::size_t budget, std::size_t max_ops, int samples,
                          double max_new_length = std::numeric_limits<double>::infinity()) {
  check_samples(samples);
  auto& m = hm.mesh;
  EdgeQueues<ShorterFirst> queues(hm, size, samples);
  BoundaryEdgeGrid bgrid;
  bgrid.rebuild(hm);
  auto below = [&](double r) { return r < threshold; };
  for (auto e : m.edges())
    queues.push(e, below);
  std::size_t done = 0;
  CollapsePlan plan_i, plan_b;
  while (budget > 0 && done < max_ops) {
    const Entry* ti = budget >= 2 ? queues.top(false,
                                               [&](EdgeHandle e) {
                                                 plan_i = plan_collapse(hm, e, rules);
                                                 return plan_i.valid() && !collapse_folds(hm, plan_i, bgrid) &&
                                                        (std::isinf(max_new_length) ||
                                                         longest_new_edge(hm, size, plan_i, samples) <= max_new_length);
                                               })
                                  : nullptr;
    const Entry* tb = queues.top(true, [&](EdgeHandle e) {
      plan_b = plan_collapse(hm, e, rules);
      return plan_b.valid() && !collapse_folds(hm, plan_b, bgrid) &&
             (std::isinf(max_new_length) || longest_new_edge(hm, size, plan_b, samples) <= max_new_length);
    });
    if (!ti && !tb) break;
    const bool boundary = !ti || (tb && (tb->r < ti->r || (tb->r == ti->r && tb->edge < ti->edge)));
    const CollapsePlan plan = boundary ? plan_b : plan_i;
    queues.pop(boundary);
    const VertexHandle s = apply_collapse(hm, plan);
    bgrid.note_vertex(hm, s);
    budget -= boundary ? 1 : 2;
    ++done;
    // Lengths, fan qualities and link conditions change in the survivor's 2-ring of edges.
    for (auto e : m.ve_range(s))
      queues.push(e, below);
    for (auto u : m.vv_range(s))
      for (auto e : m.ve_range(u))
        queues.push(e, below);
  }
  m.garbage_collection();
  return done;
}

// Splits as split_longest_edges, at most `max_ops` of them.
std::size_t split_impl(HalfedgeMesh& hm, const ScalarGrid& size, std::size_t need, std::size_t max_ops, int samples) {
  check_samples(samples);
  auto& m = hm.mesh;
  EdgeQueues<LongerFirst> queues(hm, size, samples);
  auto any = [](double) { return true; };
  auto splittable = [&](EdgeHandle e) { return can_split_edge(hm, e); };
  for (auto e : m.edges())
    queues.push(e, any);
  std::size_t done = 0;
  while (need > 0 && done < max_ops) {
    const Entry* ti = need >= 2 ? queues.top(false, splittable) : nullptr;
    const Entry* tb = queues.top(true, splittable);
    if (!ti && !tb) break;
    const bool boundary = !ti || (tb && (tb->r > ti->r || (tb->r == ti->r && tb->edge < ti->edge)));
    const EdgeHandle e((boundary ? tb : ti)->edge);
    queues.pop(boundary);
    const VertexHandle v = split_edge_midpoint(hm, e);
    need -= boundary ? 1 : 2;
    ++done;
    for (auto ee : m.ve_range(v))
      queues.push(ee, any);
  }
  return done;
}

} // namespace

std::size_t live_faces(const HalfedgeMesh& hm) {
  std::size_t n = 0;
  for (auto f : hm.mesh.faces())
    n += hm.mesh.status(f).deleted() ? 0 : 1;
  return n;
}

std::size_t collapse_short_edges(HalfedgeMesh& hm, const ScalarGrid& size, double threshold, const CollapseRules& rules,
                                 std::size_t max_removed_faces, int samples, double max_new_length) {
  return collapse_impl(hm, size, threshold, rules, max_removed_faces, std::numeric_limits<std::size_t>::max(), samples,
                       max_new_length);
}

std::size_t split_longest_edges(HalfedgeMesh& hm, const ScalarGrid& size, std::size_t added_faces, int samples) {
  return split_impl(hm, size, added_faces, std::numeric_limits<std::size_t>::max(), samples);
}

ExactCountResult force_face_count(HalfedgeMesh& hm, const ScalarGrid& size, std::size_t target_faces,
                                 const CollapseRules& rules, int samples) {
  if (target_faces < 1) throw OptionError("remeshing: the target face count must be >= 1");
  check_samples(samples);
  hm.mesh.garbage_collection();
  ExactCountResult st;
  const double inf = std::numeric_limits<double>::infinity();
  // Each round either reaches the target or leaves the count one off after a fallback; two fallbacks in a row
  // mean the last triangle can be neither added nor removed on the boundary.
  for (int round = 0; round < 6; ++round) {
    const std::size_t f = live_faces(hm);
    if (f == target_faces) return st;
    if (f < target_faces) {
      st.splits += split_longest_edges(hm, size, target_faces - f, samples);
      const std::size_t g = live_faces(hm);
      if (g == target_faces) return st;
      if (g + 1 == target_faces && st.parity_fallbacks < 2) {
        // No splittable boundary edge for the last triangle: one interior split, then remove one on the boundary.
        if (split_impl(hm, size, 2, 1, samples) == 1) {
          ++st.splits;
          ++st.parity_fallbacks;
          continue;
        }
      }
      throw FeasibilityError("remeshing: cannot add triangles beyond " + std::to_string(g) + " (target " +
                                 std::to_string(target_faces) + "; nearest feasible: " + std::to_string(g) + ")",
                             g);
    }
    st.collapses += collapse_short_edges(hm, size, inf, rules, f - target_faces, samples);
    const std::size_t g = live_faces(hm);
    if (g == target_faces) return st;
    if (g == target_faces + 1 && st.parity_fallbacks < 2) {
      // No legal boundary collapse for the last triangle: one interior collapse (−2), then a boundary split (+1).
      if (collapse_impl(hm, size, inf, rules, 2, 1, samples) == 1) {
        ++st.collapses;
        ++st.parity_fallbacks;
        continue;
      }
    }
    throw FeasibilityError("remeshing: cannot reduce to " + std::to_string(target_faces) +
                               " triangles: no legal collapse is left at " + std::to_string(g) +
                               " (nearest feasible: " + std::to_string(g) + ")",
                           static_cast<long long>(g));
  }
  const std::size_t f = live_faces(hm);
  if (f != target_faces)
    throw FeasibilityError("remeshing: the face count alternates around " + std::to_string(target_faces) +
                               " (nearest feasible: " + std::to_string(f) + ")",
                           static_cast<long long>(f));
  return st;
}

} // namespace bsgen
