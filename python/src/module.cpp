// The compiled part of the Python package bsgen (python/bsgen/__init__.py wraps it; docs/python.md).
#include "bsgen/core/cancellation.hpp"
#include "bsgen/core/error.hpp"
#include "bsgen/core/version.hpp"
#include "bsgen/io/netcdf_lock.hpp"
#include "python_support.hpp"

PYBIND11_MODULE(_bsgen, m) {
  namespace py = pybind11;
  m.doc() = "bsgen: load-balancing-aware block-structured grids for ocean domains (compiled part)";
  m.attr("__version__") = std::string(bsgen::version());
  // ValueError subclasses: what a bad file or a bad option is in Python. FeasibilityError (an unreachable block
  // count) is an OptionError, as in the library.
  static py::exception<bsgen::InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<bsgen::OptionError> option_error(m, "OptionError", PyExc_ValueError);
  static py::exception<bsgen::FeasibilityError> feasibility_error(m, "FeasibilityError", option_error.ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const bsgen::FeasibilityError& e) {
      PyErr_SetString(feasibility_error.ptr(), e.what());
    } catch (const bsgen::OptionError& e) {
      PyErr_SetString(option_error.ptr(), e.what());
    } catch (const bsgen::InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const bsgen::Cancelled& e) {
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    }
  });
  m.attr("MeshWarning") =
      py::reinterpret_steal<py::object>(PyErr_NewException("bsgen._bsgen.MeshWarning", PyExc_UserWarning, nullptr));
  m.attr("OutputWarning") =
      py::reinterpret_steal<py::object>(PyErr_NewException("bsgen._bsgen.OutputWarning", PyExc_UserWarning, nullptr));
  // `with _netcdf_lock():` around the package's own netCDF4 calls (Grid.to_xarray): the library's lock of netCDF-C
  // (io/netcdf_lock.hpp), taken with the GIL released so a run that holds it can finish.
  struct NetcdfLock {
    std::unique_lock<std::mutex> lock{bsgen::io::netcdf_mutex(), std::defer_lock};
  };
  py::class_<NetcdfLock>(m, "_netcdf_lock")
      .def(py::init<>())
      .def("__enter__",
           [](NetcdfLock& l) {
             py::gil_scoped_release release;
             l.lock.lock();
           })
      .def("__exit__", [](NetcdfLock& l, const py::args&) { l.lock.unlock(); });
  m.def(
      "options", [](const std::string& command) { return bsgen::python::option_table(command); },
      py::arg("command") = "generate",
      R"(The keyword options of bsgen.generate ("generate"), Grid.write ("write"), bsgen.simulate ("simulate") or
bsgen.read_mesh ("read"):
a list of dicts with the Python name, the CLI's option, its default (None when it has none), whether it is a flag,
its group and help, from the CLI's own option table.)");
  bsgen::python::bind_mesh(m);
  bsgen::python::bind_grid(m);
  bsgen::python::bind_simulate(m);
}
