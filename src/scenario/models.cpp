// The model registry's table (scenario/models.hpp), built from the registered systems' traits.
#include "stridemap/scenario/models.hpp"

#include <stdexcept>

#include "stridemap/scenario/runtime_models.hpp"

namespace stridemap {

namespace {
template <size_t... I>
std::vector<ModelInfo> all_models(std::index_sequence<I...>) {
  return {model_info_of<std::variant_alternative_t<I, AnySystem>>()...};
}
std::string prose_list(const std::vector<std::string>& items) {
  std::string s;
  for (size_t i = 0; i < items.size(); ++i)
    s += (i == 0 ? "" : i + 1 == items.size() ? (items.size() > 2 ? ", or " : " or ") : ", ") + items[i];
  return s;
}

// The runtime models, and whether the registry has been read (then it is fixed: the key table and
// model.type's choices are built from it once).
std::vector<RuntimeModel>& runtime_list() {
  static std::vector<RuntimeModel> list;
  return list;
}
bool registry_read = false;
}  // namespace

void register_runtime_model(RuntimeModel model) {
  if (registry_read)
    throw std::logic_error("register_runtime_model(" + model.info.name +
                           "): register walkers before anything reads a config or the key table");
  const std::vector<ModelInfo> shipped = all_models(std::make_index_sequence<std::variant_size_v<AnySystem>>{});
  for (const ModelInfo& m : shipped)
    if (m.name == model.info.name) throw std::logic_error("register_runtime_model: " + m.name + " is a shipped model");
  for (const RuntimeModel& m : runtime_list())
    if (m.info.name == model.info.name) throw std::logic_error("register_runtime_model: " + m.info.name + " twice");
  runtime_list().push_back(std::move(model));
}

std::vector<std::string> runtime_model_names() {
  std::vector<std::string> names;
  for (const RuntimeModel& m : runtime_list()) names.push_back(m.info.name);
  return names;
}

const RuntimeModel* runtime_model(const std::string& type) {
  for (const RuntimeModel& m : runtime_list())
    if (m.info.name == type) return &m;
  return nullptr;
}

const std::vector<ModelInfo>& registered_models() {
  static const std::vector<ModelInfo> models = [] {
    registry_read = true;
    std::vector<ModelInfo> all = all_models(std::make_index_sequence<std::variant_size_v<AnySystem>>{});
    for (const RuntimeModel& m : runtime_list()) all.push_back(m.info);
    return all;
  }();
  return models;
}

void no_compile_time_model(const std::string& type) {
  model_info(type);  // ConfigError for an unknown model.type
  throw std::logic_error("internal: model.type " + type +
                         " is registered at run time and has no compile-time system (scenario/runtime_models.hpp)");
}

const ModelInfo& model_info(const std::string& type) {
  std::vector<std::string> names;
  for (const ModelInfo& m : registered_models()) {
    if (m.name == type) return m;
    names.push_back(m.name);
  }
  throw ConfigError("model.type: '" + type + "' is not a registered model (" + prose_list(names) + ")");
}

std::string model_names_where(bool ModelInfo::*trait, bool value) {
  std::vector<std::string> names;
  for (const ModelInfo& m : registered_models())
    if (m.*trait == value) names.push_back(m.name);
  return prose_list(names);
}

std::string model_summaries() {
  std::vector<std::string> s;
  for (const ModelInfo& m : registered_models()) s.push_back(m.summary);
  return prose_list(s);
}

}  // namespace stridemap
