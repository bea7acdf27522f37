#include "bsgen/quad/parity_split.hpp"

#include <string>
#include <unordered_set>
#include <vector>

#include "bsgen/mesh/topology.hpp"
#include "bsgen/quad/triangle_merging.hpp"

namespace bsgen {

namespace {

/// Inserts node m between consecutive nodes a and b (either order, including the closing pair of a closed segment).
void insert_into_segment(BoundarySegment& seg, int a, int b, int m) {
  const std::size_t n = seg.nodes.size();
  auto insert_at = [&](std::size_t pos, std::size_t left, std::size_t right) {
    seg.nodes.insert(seg.nodes.begin() + static_cast<std::ptrdiff_t>(pos), m);
    if (seg.extra_stride > 0 && seg.extra.size() == n * static_cast<std::size_t>(seg.extra_stride)) {
      const std::size_t st = static_cast<std::size_t>(seg.extra_stride);
      std::vector<double> mid(st);
      for (std::size_t c = 0; c < st; ++c)
        mid[c] = 0.5 * (seg.extra[left * st + c] + seg.extra[right * st + c]);
      seg.extra.insert(seg.extra.begin() + static_cast<std::ptrdiff_t>(pos * st), mid.begin(), mid.end());
    }
  };
  for (std::size_t i = 0; i + 1 < n; ++i)
    if ((seg.nodes[i] == a && seg.nodes[i + 1] == b) || (seg.nodes[i] == b && seg.nodes[i + 1] == a)) {
      insert_at(i + 1, i, i + 1);
      return;
    }
  if (seg.closed && n > 2 &&
      ((seg.nodes[n - 1] == a && seg.nodes[0] == b) || (seg.nodes[n - 1] == b && seg.nodes[0] == a)))
    insert_at(n, n - 1, 0);
}

} // namespace

int split_for_even_parity(OceanMesh& mesh, const RelativeLength& rel_len) {
  const auto comps = connected_components(mesh);
  std::vector<int> count(comps.count, 0);
  for (int c : comps.of_triangle)
    ++count[c];
  std::vector<char> odd(comps.count, 0);
  bool any = false;
  for (int c = 0; c < comps.count; ++c)
    if (count[c] % 2) odd[c] = any = 1;
  if (!any) return 0;

  const auto edges = boundary_edges(mesh);
  // Edges any internal-barrier segment lists (its node lines pair with the other side, which a split cannot follow).
  std::unordered_set<std::uint64_t> barrier;
  for (const auto& seg : mesh.segments)
    if (!seg.paired.empty())
      for (std::size_t i = 0; i < seg.nodes.size(); ++i) {
        if (i + 1 < seg.nodes.size()) barrier.insert(edge_key(seg.nodes[i], seg.nodes[i + 1]));
        if (seg.closed && i + 1 == seg.nodes.size() && i >= 2) barrier.insert(edge_key(seg.nodes[i], seg.nodes[0]));
      }
  // Best boundary edge per odd component.
  std::vector<int> best(comps.count, -1);
  std::vector<double> best_len(comps.count, -1.0);
  for (int i = 0; i < static_cast<int>(edges.size()); ++i) {
    const auto& e = edges[i];
    const int c = comps.of_triangle[e.triangle];
    if (!odd[c]) continue;
    if (barrier.count(edge_key(e.a, e.b))) continue;
    const Vec2 pa = mesh.xy[e.a], pb = mesh.xy[e.b];
    const double len = rel_len ? rel_len(pa, pb) : distance(pa, pb);
    if (len > best_len[c]) {
      best_len[c] = len;
      best[c] = i;
    }
  }
  int splits = 0;
  for (int c = 0; c < comps.count; ++c) {
    if (!odd[c]) continue;
    if (best[c] < 0)
      throw QuadConversionError("component " + std::to_string(c) + " has an odd number of triangles (" +
                                std::to_string(count[c]) + ") and no boundary edge that may be split");
    const auto& e = edges[best[c]];
    const int m = static_cast<int>(mesh.xy.size());
    mesh.xy.push_back(midpoint(mesh.xy[e.a], mesh.xy[e.b]));
    mesh.depth.push_back(0.5 * (mesh.depth[e.a] + mesh.depth[e.b]));
    auto& tri = mesh.triangles[e.triangle];
    int k = 0;
    while (!(tri[k] == e.a && tri[(k + 1) % 3] == e.b))
      ++k;
    const int apex = tri[(k + 2) % 3];
    const std::array<int, 3> second{m, e.b, apex};
    tri = {e.a, m, apex};
    mesh.triangles.push_back(second);
    for (auto& seg : mesh.segments)
      insert_into_segment(seg, e.a, e.b, m);
    ++splits;
  }
  return splits;
}

} // namespace bsgen
