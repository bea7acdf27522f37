// What the bindings of the Python module share: the objects behind bsgen.Mesh and bsgen.Grid, numpy views of their
// arrays, keyword arguments turned into the CLI's options, and runs with the GIL released that report progress and
// stop on Ctrl-C.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <CLI/CLI.hpp>

#include "bsgen/core/cancellation.hpp"
#include "bsgen/core/heap_tuning.hpp"
#include "bsgen/core/progress.hpp"
#include "bsgen/io/load_mesh.hpp"
#include "bsgen/output/generate_files.hpp"
#include "generate_options.hpp"

namespace bsgen::python {

namespace py = pybind11;

/// bsgen.Mesh: a mesh as read (or built from arrays) with the warnings its reading gave.
struct MeshObject {
  io::LoadedMesh mesh;
  std::vector<std::string> warnings;
};

/// bsgen.Grid: a generated grid with its measures, the mesh it came from, and the options that made it in the CLI's
/// form (Grid.write repeats them into config.toml and grid.14's title as `bsgen generate` writes them).
struct GridObject {
  std::shared_ptr<const MeshObject> mesh;
  output::MeasuredGrid measured;
  std::vector<std::string> arguments; ///< the generate options as CLI arguments ("--blocks=30", …)
  cli::GenerateArgs args;             ///< the same, parsed
  std::vector<std::array<int, 3>> triangles;
  std::string folder; ///< where write() last wrote it ("" before)
};

/// Registers the Python classes and functions of each part on `m`.
void bind_mesh(py::module_& m);
void bind_grid(py::module_& m);
void bind_simulate(py::module_& m);

/// A read-only numpy array over `count` × `columns` values of type T at `data`, kept alive by `owner`.
template <class T> py::array view(const T* data, std::size_t count, std::size_t columns, const py::object& owner) {
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(count)},
      strides{static_cast<py::ssize_t>(sizeof(T) * columns)};
  if (columns > 1) {
    shape.push_back(static_cast<py::ssize_t>(columns));
    strides.push_back(static_cast<py::ssize_t>(sizeof(T)));
  }
  py::array a(py::dtype::of<T>(), shape, strides, data, owner);
  a.attr("flags").attr("writeable") = false;
  return a;
}

/// The keyword arguments as CLI arguments of `cmd` (or of its parent, the main app): name → "--name=value" with '_'
/// as '-'; a bool for an option that exists only negated (masks → --no-masks) is inverted; bools are written
/// true/false, lists comma-separated, numbers in their shortest exact form; None is left out. Names the CLI does
/// not know pass through, for the parser to refuse with its message. Throws py::type_error for values of another type.
std::vector<std::string> cli_arguments(const py::dict& kwargs, const CLI::App& cmd);

/// The options of `command` ("generate", "write" — Grid.write's options of `bsgen generate` —, "simulate" or "read")
/// as Python sees them: {name, cli, default, flag, group, help} per option, the positional mesh, --output, --force
/// and --help left out. Throws OptionError for another command.
py::list option_table(const std::string& command);

/// Whether a generate option (by its Python name) belongs to Grid.write: stages, zoom, outside_stations. generate()
/// refuses them; options("write") lists them.
bool is_write_option(std::string_view python_name);

/// `bsgen info`'s mesh argument and load options (those of every command that reads a mesh, so messages name that
/// command) as the subcommand "info" of `app`, bound to `mesh` and `args`.
CLI::App* add_read_options(CLI::App& app, std::string& mesh, cli::LoadArgs& args);

/// Reads the mesh at `path` with the parsed load options `args`, the GIL released; its warnings issued as Python
/// warnings `stacklevel` frames up (warn_all).
std::shared_ptr<MeshObject> read_mesh_object(const std::string& path, const cli::LoadArgs& args, int stacklevel);

/// Parses `arguments` (without the program name) with `app`. Throws OptionError with the CLI's one-line message.
void parse_arguments(CLI::App& app, const std::vector<std::string>& arguments);

/// Progress of a run as calls of an optional Python callable callback(stage, fraction, detail) — fraction 0 when a
/// stage begins, then rising below 1 at most every whole percent, exactly 1 with the stage's detail when it ends —,
/// and the run's
/// Ctrl-C checkpoint: every report, made on the thread that started the run outside a parallel region, takes the GIL,
/// runs the signal handlers (KeyboardInterrupt after Ctrl-C) and the callback; a Python exception from either is kept
/// and the run unwound with Cancelled, which run() turns back into that exception.
class PythonProgress final : public Progress {
public:
  explicit PythonProgress(py::object callback);
  void begin(std::string_view stage) override;
  void update(double fraction) override;
  void end(double seconds, std::string_view detail) override;

  /// Calls f() with the GIL released (held by the caller) and glibc's heap tuned as the CLI's (FreedMemoryKept), and
  /// returns its result; a Python exception raised in a report during it is raised again here.
  template <class F> auto run(F&& f) {
    try {
      py::gil_scoped_release release;
      FreedMemoryKept heap;
      return f();
    } catch (const Cancelled&) {
      rethrow();
      throw;
    }
  }

private:
  void report(double fraction, std::string_view detail);
  void rethrow();

  py::object callback_;
  std::string stage_;
  std::thread::id owner_;
  double last_fraction_ = -1.0;
  std::shared_ptr<py::error_already_set> error_;
};

/// Issues every warning of a reading as a Python warning of category bsgen.MeshWarning (at most 20 and a count, as
/// the CLI prints them), attributed to the Python frame `stacklevel` levels up (1: the caller of a compiled function;
/// 2: the caller of the package's wrapper of it).
void warn_all(const std::vector<std::string>& warnings, int stacklevel);

/// The OpenMP thread count for a run (threads > 0), restored afterwards.
class ThreadCount {
public:
  explicit ThreadCount(int threads);
  ~ThreadCount();
  ThreadCount(const ThreadCount&) = delete;
  ThreadCount& operator=(const ThreadCount&) = delete;

private:
  int previous_ = 0;
};

} // namespace bsgen::python
