// Brute-force pictures of how gaits change with parameters (issue 4 sections 3-4):
//   orbit diagram   for each parameter value, iterate the map past its transient (warm-started from
//                   the previous value's attractor, as a slow sweep would) and record the per-step
//                   values (step time, step length, the post-impact state); the number of distinct
//                   values is the period of the attracting gait (period-doubling cascades show up here).
//                   The values can be cut into chains, each a sweep of its own (started by a coarse sweep
//                   from the range's start): the chains run in parallel (threads, MPI ranks) with the same
//                   result for any count, since how the range is cut depends on the number of chains alone;
//   stability map   on a grid of two parameters, the outcome of a fixed-point solve in each cell
//                   (stable cycle / unstable cycle / no cycle / falls), its spectral radius and period;
//                   rows are computed in order, the cells of a row in parallel, each warm-started from the
//                   cell below it, so the result is bit-identical whatever the thread count. Gaits can
//                   coexist: when the warm start lands on an unstable cycle, the config's initial state
//                   is tried too, so "stable" means a stable cycle was found from one of the two guesses.
// Both work through ReturnMap (rebuilt per parameter value with set_parameter).
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <string>
#include <vector>

#include "stridemap/config/config.hpp"

namespace stridemap {

struct OrbitDiagramOptions {
  std::string key;
  double from = 0.0, to = 0.0;
  int n = 50;            // parameter values, from..to inclusive
  int transient = 400;   // map evaluations discarded at each value
  int record = 64;       // map evaluations recorded at each value
  double distinct_tolerance = 1e-6;  // values closer than this count as one (period detection)
  // The n values cut into this many consecutive chains of nearly equal length (orbit_chain_range), each
  // warm-started along itself, computed in parallel. 1: one sweep over the whole range (an attractor
  // followed from `from`, hysteresis included). The first chain is the sweep's beginning; each later one
  // starts where the sweep starts (the config's initial state at `from`, `transient` maps) carried to its
  // first value by a coarse sweep of chain_ramp values with a quarter of the transient each, so it
  // follows the sweep's attractor where that one's basin allows (it may still land on another attractor
  // than the full sweep, e.g. inside a hysteresis loop).
  int chains = 1;
  int chain_ramp = 8;
};

// The values of chain c of `chains` over n values: [first, last) with first = c n / chains.
struct OrbitChain {
  int first = 0, last = 0;
};
OrbitChain orbit_chain_range(int n, int chains, int c);
// How many of the chains the process `rank` of `ranks` computes (OrbitDiagramShare: c % ranks == rank).
int orbit_chains_here(int chains, int rank, int ranks);

struct OrbitDiagramColumn {
  double parameter = 0.0;
  bool fell = false;
  std::string outcome;                  // "walking" or the fall label
  int period = 0;                       // distinct recorded step times (0 if fell, -1 if > record/2)
  std::vector<double> step_time, step_length;
  std::vector<Eigen::VectorXd> state;   // post-impact state after each recorded evaluation
};

using Progress = std::function<void(int done, int total)>;

// Who computes which chains: this process the chains c with c % ranks == rank, on `threads` threads
// (each with its own return map). Several processes (MPI; the library knows no MPI, the command supplies
// `merge`): merge is then called with every column (those of the other ranks' chains empty: no outcome)
// and must fill them in exactly as their ranks computed them.
struct OrbitDiagramShare {
  int threads = 1;
  int rank = 0, ranks = 1;
  std::function<void(std::vector<OrbitDiagramColumn>& columns)> merge;
};

// Resuming: `done` holds columns finished by an earlier, interrupted run of the same sweep, by value
// index (at most n; a column with an empty outcome was not finished). Each chain keeps its leading run
// of finished columns and goes on from the last one's attractor, so the result equals an uninterrupted
// run. `on_column(index, column)` is called as each new column is finished, from the worker threads
// (one call at a time per chain, chains concurrently: it must be thread-safe).
// The checks orbit_diagram makes first (key, counts, chains, range within the key's bounds): ConfigError.
void check_orbit_diagram(const Config& config, const OrbitDiagramOptions& opt);
std::vector<OrbitDiagramColumn> orbit_diagram(
    const Config& config, const OrbitDiagramOptions& opt, const Progress& progress = {},
    const std::vector<OrbitDiagramColumn>* done = nullptr,
    const std::function<void(int index, const OrbitDiagramColumn&)>& on_column = {},
    const OrbitDiagramShare& share = {});

struct GridAxis {
  std::string key;
  double from = 0.0, to = 0.0;
  int n = 10;
  double value(int i) const { return n == 1 ? from : from + (to - from) * i / (n - 1); }
};
// Most points on one grid axis (N of KEY:FROM:TO:N).
constexpr int kMaxGridPoints = 10000;
// KEY:FROM:TO:N, each field parsed completely: FROM, TO finite, N an integer in 1..kMaxGridPoints.
GridAxis parse_grid_axis(const std::string& option, const std::string& text);

// The checks of a map's axes made before anything is computed (ConfigError naming --x / --y /
// --boundaries): two keys; with `boundaries` (the curves continue each row in the x key) an x key that
// can be continued, FROM != TO and N >= 2.
void check_stability_map_axes(const GridAxis& x, const GridAxis& y, bool boundaries);

struct StabilityCell {
  double x = 0.0, y = 0.0;
  std::string outcome;   // stable | unstable | no_cycle | falls
  std::string detail;
  double spectral_radius = 0.0;
  double period = 0.0;   // step or stride time of the cycle
  Eigen::VectorXd fixed_point;
};

// Several processes (MPI ranks; the library knows no MPI, the command supplies `merge`): the first row,
// a sequential chain, is computed by every process alike; of each later row this process computes the
// cells i with i % ranks == rank, then `merge` is called with the row (the other ranks' cells empty:
// no outcome) and must fill them in exactly as their ranks computed them. The next row starts from
// them, so the map is the same for any number of processes and threads.
struct GridShare {
  int rank = 0, ranks = 1;
  std::function<void(std::vector<StabilityCell>& row)> merge;
};

// Resuming: `done` holds the cells of the complete rows of an earlier run (row-major, a multiple of
// x.n); the map goes on with the next row. `on_row` is called with (row index, its cells) per row.
std::vector<StabilityCell> stability_map(
    const Config& config, const GridAxis& x, const GridAxis& y, int threads, const Progress& progress = {},
    const std::vector<StabilityCell>* done = nullptr,
    const std::function<void(int, const std::vector<StabilityCell>&)>& on_row = {}, const GridShare& share = {});

}  // namespace stridemap
