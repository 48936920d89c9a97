// The model registry's table (scenario/models.hpp), built from the registered systems' traits.
#include "stridemap/scenario/models.hpp"

namespace stridemap {

namespace {
template <class S>
ModelInfo info_of() {
  ModelInfo m;
  m.name = S::name();
  m.summary = S::summary();
  m.has_support_side = S::has_support_side;
  m.has_controller = S::has_controller;
  m.has_push_model = S::has_push_model;
  m.dimensionless = S::dimensionless;
  m.nq = S::nq;
  m.parameters = S::parameter_keys();
  m.leg_length = &S::leg_length;
  return m;
}
template <size_t... I>
std::vector<ModelInfo> all_models(std::index_sequence<I...>) {
  return {info_of<std::variant_alternative_t<I, AnySystem>>()...};
}
std::string prose_list(const std::vector<std::string>& items) {
  std::string s;
  for (size_t i = 0; i < items.size(); ++i)
    s += (i == 0 ? "" : i + 1 == items.size() ? (items.size() > 2 ? ", or " : " or ") : ", ") + items[i];
  return s;
}
}  // namespace

const std::vector<ModelInfo>& registered_models() {
  static const std::vector<ModelInfo> models = all_models(std::make_index_sequence<std::variant_size_v<AnySystem>>{});
  return models;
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
