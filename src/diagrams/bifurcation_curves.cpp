// Bifurcation curves over a stability map: rows continued in x, points linked across rows (see the header).
#include "stridemap/diagrams/bifurcation_curves.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <tuple>

#include "stridemap/continuation/parametric_map.hpp"
#include "stridemap/parallel/work_list.hpp"
#include "stridemap/returnmap/return_map.hpp"

namespace stridemap {

namespace {

std::string g(double v, int digits = 10) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string end_text(const Branch& b) {
  std::string s = branch_end_name(b.end);
  if (!b.end_outcome.empty()) s += " (" + b.end_outcome + ")";
  return s;
}

// Is the cycle with fixed point `fp` at parameter `p` on the branch? A Newton correction at p from the
// branch's state interpolated there must land on fp.
bool on_branch(ParametricMap& family, const Branch& b, double p, const Eigen::VectorXd& fp, const NewtonOptions& newton) {
  const double tol = 1e-5 * (1.0 + fp.cwiseAbs().maxCoeff());
  for (size_t k = 0; k < b.points.size(); ++k) {
    const BranchPoint& a = b.points[k];
    if (a.p == p && (a.x - fp).cwiseAbs().maxCoeff() <= tol) return true;
    if (k + 1 == b.points.size()) break;
    const BranchPoint& c = b.points[k + 1];
    if (!((a.p < p && p < c.p) || (c.p < p && p < a.p))) continue;
    const double t = (p - a.p) / (c.p - a.p);
    const Eigen::VectorXd guess = a.x + t * (c.x - a.x);
    const CorrectedPoint q = correct_at_parameter(family, guess, p, newton);
    if (q.ok && (q.x - fp).cwiseAbs().maxCoeff() <= tol) return true;
  }
  return false;
}

BifurcationCurvePoint curve_point(const Bifurcation& f, double y, int row, int branch) {
  BifurcationCurvePoint q;
  q.type = f.type;
  q.x = f.p;
  q.y = y;
  q.row = row;
  q.branch = branch;
  q.fixed_point = f.x;
  q.floquet = f.floquet;
  q.critical = f.critical;
  q.accuracy = f.accuracy;
  q.located = f.located;
  q.detail = f.detail;
  return q;
}

BifurcationCurveRow trace_row(const Config& config, const GridAxis& ax, const GridAxis& ay, int j,
                              const std::vector<StabilityCell>& cells, const BifurcationCurveOptions& opt) {
  BifurcationCurveRow row;
  row.row = j;
  row.y = ay.value(j);
  const StabilityCell* cell = cells.data() + size_t(j) * ax.n;
  std::vector<int> order;  // stable cells first, then unstable ones, each in x order
  for (const char* want : {"stable", "unstable"})
    for (int i = 0; i < ax.n; ++i)
      if (cell[i].outcome == want && cell[i].fixed_point.size()) order.push_back(i);
  if (order.empty()) {
    row.note = "no converged cell in the row";
    return row;
  }
  Config c = config;
  c.set_value(ay.key, row.y);
  ReturnMapFamily family(make_return_map(c), ax.key);
  const double lo = std::min(ax.from, ax.to), hi = std::max(ax.from, ax.to);
  ContinuationOptions co;
  co.parameter_scale = hi - lo;
  co.ds_max = std::min(opt.max_step, ax.n > 1 ? 1.0 / (ax.n - 1) : opt.max_step);
  co.ds = std::min(opt.step, co.ds_max);
  co.ds_min = std::min(co.ds_min, 1e-6 * co.ds);
  co.p_min = lo;
  co.p_max = hi;
  co.max_points = opt.max_points;
  co.newton = opt.newton;
  co.locate_tolerance = opt.locate_tolerance;
  co.detect_events = opt.event_changes;

  std::vector<Branch> traced;  // both halves of every branch
  std::vector<std::string> failures;
  for (int i : order) {
    if (static_cast<int>(row.branches.size()) >= opt.max_branches_per_row) break;
    const double x0 = ax.value(i);
    bool covered = false;
    for (const Branch& b : traced)
      if (on_branch(family, b, x0, cell[i].fixed_point, opt.newton)) {
        covered = true;
        break;
      }
    if (covered) continue;
    ContinuationOptions down = co, up = co;
    down.target = lo;
    up.target = hi;
    Branch bd = isol_to_branch(family, cell[i].fixed_point, x0, down);
    if (bd.points.empty()) {  // the cell's fixed point does not polish at the continuation's tolerance
      failures.push_back("cell " + std::to_string(i) + ": " + bd.end_detail);
      continue;
    }
    Branch bu = isol_to_branch(family, cell[i].fixed_point, x0, up);
    BifurcationCurveBranch rb;
    rb.start_cell = i;
    rb.start_x = x0;
    rb.start_stable = bd.points.front().floquet.stable;
    rb.x_min = rb.x_max = x0;
    for (const Branch* b : {&bd, &bu})
      for (const BranchPoint& p : b->points) {
        rb.x_min = std::min(rb.x_min, p.p);
        rb.x_max = std::max(rb.x_max, p.p);
      }
    rb.end_down = end_text(bd);
    rb.detail_down = bd.end_detail;
    rb.end_up = end_text(bu);
    rb.detail_up = bu.end_detail;
    rb.points = static_cast<int>(bd.points.size() + bu.points.size()) - 1;
    rb.corrections = bd.corrections + bu.corrections;
    const int index = static_cast<int>(row.branches.size());
    row.branches.push_back(rb);
    for (const Branch* b : {&bd, &bu})
      for (const Bifurcation& f : b->bifurcations) {
        BifurcationCurvePoint q = curve_point(f, row.y, j, index);
        bool duplicate = false;  // the same point reached from another cell of this branch
        for (const BifurcationCurvePoint& o : row.points)
          duplicate = duplicate || (o.type == q.type && std::abs(o.x - q.x) <= 1e-7 * co.parameter_scale &&
                                    (o.fixed_point - q.fixed_point).cwiseAbs().maxCoeff() <= 1e-5);
        if (!duplicate) row.points.push_back(std::move(q));
      }
    traced.push_back(std::move(bd));
    traced.push_back(std::move(bu));
  }
  std::stable_sort(row.points.begin(), row.points.end(), [](const auto& a, const auto& b) {
    return std::make_tuple(a.x, static_cast<int>(a.type), a.branch) < std::make_tuple(b.x, static_cast<int>(b.type), b.branch);
  });
  if (row.branches.empty()) {
    row.note = "no branch could be started";
    for (const std::string& f : failures) row.note += "; " + f;
  }
  return row;
}

}  // namespace

std::vector<BifurcationCurve> link_bifurcation_points(const std::vector<BifurcationCurveRow>& rows,
                                                      double link_distance) {
  std::vector<BifurcationCurve> curves;
  std::vector<int> open;  // curves whose last point is on the previous row
  for (const BifurcationCurveRow& r : rows) {
    // all admissible (curve, point) pairs, closest first (ties: curve id, then point index)
    std::vector<std::tuple<double, int, int>> pairs;
    for (int c : open) {
      const BifurcationCurvePoint& last = curves[c].points.back();
      if (last.row + 1 != r.row) continue;
      for (int k = 0; k < static_cast<int>(r.points.size()); ++k) {
        const BifurcationCurvePoint& q = r.points[k];
        const double d = std::abs(q.x - last.x);
        if (q.type == curves[c].type && d <= link_distance) pairs.emplace_back(d, c, k);
      }
    }
    std::sort(pairs.begin(), pairs.end());
    std::vector<char> curve_taken(curves.size(), 0), point_taken(r.points.size(), 0);
    std::vector<int> next_open;
    for (const auto& [d, c, k] : pairs) {
      if (curve_taken[c] || point_taken[k]) continue;
      curve_taken[c] = point_taken[k] = 1;
      curves[c].points.push_back(r.points[k]);
      next_open.push_back(c);
    }
    for (int k = 0; k < static_cast<int>(r.points.size()); ++k) {
      if (point_taken[k]) continue;
      BifurcationCurve nc;
      nc.id = static_cast<int>(curves.size());
      nc.type = r.points[k].type;
      nc.points.push_back(r.points[k]);
      curves.push_back(std::move(nc));
      next_open.push_back(curves.back().id);
    }
    open = std::move(next_open);
  }
  // ordered by first row, then x (creation order is by row; within a row by x, but curves continued from
  // earlier rows were created earlier, so this is already the order)
  return curves;
}

BifurcationCurves bifurcation_curves(const Config& config, const GridAxis& ax, const GridAxis& ay,
                                     const std::vector<StabilityCell>& cells, int threads,
                                     const BifurcationCurveOptions& opt, const Progress& progress) {
  try {
    check_continuation_key(ax.key);
  } catch (const ConfigError& e) {
    throw ConfigError(std::string("--x: ") + e.what());
  }
  if (cells.size() != size_t(ax.n) * ay.n)
    throw ConfigError("bifurcation curves: " + std::to_string(cells.size()) + " cells for a " + std::to_string(ax.n) +
                      " x " + std::to_string(ay.n) + " grid");
  if (!(ax.from != ax.to) || ax.n < 2)
    throw ConfigError("--x: the bifurcation curves need a range in x (FROM != TO, N >= 2)");
  for (const GridAxis* a : {&ax, &ay})
    for (double v : {a->from, a->to}) {
      Config probe = config;
      probe.set_value(a->key, v);  // bounds checked before any work
    }
  BifurcationCurves out;
  out.x_key = ax.key;
  out.y_key = ay.key;
  // rows in parallel: a row depends only on the config, its y and its cells (see the header)
  WorkListOptions parallel;
  parallel.threads = std::max(1, threads);
  if (progress) parallel.progress = [&](long finished, long rows) { progress(int(finished), int(rows)); };
  out.rows = parallel_map<BifurcationCurveRow>(
      ay.n,
      [&](int) { return [&](long j) { return trace_row(config, ax, ay, int(j), cells, opt); }; },
      parallel);
  out.curves = link_bifurcation_points(out.rows, opt.link_distance);
  return out;
}

namespace {

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json point_json(const BifurcationCurvePoint& q) {
  nlohmann::json m = nlohmann::json::array();
  for (const Multiplier& z : q.floquet.multipliers) m.push_back({num(z.value.real()), num(z.value.imag())});
  nlohmann::json state = nlohmann::json::array();
  for (int i = 0; i < q.fixed_point.size(); ++i) state.push_back(num(q.fixed_point[i]));
  return {{"x", num(q.x)},
          {"y", num(q.y)},
          {"row", q.row},
          {"branch", q.branch},
          {"type", bifurcation_name(q.type)},
          {"critical", {{"re", num(q.critical.value.real())}, {"im", num(q.critical.value.imag())},
                        {"abs", num(q.critical.abs())}}},
          {"multipliers", m},
          {"spectral_radius", num(q.floquet.spectral_radius)},
          {"fixed_point", state},
          {"accuracy", num(q.accuracy)},
          {"located", q.located},
          {"detail", q.detail}};
}

}  // namespace

nlohmann::json bifurcation_curves_to_json(const BifurcationCurves& c) {
  nlohmann::json j;
  j["x"] = c.x_key;
  j["y"] = c.y_key;
  j["method"] = "natural-parameter continuation of each curve in " + c.y_key + " (the grid's rows), each point "
                "located in " + c.x_key + " by pseudo-arclength continuation of the fixed point across the row; "
                "points of one type on consecutive rows linked by nearest " + c.x_key;
  j["curves"] = nlohmann::json::array();
  for (const BifurcationCurve& k : c.curves) {
    nlohmann::json pts = nlohmann::json::array();
    for (const BifurcationCurvePoint& q : k.points) pts.push_back(point_json(q));
    j["curves"].push_back({{"id", k.id}, {"type", bifurcation_name(k.type)}, {"points", pts}});
  }
  j["rows"] = nlohmann::json::array();
  for (const BifurcationCurveRow& r : c.rows) {
    nlohmann::json br = nlohmann::json::array();
    for (const BifurcationCurveBranch& b : r.branches)
      br.push_back({{"start_cell", b.start_cell}, {"start_x", num(b.start_x)}, {"start_stable", b.start_stable},
                    {"x_min", num(b.x_min)}, {"x_max", num(b.x_max)}, {"end_down", b.end_down},
                    {"detail_down", b.detail_down}, {"end_up", b.end_up}, {"detail_up", b.detail_up},
                    {"points", b.points}, {"corrections", b.corrections}});
    j["rows"].push_back({{"row", r.row}, {"y", num(r.y)}, {"branches", br}, {"bifurcations", r.points.size()},
                         {"note", r.note}});
  }
  return j;
}

std::string bifurcation_curves_csv(const BifurcationCurves& c) {
  std::ostringstream o;
  o << "curve,type," << c.x_key << "," << c.y_key << ",row,critical_re,critical_im,critical_abs,accuracy,located\n";
  auto n = [](double v) { return std::isfinite(v) ? g(v, 17) : std::string(); };
  for (const BifurcationCurve& k : c.curves)
    for (const BifurcationCurvePoint& q : k.points)
      o << k.id << "," << bifurcation_name(k.type) << "," << n(q.x) << "," << n(q.y) << "," << q.row << ","
        << n(q.critical.value.real()) << "," << n(q.critical.value.imag()) << "," << n(q.critical.abs()) << ","
        << n(q.accuracy) << "," << (q.located ? 1 : 0) << "\n";
  return o.str();
}

std::string bifurcation_curves_summary(const BifurcationCurves& c) {
  std::ostringstream o;
  o << "boundaries: " << c.curves.size() << " bifurcation curve" << (c.curves.size() == 1 ? "" : "s")
    << " (each row continued in " << c.x_key << ", points linked across rows in " << c.y_key << ")\n";
  for (const BifurcationCurve& k : c.curves) {
    o << "  curve " << k.id << ": " << bifurcation_name(k.type) << ", " << k.points.size() << " point"
      << (k.points.size() == 1 ? "" : "s") << "\n";
    for (const BifurcationCurvePoint& q : k.points) {
      char buf[200];
      if (q.type == BifurcationType::kEventSequenceChanged)
        std::snprintf(buf, sizeof buf, "    %s = %-10.6g %s = %.10g  (+- %.1e) %s\n", c.y_key.c_str(), q.y,
                      c.x_key.c_str(), q.x, q.accuracy, q.detail.c_str());
      else
        std::snprintf(buf, sizeof buf, "    %s = %-10.6g %s = %.10g  (+- %.1e) multiplier %.6f%+.6fi |%.6f|%s%s\n",
                      c.y_key.c_str(), q.y, c.x_key.c_str(), q.x, q.accuracy, q.critical.value.real(),
                      q.critical.value.imag(), q.critical.abs(), q.located ? "" : "  NOT LOCATED: ",
                      q.located ? "" : q.detail.c_str());
      o << buf;
    }
  }
  o << "  rows:\n";
  for (const BifurcationCurveRow& r : c.rows) {
    o << "    " << c.y_key << " = " << g(r.y, 6) << ":";
    if (r.branches.empty()) o << " " << r.note;
    for (size_t b = 0; b < r.branches.size(); ++b) {
      const BifurcationCurveBranch& x = r.branches[b];
      o << (b ? ";" : "") << " branch " << b << " from cell " << x.start_cell << " (" << (x.start_stable ? "stable" : "unstable")
        << ") over " << g(x.x_min, 6) << " .. " << g(x.x_max, 6) << ", ends " << x.end_down << " / " << x.end_up;
    }
    o << "; " << r.points.size() << " bifurcation" << (r.points.size() == 1 ? "" : "s") << "\n";
  }
  return o.str();
}

}  // namespace stridemap
