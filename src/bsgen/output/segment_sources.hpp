#pragma once
// Which input boundary segment a boundary edge of a generated mesh follows, so that writers can give the new
// boundary the input's own codes (ADCIRC IBTYPEs and barrier columns, Gmsh physical groups) instead of codes derived
// from the kind alone.
//
// Rule: an edge a → b is sampled at the kEdgeSamples interior points of classify_edge (attributes/grid_attributes.hpp);
// each sample's Coastline::classify hit names a contour segment, whose two mesh nodes name an input boundary edge,
// whose segment (as boundary_edges resolves it: a later segment listing the edge wins) gets the sample's vote when
// its kind agrees with the edge's kind (walls: Land and Island agree with each other). The edge takes the segment
// with most votes, ties to the smaller segment index; none: −1. A node takes the input node at the nearer end of its
// own classify hit's contour segment (t ≤ 0.5: node_a).

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "bsgen/fields/coastline.hpp"
#include "bsgen/mesh/ocean_mesh.hpp"
#include "bsgen/pipeline/generate.hpp"

namespace bsgen::output {

class SegmentVoter {
public:
  /// `coast` must have been built from `input` (build_coastline: same node numbering); both must outlive the voter.
  /// Throws std::invalid_argument when a contour segment names a node outside `input`.
  SegmentVoter(const Coastline& coast, const OceanMesh& input);
  /// The input segment that edge a → b of kind `kind` follows (index into input.segments), or −1. Thread safe.
  int edge(Vec2 a, Vec2 b, BoundaryKind kind) const;
  /// The input node nearest to p along the contour, or −1 (empty coastline, or a polyline coastline). Thread safe.
  int node(Vec2 p) const;

private:
  const Coastline& coast_;
  const OceanMesh& input_;
  std::unordered_map<std::uint64_t, int> segment_of_edge_;
};

struct SegmentSources {
  /// Per g.boundary.edges entry: index into input.segments, or −1.
  std::vector<int> edge_segment;
  /// Per grid node on the active boundary: SegmentVoter::node (−1 elsewhere).
  std::vector<int> node_input_node;
};

/// The sources of g's active boundary in `input` (the metric input mesh that g.coast was built from; same node
/// numbering). Deterministic; OpenMP-parallel over the edges.
/// Throws std::invalid_argument when a contour segment names a node outside `input`.
SegmentSources segment_sources(const GeneratedGrid& g, const OceanMesh& input);

} // namespace bsgen::output
