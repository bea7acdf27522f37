#pragma once
// Stage 1 of the pipeline (paper §3): from the user's unstructured mesh to exactly N_B well-shaped quad blocks.
// simplify (§3.1) → remesh with the exact count 2·N_B (§3.2) → parity split if needed → Blossom-Quad + triangle
// merging (§3.3) → quad smoothing.

#include <functional>

#include "bsgen/core/progress.hpp"
#include "bsgen/core/stage_clock.hpp"
#include "bsgen/fields/coastline.hpp"
#include "bsgen/fields/size_field.hpp"
#include "bsgen/mesh/ocean_mesh.hpp"
#include "bsgen/mesh/quad_mesh.hpp"
#include "bsgen/pipeline/options.hpp"

namespace bsgen {

/// One separate water body (connected component) of the input and the blocks it got.
struct BodyBlocks {
  double area_m2 = 0.0;
  std::size_t triangles = 0; ///< of the input
  int blocks = 0;            ///< 0: left out (ComponentMode::Largest)
};

struct BlockStructure {
  MeshFields fields;    ///< size and depth fields of the input mesh (built here unless given)
  OceanMesh simplified; ///< after §3.1 (about 2·N_B triangles)
  OceanMesh remeshed;   ///< after §3.2: exactly 2·N_B triangles (plus one per odd component after the parity split)
  QuadMesh quads;       ///< exactly N_B quads
  SimplifyStats simplify;
  /// The quad conversion could not pair the triangles of the mesh with its dead-end channels closed, so the block
  /// structure was built again from the unchanged input (simplify.channel_triangles is then 0).
  bool channels_reopened = false;
  RemeshResult remesh;
  BlossomQuadResult blossom;          ///< blossom.quality: before smoothing
  QuadSmoothingResult quad_smoothing; ///< .after: the final quads (= .before when disabled)
  int parity_splits = 0;
  std::vector<StageTiming> timings; ///< per stage, in order
  ComponentMode component_mode = ComponentMode::All;
  std::vector<BodyBlocks> bodies; ///< every connected component of the input, in connected_components order
};

/// Runs §3 on `metric_mesh` (metric coordinates, OceanMesh invariants). The background fields are built from the mesh
/// (stage "fields") unless `fields` is given; the coastline that channel closing measures widths against is built from
/// it unless `coast` (the same mesh's) is given. `beside_fields`, when set, is an independent job of the caller's (it
/// may read `metric_mesh` and must not touch the result): it runs on the second core while the size field is
/// extended, which is sequential, or first when `fields` is given. `coast` is
/// read only after `beside_fields` has returned, so that job may build it.
/// A mesh of several separate water bodies gets the N_B blocks shared among them by area (build_body_blocks), or,
/// with options.components == Largest, only its largest body is used (then `coast`, if given, must be that body's).
/// Postcondition: quads.quads.size() == options.blocks, every quad CCW and simple.
/// Throws OptionError when options are impossible (blocks < 1, or a block count the domain's topology cannot reach,
/// with the reason and the nearest feasible value) and std::runtime_error if a stage fails its own postcondition.
BlockStructure build_block_structure(const OceanMesh& metric_mesh, const Options& options, Progress* progress = nullptr,
                                     const MeshFields* fields = nullptr, const Coastline* coast = nullptr,
                                     const std::function<void()>& beside_fields = {});

} // namespace bsgen
