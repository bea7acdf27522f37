#include "bsgen/solve/tidal_forcing.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

namespace bsgen {

namespace {

constexpr double kRadPerDegree = M_PI / 180.0;

NodeTide empty_tide(const OceanMesh& mesh, const io::Fort15& f15) {
  NodeTide t;
  for (const auto& c : f15.boundary_forcing)
    t.constituents.push_back({c.name, c.frequency, c.nodal_factor, c.equilibrium_arg_deg});
  t.amplitude.assign(t.constituents.size(), std::vector<double>(mesh.num_nodes(), 0.0));
  t.phase_deg = t.amplitude;
  t.has_value.assign(mesh.num_nodes(), 0);
  return t;
}

} // namespace

NodeTide node_tide_from_files(const OceanMesh& mesh, const io::Fort15* f15, const std::string& f15_path,
                              const io::Fort17* f17, Diagnostics& diag) {
  if (f15 == nullptr) {
    NodeTide t;
    t.has_value.assign(mesh.num_nodes(), 0);
    return t;
  }
  NodeTide t = empty_tide(mesh, *f15);
  const std::size_t nc = t.constituents.size();
  if (nc == 0) return t;
  if (f15->has_forcing_tables) {
    std::vector<int> open;
    for (const auto& s : mesh.segments)
      if (s.source == SegmentSource::OpenList) open.insert(open.end(), s.nodes.begin(), s.nodes.end());
    for (std::size_t c = 0; c < nc; ++c) {
      const auto& bf = f15->boundary_forcing[c];
      if (bf.amplitude.size() != open.size())
        throw InputError(f15_path, 0,
                         "constituent " + bf.name + " has " + std::to_string(bf.amplitude.size()) +
                             " EMO/EFA lines but the mesh has " + std::to_string(open.size()) + " open-boundary nodes");
      for (std::size_t i = 0; i < open.size(); ++i) {
        t.amplitude[c][open[i]] = bf.amplitude[i];
        t.phase_deg[c][open[i]] = bf.phase_deg[i];
        t.has_value[open[i]] = 1;
      }
    }
    return t;
  }
  if (f17 != nullptr && f17->constituents.size() == nc) {
    // Complex means per node: a node shared by two sea edges gets both values averaged.
    std::vector<std::vector<std::complex<double>>> sum(nc, std::vector<std::complex<double>>(mesh.num_nodes()));
    std::vector<int> count(mesh.num_nodes(), 0);
    for (std::size_t i = 0; i < f17->sea.size(); ++i) {
      const auto& e = f17->edges.at(f17->sea[i]);
      for (int n : e.nodes) {
        if (n < 0 || static_cast<std::size_t>(n) >= mesh.num_nodes())
          throw InputError(f15_path, 0, "fort.17 sea edge names node " + std::to_string(n + 1) + " outside the mesh");
        ++count[n];
        for (std::size_t c = 0; c < nc; ++c)
          sum[c][n] += std::polar(f17->constituents[c].emo.at(i), f17->constituents[c].efa.at(i) * kRadPerDegree);
      }
    }
    for (std::size_t n = 0; n < mesh.num_nodes(); ++n) {
      if (count[n] == 0) continue;
      t.has_value[n] = 1;
      for (std::size_t c = 0; c < nc; ++c) {
        const std::complex<double> z = sum[c][n] / static_cast<double>(count[n]);
        t.amplitude[c][n] = std::abs(z);
        t.phase_deg[c][n] = std::arg(z) / kRadPerDegree;
      }
    }
    return t;
  }
  diag.warn(f15_path, 0,
            "no EMO/EFA tables and no matching fort.17 forcing: the open boundary is held at zero elevation");
  return t;
}

NodeTide uniform_tide(const SwMesh& mesh, const TideConstituent& constituent, double amplitude, double phase_deg) {
  NodeTide t;
  t.constituents = {constituent};
  t.amplitude.assign(1, std::vector<double>(mesh.nodes.size(), 0.0));
  t.phase_deg = t.amplitude;
  t.has_value.assign(mesh.nodes.size(), 0);
  for (const auto& e : mesh.edges)
    if (e.kind == BoundaryKind::OpenSea)
      for (int n : {e.node_a, e.node_b}) {
        t.amplitude[0][n] = amplitude;
        t.phase_deg[0][n] = phase_deg;
        t.has_value[n] = 1;
      }
  return t;
}

EdgeTide::EdgeTide(const SwMesh& mesh, const NodeTide& tide, double t_start_s, double t_ref_s, double ramp_s)
    : constituents_(tide.constituents), t_start_(t_start_s), t_ref_(t_ref_s), ramp_(ramp_s) {
  const std::size_t nc = constituents_.size();
  slot_.assign(mesh.edges.size(), -1);
  cos_.assign(nc, {});
  sin_.assign(nc, {});
  int slots = 0;
  for (std::size_t e = 0; e < mesh.edges.size(); ++e) {
    const SwEdge& edge = mesh.edges[e];
    if (edge.kind != BoundaryKind::OpenSea) continue;
    slot_[e] = slots++;
    const bool ha = nc > 0 && tide.has_value[edge.node_a], hb = nc > 0 && tide.has_value[edge.node_b];
    if (nc > 0 && !ha && !hb) ++missing_;
    for (std::size_t c = 0; c < nc; ++c) {
      double sc = 0.0, ss = 0.0;
      int n = 0;
      for (int node : {edge.node_a, edge.node_b}) {
        if (!tide.has_value[node]) continue;
        const double a = tide.amplitude[c][node], p = tide.phase_deg[c][node] * kRadPerDegree;
        sc += a * std::cos(p);
        ss += a * std::sin(p);
        ++n;
      }
      cos_[c].push_back(n > 0 ? sc / n : 0.0);
      sin_[c].push_back(n > 0 ? ss / n : 0.0);
    }
  }
}

double EdgeTide::ramp(double t) const { return ramp_ > 0.0 ? std::tanh(2.0 * t / ramp_) : 1.0; }

double EdgeTide::elevation(int slot, double t) const {
  double eta = 0.0;
  const double tm = t + t_start_ - t_ref_;
  for (std::size_t c = 0; c < constituents_.size(); ++c) {
    const auto& k = constituents_[c];
    const double arg = k.frequency * tm + k.equilibrium_arg_deg * kRadPerDegree;
    // A cos(arg − φ) = A cos φ cos arg + A sin φ sin arg.
    eta += k.nodal_factor * (cos_[c][slot] * std::cos(arg) + sin_[c][slot] * std::sin(arg));
  }
  return ramp(t) * eta;
}

void EdgeTide::elevations(double t, std::vector<double>& out) const {
  const std::size_t slots =
      cos_.empty() ? static_cast<std::size_t>(std::count_if(slot_.begin(), slot_.end(), [](int s) { return s >= 0; }))
                   : cos_[0].size();
  out.assign(slots, 0.0);
  const double tm = t + t_start_ - t_ref_, r = ramp(t);
  for (std::size_t c = 0; c < constituents_.size(); ++c) {
    const auto& k = constituents_[c];
    const double arg = k.frequency * tm + k.equilibrium_arg_deg * kRadPerDegree;
    const double ca = r * k.nodal_factor * std::cos(arg), sa = r * k.nodal_factor * std::sin(arg);
    for (std::size_t i = 0; i < slots; ++i)
      out[i] += cos_[c][i] * ca + sin_[c][i] * sa;
  }
}

} // namespace bsgen
