#pragma once
// Tidal elevation on the open-sea boundary: the constituents of a fort.15 (NBFR loop) with amplitude and phase per
// open-boundary node (fort.15 EMO/EFA tables, else the fort.17 groups), and their evaluation per boundary edge:
//   η(t) = ramp(t) · Σ_k FF_k · A_k · cos(ω_k (t − t_ref) + FACE_k − EFA_k)      (ADCIRC's convention)
// with ramp(t) = tanh(2 t / T_ramp) (ADCIRC NRAMP = 1, T_ramp = DRAMP days) or 1.

#include <string>
#include <vector>

#include "bsgen/core/error.hpp"
#include "bsgen/io/fort15.hpp"
#include "bsgen/io/fort17.hpp"
#include "bsgen/mesh/ocean_mesh.hpp"
#include "bsgen/solve/sw_mesh.hpp"

namespace bsgen {

struct TideConstituent {
  std::string name;
  double frequency = 0.0;           ///< rad/s
  double nodal_factor = 1.0;        ///< FF
  double equilibrium_arg_deg = 0.0; ///< FACE
};

/// Amplitude and phase per constituent and mesh node; nodes off the open boundary have has_value 0.
struct NodeTide {
  std::vector<TideConstituent> constituents;
  std::vector<std::vector<double>> amplitude; ///< [constituent][node] (m)
  std::vector<std::vector<double>> phase_deg; ///< [constituent][node]
  std::vector<char> has_value;                ///< per node
};

/// The open-boundary forcing of `mesh` from its fort.15 (and fort.17):
///  - fort.15 EMO/EFA tables: rows in NETA order = the nodes of the segments with source OpenList, concatenated;
///  - else fort.17 groups, when f17 has as many as the fort.15 has constituents: each sea edge's value goes to both
///    of its nodes (a node on two edges takes the complex mean);
///  - else no values (a warning; the open boundary then holds η = 0).
/// f15 null: no constituents. Throws InputError (file f15_path) when the table length differs from the OpenList
/// node count, or a fort.17 sea edge names a node outside the mesh.
NodeTide node_tide_from_files(const OceanMesh& mesh, const io::Fort15* f15, const std::string& f15_path,
                              const io::Fort17* f17, Diagnostics& diag);

/// One constituent of given amplitude and phase on every node of every OpenSea boundary edge (tests, examples).
NodeTide uniform_tide(const SwMesh& mesh, const TideConstituent& constituent, double amplitude, double phase_deg);

/// The forcing evaluated per open-sea edge of a solver mesh.
class EdgeTide {
public:
  EdgeTide() = default;
  /// Edge coefficients from the node values: the mean of the two end nodes' complex values A·e^{−iφ}; a node without
  /// a value takes the other end's; neither: 0 (counted in missing_edges()). Precondition: tide arrays sized to
  /// mesh.nodes (or no constituents).
  /// `t_ref_s`: REFTIM in seconds; `t_start_s`: STATIM in seconds (the model time of the solver's t = 0);
  /// `ramp_s`: ramp duration (≤ 0: no ramp).
  EdgeTide(const SwMesh& mesh, const NodeTide& tide, double t_start_s, double t_ref_s, double ramp_s);

  /// η at open edge slot `slot` (see slot_of_edge) at solver time t (seconds since the start).
  double elevation(int slot, double t) const;
  /// elevation(slot, t) for every slot (the trigonometry once per constituent); `out` is resized.
  void elevations(double t, std::vector<double>& out) const;
  /// Per mesh edge: its slot, or −1 when the edge is not OpenSea.
  const std::vector<int>& slot_of_edge() const { return slot_; }
  int missing_edges() const { return missing_; }
  double ramp(double t) const;

private:
  std::vector<TideConstituent> constituents_;
  std::vector<int> slot_;
  std::vector<std::vector<double>> cos_, sin_; ///< [constituent][slot]: A cos φ, A sin φ
  double t_start_ = 0.0, t_ref_ = 0.0, ramp_ = 0.0;
  int missing_ = 0;
};

} // namespace bsgen
