// The table of every configuration key (units, default, bounds, meaning), gathered from the key groups
// the layers declare (config/keys.hpp), with look-up, nearest-key suggestions and the Markdown table
// docs/config.md is generated from (`stridemap keys --markdown`).
#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <unordered_map>

#include "stridemap/config/keys.hpp"

namespace stridemap {

const std::vector<ParamSpec>& parameter_table() {
  static const std::vector<ParamSpec> table = [] {
    std::vector<ParamSpec> t;
    for (KeyGroup& g : all_key_groups())
      for (ParamSpec& p : g) {
        for (const ParamSpec& q : t)
          if (q.key == p.key) throw std::logic_error("internal: config key " + p.key + " is declared twice");
        t.push_back(std::move(p));
      }
    return t;
  }();
  return table;
}

const ParamSpec* find_parameter(const std::string& key) {
  // an index over the table, built once with it: a scenario reads dozens of keys, and continuation
  // builds one at every parameter value it evaluates
  static const std::unordered_map<std::string_view, const ParamSpec*> index = [] {
    std::unordered_map<std::string_view, const ParamSpec*> m;
    for (const ParamSpec& p : parameter_table()) m.emplace(p.key, &p);
    return m;
  }();
  const auto it = index.find(key);
  return it == index.end() ? nullptr : it->second;
}

namespace {
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}
}  // namespace

std::string nearest_parameter(const std::string& key) {
  std::string best;
  size_t best_d = SIZE_MAX;
  for (const ParamSpec& p : parameter_table()) {
    // compare with the whole key and with its last component, so 'slop' finds ground.slope
    const std::string last = p.key.substr(p.key.rfind('.') + 1);
    const size_t d = std::min(edit_distance(key, p.key), edit_distance(key, last) + 1);
    if (d < best_d) {
      best_d = d;
      best = p.key;
    }
  }
  return best;
}

std::string parameter_table_markdown() {
  std::ostringstream o;
  o << "| key | units | default | bounds / choices | meaning |\n|---|---|---|---|---|\n";
  for (const ParamSpec& p : parameter_table()) {
    std::string bounds;
    if (!p.choices.empty()) {
      for (size_t i = 0; i < p.choices.size(); ++i) bounds += (i ? ", " : "") + p.choices[i];
    } else if (p.type == ParamType::kNumber || p.type == ParamType::kInteger || p.type == ParamType::kVector) {
      std::ostringstream b;
      b << "[" << p.min << ", " << p.max << "]";
      bounds = b.str();
    }
    o << "| `" << p.key << "` | " << p.units << " | " << p.default_text << " | " << bounds << " | " << p.doc
      << " |\n";
  }
  return o.str();
}

}  // namespace stridemap
