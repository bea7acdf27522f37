#include "bsgen/metrics/fidelity.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "bsgen/core/side_by_side.hpp"
#include "bsgen/fields/triangle_locator.hpp"
#include "bsgen/mesh/ocean_mesh.hpp"

namespace bsgen {
namespace {

struct Sample {
  double d = 0.0;
  double rel = 0.0;
};

DistanceStats summarise(std::vector<Sample>& s) {
  DistanceStats out;
  out.samples = s.size();
  if (s.empty()) return out;
  double sum = 0, sum_rel = 0;
  for (const Sample& x : s) {
    out.max = std::max(out.max, x.d);
    out.max_relative = std::max(out.max_relative, x.rel);
    sum += x.d;
    sum_rel += x.rel;
  }
  out.mean = sum / s.size();
  out.mean_relative = sum_rel / s.size();
  const std::size_t k = std::min(s.size() - 1, static_cast<std::size_t>(std::ceil(0.95 * s.size())) - 1);
  std::vector<double> v(s.size());
  for (std::size_t i = 0; i < s.size(); ++i)
    v[i] = s[i].d;
  std::nth_element(v.begin(), v.begin() + k, v.end());
  out.p95 = v[k];
  for (std::size_t i = 0; i < s.size(); ++i)
    v[i] = s[i].rel;
  std::nth_element(v.begin(), v.begin() + k, v.end());
  out.p95_relative = v[k];
  return out;
}

/// Distances from the ends and midpoints of `from`'s segments to `to`, absolute and over h at the sample.
DistanceStats sample_distances(const Coastline& from, const Coastline& to, const ScalarGrid& size) {
  const auto& segs = from.segments();
  std::vector<Sample> s(segs.size() * 2);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const Vec2 points[2] = {segs[i].a, 0.5 * (segs[i].a + segs[i].b)};
    for (int k = 0; k < 2; ++k) {
      const double d = to.nearest(points[k]).distance, h = size.value(points[k]);
      s[2 * i + k] = {d, h > 0 ? d / h : 0.0};
    }
  }
  return summarise(s);
}

/// Winding-number test against one loop (exact enough for sampling; points on the loop may go either way).
bool inside_loop(const Coastline& coast, const CoastLoop& loop, Vec2 p) {
  int wn = 0;
  for (int i = loop.first; i < loop.first + loop.count; ++i) {
    const Vec2 a = coast.segments()[i].a, b = coast.segments()[i].b;
    const double side = (b.x - a.x) * (p.y - a.y) - (p.x - a.x) * (b.y - a.y);
    if (a.y <= p.y) {
      if (b.y > p.y && side > 0) ++wn;
    } else if (b.y <= p.y && side < 0) {
      --wn;
    }
  }
  return wn != 0;
}

} // namespace

Fidelity measure_fidelity(std::span<const Vec2> nodes, std::span<const std::array<int, 3>> triangles,
                          std::span<const std::uint8_t> active, const Coastline& coast, const ScalarGrid& size,
                          double island_min_elements) {
  if (active.size() != triangles.size()) throw std::invalid_argument("measure_fidelity: active size mismatch");
  Fidelity f;
  // The active region as a mesh (compact node numbering) and its boundary as a Coastline.
  OceanMesh act;
  std::vector<int> map(nodes.size(), -1);
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    if (!active[t]) continue;
    std::array<int, 3> tri{};
    for (int k = 0; k < 3; ++k) {
      int& m = map[triangles[t][k]];
      if (m < 0) {
        m = static_cast<int>(act.xy.size());
        act.xy.push_back(nodes[triangles[t][k]]);
      }
      tri[k] = m;
    }
    act.triangles.push_back(tri);
  }
  act.depth.assign(act.xy.size(), 0.0);
  if (act.triangles.empty() || coast.empty()) return f;
  // The active boundary and its distances, and a spatial index of the whole grid (10⁵–10⁶ triangles): two
  // independent jobs, one per core. A lattice point is covered when an active grid triangle holds it (locate_if: no
  // second index over the active triangles).
  OceanMesh full;
  full.xy.assign(nodes.begin(), nodes.end());
  full.triangles.assign(triangles.begin(), triangles.end());
  full.depth.assign(full.xy.size(), 0.0);
  std::optional<TriangleLocator> all_index;
  const std::vector<std::function<void()>> jobs{[&] {
                                                  const Coastline grid_coast = build_coastline(act);
                                                  f.grid_to_coast = sample_distances(grid_coast, coast, size);
                                                  f.coast_to_grid = sample_distances(coast, grid_coast, size);
                                                },
                                                [&] { all_index.emplace(full); }};
  run_jobs(jobs);
  f.hausdorff = std::max(f.grid_to_coast.max, f.coast_to_grid.max);
  f.hausdorff_relative = std::max(f.grid_to_coast.max_relative, f.coast_to_grid.max_relative);

  // Islands.
  const TriangleLocator& all = *all_index;
  const auto& loops = coast.loops();
  std::vector<int> state(loops.size(), 0); // 0 not an island, 1 too small, 2 visible, 3 missing
  std::vector<double> elems(loops.size(), 0.0), cov(loops.size(), 0.0);
#pragma omp parallel for schedule(dynamic)
  for (std::size_t l = 0; l < loops.size(); ++l) {
    const CoastLoop& L = loops[l];
    if (!L.is_island()) continue;
    BBox box;
    for (int i = L.first; i < L.first + L.count; ++i)
      box.add(coast.segments()[i].a);
    constexpr int kLattice = 32;
    int inside = 0, uncovered = 0;
    double grid_area = 0;
    int located = 0;
    for (int i = 0; i < kLattice; ++i)
      for (int j = 0; j < kLattice; ++j) {
        const Vec2 p{box.lo.x + (i + 0.5) / kLattice * (box.hi.x - box.lo.x),
                     box.lo.y + (j + 0.5) / kLattice * (box.hi.y - box.lo.y)};
        if (!inside_loop(coast, L, p)) continue;
        ++inside;
        const int t = all.locate(p);
        if (t < 0 || (!active[t] && all.locate_if(p, [&](int u) { return active[u] != 0; }) < 0)) ++uncovered;
        if (t >= 0) {
          const auto& tr = triangles[t];
          grid_area += 0.5 * std::fabs(cross(nodes[tr[1]] - nodes[tr[0]], nodes[tr[2]] - nodes[tr[0]]));
          ++located;
        }
      }
    if (inside == 0 || located == 0) {
      state[l] = 1; // outside the grid altogether, or too thin to sample: not judged
      continue;
    }
    const double element = grid_area / located;
    // Thin islands (barrier islands, spits) narrower than an element cannot be a hole of elements whatever their
    // area: require the mean width 2A/P to reach the element's edge length too.
    double perimeter = 0;
    for (int i = L.first; i < L.first + L.count; ++i)
      perimeter += norm(coast.segments()[i].b - coast.segments()[i].a);
    const double edge = std::sqrt(element * 4.0 / std::sqrt(3.0));
    if (-L.signed_area < island_min_elements * element || 2.0 * -L.signed_area / perimeter < edge) {
      state[l] = 1;
      continue;
    }
    state[l] = 2 * uncovered >= inside ? 2 : 3;
    elems[l] = -L.signed_area / element;
    cov[l] = 1.0 - double(uncovered) / inside;
  }
  for (std::size_t l = 0; l < loops.size(); ++l) {
    if (state[l] == 0) continue;
    ++f.islands.islands;
    if (state[l] >= 2) ++f.islands.resolvable;
    if (state[l] == 2) ++f.islands.visible;
    if (state[l] == 3) {
      f.islands.missing.push_back(static_cast<int>(l));
      f.islands.missing_area.push_back(-loops[l].signed_area);
      f.islands.missing_elements.push_back(elems[l]);
      f.islands.missing_covered.push_back(cov[l]);
    }
  }
  return f;
}

} // namespace bsgen
