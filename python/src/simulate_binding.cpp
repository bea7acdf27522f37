// bsgen.simulate's compiled part and bsgen.compare (docs/python.md).
#include <fmt/format.h>

#include <pybind11/stl/filesystem.h>

#include "bsgen/core/version.hpp"
#include "bsgen/output/output_folder.hpp"
#include "bsgen/report/station_comparison.hpp"
#include "commands.hpp"
#include "python_support.hpp"
#include "simulate_options.hpp"

namespace bsgen::python {

namespace {

/// bsgen.SimulationResult: the station series of one run and its figures.
struct SimulationObject {
  SimulationResult result;
  std::string input, forcing, tide_source;
  double days = 0.0;
  std::vector<std::string> warnings;
};

/// Runs `bsgen simulate` on one process with the CLI's options in `kwargs`: on `target`, a path (a mesh file or a
/// generate folder) or a Mesh, which is simulated as it was read (its fort.15 and read options included).
std::shared_ptr<SimulationObject> simulate(const py::object& target, const py::object& progress,
                                           const py::kwargs& kwargs) {
  for (const char* k : {"output", "force"})
    if (kwargs.contains(k))
      throw py::type_error(
          fmt::format("simulate() does not take '{}': write the result with SimulationResult.write", k));
  const bool is_mesh = py::isinstance<MeshObject>(target);
  if (is_mesh && kwargs.contains("forcing") && !kwargs["forcing"].is_none())
    throw OptionError("forcing: this Mesh has its forcing from reading (give forcing= to read_mesh or from_arrays)");
  const MeshObject* mesh = is_mesh ? &target.cast<const MeshObject&>() : nullptr; // kept alive by `target`
  const std::string path = mesh ? mesh->mesh.path : py::str(target).cast<std::string>();
  cli::SimulateArgs args;
  CLI::App app;
  cli::Common common;
  cli::add_main_options(app, common);
  CLI::App* cmd = cli::add_simulate_options(app, args);
  const std::vector<std::string> arguments = cli_arguments(kwargs, *cmd);
  std::vector<std::string> argv{"simulate", path, "--output=-"};
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  parse_arguments(app, argv);
  if (!is_mesh && !std::filesystem::is_directory(path)) cli::check_readable_file(path, "mesh");
  if (!args.forcing.empty()) cli::check_readable_file(args.forcing, "forcing");
  if (!args.stations.empty()) cli::check_readable_file(args.stations, "station");
  auto out = std::make_shared<SimulationObject>();
  SimulationOptions o = cli::simulation_options(args);
  ThreadCount threads(common.threads);
  PythonProgress report(progress);
  o.progress = &report;
  Diagnostics diag;
  report.run([&] {
    report.begin("load");
    const SimulationInput input =
        mesh ? simulation_input(mesh->mesh, diag) : load_simulation_input(path, args.forcing, diag);
    o.days = cli::simulation_days(o, input);
    if (!args.allow_no_tide) cli::check_tide(input);
    report.end(0.0, fmt::format("{} cells, tide from {}", input.mesh.metric.num_triangles(), input.tide_source));
    report.begin("simulate");
    out->result = run_simulation(input, o, 0, 1, false, diag);
    report.end(out->result.seconds,
               fmt::format("{} days, {} steps, {} kernel", o.days, out->result.steps, out->result.kernel));
    out->input = path;
    out->forcing = input.mesh.fort15_path;
    out->tide_source = input.tide_source;
    out->days = o.days;
    return 0;
  });
  out->warnings = diag.warnings;
  warn_all(out->warnings, 2); // bsgen.simulate → _simulate
  return out;
}

/// A result's series in the form compare_stations reads.
StationSeries series_of(const py::handle& run, const std::string& label) {
  if (py::isinstance<py::str>(run) || py::hasattr(run, "__fspath__"))
    return read_station_series(py::str(py::isinstance<py::str>(run) ? run : run.attr("__fspath__")()));
  if (!py::isinstance<SimulationObject>(run))
    throw py::type_error("compare: expected a bsgen.SimulationResult or the path of a stations.csv, got " +
                         py::str(run.get_type().attr("__name__")).cast<std::string>());
  const SimulationObject& s = run.cast<const SimulationObject&>();
  StationSeries out;
  out.file = label;
  out.names = s.result.station_names;
  out.time_s = s.result.times;
  out.values.assign(out.names.size(), std::vector<double>(out.time_s.size()));
  for (std::size_t k = 0; k < out.time_s.size(); ++k)
    for (std::size_t j = 0; j < out.names.size(); ++j)
      out.values[j][k] = s.result.values[k][j];
  return out;
}

py::object compare(const py::object& a, const py::object& b, double skip_hours) {
  const StationSeries sa = series_of(a, "a"), sb = series_of(b, "b");
  const StationComparison c = compare_stations(sa, sb, {.skip_hours = skip_hours});
  return py::module_::import("json").attr("loads")(to_json(c).dump());
}

} // namespace

void bind_simulate(py::module_& m) {
  py::class_<SimulationObject, std::shared_ptr<SimulationObject>>(m, "SimulationResult",
                                                                  "The station series of one bsgen.simulate run.")
      .def_property_readonly(
          "times",
          [](const SimulationObject& s) {
            return py::array_t<double>(static_cast<py::ssize_t>(s.result.times.size()), s.result.times.data());
          },
          "(k,) float64: seconds since the start")
      .def_property_readonly(
          "stations", [](const SimulationObject& s) { return s.result.station_names; }, "station names")
      .def_property_readonly(
          "values",
          [](const SimulationObject& s) {
            const std::size_t k = s.result.times.size(), n = s.result.station_names.size();
            py::array_t<double> a({static_cast<py::ssize_t>(k), static_cast<py::ssize_t>(n)});
            double* p = a.mutable_data();
            for (std::size_t i = 0; i < k; ++i)
              for (std::size_t j = 0; j < n; ++j)
                p[i * n + j] = s.result.values[i][j];
            return a;
          },
          "(k, stations) float64: surface elevation η (m) at every time and station")
      .def_property_readonly(
          "station_xy",
          [](const SimulationObject& s) {
            py::array_t<double> a({static_cast<py::ssize_t>(s.result.stations.size()), py::ssize_t{2}});
            for (std::size_t j = 0; j < s.result.stations.size(); ++j) {
              a.mutable_at(j, 0) = s.result.stations[j].xy_m.x;
              a.mutable_at(j, 1) = s.result.stations[j].xy_m.y;
            }
            return a;
          },
          "(stations, 2) float64: where each station was sampled (metres)")
      .def_property_readonly(
          "steps", [](const SimulationObject& s) { return s.result.steps; }, "time steps taken")
      .def_property_readonly(
          "seconds", [](const SimulationObject& s) { return s.result.seconds; }, "wall time of the time loop")
      .def_property_readonly(
          "cells", [](const SimulationObject& s) { return s.result.cells; }, "cells of the mesh simulated")
      .def_property_readonly(
          "kernel", [](const SimulationObject& s) { return s.result.kernel; }, "lattice or general")
      .def_property_readonly(
          "days", [](const SimulationObject& s) { return s.days; }, "simulated days")
      .def_property_readonly(
          "time_step",
          [](const SimulationObject& s) {
            const auto& ts = s.result.time_steps;
            py::dict d;
            d["min_s"] = ts.min_s;
            d["max_s"] = ts.max_s;
            d["mean_s"] = ts.steps > 0 ? ts.sum_s / static_cast<double>(ts.steps) : 0.0;
            d["limiting_cell"] = ts.limiting_cell;
            d["limiting_xy"] = py::make_tuple(s.result.limiting_xy.x, s.result.limiting_xy.y);
            d["limiting_depth"] = s.result.limiting_depth;
            return d;
          },
          "the CFL time steps taken and the cell that limited them")
      .def_property_readonly(
          "warnings", [](const SimulationObject& s) { return s.warnings; }, "every warning of the run")
      .def(
          "write",
          [](const SimulationObject& s, const std::string& folder, bool force) {
            output::OutputFolder out(folder, force, cli::output_rules());
            const nlohmann::json extra = {{"input", s.input},
                                          {"forcing", s.forcing},
                                          {"tide_source", s.tide_source},
                                          {"days", s.days},
                                          {"bsgen_version", std::string(version())}};
            write_simulation_outputs(out.staging(), s.result, extra);
            out.commit();
          },
          py::arg("folder"), py::arg("force") = false, "stations.csv and simulate.json, as bsgen simulate writes them")
      .def("__repr__", [](const SimulationObject& s) {
        return fmt::format("<bsgen.SimulationResult {} days, {} stations x {} times, {} steps, {:.2f} s ({} kernel)>",
                           s.days, s.result.station_names.size(), s.result.times.size(), s.result.steps,
                           s.result.seconds, s.result.kernel);
      });

  m.def("_simulate", &simulate, py::arg("target"), py::arg("progress") = py::none());
  m.def("compare", &compare, py::arg("a"), py::arg("b"), py::arg("skip_hours") = 0.0,
        R"(Compares the station series of two runs (SimulationResult objects or stations.csv paths) as `bsgen compare`:
per station the RMS and largest difference of B against A, and both relative to A's tidal range. Returns the dict
of `bsgen compare --json`.)");
}

} // namespace bsgen::python
