#include "bindings.h"

namespace cvarl::python {
void bind_agents(pybind11::module_&) {}
}  // namespace cvarl::python
