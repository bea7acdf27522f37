#pragma once
// quads.msh of `bsgen blocks`: the quad blocks as Gmsh 4.1 ASCII with the input's boundary groups on the block
// boundary and the block depth as node data, so that Gmsh (and meshio) show the input's physical lines on the coarse
// block mesh.

#include <string>
#include <vector>

#include "bsgen/mesh/ocean_mesh.hpp"
#include "bsgen/mesh/quad_mesh.hpp"

namespace bsgen::output {

/// One physical line group of the block boundary.
struct BlockLineGroup {
  int tag = 0;
  std::string name;
};

/// The physical line group of each quads.boundary edge: the input segment it follows (output/segment_sources.hpp, with
/// a coastline built from `input`, the metric input mesh the quads were made from) keeps its Gmsh physical tag and name
/// (SegmentSource::PhysicalTag with code > 0; a nameless tag is named after its segments' kind, land before island);
/// every other edge (fort.14
/// input, or no segment found) goes to group 1000 + kind named to_string(kind), as write_gmsh41 names kind groups
/// (an island is "island", so Gmsh input's tags and fort.14 kinds both come back through read_gmsh). Indexed like
/// quads.boundary; `groups` receives the distinct groups, by tag.
std::vector<int> block_line_groups(const QuadMesh& quads, const OceanMesh& input, std::vector<BlockLineGroup>& groups);

/// Writes quads.msh: $PhysicalNames (the line groups, and surface 1 "blocks"), $Entities (one curve per maximal run
/// of one group along each boundary loop, one surface), $Nodes in `xy` (the output coordinates, z = 0), $Elements
/// (the boundary lines, type 1, then the quads, type 3, counter-clockwise), and $NodeData "depth" (quads.depth, one
/// value per node). line_group: per quads.boundary edge, a tag of `groups`. Written atomically.
/// Throws std::invalid_argument when xy or line_group sizes differ from the mesh; std::runtime_error on I/O failure.
void write_blocks_msh(const std::string& path, const QuadMesh& quads, const std::vector<Vec2>& xy,
                      const std::vector<int>& line_group, const std::vector<BlockLineGroup>& groups);

} // namespace bsgen::output
