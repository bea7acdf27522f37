#include "bsgen/draw/picture.hpp"

// The pictures of a triangle mesh (filled plain or by cell values) and of the coarse quad mesh (quads by index).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>

#include <cairo.h>

#include "bsgen/draw/picture_detail.hpp"

namespace bsgen::draw {

namespace detail {

namespace {

/// Whether every node index of `cells` lies in [0, nodes).
template <std::size_t K> bool node_indices_valid(const std::vector<std::array<int, K>>& cells, std::size_t nodes) {
  for (const auto& c : cells)
    for (int v : c)
      if (v < 0 || static_cast<std::size_t>(v) >= nodes) return false;
  return true;
}

/// The box of the nodes that `cells` use.
template <std::size_t K> BBox cells_box(const std::vector<Vec2>& xy, const std::vector<std::array<int, K>>& cells) {
  BBox b;
  for (const auto& c : cells)
    for (int v : c)
      b.add(xy[v]);
  return b;
}

/// Each undirected edge once (a < b), flagged when only one triangle / quad has it (the boundary).
struct EdgeList {
  std::vector<std::array<int, 2>> edges;
  std::vector<std::uint8_t> boundary;
};

template <std::size_t K> EdgeList unique_edges(const std::vector<std::array<int, K>>& cells) {
  std::vector<std::uint64_t> keys;
  keys.reserve(cells.size() * K);
  for (const auto& c : cells)
    for (std::size_t k = 0; k < K; ++k) {
      const auto a = static_cast<std::uint32_t>(c[k]), b = static_cast<std::uint32_t>(c[(k + 1) % K]);
      keys.push_back(static_cast<std::uint64_t>(std::min(a, b)) << 32 | std::max(a, b));
    }
  std::sort(keys.begin(), keys.end());
  EdgeList out;
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i;
    while (j < keys.size() && keys[j] == keys[i])
      ++j;
    out.edges.push_back({static_cast<int>(keys[i] >> 32), static_cast<int>(keys[i] & 0xffffffffu)});
    out.boundary.push_back(j - i == 1);
    i = j;
  }
  return out;
}

/// Adds the boundary (or interior) edges in view; returns whether any was added.
bool edge_paths(cairo_t* cr, const View& v, const std::vector<Vec2>& xy, const EdgeList& e, bool boundary) {
  bool any = false;
  for (std::size_t k = 0; k < e.edges.size(); ++k) {
    if (static_cast<bool>(e.boundary[k]) != boundary) continue;
    const Vec2 a = xy[e.edges[k][0]], b = xy[e.edges[k][1]];
    BBox box;
    box.add(a);
    box.add(b);
    if (!v.visible(box)) continue;
    v.move(cr, a);
    v.line(cr, b);
    any = true;
  }
  return any;
}

} // namespace

void check_mesh(const OceanMesh& m, const std::vector<double>* values) {
  if (m.triangles.empty()) throw std::invalid_argument("picture of an empty mesh");
  if (!node_indices_valid(m.triangles, m.xy.size())) throw std::invalid_argument("mesh: node index out of range");
  if (values && values->size() != m.triangles.size())
    throw std::invalid_argument("cell values: " + std::to_string(values->size()) + " entries for " +
                                std::to_string(m.triangles.size()) + " triangles");
}

BBox mesh_box(const OceanMesh& m) { return cells_box(m.xy, m.triangles); }

void draw_mesh(cairo_t* cr, const View& v, const OceanMesh& m, const std::vector<double>* values, const ValueMap* vmap,
               const Coastline* coast, const PictureStyle& style) {
  const std::size_t nt = m.triangles.size();
  std::vector<BBox> box(nt);
  std::vector<double> area(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = m.triangles[t];
    for (int k : tri)
      box[t].add(m.xy[k]);
    area[t] = 0.5 * std::abs(orient2d(m.xy[tri[0]], m.xy[tri[1]], m.xy[tri[2]]));
  }
  // Edge length of an equilateral triangle of the median area.
  const double element_px = std::sqrt(4.0 / std::sqrt(3.0) * median(area)) * v.s;

  auto tri_path = [&](std::size_t t) {
    const auto& tri = m.triangles[t];
    v.move(cr, m.xy[tri[0]]), v.line(cr, m.xy[tri[1]]), v.line(cr, m.xy[tri[2]]);
    cairo_close_path(cr);
  };
  if (values && vmap) {
    // 256 colour classes + NaN, one path each (counting sort keeps triangle order inside a class).
    constexpr int kClasses = 256;
    std::vector<int> cls(nt);
    std::vector<std::size_t> start(kClasses + 2, 0);
    for (std::size_t t = 0; t < nt; ++t) {
      const double tt = vmap->t((*values)[t]);
      cls[t] = std::isfinite(tt) ? std::min(kClasses - 1, static_cast<int>(tt * kClasses)) : kClasses;
      ++start[cls[t] + 1];
    }
    std::partial_sum(start.begin(), start.end(), start.begin());
    std::vector<std::size_t> order(nt);
    std::vector<std::size_t> pos(start.begin(), start.end() - 1);
    for (std::size_t t = 0; t < nt; ++t)
      order[pos[cls[t]]++] = t;
    // Antialiased fills of neighbouring classes would leave light seams along every shared edge; aliased fills tile
    // exactly (the boundary is stroked on top).
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
    for (int c = 0; c <= kClasses; ++c) {
      bool any = false;
      for (std::size_t k = start[c]; k < start[c + 1]; ++k)
        if (v.visible(box[order[k]])) tri_path(order[k]), any = true;
      if (!any) continue;
      set_rgb(cr, c == kClasses ? kNoValue : viridis((c + 0.5) / kClasses));
      cairo_fill(cr);
    }
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
  } else {
    for (std::size_t t = 0; t < nt; ++t)
      if (v.visible(box[t])) tri_path(t);
    set_rgb(cr, kWater);
    cairo_fill(cr);
  }
  const EdgeList edges = unique_edges(m.triangles);
  if (show_elements(style, element_px) && edge_paths(cr, v, m.xy, edges, false))
    stroke(cr, kElement, values ? 0.45 : 0.75, element_width(element_px));
  edge_paths(cr, v, m.xy, edges, true);
  stroke(cr, kEdge, 1.0, std::clamp(block_width(4.0 * element_px), 0.6, 1.5));
  draw_coast(cr, v, coast, 4.0 * element_px);
}

void check_quads(const QuadMesh& m) {
  if (m.quads.empty()) throw std::invalid_argument("picture of an empty quad mesh");
  if (!node_indices_valid(m.quads, m.xy.size())) throw std::invalid_argument("quad mesh: node index out of range");
}

BBox quads_box(const QuadMesh& m) { return cells_box(m.xy, m.quads); }

void draw_quads(cairo_t* cr, const View& v, const QuadMesh& m, const Coastline* coast, const PictureStyle& style) {
  const std::size_t nq = m.quads.size();
  std::vector<double> size_px(nq);
  for (std::size_t q = 0; q < nq; ++q) {
    const auto c = m.corners(q);
    BBox b;
    for (const Vec2& p : c)
      b.add(p);
    size_px[q] = std::sqrt(std::abs(0.5 * cross(c[2] - c[0], c[3] - c[1]))) * v.s;
    if (!v.visible(b)) continue;
    v.move(cr, c[0]), v.line(cr, c[1]), v.line(cr, c[2]), v.line(cr, c[3]);
    cairo_close_path(cr);
    set_rgb(cr, class_colour(static_cast<int>(q)));
    cairo_fill(cr);
  }
  const double block_px = median(size_px);
  const EdgeList edges = unique_edges(m.quads);
  const double w = block_width(block_px);
  if (style.draw_block_edges) {
    edge_paths(cr, v, m.xy, edges, false);
    stroke(cr, kEdge, 1.0, w);
  }
  edge_paths(cr, v, m.xy, edges, true);
  stroke(cr, kEdge, 1.0, std::min(2.0 * w, w + 1.5));
  draw_coast(cr, v, coast, block_px);
}

} // namespace detail

void render_mesh_png(const std::string& path, const OceanMesh& mesh, const std::vector<double>* cell_values,
                     const Coastline* coast, const PictureStyle& style, std::string_view title) {
  detail::check_style(style);
  detail::check_mesh(mesh, cell_values);
  const BBox world = detail::view_box(detail::mesh_box(mesh), style);
  std::optional<detail::ValueMap> vmap;
  if (cell_values) vmap = detail::value_map(*cell_values, style);
  detail::single_figure(
      path, world, detail::km_per_unit(mesh.crs, world), style, title, vmap.has_value(),
      [&](cairo_t* cr, const detail::View& v) {
        detail::draw_mesh(cr, v, mesh, cell_values, vmap ? &*vmap : nullptr, coast, style);
      },
      [&](cairo_t* cr, const detail::View& v, double y, double font) {
        if (!vmap) return;
        const double w = std::min(0.35 * v.pw, 30.0 * font);
        detail::colour_bar(cr, *vmap, style.value_label, style.width - 0.9 * font - 4.0 * font - w, y + 2.0 * font, w,
                           font);
      });
}

void render_quads_png(const std::string& path, const QuadMesh& mesh, const Coastline* coast, const PictureStyle& style,
                      std::string_view title) {
  detail::check_style(style);
  detail::check_quads(mesh);
  const BBox world = detail::view_box(detail::quads_box(mesh), style);
  detail::single_figure(
      path, world, detail::km_per_unit(mesh.crs, world), style, title, false,
      [&](cairo_t* cr, const detail::View& v) { detail::draw_quads(cr, v, mesh, coast, style); }, detail::no_footer);
}

} // namespace bsgen::draw
