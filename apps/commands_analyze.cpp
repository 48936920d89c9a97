// `stridemap analyze`: the stability report of a config's limit cycle (text, --json, --markdown FILE).
#include <iostream>

#include "cli_common.hpp"
#include "stridemap/report/stability_report.hpp"

namespace stridemap::cli {

int run_analyze(const CommonOptions& o, const std::string& markdown_path, const ShootingChoice& shooting) {
  const Config c = load_config(o);
  std::unique_ptr<ReturnMap> map = make_return_map(c);
  AnalyzeOptions opt;
  if (!shooting.method.empty()) opt.fixed_point.method = shooting.method;
  opt.fixed_point.segments = shooting.segments;
  opt.fixed_point.slices = shooting.slices;
  const StabilityAnalysis a = analyze_stability(*map, opt);
  if (!markdown_path.empty()) write_file_atomic(markdown_path, report_markdown(*map, a));
  if (o.json) {
    std::cout << report_json(*map, a).dump(2) << "\n";
  } else {
    std::cout << report_text(*map, a);
  }
  return 0;
}

}  // namespace stridemap::cli
