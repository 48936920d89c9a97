// `stridemap orbit-diagram` and `stridemap stability-map` (issue 4 sections 3-4); under mpirun (issue 18
// part 4, mpi_session.hpp) the map's rows are shared by the ranks and rank 0 journals and writes.
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <cstdlib>
#include <functional>
#include <memory>
#include <mutex>
#include <iostream>
#include <sstream>
#include <thread>

#include "cli_common.hpp"
#include "mpi_session.hpp"
#include "stridemap/continuation/parametric_map.hpp"
#include "stridemap/diagrams/bifurcation_curves.hpp"
#include "stridemap/diagrams/diagrams.hpp"
#include "stridemap/parallel/journal.hpp"

namespace stridemap::cli {

namespace {
Progress terminal_progress(const char* what) {
  if (!isatty(fileno(stderr))) return {};
  return [what](int done, int total) {
    std::fprintf(stderr, "\r%s: %d/%d", what, done, total);
    if (done == total) std::fprintf(stderr, "\n");
  };
}

// Resumable long runs: finished columns/rows go to the journal DIR/.journal-NAME.jsonl
// (parallel/journal.hpp: index, checksum and JSON per line) as they are computed; a run started again
// with the same command reads the valid ones back and goes on. The journal is opened when there is one
// to read back, else with the first record, so a run refused by its checks writes nothing. The final
// outputs are written atomically at the end and the journal removed. Under mpirun a rank that computes
// records of its own journals them to its own file (rank_journal_path).
class RunJournal {
 public:
  // decode(index, record) turns a record read back into the caller's form (throws or false: computed
  // again); in_order: the records depend on the ones before them (a row warm-started from the row below)
  RunJournal(const std::string& dir, const std::string& name, const std::string& fingerprint, long items,
             bool in_order, const std::function<bool(long, const json&)>& decode, int rank = 0, int ranks = 1)
      : path_(dir.empty() ? "" : rank_journal_path(dir + "/.journal-" + name + ".jsonl", rank, ranks)),
        fingerprint_(fingerprint),
        items_(items) {
    options_.in_order = in_order;
    options_.accept = decode;
    if (!path_.empty() && std::ifstream(path_).good()) open();
  }
  void append(long index, const json& record) {  // thread-safe
    if (path_.empty()) return;
    const std::string text = record.dump();
    std::lock_guard<std::mutex> lock(mu_);
    if (!journal_) {
      options_.accept = {};
      open();
    }
    journal_->append(index, text);
  }
  void finish() {
    if (journal_) journal_->remove();
  }

 private:
  void open() { journal_ = std::make_unique<Journal>(path_, fingerprint_, items_, options_); }
  std::string path_, fingerprint_;
  long items_;
  JournalOptions options_;
  std::mutex mu_;
  std::unique_ptr<Journal> journal_;
};

// What a run computes (the journal keeps its stable hash): the command, its options, the effective config.
std::string fingerprint(const std::string& command, const Config& c, const std::string& args) {
  return command + "|" + args + "|" + json(c.effective_values()).dump();
}

json vec_of(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }
Eigen::VectorXd vec_from(const json& j) {
  const std::vector<double> v = j.get<std::vector<double>>();
  return Eigen::Map<const Eigen::VectorXd>(v.data(), Eigen::Index(v.size()));
}

// The journal records of a column and a cell; reading back uses at(): a record lacking a key throws
// (and is computed again) instead of reading past the end.
json column_to_json(const OrbitDiagramColumn& col) {
  json st = json::array();
  for (const auto& x : col.state) st.push_back(vec_of(x));
  return {{"parameter", col.parameter}, {"fell", col.fell}, {"outcome", col.outcome}, {"period", col.period},
          {"step_time", col.step_time}, {"step_length", col.step_length}, {"state", st}};
}
OrbitDiagramColumn column_from_json(const json& e) {
  OrbitDiagramColumn col;
  col.parameter = e.at("parameter").get<double>();
  col.fell = e.at("fell").get<bool>();
  col.outcome = e.at("outcome").get<std::string>();
  col.period = e.at("period").get<int>();
  col.step_time = e.at("step_time").get<std::vector<double>>();
  col.step_length = e.at("step_length").get<std::vector<double>>();
  for (const json& x : e.at("state")) col.state.push_back(vec_from(x));
  return col;
}
json cell_to_json(const StabilityCell& cell) {
  return {{"x", cell.x}, {"y", cell.y}, {"outcome", cell.outcome}, {"detail", cell.detail},
          {"spectral_radius", cell.spectral_radius}, {"period", cell.period}, {"fixed_point", vec_of(cell.fixed_point)}};
}
StabilityCell cell_from_json(const json& cj) {
  StabilityCell cell;
  cell.x = cj.at("x").get<double>();
  cell.y = cj.at("y").get<double>();
  cell.outcome = cj.at("outcome").get<std::string>();
  cell.detail = cj.at("detail").get<std::string>();
  cell.spectral_radius = cj.at("spectral_radius").get<double>();
  cell.period = cj.at("period").get<double>();
  cell.fixed_point = vec_from(cj.at("fixed_point"));
  return cell;
}
// The merge of a shared grid: the items another rank computed (mine(item) false: left empty here)
// filled in from that rank's, exchanged as JSON (allgather; exact for every double).
template <class T, class Mine, class ToJson, class FromJson>
std::function<void(std::vector<T>&)> merge_from_ranks(const MpiSession& mpi, Mine mine, ToJson to_json,
                                                      FromJson from_json) {
  return [&mpi, mine, to_json, from_json](std::vector<T>& items) {
    std::vector<json> records(items.size());
    for (size_t i = 0; i < items.size(); ++i)
      if (mine(items[i])) records[i] = to_json(items[i]);
    mpi.allgather(records);
    for (size_t i = 0; i < items.size(); ++i)
      if (!mine(items[i])) items[i] = from_json(records[i]);
  };
}
}  // namespace

int run_orbit_diagram(const CommonOptions& o, const OrbitDiagramOptions& opt, int threads, const std::string& out_dir,
                      bool want_plot) {
  MpiSession mpi;
  const Config c = load_config(o);
  if (want_plot && out_dir.empty()) throw ConfigError("--plot: needs --out DIR");
  check_orbit_diagram(c, opt);
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  // the chains are what runs in parallel: this process's share of them, at most
  threads = std::max(1, std::min(threads, orbit_chains_here(opt.chains, mpi.rank(), mpi.size())));
  // created, writable and ours before the journal is read or any column computed
  mpi.prepare_output(out_dir);
  std::ostringstream args;
  args.precision(17);
  args << opt.key << " " << opt.from << " " << opt.to << " " << opt.n << " " << opt.transient << " " << opt.record
       << " " << opt.distinct_tolerance << " " << opt.chains;
  // Each rank journals the columns of its own chains (a chain's columns depend on the ones before it in
  // the chain: orbit_diagram goes on after each chain's leading run read back).
  std::vector<OrbitDiagramColumn> done(size_t(opt.n));
  long resumed = 0;
  const std::unique_ptr<RunJournal> journal = mpi.run([&] {
    return std::make_unique<RunJournal>(
        out_dir, "orbit", fingerprint("orbit-diagram", c, args.str()), opt.n, false,
        [&](long i, const json& e) {
          done[size_t(i)] = column_from_json(e);
          ++resumed;
          return true;
        },
        mpi.rank(), mpi.size());
  });
  if (resumed > 0)
    std::fprintf(stderr, "stridemap orbit-diagram: %sresumed %ld of %d columns from the journal in %s\n",
                 mpi.size() > 1 ? ("rank " + std::to_string(mpi.rank()) + " ").c_str() : "", resumed, opt.n,
                 out_dir.c_str());
  OrbitDiagramShare share;
  share.threads = threads;
  share.rank = mpi.rank();
  share.ranks = mpi.size();
  share.merge = merge_from_ranks<OrbitDiagramColumn>(
      mpi, [](const OrbitDiagramColumn& col) { return !col.outcome.empty(); }, column_to_json, column_from_json);
  if (mpi.size() > opt.chains && mpi.rank() == 0)
    std::fprintf(stderr, "stridemap orbit-diagram: %d chain%s for %d ranks: ranks from %d on have none (--chains)\n",
                 opt.chains, opt.chains == 1 ? "" : "s", mpi.size(), opt.chains);
  const auto cols = mpi.run([&] {
    return orbit_diagram(c, opt, mpi.rank() == 0 ? terminal_progress("orbit diagram") : Progress(), &done,
                         [&](int i, const OrbitDiagramColumn& col) { journal->append(i, column_to_json(col)); }, share);
  });
  record_computed_by(mpi.size(), threads);
  // Every rank keeps its journal until rank 0 has written the results (a broadcast from it says so).
  if (mpi.rank() != 0) {
    std::string written;
    mpi.broadcast(written);
    journal->finish();
    return 0;
  }
  std::ostringstream csv;
  csv.precision(12);
  csv << "parameter,index,step_time,step_length,outcome\n";
  json j = json::array();
  for (const auto& col : cols) {
    for (size_t k = 0; k < col.step_time.size(); ++k)
      csv << col.parameter << "," << k << "," << col.step_time[k] << "," << col.step_length[k] << "," << col.outcome
          << "\n";
    if (col.fell) csv << col.parameter << ",0,nan,nan," << col.outcome << "\n";
    j.push_back({{"parameter", col.parameter}, {"outcome", col.outcome}, {"period", col.period}});
  }
  json report = {{"param", opt.key}, {"chains", opt.chains}, {"columns", j}};
  mpi.run([&] {
    if (!out_dir.empty()) {
      ensure_directory(out_dir);
      write_file_atomic(out_dir + "/orbit.csv", stamp_csv(csv.str(), {"orbit", opt.key}));
      write_file_atomic(out_dir + "/orbit.json", stamp_json(report).dump(2) + "\n");
    }
    std::string written = "written";
    mpi.broadcast(written);
    journal->finish();
    return 0;
  });
  if (!out_dir.empty() && want_plot) plot_with_script("plot_orbit_diagram.py", out_dir, o.json);
  if (o.json) {
    std::cout << report.dump(2) << "\n";
  } else {
    std::cout << "orbit diagram over " << opt.key << " (" << opt.n << " values, " << opt.transient << " transient, "
              << opt.record << " recorded map evaluations each"
              << (opt.chains > 1 ? ", " + std::to_string(opt.chains) + " chains" : "")
              << ")\n";
    for (const auto& col : cols)
      std::printf("  %-.8g  %s\n", col.parameter,
                  col.fell ? ("falls: " + col.outcome).c_str()
                           : (col.period < 0 ? std::string("no period <= record/2 (chaotic or slow)")
                                             : "period " + std::to_string(col.period))
                                 .c_str());
  }
  return 0;
}

int run_stability_map(const CommonOptions& o, const std::string& xs, const std::string& ys, int threads,
                      const std::string& out_dir, bool want_plot, bool boundaries) {
  MpiSession mpi;
  const Config c = load_config(o);
  const GridAxis ax = parse_grid_axis("--x", xs), ay = parse_grid_axis("--y", ys);
  // one key on both axes would set it twice per cell, y overriding x
  check_stability_map_axes(ax, ay, boundaries);
  if (want_plot && out_dir.empty()) throw ConfigError("--plot: needs --out DIR");
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::min(threads, std::max(ax.n, ay.n));  // the map parallelises over columns, the boundaries over rows
  mpi.prepare_output(out_dir);
  std::ostringstream args;
  args.precision(17);
  for (const GridAxis* a : {&ax, &ay}) args << a->key << " " << a->from << " " << a->to << " " << a->n << " ";
  // Rank 0 alone journals (the rows are complete on every rank after each exchange) and tells the
  // others what it read back; a journal it refuses (another run's) ends every rank.
  std::vector<StabilityCell> done;
  const std::unique_ptr<RunJournal> journal = mpi.run([&] {
    return std::make_unique<RunJournal>(mpi.rank() == 0 ? out_dir : "", "stability-map",
                                        fingerprint("stability-map", c, args.str()), ay.n, true, [&](long, const json& row) {
                                          std::vector<StabilityCell> cells;
                                          for (const json& cj : row) cells.push_back(cell_from_json(cj));
                                          if (cells.size() != size_t(ax.n)) return false;
                                          done.insert(done.end(), cells.begin(), cells.end());
                                          return true;
                                        });
  });
  if (mpi.size() > 1) {
    json read_back = json::array();
    for (const StabilityCell& cell : done) read_back.push_back(cell_to_json(cell));
    std::string text = read_back.dump();
    mpi.broadcast(text);
    done.clear();
    for (const json& cj : json::parse(text)) done.push_back(cell_from_json(cj));
  }
  if (!done.empty() && mpi.rank() == 0)
    std::fprintf(stderr, "stridemap stability-map: resumed %zu of %d cells from the journal in %s\n", done.size(),
                 ax.n * ay.n, out_dir.c_str());
  GridShare share;
  share.rank = mpi.rank();
  share.ranks = mpi.size();
  share.merge = merge_from_ranks<StabilityCell>(
      mpi, [](const StabilityCell& cell) { return !cell.outcome.empty(); }, cell_to_json, cell_from_json);
  const auto cells = mpi.run([&] {
    return stability_map(c, ax, ay, threads, mpi.rank() == 0 ? terminal_progress("stability map") : Progress(), &done,
                         [&](int row, const std::vector<StabilityCell>& rc) {
                           json arr = json::array();
                           for (const StabilityCell& cell : rc) arr.push_back(cell_to_json(cell));
                           journal->append(row, arr);
                         },
                         share);
  });
  record_computed_by(mpi.size(), threads);
  // The boundaries' rows (continuations across each row) are shared by the ranks like the map's cells
  // (row j on rank j % N, then exchanged); rank 0 continues the curves from them.
  BifurcationCurves curves;
  if (boundaries) {
    BifurcationRowShare rows;
    rows.rank = mpi.rank();
    rows.ranks = mpi.size();
    rows.curves = mpi.rank() == 0;
    rows.merge = merge_from_ranks<BifurcationCurveRow>(
        mpi, [](const BifurcationCurveRow& row) { return row.row >= 0; }, bifurcation_row_to_json,
        bifurcation_row_from_json);
    curves = mpi.run([&] {
      return bifurcation_curves(c, ax, ay, cells, threads, {},
                                mpi.rank() == 0 ? terminal_progress("boundaries (rows)") : Progress(), rows);
    });
  }
  if (mpi.rank() != 0) return 0;
  std::ostringstream csv;
  csv.precision(12);
  csv << ax.key << "," << ay.key << ",outcome,spectral_radius,period\n";
  json arr = json::array();
  for (const auto& cell : cells) {
    csv << cell.x << "," << cell.y << "," << cell.outcome << "," << cell.spectral_radius << "," << cell.period << "\n";
    arr.push_back({{"x", cell.x}, {"y", cell.y}, {"outcome", cell.outcome}, {"spectral_radius", cell.spectral_radius},
                   {"period", cell.period}, {"detail", cell.detail}});
  }
  json report = {{"x", ax.key}, {"y", ay.key}, {"nx", ax.n}, {"ny", ay.n}, {"cells", arr}};
  if (!out_dir.empty()) {
    ensure_directory(out_dir);
    write_file_atomic(out_dir + "/stability_map.csv", stamp_csv(csv.str(), {"stability_map"}));
    write_file_atomic(out_dir + "/stability_map.json", stamp_json(report).dump(2) + "\n");
    if (boundaries) {
      write_file_atomic(out_dir + "/boundaries.json", stamp_json(bifurcation_curves_to_json(curves)).dump(2) + "\n");
      write_file_atomic(out_dir + "/boundaries.csv", stamp_csv(bifurcation_curves_csv(curves), {"boundaries"}));
      write_file_atomic(out_dir + "/boundaries_trace.csv", stamp_csv(bifurcation_traces_csv(curves), {"boundaries"}));
    } else {  // curves of an earlier map in this directory would be drawn over this one
      std::remove((out_dir + "/boundaries.json").c_str());
      std::remove((out_dir + "/boundaries.csv").c_str());
      std::remove((out_dir + "/boundaries_trace.csv").c_str());
    }
    journal->finish();
    if (want_plot) plot_with_script("plot_stability_map.py", out_dir, o.json);
  }
  if (o.json) {
    if (boundaries) report["boundaries"] = bifurcation_curves_to_json(curves);
    std::cout << report.dump(2) << "\n";
  } else {
    std::map<std::string, int> count;
    for (const auto& cell : cells) ++count[cell.outcome];
    std::cout << "stability map " << ax.key << " x " << ay.key << " (" << ax.n << " x " << ay.n << ", " << threads
              << " threads):";
    for (const auto& [k, v] : count) std::cout << " " << k << " " << v;
    std::cout << "\n";
    for (int jy = ay.n - 1; jy >= 0; --jy) {
      std::printf("  %10.5g |", ay.value(jy));
      for (int ix = 0; ix < ax.n; ++ix) {
        const std::string& oc = cells[size_t(jy) * ax.n + ix].outcome;
        std::printf("%c", oc == "stable" ? 'S' : oc == "unstable" ? 'u' : oc == "falls" ? 'x' : '.');
      }
      std::printf("\n");
    }
    // the words of plot_stability_map.py's legend
    std::printf("  S stable cycle, u unstable cycle, . no cycle found, x falls; x: %s from %g to %g, y: %s\n",
                with_unit(ax.key).c_str(), ax.from, ax.to, with_unit(ay.key).c_str());
    if (boundaries) std::cout << bifurcation_curves_summary(curves);
    if (boundaries && !out_dir.empty())
      std::cout << "wrote " << out_dir << "/boundaries.json, boundaries.csv, boundaries_trace.csv\n";
  }
  return 0;
}

void add_diagram_commands(CLI::App& app, int& exit_code) {
  struct OrbitArgs {
    CommonOptions common;
    OrbitDiagramOptions od;
    int threads = 0;
    std::string out;
    bool plot = false;
  };
  auto o = std::make_shared<OrbitArgs>();
  auto* orbit = app.add_subcommand("orbit-diagram", "brute-force orbit diagram: per-step values past transients");
  add_common(orbit, o->common);
  orbit->add_option("--param", o->od.key, "numeric config key to sweep")->required();
  orbit->add_option("--from", o->od.from, "first value")->required()->check(finite_in(-1e300, 1e300));
  orbit->add_option("--to", o->od.to, "last value")->required()->check(finite_in(-1e300, 1e300));
  orbit->add_option("--n", o->od.n, "number of values (default 50)")->check(CLI::Range(1, kMaxGridPoints));
  orbit->add_option("--transient", o->od.transient, "map evaluations discarded per value (default 400)")
      ->check(CLI::Range(0, 1000000));
  orbit->add_option("--record", o->od.record, "map evaluations recorded per value (default 64)")
      ->check(CLI::Range(1, 100000));
  orbit->add_option("--chains", o->od.chains,
                    "cut the values into this many consecutive sweeps computed in parallel (threads, MPI ranks), "
                    "each after the first started by a coarse sweep from --from; default 1: one sweep")
      ->check(CLI::Range(1, kMaxGridPoints));
  orbit->add_option("--threads", o->threads, "worker threads for the chains (default: all cores); results do not depend on it")
      ->check(CLI::Range(0, kMaxThreads));
  orbit->add_option("--out", o->out, "output directory for orbit.csv, orbit.json");
  orbit->add_flag("--plot", o->plot, "also draw DIR/orbit_diagram.png/.svg (analysis/plot_orbit_diagram.py)");
  orbit->callback([o, &exit_code] { exit_code = run_orbit_diagram(o->common, o->od, o->threads, o->out, o->plot); });

  struct MapArgs {
    CommonOptions common;
    std::string x, y, out;
    int threads = 0;
    bool plot = false, boundaries = false;
  };
  auto m = std::make_shared<MapArgs>();
  auto* smap = app.add_subcommand("stability-map", "outcome, spectral radius and period on a grid of two parameters");
  add_common(smap, m->common);
  smap->add_option("--x", m->x, "KEY:FROM:TO:N")->required();
  smap->add_option("--y", m->y, "KEY:FROM:TO:N")->required();
  smap->add_option("--threads", m->threads, "worker threads (default: all cores); results do not depend on it")
      ->check(CLI::Range(0, kMaxThreads));
  smap->add_option("--out", m->out, "output directory for stability_map.csv, stability_map.json");
  smap->add_flag("--plot", m->plot, "also draw DIR/stability_map.png/.svg (analysis/plot_stability_map.py)");
  smap->add_flag("--boundaries", m->boundaries,
                 "also trace the fold / period-doubling / Neimark-Sacker curves (each row continued in the x key; "
                 "DIR/boundaries.json, boundaries.csv, boundaries_trace.csv; drawn by --plot)");
  smap->callback([m, &exit_code] {
    exit_code = run_stability_map(m->common, m->x, m->y, m->threads, m->out, m->plot, m->boundaries);
  });
}

}  // namespace stridemap::cli
