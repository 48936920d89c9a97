// The model registry: every walker stridemap knows, and the one place that lists them. Adding a
// walker to the tree is its own files (a description, model/walker_description.hpp, or a hand-written
// system) plus its entry in AnySystem below. Everything else (model.type's choices, the model.* keys
// in `stridemap keys` and docs/config.md, scenarios, return maps, disturbed walkers, the model and
// impact commands) is derived from this list and from each system's traits (hybrid/walker_traits.hpp);
// no analysis compares a model's name. A walker compiled outside the library joins the registry at
// run time (scenario/runtime_models.hpp, stridemap/register_walker.hpp).
#pragma once

#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "stridemap/config/keys.hpp"
#include "stridemap/hybrid/biped3d_system.hpp"
#include "stridemap/hybrid/derived_system.hpp"
#include "stridemap/hybrid/planar_systems.hpp"
#include "stridemap/hybrid/simulator.hpp"
#include "stridemap/model/kneed_walker.hpp"
#include "stridemap/model/rimless_wheel.hpp"

namespace stridemap {

// ---- the registered walkers (one entry each) ----
using AnySystem = std::variant<Biped3dSystem, CompassGaitSystem, SimplestWalkerSystem,
                               DerivedSystem<RimlessWheelDescription>, DerivedSystem<KneedWalkerDescription>>;

// Each registered walker's simulator is compiled once, in src/hybrid/registered_simulators_*.cpp, not
// in every file that walks or maps (the integration loop and the Jet right-hand side are most of a
// build's time). A walker added above without a line here still works, compiled where it is used.
extern template class HybridSimulator<Biped3dSystem>;
extern template class HybridSimulator<CompassGaitSystem>;
extern template class HybridSimulator<SimplestWalkerSystem>;
extern template class HybridSimulator<DerivedSystem<RimlessWheelDescription>>;
extern template class HybridSimulator<DerivedSystem<KneedWalkerDescription>>;

// What the layers downstream may ask about a model, by its model.type (from the system's traits).
struct ModelInfo {
  std::string name, summary;
  bool has_support_side = false, has_controller = false, has_push_model = true, dimensionless = false;
  int nq = 0;
  KeyGroup parameters;                        // its model.* keys
  double (*leg_length)(const Config&) = nullptr;
};

// In registration order.
const std::vector<ModelInfo>& registered_models();
// The entry of model.type `type` (ConfigError naming model.type if there is none).
const ModelInfo& model_info(const std::string& type);
// The names of the models with (or without) a trait, as prose: "biped3d", "biped3d or compass_gait".
std::string model_names_where(bool ModelInfo::*trait, bool value = true);
// Every model's summary, as prose ("the paper's 3D biped, the planar compass gait, or ...").
std::string model_summaries();

// with_model's miss: ConfigError naming model.type for an unknown one, std::logic_error for a walker
// registered at run time (scenario/runtime_models.hpp: its callers reach it through its factories).
[[noreturn]] void no_compile_time_model(const std::string& type);

template <class S> struct SystemTag {
  using type = S;
};

namespace models_detail {
template <class F, size_t... I>
decltype(auto) with_model(const std::string& type, F& f, std::index_sequence<I...>) {
  using First = std::variant_alternative_t<0, AnySystem>;
  using R = decltype(f(SystemTag<First>{}));
  if constexpr (std::is_void_v<R>) {
    const bool found = ((std::variant_alternative_t<I, AnySystem>::name() == type
                             ? (f(SystemTag<std::variant_alternative_t<I, AnySystem>>{}), true)
                             : false) ||
                        ...);
    if (!found) no_compile_time_model(type);
  } else {
    std::optional<R> r;
    const bool found = ((std::variant_alternative_t<I, AnySystem>::name() == type
                             ? (r.emplace(f(SystemTag<std::variant_alternative_t<I, AnySystem>>{})), true)
                             : false) ||
                        ...);
    if (!found) no_compile_time_model(type);
    return R(std::move(*r));
  }
}
}  // namespace models_detail

// f(SystemTag<S>{}) for the registered system S whose name() is `type`: the one dispatch on a model's
// name, for code that needs the system's type (return maps, walkers, scenarios).
template <class F>
decltype(auto) with_model(const std::string& type, F&& f) {
  return models_detail::with_model(type, f, std::make_index_sequence<std::variant_size_v<AnySystem>>{});
}

}  // namespace stridemap
