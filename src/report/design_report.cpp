// The design report (report/design_report.hpp).
#include "stridemap/report/design_report.hpp"

#include "stridemap/report/stability_report.hpp"

namespace stridemap {

using nlohmann::json;

DesignReport design_report(const Config& c, const std::vector<std::string>& keys,
                             const std::vector<DesignTarget>& targets, bool guess_by_sim) {
  if (keys.empty()) throw ConfigError("--free: name at least one config key");
  std::unique_ptr<ReturnMap> map = make_return_map(c);
  Eigen::VectorXd guess = map->initial_state();
  if (guess_by_sim) guess = guess_by_iteration(*map, guess, 20);
  DesignReport out;
  out.result = design_gait(*map, guess, keys, targets);
  const DesignResult& r = out.result;
  json& j = out.json;
  j["converged"] = r.converged;
  j["reason"] = r.reason;
  j["iterations"] = r.iterations;
  j["residual"] = r.residual;
  json p = json::object();
  for (size_t i = 0; i < keys.size(); ++i) p[keys[i]] = r.parameters[i];
  j["parameters"] = p;
  j["fixed_point"] = std::vector<double>(r.x.data(), r.x.data() + r.x.size());
  json a = json::object();
  for (const auto& [f, v] : r.achieved) a[f] = v;
  j["achieved"] = a;
  if (r.converged) {
    // the stability of the designed gait, starting from the designed cycle
    Config c2 = c;
    for (size_t i = 0; i < keys.size(); ++i) c2.set_value(keys[i], r.parameters[i]);
    const int nq = map->dim() / 2;
    c2.set_value("initial.q", std::vector<double>(r.x.data(), r.x.data() + nq));
    c2.set_value("initial.qd", std::vector<double>(r.x.data() + nq, r.x.data() + 2 * nq));
    std::unique_ptr<ReturnMap> m2 = make_return_map(c2);
    const StabilityAnalysis s = analyze_stability(*m2, AnalyzeOptions{});
    j["stability"] = report_json(*m2, s);
  }
  return out;
}

}  // namespace stridemap
