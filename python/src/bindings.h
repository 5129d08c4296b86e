// Registration functions of the module's parts (module.cc calls them in order).
#pragma once

#include <pybind11/pybind11.h>

namespace ftq::py_support {
void RegisterSimulate(pybind11::module_& m);
void RegisterStudies(pybind11::module_& m);
}  // namespace ftq::py_support
