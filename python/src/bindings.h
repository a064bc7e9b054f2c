// The pieces of the extension module cvarl._cvarl, one function per area
// (docs/python.md). The pure-Python package python/cvarl/ wraps them.
#pragma once

#include <pybind11/pybind11.h>

namespace cvarl::python {

void bind_sysid(pybind11::module_& m);
void bind_env(pybind11::module_& m);
void bind_vector_env(pybind11::module_& m);
void bind_agents(pybind11::module_& m);
void bind_image(pybind11::module_& m);

}  // namespace cvarl::python
