// The boundaries of a stability map (diagrams.hpp) as curves of codimension-one bifurcations in the
// map's two parameters (issue 4 section 4): fold, period doubling, Neimark-Sacker (and, reported the same
// way, branch points and changes of the walker's event sequence, e.g. the hip lock no longer happening
// before heel strike).
//
// Method: natural-parameter continuation of each curve in y, with each of its points located in x.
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
//   curves   points of the same type on consecutive rows are linked into curves, nearest x first (a greedy
//            matching over all pairs, closest pair first). A row without a point of that type near the curve
//            ends it; a row without a traced branch ends all curves.
// Consequences: the curves' y values are exactly the grid's row values (the resolution in y is the grid's,
// in x the continuation's); a curve that is crossed by no row (nearly parallel to the x axis between two
// rows) is not found; a curve that turns back in y (two points on one row, none on the next) is split into
// two curves that end on the same row; two curves of one type that come close can be linked wrongly when
// the rows are coarse. Swap the axes to locate such curves in the other parameter.
//
// Determinism: rows run in parallel (threads), each with its own return map built from the config with the
// row's y; a row depends only on the config, its y and its cells, and results are stored by row index, so
// the curves are bit-identical whatever the thread count.
#pragma once

#include <Eigen/Dense>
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

struct BifurcationCurve {
  int id = 0;
  BifurcationType type = BifurcationType::kFold;
  std::vector<BifurcationCurvePoint> points;  // one per row, on consecutive rows, increasing row index
};

struct BifurcationCurves {
  std::string x_key, y_key;
  std::vector<BifurcationCurveRow> rows;  // by row index
  std::vector<BifurcationCurve> curves;   // ordered by first row, then x
};

// cells: the stability map of (config, x, y) (stability_map(), row-major, row j = y index). Throws
// ConfigError for keys that cannot be continued, an empty x range or a cell count that does not match.
BifurcationCurves bifurcation_curves(const Config& config, const GridAxis& x, const GridAxis& y,
                                     const std::vector<StabilityCell>& cells, int threads,
                                     const BifurcationCurveOptions& opt = {}, const Progress& progress = {});

// The linking step alone (rows as above): curves of points of one type on consecutive rows.
std::vector<BifurcationCurve> link_bifurcation_points(const std::vector<BifurcationCurveRow>& rows,
                                                      double link_distance);

// boundaries.json: keys, method, curves (id, type, points with x, y, row, multipliers, critical multiplier,
// accuracy) and rows (branches traced, their ends, the points found).
nlohmann::json bifurcation_curves_to_json(const BifurcationCurves& c);
// boundaries.csv: curve, type, X_KEY, Y_KEY, row, critical_re, critical_im, critical_abs, accuracy, located.
std::string bifurcation_curves_csv(const BifurcationCurves& c);
// A text summary: each curve with its points, then per row the branches traced and how they ended.
std::string bifurcation_curves_summary(const BifurcationCurves& c);

}  // namespace stridemap
