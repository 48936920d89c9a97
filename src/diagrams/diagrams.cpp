// Orbit diagrams and two-parameter stability maps (see the header).
#include "stridemap/diagrams/diagrams.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cmath>
#include <functional>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "stridemap/continuation/parametric_map.hpp"
#include "stridemap/fixedpoint/limit_cycle.hpp"
#include "stridemap/floquet/floquet.hpp"
#include "stridemap/parallel/work_list.hpp"
#include "stridemap/returnmap/return_map.hpp"

namespace stridemap {

namespace {
void require_numeric_key(const std::string& option, const std::string& key) {
  const ParamSpec* s = find_parameter(key);
  if (!s) throw ConfigError(option + ": unknown config key '" + key + "' (did you mean '" + nearest_parameter(key) + "'?)");
  if (s->type != ParamType::kNumber) throw ConfigError(option + ": '" + key + "' is not a numeric key");
}

int count_distinct(std::vector<double> v, double tol) {
  std::sort(v.begin(), v.end());
  int n = 0;
  for (size_t i = 0; i < v.size(); ++i)
    if (i == 0 || v[i] - v[i - 1] > tol) ++n;
  return n;
}
}  // namespace

void check_orbit_diagram(const Config& config, const OrbitDiagramOptions& opt) {
  require_numeric_key("--param", opt.key);
  if (opt.n < 1) throw ConfigError("--n: must be at least 1");
  if (opt.record < 1 || opt.transient < 0) throw ConfigError("--record/--transient: must be positive");
  if (opt.chains < 1 || opt.chains > opt.n)
    throw ConfigError("--chains: " + std::to_string(opt.chains) + " is not in 1..--n (" + std::to_string(opt.n) + ")");
  if (opt.chain_ramp < 1) throw ConfigError("orbit diagram: chain_ramp must be at least 1");
  // the range against the key's bounds
  for (double p : {opt.from, opt.to}) {
    Config probe = config;
    probe.set_value(opt.key, p);
  }
}

int orbit_chains_here(int chains, int rank, int ranks) { return rank < chains ? (chains - rank + ranks - 1) / ranks : 0; }

OrbitChain orbit_chain_range(int n, int chains, int c) {
  auto edge = [&](int k) { return static_cast<int>(static_cast<long long>(k) * n / chains); };
  return {edge(c), edge(c + 1)};
}

namespace {
double orbit_value(const OrbitDiagramOptions& opt, int i) { return GridAxis{opt.key, opt.from, opt.to, opt.n}.value(i); }

// One column: the transient, then the recorded evaluations, from x (on return: the attractor's last
// state if it walked, else the config's initial state, where the chain's next value starts).
OrbitDiagramColumn orbit_column(ReturnMap& map, const OrbitDiagramOptions& opt, int i, Eigen::VectorXd& x) {
  const double p = orbit_value(opt, i);
  const int steps_per_eval = map.steps_per_evaluation();
  map.set_parameter(opt.key, p);
  OrbitDiagramColumn col;
  col.parameter = p;
  col.outcome = "walking";
  Eigen::VectorXd y = x;
  for (int k = 0; k < opt.transient + opt.record; ++k) {
    const MapEvaluation ev = map.evaluate(y, false);
    if (!ev.ok) {
      col.fell = true;
      col.outcome = outcome_name(ev.outcome);
      break;
    }
    y = ev.x_next;
    if (k >= opt.transient) {
      col.step_time.push_back(ev.time / steps_per_eval);
      col.step_length.push_back(ev.length / steps_per_eval);
      col.state.push_back(y);
    }
  }
  if (!col.fell) {
    const int d = count_distinct(col.step_time, opt.distinct_tolerance);
    col.period = d > opt.record / 2 ? -1 : d;
    x = y;  // the next value starts from this attractor
  } else {
    x = map.initial_state();
  }
  return col;
}

// Where a chain after the first starts: the sweep's own start (the config's initial state at `from`,
// `transient` maps) carried to the chain's first value p in opt.chain_ramp values from..p, a quarter of
// the transient at each, as a coarse slow sweep (after a fall: the initial state again, as the sweep).
Eigen::VectorXd chain_start(ReturnMap& map, const OrbitDiagramOptions& opt, double p) {
  Eigen::VectorXd x = map.initial_state();
  for (int k = 0; k < opt.chain_ramp; ++k) {
    map.set_parameter(opt.key, opt.from + (p - opt.from) * k / opt.chain_ramp);
    const int maps = k == 0 ? opt.transient : std::max(1, opt.transient / 4);
    for (int m = 0; m < maps; ++m) {
      const MapEvaluation ev = map.evaluate(x, false);
      if (!ev.ok) {
        x = map.initial_state();
        break;
      }
      x = ev.x_next;
    }
  }
  return x;
}
}  // namespace

std::vector<OrbitDiagramColumn> orbit_diagram(const Config& config, const OrbitDiagramOptions& opt,
                                              const Progress& progress, const std::vector<OrbitDiagramColumn>* done,
                                              const std::function<void(int, const OrbitDiagramColumn&)>& on_column,
                                              const OrbitDiagramShare& share) {
  check_orbit_diagram(config, opt);
  if (share.ranks < 1 || share.rank < 0 || share.rank >= share.ranks || (share.ranks > 1 && !share.merge))
    throw std::invalid_argument("orbit_diagram: OrbitDiagramShare needs 0 <= rank < ranks and a merge");
  std::vector<OrbitDiagramColumn> out(size_t(opt.n));
  if (done)
    for (size_t i = 0; i < std::min(done->size(), out.size()); ++i) out[i] = (*done)[i];
  std::vector<int> mine;  // this process's chains
  for (int c = share.rank; c < opt.chains; c += share.ranks) mine.push_back(c);
  std::atomic<int> finished{0};
  for (const OrbitDiagramColumn& col : out) finished += col.outcome.empty() ? 0 : 1;
  WorkListOptions parallel;
  parallel.threads = work_list_threads(static_cast<long>(mine.size()), std::max(1, share.threads));
  if (progress) parallel.progress = [&](long, long) { progress(finished.load(), opt.n); };
  run_work_list(
      static_cast<long>(mine.size()),
      [&](int) -> WorkItem {
        std::shared_ptr<ReturnMap> map(make_return_map(config));
        return [&, map](long k) {
          const OrbitChain chain = orbit_chain_range(opt.n, opt.chains, mine[size_t(k)]);
          Eigen::VectorXd x = map->initial_state();
          int i = chain.first;
          for (; i < chain.last && !out[size_t(i)].outcome.empty(); ++i) {  // read back: go on after them
            const OrbitDiagramColumn& col = out[size_t(i)];
            x = col.fell || col.state.empty() ? map->initial_state() : col.state.back();
          }
          if (i == chain.first && chain.first > 0)
            x = chain_start(*map, opt, orbit_value(opt, chain.first));
          for (; i < chain.last; ++i) {
            OrbitDiagramColumn col = orbit_column(*map, opt, i, x);
            if (on_column) on_column(i, col);
            out[size_t(i)] = std::move(col);
            ++finished;
          }
        };
      },
      parallel);
  if (share.ranks > 1) share.merge(out);
  return out;
}

void check_stability_map_axes(const GridAxis& ax, const GridAxis& ay, bool boundaries) {
  if (ax.key == ay.key) throw ConfigError("--y: " + ay.key + " is also the key of --x; the axes need two keys");
  if (!boundaries) return;
  try {
    check_continuation_key(ax.key);
  } catch (const ConfigError& e) {
    throw ConfigError(std::string("--boundaries: --x ") + e.what());
  }
  if (ax.n < 2 || ax.from == ax.to) throw ConfigError("--boundaries: --x needs FROM != TO and N >= 2");
}

GridAxis parse_grid_axis(const std::string& option, const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ':')) parts.push_back(item);
  if (parts.size() != 4) throw ConfigError(option + ": expected KEY:FROM:TO:N, got '" + text + "'");
  GridAxis a;
  a.key = parts[0];
  require_numeric_key(option, a.key);
  // each field parsed completely (0.04xyz or 2.5 for N are refused, not read as 0.04 and 2)
  auto number = [&](const std::string& field, const char* name) {
    char* end = nullptr;
    const double v = std::strtod(field.c_str(), &end);
    if (field.empty() || *end != '\0' || !std::isfinite(v))
      throw ConfigError(option + ": " + name + " '" + field + "' is not a finite number in '" + text + "'");
    return v;
  };
  a.from = number(parts[1], "FROM");
  a.to = number(parts[2], "TO");
  char* end = nullptr;
  errno = 0;
  const long n = std::strtol(parts[3].c_str(), &end, 10);
  if (parts[3].empty() || *end != '\0' || errno == ERANGE || n < 1 || n > kMaxGridPoints)
    throw ConfigError(option + ": N '" + parts[3] + "' must be an integer in 1.." + std::to_string(kMaxGridPoints) +
                      " in '" + text + "'");
  a.n = static_cast<int>(n);
  return a;
}

namespace {
StabilityCell solve_cell(ReturnMap& map, const GridAxis& ax, const GridAxis& ay, int i, int j,
                         const Eigen::VectorXd& guess) {
  StabilityCell c;
  c.x = ax.value(i);
  c.y = ay.value(j);
  map.set_parameter(ax.key, c.x);
  map.set_parameter(ay.key, c.y);
  // the warm start, then a second guess by simulation from the config's initial state
  LimitCycleOptions lo;
  lo.simulation_iterations = 30;
  FixedPointResult r = find_limit_cycle(map, {{"warm start", guess}}, lo).fixed_point;
  if (!r.converged) {
    const MapEvaluation ev = map.evaluate(map.initial_state(), false);
    c.outcome = ev.ok ? "no_cycle" : "falls";
    c.detail = ev.ok ? r.reason : std::string(outcome_name(ev.outcome));
    return c;
  }
  FloquetResult f = floquet_multipliers(r.at.jacobian, map.structural_zero_count(r.at));
  if (!f.stable) {
    // Gaits can coexist: the warm start may have carried an unstable gait into a cell where a stable
    // one exists too. Also try the config's own initial state (the designed gait's basin); a stable
    // cycle found there is the one reported. Deterministic: the same two guesses in the same order.
    const FixedPointResult r2 = find_limit_cycle(map, {initial_state_guess(map)}).fixed_point;
    if (r2.converged) {
      const FloquetResult f2 = floquet_multipliers(r2.at.jacobian, map.structural_zero_count(r2.at));
      if (f2.stable) {
        r = r2;
        f = f2;
        c.detail = "stable gait found from the config's initial state (the warm start found an unstable one)";
      }
    }
  }
  c.outcome = f.stable ? "stable" : "unstable";
  c.spectral_radius = f.spectral_radius;
  c.period = r.at.time;
  c.fixed_point = r.x;
  return c;
}
}  // namespace

std::vector<StabilityCell> stability_map(const Config& config, const GridAxis& ax, const GridAxis& ay, int threads,
                                         const Progress& progress, const std::vector<StabilityCell>* done,
                                         const std::function<void(int, const std::vector<StabilityCell>&)>& on_row,
                                         const GridShare& share) {
  for (const GridAxis* a : {&ax, &ay})
    for (double v : {a->from, a->to}) {
      Config probe = config;
      probe.set_value(a->key, v);  // bounds checked before any work
    }
  if (share.ranks < 1 || share.rank < 0 || share.rank >= share.ranks || (share.ranks > 1 && !share.merge))
    throw std::invalid_argument("stability_map: GridShare needs 0 <= rank < ranks and a merge");
  // this process's cells of a row after the first (all of them alone)
  const long mine = (ax.n - share.rank + share.ranks - 1) / share.ranks;
  const int workers = work_list_threads(std::max(1L, mine), std::max(1, threads));
  std::vector<std::unique_ptr<ReturnMap>> maps;  // one per worker
  for (int t = 0; t < workers; ++t) maps.push_back(make_return_map(config));
  std::vector<StabilityCell> cells(size_t(ax.n) * ay.n);
  auto at = [&](int i, int j) -> StabilityCell& { return cells[size_t(j) * ax.n + i]; };
  int finished = 0, first_row = 0;
  auto row_cells = [&](int j) {
    return std::vector<StabilityCell>(cells.begin() + size_t(j) * ax.n, cells.begin() + size_t(j + 1) * ax.n);
  };
  if (done && !done->empty()) {
    first_row = static_cast<int>(std::min<size_t>(done->size() / size_t(ax.n), size_t(ay.n)));
    std::copy(done->begin(), done->begin() + size_t(first_row) * ax.n, cells.begin());
    finished = first_row * ax.n;
  }
  if (first_row == 0) {
    // first row: along x, each cell from its left neighbour
    Eigen::VectorXd guess = maps[0]->initial_state();
    for (int i = 0; i < ax.n; ++i) {
      at(i, 0) = solve_cell(*maps[0], ax, ay, i, 0, guess);
      if (at(i, 0).fixed_point.size()) guess = at(i, 0).fixed_point;
      if (progress) progress(++finished, ax.n * ay.n);
    }
    if (on_row) on_row(0, row_cells(0));
    first_row = 1;
  }
  // later rows: each cell from the cell below it, the cells of a row in parallel (this rank's share)
  for (int j = first_row; j < ay.n; ++j) {
    run_work_list(
        mine,
        [&](int worker) -> WorkItem {
          ReturnMap& map = *maps[worker];
          return [&, j](long c) {
            const long i = share.rank + c * share.ranks;
            const StabilityCell& below = at(int(i), j - 1);
            const Eigen::VectorXd g = below.fixed_point.size() ? below.fixed_point : map.initial_state();
            at(int(i), j) = solve_cell(map, ax, ay, int(i), j, g);
          };
        },
        {workers, {}});
    if (share.ranks > 1) {
      std::vector<StabilityCell> row = row_cells(j);
      share.merge(row);
      std::copy(row.begin(), row.end(), cells.begin() + size_t(j) * ax.n);
    }
    finished += ax.n;
    if (on_row) on_row(j, row_cells(j));
    if (progress) progress(finished, ax.n * ay.n);
  }
  return cells;
}

}  // namespace stridemap
