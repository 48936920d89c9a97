// Parallel, deterministic and resumable sweeps: n independent samples (a push, a grid cell, a Monte
// Carlo walk), each computed by a task that owns its own simulator (TaskFactory is called once per
// thread: ReturnMap and HybridSimulator are not thread-safe).
//
// Determinism: a sample's result may depend on its index only (robustness/disturbance.hpp seeds its
// random streams from it); results are stored by index, so the output is the same for any number of
// threads (and MPI ranks, each of which takes the indices i with i % ranks == rank).
//
// Journal (results written as they are computed): one line per finished sample,
//     <index> <fnv1a64 of "<index> <json>", hex> <json>\n
// appended with a single write(2) as soon as the sample is done, and fsync(2)ed at least every
// second and at the end. The first line names the command (a hash of its fingerprint) and the number
// of samples. On a restart the journal is read back: every complete line whose checksum matches is a
// finished sample and is skipped; the first torn or corrupt line (a run killed mid-write) and all
// after it are cut off before appending. Records are kept exactly as read back (the JSON of a double
// round-trips), so a resumed run ends with the output of an uninterrupted one. A journal written by a
// different command is refused (ConfigError), never mixed in.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace stridemap {

struct SweepOptions {
  int threads = 0;           // 0: std::thread::hardware_concurrency()
  std::string journal;       // results file; empty: results in memory only
  std::string fingerprint;   // what the command computes (config, measure, options)
  bool progress = false;     // a progress line with the time left on stderr
  std::string label;         // shown in the progress line
  long stop_after = -1;      // testing: stop after this many newly computed samples, as a kill would
  int rank = 0, ranks = 1;   // MPI: this process computes the samples i with i % ranks == rank
  // Several processes (MPI): called on every rank after its samples are done, with the records (null
  // where another rank computed them); must leave every rank with all records. The library knows no
  // MPI; the command line supplies an allgather (apps/commands_robustness.cpp). Each rank journals to
  // its own file, "<journal>.rank<r>of<n>".
  std::function<void(std::vector<nlohmann::json>& records)> merge;
};

struct SweepResult {
  std::vector<nlohmann::json> records;  // by sample index; null where not computed (stop_after, other ranks)
  long computed = 0;                    // samples computed by this run
  long resumed = 0;                     // samples read back from the journal
  bool complete = false;                // every sample of this rank is done
  double seconds = 0.0;
};

using SampleTask = std::function<nlohmann::json(long sample)>;
using TaskFactory = std::function<SampleTask()>;

SweepResult run_sweep(long samples, const TaskFactory& make_task, const SweepOptions& options);

// FNV-1a 64-bit hash (journal checksums and command fingerprints).
std::uint64_t fnv1a64(const std::string& s);

}  // namespace stridemap
