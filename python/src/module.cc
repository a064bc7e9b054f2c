// cvarl._cvarl: the C++ library seen from Python. InputError (bad input)
// becomes ValueError and RunError RuntimeError, with the library's one-line
// message.
#include <pybind11/pybind11.h>

#include "bindings.h"
#include "cvarl/core/error.h"

PYBIND11_MODULE(_cvarl, m) {
  m.doc() = "cvarl's C++ library (identification, soccer worlds, agents); use the cvarl package.";
  pybind11::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const cvarl::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const cvarl::RunError& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
  m.attr("version") = CVARL_VERSION_STRING;
  m.attr("source_dir") = CVARL_SOURCE_DIR;
  cvarl::python::bind_sysid(m);
  cvarl::python::bind_env(m);
  cvarl::python::bind_vector_env(m);
  cvarl::python::bind_agents(m);
  cvarl::python::bind_image(m);
}
