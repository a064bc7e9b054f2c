# The Python extension module cvarl._cvarl (docs/python.md), built from the
# same static libraries as the program (position-independent with
# CVARL_PYTHON=ON). scripts/install-python.sh configures, builds and installs it.
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG REQUIRED)
# No link-time optimisation over the whole library: it would only slow the link.
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
file(GLOB CVARL_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
pybind11_add_module(_cvarl MODULE ${CVARL_PY_SOURCES})
target_link_libraries(_cvarl PRIVATE cvarl_report)
target_include_directories(_cvarl PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(_cvarl PRIVATE CVARL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CVARL_VERSION_STRING="${PROJECT_VERSION}")
set_target_properties(_cvarl PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/cvarl)
cvarl_pch(_cvarl <pybind11/pybind11.h> <pybind11/eigen.h> <pybind11/numpy.h> <pybind11/stl.h>)
