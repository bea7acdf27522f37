#include "bsgen/mesh/validate.hpp"

#include "bsgen/core/union_find.hpp"
#include "bsgen/geometry/projection.hpp"
#include "bsgen/mesh/edge_key.hpp"
#include "bsgen/mesh/topology.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include <fmt/format.h>

namespace bsgen {

namespace {

std::size_t line_at(const std::vector<std::size_t>& lines, std::size_t i) { return i < lines.size() ? lines[i] : 0; }

std::size_t segment_line(const SourceLines& lines, std::size_t s, std::size_t j) {
  return s < lines.segment.size() ? line_at(lines.segment[s], j) : 0;
}

/// "line 12" when the line is known, else "#k" (1-based entity number), for messages naming a second entity.
std::string where(std::size_t line, std::size_t index, const char* what) {
  if (line > 0) return std::string(what) + " on line " + std::to_string(line);
  return std::string(what) + " #" + std::to_string(index + 1);
}

/// validate_mesh's checks and repairs, in its order, on one mesh; each check throws InputError at the first problem.
/// The node count `nn_` is the one read until the unused nodes are removed at the end.
class MeshValidation {
public:
  MeshValidation(OceanMesh& mesh, const std::string& file, SourceLines& lines, Diagnostics& diag)
      : mesh_(mesh), file_(file), lines_(lines), diag_(diag), nn_(mesh.xy.size()), tris_(mesh.triangles) {}

  void run() {
    check_sizes_and_values();
    check_element_nodes();
    check_distinct_nodes();
    continue_across_seam();
    orient_triangles();
    check_segment_nodes();
    UnionFind corners(3 * tris_.size());
    std::vector<std::uint64_t> boundary_keys = check_edges(corners);
    check_fans(corners);
    check_segment_edges(std::move(boundary_keys));
    note_dry_nodes();
    remove_unused_nodes();
  }

private:
  std::size_t node_line(std::size_t i) const { return line_at(lines_.node, i); }
  std::size_t elem_line(std::size_t t) const { return line_at(lines_.element, t); }

  /// Array sizes, and finite values (the readers normally reject these while parsing; other producers may not).
  void check_sizes_and_values() const {
    const std::size_t nn = nn_;
    if (!mesh_.depth.empty() && mesh_.depth.size() != nn)
      throw InputError(
          file_, 0, "mesh has " + std::to_string(nn) + " nodes but " + std::to_string(mesh_.depth.size()) + " depths");
    if (nn > static_cast<std::size_t>(INT32_MAX) / 2 || tris_.size() > static_cast<std::size_t>(INT32_MAX) / 4)
      throw InputError(file_, 0, "mesh too large");
    for (std::size_t i = 0; i < nn; ++i) {
      if (!is_finite(mesh_.xy[i])) throw InputError(file_, node_line(i), "node coordinate is not a finite number");
      if (!mesh_.depth.empty() && !std::isfinite(mesh_.depth[i]))
        throw InputError(file_, node_line(i), "node depth is not a finite number");
    }
    if (tris_.empty()) throw InputError(file_, 0, "mesh has no triangles");
  }

  /// Element node indices in range and distinct; marks the used nodes.
  void check_element_nodes() {
    const std::size_t nn = nn_;
    used_.assign(nn, 0);
    for (std::size_t t = 0; t < tris_.size(); ++t) {
      const auto& tr = tris_[t];
      for (int k = 0; k < 3; ++k)
        if (tr[k] < 0 || static_cast<std::size_t>(tr[k]) >= nn)
          throw InputError(file_, elem_line(t),
                           "element node index " + std::to_string(tr[k] + 1) + " out of range (mesh has " +
                               std::to_string(nn) + " nodes)");
      if (tr[0] == tr[1] || tr[1] == tr[2] || tr[0] == tr[2])
        throw InputError(file_, elem_line(t), "element repeats a node (degenerate triangle)");
      used_[tr[0]] = used_[tr[1]] = used_[tr[2]] = 1;
    }
  }

  /// Coinciding used nodes: sort by coordinates, compare neighbours.
  void check_distinct_nodes() const {
    struct Key {
      double x, y;
      int i;
      bool operator<(const Key& o) const { return x != o.x ? x < o.x : (y != o.y ? y < o.y : i < o.i); }
    };
    std::vector<Key> order;
    order.reserve(nn_);
    for (std::size_t i = 0; i < nn_; ++i)
      if (used_[i]) order.push_back({mesh_.xy[i].x, mesh_.xy[i].y, static_cast<int>(i)});
    std::sort(order.begin(), order.end());
    for (std::size_t k = 1; k < order.size(); ++k)
      if (order[k].x == order[k - 1].x && order[k].y == order[k - 1].y) {
        const int first = std::min(order[k].i, order[k - 1].i), second = std::max(order[k].i, order[k - 1].i);
        throw InputError(file_, node_line(second),
                         "duplicate node coordinates: same position as " + where(node_line(first), first, "node"));
      }
  }

  /// A lon/lat mesh across the seam of its longitude convention (the 180° meridian, or Greenwich in 0…360) is
  /// continued across it, so that the area test sees a triangle with nodes at 179.9 and −179.9 as small, not as a
  /// band round the globe. Everything after the reader then sees a continuous domain; crs.projection.lon_wrap_min
  /// tells the writers the file's convention.
  void continue_across_seam() {
    const LongitudeUnwrap unwrap = unwrap_longitudes(mesh_.xy, tris_);
    if (unwrap.wraps_globe)
      throw InputError(file_, 0,
                       "the mesh wraps all the way round the globe in longitude (a global or periodic domain, or one "
                       "round a pole): not supported; cut it open or project it to metres");
    if (!unwrap.crosses_seam) return;
    for (std::size_t i = 0; i < nn_; ++i)
      mesh_.xy[i].x = unwrap.lon[i];
    mesh_.crs.projection.lon_wrap_min = unwrap.convention_min;
    diag_.record({Finding::Level::Note, "coordinates.crosses_seam", file_, 0,
                  unwrap.convention_min < 0 ? "longitudes cross the 180° meridian"
                                            : "longitudes (0…360) cross the Greenwich meridian",
                  "read continued across it (x ± 360); outputs return to the file's convention"});
  }

  /// Area and orientation: negligible area (relative to the longest edge, so unit-free) is an error, clockwise
  /// triangles are reoriented.
  void orient_triangles() {
    FindingGroup flipped(diag_, file_, "mesh.clockwise_element", "reoriented to counter-clockwise");
    for (std::size_t t = 0; t < tris_.size(); ++t) {
      auto& tr = tris_[t];
      const Vec2 a = mesh_.xy[tr[0]], b = mesh_.xy[tr[1]], c = mesh_.xy[tr[2]];
      const double area2 = orient2d(a, b, c);
      const double l2max = std::max({norm2(b - a), norm2(c - b), norm2(a - c)});
      if (!(std::abs(area2) > 1e-12 * l2max))
        throw InputError(file_, elem_line(t), "degenerate triangle: zero or negligible area (collinear nodes)");
      if (area2 < 0) {
        std::swap(tr[1], tr[2]);
        flipped.add(elem_line(t), "clockwise element " + std::to_string(t + 1));
      }
    }
    flipped.flush();
  }

  /// Segment nodes exist and lie on triangles.
  void check_segment_nodes() const {
    const std::size_t nn = nn_;
    for (std::size_t s = 0; s < mesh_.segments.size(); ++s) {
      const auto& seg = mesh_.segments[s];
      auto check = [&](int v, std::size_t j, const char* what) {
        if (v < 0 || static_cast<std::size_t>(v) >= nn)
          throw InputError(file_, segment_line(lines_, s, j),
                           std::string("boundary segment ") + std::to_string(s + 1) + " names a missing " + what +
                               " (index " + std::to_string(v + 1) + ", mesh has " + std::to_string(nn) + " nodes)");
        if (!used_[v])
          throw InputError(file_, segment_line(lines_, s, j),
                           std::string("boundary segment ") + std::to_string(s + 1) + " names a " + what +
                               " that is in no triangle");
      };
      for (std::size_t j = 0; j < seg.nodes.size(); ++j)
        check(seg.nodes[j], j, "node");
      for (std::size_t j = 0; j < seg.paired.size(); ++j)
        check(seg.paired[j], j, "paired node");
    }
  }

  /// Edge manifoldness and consistent orientation; joins in `corners` the corners of two triangles at each end node
  /// of their shared edge. Returns the keys of the boundary edges (unsorted).
  std::vector<std::uint64_t> check_edges(UnionFind& corners) const {
    const EdgeGroups groups = group_edges(tris_, nn_);
    const std::size_t ng = groups.start.size() - 1;
    std::vector<std::uint64_t> boundary_keys;
    for (std::size_t g = 0; g < ng; ++g) {
      const int b = groups.start[g], e = groups.start[g + 1];
      const int h0 = groups.half[b].h;
      const auto& t0 = tris_[h0 / 3];
      const int a0 = t0[h0 % 3], b0 = t0[(h0 % 3 + 1) % 3];
      if (e - b == 1) {
        boundary_keys.push_back(undirected_key(a0, b0));
        continue;
      }
      if (e - b > 2) {
        int third = groups.half[b + 2].h;
        for (int k = b; k < e; ++k)
          third = std::max(third, groups.half[k].h);
        throw InputError(file_, elem_line(third / 3),
                         "non-manifold edge: the edge between nodes " + std::to_string(a0 + 1) + " and " +
                             std::to_string(b0 + 1) + " is shared by " + std::to_string(e - b) + " triangles");
      }
      const int h1 = groups.half[b + 1].h;
      const auto& t1 = tris_[h1 / 3];
      const int a1 = t1[h1 % 3];
      if (a1 == a0)
        throw InputError(file_, elem_line(h1 / 3),
                         "overlapping triangles: this triangle and " + where(elem_line(h0 / 3), h0 / 3, "the element") +
                             " use the edge between nodes " + std::to_string(a0 + 1) + " and " +
                             std::to_string(b0 + 1) + " in the same direction");
      // Corners of the two triangles at each shared end node belong to the same fan around that node.
      corners.unite(h0 / 3 * 3 + h0 % 3, h1 / 3 * 3 + (h1 % 3 + 1) % 3); // node a0
      corners.unite(h0 / 3 * 3 + (h0 % 3 + 1) % 3, h1 / 3 * 3 + h1 % 3); // node b0
    }
    return boundary_keys;
  }

  /// Vertex manifoldness: all triangles around a node must form one fan (one set of `corners`).
  void check_fans(UnionFind& corners) const {
    std::vector<int> fan(nn_, -1);
    for (std::size_t c = 0; c < 3 * tris_.size(); ++c) {
      const int v = tris_[c / 3][c % 3];
      const int r = corners.find(static_cast<int>(c));
      if (fan[v] < 0) {
        fan[v] = r;
      } else if (fan[v] != r) {
        throw InputError(file_, node_line(v),
                         "non-manifold (bow-tie) vertex: the triangles around node " + std::to_string(v + 1) +
                             " form more than one fan (see " + where(elem_line(c / 3), c / 3, "element") + ")");
      }
    }
  }

  /// Consecutive segment nodes span boundary edges (of `boundary_keys`).
  void check_segment_edges(std::vector<std::uint64_t> boundary_keys) const {
    std::sort(boundary_keys.begin(), boundary_keys.end());
    auto is_boundary_edge = [&](int a, int b) {
      return std::binary_search(boundary_keys.begin(), boundary_keys.end(), undirected_key(a, b));
    };
    for (std::size_t s = 0; s < mesh_.segments.size(); ++s) {
      const auto& nodes = mesh_.segments[s].nodes;
      const std::size_t n = nodes.size();
      const std::size_t edges = (mesh_.segments[s].closed && n > 2) ? n : (n > 0 ? n - 1 : 0);
      for (std::size_t j = 0; j < edges; ++j) {
        const int a = nodes[j], b = nodes[(j + 1) % n];
        if (!is_boundary_edge(a, b))
          throw InputError(file_, segment_line(lines_, s, (j + 1) % n),
                           "boundary segment " + std::to_string(s + 1) + ": nodes " + std::to_string(a + 1) + " and " +
                               std::to_string(b + 1) + " do not span a boundary edge of the mesh");
      }
    }
  }

  /// Overland nodes (wetting-and-drying meshes): kept as they are, reported.
  void note_dry_nodes() const {
    if (mesh_.depth.empty()) return;
    FindingGroup dry(diag_, file_, "mesh.negative_depth", "kept as it is (dry land above the datum)",
                     Finding::Level::Note);
    for (std::size_t i = 0; i < nn_; ++i)
      if (used_[i] && mesh_.depth[i] < 0.0)
        dry.add(node_line(i), fmt::format("node {} has negative depth {} m (above the datum: an overland node of a "
                                          "wetting-and-drying mesh)",
                                          i + 1, mesh_.depth[i]));
    dry.flush();
  }

  /// Removes unused nodes, renumbering everything that refers to nodes.
  void remove_unused_nodes() {
    const std::size_t nn = nn_;
    const std::size_t nused = static_cast<std::size_t>(std::count(used_.begin(), used_.end(), 1));
    if (nused >= nn) return;
    FindingGroup unused(diag_, file_, "mesh.unused_node", "removed; nodes renumbered");
    for (std::size_t i = 0; i < nn; ++i)
      if (!used_[i]) unused.add(node_line(i), "node " + std::to_string(i + 1) + " is used by no element");
    unused.flush();
    std::vector<int> remap(nn, -1);
    int next = 0;
    for (std::size_t i = 0; i < nn; ++i) {
      if (!used_[i]) continue;
      remap[i] = next;
      mesh_.xy[next] = mesh_.xy[i];
      if (!mesh_.depth.empty()) mesh_.depth[next] = mesh_.depth[i];
      if (i < lines_.node.size()) lines_.node[next] = lines_.node[i];
      ++next;
    }
    mesh_.xy.resize(nused);
    if (!mesh_.depth.empty()) mesh_.depth.resize(nused);
    if (lines_.node.size() > nused) lines_.node.resize(std::min(lines_.node.size(), nused));
    for (auto& tr : tris_)
      for (int& v : tr)
        v = remap[v];
    for (auto& seg : mesh_.segments) {
      for (int& v : seg.nodes)
        v = remap[v];
      for (int& v : seg.paired)
        v = remap[v];
    }
  }

  OceanMesh& mesh_;
  const std::string& file_;
  SourceLines& lines_;
  Diagnostics& diag_;
  const std::size_t nn_;
  std::vector<std::array<int, 3>>& tris_;
  std::vector<char> used_; ///< per node: in some triangle
};

} // namespace

void validate_mesh(OceanMesh& mesh, const std::string& file, SourceLines& lines, Diagnostics& diag) {
  MeshValidation(mesh, file, lines, diag).run();
}

} // namespace bsgen
