// The parts of the Python module `stridemap`, each binding one kind of object (python/module.cpp
// assembles them; docs/python.md describes the module).
#pragma once

#include <pybind11/pybind11.h>

namespace stridemap::python {

namespace py = pybind11;

void bind_config(py::module_& m);    // Config, keys(): python/config.cpp
void bind_analysis(py::module_& m);  // ReturnMap, stride_map, jacobian, analyze, simulate, design: python/analysis.cpp
void bind_sweeps(py::module_& m);    // continue_, stability_map, orbit_diagram, robustness: python/sweeps.cpp

}  // namespace stridemap::python
