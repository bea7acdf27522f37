// The solver's lattice kernel (solve/lattice.hpp) against the general kernel on generated grids with masks: the same
// scheme at both orders (the second-order reconstruction from the lattice neighbours), so the same states to
// round-off, the vector rows' builds against each other, and the refusals where a lattice does not apply.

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

TEST(SolveLattice, VectorRowsGiveTheGeneralKernelsStates) {
  // The vector rows (nonlinear): a masked archipelago grid (walls inside fragments) and the tidal inlet (open sea, a
  // shallow throat with fronts), both orders, quadratic, hybrid, linear and no friction, viscosity, Coriolis. The
  // lattice kernel's states equal the general kernel's (the grids' cells have their sides in lattice order, so to
  // the bit), and every build of the rows (AVX-512, AVX2, generic) gives the same bits.
  struct Case {
    const char* example;
    double size;
    int blocks, n;
  };
  for (const Case& k : {Case{"archipelago", 3000.0, 40, 9}, Case{"inlet", 100.0, 16, 9}}) {
    const GridCase c = grid_case(k.example, k.size, k.blocks, k.n);
    const Distribution serial(c.sw);
    const LatticeKernel lk(c.sw, c.layout, serial);
    const EdgeTide tide(c.sw, uniform_tide(c.sw, {"M2", 2.0 * M_PI / 44712.0, 1.0, 0.0}, 1.0, 30.0), 0.0, 0.0, 600.0);
    struct Physics {
      int order;
      FrictionLaw friction;
      double viscosity;
    };
    for (const Physics ph : {Physics{1, FrictionLaw::Quadratic, 0.0}, Physics{2, FrictionLaw::Quadratic, 0.0},
                             Physics{2, FrictionLaw::Hybrid, 0.0}, Physics{1, FrictionLaw::None, 0.0},
                             Physics{2, FrictionLaw::Quadratic, 5.0}, Physics{1, FrictionLaw::Linear, 5.0}}) {
      SolverOptions o;
      o.order = ph.order;
      o.friction = ph.friction;
      o.tau = 1e-4;
      o.viscosity = ph.viscosity;
      o.coriolis = 1e-4;
      ShallowWaterSolver general(c.sw, tide, o);
      general.advance_to(600.0);
      double eta_scale = 0.0;
      for (double e : general.state().eta)
        eta_scale = std::max(eta_scale, std::abs(e));
      ASSERT_GT(eta_scale, 0.05) << k.example << ": the tide has come in";
      // Every build of the rows for one configuration per order (each build costs a run).
      const bool all_builds = ph.friction == FrictionLaw::Quadratic;
      std::vector<SwState> by_isa;
      for (const int simd : {-1, 0, 1, 2}) {
        if (simd >= 0 && !all_builds) break;
        o.simd = simd;
        ShallowWaterSolver lattice(c.sw, tide, o, nullptr, &lk);
        EXPECT_STRNE(lattice.lattice_path(), "scalar");
        lattice.advance_to(600.0);
        by_isa.push_back(lattice.state());
      }
      const double de = max_difference(general.state().eta, by_isa[0].eta);
      std::printf("%s order %d friction %d viscosity %g: max |general - rows| eta %.2g of %.2g m\n", k.example,
                  ph.order, static_cast<int>(ph.friction), ph.viscosity, de, eta_scale);
      EXPECT_LE(de, 1e-12 * eta_scale) << k.example << " order " << ph.order;
      EXPECT_LE(max_difference(general.state().qx, by_isa[0].qx), 1e-12) << k.example << " order " << ph.order;
      for (std::size_t i = 1; i < by_isa.size(); ++i) {
        EXPECT_EQ(by_isa[i].eta, by_isa[0].eta) << k.example << " build " << i;
        EXPECT_EQ(by_isa[i].qx, by_isa[0].qx) << k.example << " build " << i;
        EXPECT_EQ(by_isa[i].qy, by_isa[0].qy) << k.example << " build " << i;
      }
    }
  }
}

TEST(SolveLattice, TakesItsScalarLoopsWhereTheRowsDoNotApply) {
  const GridCase c = grid_case("harbour", 0.0, 12, 5);
  const Distribution serial(c.sw);
  const LatticeKernel lk(c.sw, c.layout, serial);
  const EdgeTide tide(c.sw, uniform_tide(c.sw, {"M2", 2.0 * M_PI / 44712.0, 1.0, 0.0}, 0.5, 30.0), 0.0, 0.0, 600.0);
  SolverOptions o;
  EXPECT_STRNE(ShallowWaterSolver(c.sw, tide, o, nullptr, &lk).lattice_path(), "scalar");
  EXPECT_STREQ(ShallowWaterSolver(c.sw, tide, o).lattice_path(), "");
  o.linear = true;
  EXPECT_STREQ(ShallowWaterSolver(c.sw, tide, o, nullptr, &lk).lattice_path(), "scalar");
  o.linear = false;
  o.order = 1;
  o.friction = FrictionLaw::Hybrid;
  EXPECT_STREQ(ShallowWaterSolver(c.sw, tide, o, nullptr, &lk).lattice_path(), "scalar");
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
