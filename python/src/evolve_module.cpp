// anv1._evolve: the evolution core (anv1::evolve) for Python.
#include <nanobind/nanobind.h>

#include <Python.h>

#include <system_error>

#include "anv1/core/binary.hpp"
#include "anv1/core/files.hpp"
#include "bindings.hpp"

namespace nb = nanobind;

NB_MODULE(_evolve, m) {
  m.doc() = "The ANv1 evolution core: MLP shapes, batched forward passes, strategies and operators.";
  m.attr("__version__") = ANV1_VERSION_STRING;

  // The library's errors as Python's: a bad or damaged file is a ValueError (anv1.FormatError, so that it
  // can be told apart), a file that cannot be read or written an OSError. std::invalid_argument (and so
  // ConfigError) is a ValueError by nanobind's own rule. Registered once, here, for the whole anv1
  // domain: the other modules import this one first.
  static nb::exception<anv1::FormatError> format_error(m, "FormatError", PyExc_ValueError);
  nb::register_exception_translator([](const std::exception_ptr& p, void*) {
    try {
      std::rethrow_exception(p);
    } catch (const anv1::FileError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const std::system_error& e) {
      // OSError(errno, message) becomes its errno's subclass (FileNotFoundError, PermissionError, ...).
      PyObject* args = Py_BuildValue("(is)", e.code().value(), e.what());
      PyErr_SetObject(PyExc_OSError, args);
      Py_XDECREF(args);
    }
  });

  anv1::python::bind_shape(m);
  anv1::python::bind_operators(m);
  anv1::python::bind_strategies(m);
}
