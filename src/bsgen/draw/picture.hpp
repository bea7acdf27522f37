#pragma once
// PNG pictures of the pipeline's meshes and grids, drawn with Cairo: the overview of the final grid
// (fragments coloured by rank, block edges, masked elements red as in the paper's Fig. 7), the six-step figure of the
// paper's Fig. 1, a quality histogram and colour maps of per-cell values (quality, CFL).
//
// Drawing conventions shared by every function:
// - World coordinates are the mesh's own (metres for Cartesian/ProjectedCpp, degrees for Geographic); the view is the
//   bounding box of the content, or PictureStyle::zoom, mapped with equal aspect ratio into the image (north up), on
//   a white background with a small margin. A title sits above the plot, a scale bar (km) below it.
// - Line widths adapt to the scale: block edges (fragment sides) are dark and about 1/12 of the median fragment's
//   size in pixels (0.35 … 2.5 px), sides shorter than 4 px faint; element edges thinner still and only drawn when the
//   median element is ≥ 3 px across (zoomed or few elements) or when forced. So a domain of 8000 fragments still
//   shows its block structure, also where blocks are tiny.
// - Fills are batched per colour and a full fragment is filled as one polygon, so a 1M-triangle grid renders in well
//   under a second; edges outside a zoomed view are culled.
// - Output goes through AtomicFile (the PNG appears whole or not at all).
// Determinism: the same input gives the same image bytes (no threads, no clock, no randomness).

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "bsgen/fields/coastline.hpp"
#include "bsgen/geometry/vec2.hpp"
#include "bsgen/mesh/ocean_mesh.hpp"
#include "bsgen/mesh/quad_mesh.hpp"
#include "bsgen/refine/block_grid.hpp"

namespace bsgen::draw {

struct PictureStyle {
  int width = 1600;             ///< image width in pixels, 64 … 16384
  int height = 0;               ///< 0: from the view's aspect ratio (plus title and scale bar); else 64 … 16384
  std::optional<BBox> zoom;     ///< view box in world coordinates (non-empty, positive width and height), else all
  bool draw_block_edges = true; ///< fragment sides (grids) / quad sides (quad meshes)
  bool draw_elements = true;   ///< element edges, automatically only when the median element is ≥ 3 px (zoomed / few)
  bool force_elements = false; ///< element edges whatever their spacing (with draw_elements)
  bool scale_bar = true;       ///< a scale bar in km below the plot
  // Cell-value colour maps (render_mesh_png with values): viridis, NaN drawn light grey.
  bool log_scale = false;          ///< map log10(value) (CFL quotients); values ≤ 0 count as NaN
  std::optional<double> value_min; ///< colour range; unset: the finite values' minimum
  std::optional<double> value_max; ///< unset: the finite values' maximum
  std::string value_label;         ///< caption of the colour bar ("" : no caption)
};

/// The viridis colour (r, g, b in [0, 1]) at t ∈ [0, 1] (clamped; NaN gives light grey): a perceptually uniform map
/// from dark violet (0) to yellow (1), interpolated from a hard-coded table.
std::array<double, 3> viridis(double t);

/// The qualitative colour of class k ≥ 0 (rank or fragment): hues step by the golden ratio so consecutive classes
/// differ strongly, saturation and value cycle over three levels; light enough for dark edges on top.
std::array<double, 3> class_colour(int k);

/// The block-structured grid: each fragment filled with the colour of its rank (class_colour(rank[f])), or of its
/// index when `rank` is empty; masked triangles (active[t] == 0) filled red; block edges dark (sides between fragments
/// of different ranks and on the domain boundary twice as thick); element edges as in the style; the coastline as a
/// thin dark blue line when `coast` is non-null. `active`: one entry per triangle (BlockGrid numbering) or empty (all
/// active); `rank`: one entry ≥ 0 per fragment or empty.
/// Throws std::invalid_argument on a size mismatch (active, rank), a negative rank, an invalid style (size, zoom) or an
/// empty grid; std::runtime_error when Cairo fails or the file cannot be written.
void render_grid_png(const std::string& path, const BlockGrid& grid, std::span<const std::uint8_t> active,
                     std::span<const int> rank, const Coastline* coast, const PictureStyle& style,
                     std::string_view title = {});

/// A triangle mesh: with `cell_values` (one per triangle) each triangle is coloured by viridis over the style's value
/// range (linear or log10) with a colour bar; without, filled light blue. Element edges as in the style (the mesh
/// boundary is always drawn), the coastline as for render_grid_png.
/// Throws std::invalid_argument when cell_values has a size other than the triangle count, a node index is out of
/// range, the style is invalid or the mesh is empty; std::runtime_error on Cairo / file errors.
void render_mesh_png(const std::string& path, const OceanMesh& mesh, const std::vector<double>* cell_values,
                     const Coastline* coast, const PictureStyle& style, std::string_view title);

/// The coarse quad (block) mesh: each quad filled with class_colour(q), quad sides drawn as block edges.
/// Throws std::invalid_argument for an out-of-range node index, an invalid style or an empty mesh;
/// std::runtime_error on Cairo / file errors.
void render_quads_png(const std::string& path, const QuadMesh& mesh, const Coastline* coast, const PictureStyle& style,
                      std::string_view title);

/// A bar chart of the element-quality histogram (bins [0, 0.1), …, [0.9, 1.0], as TriangulationQuality::histogram):
/// bars coloured by viridis, with the count above each bar and the total in the subtitle. Fixed 900×540 pixels.
/// Throws std::runtime_error on Cairo / file errors.
void render_histogram_png(const std::string& path, const std::array<std::size_t, 10>& bins, std::string_view title);

/// What one panel of a stage figure shows.
struct GridPanel {
  const BlockGrid* grid = nullptr;
  std::span<const std::uint8_t> active; ///< as render_grid_png
  std::span<const int> rank;            ///< as render_grid_png
};
struct MeshPanel {
  const OceanMesh* mesh = nullptr;
  const std::vector<double>* cell_values = nullptr; ///< as render_mesh_png (no colour bar in panels)
};
struct QuadPanel {
  const QuadMesh* mesh = nullptr;
};
struct StagePanel {
  std::string title; ///< drawn above the panel, after its letter "(a) ", "(b) ", …
  std::variant<MeshPanel, QuadPanel, GridPanel> content;
};

/// A figure of panels in rows of three (2×3 for the six steps of the paper's Fig. 1: input, simplified, quads,
/// refined, masked, final), all sharing one view (the union of the contents' boxes, or style.zoom) so they align;
/// style.width is the whole figure's width (height from the aspect when 0). Each panel is drawn as its render_*_png
/// would, at the panel's scale; `coast` (may be null) is drawn in every panel.
/// Throws std::invalid_argument for no panels, a null content pointer, or any error the single-panel functions
/// report; std::runtime_error on Cairo / file errors.
void render_stages_png(const std::string& path, const std::vector<StagePanel>& panels, const Coastline* coast,
                       const PictureStyle& style, std::string_view title);

} // namespace bsgen::draw
