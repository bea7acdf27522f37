#include "bsgen/mesh/segment_repair.hpp"

#include <algorithm>
#include <unordered_map>
#include <unordered_set>

#include "bsgen/mesh/edge_key.hpp"

#include "bsgen/mesh/topology.hpp"

namespace bsgen {

namespace {

std::size_t line_of(const SourceLines& lines, std::size_t s, std::size_t j) {
  return s < lines.segment.size() && j < lines.segment[s].size() ? lines.segment[s][j] : 0;
}

/// "land boundary segment 3 (IBTYPE 20)": numbered within its section of the file, as the reader's own messages are.
std::string segment_name(const OceanMesh& mesh, std::size_t s) {
  const BoundarySegment& seg = mesh.segments[s];
  std::size_t k = 1;
  for (std::size_t i = 0; i < s; ++i)
    k += mesh.segments[i].source == seg.source;
  switch (seg.source) {
  case SegmentSource::OpenList: return "open boundary segment " + std::to_string(k);
  case SegmentSource::LandList:
    return "land boundary segment " + std::to_string(k) + " (IBTYPE " + std::to_string(seg.code) + ")";
  case SegmentSource::GenericList: return "generic boundary segment " + std::to_string(k);
  default: return "boundary segment " + std::to_string(s + 1);
  }
}

/// Keeps the rows of `seg` (and of its lines) where keep[j] is set.
void keep_rows(BoundarySegment& seg, std::vector<std::size_t>* seg_lines, const std::vector<char>& keep) {
  const std::size_t n = seg.nodes.size();
  const std::size_t stride = seg.extra_stride > 0 ? static_cast<std::size_t>(seg.extra_stride) : 0;
  const bool has_paired = seg.paired.size() == n;
  const bool has_extra = stride > 0 && seg.extra.size() == n * stride;
  const bool has_lines = seg_lines && seg_lines->size() == n;
  std::size_t out = 0;
  for (std::size_t j = 0; j < n; ++j) {
    if (!keep[j]) continue;
    seg.nodes[out] = seg.nodes[j];
    if (has_paired) seg.paired[out] = seg.paired[j];
    if (has_extra) std::copy_n(seg.extra.begin() + j * stride, stride, seg.extra.begin() + out * stride);
    if (has_lines) (*seg_lines)[out] = (*seg_lines)[j];
    ++out;
  }
  seg.nodes.resize(out);
  if (has_paired) seg.paired.resize(out);
  if (has_extra) seg.extra.resize(out * stride);
  if (has_lines) seg_lines->resize(out);
}

/// Reverses the rows of `seg` in [first, end).
void reverse_rows(BoundarySegment& seg, std::vector<std::size_t>* seg_lines, std::size_t first) {
  const std::size_t n = seg.nodes.size();
  if (n < first + 2) return;
  std::reverse(seg.nodes.begin() + static_cast<std::ptrdiff_t>(first), seg.nodes.end());
  if (seg.paired.size() == n) std::reverse(seg.paired.begin() + static_cast<std::ptrdiff_t>(first), seg.paired.end());
  const std::size_t stride = seg.extra_stride > 0 ? static_cast<std::size_t>(seg.extra_stride) : 0;
  if (stride > 0 && seg.extra.size() == n * stride)
    for (std::size_t a = first, b = n - 1; a < b; ++a, --b)
      std::swap_ranges(seg.extra.begin() + static_cast<std::ptrdiff_t>(a * stride),
                       seg.extra.begin() + static_cast<std::ptrdiff_t>((a + 1) * stride),
                       seg.extra.begin() + static_cast<std::ptrdiff_t>(b * stride));
  if (seg_lines && seg_lines->size() == n)
    std::reverse(seg_lines->begin() + static_cast<std::ptrdiff_t>(first), seg_lines->end());
}

bool is_internal_barrier(int ibtype) { return ibtype_has_paired_node(ibtype) && ibtype_nvel_per_node(ibtype) == 2; }

} // namespace

void tidy_boundary_lists(OceanMesh& mesh, const std::string& file, SourceLines& lines, Diagnostics& diag) {
  FindingGroup duplicates(diag, file, "boundary.duplicate_node", "the repetition is dropped");
  FindingGroup loops(diag, file, "boundary.closed_by_repeat", "read as a closed loop", Finding::Level::Note);
  for (std::size_t s = 0; s < mesh.segments.size(); ++s) {
    auto& seg = mesh.segments[s];
    std::vector<std::size_t>* seg_lines = s < lines.segment.size() ? &lines.segment[s] : nullptr;
    const std::size_t n = seg.nodes.size();
    std::vector<char> keep(n, 1);
    bool any = false;
    for (std::size_t j = 1; j < n; ++j)
      if (seg.nodes[j] == seg.nodes[j - 1]) {
        keep[j] = 0;
        any = true;
        duplicates.add(line_of(lines, s, j), segment_name(mesh, s) + " repeats node " +
                                                 std::to_string(seg.nodes[j] + 1) + " on consecutive lines");
      }
    if (any) keep_rows(seg, seg_lines, keep);
    const std::size_t m = seg.nodes.size();
    if (seg.source == SegmentSource::LandList && m >= 3 && seg.nodes.front() == seg.nodes.back()) {
      loops.add(line_of(lines, s, m - 1),
                segment_name(mesh, s) + " ends with its first node " + std::to_string(seg.nodes.front() + 1));
      std::vector<char> all_but_last(m, 1);
      all_but_last[m - 1] = 0;
      keep_rows(seg, seg_lines, all_but_last);
      seg.closed = true;
    }
  }
  duplicates.flush();
  loops.flush();
}

void orient_boundary_lists(OceanMesh& mesh, const std::string& file, SourceLines& lines, Diagnostics& diag) {
  // The boundary runs with the domain on its left: next[a] = b for each boundary side a → b of a triangle (one per
  // boundary node: the mesh is vertex-manifold).
  std::vector<int> next(mesh.num_nodes(), -1);
  {
    const std::vector<int> twin = halfedge_twins(mesh);
    for (std::size_t h = 0; h < twin.size(); ++h)
      if (twin[h] < 0) {
        const auto& t = mesh.triangles[h / 3];
        next[static_cast<std::size_t>(t[h % 3])] = t[(h % 3 + 1) % 3];
      }
  }
  auto with_domain_left = [&](int a, int b) { return next[static_cast<std::size_t>(a)] == b; };
  auto is_boundary_edge = [&](int a, int b) { return with_domain_left(a, b) || with_domain_left(b, a); };
  FindingGroup reversed(diag, file, "boundary.reversed_list",
                        "reversed (ADCIRC lists land boundaries with the land on the right)");
  FindingGroup back_faces(diag, file, "boundary.barrier_back_face", "its back face keeps the default wall kind");
  for (std::size_t s = 0; s < mesh.segments.size(); ++s) {
    auto& seg = mesh.segments[s];
    if (seg.source != SegmentSource::LandList) continue;
    const std::size_t n = seg.nodes.size();
    std::vector<std::size_t>* seg_lines = s < lines.segment.size() ? &lines.segment[s] : nullptr;
    const std::size_t edges = seg.closed && n > 2 ? n : (n > 0 ? n - 1 : 0);
    std::size_t with = 0, against = 0, first_with = 0, first_against = 0;
    for (std::size_t j = 0; j < edges; ++j) {
      const int a = seg.nodes[j], b = seg.nodes[(j + 1) % n];
      if (with_domain_left(a, b)) {
        if (with++ == 0) first_with = j;
      } else {
        if (against++ == 0) first_against = j;
      }
    }
    if (with > 0 && against > 0) {
      const std::size_t turn = std::max(first_with, first_against);
      throw InputError(file, line_of(lines, s, (turn + 1) % n),
                       segment_name(mesh, s) + " turns back at node " + std::to_string(seg.nodes[turn] + 1) +
                           ": part of it runs with the domain on its left and part against (it walks back over the "
                           "boundary it has just listed)");
    }
    if (against > 0) {
      reversed.add(line_of(lines, s, 0), segment_name(mesh, s) + " runs with the land on its left");
      reverse_rows(seg, seg_lines, seg.closed ? 1 : 0);
    }
    if (is_internal_barrier(seg.code) && seg.paired.size() == n) {
      for (std::size_t j = 0; j < n; ++j) {
        if (seg.paired[j] == seg.nodes[j]) {
          back_faces.add(line_of(lines, s, j), segment_name(mesh, s) + " pairs node " +
                                                   std::to_string(seg.nodes[j] + 1) + " with itself (IBCONN)");
          break;
        }
        if (j + 1 < n && seg.paired[j] != seg.paired[j + 1] && !is_boundary_edge(seg.paired[j], seg.paired[j + 1])) {
          back_faces.add(line_of(lines, s, j + 1),
                         segment_name(mesh, s) + ": paired nodes " + std::to_string(seg.paired[j] + 1) + " and " +
                             std::to_string(seg.paired[j + 1] + 1) + " (IBCONN) do not span a boundary edge");
          break;
        }
      }
    }
  }
  reversed.flush();
  back_faces.flush();
}

void close_loops_by_geometry(OceanMesh& mesh) {
  std::unordered_set<std::uint64_t> named;
  for (const auto& seg : mesh.segments) {
    for (std::size_t j = 1; j < seg.nodes.size(); ++j)
      named.insert(undirected_key(seg.nodes[j - 1], seg.nodes[j]));
    if (seg.closed && seg.nodes.size() > 2) named.insert(undirected_key(seg.nodes.back(), seg.nodes.front()));
  }
  std::unordered_map<std::uint64_t, int> candidates; // closing edge → number of triangles using it
  for (const auto& seg : mesh.segments)
    if (seg.source == SegmentSource::LandList && !seg.closed && seg.nodes.size() >= 3 &&
        seg.nodes.front() != seg.nodes.back()) {
      const auto key = undirected_key(seg.nodes.back(), seg.nodes.front());
      if (!named.count(key)) candidates.emplace(key, 0);
    }
  if (candidates.empty()) return;
  // Only edges at a candidate's end node need the hash lookup.
  std::vector<char> endpoint(mesh.xy.size(), 0);
  for (const auto& [key, n] : candidates)
    endpoint[static_cast<std::size_t>(key >> 32)] = 1;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (!endpoint[std::min(a, b)]) continue;
      if (auto it = candidates.find(undirected_key(a, b)); it != candidates.end()) ++it->second;
    }
  for (auto& seg : mesh.segments)
    if (seg.source == SegmentSource::LandList && !seg.closed && seg.nodes.size() >= 3) {
      auto it = candidates.find(undirected_key(seg.nodes.back(), seg.nodes.front()));
      if (it != candidates.end() && it->second == 1) seg.closed = true;
    }
}

} // namespace bsgen
