// `stridemap design`: recover unstated parameters by solving for a limit cycle with given features,
// then report the stability of the designed gait (report/design_report.hpp).
#include <iostream>
#include <sstream>

#include "cli_common.hpp"
#include "stridemap/report/design_report.hpp"

namespace stridemap::cli {

namespace {
std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep))
    if (!item.empty()) out.push_back(item);
  return out;
}
}  // namespace

int run_design(const CommonOptions& o, const std::string& free_s, const std::string& target_s, bool guess_by_sim) {
  const Config c = load_config(o);
  const std::vector<std::string> keys = split(free_s, ',');
  std::vector<DesignTarget> targets;
  for (const std::string& t : split(target_s, ',')) {
    const size_t eq = t.find('=');
    if (eq == std::string::npos) throw ConfigError("--target: expected FEATURE=VALUE, got '" + t + "'");
    DesignTarget d;
    d.feature = t.substr(0, eq);
    d.value = parse_vector("--target " + d.feature, t.substr(eq + 1), 1)[0];
    targets.push_back(d);
  }
  const DesignReport d = design_report(c, keys, targets, guess_by_sim);
  const DesignResult& r = d.result;
  const json& j = d.json;
  if (o.json) {
    std::cout << j.dump(2) << "\n";
    return r.converged ? 0 : 1;
  }
  std::cout << "stridemap design: " << (r.converged ? "converged" : "FAILED") << " (" << r.reason << ", "
            << r.iterations << " iterations)\n";
  std::cout.precision(12);
  for (size_t i = 0; i < keys.size(); ++i) std::cout << "  " << keys[i] << " = " << r.parameters[i] << "\n";
  for (const auto& [f, v] : r.achieved) std::cout << "  achieved " << f << " = " << v << "\n";
  std::cout << "  fixed point: " << r.x.transpose() << "\n";
  if (r.converged) {
    std::cout << "  designed gait: " << j["stability"]["verdict"].get<std::string>() << ", spectral radius "
              << j["stability"]["spectral_radius"].dump() << "\n";
  }
  return r.converged ? 0 : 1;
}

void add_design_command(CLI::App& app, int& exit_code) {
  struct Args {
    CommonOptions common;
    std::string free_keys, targets;
    bool guess_sim = false;
  };
  auto a = std::make_shared<Args>();
  auto* sub = app.add_subcommand("design", "solve for free parameters so that the limit cycle hits targets");
  add_common(sub, a->common);
  sub->add_option("--free", a->free_keys, "comma-separated numeric config keys to solve for")->required();
  sub->add_option("--target", a->targets, "comma-separated FEATURE=VALUE (q2=-0.19,step_time=0.725)")->required();
  sub->add_flag("--guess-by-simulation", a->guess_sim, "start from the state after 20 map iterations");
  sub->callback([a, &exit_code] { exit_code = run_design(a->common, a->free_keys, a->targets, a->guess_sim); });
}

}  // namespace stridemap::cli
