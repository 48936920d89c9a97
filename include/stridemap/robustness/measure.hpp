// A robustness measure as a value: its name, what it computes, how it runs, the figures a table of its
// results shows per row (--along, --compare), its text summary and the figure
// analysis/plot_robustness.py draws of it. One registry, measures(); adding a measure adds one entry
// there, and the dispatchers (run_measure, headline_figures, the command's text) look it up by name.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "stridemap/config/config.hpp"
#include "stridemap/robustness/measures.hpp"

namespace stridemap {

// Figures that summarise a result, in a fixed order (name, number or null).
using HeadlineFigures = std::vector<std::pair<std::string, nlohmann::json>>;

struct Measure {
  std::string name;
  std::string description;  // one line
  // `reference`: the limit cycle found by the caller (null: found from the config, as run_measure says).
  std::function<MeasureResult(const Config&, const SweepOptions&, const GaitReference* reference)> run;
  std::function<HeadlineFigures(const MeasureResult&)> headline;
  // The lines after the reference gait's in `stridemap robustness`'s text output.
  std::function<std::string(const MeasureResult&)> text;
  // The figure plot_robustness.py draws of NAME.json ("": none; the script's PLOTS table has the same names).
  std::string plot;
};

// Every measure, in the order of `--measure`'s choices.
const std::vector<Measure>& measures();

// ConfigError ("--measure: unknown measure ...") for a name not in measures().
const Measure& find_measure(const std::string& name);

}  // namespace stridemap
