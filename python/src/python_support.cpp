#include "python_support.hpp"

#include <omp.h>

#include <csignal>

#include <fmt/format.h>

#include "bsgen/core/cancellation.hpp"
#include "commands.hpp"
#include "simulate_options.hpp"

namespace bsgen::python {

namespace {

/// A scalar keyword value in the CLI's words.
std::string scalar_text(const py::handle& v, const std::string& key) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(v)) return py::str(v);
  if (py::isinstance<py::float_>(v)) return fmt::format("{}", v.cast<double>());
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::hasattr(v, "__fspath__")) return py::str(v.attr("__fspath__")());
  // numpy scalars and anything else that is a number.
  const py::object o = py::reinterpret_borrow<py::object>(v);
  if (py::hasattr(o, "__index__")) return py::str(py::int_(o));
  if (py::hasattr(o, "__float__")) return fmt::format("{}", py::float_(o).cast<double>());
  throw py::type_error(fmt::format("{}: expected a number, a string or a bool, got {}", key,
                                   py::str(v.get_type().attr("__name__")).cast<std::string>()));
}

} // namespace

std::vector<std::string> cli_arguments(const py::dict& kwargs, const CLI::App& cmd) {
  std::vector<std::string> out;
  for (const auto& [k, v] : kwargs) {
    if (v.is_none()) continue;
    const std::string key = py::str(k);
    if (key == "help" || key == "version" || key == "config")
      throw py::type_error(key + ": not an option of a run (help(bsgen) and docs/python.md describe them)");
    std::string name = key;
    std::replace(name.begin(), name.end(), '_', '-');
    std::string option = "--" + name;
    bool negate = false;
    const auto known = [&](const std::string& o) {
      return cmd.get_option_no_throw(o) || (cmd.get_parent() && cmd.get_parent()->get_option_no_throw(o));
    };
    if (!known(option) && known("--no-" + name)) {
      if (!py::isinstance<py::bool_>(v)) throw py::type_error(key + ": expected True or False");
      option = "--no-" + name;
      negate = true;
    }
    std::string value;
    if (negate) {
      value = v.cast<bool>() ? "false" : "true";
    } else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v) || py::hasattr(v, "tolist")) {
      const CLI::Option* o = cmd.get_option_no_throw(option);
      if (o && o->get_expected_max() <= 1 && (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)))
        throw py::type_error(key + ": expected one value, got a " +
                             py::str(v.get_type().attr("__name__")).cast<std::string>());
      const py::object items = py::hasattr(v, "tolist") ? v.attr("tolist")() : py::reinterpret_borrow<py::object>(v);
      if (py::isinstance<py::list>(items) || py::isinstance<py::tuple>(items)) {
        for (const py::handle& item : items)
          value += (value.empty() ? "" : ",") + scalar_text(item, key);
      } else {
        value = scalar_text(items, key);
      }
    } else {
      value = scalar_text(v, key);
    }
    out.push_back(option + "=" + value);
  }
  return out;
}

py::list option_table(const std::string& command) {
  CLI::App app;
  cli::Common common;
  cli::add_main_options(app, common);
  cli::GenerateArgs generate;
  cli::SimulateArgs simulate;
  CLI::App* cmd = nullptr;
  std::string mesh;
  if (command == "generate" || command == "write") {
    cmd = cli::add_generate_options(app, generate);
  } else if (command == "simulate") {
    cmd = cli::add_simulate_options(app, simulate);
  } else if (command == "read") {
    cmd = add_read_options(app, mesh, generate.load);
  } else {
    throw OptionError("options: '" + command + "' is none of generate, write, simulate, read");
  }
  std::vector<CLI::Option*> options = cmd->get_options();
  if (command == "generate" || command == "simulate") options.push_back(app.get_option("--threads"));
  py::list out;
  for (const CLI::Option* o : options) {
    if (o->get_lnames().empty()) continue; // the positional mesh
    std::string name = o->get_lnames().front();
    if (name == "output" || name == "force" || name == "help") continue;
    std::string python_name = name;
    std::replace(python_name.begin(), python_name.end(), '-', '_');
    if ((command == "generate" || command == "write") && is_write_option(python_name) != (command == "write")) continue;
    const bool flag = o->get_expected_max() == 0;
    py::dict d;
    d["cli"] = "--" + name;
    // Flags that turn something off take the positive name in Python (masks=False is --no-masks).
    const bool negated = flag && python_name.rfind("no_", 0) == 0;
    d["name"] = negated ? python_name.substr(3) : python_name;
    d["flag"] = flag;
    if (flag)
      d["default"] = negated;
    else if (o->get_default_str().empty())
      d["default"] = py::none();
    else
      d["default"] = o->get_default_str();
    d["group"] = o->get_group();
    d["help"] = o->get_description();
    out.append(d);
  }
  return out;
}

bool is_write_option(std::string_view python_name) {
  return python_name == "stages" || python_name == "zoom" || python_name == "outside_stations";
}

CLI::App* add_read_options(CLI::App& app, std::string& mesh, cli::LoadArgs& args) {
  CLI::App* info = app.add_subcommand("info");
  info->add_option("mesh", mesh)->required();
  cli::add_load_options(info, args);
  return info;
}

std::shared_ptr<MeshObject> read_mesh_object(const std::string& path, const cli::LoadArgs& args, int stacklevel) {
  cli::check_readable_file(path, "mesh");
  auto out = std::make_shared<MeshObject>();
  Diagnostics diag;
  const io::LoadOptions options = cli::load_options(args);
  {
    py::gil_scoped_release release;
    out->mesh = io::load_mesh(path, options, diag);
  }
  out->warnings = diag.warnings;
  warn_all(out->warnings, stacklevel);
  return out;
}

void parse_arguments(CLI::App& app, const std::vector<std::string>& arguments) {
  std::vector<std::string> args{"bsgen"};
  args.insert(args.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (std::string& a : args)
    argv.push_back(a.data());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    throw OptionError(cli::parse_error_message(app, e, args, ""));
  }
}

PythonProgress::PythonProgress(py::object callback)
    : callback_(std::move(callback)), owner_(std::this_thread::get_id()) {
  if (callback_.is_none()) callback_ = py::object();
}

void PythonProgress::begin(std::string_view stage) {
  stage_ = stage;
  last_fraction_ = 0.0;
  report(0.0, "");
}

void PythonProgress::update(double fraction) {
  // Every whole percent at most (DMO sweeps report hundreds of times a second), and below 1: end() reports 1.
  if (!(fraction < 1.0) || fraction - last_fraction_ < 0.01) return;
  last_fraction_ = fraction;
  report(fraction, "");
}

void PythonProgress::end(double, std::string_view detail) { report(1.0, detail); }

void PythonProgress::report(double fraction, std::string_view detail) {
  // Only where unwinding is safe and Python may run: the caller's thread, outside OpenMP regions.
  if (std::this_thread::get_id() != owner_ || omp_in_parallel() || error_) return;
  py::gil_scoped_acquire gil;
  try {
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (callback_) callback_(stage_, fraction, std::string(detail));
  } catch (py::error_already_set& e) {
    error_ = std::make_shared<py::error_already_set>(std::move(e));
    throw Cancelled(SIGINT);
  }
}

void PythonProgress::rethrow() {
  if (error_) {
    const std::shared_ptr<py::error_already_set> e = std::move(error_);
    throw *e;
  }
}

void warn_all(const std::vector<std::string>& warnings, int stacklevel) {
  const py::object warn = py::module_::import("warnings").attr("warn");
  const py::object category = py::module_::import("bsgen._bsgen").attr("MeshWarning");
  const std::size_t shown = std::min<std::size_t>(warnings.size(), 20);
  for (std::size_t i = 0; i < shown; ++i)
    warn(warnings[i], category, stacklevel);
  if (shown < warnings.size())
    warn(fmt::format("... {} more warnings (Mesh.warnings lists them all)", warnings.size() - shown), category,
         stacklevel);
}

ThreadCount::ThreadCount(int threads) : previous_(omp_get_max_threads()) {
  if (threads > 0) omp_set_num_threads(threads);
}

ThreadCount::~ThreadCount() { omp_set_num_threads(previous_); }

} // namespace bsgen::python
