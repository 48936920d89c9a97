// Shared pieces of the stridemap command line: loading a config with --set overrides, JSON
// conversion of Eigen values, checks of numeric option values, and output folders checked and locked
// before any computation with files written atomically (mkstemp + fsync + rename; apps/cli_output.cpp).
#pragma once

#include <Eigen/Dense>
#include <CLI/CLI.hpp>
#include <exception>
#include <memory>
#include <stdexcept>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "stridemap/scenario/scenario.hpp"
#include "stridemap/diagrams/diagrams.hpp"
#include "stridemap/report/column_units.hpp"

namespace stridemap::cli {

using nlohmann::json;

struct CommonOptions {
  std::string config_path;
  std::vector<std::string> sets;
  bool json = false;
};

void add_common(CLI::App* sub, CommonOptions& o);
Config load_config(const CommonOptions& o);

json to_json(const Eigen::MatrixXd& m);  // row-major nested lists
json vec_json(const Eigen::VectorXd& v);
// Comma-separated finite numbers, n of them, each in [lo, hi] (ConfigError naming `option`).
std::vector<double> parse_vector(const std::string& option, const std::string& text, size_t n, double lo = -1e300,
                                 double hi = 1e300);

// Numeric option values: parsed completely, finite and in bounds, or ConfigError naming the option.
double parse_number(const std::string& option, const std::string& text, double lo, double hi);
long parse_integer(const std::string& option, const std::string& text, long lo, long hi);
// A CLI11 check of a double option: finite (no nan/inf) and in [lo, hi].
CLI::Validator finite_in(double lo, double hi);
// Largest --threads accepted (0 means all cores); each command caps it at its work items.
constexpr int kMaxThreads = 1024;

// The plot scripts of the stridemap install a user's program was built against (run_cli_installed).
void set_installed_analysis_dir(const std::string& dir);

// An input file (a config) that no output may replace; load_config registers each config it reads.
void register_input(const std::string& path);
// Creates DIR (and parents) and checks it is writable; with `lock`, holds DIR/.stridemap.lock (flock)
// until exit so a second run into DIR is refused. Call after the input checks, before computing.
void prepare_output(const std::string& dir, bool lock = true);
// Removes the folders prepare_output created (while empty but for the lock): a run refused by an input
// check made later (main, on ConfigError) writes nothing.
void discard_output();
// Prints the labelled message of a command's failure on stderr and returns its exit code: 2 bad input
// (ConfigError; what prepare_output created is removed), 1 no_cycle, 4 budget_exhausted, 5 resources
// (threads, memory, disk), 3 anything else (internal error).
int report_failure(const std::exception_ptr& failure);
// A single output file (--markdown): not an input config, not a directory, its folder writable.
void check_output_file(const std::string& option, const std::string& path);
// Writes `content` to `path` atomically: mkstemp in its folder, fsync, rename; never onto an input.
void write_file_atomic(const std::string& path, const std::string& content);
// Runs analysis/SCRIPT ARG (an output folder, or a file in it) with a python3 that imports matplotlib,
// by argument vector (no shell);
// with `json_stdout` the script's stdout goes to stderr. A plot that fails throws PlotError (main:
// exit 3 with the reason; the data files are already written).
struct PlotError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// `extra`: further arguments after ARG (e.g. {"--measure", "survival"}).
void plot_with_script(const std::string& script, const std::string& dir, bool json_stdout = false,
                      const std::vector<std::string>& extra = {});
// Where this run's outputs come from: the config's path and content hash (FNV-1a, parallel/hash.hpp),
// the --set overrides, the stridemap version (git describe at build time) and the date (UTC), fixed
// when load_config reads the config. Every output file records it: JSON under "provenance"
// (stamp_json), CSV as leading "# key: value" comment lines (stamp_csv), which also writes each column's
// unit into the header ("name [unit]", report/column_units.hpp).
void record_provenance(const CommonOptions& o);  // load_config calls it
json run_provenance();
// Adds to the provenance how the run was computed: MPI ranks and worker threads per rank (the results
// do not depend on them, so the CSV files, whose comment lines are the provenance, do not name them).
void record_computed_by(int ranks, int threads);
json stamp_json(json j);
std::string stamp_csv(const std::string& csv, const ColumnContext& columns);
// Set by load_config from the command's (first) config: its model is dimensionless (ColumnContext::scaled).
bool& scaled_units();
// Samples along a trajectory (ReturnMap::trajectory, TrajectoryRecorder) as CSV: a header, 12 digits.
std::string samples_csv(const std::vector<std::string>& columns, const std::vector<std::vector<double>>& rows);
// Creates the directory (and parents) if needed.
void ensure_directory(const std::string& dir);

// Each adds its subcommand(s) with options, help and a callback that runs it and sets `exit_code`
// (main lists them in the order of `stridemap --help`).
void add_simulate_command(CLI::App& app, int& exit_code);
void add_model_commands(CLI::App& app, int& exit_code);  // model, impact
void add_analyze_command(CLI::App& app, int& exit_code);
void add_design_command(CLI::App& app, int& exit_code);
void add_diagram_commands(CLI::App& app, int& exit_code);  // orbit-diagram, stability-map
void add_continue_command(CLI::App& app, int& exit_code);
void add_curve_command(CLI::App& app, int& exit_code);
void add_robustness_command(CLI::App& app, int& exit_code);
void add_keys_command(CLI::App& app, int& exit_code);
void add_report_command(CLI::App& app, int& exit_code);

int run_model(const CommonOptions& o, const std::string& q, const std::string& qd, const std::string& side);
int run_impact(const CommonOptions& o, const std::string& q, const std::string& qd, const std::string& side,
               bool inverse);
int run_simulate(const CommonOptions& o, long steps, const std::string& out_dir);
int run_design(const CommonOptions& o, const std::string& free_keys, const std::string& targets, bool guess_by_sim);
// Fixed-point method of `analyze` (fixedpoint/fixed_point.hpp): --method, --segments, --slices.
struct ShootingChoice {
  std::string method;             // empty: the default (single; multiple if single fails)
  std::string segments = "mode";  // multiple shooting: per mode or per step
  int slices = 1;                 // multiple shooting: time slices per mode
};
// With out_dir: DIR/report.json and DIR/trajectory.csv (the cycle's samples); with plot, their figures.
int run_analyze(const CommonOptions& o, const std::string& markdown_path, const ShootingChoice& shooting,
                const std::string& out_dir = "", bool plot = false);
int run_robustness(const CommonOptions& o, const std::string& measure, const std::string& out_dir, int threads,
                   const std::string& along = "", const std::vector<std::string>& compare = {}, bool plot = false);
int run_continue(const CommonOptions& o, const std::string& key, double from, double to, long max_points,
                 const std::string& out_dir, double step, bool switch_pd);
int run_orbit_diagram(const CommonOptions& o, const OrbitDiagramOptions& opt, int threads, const std::string& out_dir,
                      bool plot);
int run_stability_map(const CommonOptions& o, const std::string& x, const std::string& y, int threads,
                      const std::string& out_dir, bool plot, bool boundaries = false);

}  // namespace stridemap::cli
