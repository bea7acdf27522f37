#include "bsgen/fields/size_field.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include <omp.h>

#include "bsgen/core/error.hpp"

namespace bsgen {
namespace {

// Node counts for a side of length `len` at spacing ≤ s (as doubles so that absurd spacings cannot overflow).
double nodes_for(double len, double s) { return std::ceil(len / s) + 1.0; }

} // namespace

std::vector<double> vertex_mean_edge_length(const OceanMesh& mesh) {
  const std::size_t nv = mesh.xy.size();
  // Vertex → triangle incidence in CSR form.
  std::vector<int> start(nv + 1, 0);
  for (const auto& t : mesh.triangles)
    for (int v : t)
      ++start[static_cast<std::size_t>(v) + 1];
  for (std::size_t v = 0; v < nv; ++v)
    start[v + 1] += start[v];
  std::vector<int> incident(static_cast<std::size_t>(start[nv]));
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
      for (int v : mesh.triangles[t])
        incident[static_cast<std::size_t>(fill[v]++)] = static_cast<int>(t);
  }
  std::vector<double> h(nv, 0.0);
#pragma omp parallel
  {
    std::vector<int> nb;
#pragma omp for schedule(dynamic, 1024)
    for (std::ptrdiff_t v = 0; v < static_cast<std::ptrdiff_t>(nv); ++v) {
      nb.clear();
      for (int k = start[v]; k < start[v + 1]; ++k)
        for (int w : mesh.triangles[incident[k]])
          if (w != v) nb.push_back(w);
      // Sorted so that duplicates (interior edges appear in two triangles) go and the sum order is fixed.
      std::sort(nb.begin(), nb.end());
      nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
      double sum = 0.0;
      for (int w : nb)
        sum += distance(mesh.xy[v], mesh.xy[w]);
      h[v] = nb.empty() ? 0.0 : sum / static_cast<double>(nb.size());
    }
  }
  return h;
}

ScalarGrid field_grid(const OceanMesh& mesh, const std::vector<double>& vertex_h, const FieldOptions& o) {
  if (mesh.triangles.empty()) throw OptionError("background fields need a mesh with triangles");
  if (o.max_nodes < 4 || !(o.cells_per_min_h > 0.0) || !(o.small_h_quantile >= 0.0 && o.small_h_quantile <= 1.0) ||
      o.min_nodes_per_side < 2 || !(o.margin >= 0.0) || o.nx < 0 || o.ny < 0)
    throw OptionError("invalid background field options (max_nodes >= 4, cells_per_min_h > 0, quantile in [0,1], "
                      "min_nodes_per_side >= 2, margin >= 0, nx/ny >= 0)");
  BBox box;
  for (const auto& t : mesh.triangles)
    for (int v : t)
      box.add(mesh.xy[v]);
  const Vec2 range = box.size();
  box.lo -= range * o.margin;
  box.hi += range * o.margin;
  if (o.nx > 0 && o.ny > 0) return ScalarGrid(box, std::max(o.nx, 2), std::max(o.ny, 2));

  const Vec2 span = box.size();
  std::vector<double> hs;
  hs.reserve(vertex_h.size());
  for (double v : vertex_h)
    if (v > 0.0 && std::isfinite(v)) hs.push_back(v);
  double s = std::max(span.x, span.y); // fallback: the min_nodes_per_side bound decides
  if (!hs.empty()) {
    const auto k = static_cast<std::size_t>(o.small_h_quantile * static_cast<double>(hs.size() - 1));
    std::nth_element(hs.begin(), hs.begin() + static_cast<std::ptrdiff_t>(k), hs.end());
    s = hs[k] / o.cells_per_min_h;
  }
  const double cap = o.max_nodes;
  if (nodes_for(span.x, s) * nodes_for(span.y, s) > cap) {
    s = std::sqrt(span.x * span.y / cap);
    while (nodes_for(span.x, s) * nodes_for(span.y, s) > cap)
      s *= 1.01;
  }
  const double lo_n = o.min_nodes_per_side;
  double nx = std::max(nodes_for(span.x, s), lo_n);
  double ny = std::max(nodes_for(span.y, s), lo_n);
  // Multigrid-friendly counts: nx−1 and ny−1 multiples of 2^L so that the harmonic extension can halve the grid L
  // times down to 16–32 cells on the shorter side; rounded up unless that breaks the node cap.
  const double shorter = std::min(nx, ny) - 1.0;
  const double m = shorter >= 32.0 ? std::exp2(std::floor(std::log2(shorter / 16.0))) : 1.0;
  auto up = [m](double n) { return std::ceil((n - 1.0) / m) * m + 1.0; };
  auto down = [m](double n) { return std::max(std::floor((n - 1.0) / m), 1.0) * m + 1.0; };
  if (up(nx) * up(ny) <= cap || m == 1.0) {
    nx = up(nx), ny = up(ny);
  } else {
    nx = down(nx), ny = down(ny);
  }
  return ScalarGrid(box, static_cast<int>(nx), static_cast<int>(ny));
}

namespace {

// rasterise for K value arrays at once (the geometry, node ranges and barycentrics are shared). Per triangle and grid
// column the barycentric coordinates are affine in the row index, so they are stepped instead of recomputed (no
// division per node); a node counts as inside when all three are ≥ −1e−12 (nodes on an edge belong to the triangle).
template <std::size_t K>
std::size_t rasterise_k(const OceanMesh& mesh, const std::array<const std::vector<double>*, K>& values,
                        const std::array<ScalarGrid*, K>& grids, std::vector<std::uint8_t>& fixed) {
  const ScalarGrid& grid = *grids[0];
  fixed.assign(grid.values().size(), 0);
  constexpr double kEps = 1e-12;
  const BBox& gb = grid.box();
  const double hx = grid.hx(), hy = grid.hy();
  const int ny = grid.ny();
  std::array<double*, K> out;
  for (std::size_t q = 0; q < K; ++q)
    out[q] = grids[q]->values().data();
  std::size_t count = 0;
  for (const auto& t : mesh.triangles) {
    const Vec2 a = mesh.xy[t[0]], b = mesh.xy[t[1]], c = mesh.xy[t[2]];
    const double area2 = orient2d(a, b, c);
    if (!(area2 > 0.0)) continue; // OceanMesh invariant: CCW and non-degenerate; skip anything else
    // Index ranges widened by one node: the barycentric test decides, so round-off in the division cannot drop a
    // node lying on the triangle's bounding box.
    const int i0 = std::max(0, static_cast<int>(std::ceil((std::min({a.x, b.x, c.x}) - gb.lo.x) / hx)) - 1);
    const int i1 =
        std::min(grid.nx() - 1, static_cast<int>(std::floor((std::max({a.x, b.x, c.x}) - gb.lo.x) / hx)) + 1);
    const int j0 = std::max(0, static_cast<int>(std::ceil((std::min({a.y, b.y, c.y}) - gb.lo.y) / hy)) - 1);
    const int j1 = std::min(ny - 1, static_cast<int>(std::floor((std::max({a.y, b.y, c.y}) - gb.lo.y) / hy)) + 1);
    if (i0 > i1 || j0 > j1) continue;
    std::array<double, K> va, vb, vc;
    for (std::size_t q = 0; q < K; ++q)
      va[q] = (*values[q])[t[0]], vb[q] = (*values[q])[t[1]], vc[q] = (*values[q])[t[2]];
    // wa = orient2d(b, c, p)/area2 and wb = orient2d(c, a, p)/area2 change by these per grid row (y step).
    const double inv = 1.0 / area2;
    const double dwa = (c.x - b.x) * hy * inv;
    const double dwb = (a.x - c.x) * hy * inv;
    for (int i = i0; i <= i1; ++i) {
      const Vec2 p0 = grid.node(i, j0);
      double wa = orient2d(b, c, p0) * inv;
      double wb = orient2d(c, a, p0) * inv;
      const std::size_t col = static_cast<std::size_t>(i) * ny;
      for (int j = j0; j <= j1; ++j, wa += dwa, wb += dwb) {
        const double wc = 1.0 - wa - wb;
        if (wa < -kEps || wb < -kEps || wc < -kEps) continue;
        const std::size_t k = col + j;
        for (std::size_t q = 0; q < K; ++q)
          out[q][k] = wa * va[q] + wb * vb[q] + wc * vc[q];
        count += fixed[k] ^ 1;
        fixed[k] = 1;
      }
    }
  }
  return count;
}

// Where no grid node lies in a triangle (a grid coarser than the mesh), the nearest node of each vertex takes that
// vertex's value.
template <std::size_t K>
void fix_nearest_nodes(const OceanMesh& mesh, const std::array<const std::vector<double>*, K>& values,
                       const std::array<ScalarGrid*, K>& grids, std::vector<std::uint8_t>& fixed) {
  const ScalarGrid& grid = *grids[0];
  for (std::size_t v = 0; v < mesh.xy.size(); ++v) {
    const Vec2 p = mesh.xy[v];
    const int i = std::clamp(static_cast<int>(std::lround((p.x - grid.box().lo.x) / grid.hx())), 0, grid.nx() - 1);
    const int j = std::clamp(static_cast<int>(std::lround((p.y - grid.box().lo.y) / grid.hy())), 0, grid.ny() - 1);
    for (std::size_t q = 0; q < K; ++q)
      grids[q]->at(i, j) = (*values[q])[v];
    fixed[grid.index(i, j)] = 1;
  }
}

} // namespace

std::size_t rasterise(const OceanMesh& mesh, const std::vector<double>& values, ScalarGrid& grid,
                      std::vector<std::uint8_t>& fixed) {
  return rasterise_k<1>(mesh, {&values}, {&grid}, fixed);
}

ScalarGrid build_field(const OceanMesh& mesh, const std::vector<double>& values, const ScalarGrid& geometry,
                       const HarmonicOptions& options, HarmonicResult* report) {
  ScalarGrid grid(geometry.box(), geometry.nx(), geometry.ny());
  std::vector<std::uint8_t> fixed;
  if (rasterise(mesh, values, grid, fixed) == 0) fix_nearest_nodes<1>(mesh, {&values}, {&grid}, fixed);
  const HarmonicResult r = harmonic_extension(grid, fixed, options);
  if (report) *report = r;
  return grid;
}

RasterisedFields rasterise_fields(const OceanMesh& mesh, const FieldOptions& options) {
  if (mesh.crs.kind == CoordinateKind::Geographic)
    throw OptionError("background fields need metric coordinates; project the geographic mesh first");
  const std::vector<double> h = vertex_mean_edge_length(mesh);
  // field_grid's grid (all zero) becomes the size field: one 8 MB grid less to allocate and fill at 10⁶ nodes.
  ScalarGrid geometry = field_grid(mesh, h, options);
  ScalarGrid depth(geometry.box(), geometry.nx(), geometry.ny());
  RasterisedFields r{{std::move(geometry), std::move(depth)}, {}};
  // One rasterisation for both fields (same triangles, same barycentrics).
  const std::array<const std::vector<double>*, 2> values{&h, &mesh.depth};
  const std::array<ScalarGrid*, 2> grids{&r.fields.size, &r.fields.depth};
  if (rasterise_k<2>(mesh, values, grids, r.fixed) == 0) fix_nearest_nodes<2>(mesh, values, grids, r.fixed);
  return r;
}

MeshFields build_fields(const OceanMesh& mesh, const FieldOptions& options) {
  RasterisedFields r = rasterise_fields(mesh, options);
  MeshFields& f = r.fields;
  // Each solve is serial and the pair solve gives bit-identical fields, so the result does not depend on the thread
  // count: with two threads one field each (no fine-grained barriers, which cost a scheduler slice each on a loaded
  // machine), with one thread both fields in one SIMD solve.
  if (omp_get_max_threads() >= 2) {
#pragma omp parallel for num_threads(2) schedule(static, 1)
    for (int which = 0; which < 2; ++which)
      harmonic_extension(which == 0 ? f.size : f.depth, r.fixed, options.harmonic);
  } else {
    harmonic_extension_pair(f.size, f.depth, r.fixed, options.harmonic);
  }
  return std::move(r.fields);
}

} // namespace bsgen
