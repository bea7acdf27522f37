// The solver's lattice kernel (solve/lattice.hpp) against the general kernel on generated grids with masks: the same
// scheme at both orders (the second-order reconstruction from the lattice neighbours), so the same states to
// round-off, and the refusals where a lattice does not apply.

#include <gtest/gtest.h>

#include <cmath>

#include "bsgen/core/error.hpp"
#include "bsgen/examples/example_domains.hpp"
#include "bsgen/output/adcirc_output.hpp"
#include "bsgen/pipeline/generate.hpp"
#include "bsgen/solve/lattice.hpp"
#include "bsgen/solve/shallow_water.hpp"

namespace bsgen {
namespace {

struct GridCase {
  GeneratedGrid g;
  SwMesh sw;
  LatticeLayout layout;
};

GridCase grid_case(const char* example, double size, int blocks, int n) {
  const OceanMesh mesh = make_example({example, size, 1});
  Options o;
  o.blocks = blocks;
  o.refine.n = n;
  GridCase c{generate_grid(mesh, o), {}, {}};
  c.sw = build_sw_mesh(output::active_mesh(c.g, mesh.crs));
  std::vector<int> faces, mask;
  for (const auto& t : c.g.grid.triangles())
    faces.insert(faces.end(), t.begin(), t.end());
  for (const auto a : c.g.adapt.active)
    mask.push_back(a ? 0 : 1);
  c.layout = lattice_layout(c.g.grid.num_fragments(), c.g.grid.n, faces, mask, c.g.grid.xy.size());
  return c;
}

double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

TEST(SolveLattice, MatchesTheGeneralKernelOnAMaskedGrid) {
  // The archipelago: islands cut out by masks, so the lattice has walls inside fragments as well as on their sides.
  const GridCase c = grid_case("archipelago", 3000.0, 40, 9);
  std::size_t masked = 0;
  for (int cell : c.layout.face_cell)
    masked += cell < 0;
  ASSERT_GT(masked, 0u);
  const Distribution serial(c.sw);
  const LatticeKernel lk(c.sw, c.layout, serial);
  EXPECT_EQ(lk.fragments().size(), 40u);
  std::size_t interior = 0, special = 0;
  for (auto b : lk.interior())
    interior += b;
  for (const auto& s : lk.special())
    special += s.size();
  EXPECT_GT(interior, 4 * special) << "most fluxes come from index arithmetic";
  // Every solver edge is a lattice slot exactly once (interior) or once per fragment side holding it (special).
  EXPECT_LE(c.sw.edges.size(), interior + special);

  const EdgeTide tide(c.sw, uniform_tide(c.sw, {"M2", 2.0 * M_PI / 44712.0, 1.0, 0.0}, 0.5, 30.0), 0.0, 0.0, 600.0);
  for (const int order : {1, 2})
    for (const bool linear : {false, true}) {
      SolverOptions o;
      o.order = order;
      o.linear = linear;
      o.friction = linear ? FrictionLaw::Linear : FrictionLaw::Hybrid;
      o.tau = 1e-4;
      o.coriolis = 1e-4;
      o.viscosity = linear ? 0.0 : 10.0;
      ShallowWaterSolver general(c.sw, tide, o), lattice(c.sw, tide, o, nullptr, &lk);
      const long steps = general.advance_to(1200.0);
      EXPECT_EQ(lattice.advance_to(1200.0), steps);
      double eta_scale = 0.0, q_scale = 0.0;
      for (std::size_t k = 0; k < c.sw.num_cells(); ++k) {
        eta_scale = std::max(eta_scale, std::abs(general.state().eta[k]));
        q_scale = std::max(q_scale, std::hypot(general.state().qx[k], general.state().qy[k]));
      }
      ASSERT_GT(eta_scale, 0.01) << "the tide has come in";
      const double de = max_difference(general.state().eta, lattice.state().eta);
      std::printf("order %d %s: max |general - lattice| eta %.2g of %.2g m\n", order, linear ? "linear" : "nonlinear",
                  de, eta_scale);
      EXPECT_LT(de, 1e-9 * eta_scale) << order << " " << linear;
      EXPECT_LT(max_difference(general.state().qx, lattice.state().qx), 1e-9 * q_scale) << order << " " << linear;
      EXPECT_LT(max_difference(general.state().qy, lattice.state().qy), 1e-9 * q_scale) << order << " " << linear;
    }
}

TEST(SolveLattice, RefusesALayoutThatIsNotTheMeshs) {
  const GridCase c = grid_case("harbour", 0.0, 12, 5);
  const Distribution serial(c.sw);
  LatticeLayout wrong = c.layout;
  for (int& v : wrong.face_first_node)
    if (v >= 0) v = (v + 1) % static_cast<int>(c.sw.nodes.size());
  EXPECT_THROW(LatticeKernel(c.sw, wrong, serial), InputError);
  LatticeLayout short_layout = c.layout;
  short_layout.face_cell.pop_back();
  EXPECT_THROW(LatticeKernel(c.sw, short_layout, serial), InputError);
  EXPECT_THROW(lattice_layout(12, 6, {}, {}, 0), InputError);
}

TEST(SolveLattice, NeedsWholeFragmentsPerProcess) {
  const GridCase c = grid_case("harbour", 0.0, 12, 5);
  // Two processes that split every fragment by cell parity (bookkeeping only: no MPI).
  std::vector<int> owner(c.sw.num_cells());
  for (std::size_t k = 0; k < owner.size(); ++k)
    owner[k] = static_cast<int>(k % 2);
  const Distribution split(c.sw, owner, 0, 2, false);
  EXPECT_THROW(LatticeKernel(c.sw, c.layout, split), OptionError);
  // By whole fragments, each process gets its own.
  std::vector<int> by_fragment(c.sw.num_cells());
  for (std::size_t f = 0; f < c.layout.face_cell.size(); ++f)
    if (const int cell = c.layout.face_cell[f]; cell >= 0) by_fragment[cell] = f / (2 * 4 * 4) < 6 ? 0 : 1;
  const Distribution halves(c.sw, by_fragment, 1, 2, false);
  const LatticeKernel lk(c.sw, c.layout, halves);
  EXPECT_EQ(lk.fragments(), (std::vector<int>{6, 7, 8, 9, 10, 11}));
}

} // namespace
} // namespace bsgen
