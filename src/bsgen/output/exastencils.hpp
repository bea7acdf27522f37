#pragma once
// Writer of the block-structured grid files that ExaStencils / GHODDESS read (docs/exastencils-format.md).
//
// One folder holds, for a grid `name` with n nodes per fragment edge and P ranks (ExaStencils "blocks"):
//   <name>.bsg                      `# <name>`, `n_blocks P`, `n_fragments N_B`, `n_grid_nodes n`
//   b<r>_<n>.block                  header, then per local fragment (comm id order) `fragment_id f` and the neighbour
//                                   lines W, E, S, N, then per local fragment the n·n node coordinates `x y`
//   bath_b<r>_<n>.txt               per fragment n lines of n depths, then a blank line
//   maskLower_b<r>_<n>.txt,         per fragment (n−1) lines of (n−1) mask codes of the lower / upper triangle of
//   maskUpper_b<r>_<n>.txt          cell (i, j), then a blank line
//   emo_<k>_b<r>_<n>.txt,           per constituent k = 0 … K−1 (0-based, as the authors' writer numbers them): n
//   efa_<k>_b<r>_<n>.txt            lines of n tidal amplitudes / phases per fragment, then a blank line
// Conventions are those of BlockGrid (refine/block_grid.hpp), which were chosen to be ExaStencils': rows i S→N, columns
// j W→E, sides S, E, N, W counter-clockwise, cell (i, j) split along its SE–NW diagonal, triangle numbering
// t = f·U + 2·(i·(n−1)+j) + {0 lower, 1 upper}.
//
// Where this differs from (improves on) the authors' writer (docs/reference-implementation.md):
// - the rank of every fragment is the caller's (a spatially compact partition), not index order;
// - the boundary code of a side is the kind the caller gives for that side (side_kind, else the grid's per-side kind),
//   not one contour lookup at the coarse edge midpoint;
// - n must be 2^level + 1 (what ExaStencils can read) unless explicitly allowed;
// - every input is validated before anything is written, each file appears whole or not at all, and <name>.bsg is
//   written last;
// - coordinates that round to zero are written as 0.00000, never −0.00000, and a warning says when rounding to the
//   chosen number of decimals degenerates or inverts a triangle;
// - numbers are separated by single spaces with no trailing space (the authors end bath lines with a space; any
//   whitespace-splitting reader reads both, as ExaStencils' .block reader does); mask files are always written (all 0
//   when no mask is given), so a consumer configured for masks finds them.

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "bsgen/core/error.hpp"
#include "bsgen/mesh/boundary.hpp"
#include "bsgen/refine/block_grid.hpp"

namespace bsgen::output {

struct ExaStencilsData {
  /// Written in the `# <name>` headers and as the file name <name>.bsg: non-empty, no '/', '\\' or control
  /// characters, not "." or "..".
  std::string name{};
  /// The grid (positions in whatever coordinates the caller wants in the file, metres or lon/lat; depth per node).
  /// Precondition: check_block_grid(*grid) is empty; the writer re-checks sizes, index ranges and neighbour mutuality.
  const BlockGrid* grid = nullptr;
  std::vector<int> rank{};    ///< per fragment: its rank (ExaStencils block) in [0, ranks)
  std::vector<int> comm_id{}; ///< per fragment: its position in its rank's files, a permutation of 0 … m_r−1 per rank
  int ranks = 1;              ///< P ≥ 1; every rank must own at least one fragment
  /// Per triangle (BlockGrid numbering): 0 active, kExastencilsMasked (−5000) masked, or the boundary code
  /// exastencils_code(kind) of a masked triangle bordering an active one. Empty = all 0.
  std::vector<int> mask_code{};
  /// Per fragment, per side (indexed by Side: S, E, N, W): the boundary kind written on the fragment's domain-boundary
  /// sides. Empty = grid->fragments[f].sides[s].kind. Entries of shared sides are ignored; a boundary side must not be
  /// Interior.
  std::vector<std::array<BoundaryKind, 4>> side_kind{};
  /// Tidal forcing, [constituent k][node]: amplitude (emo) and phase (efa) at every grid node, written as given
  /// (the caller zeroes nodes off the open-sea boundary). Both empty, or the same number of constituents with
  /// grid->num_nodes() values each.
  std::vector<std::vector<double>> emo{}, efa{};
  /// Decimals of coordinates and depths, 1 … 17. The format (and the authors' writer) uses 5, enough for metres;
  /// lon/lat coordinates need 7 or more for sub-metre positions. Forcing values are written exactly (shortest
  /// round-trip form).
  int precision = 5;
  /// Write even when n − 1 is not a power of two (ExaStencils cannot read such fragments; other consumers can).
  bool allow_incompatible_n = false;
};

/// Writes every file of the format into `folder` (created if needed; existing files of the same names are replaced)
/// and returns the paths in the order written: per rank r = 0 … P−1 its .block, bath, maskLower, maskUpper and the
/// emo_k / efa_k files (k = 0 … K−1), then <name>.bsg last, so that its presence marks a complete set. Fragments of a
/// rank appear in comm id order; neighbour lines read
/// `<side> <rank of nb> <comm id of nb> <nb's touching side> <nb fragment id>`, or `<side> -1 -1 X <code>` on the
/// domain boundary with code = exastencils_code(kind of that side). The output depends only on the input.
/// Everything is validated before the first file is written, so a throw leaves no new file behind (a failure while
/// writing leaves earlier files complete and the failing one absent).
/// Warnings (e.g. triangles degenerated or inverted by rounding coordinates to `precision` decimals) go to
/// `diagnostics` when given.
/// Throws std::invalid_argument for inconsistent data: null grid, grid arrays of the wrong size or with node indices
/// out of range, neighbour relations that are not mutual, rank/comm_id/mask_code/side_kind/emo/efa sizes that do not
/// match, ranks outside [0, P), comm ids that are not a permutation per rank, a rank with no fragment, mask codes
/// other than 0, −5000 or a boundary code, an Interior kind on a boundary side, non-finite coordinates, depths or
/// forcing values. Throws OptionError for a bad name, P < 1, precision outside 1 … 17, and n not 2^level + 1 unless
/// allow_incompatible_n. Throws std::runtime_error (naming the file) on I/O failure.
std::vector<std::string> write_exastencils(const std::filesystem::path& folder, const ExaStencilsData& data,
                                           Diagnostics* diagnostics = nullptr);

/// Comm ids that list each rank's fragments in increasing fragment order (the authors' convention): comm_id[f] =
/// number of fragments g < f with rank[g] == rank[f]. Throws std::invalid_argument for a rank outside [0, ranks).
std::vector<int> comm_ids_in_fragment_order(const std::vector<int>& rank, int ranks);

} // namespace bsgen::output
