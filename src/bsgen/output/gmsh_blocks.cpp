#include "bsgen/output/gmsh_blocks.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>
#include <unordered_map>

#include <fmt/format.h>

#include "bsgen/fields/coastline.hpp"
#include "bsgen/io/atomic_file.hpp"
#include "bsgen/output/segment_sources.hpp"

namespace bsgen::output {

// The readers and format primitives of io/ (fort.14/15/17, atomic files, boundary codes).
using namespace bsgen::io;

std::vector<int> block_line_groups(const QuadMesh& quads, const OceanMesh& input, std::vector<BlockLineGroup>& groups) {
  const Coastline coast = build_coastline(input);
  const SegmentVoter voter(coast, input);
  std::map<int, std::string> names;
  std::vector<int> out(quads.boundary.size());
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < quads.boundary.size(); ++i) {
    const QuadBoundaryEdge& e = quads.boundary[i];
    const int seg = voter.edge(quads.xy[e.a], quads.xy[e.b], e.kind);
    const BoundarySegment* s = seg >= 0 ? &input.segments[static_cast<std::size_t>(seg)] : nullptr;
    out[i] = s && s->source == SegmentSource::PhysicalTag && s->code > 0 ? s->code : 1000 + static_cast<int>(e.kind);
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (names.count(out[i])) continue;
    std::string name;
    if (out[i] >= 1000 && out[i] < 1000 + kBoundaryKindCount) {
      name = std::string(to_string(static_cast<BoundaryKind>(out[i] - 1000)));
    } else {
      // The input's physical name; a nameless tag is named after its segments' kind (a tag of land and island loops
      // is "land": islands come back from the loop orientation), as write_gmsh41 names it.
      std::set<BoundaryKind> kinds;
      for (const BoundarySegment& s : input.segments)
        if (s.source == SegmentSource::PhysicalTag && s.code == out[i]) {
          if (!s.name.empty() && name.empty()) name = s.name;
          kinds.insert(s.kind);
        }
      if (kinds.size() > 1) kinds.erase(BoundaryKind::Island);
      if (name.empty()) name = std::string(to_string(kinds.empty() ? quads.boundary[i].kind : *kinds.begin()));
    }
    names.emplace(out[i], name);
  }
  groups.clear();
  for (const auto& [tag, name] : names)
    groups.push_back({tag, name});
  return out;
}

void write_blocks_msh(const std::string& path, const QuadMesh& quads, const std::vector<Vec2>& xy,
                      const std::vector<int>& line_group, const std::vector<BlockLineGroup>& groups) {
  const std::size_t n = quads.num_nodes();
  if (xy.size() != n) throw std::invalid_argument("write_blocks_msh: one output position per node expected");
  if (line_group.size() != quads.boundary.size())
    throw std::invalid_argument("write_blocks_msh: one line group per boundary edge expected");

  // Curves: maximal runs of one group along each boundary loop (loops followed through next-edge links).
  std::unordered_map<int, std::size_t> edge_from; // start node → boundary edge
  for (std::size_t i = 0; i < quads.boundary.size(); ++i)
    edge_from.emplace(quads.boundary[i].a, i);
  struct Curve {
    int group = 0;
    std::vector<std::size_t> edges;
  };
  std::vector<Curve> curves;
  std::vector<char> seen(quads.boundary.size(), 0);
  for (std::size_t first = 0; first < quads.boundary.size(); ++first) {
    if (seen[first]) continue;
    std::vector<std::size_t> loop;
    for (std::size_t e = first; !seen[e];) {
      seen[e] = 1;
      loop.push_back(e);
      const auto it = edge_from.find(quads.boundary[e].b);
      if (it == edge_from.end()) break;
      e = it->second;
    }
    // Start the loop at a group change, so a run is not split at the loop's first edge.
    const std::size_t m = loop.size();
    std::size_t start = 0;
    for (std::size_t k = 0; k < m; ++k)
      if (line_group[loop[k]] != line_group[loop[(k + m - 1) % m]]) {
        start = k;
        break;
      }
    for (std::size_t k = 0; k < m; ++k) {
      const std::size_t e = loop[(start + k) % m];
      if (k == 0 || curves.back().group != line_group[e]) curves.push_back({line_group[e], {}});
      curves.back().edges.push_back(e);
    }
  }

  BBox box;
  for (const Vec2& p : xy)
    box.add(p);
  if (box.empty()) box.add({0.0, 0.0});
  fmt::memory_buffer buf;
  auto o = std::back_inserter(buf);
  fmt::format_to(o, "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n{}\n", groups.size() + 1);
  for (const BlockLineGroup& gr : groups)
    fmt::format_to(o, "1 {} \"{}\"\n", gr.tag, gr.name);
  fmt::format_to(o, "2 1 \"blocks\"\n$EndPhysicalNames\n$Entities\n0 {} 1 0\n", curves.size());
  for (std::size_t c = 0; c < curves.size(); ++c) {
    BBox cb;
    for (const std::size_t e : curves[c].edges) {
      cb.add(xy[quads.boundary[e].a]);
      cb.add(xy[quads.boundary[e].b]);
    }
    fmt::format_to(o, "{} {} {} 0 {} {} 0 1 {} 0\n", c + 1, cb.lo.x, cb.lo.y, cb.hi.x, cb.hi.y, curves[c].group);
  }
  fmt::format_to(o, "1 {} {} 0 {} {} 0 1 1 {}", box.lo.x, box.lo.y, box.hi.x, box.hi.y, curves.size());
  for (std::size_t c = 0; c < curves.size(); ++c)
    fmt::format_to(o, " {}", c + 1);
  fmt::format_to(o, "\n$EndEntities\n$Nodes\n1 {} {} {}\n2 1 0 {}\n", n, n ? 1 : 0, n, n);
  for (std::size_t i = 0; i < n; ++i)
    fmt::format_to(o, "{}\n", i + 1);
  for (std::size_t i = 0; i < n; ++i)
    fmt::format_to(o, "{} {} 0\n", xy[i].x, xy[i].y);
  const std::size_t total = quads.boundary.size() + quads.quads.size();
  fmt::format_to(o, "$EndNodes\n$Elements\n{} {} {} {}\n", curves.size() + (quads.quads.empty() ? 0 : 1), total,
                 total ? 1 : 0, total);
  std::size_t tag = 1;
  for (std::size_t c = 0; c < curves.size(); ++c) {
    fmt::format_to(o, "1 {} 1 {}\n", c + 1, curves[c].edges.size());
    for (const std::size_t e : curves[c].edges)
      fmt::format_to(o, "{} {} {}\n", tag++, quads.boundary[e].a + 1, quads.boundary[e].b + 1);
  }
  if (!quads.quads.empty()) {
    fmt::format_to(o, "2 1 3 {}\n", quads.quads.size());
    for (const auto& q : quads.quads)
      fmt::format_to(o, "{} {} {} {} {}\n", tag++, q[0] + 1, q[1] + 1, q[2] + 1, q[3] + 1);
  }
  fmt::format_to(o, "$EndElements\n");
  if (quads.depth.size() == n) {
    fmt::format_to(o, "$NodeData\n1\n\"depth\"\n1\n0\n3\n0\n1\n{}\n", n);
    for (std::size_t i = 0; i < n; ++i)
      fmt::format_to(o, "{} {}\n", i + 1, quads.depth[i]);
    fmt::format_to(o, "$EndNodeData\n");
  }
  write_text_atomically(path, std::string_view(buf.data(), buf.size()));
}

} // namespace bsgen::output
