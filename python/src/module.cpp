// The compiled part of the Python package bsgen (python/bsgen/__init__.py wraps it; docs/python.md).
#include "bsgen/core/cancellation.hpp"
#include "bsgen/core/error.hpp"
#include "bsgen/core/version.hpp"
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
  bsgen::python::bind_mesh(m);
  bsgen::python::bind_grid(m);
  bsgen::python::bind_simulate(m);
}
