#pragma once
// The whole pipeline (paper §3 and §4): block structure → structured refinement → adaptation (density DMO, masking,
// boundary fitting) → depth and boundary types on the final grid. What `bsgen generate` runs.

#include <cstdint>
#include <optional>
#include <vector>

#include "bsgen/adapt/cfl_raise.hpp"
#include "bsgen/adapt/grid_adaptation.hpp"
#include "bsgen/attributes/grid_attributes.hpp"
#include "bsgen/core/progress.hpp"
#include "bsgen/fields/coastline.hpp"
#include "bsgen/fields/input_water.hpp"
#include "bsgen/io/fort15.hpp"
#include "bsgen/io/fort17.hpp"
#include "bsgen/mesh/ocean_mesh.hpp"
#include "bsgen/pipeline/block_structure.hpp"
#include "bsgen/pipeline/options.hpp"
#include "bsgen/refine/block_grid.hpp"
#include "bsgen/refine/structured_refinement.hpp"

namespace bsgen {

struct GeneratedGrid {
  BlockStructure blocks; ///< §3: fields, simplified, remeshed, quads
  Coastline coast;       ///< the input's contour (metres)
  InputWater water;      ///< the input's triangles as the water domain (metres): masking's closure, the audit
  BlockGrid grid;        ///< the final grid: positions after adaptation, depth interpolated from the input
  RefinementResult refinement;
  AdaptResult adapt;           ///< active flags per triangle of grid.triangles(), mask and fitting reports
  CflRaiseResult cfl;          ///< the CFL target and what raising the smallest quotients did (adapt/cfl_raise.hpp)
  ActiveBoundary boundary;     ///< kind of every active-boundary edge and node (robust nearest-contour votes)
  std::vector<int> mask_codes; ///< ExaStencils code per triangle (0 active, −5000 masked, boundary code next to F)
  std::vector<std::array<BoundaryKind, 4>> side_kinds; ///< per fragment side: majority kind on the grid boundary
  NodeForcing forcing;                                 ///< tidal amplitude/phase per constituent on the open-sea nodes
  RankPartition partition;                             ///< blocks → ranks (options.partition)
  RankPartition index_partition;    ///< the authors' index-order assignment, for comparison (Fragments mode only)
  std::vector<StageTiming> timings; ///< every stage in order, block-structure stages included
  /// The fold check of the final grid (check_embedding), made by generate_grid's last validation; the topology audit
  /// takes it rather than repeat it.
  std::optional<EmbeddingCheck> embedding;
  double total_seconds = 0.0;
};

/// Where the open-boundary forcing comes from (either may be null; the fort.15's per-node tables win).
struct ForcingSources {
  const io::Fort15* fort15 = nullptr;
  const io::Fort17* fort17 = nullptr;
};

/// Runs the pipeline on `metric_mesh` (metres; OceanMesh invariants) with `options` (blocks, refine.n, adapt, …).
/// A mesh of several separate water bodies gets its blocks shared among them by area (every body gridded), or with
/// options.components == Largest only its largest body is gridded (its coast, depths and forcing: restrict_forcing);
/// blocks.bodies lists them either way.
/// Depth at every node is interpolated in the input mesh (the extended depth field outside it); boundary kinds and
/// the tidal forcing of `forcing` are carried onto the active boundary.
/// Postconditions: grid has exactly options.blocks fragments of 2·(n−1)² triangles, check_block_grid(grid) is empty
/// (no inverted triangle, masked ones included); adapt.active has one flag per triangle.
/// Throws what build_block_structure, refine_blocks and adapt_grid throw (OptionError for impossible options,
/// FeasibilityError for unreachable block counts).
GeneratedGrid generate_grid(const OceanMesh& metric_mesh, const Options& options, Progress* progress = nullptr,
                            const ForcingSources& forcing = {});

} // namespace bsgen
