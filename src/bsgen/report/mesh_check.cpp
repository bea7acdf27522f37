#include "bsgen/report/mesh_check.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>

#include "bsgen/mesh/topology.hpp"
#include "bsgen/metrics/cfl.hpp"
#include "bsgen/metrics/quality.hpp"
#include "bsgen/report/utf8.hpp"

namespace bsgen {

namespace {

std::string at(const std::string& file, const std::vector<std::size_t>& lines, std::size_t i) {
  const std::size_t line = i < lines.size() ? lines[i] : 0;
  return line > 0 ? fmt::format("{}:{}", file, line) : file;
}

/// The indices of the `k` smallest keys (ties by index), in increasing key order.
std::vector<std::size_t> worst(const std::vector<std::pair<double, std::size_t>>& items, std::size_t k) {
  std::vector<std::pair<double, std::size_t>> v = items;
  const std::size_t m = std::min(k, v.size());
  std::partial_sort(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m), v.end());
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < m; ++i)
    out.push_back(v[i].second);
  return out;
}

/// Element quality (mean ratio 4√3·A / Σ l², the measure OceanMesh2D reports).
InputCheckResult check_element_quality(const io::LoadedMesh& lm, const InputCheckOptions& opt) {
  const OceanMesh& m = lm.metric;
  const std::size_t nt = m.num_triangles();
  InputCheckResult r;
  r.code = "quality.low_element";
  r.rule = fmt::format("elements with mean ratio below {}", opt.quality_bound);
  r.of = nt;
  const std::vector<double> q = triangle_quality(m);
  std::vector<std::pair<double, std::size_t>> low;
  for (std::size_t t = 0; t < nt; ++t)
    if (q[t] < opt.quality_bound) low.push_back({q[t], t});
  r.count = low.size();
  for (std::size_t t : worst(low, opt.examples))
    r.examples.push_back(
        fmt::format("{}: element {} has mean ratio {:.3f}", at(lm.path, lm.lines.element, t), t + 1, q[t]));
  r.advice = "slivers limit the time step and the accuracy; remesh or smooth them (bsgen reads them as they are)";
  return r;
}

/// Area change between neighbouring elements (SMS's check: at most 50 %), over the half-edge `twin`s.
InputCheckResult check_area_change(const io::LoadedMesh& lm, const InputCheckOptions& opt,
                                   const std::vector<int>& twin) {
  const OceanMesh& m = lm.metric;
  const std::size_t nt = m.num_triangles();
  InputCheckResult r;
  r.code = "quality.area_change";
  r.rule = fmt::format("neighbouring elements whose areas differ by more than {:.0f} % of the larger",
                       100 * opt.area_change);
  std::vector<double> area(nt);
  for (std::size_t t = 0; t < nt; ++t)
    area[t] = 0.5 * orient2d(m.xy[m.triangles[t][0]], m.xy[m.triangles[t][1]], m.xy[m.triangles[t][2]]);
  std::vector<std::pair<double, std::size_t>> big; // (−change, pair key t·3+k)
  for (std::size_t h = 0; h < twin.size(); ++h) {
    const int o = twin[h];
    if (o < 0 || static_cast<std::size_t>(o) < h) continue;
    ++r.of;
    const std::size_t t = h / 3, u = static_cast<std::size_t>(o) / 3;
    const double change = 1.0 - std::min(area[t], area[u]) / std::max(area[t], area[u]);
    if (change > opt.area_change) big.push_back({-change, h});
  }
  r.count = big.size();
  for (std::size_t h : worst(big, opt.examples)) {
    const std::size_t t = h / 3, u = static_cast<std::size_t>(twin[h]) / 3;
    const double change = 1.0 - std::min(area[t], area[u]) / std::max(area[t], area[u]);
    r.examples.push_back(fmt::format("{}: elements {} and {} differ in area by {:.0f} %",
                                     at(lm.path, lm.lines.element, t), t + 1, u + 1, 100 * change));
  }
  r.advice = "abrupt size changes reflect waves and cost accuracy; grade the mesh more gently";
  return r;
}

/// Boundary nodes on more than two boundary edges (pinched) and in only one or two elements, into `c` in that order.
void check_boundary_nodes(InputCheck& c, const io::LoadedMesh& lm, const InputCheckOptions& opt,
                          const std::vector<int>& twin) {
  const OceanMesh& m = lm.metric;
  const std::size_t nn = m.num_nodes();
  const auto& nline = lm.lines.node;
  std::vector<int> boundary_edges(nn, 0), elements(nn, 0);
  for (std::size_t h = 0; h < twin.size(); ++h) {
    const auto& t = m.triangles[h / 3];
    if (twin[h] < 0) {
      ++boundary_edges[static_cast<std::size_t>(t[h % 3])];
      ++boundary_edges[static_cast<std::size_t>(t[(h % 3 + 1) % 3])];
    }
  }
  for (const auto& t : m.triangles)
    for (int v : t)
      ++elements[static_cast<std::size_t>(v)];
  InputCheckResult pinched, thin;
  pinched.code = "boundary.pinched_node";
  pinched.rule = "nodes on more than two boundary edges";
  pinched.advice = "bsgen refuses such a node (a bow-tie); split it or remove one of the fans";
  thin.code = "boundary.low_valence_node";
  thin.rule = "boundary nodes in only one or two elements";
  thin.advice = "ADCIRC is prone to instabilities at such nodes; OceanMesh2D removes elements with one connected "
                "boundary node";
  for (std::size_t v = 0; v < nn; ++v) {
    if (boundary_edges[v] == 0) continue;
    ++pinched.of;
    ++thin.of;
    if (boundary_edges[v] > 2 && pinched.count++ < opt.examples)
      pinched.examples.push_back(
          fmt::format("{}: node {} is on {} boundary edges", at(lm.path, nline, v), v + 1, boundary_edges[v]));
    if (elements[v] <= 2 && thin.count++ < opt.examples)
      thin.examples.push_back(fmt::format("{}: boundary node {} is in {} element{}", at(lm.path, nline, v), v + 1,
                                          elements[v], elements[v] == 1 ? "" : "s"));
  }
  c.checks.push_back(std::move(pinched));
  c.checks.push_back(std::move(thin));
}

/// CFL quotient Δx/√H: outliers far below the median (they set an explicit solver's time step), and with a fort.15
/// time step the elements whose Courant number √(gH)·Δt/Δx exceeds 1, into `c` in that order.
void check_cfl(InputCheck& c, const io::LoadedMesh& lm, const InputCheckOptions& opt) {
  const OceanMesh& m = lm.metric;
  const std::string& file = lm.path;
  const auto& eline = lm.lines.element;
  const std::size_t nt = m.num_triangles();
  const std::vector<double> q = cfl_quotients(m);
  std::vector<double> wet;
  for (double v : q)
    if (std::isfinite(v)) wet.push_back(v);
  InputCheckResult r;
  r.code = "cfl.outlier";
  r.of = wet.size();
  double median = NAN;
  if (!wet.empty()) {
    std::nth_element(wet.begin(), wet.begin() + static_cast<std::ptrdiff_t>(wet.size() / 2), wet.end());
    median = wet[wet.size() / 2];
  }
  r.rule = fmt::format("wet elements whose CFL quotient dx/sqrt(H) is below {} of the median ({:.3g})", opt.cfl_outlier,
                       median);
  std::vector<std::pair<double, std::size_t>> low;
  for (std::size_t t = 0; t < nt; ++t)
    if (std::isfinite(q[t]) && q[t] < opt.cfl_outlier * median) low.push_back({q[t], t});
  r.count = low.size();
  for (std::size_t t : worst(low, opt.examples))
    r.examples.push_back(fmt::format("{}: element {} has CFL quotient {:.3g}", at(file, eline, t), t + 1, q[t]));
  r.advice = "each forces an explicit solver's time step down to a fraction of what the rest of the mesh allows";
  c.checks.push_back(std::move(r));
  if (!(lm.fort15 && lm.fort15->dt > 0.0)) return;
  c.time_step = lm.fort15->dt;
  const double g = lm.fort15->g > 0.0 ? lm.fort15->g : 9.81;
  InputCheckResult k;
  k.code = "cfl.courant";
  k.rule = fmt::format("wet elements whose Courant number sqrt(g H) dt / dx exceeds 1 at the fort.15 DTDP = {} s",
                       lm.fort15->dt);
  k.of = wet.size(); // the wet elements, as for the outliers
  std::vector<std::pair<double, std::size_t>> over;
  for (std::size_t t = 0; t < nt; ++t)
    if (std::isfinite(q[t]) && q[t] > 0.0) {
      const double cr = std::sqrt(g) * lm.fort15->dt / q[t];
      if (cr > 1.0) over.push_back({-cr, t});
    }
  k.count = over.size();
  for (std::size_t t : worst(over, opt.examples))
    k.examples.push_back(fmt::format("{}: element {} has Courant number {:.2f}", at(file, eline, t), t + 1,
                                     std::sqrt(g) * lm.fort15->dt / q[t]));
  k.advice = "an explicit run is unstable there: lower DTDP or coarsen these elements";
  c.checks.push_back(std::move(k));
}

/// The modeller's checks of the readable mesh into c.checks, in their documented order.
void run_checks(InputCheck& c, const io::LoadedMesh& lm, const InputCheckOptions& opt) {
  c.checks.push_back(check_element_quality(lm, opt));
  const std::vector<int> twin = halfedge_twins(lm.metric);
  c.checks.push_back(check_area_change(lm, opt, twin));
  check_boundary_nodes(c, lm, opt, twin);
  check_cfl(c, lm, opt);
}

std::string level_name(Finding::Level l) { return l == Finding::Level::Note ? "note" : "warning"; }

} // namespace

InputCheck check_input(const std::string& path, const io::LoadOptions& load, const InputCheckOptions& options) {
  InputCheck c;
  c.file = path;
  Diagnostics diag;
  try {
    const io::LoadedMesh lm = io::load_mesh(path, load, diag);
    c.format = lm.format == io::MeshFormat::Gmsh ? "gmsh" : "fort.14";
    c.readable = true;
    c.nodes = lm.input.num_nodes();
    c.triangles = lm.input.num_triangles();
    c.geographic = lm.input.crs.kind == CoordinateKind::Geographic;
    run_checks(c, lm, options);
  } catch (const InputError& e) {
    c.error = e.what();
    c.error_file = e.file();
    c.error_line = e.line();
    c.error_message = e.message();
  } catch (const OptionError& e) {
    c.error = e.what();
    c.error_message = e.what();
  }
  if (c.format.empty()) {
    std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : "";
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return std::tolower(ch); });
    c.format = ext == ".msh" ? "gmsh" : "fort.14";
  }
  c.findings = diag.findings;
  c.finding_counts = diag.finding_counts;
  c.warnings = diag.warnings.size();
  return c;
}

nlohmann::json to_json(const InputCheck& c) {
  nlohmann::json j;
  // Names and messages come from the files, which may hold any bytes: JSON needs UTF-8.
  j["file"] = valid_utf8(c.file);
  j["format"] = c.format;
  j["readable"] = c.readable;
  if (c.readable)
    j["error"] = nullptr;
  else
    j["error"] = {{"file", valid_utf8(c.error_file)},
                  {"line", c.error_line},
                  {"message", valid_utf8(c.error_message)},
                  {"action", "bsgen refuses the file (exit 2)"}};
  nlohmann::json f = nlohmann::json::array();
  for (const Finding& x : c.findings)
    f.push_back({{"level", level_name(x.level)},
                 {"code", x.code},
                 {"file", valid_utf8(x.file)},
                 {"line", x.line},
                 {"problem", valid_utf8(x.problem)},
                 {"action", valid_utf8(x.action)}});
  j["findings"] = f;
  j["finding_counts"] = c.finding_counts;
  j["warnings"] = c.warnings;
  nlohmann::json k = nlohmann::json::array();
  for (const InputCheckResult& r : c.checks) {
    nlohmann::json examples = nlohmann::json::array();
    for (const auto& e : r.examples)
      examples.push_back(valid_utf8(e));
    k.push_back({{"code", r.code},
                 {"rule", r.rule},
                 {"count", r.count},
                 {"of", r.of},
                 {"examples", examples},
                 {"advice", r.advice}});
  }
  j["checks"] = k;
  j["nodes"] = c.nodes;
  j["triangles"] = c.triangles;
  j["coordinates"] = c.geographic ? "geographic" : "cartesian";
  return j;
}

std::string to_text(const InputCheck& c) {
  std::string s;
  auto out = std::back_inserter(s);
  fmt::format_to(out, "{} ({})\n", c.file, c.format);
  std::size_t notes = 0, warnings = 0;
  for (const Finding& x : c.findings) {
    (x.level == Finding::Level::Note ? notes : warnings)++;
    const std::string where =
        x.file.empty() ? "" : (x.line > 0 ? fmt::format("{}:{}: ", x.file, x.line) : x.file + ": ");
    fmt::format_to(out, "{}{}: {}{}\n", where, level_name(x.level), x.problem, x.action.empty() ? "" : "; " + x.action);
  }
  for (const auto& [code, n] : c.finding_counts) {
    std::size_t listed = 0;
    for (const Finding& x : c.findings)
      listed += x.code == code;
    if (n > listed) fmt::format_to(out, "  ... {} more {} not listed\n", n - listed, code);
  }
  if (!c.readable) {
    fmt::format_to(out, "{}: error: {}; bsgen refuses the file\n", c.error_file.empty() ? c.file : c.error_file,
                   c.error_line > 0 ? fmt::format("{}: {}", c.error_line, c.error_message) : c.error_message);
    fmt::format_to(out, "result: not readable ({} warning(s), {} note(s) before the error)\n", warnings, notes);
    return s;
  }
  fmt::format_to(out, "modeller's checks ({} nodes, {} elements{}):\n", c.nodes, c.triangles,
                 c.geographic ? ", lon/lat measured in CPP metres" : "");
  for (const InputCheckResult& r : c.checks) {
    fmt::format_to(out, "  {:<6} {} (of {}){}\n", r.count, r.rule, r.of, r.count ? "" : ": none");
    for (const std::string& e : r.examples)
      fmt::format_to(out, "           {}\n", e);
    if (r.count > r.examples.size()) fmt::format_to(out, "           ... and {} more\n", r.count - r.examples.size());
    if (r.count) fmt::format_to(out, "           -> {}\n", r.advice);
  }
  fmt::format_to(out, "result: readable; {} warning(s) (bsgen repairs them as listed), {} note(s)\n", warnings, notes);
  return s;
}

} // namespace bsgen
