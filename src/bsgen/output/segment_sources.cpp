#include "bsgen/output/segment_sources.hpp"

#include <map>
#include <stdexcept>

#include "bsgen/mesh/edge_key.hpp"

namespace bsgen::output {

namespace {

bool kinds_agree(BoundaryKind a, BoundaryKind b) { return a == b || (is_wall(a) && is_wall(b)); }

} // namespace

SegmentVoter::SegmentVoter(const Coastline& coast, const OceanMesh& input) : coast_(coast), input_(input) {
  const int nv = static_cast<int>(input.num_nodes());
  for (const CoastSegment& c : coast.segments())
    if (c.node_a >= nv || c.node_b >= nv)
      throw std::invalid_argument("SegmentVoter: the coastline names a node outside the input mesh");
  for (const BoundaryEdge& e : boundary_edges(input))
    if (e.segment >= 0) segment_of_edge_[undirected_key(e.a, e.b)] = e.segment;
}

int SegmentVoter::edge(Vec2 a, Vec2 b, BoundaryKind kind) const {
  std::map<int, int> votes; // segment → votes (ordered: ties go to the smaller index)
  for (int k = 0; k < kEdgeSamples; ++k) {
    const double s = (2.0 * k + 1.0) / (2.0 * kEdgeSamples);
    const NearestHit hit = coast_.classify(a + (b - a) * s);
    if (hit.segment < 0) continue;
    const CoastSegment& c = coast_.segments()[static_cast<std::size_t>(hit.segment)];
    if (c.node_a < 0 || c.node_b < 0) continue;
    const auto it = segment_of_edge_.find(undirected_key(c.node_a, c.node_b));
    if (it == segment_of_edge_.end()) continue;
    if (kinds_agree(input_.segments[static_cast<std::size_t>(it->second)].kind, kind)) ++votes[it->second];
  }
  int best = -1, most = 0;
  for (const auto& [seg, n] : votes)
    if (n > most) best = seg, most = n;
  return best;
}

int SegmentVoter::node(Vec2 p) const {
  const NearestHit hit = coast_.classify(p);
  if (hit.segment < 0) return -1;
  const CoastSegment& c = coast_.segments()[static_cast<std::size_t>(hit.segment)];
  return hit.t <= 0.5 ? c.node_a : c.node_b;
}

SegmentSources segment_sources(const GeneratedGrid& g, const OceanMesh& input) {
  const SegmentVoter voter(g.coast, input);
  SegmentSources out;
  const auto& edges = g.boundary.edges;
  const std::vector<Vec2>& xy = g.grid.xy;
  out.edge_segment.assign(edges.size(), -1);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < edges.size(); ++i)
    out.edge_segment[i] = voter.edge(xy[edges[i].a], xy[edges[i].b], edges[i].kind);

  out.node_input_node.assign(xy.size(), -1);
  std::vector<int> nodes;
  {
    std::vector<char> on(xy.size(), 0);
    for (const ActiveBoundaryEdge& e : edges)
      on[e.a] = on[e.b] = 1;
    for (std::size_t v = 0; v < on.size(); ++v)
      if (on[v]) nodes.push_back(static_cast<int>(v));
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < nodes.size(); ++i)
    out.node_input_node[nodes[i]] = voter.node(xy[nodes[i]]);
  return out;
}

} // namespace bsgen::output
