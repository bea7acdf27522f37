#pragma once
// Closing of dead-end channels narrower than the block grid can resolve, before simplification (not in the paper).
//
// Why: the simplification must keep the coarse mesh covering the domain, so a long dead-end channel much narrower than
// a block (a canal, a lagoon inlet) survives as a chain of sliver triangles, which become sliver blocks whose refined
// triangles keep the channel's aspect ratio (Mediterranean: the Suez Canal, 0.3 km wide and 20 km long, held the worst
// active triangles of every Table 1 run, q 0.20). Water narrower than one block-grid element cannot hold an active
// element anyway: masking cuts it away. Such channels are removed from the mesh that becomes the block structure; the
// coastline used for masking and fitting is not changed.
//
// How:
//   1. Narrow water: a triangle is wide when its centroid lies in an empty disc (no coast inside) of radius ≥ r, with
//      r = max_width/2 at the centroid; that is, when it survives a morphological opening of the water by a disc of
//      diameter max_width. Discs are sampled at the vertices and centroids (radius = their coast distance), up to the
//      triangle's longest edge of slack. Everything else is narrow.
//   2. Narrow triangles form components (across shared edges). A component whose interface with wide water is one
//      connected chain, and whose walls are all Land/Island, is a dead end; one with two or more interface chains is a
//      strait (Bosporus, Dardanelles) and stays, as does a component without wide water around it.
//   3. A dead end is peeled face by face: a triangle of it is removed when it has a wall edge and removing it leaves
//      every vertex with one boundary gap (its third vertex is interior, or the triangle has two walls). Removal thus
//      never disconnects the domain or makes it non-manifold; faces that would are kept (around an island inside the
//      channel, say).

#include <cstddef>
#include <functional>

#include "bsgen/fields/coastline.hpp"
#include "bsgen/geometry/vec2.hpp"
#include "bsgen/mesh/halfedge_mesh.hpp"

namespace bsgen {

struct ChannelClosingOptions {
  /// Channels narrower than this at a point are closed when they dead-end (metres; ≤ 0 keeps everything there).
  std::function<double(Vec2)> max_width;
  /// Two interface chains of a narrow component closer than this at their closest points are one mouth (metres;
  /// empty: never): a dead-end canal whose mouth a mole or a sand bar splits into two openings is still a dead end.
  /// The pipeline passes the local block size: land smaller than a block is bridged by the block structure anyway.
  std::function<double(Vec2)> merge_distance;
};

struct ChannelClosingResult {
  std::size_t channels = 0;          ///< dead-end components peeled (at least one triangle removed)
  std::size_t triangles_removed = 0; ///< all channels
  std::size_t triangles_kept = 0;    ///< of dead-end components, kept because removing them would break the mesh
  double area_removed = 0.0;         ///< square metres (mesh units²)
};

/// Removes the dead-end channels of `hm` in place (see the file comment); `coast` is the domain's contour (all of its
/// segments count as coast for the width). Deterministic: components and faces are visited by face index. Deleted
/// elements are only marked (OpenMesh status): call garbage_collection() or leave it to a later stage. The new
/// boundary edges get the kind of the walls removed with them (merged_wall_kind). Precondition: manifold, CCW
/// triangles (the OceanMesh invariants) in the coastline's coordinates. Throws OptionError without max_width.
ChannelClosingResult close_dead_end_channels(HalfedgeMesh& hm, const Coastline& coast,
                                            const ChannelClosingOptions& options);

} // namespace bsgen
