// The boundaries of a stability map (diagrams.hpp) as curves of codimension-one bifurcations in the
// map's two parameters (issue 4 section 4): fold, period doubling, Neimark-Sacker (and, reported the same
// way, branch points and changes of the walker's event sequence, e.g. the hip lock no longer happening
// before heel strike).
//
// Method: each curve continued in both parameters from a point located on a grid row.
//   rows     for each grid row (y fixed at the row's value), the fixed point of a converged cell is continued
//            in x across the whole row by pseudo-arclength continuation (continuation.hpp, ReturnMapFamily
//            in the x key), in both directions from that cell, to the ends of the x axis (targets and
//            bounds hit exactly; a fold is followed and the branch runs back until it ends). The
//            bifurcations detected along it are located in x by the continuation module's bracketing solve
//            (Brent's method on the test functions, bisection for event changes): to its accuracy
//            (ContinuationOptions::locate_tolerance relative, plus the corrector's noise, ~1e-10 for
//            walkers). A row can hold several cycles (the grid's warm start may land on different ones):
//            every converged cell whose fixed point is not on a branch already traced in its row (checked by
//            a Newton correction at the cell's x from the branch) starts another branch, stable cells
//            first, up to max_branches_per_row.
//   curves   a fold, period-doubling or Neimark-Sacker point of a row not yet on a curve is continued in
//            (x, y) over the map's window by the two-parameter continuation of continuation/bifurcation_curve.hpp
//            (minimally augmented defining systems, codimension-two points located, the normal-form
//            coefficient at every point): the curve's `trace`. The row points of its type that it crosses
//            (its x at the row's y, linearly interpolated between trace points, within 1% of the x range)
//            are its `points`, in increasing row order. A curve that turns back in y is one curve.
//   fallback where the continuation fails (it ends at its start), and for branch points and event-sequence
//            changes (no defining system here), points of one type on consecutive rows are linked into
//            curves, nearest x first (a greedy matching over all pairs, closest pair first); such curves say
//            so in `method` (and why). A row without a point of that type near the curve ends it.
// Consequences: the row points are exactly on the grid's row values (resolution in y the grid's, in x the
// continuation's); a continued curve also lies between rows; a curve that is crossed by no row (nearly
// parallel to the x axis between two rows) is not found.
//
// Determinism: rows run in parallel (threads, MPI ranks: BifurcationRowShare), each with its own return map
// built from the config with the row's y; a row depends only on the config, its y and its cells, and
// results are stored by row index, so the curves are bit-identical whatever the thread and rank count.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "stridemap/continuation/branch.hpp"
#include "stridemap/continuation/continuation.hpp"
#include "stridemap/diagrams/diagrams.hpp"

namespace stridemap {

struct BifurcationCurveOptions {
  double step = 0.01;       // first arclength step, the x range counting 1 (as `stridemap continue --step`)
  double max_step = 0.1;    // largest step (also at most one grid spacing in x, 1 / (nx - 1))
  int max_points = 400;     // points per branch and direction
  int max_branches_per_row = 4;
  double locate_tolerance = 1e-11;  // ContinuationOptions::locate_tolerance
  NewtonOptions newton;             // the corrector
  bool event_changes = true;        // also locate changes of the event sequence
  double link_distance = std::numeric_limits<double>::infinity();  // largest |dx| linked across rows
  bool continue_curves = true;      // continue fold / flip / NS curves in (x, y); false: link rows only
  int curve_max_points = 100;       // per direction of a continued curve
  double curve_step = 0.05;         // its first arclength step, each axis' range counting 1
};

// A located bifurcation on one row.
struct BifurcationCurvePoint {
  BifurcationType type = BifurcationType::kFold;
  double x = 0.0, y = 0.0;
  int row = 0;               // y index
  int branch = 0;            // which of the row's branches it lies on
  Eigen::VectorXd fixed_point;
  FloquetResult floquet;     // multipliers at the located point
  Multiplier critical;       // the one on the unit circle (event change: none)
  double accuracy = 0.0;     // final bracket width in x
  bool located = true;
  std::string detail;
};

// A branch of fixed points continued across a row from one cell.
struct BifurcationCurveBranch {
  int start_cell = 0;        // x index of the cell it started from
  double start_x = 0.0;
  bool start_stable = false;
  double x_min = 0.0, x_max = 0.0;  // x covered by its points
  std::string end_down, end_up;     // how the two halves ended (branch_end_name, with the map's outcome)
  std::string detail_down, detail_up;
  int points = 0;            // both halves (the start point counted once)
  long corrections = 0;
};

struct BifurcationCurveRow {
  int row = 0;
  double y = 0.0;
  std::vector<BifurcationCurveBranch> branches;
  std::vector<BifurcationCurvePoint> points;  // sorted by x
  std::string note;          // why nothing was traced ("" if something was)
};

// A point of a continued curve (between rows as well).
struct BifurcationTracePoint {
  double x = 0.0, y = 0.0;
  NormalForm normal_form;  // fold a, flip c, Neimark-Sacker d (and the rotation number)
};

struct BifurcationTraceCodim2 {
  std::string type;  // as Codim2Point::type
  double x = 0.0, y = 0.0;
  std::string note;
};

struct BifurcationCurve {
  int id = 0;
  BifurcationType type = BifurcationType::kFold;
  std::vector<BifurcationCurvePoint> points;  // row points on it, increasing row index (linked: one per
                                              // row, on consecutive rows)
  std::string method = "linked";              // "continued" or "linked" (fallback)
  std::string method_detail;                  // continued: how both ends ended; linked: why not continued
  std::vector<BifurcationTracePoint> trace;   // continued: the curve, in arclength order
  std::vector<BifurcationTraceCodim2> codim2; // continued: the codimension-two points met
};

struct BifurcationCurves {
  std::string x_key, y_key;
  std::vector<BifurcationCurveRow> rows;  // by row index
  std::vector<BifurcationCurve> curves;   // ordered by first row, then x
};

// cells: the stability map of (config, x, y) (stability_map(), row-major, row j = y index). Throws
// ConfigError for keys that cannot be continued, an empty x range or a cell count that does not match.
// Several processes (MPI; the library knows no MPI, the command supplies `merge`): this process traces the
// rows j with j % ranks == rank; merge is then called with every row (the other ranks' rows with row = -1)
// and must fill them in exactly as their ranks traced them (bifurcation_row_to_json / _from_json are
// exact). The curves (each continued from a row point not yet on one, in order) are then continued by
// the processes with `curves` set; the others return the rows alone.
struct BifurcationRowShare {
  int rank = 0, ranks = 1;
  bool curves = true;
  std::function<void(std::vector<BifurcationCurveRow>& rows)> merge;
};
BifurcationCurves bifurcation_curves(const Config& config, const GridAxis& x, const GridAxis& y,
                                     const std::vector<StabilityCell>& cells, int threads,
                                     const BifurcationCurveOptions& opt = {}, const Progress& progress = {},
                                     const BifurcationRowShare& share = {});
// A traced row as JSON and back, bit for bit (non-finite numbers as the strings "nan", "inf", "-inf"):
// what processes exchange.
nlohmann::json bifurcation_row_to_json(const BifurcationCurveRow& row);
BifurcationCurveRow bifurcation_row_from_json(const nlohmann::json& j);

// The linking step alone (rows as above): curves of points of one type on consecutive rows.
std::vector<BifurcationCurve> link_bifurcation_points(const std::vector<BifurcationCurveRow>& rows,
                                                      double link_distance);

// boundaries.json: keys, method, curves (id, type, points with x, y, row, multipliers, critical multiplier,
// accuracy; method, method_detail, trace with the normal forms, codim2) and rows (branches traced, their
// ends, the points found).
nlohmann::json bifurcation_curves_to_json(const BifurcationCurves& c);
// boundaries.csv: curve, type, X_KEY, Y_KEY, row, critical_re, critical_im, critical_abs, accuracy, located.
std::string bifurcation_curves_csv(const BifurcationCurves& c);
// boundaries_trace.csv: curve, type, X_KEY, Y_KEY, normal_form_coefficient, criticality, rotation_number:
// the continued curves' points.
std::string bifurcation_traces_csv(const BifurcationCurves& c);
// A text summary: each curve with its points, then per row the branches traced and how they ended.
std::string bifurcation_curves_summary(const BifurcationCurves& c);

}  // namespace stridemap
