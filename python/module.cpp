// The Python module `stridemap` (pybind11): the command line's computations as functions of a Config
// returning dicts and numpy arrays (docs/python.md). Errors: bad input raises stridemap.ConfigError
// (a ValueError) with the command line's message naming the key; no limit cycle where one is needed
// stridemap.NoCycleError; a spent compute budget (budget.*) stridemap.BudgetExhausted; Ctrl-C
// KeyboardInterrupt (python/interrupt.hpp). Falls and failed solves are labelled results, as in the CLI.
#include <glog/logging.h>

#include "bindings.hpp"
#include "stridemap/config/config.hpp"
#include "stridemap/returnmap/compute_budget.hpp"
#include "stridemap/robustness/walker.hpp"

PYBIND11_MODULE(stridemap, m) {
  using namespace stridemap;
  namespace py = pybind11;
  m.doc() = "stridemap: stride-to-stride return maps, limit cycles and stability of walking models";
  m.attr("__version__") = STRIDEMAP_VERSION;
  // Ceres logs through glog; its messages duplicate the labelled outcomes (as in apps/stridemap.cpp).
  if (!google::IsGoogleLoggingInitialized()) google::InitGoogleLogging("stridemap");
  FLAGS_minloglevel = 3;

  static py::exception<ConfigError> config_error(m, "ConfigError", PyExc_ValueError);
  static py::exception<NoCycleError> no_cycle(m, "NoCycleError", PyExc_RuntimeError);
  static py::exception<BudgetExhausted> budget(m, "BudgetExhausted", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      config_error(e.what());
    } catch (const NoCycleError& e) {
      no_cycle(e.what());
    } catch (const BudgetExhausted& e) {
      budget(e.what());
    } catch (const Cancelled&) {  // a cancellation outlived its Ctrl-C (another thread's call)
      PyErr_SetString(PyExc_KeyboardInterrupt, "cancelled");
    }
  });

  stridemap::python::bind_config(m);
  stridemap::python::bind_analysis(m);
  stridemap::python::bind_sweeps(m);
  stridemap::python::bind_walkers(m);
}
