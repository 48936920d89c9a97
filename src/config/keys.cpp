// The helpers that declare a config key (config/keys.hpp).
#include "stridemap/config/keys.hpp"

#include <sstream>

namespace stridemap {

namespace {
std::string number_text(double v) {
  std::ostringstream d;
  d << v;
  return d.str();
}
}  // namespace

ParamSpec number_key(std::string key, std::string units, double def, double lo, double hi, std::string doc) {
  return ParamSpec{std::move(key), ParamType::kNumber, std::move(units), number_text(def), lo, hi, {}, std::move(doc)};
}

ParamSpec integer_key(std::string key, double def, double lo, double hi, std::string doc) {
  return ParamSpec{std::move(key), ParamType::kInteger, "-", number_text(def), lo, hi, {}, std::move(doc)};
}

ParamSpec string_key(std::string key, std::string def, std::vector<std::string> choices, std::string doc) {
  return ParamSpec{std::move(key), ParamType::kString, "-", std::move(def), 0, 0, std::move(choices), std::move(doc)};
}

ParamSpec vector_key(std::string key, std::string units, std::string default_text, double lo, double hi,
                     std::string doc) {
  return ParamSpec{std::move(key), ParamType::kVector, std::move(units), std::move(default_text), lo, hi, {},
                   std::move(doc)};
}

ParamSpec string_list_key(std::string key, std::string default_text, std::vector<std::string> choices,
                          std::string doc) {
  return ParamSpec{std::move(key),  ParamType::kStringList, "-", std::move(default_text), 0, 0, std::move(choices),
                   std::move(doc)};
}

ParamSpec without_default(ParamSpec spec) {
  spec.has_default = false;
  return spec;
}

ParamSpec required_in_file(ParamSpec spec) {
  spec.required = true;
  return spec;
}

ParamSpec limits_only(ParamSpec spec) {
  spec.limits_only = true;
  return spec;
}

std::string effective_text(const Config& config, const std::vector<KeyGroup>& groups) {
  std::string text;
  for (const KeyGroup& g : groups)
    for (const ParamSpec& p : g)
      text += p.key + "=" +
              (config.has(p.key) ? format_value(config.value(p.key)) : p.has_default ? p.default_text : "(unset)") + "\n";
  return text;
}

}  // namespace stridemap
