// Bifurcation curves over a stability map: rows continued in x, points linked across rows (see the header).
#include "stridemap/diagrams/bifurcation_curves.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "stridemap/continuation/bifurcation_curve.hpp"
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

namespace {

bool has_defining_system(BifurcationType t, NormalFormType* type) {
  switch (t) {
    case BifurcationType::kFold: *type = NormalFormType::kFold; return true;
    case BifurcationType::kPeriodDoubling: *type = NormalFormType::kPeriodDoubling; return true;
    case BifurcationType::kNeimarkSacker: *type = NormalFormType::kNeimarkSacker; return true;
    default: return false;
  }
}

// The continued curve's x where it crosses y (each crossing), by linear interpolation between its points.
std::vector<std::pair<double, size_t>> crossings(const TwoParameterCurve& c, double y) {
  std::vector<std::pair<double, size_t>> out;
  for (size_t k = 0; k + 1 < c.points.size(); ++k) {
    const Eigen::Vector2d a = c.points[k].p, b = c.points[k + 1].p;
    if (a[1] == y) out.emplace_back(a[0], k);
    if ((a[1] < y && y < b[1]) || (b[1] < y && y < a[1]))
      out.emplace_back(a[0] + (y - a[1]) / (b[1] - a[1]) * (b[0] - a[0]), k);
  }
  if (!c.points.empty() && c.points.back().p[1] == y) out.emplace_back(c.points.back().p[0], c.points.size() - 1);
  return out;
}

// Curves continued in (x, y) from row points (header, "curves"); the row points they do not take are
// linked row by row (the fallback), with why in method_detail.
std::vector<BifurcationCurve> continued_curves(const Config& config, const GridAxis& ax, const GridAxis& ay,
                                               const std::vector<BifurcationCurveRow>& rows,
                                               const BifurcationCurveOptions& opt) {
  const double xlo = std::min(ax.from, ax.to), xhi = std::max(ax.from, ax.to);
  const double ylo = std::min(ay.from, ay.to), yhi = std::max(ay.from, ay.to);
  const double x_tol = 0.01 * (xhi - xlo);
  std::vector<std::vector<char>> taken(rows.size());
  for (size_t j = 0; j < rows.size(); ++j) taken[j].assign(rows[j].points.size(), 0);
  std::vector<BifurcationCurve> curves;
  std::vector<std::vector<std::string>> why(rows.size());
  for (size_t j = 0; j < rows.size(); ++j) why[j].assign(rows[j].points.size(), "");
  for (size_t j = 0; j < rows.size(); ++j)
    for (size_t k = 0; k < rows[j].points.size(); ++k) {
      const BifurcationCurvePoint& q = rows[j].points[k];
      NormalFormType type;
      if (taken[j][k] || !q.located || !has_defining_system(q.type, &type)) continue;
      Config c = config;
      c.set_value(ay.key, q.y);
      c.set_value(ax.key, q.x);
      ReturnMapFamily2 F(make_return_map(c), {ax.key, ay.key});
      CurveOptions co;
      co.scale = Eigen::Vector2d(xhi - xlo, ay.n > 1 ? yhi - ylo : 1.0);
      co.ds = opt.curve_step;
      co.ds_max = 2.0 * opt.curve_step;
      co.ds_min = 1e-6 * opt.curve_step;
      co.max_points = opt.curve_max_points;
      co.p_min = Eigen::Vector2d(xlo, ylo);
      co.p_max = Eigen::Vector2d(xhi, yhi);
      co.tolerance = 1e-10;
      const TwoParameterCurve t = continue_bifurcation_curve(F, type, q.fixed_point, Eigen::Vector2d(q.x, q.y), co);
      if (t.points.size() < 2) {
        why[j][k] = "continuation failed: " + t.end_backward + " / " + t.end_forward;
        continue;
      }
      BifurcationCurve curve;
      curve.type = q.type;
      curve.method = "continued";
      curve.method_detail = "ends: " + t.end_backward + " (backward), " + t.end_forward + " (forward)";
      for (const CurvePoint& p : t.points) curve.trace.push_back({p.p[0], p.p[1], p.normal_form});
      for (const Codim2Point& p : t.codim2) curve.codim2.push_back({p.type, p.at.p[0], p.at.p[1], p.note});
      taken[j][k] = 1;
      std::vector<std::pair<size_t, BifurcationCurvePoint>> on;  // (segment, point)
      on.emplace_back(0, q);
      bool start_found = false;
      for (const auto& [x, seg] : crossings(t, q.y))
        if (!start_found && std::abs(x - q.x) <= x_tol) {
          on.back().first = seg;
          start_found = true;
        }
      for (size_t jj = 0; jj < rows.size(); ++jj)
        for (size_t kk = 0; kk < rows[jj].points.size(); ++kk) {
          const BifurcationCurvePoint& r = rows[jj].points[kk];
          if (taken[jj][kk] || r.type != q.type) continue;
          for (const auto& [x, seg] : crossings(t, r.y))
            if (std::abs(x - r.x) <= x_tol) {
              taken[jj][kk] = 1;
              on.emplace_back(seg, r);
              break;
            }
        }
      std::stable_sort(on.begin(), on.end(), [](const auto& a, const auto& b) { return a.second.row < b.second.row; });
      for (auto& e : on) curve.points.push_back(std::move(e.second));
      curves.push_back(std::move(curve));
    }
  // the fallback: the rest linked row by row
  std::vector<BifurcationCurveRow> rest = rows;
  for (size_t j = 0; j < rows.size(); ++j) {
    rest[j].points.clear();
    for (size_t k = 0; k < rows[j].points.size(); ++k)
      if (!taken[j][k]) rest[j].points.push_back(rows[j].points[k]);
  }
  for (BifurcationCurve& l : link_bifurcation_points(rest, opt.link_distance)) {
    NormalFormType type;
    l.method = "linked";
    l.method_detail = has_defining_system(l.type, &type) ? "rows linked by nearest x" : "rows linked by nearest x (no defining system for this type)";
    for (const BifurcationCurvePoint& p : l.points)
      for (size_t k = 0; k < rows[p.row].points.size(); ++k)
        if (!why[p.row][k].empty() && rows[p.row].points[k].x == p.x) l.method_detail = "rows linked by nearest x; " + why[p.row][k];
    curves.push_back(std::move(l));
  }
  // ordered by first row, then x
  std::stable_sort(curves.begin(), curves.end(), [](const BifurcationCurve& a, const BifurcationCurve& b) {
    return std::make_tuple(a.points.front().row, a.points.front().x) < std::make_tuple(b.points.front().row, b.points.front().x);
  });
  for (size_t i = 0; i < curves.size(); ++i) curves[i].id = static_cast<int>(i);
  return curves;
}

}  // namespace

BifurcationCurves bifurcation_curves(const Config& config, const GridAxis& ax, const GridAxis& ay,
                                     const std::vector<StabilityCell>& cells, int threads,
                                     const BifurcationCurveOptions& opt, const Progress& progress,
                                     const BifurcationRowShare& share) {
  if (share.ranks < 1 || share.rank < 0 || share.rank >= share.ranks || (share.ranks > 1 && !share.merge))
    throw std::invalid_argument("bifurcation_curves: BifurcationRowShare needs 0 <= rank < ranks and a merge");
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
  // rows in parallel: a row depends only on the config, its y and its cells (see the header); this
  // process's rows j = rank + k ranks
  const long mine = (ay.n - share.rank + share.ranks - 1) / share.ranks;
  WorkListOptions parallel;
  parallel.threads = std::max(1, threads);
  if (progress) parallel.progress = [&](long finished, long) { progress(int(finished), int(mine)); };
  out.rows.assign(size_t(ay.n), BifurcationCurveRow{});
  for (BifurcationCurveRow& r : out.rows) r.row = -1;  // traced elsewhere
  run_work_list(
      mine,
      [&](int) -> WorkItem {
        return [&](long k) {
          const long j = share.rank + k * share.ranks;
          out.rows[size_t(j)] = trace_row(config, ax, ay, int(j), cells, opt);
        };
      },
      parallel);
  if (share.ranks > 1) share.merge(out.rows);
  if (!share.curves) return out;
  out.curves = opt.continue_curves ? continued_curves(config, ax, ay, out.rows, opt)
                                   : link_bifurcation_points(out.rows, opt.link_distance);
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
  j["method"] = "each grid row's bifurcations located in " + c.x_key + " by pseudo-arclength continuation of the "
                "fixed point across the row; fold, period-doubling and Neimark-Sacker curves continued in (" + c.x_key +
                ", " + c.y_key + ") from a row point by their defining systems (curve method 'continued', the curve "
                "in 'trace'), the rest linked across rows by nearest " + c.x_key + " (method 'linked')";
  j["curves"] = nlohmann::json::array();
  for (const BifurcationCurve& k : c.curves) {
    nlohmann::json pts = nlohmann::json::array();
    for (const BifurcationCurvePoint& q : k.points) pts.push_back(point_json(q));
    nlohmann::json trace = nlohmann::json::array(), codim2 = nlohmann::json::array();
    for (const BifurcationTracePoint& q : k.trace)
      trace.push_back({{"x", num(q.x)}, {"y", num(q.y)}, {"normal_form", normal_form_to_json(q.normal_form)}});
    for (const BifurcationTraceCodim2& q : k.codim2)
      codim2.push_back({{"type", q.type}, {"x", num(q.x)}, {"y", num(q.y)}, {"note", q.note}});
    j["curves"].push_back({{"id", k.id},
                           {"type", bifurcation_name(k.type)},
                           {"points", pts},
                           {"method", k.method},
                           {"method_detail", k.method_detail},
                           {"trace", trace},
                           {"codim2", codim2}});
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

std::string bifurcation_traces_csv(const BifurcationCurves& c) {
  std::ostringstream o;
  o << "curve,type," << c.x_key << "," << c.y_key << ",normal_form_coefficient,criticality,rotation_number\n";
  auto n = [](double v) { return std::isfinite(v) ? g(v, 17) : std::string(); };
  for (const BifurcationCurve& k : c.curves)
    for (const BifurcationTracePoint& q : k.trace) {
      const NormalForm& nf = q.normal_form;
      o << k.id << "," << bifurcation_name(k.type) << "," << n(q.x) << "," << n(q.y) << ","
        << (nf.ok ? n(nf.coefficient) : "") << "," << (nf.ok ? nf.criticality : "") << ","
        << (nf.ok && k.type == BifurcationType::kNeimarkSacker ? n(nf.rotation_number()) : "") << "\n";
    }
  return o.str();
}

std::string bifurcation_curves_summary(const BifurcationCurves& c) {
  std::ostringstream o;
  o << "boundaries: " << c.curves.size() << " bifurcation curve" << (c.curves.size() == 1 ? "" : "s")
    << " (each row continued in " << c.x_key << "; curves continued in both keys, or linked across rows)\n";
  for (const BifurcationCurve& k : c.curves) {
    o << "  curve " << k.id << ": " << bifurcation_name(k.type) << ", " << k.points.size() << " row point"
      << (k.points.size() == 1 ? "" : "s") << "; " << k.method;
    if (k.method == "continued") o << " (" << k.trace.size() << " points)";
    o << ", " << k.method_detail << "\n";
    for (const BifurcationTraceCodim2& q : k.codim2) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "    codimension two: %s at %s = %.10g, %s = %.10g%s%s\n", q.type.c_str(),
                    c.x_key.c_str(), q.x, c.y_key.c_str(), q.y, q.note.empty() ? "" : "; ", q.note.c_str());
      o << buf;
    }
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
