// The model's keys and ModelOptions::from_config (scenario/model_options.hpp): model.type's choices and
// the models' own keys are gathered from the model registry (scenario/models.hpp).
#include "stridemap/scenario/model_options.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>

#include "stridemap/scenario/models.hpp"

namespace stridemap {

KeyGroup model_keys() {
  std::vector<std::string> names;
  for (const ModelInfo& m : registered_models()) names.push_back(m.name);
  KeyGroup g = {required_in_file(string_key("model.type", names.front(), names,
      "walking model: " + model_summaries() + " (required in a config file)"))};
  std::map<std::string, std::vector<std::string>> readers;
  for (const ModelInfo& m : registered_models())
    for (const ParamSpec& p : m.parameters) {
      if (p.key.rfind("model.", 0) != 0)
        throw std::logic_error("internal: model " + m.name + " declares " + p.key + " (model keys start with model.)");
      auto it = std::find_if(g.begin(), g.end(), [&](const ParamSpec& q) { return q.key == p.key; });
      if (it == g.end()) {
        g.push_back(p);
      } else if (it->type != p.type || it->default_text != p.default_text || it->min != p.min || it->max != p.max ||
                 it->units != p.units) {
        throw std::logic_error("internal: model " + m.name + " declares " + p.key + " differently from " +
                               readers[p.key].front());
      }
      readers[p.key].push_back(m.name);
    }
  for (ParamSpec& p : g) {
    const auto it = readers.find(p.key);
    if (it == readers.end() || it->second.size() < 2) continue;
    std::string list;
    for (const std::string& n : it->second) list += (list.empty() ? "" : ", ") + n;
    p.doc += " (" + list + ")";
  }
  g.push_back(number_key("ground.slope", "rad", 0.0, -0.5, 0.5,
      "ground slope, downhill positive; the paper's controlled gaits walk on level ground (0)"));
  return g;
}

ModelOptions ModelOptions::from_config(const Config& c) {
  ModelOptions o;
  o.type = c.string("model.type");
  // The model.* keys each model reads: a key of another model's is an error, not silently ignored.
  const ModelInfo& info = model_info(o.type);
  std::vector<std::string> own;
  for (const ParamSpec& p : info.parameters) own.push_back(p.key);
  for (const std::string& key : c.keys())
    if (key.rfind("model.", 0) == 0 && key != "model.type" && std::find(own.begin(), own.end(), key) == own.end()) {
      std::string list;
      for (const std::string& k : own) list += (list.empty() ? "" : ", ") + k;
      throw ConfigError(key + ": does not apply to model.type " + o.type + " (its keys: " +
                        (list.empty() ? "none; the slope is ground.slope" : list) + ")");
    }
  o.slope = c.number("ground.slope");
  return o;
}

}  // namespace stridemap
