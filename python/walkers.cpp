// stridemap.load_walker(path): a user's own walker, built as a shared library against the installed
// stridemap (examples/own_walker: the library rod_leg_walker; docs/own_walker.md, docs/python.md),
// joins the model registry of this module, so that Config(...) takes its model.type and every call
// (analyze, simulate, continue_, ...) runs on it. The walker library defines the entry point of
// stridemap/register_walker.hpp (STRIDEMAP_WALKER_LIBRARY), which calls register_walker<System>().
//
// One registry: this module's symbols are made global first (dlopen of the module itself with
// RTLD_NOLOAD | RTLD_GLOBAL; Python loads extension modules RTLD_LOCAL), so the walker library's
// references to the stridemap library (the registry, the integrators, Config) bind to this module's
// copy, as a program's shared libraries bind to the program's symbols.
#include <dlfcn.h>

#include <algorithm>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "stridemap/scenario/runtime_models.hpp"

namespace stridemap::python {

namespace {

py::list load_walker(const std::string& path) {
  Dl_info self;
  if (!dladdr(reinterpret_cast<void*>(&load_walker), &self) || !self.dli_fname)
    throw std::runtime_error("load_walker: cannot find the stridemap module's own file");
  if (!dlopen(self.dli_fname, RTLD_NOW | RTLD_NOLOAD | RTLD_GLOBAL))
    throw std::runtime_error(std::string("load_walker: cannot make stridemap's symbols global: ") + dlerror());
  void* library = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!library) throw py::import_error("load_walker: " + path + ": " + dlerror());
  auto* entry = reinterpret_cast<void (*)()>(dlsym(library, kWalkerLibraryEntryPoint));
  if (!entry)
    throw py::import_error("load_walker: " + path + " defines no " + kWalkerLibraryEntryPoint +
                           " (STRIDEMAP_WALKER_LIBRARY, stridemap/register_walker.hpp)");
  const std::vector<std::string> before = runtime_model_names();
  try {
    entry();
  } catch (const std::logic_error& e) {  // registered twice, or after a config was read
    throw std::runtime_error(std::string("load_walker: ") + e.what());
  }
  py::list added;
  for (const std::string& n : runtime_model_names())
    if (std::find(before.begin(), before.end(), n) == before.end()) added.append(n);
  return added;  // the library stays loaded: the registry holds its functions
}

}  // namespace

void bind_walkers(py::module_& m) {
  m.def("load_walker", &load_walker, py::arg("path"),
        R"(Registers the walkers of a shared library built against stridemap (its STRIDEMAP_WALKER_LIBRARY
entry point calls register_walker<System>(), stridemap/register_walker.hpp; examples/own_walker builds
one). Call it before any Config is made. Returns the model.type names it added.)");
}

}  // namespace stridemap::python
