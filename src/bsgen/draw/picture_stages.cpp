#include "bsgen/draw/picture.hpp"

// The stage figure: panels of meshes, quad meshes and grids in rows of three, sharing one view.

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>

#include <cairo.h>

#include "bsgen/draw/picture_detail.hpp"

namespace bsgen::draw {

namespace detail {

namespace {

/// Checks every panel's content (throws std::invalid_argument for a null one or what its single picture would
/// report) and returns the union of their boxes; `crs` gets the last panel's coordinate system.
BBox stage_content_box(const std::vector<StagePanel>& panels, CoordinateSystem& crs) {
  BBox content;
  for (const StagePanel& p : panels) {
    BBox b;
    if (const auto* m = std::get_if<MeshPanel>(&p.content)) {
      if (!m->mesh) throw std::invalid_argument("stage panel '" + p.title + "' has no mesh");
      check_mesh(*m->mesh, m->cell_values);
      b = mesh_box(*m->mesh);
      crs = m->mesh->crs;
    } else if (const auto* q = std::get_if<QuadPanel>(&p.content)) {
      if (!q->mesh) throw std::invalid_argument("stage panel '" + p.title + "' has no quad mesh");
      check_quads(*q->mesh);
      b = quads_box(*q->mesh);
      crs = q->mesh->crs;
    } else {
      const auto& g = std::get<GridPanel>(p.content);
      if (!g.grid) throw std::invalid_argument("stage panel '" + p.title + "' has no grid");
      check_grid(*g.grid, g.active, g.rank);
      b = grid_box(*g.grid);
      crs = g.grid->crs;
    }
    content.add(b.lo);
    content.add(b.hi);
  }
  return content;
}

/// Draws the content of panel p into view v (clipped by the caller), as its single picture would.
void draw_stage_panel(cairo_t* cr, const View& v, const StagePanel& p, const Coastline* coast,
                      const PictureStyle& style) {
  if (const auto* m = std::get_if<MeshPanel>(&p.content)) {
    std::optional<ValueMap> vmap;
    if (m->cell_values) vmap = value_map(*m->cell_values, style);
    draw_mesh(cr, v, *m->mesh, m->cell_values, vmap ? &*vmap : nullptr, coast, style);
  } else if (const auto* q = std::get_if<QuadPanel>(&p.content)) {
    draw_quads(cr, v, *q->mesh, coast, style);
  } else {
    const auto& g = std::get<GridPanel>(p.content);
    draw_grid(cr, v, *g.grid, g.active, g.rank, coast, style);
  }
}

} // namespace

} // namespace detail

void render_stages_png(const std::string& path, const std::vector<StagePanel>& panels, const Coastline* coast,
                       const PictureStyle& style, std::string_view title) {
  detail::check_style(style);
  if (panels.empty()) throw std::invalid_argument("stage figure without panels");
  CoordinateSystem crs;
  const BBox content = detail::stage_content_box(panels, crs);
  const BBox world = detail::view_box(content, style);
  const int cols = std::min<int>(3, static_cast<int>(panels.size()));
  const int rows = (static_cast<int>(panels.size()) + cols - 1) / cols;
  const double font = detail::font_for(style.width) * 0.8;
  const double margin = std::round(0.9 * font), gap = std::round(1.2 * font);
  const double title_h = title.empty() ? 0.0 : std::round(1.9 * font);
  const double label_h = std::round(1.6 * font);
  const double footer_h = style.scale_bar ? std::round(1.8 * font) : 0.0;
  const double pw = (style.width - 2 * margin - (cols - 1) * gap) / cols;
  const double fixed = 2 * margin + title_h + footer_h + rows * label_h + (rows - 1) * gap;
  double ph = style.height > 0 ? (style.height - fixed) / rows : detail::auto_plot_height(world, pw);
  if (!(ph >= 16.0)) throw std::invalid_argument("stage figure height too small for its panels");
  const int height =
      style.height > 0 ? style.height : std::min(detail::kMaxPixels, static_cast<int>(std::ceil(fixed + rows * ph)));
  ph = (height - fixed) / rows;
  cairo::Canvas c = cairo::make_canvas(style.width, height, path);
  cairo_t* cr = c.cr.get();
  if (!title.empty()) {
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo::text(cr, std::string(title), margin, margin + 1.25 * font, 1.2 * font, true, 0.0);
  }
  const double kmpu = detail::km_per_unit(crs, world);
  detail::View last;
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const int r = static_cast<int>(k) / cols, col = static_cast<int>(k) % cols;
    const double x = margin + col * (pw + gap);
    const double y = margin + title_h + r * (label_h + ph + gap);
    const detail::View v = detail::fit_view(world, x, y + label_h, pw, ph, kmpu);
    last = v;
    cairo_set_source_rgb(cr, 0, 0, 0);
    std::string label = "(a) "; // built in place: GCC 12 warns (-Wrestrict, falsely) on chained concatenation
    label[1] = static_cast<char>('a' + k % 26);
    label += panels[k].title;
    cairo::text(cr, label, x, y + 1.15 * font, font, false, 0.0);
    cairo_save(cr);
    cairo_rectangle(cr, v.px, v.py, v.pw, v.ph);
    cairo_clip(cr);
    detail::draw_stage_panel(cr, v, panels[k], coast, style);
    cairo_restore(cr);
    // A thin frame separates the panels.
    cairo_set_source_rgb(cr, 0.75, 0.75, 0.75);
    cairo_set_line_width(cr, 1.0);
    cairo_rectangle(cr, x + 0.5, y + label_h + 0.5, pw - 1, ph - 1);
    cairo_stroke(cr);
  }
  if (style.scale_bar) detail::scale_bar(cr, last, margin, height - margin - 0.3 * font, font);
  detail::write_png(c, path);
}

} // namespace bsgen::draw
