// YAML loading, flattening, overrides and validation of configuration values (see the header).
#include "stridemap/config/config.hpp"

#include <yaml-cpp/yaml.h>

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <cmath>
#include <fstream>
#include <sstream>

namespace stridemap {

std::string unknown_key_message(const std::string& key) {
  return "unknown config key '" + key + "' (did you mean '" + nearest_parameter(key) + "'?)";
}

namespace {

double parse_number(const std::string& key, const YAML::Node& n) {
  if (!n.IsScalar()) throw ConfigError(key + ": expected a number");
  const std::string s = n.Scalar();
  // YAML's .nan / .inf and plain nan are all rejected below as non-finite.
  try {
    size_t pos = 0;
    const std::string t = (s == ".nan" || s == ".NaN" || s == ".NAN") ? "nan" : s;
    const double v = std::stod(t, &pos);
    if (pos != t.size()) throw std::invalid_argument(s);
    return v;
  } catch (const std::exception&) {
    throw ConfigError(key + ": expected a number, got '" + s + "'");
  }
}

ConfigValue node_to_value(const std::string& key, const YAML::Node& n) {
  const ParamSpec* spec = find_parameter(key);
  if (!spec) throw ConfigError(unknown_key_message(key));
  switch (spec->type) {
    case ParamType::kNumber:
    case ParamType::kInteger:
      return parse_number(key, n);
    case ParamType::kString:
      if (!n.IsScalar()) throw ConfigError(key + ": expected a string");
      return n.Scalar();
    case ParamType::kVector: {
      if (!n.IsSequence()) throw ConfigError(key + ": expected a list of numbers, e.g. [0.0, -0.19, 0.38]");
      std::vector<double> v;
      for (size_t i = 0; i < n.size(); ++i) v.push_back(parse_number(key + "[" + std::to_string(i) + "]", n[i]));
      return v;
    }
    case ParamType::kStringList: {
      std::vector<std::string> v;
      if (n.IsScalar()) {
        v.push_back(n.Scalar());
      } else if (n.IsSequence()) {
        for (size_t i = 0; i < n.size(); ++i) {
          if (!n[i].IsScalar()) throw ConfigError(key + ": expected a list of names");
          v.push_back(n[i].Scalar());
        }
      } else if (!n.IsNull()) {
        throw ConfigError(key + ": expected a list of names");
      }
      return v;
    }
  }
  throw ConfigError(key + ": unsupported type");
}

// Limits that keep a hostile file from exhausting the stack or the memory; a real config is far inside.
constexpr int kMaxNesting = 8;           // sections within sections (the deepest key has 4 parts)
constexpr size_t kMaxKeyLength = 200;    // characters of one key
constexpr size_t kMaxListLength = 10000; // values of one list
constexpr long kMaxFileBytes = 1 << 20;  // a config file

std::string line_of(const YAML::Node& n) { return "line " + std::to_string(n.Mark().line + 1); }

// Flattens nested maps to dotted keys. A key given twice (twice in one map, or once dotted and once
// nested) is an error naming it, never "the last one wins"; so is nesting deeper than any key has,
// which is what a self-referencing alias (a: &x {b: *x}) becomes.
void flatten(const YAML::Node& node, const std::string& prefix, std::map<std::string, YAML::Node>& out, int depth) {
  if (node.IsMap()) {
    if (depth > kMaxNesting)
      throw ConfigError(prefix + ": sections nested more than " + std::to_string(kMaxNesting) +
                        " deep (a self-referencing YAML alias?)");
    std::map<std::string, std::string> seen;  // key -> where it was given
    for (const auto& kv : node) {
      if (!kv.first.IsScalar())
        throw ConfigError((prefix.empty() ? std::string("config") : prefix) + ": a key at " + line_of(kv.first) +
                          " is not a name (a list or a map used as a key)");
      const std::string k = kv.first.Scalar();
      if (k.size() > kMaxKeyLength)
        throw ConfigError("a key at " + line_of(kv.first) + " is " + std::to_string(k.size()) +
                          " characters long (the longest allowed is " + std::to_string(kMaxKeyLength) + ")");
      const std::string key = prefix.empty() ? k : prefix + "." + k;
      if (!seen.emplace(k, line_of(kv.first)).second)
        throw ConfigError(key + ": given twice (" + seen[k] + " and " + line_of(kv.first) + ")");
      // a map value is a section unless the key itself is a parameter
      if (kv.second.IsMap() && !find_parameter(key)) {
        flatten(kv.second, key, out, depth + 1);
      } else {
        if (out.count(key))
          throw ConfigError(key + ": given twice (as a dotted key and in a section, " + line_of(kv.first) + ")");
        if (kv.second.IsSequence() && kv.second.size() > kMaxListLength)
          throw ConfigError(key + ": a list of " + std::to_string(kv.second.size()) + " values (at most " +
                            std::to_string(kMaxListLength) + ")");
        out[key] = kv.second;
      }
    }
  } else if (!node.IsNull()) {
    throw ConfigError("config must be a YAML mapping of sections (model:, ground:, control: ...)");
  }
}

}  // namespace

std::string format_value(const ConfigValue& v) {
  std::ostringstream o;
  o.precision(17);
  if (const double* d = std::get_if<double>(&v)) {
    o << *d;
  } else if (const std::string* s = std::get_if<std::string>(&v)) {
    o << *s;
  } else if (const auto* vd = std::get_if<std::vector<double>>(&v)) {
    o << "[";
    for (size_t i = 0; i < vd->size(); ++i) o << (i ? ", " : "") << (*vd)[i];
    o << "]";
  } else if (const auto* vs = std::get_if<std::vector<std::string>>(&v)) {
    o << "[";
    for (size_t i = 0; i < vs->size(); ++i) o << (i ? ", " : "") << (*vs)[i];
    o << "]";
  }
  return o.str();
}

void Config::validate(const std::string& key, ConfigValue& v) const {
  const ParamSpec* spec = find_parameter(key);
  if (!spec) throw ConfigError(unknown_key_message(key));
  auto check_number = [&](const std::string& name, double x) {
    if (!std::isfinite(x)) throw ConfigError(name + ": value must be finite (got " + std::to_string(x) + ")");
    if (x < spec->min || x > spec->max) {
      std::ostringstream o;
      o << name << ": value " << x << " is out of bounds [" << spec->min << ", " << spec->max << "]";
      throw ConfigError(o.str());
    }
  };
  switch (spec->type) {
    case ParamType::kNumber:
      check_number(key, std::get<double>(v));
      break;
    case ParamType::kInteger: {
      const double x = std::get<double>(v);
      check_number(key, x);
      if (x != std::floor(x)) throw ConfigError(key + ": expected an integer");
      break;
    }
    case ParamType::kString: {
      const std::string& s = std::get<std::string>(v);
      if (!spec->choices.empty() && std::find(spec->choices.begin(), spec->choices.end(), s) == spec->choices.end()) {
        std::string c;
        for (size_t i = 0; i < spec->choices.size(); ++i) c += (i ? " | " : "") + spec->choices[i];
        throw ConfigError(key + ": '" + s + "' is not one of " + c);
      }
      break;
    }
    case ParamType::kVector: {
      const auto& vd = std::get<std::vector<double>>(v);
      for (size_t i = 0; i < vd.size(); ++i) check_number(key + "[" + std::to_string(i) + "]", vd[i]);
      break;
    }
    case ParamType::kStringList: {
      for (const std::string& s : std::get<std::vector<std::string>>(v))
        if (std::find(spec->choices.begin(), spec->choices.end(), s) == spec->choices.end()) {
          std::string c;
          for (size_t i = 0; i < spec->choices.size(); ++i) c += (i ? ", " : "") + spec->choices[i];
          throw ConfigError(key + ": unknown term '" + s + "' (known: " + c + ")");
        }
      break;
    }
  }
}

Config Config::from_yaml_text(const std::string& text, const std::string& origin) {
  Config c;
  c.origin_ = origin;
  // YAML::Load reads the first document; a marker starting another one after content is an error
  // (yaml-cpp 0.7's LoadAll can loop forever on malformed input, found by tests/fuzz/fuzz_config).
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ": malformed YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  std::istringstream lines(text);
  std::string line;
  bool content = false, ended = false;  // content seen; an end marker ('...') seen after it
  for (long n = 1; std::getline(lines, line); ++n) {
    const bool marker = (line.rfind("---", 0) == 0 || line.rfind("...", 0) == 0) &&
                        (line.size() == 3 || line[3] == ' ' || line[3] == '\t' || line[3] == '\r');
    const size_t first = line.find_first_not_of(" \t\r");
    const bool text_line = !marker && first != std::string::npos && line[first] != '#';
    if ((marker && line[0] == '-' && content) || (text_line && ended))
      throw ConfigError(origin + ": a second YAML document at line " + std::to_string(n) +
                        ": a config is one document");
    if (marker && line[0] == '.') ended = content;
    content = content || text_line;
  }
  std::map<std::string, YAML::Node> flat;
  flatten(root, "", flat, 0);
  for (const auto& [key, node] : flat) {
    ConfigValue v = node_to_value(key, node);
    c.validate(key, v);
    c.values_[key] = std::move(v);
  }
  return c;
}

Config Config::from_file(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw ConfigError("cannot read config file '" + path + "': " + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    throw ConfigError("config file '" + path + "' is not a regular file (" +
                      (S_ISDIR(st.st_mode) ? "a directory" : "a device, pipe or socket") + ")");
  if (st.st_size > kMaxFileBytes)
    throw ConfigError("config file '" + path + "' is " + std::to_string(st.st_size) + " bytes (at most " +
                      std::to_string(kMaxFileBytes) + ")");
  std::ifstream in(path);
  if (!in) throw ConfigError("cannot read config file '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  Config c = from_yaml_text(ss.str(), path);
  c.check_required();
  return c;
}

void Config::check_required() const {
  for (const ParamSpec& p : parameter_table())
    if (p.required && !has(p.key)) {
      std::string choices;
      for (size_t i = 0; i < p.choices.size(); ++i) choices += (i ? " | " : "") + p.choices[i];
      throw ConfigError(p.key + ": required, and config file '" + origin_ + "' does not set it" +
                        (choices.empty() ? "" : " (" + choices + ")"));
    }
}

void Config::set(const std::string& assignment) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) throw ConfigError("--set expects KEY=VALUE, got '" + assignment + "'");
  const std::string key = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  if (!find_parameter(key)) throw ConfigError(unknown_key_message(key));
  YAML::Node n;
  try {
    n = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(key + ": cannot parse value '" + text + "': " + e.msg);
  }
  ConfigValue v = node_to_value(key, n);
  validate(key, v);
  values_[key] = std::move(v);
}

void Config::set_value(const std::string& key, const ConfigValue& value) {
  ConfigValue v = value;
  validate(key, v);
  values_[key] = std::move(v);
}

namespace {
const ParamSpec& spec_or_throw(const std::string& key) {
  const ParamSpec* s = find_parameter(key);
  if (!s) throw std::logic_error("internal: unregistered key " + key);
  return *s;
}
}  // namespace

double Config::number(const std::string& key) const {
  const ParamSpec& s = spec_or_throw(key);
  auto it = values_.find(key);
  if (it != values_.end()) return std::get<double>(it->second);
  return std::stod(s.default_text);
}

long Config::integer(const std::string& key) const { return static_cast<long>(number(key)); }

std::string Config::string(const std::string& key) const {
  const ParamSpec& s = spec_or_throw(key);
  auto it = values_.find(key);
  if (it != values_.end()) return std::get<std::string>(it->second);
  return s.default_text;
}

std::vector<double> Config::vector(const std::string& key) const {
  spec_or_throw(key);
  auto it = values_.find(key);
  if (it == values_.end()) throw ConfigError(key + ": required but not set");
  return std::get<std::vector<double>>(it->second);
}

std::vector<double> Config::vector(const std::string& key, size_t n) const {
  std::vector<double> v = vector(key);
  if (v.size() != n)
    throw ConfigError(key + ": expected " + std::to_string(n) + " values for model.type " + string("model.type") +
                      ", got " + std::to_string(v.size()));
  return v;
}

std::optional<std::vector<double>> Config::optional_vector(const std::string& key, size_t n) const {
  if (!has(key)) return std::nullopt;
  return vector(key, n);
}

std::vector<std::string> Config::string_list(const std::string& key) const {
  spec_or_throw(key);
  auto it = values_.find(key);
  if (it != values_.end()) return std::get<std::vector<std::string>>(it->second);
  return {};
}

std::vector<std::string> Config::keys() const {
  std::vector<std::string> k;
  for (const auto& kv : values_) k.push_back(kv.first);
  return k;
}

const ConfigValue& Config::value(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end()) throw std::logic_error("internal: " + key + " is not set");
  return it->second;
}

std::map<std::string, std::string> Config::effective_values() const {
  std::map<std::string, std::string> out;
  for (const ParamSpec& p : parameter_table()) {
    if (p.limits_only) continue;  // a rerun with a larger budget resumes the same journal
    auto it = values_.find(p.key);
    if (it != values_.end()) {
      out[p.key] = format_value(it->second);
    } else if (p.has_default) {
      out[p.key] = p.default_text;
    }
  }
  return out;
}

}  // namespace stridemap
