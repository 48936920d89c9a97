// Sweeps over parameters: stability_map and orbit_diagram (diagrams/diagrams.hpp), the robustness
// measures (robustness/measure.hpp, along a branch and side by side) and continue_ (the run of
// `stridemap continue`, continuation/branch_run.hpp). Each returns `report`, the dict of the matching
// command's --json, and the same figures as numpy arrays; thread counts as the commands' --threads
// (0: all cores; results do not depend on them); progress on stderr when it is a terminal.
#include <pybind11/complex.h>
#include <pybind11/stl.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <thread>

#include "bindings.hpp"
#include "convert.hpp"
#include "interrupt.hpp"
#include "stridemap/continuation/branch_run.hpp"
#include "stridemap/diagrams/bifurcation_curves.hpp"
#include "stridemap/diagrams/diagrams.hpp"
#include "stridemap/robustness/measure.hpp"
#include "stridemap/robustness/robustness_run.hpp"
#include "stridemap/robustness/walker.hpp"

namespace stridemap::python {

namespace {

using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Progress stderr_progress(const char* what) {
  if (!isatty(STDERR_FILENO)) return {};
  return [what](int done, int total) { std::fprintf(stderr, "\r%s: %d/%d%s", what, done, total, done == total ? "\n" : ""); };
}

int thread_count(int threads, long work) {
  if (threads < 0 || threads > 1024) throw ConfigError("threads: " + std::to_string(threads) + " is not in 0..1024");
  if (threads == 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return static_cast<int>(std::min<long>(threads, std::max<long>(1, work)));
}

GridAxis grid_axis(const std::string& option, const py::tuple& t) {
  if (t.size() != 4) throw ConfigError(option + ": expected (KEY, FROM, TO, N)");
  // the text KEY:FROM:TO:N of the command, so that the axis is checked (and its values computed) the same way
  // (numbers in their shortest round-trip form, so the value parsed back is the one given)
  std::string text = py::str(t[0]).cast<std::string>();
  for (int i = 1; i < 3; ++i) text += ":" + to_json(t[i], option).dump();
  text += ":" + std::string(py::str(t[3]));
  return parse_grid_axis(option, text);
}

py::dict stability_map_py(const Config& c, const py::tuple& x, const py::tuple& y, int threads, bool boundaries) {
  const GridAxis ax = grid_axis("--x", x), ay = grid_axis("--y", y);
  check_stability_map_axes(ax, ay, boundaries);
  threads = thread_count(threads, std::max(ax.n, ay.n));
  struct Done {
    std::vector<StabilityCell> cells;
    BifurcationCurves curves;
  };
  const Done d = run_released([&] {
    Done r;
    r.cells = stability_map(c, ax, ay, threads, stderr_progress("stability map"));
    if (boundaries) r.curves = bifurcation_curves(c, ax, ay, r.cells, threads, {}, stderr_progress("boundaries (rows)"));
    return r;
  });
  // the report of `stridemap stability-map --json` (apps/commands_diagrams.cpp)
  json arr = json::array();
  for (const auto& cell : d.cells)
    arr.push_back({{"x", cell.x}, {"y", cell.y}, {"outcome", cell.outcome}, {"spectral_radius", cell.spectral_radius},
                   {"period", cell.period}, {"detail", cell.detail}});
  json report = {{"x", ax.key}, {"y", ay.key}, {"nx", ax.n}, {"ny", ay.n}, {"cells", arr}};
  if (boundaries) report["boundaries"] = bifurcation_curves_to_json(d.curves);
  std::vector<double> xs, ys;
  for (int i = 0; i < ax.n; ++i) xs.push_back(ax.value(i));
  for (int j = 0; j < ay.n; ++j) ys.push_back(ay.value(j));
  const py::ssize_t nx = ax.n, ny = ay.n;
  py::array_t<double> rho({ny, nx}), period({ny, nx});
  py::list outcome;
  long dim = 0;
  for (const auto& cell : d.cells) dim = std::max<long>(dim, cell.fixed_point.size());
  py::array_t<double> fixed({ny, nx, static_cast<py::ssize_t>(dim)});
  auto r = rho.mutable_unchecked<2>();
  auto p = period.mutable_unchecked<2>();
  auto f = fixed.mutable_unchecked<3>();
  for (py::ssize_t j = 0; j < ny; ++j) {
    py::list row;
    for (py::ssize_t i = 0; i < nx; ++i) {
      const StabilityCell& cell = d.cells[size_t(j * nx + i)];
      const bool cycle = cell.outcome == "stable" || cell.outcome == "unstable";
      r(j, i) = cycle ? cell.spectral_radius : kNaN;
      p(j, i) = cycle ? cell.period : kNaN;
      for (long k = 0; k < dim; ++k) f(j, i, k) = k < cell.fixed_point.size() ? cell.fixed_point[k] : kNaN;
      row.append(cell.outcome);
    }
    outcome.append(row);
  }
  py::dict out;
  out["report"] = to_python(report);
  out["x"] = to_numpy(xs);
  out["y"] = to_numpy(ys);
  out["outcome"] = outcome;
  out["spectral_radius"] = rho;
  out["period"] = period;
  out["fixed_point"] = fixed;
  out["boundaries"] = boundaries ? to_python(bifurcation_curves_to_json(d.curves)) : py::object(py::none());
  return out;
}

py::dict orbit_diagram_py(const Config& c, const std::string& key, double from, double to, int n, int transient,
                          int record, int chains, int threads) {
  OrbitDiagramOptions opt;
  opt.key = key;
  opt.from = from;
  opt.to = to;
  opt.n = n;
  opt.transient = transient;
  opt.record = record;
  opt.chains = chains;
  // the bounds of the command's --n, --transient, --record
  if (n < 1 || n > kMaxGridPoints) throw ConfigError("n: " + std::to_string(n) + " is not in 1.." + std::to_string(kMaxGridPoints));
  if (transient < 0 || transient > 1000000) throw ConfigError("transient: " + std::to_string(transient) + " is not in 0..1000000");
  if (record < 1 || record > 100000) throw ConfigError("record: " + std::to_string(record) + " is not in 1..100000");
  check_orbit_diagram(c, opt);
  thread_count(threads, 1);  // its bounds, before any work
  const std::vector<OrbitDiagramColumn> cols =
      run_released([&] {
        OrbitDiagramShare share;
        share.threads = thread_count(threads, opt.chains);
        return orbit_diagram(c, opt, stderr_progress("orbit diagram"), nullptr, {}, share);
      });
  json j = json::array();
  for (const auto& col : cols) j.push_back({{"parameter", col.parameter}, {"outcome", col.outcome}, {"period", col.period}});
  const json report = {{"param", opt.key}, {"chains", opt.chains}, {"columns", j}};
  const py::ssize_t nc = static_cast<py::ssize_t>(cols.size()), nr = record;
  py::array_t<double> param(nc), step_time({nc, nr}), step_length({nc, nr});
  py::array_t<int> period(nc);
  auto st = step_time.mutable_unchecked<2>();
  auto sl = step_length.mutable_unchecked<2>();
  py::list outcome, states;
  for (py::ssize_t i = 0; i < nc; ++i) {
    const OrbitDiagramColumn& col = cols[size_t(i)];
    param.mutable_at(i) = col.parameter;
    period.mutable_at(i) = col.period;
    outcome.append(col.outcome);
    for (py::ssize_t k = 0; k < nr; ++k) {
      st(i, k) = size_t(k) < col.step_time.size() ? col.step_time[size_t(k)] : kNaN;
      sl(i, k) = size_t(k) < col.step_length.size() ? col.step_length[size_t(k)] : kNaN;
    }
    Eigen::MatrixXd s(long(col.state.size()), col.state.empty() ? 0 : col.state.front().size());
    for (size_t k = 0; k < col.state.size(); ++k) s.row(long(k)) = col.state[k].transpose();
    states.append(to_numpy(s));
  }
  py::dict out;
  out["report"] = to_python(report);
  out["parameter"] = param;
  out["period"] = period;
  out["outcome"] = outcome;
  out["step_time"] = step_time;
  out["step_length"] = step_length;
  out["state"] = states;
  return out;
}

// robustness.along.* from (KEY, FROM, TO, COUNT), as --along KEY=FROM:TO:COUNT sets them.
void apply_along(Config& c, const py::tuple& along) {
  if (along.size() != 4) throw ConfigError("along: expected (KEY, FROM, TO, COUNT), e.g. ('ground.slope', 0.03, 0.07, 5)");
  c.set_value("robustness.along.key", py::str(along[0]).cast<std::string>());
  const char* keys[] = {"robustness.along.from", "robustness.along.to", "robustness.along.count"};
  for (int i = 0; i < 3; ++i) c.set_value(keys[i], to_vector(py::make_tuple(along[i + 1]), 1, keys[i])[0]);
}

py::dict robustness_py(const Config& config_in, const std::string& measure, int threads, const std::optional<py::tuple>& along,
                       const std::vector<Config>& compare) {
  Config config = config_in;
  find_measure(measure);  // ConfigError naming the measure
  if (along) apply_along(config, *along);
  const std::string mode = robustness_mode(config, !compare.empty());
  std::vector<std::pair<std::string, Config>> configs;
  if (!compare.empty()) {
    configs.emplace_back(config.origin(), config);
    for (const Config& other : compare) configs.emplace_back(other.origin(), other);
  }
  SweepOptions sweep;
  if (threads < 0 || threads > 1024) throw ConfigError("threads: " + std::to_string(threads) + " is not in 0..1024");
  sweep.threads = threads;  // 0: all cores
  sweep.progress = isatty(STDERR_FILENO) != 0;
  const RobustnessRun d = run_released([&] { return run_robustness(measure, mode, config, configs, sweep); });
  const json j = robustness_json(d, config.origin());
  py::dict out;
  out["report"] = to_python(j);
  // the records (or rows) as columns: one numpy array per numeric field, a list otherwise
  const std::vector<json>& items = mode.empty() ? d.result.records : d.table.rows;
  const std::vector<std::string>& names = mode.empty() ? d.result.csv_columns : d.table.columns;
  py::dict columns;
  for (const std::string& name : names) {
    bool numeric = true;
    for (const json& e : items)
      if (e.contains(name) && !e[name].is_number() && !e[name].is_null() && !e[name].is_boolean()) numeric = false;
    if (numeric) {
      std::vector<double> v;
      for (const json& e : items)
        v.push_back(e.contains(name) && e[name].is_number() ? e[name].get<double>()
                    : e.contains(name) && e[name].is_boolean() ? double(e[name].get<bool>())
                                                               : kNaN);
      columns[py::str(name)] = to_numpy(v);
    } else {
      py::list l;
      for (const json& e : items) l.append(e.contains(name) ? to_python(e[name]) : py::none());
      columns[py::str(name)] = l;
    }
  }
  out["columns"] = columns;
  return out;
}

// A branch by point: param, x (points x dim), period, step_length, spectral_radius, stable, events,
// (the event sequence), label, multipliers (points x most, complex, NaN-padded), bifurcations (dicts).
py::dict branch_arrays(const Branch& b) {
  const py::ssize_t n = static_cast<py::ssize_t>(b.points.size());
  size_t most = 0;
  long dim = 0;
  for (const BranchPoint& p : b.points) {
    most = std::max(most, p.floquet.multipliers.size());
    dim = std::max<long>(dim, p.x.size());
  }
  py::array_t<double> param(n), x({n, static_cast<py::ssize_t>(dim)}), period(n), step_length(n), rho(n);
  py::array_t<bool> stable(n);
  py::list events;
  py::array_t<std::complex<double>> mult({n, static_cast<py::ssize_t>(most)});
  auto xa = x.mutable_unchecked<2>();
  auto ma = mult.mutable_unchecked<2>();
  py::list label;
  for (py::ssize_t i = 0; i < n; ++i) {
    const BranchPoint& p = b.points[size_t(i)];
    param.mutable_at(i) = p.p;
    for (long k = 0; k < dim; ++k) xa(i, k) = k < p.x.size() ? p.x[k] : kNaN;
    period.mutable_at(i) = p.period;
    step_length.mutable_at(i) = p.step_length;
    rho.mutable_at(i) = p.floquet.spectral_radius;
    stable.mutable_at(i) = p.floquet.stable;
    events.append(p.events);
    for (size_t k = 0; k < most; ++k)
      ma(i, k) = k < p.floquet.multipliers.size() ? p.floquet.multipliers[k].value : std::complex<double>(kNaN, kNaN);
    label.append(p.label);
  }
  py::list bif;
  for (const Bifurcation& f : b.bifurcations) bif.append(to_python(bifurcation_to_json(f)));
  py::dict d;
  d["param"] = param;
  d["x"] = x;
  d["period"] = period;
  d["step_length"] = step_length;
  d["spectral_radius"] = rho;
  d["stable"] = stable;
  d["events"] = events;
  d["label"] = label;
  d["multipliers"] = mult;
  d["bifurcations"] = bif;
  d["end"] = branch_end_name(b.end);
  d["coordinates"] = b.coordinates;
  return d;
}

py::dict continue_py(const Config& c, const std::string& param, double to, const std::optional<double>& from,
                     long max_points, double step, bool switch_pd) {
  BranchRunOptions ro;
  ro.key = param;
  if (from) ro.from = *from;
  ro.to = to;
  ro.max_points = max_points;
  ro.step = step;
  ro.switch_pd = switch_pd;
  // the bounds of the command's --max-points and --step
  if (max_points < 1 || max_points > 100000) throw ConfigError("max_points: " + std::to_string(max_points) + " is not in 1..100000");
  if (!(step >= 1e-12 && step <= 1.0)) throw ConfigError("step: must be in [1e-12, 1]");
  BranchRun run(c, ro);
  struct Done {
    BranchRunResult r;
    double seconds = 0.0;
  };
  const Done d = run_released([&] {
    const auto t0 = std::chrono::steady_clock::now();
    std::string why;
    if (!run.find_start(&why))
      throw NoCycleError("no limit cycle at " + param + " = " + nlohmann::json(run.start_value()).dump() +
                         " to start from (from the initial state and after 20 map iterations): " + why);
    Done x;
    const bool progress = isatty(STDERR_FILENO) != 0;
    x.r = run.run(nullptr, nullptr, [&](const std::string&, const Branch& b) {
      if (progress)
        std::fprintf(stderr, "\r[continue period %d] point %zu  %s = %.10g ", b.iterates, b.points.size() - 1,
                     param.c_str(), b.points.back().p);
      return true;  // Ctrl-C stops the run through the cancellation (python/interrupt.hpp)
    });
    if (progress) std::fprintf(stderr, "\n");
    x.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return x;
  });
  py::dict out;
  out["report"] = to_python(branch_run_json(run, d.r, c.origin(), d.seconds));
  out["branch"] = branch_arrays(d.r.branch);
  out["period2"] = d.r.has_period2 ? py::object(branch_arrays(d.r.period2)) : py::object(py::none());
  return out;
}

}  // namespace

void bind_sweeps(py::module_& m) {
  m.def("stability_map", &stability_map_py, py::arg("config"), py::arg("x"), py::arg("y"), py::arg("threads") = 0,
        py::arg("boundaries") = false,
        R"(`stridemap stability-map --x KEY:FROM:TO:N --y ... [--boundaries]` with x, y = (KEY, FROM, TO, N):
report (its --json), x, y, outcome (ny lists of nx), spectral_radius, period (ny x nx, NaN without a
cycle), fixed_point (ny x nx x dim), boundaries (the curves' dict, or None).)");
  m.def("orbit_diagram", &orbit_diagram_py, py::arg("config"), py::arg("param"), py::arg("from_"), py::arg("to"),
        py::arg("n") = 50, py::arg("transient") = 400, py::arg("record") = 64, py::arg("chains") = 1,
        py::arg("threads") = 0,
        R"(`stridemap orbit-diagram --param KEY --from V --to V [--n --transient --record --chains --threads]`: report (its
--json), parameter, period, outcome, step_time and step_length (n x record, NaN after a fall), state.)");
  m.def("robustness", &robustness_py, py::arg("config"), py::arg("measure"), py::arg("threads") = 0,
        py::arg("along") = py::none(), py::arg("compare") = std::vector<Config>{},
        R"(`stridemap robustness --measure NAME [--along KEY=FROM:TO:COUNT] [--compare CONFIG2 ...]`:
report (its --json) and columns (each record field or table column as an array). along = (KEY, FROM,
TO, COUNT); compare = a list of Configs.)");
  m.attr("measures") = measure_names();
  m.def("continue_", &continue_py, py::arg("config"), py::arg("param"), py::arg("to"), py::arg("from_") = py::none(),
        py::arg("max_points") = 200, py::arg("step") = 0.01, py::arg("switch_pd") = false,
        R"(`stridemap continue --param KEY --to V [--from V] [--max-points N] [--step S] [--switch-pd]`:
report (its --json; 'seconds' is this run's time), branch and period2 (None without --switch-pd or a
period doubling) as arrays: param, x, period, step_length, spectral_radius, stable, events, label,
multipliers (complex, NaN-padded), bifurcations, end. No starting cycle: stridemap.NoCycleError.)");
}

}  // namespace stridemap::python
