// `stridemap report CONFIG [--out DIR] [--include DIR ...]`: one self-contained HTML page about a
// config's limit cycle (issue 19): the verdict and stability report with the accuracy of each figure,
// the walker animated over the cycle, phase portraits, torques over one stride, the multipliers on the
// unit circle, and sections made from the output folders of continue, stability-map, orbit-diagram
// and robustness runs. The page's script and style are apps/report/report.js and report.css, compiled
// in (the generated report_assets.hpp); the data is inlined as one JSON document, so the page needs
// no network when viewed.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli_common.hpp"
#include "report_assets.hpp"  // generated: kReportCss, kReportJs
#include "stridemap/report/gait_animation.hpp"
#include "stridemap/report/stability_report.hpp"

namespace stridemap::cli {

namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The output folder of another command, recognised by its files: continue (branch.json), stability-map
// (stability_map.json), orbit-diagram (orbit.json), robustness (MEASURE.json with a "measure"). Each
// JSON file is embedded parsed, each CSV as text. Bad input (ConfigError naming --include) otherwise.
json read_included_folder(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw ConfigError("--include " + dir + ": not a directory");
  json files = json::object(), csv = json::object();
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const fs::path& p = e.path();
    if (!e.is_regular_file()) continue;
    const std::string name = p.filename().string();
    if (p.extension() == ".json") {
      try {
        files[name] = json::parse(read_text(p));
      } catch (const json::exception& x) {
        throw ConfigError("--include " + dir + ": " + name + " is not valid JSON (" + x.what() + ")");
      }
    } else if (p.extension() == ".csv") {
      csv[name] = read_text(p);
    }
  }
  if (ec) throw ConfigError("--include " + dir + ": cannot read it: " + ec.message());
  std::string kind;
  if (files.contains("branch.json")) kind = "continue";
  else if (files.contains("stability_map.json")) kind = "stability-map";
  else if (files.contains("orbit.json")) kind = "orbit-diagram";
  else
    for (const auto& [name, j] : files.items())
      if (j.is_object() && j.contains("measure") && (j.contains("records") || j.contains("rows"))) kind = "robustness";
  if (kind.empty())
    throw ConfigError("--include " + dir + ": no output of continue (branch.json), stability-map (stability_map.json), "
                      "orbit-diagram (orbit.json) or robustness (MEASURE.json) found there");
  return {{"kind", kind}, {"folder", dir}, {"files", files}, {"csv", csv}};
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

// JSON inside <script type="application/json">: "<" only occurs inside strings, where \u003c is the
// same character; no "</script>" can end the element early.
std::string script_safe(const std::string& json_text) {
  std::string o;
  o.reserve(json_text.size());
  for (char c : json_text) {
    if (c == '<') o += "\\u003c";
    else o += c;
  }
  return o;
}

std::string report_page(const json& data) {
  std::ostringstream h;
  h << "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
    << "<link rel=\"icon\" href=\"data:,\">\n"  // no favicon request: the page asks nothing of the network
    << "<title>stridemap report: " << html_escape(data["report"]["model"].get<std::string>()) << ", "
    << html_escape(data["provenance"]["config"].get<std::string>()) << "</title>\n"
    << "<style>\n" << kReportCss << "</style>\n</head>\n<body>\n"
    << "<noscript><p>This report draws its figures with JavaScript; the text report follows.</p><pre>"
    << html_escape(data["text_report"].get<std::string>()) << "</pre></noscript>\n"
    << "<main id=\"report\"></main>\n"
    << "<script type=\"application/json\" id=\"stridemap-data\">" << script_safe(data.dump()) << "</script>\n"
    << "<script>\n" << kReportJs << "</script>\n</body>\n</html>\n";
  return h.str();
}

}  // namespace

int run_report(const CommonOptions& o, const std::string& out_dir, const std::vector<std::string>& includes) {
  const Config c = load_config(o);
  json included = json::array();
  for (const std::string& d : includes) included.push_back(read_included_folder(d));  // before any computing
  prepare_output(out_dir);
  std::unique_ptr<ReturnMap> map = make_return_map(c);
  AnalyzeOptions opt;
  opt.accuracy = true;
  const StabilityAnalysis a = analyze_stability(*map, opt);
  json report = report_json(*map, a);
  report = stamp_json(report);
  json data = {{"report", report},
               {"text_report", report_text(*map, a)},
               {"provenance", report["provenance"]},
               {"coordinates", map->coordinate_names()},
               {"includes", included}};
  if (a.converged) data["cycle"] = gait_animation(*map, a.fixed_point.x);
  const std::string html = out_dir + "/report.html", js = out_dir + "/report.json";
  write_file_atomic(html, report_page(data));
  write_file_atomic(js, report.dump(2) + "\n");  // stamped above: the page shows the same provenance
  if (o.json) {
    json j = report;
    j["files"] = {html, js};
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << report_text(*map, a) << "wrote " << html << " (open it in a browser), " << js << "\n";
  }
  return a.converged ? 0 : 1;
}

void add_report_command(CLI::App& app, int& exit_code) {
  struct Args {
    CommonOptions common;
    std::string out = "report";
    std::vector<std::string> includes;
  };
  auto a = std::make_shared<Args>();
  auto* sub = app.add_subcommand("report", "one self-contained HTML page: stability report, the gait animated, figures");
  add_common(sub, a->common);
  sub->add_option("--out", a->out, "directory for report.html and report.json (default: report)");
  sub->add_option("--include", a->includes,
                  "an output folder of continue, stability-map, orbit-diagram or robustness, as a further section "
                  "(repeatable)");
  sub->callback([a, &exit_code] { exit_code = run_report(a->common, a->out, a->includes); });
}

}  // namespace stridemap::cli
