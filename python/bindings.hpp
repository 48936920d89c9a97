// The parts of the Python module `stridemap`, each binding one kind of object (python/module.cpp
// assembles them; docs/python.md describes the module).
#pragma once

#include <pybind11/pybind11.h>

#include <stdexcept>

#include "stridemap/config/config.hpp"

namespace stridemap::python {

namespace py = pybind11;

// A Python controller that raised (python/controller.cpp); stridemap.ControllerError.
struct ControllerError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void bind_config(py::module_& m);    // Config, keys(): python/config.cpp
void bind_controller(py::module_& m, py::class_<Config>& config);  // Config.set_controller: python/controller.cpp
void bind_analysis(py::module_& m);  // ReturnMap, stride_map, jacobian, analyze, simulate, design: python/analysis.cpp
void bind_sweeps(py::module_& m);    // continue_, stability_map, orbit_diagram, robustness: python/sweeps.cpp
void bind_walkers(py::module_& m);   // load_walker: python/walkers.cpp

}  // namespace stridemap::python
