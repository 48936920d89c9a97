// One gait at a time: the return map and its exact Jacobian (stridemap.ReturnMap, stride_map,
// jacobian), the stability report of `stridemap analyze`, the walk of `stridemap simulate` and the
// design of `stridemap design`. Each call computes what the command computes, with the same library
// functions and options, so its results are the command's bit for bit (the report dicts equal the
// commands' --json documents); the arrays are copies.
#include <pybind11/complex.h>
#include <pybind11/stl.h>

#include <mutex>

#include "bindings.hpp"
#include "convert.hpp"
#include "interrupt.hpp"
#include "stridemap/floquet/floquet.hpp"
#include "stridemap/report/design_report.hpp"
#include "stridemap/report/stability_report.hpp"
#include "stridemap/report/walk_report.hpp"

namespace stridemap::python {

namespace {

// A ReturnMap is not thread-safe, and its calls run with the GIL released: one call at a time.
struct PyReturnMap {
  std::unique_ptr<ReturnMap> map;
  std::mutex busy;
  explicit PyReturnMap(const Config& c) : map(make_return_map(c)) {}
};

py::dict step_dict(const StepSummary& s) {
  py::dict d;
  d["outcome"] = outcome_name(s.outcome);
  d["detail"] = s.detail;
  d["side"] = side_name(s.side);
  d["duration"] = s.duration;
  d["step_length"] = s.step_length;
  d["lock_time"] = s.lock_time;
  d["legs_pass_time"] = s.legs_pass_time;
  d["events"] = s.events;
  d["x_start"] = to_numpy(s.x_start);
  d["x_minus"] = to_numpy(s.x_minus);
  d["x_plus"] = to_numpy(s.x_plus);
  return d;
}

// A map evaluation as a labelled result: a fall or integrator failure is ok = False with its outcome.
py::dict evaluation_dict(const MapEvaluation& ev, bool jacobian) {
  py::dict d;
  d["ok"] = ev.ok;
  d["outcome"] = outcome_name(ev.outcome);
  d["detail"] = ev.detail;
  d["x_next"] = ev.ok ? py::object(to_numpy(ev.x_next)) : py::object(py::none());
  if (jacobian) d["jacobian"] = ev.ok ? py::object(to_numpy(ev.jacobian)) : py::object(py::none());
  d["time"] = ev.time;
  d["length"] = ev.length;
  py::list steps;
  for (const StepSummary& s : ev.steps) steps.append(step_dict(s));
  d["steps"] = steps;
  d["rhs_evaluations"] = ev.stats.rhs_evals;
  return d;
}

MapEvaluation evaluate(PyReturnMap& m, const py::object& x, bool jacobian) {
  const Eigen::VectorXd v = to_vector(x, m.map->dim(), "x");
  return run_released([&] {
    std::lock_guard<std::mutex> lock(m.busy);
    return m.map->evaluate(v, jacobian);
  });
}

// The eigenvalues (complex, decreasing modulus) and, as columns, the right eigenvectors.
py::array_t<std::complex<double>> multiplier_values(const std::vector<Multiplier>& ms) {
  py::array_t<std::complex<double>> a(static_cast<py::ssize_t>(ms.size()));
  for (size_t i = 0; i < ms.size(); ++i) a.mutable_at(i) = ms[i].value;
  return a;
}
py::array_t<std::complex<double>> multiplier_vectors(const std::vector<Multiplier>& ms, long n) {
  py::array_t<std::complex<double>> a({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(ms.size())});
  auto r = a.mutable_unchecked<2>();
  for (size_t k = 0; k < ms.size(); ++k)
    for (long i = 0; i < n; ++i) r(i, k) = ms[k].vector[i];
  return a;
}

struct Analysis {
  py::object report, fixed_point, monodromy, multipliers, eigenvectors, trivial_multipliers,
      multipliers_finite_differences, text, markdown;
  std::string verdict;
  bool converged = false, stable = false;
  double spectral_radius = 0.0;
};

AnalyzeOptions analyze_options(const std::optional<std::string>& method, const std::optional<std::string>& segments,
                               const std::optional<int>& slices) {
  AnalyzeOptions opt;
  opt.accuracy = true;  // as `analyze`: the digits come with their estimated error
  // as `stridemap analyze --method --segments --slices`: segments or slices ask for multiple shooting
  if (method && *method != "single" && *method != "multiple")
    throw ConfigError("method: '" + *method + "' is not single | multiple");
  if (segments && *segments != "mode" && *segments != "step")
    throw ConfigError("segments: '" + *segments + "' is not mode | step");
  if (slices && (*slices < 1 || *slices > 64)) throw ConfigError("slices: " + std::to_string(*slices) + " is not in 1..64");
  if ((segments || slices) && method && *method == "single")
    throw ConfigError("segments/slices: need method = 'multiple'");
  if (method) opt.fixed_point.method = *method;
  if (segments || slices) opt.fixed_point.method = "multiple";
  if (segments) opt.fixed_point.segments = *segments;
  if (slices) opt.fixed_point.slices = *slices;
  return opt;
}

Analysis analyze(const Config& c, const std::optional<std::string>& method, const std::optional<std::string>& segments,
                 const std::optional<int>& slices) {
  const AnalyzeOptions opt = analyze_options(method, segments, slices);
  struct Done {
    std::unique_ptr<ReturnMap> map;
    StabilityAnalysis a;
    nlohmann::json report;
    std::string text, markdown;
  };
  const Done d = run_released([&] {
    Done r;
    r.map = make_return_map(c);
    r.a = analyze_stability(*r.map, opt);
    r.report = report_json(*r.map, r.a);
    r.text = report_text(*r.map, r.a);
    r.markdown = report_markdown(*r.map, r.a);
    return r;
  });
  Analysis out;
  out.report = to_python(d.report);
  out.verdict = d.a.verdict;
  out.converged = d.a.converged;
  out.text = py::str(d.text);
  out.markdown = py::str(d.markdown);
  const long n = d.map->dim();
  if (d.a.converged) {
    out.stable = d.a.exact.stable;
    out.spectral_radius = d.a.exact.spectral_radius;
    out.fixed_point = to_numpy(d.a.fixed_point.x);
    out.monodromy = to_numpy(d.a.fixed_point.at.jacobian);
    out.multipliers = multiplier_values(d.a.exact.multipliers);
    out.eigenvectors = multiplier_vectors(d.a.exact.multipliers, n);
    out.trivial_multipliers = multiplier_values(d.a.exact.trivial);
    out.multipliers_finite_differences =
        d.a.has_finite ? py::object(multiplier_values(d.a.finite.multipliers)) : py::object(py::none());
  } else {
    out.spectral_radius = std::numeric_limits<double>::quiet_NaN();
    for (py::object* o : {&out.fixed_point, &out.monodromy, &out.multipliers, &out.eigenvectors,
                          &out.trivial_multipliers, &out.multipliers_finite_differences})
      *o = py::none();
  }
  return out;
}

// The sampled trajectory by quantity: t, q, qd, mode (side, locked), each torque term (N x 3) and the
// energies, plus every column by name; the events (heel strikes, hip locks, legs passing) from the steps.
py::dict simulate(const Config& c, const std::optional<long>& steps, bool record) {
  if (steps && *steps < 1) throw ConfigError("steps: must be at least 1");
  if (steps && *steps > 10000000) throw ConfigError("steps: at most 10000000 (simulate.steps' bound)");
  const WalkReport w = run_released([&] {
    ConfigWalk walk(c, steps ? *steps : 0);
    return walk.run(c.origin(), record);
  });
  py::dict out;
  out["summary"] = to_python(w.summary);
  const std::vector<std::string> coords = w.summary["coordinates"].get<std::vector<std::string>>();
  const size_t rows = w.rows.size(), nq = coords.size() / 2;
  auto column = [&](size_t k) {
    std::vector<double> v(rows);
    for (size_t i = 0; i < rows; ++i) v[i] = w.rows[i][k];
    return v;
  };
  auto block = [&](size_t first, size_t width) {
    py::array_t<double> a({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(width)});
    auto r = a.mutable_unchecked<2>();
    for (size_t i = 0; i < rows; ++i)
      for (size_t k = 0; k < width; ++k) r(i, k) = w.rows[i][first + k];
    return a;
  };
  py::dict columns, torques;
  for (size_t k = 0; k < w.columns.size(); ++k) columns[py::str(w.columns[k])] = to_numpy(column(k));
  out["columns"] = columns;
  out["coordinates"] = coords;
  if (record) {
    out["t"] = columns["t"];
    out["step"] = columns["step"];
    out["step_time"] = columns["step_time"];
    out["side"] = columns["side"];
    out["locked"] = columns["locked"];
    out["q"] = block(5, nq);
    out["qd"] = block(5 + nq, nq);
    // torque terms tau_<term>1..3 of biped3d, each as an N x 3 array
    for (size_t k = 0; k + 2 < w.columns.size(); ++k) {
      const std::string& name = w.columns[k];
      if (name.rfind("tau", 0) == 0 && name.back() == '1' && w.columns[k + 2] == name.substr(0, name.size() - 1) + "3")
        torques[py::str(name.substr(0, name.size() - 1))] = block(k, 3);
    }
    out["torques"] = torques;
    py::dict energies;
    for (const char* e : {"energy", "pitch_energy"})
      if (columns.contains(e)) energies[e] = columns[e];
    out["energies"] = energies;
  }
  // events in global time: the instants of each step (relative times in the summary) offset by the steps before
  std::vector<double> et, estep;
  py::list ekind;
  double t0 = 0.0;
  for (const nlohmann::json& s : w.summary["steps"]) {
    const long k = s["step"].get<long>();
    const double legs = s["legs_pass_time"].get<double>(), lock = s["lock_time"].get<double>();
    if (legs >= 0.0) et.push_back(t0 + legs), estep.push_back(double(k)), ekind.append("legs_pass");
    if (lock >= 0.0) et.push_back(t0 + lock), estep.push_back(double(k)), ekind.append("hip_lock");
    t0 += s["duration"].get<double>();
    const bool strike = s["outcome"] == "walking";
    et.push_back(t0), estep.push_back(double(k)), ekind.append(strike ? "heel_strike" : s["outcome"].get<std::string>());
  }
  py::dict events;
  events["t"] = to_numpy(et);
  events["step"] = to_numpy(estep);
  events["kind"] = ekind;
  out["events"] = events;
  return out;
}

py::object design(const Config& c, const std::vector<std::string>& free, const py::dict& targets, bool guess_by_simulation) {
  std::vector<DesignTarget> ts;
  for (const auto& [k, v] : targets) {
    DesignTarget t;
    t.feature = py::str(k);
    const nlohmann::json j = to_json(v, "targets." + t.feature);
    if (!j.is_number() || !std::isfinite(j.get<double>()))
      throw ConfigError("targets." + t.feature + ": '" + std::string(py::str(v)) + "' is not a finite number");
    t.value = j.get<double>();
    ts.push_back(t);
  }
  const nlohmann::json j = run_released([&] { return design_report(c, free, ts, guess_by_simulation).json; });
  return to_python(j);
}

}  // namespace

void bind_analysis(py::module_& m) {
  py::class_<PyReturnMap>(m, "ReturnMap", R"(The config's return map P (section just after heel strike; docs/conventions.md).

map.stride_map(x) evaluates P(x); map.jacobian(x) its exact Jacobian (sensitivities and saltation
matrices); a fall is a labelled result (ok False, outcome), not an exception.)")
      .def(py::init<const Config&>(), py::arg("config"))
      .def_property_readonly("dim", [](const PyReturnMap& r) { return r.map->dim(); })
      .def_property_readonly("kind", [](const PyReturnMap& r) { return r.map->kind(); })
      .def_property_readonly("model", [](const PyReturnMap& r) { return r.map->model_type(); })
      .def_property_readonly("period", [](const PyReturnMap& r) { return r.map->period(); })
      .def_property_readonly("coordinates", [](const PyReturnMap& r) { return r.map->coordinate_names(); })
      .def("initial_state", [](const PyReturnMap& r) { return to_numpy(r.map->initial_state()); })
      .def(
          "evaluate",
          [](PyReturnMap& r, const py::object& x, bool jacobian) { return evaluation_dict(evaluate(r, x, jacobian), jacobian); },
          py::arg("x"), py::arg("jacobian") = false,
          "P(x) as a dict: ok, outcome, detail, x_next, jacobian (with jacobian=True), time, length, steps.")
      .def(
          "stride_map",
          [](PyReturnMap& r, const py::object& x) { return evaluation_dict(evaluate(r, x, false), false); },
          py::arg("x"), "P(x) (the evaluate dict, without the Jacobian).")
      .def(
          "jacobian",
          [](PyReturnMap& r, const py::object& x) -> py::object {
            const MapEvaluation ev = evaluate(r, x, true);
            return ev.ok ? py::object(to_numpy(ev.jacobian)) : py::object(py::none());
          },
          py::arg("x"), "The exact dP/dx at x, or None where the map fails (fall).")
      .def(
          "finite_difference_jacobian",
          [](PyReturnMap& r, const py::object& x, double h) -> py::object {
            const Eigen::VectorXd v = to_vector(x, r.map->dim(), "x");
            bool ok = false;
            const Eigen::MatrixXd J = run_released([&] {
              std::lock_guard<std::mutex> lock(r.busy);
              return finite_difference_jacobian(*r.map, v, h, &ok);
            });
            return ok ? py::object(to_numpy(J)) : py::object(py::none());
          },
          py::arg("x"), py::arg("h") = 1e-4, "Richardson-extrapolated central differences (floquet/floquet.hpp).")
      .def("set_parameter",
           [](PyReturnMap& r, const std::string& key, double v) {
             std::lock_guard<std::mutex> lock(r.busy);
             r.map->set_parameter(key, v);
           })
      .def("parameter", [](const PyReturnMap& r, const std::string& key) { return r.map->parameter(key); });

  m.def(
      "stride_map",
      [](const Config& c, const py::object& x, bool jacobian) {
        PyReturnMap r(c);
        return evaluation_dict(evaluate(r, x, jacobian), jacobian);
      },
      py::arg("config"), py::arg("x"), py::arg("jacobian") = false, "ReturnMap(config).evaluate(x, jacobian).");
  m.def(
      "jacobian",
      [](const Config& c, const py::object& x) -> py::object {
        PyReturnMap r(c);
        const MapEvaluation ev = evaluate(r, x, true);
        return ev.ok ? py::object(to_numpy(ev.jacobian)) : py::object(py::none());
      },
      py::arg("config"), py::arg("x"), "The exact Jacobian of the config's return map at x.");

  py::class_<Analysis>(m, "Analysis", "The result of analyze(): report (the dict of `stridemap analyze --json`) and arrays.")
      .def_readonly("report", &Analysis::report)
      .def_readonly("verdict", &Analysis::verdict)
      .def_readonly("converged", &Analysis::converged)
      .def_readonly("stable", &Analysis::stable)
      .def_readonly("spectral_radius", &Analysis::spectral_radius)
      .def_readonly("fixed_point", &Analysis::fixed_point)
      .def_readonly("monodromy", &Analysis::monodromy, "dP/dx at the fixed point (exact)")
      .def_readonly("multipliers", &Analysis::multipliers, "non-trivial, decreasing modulus (complex)")
      .def_readonly("eigenvectors", &Analysis::eigenvectors, "right eigenvectors as columns, as multipliers")
      .def_readonly("trivial_multipliers", &Analysis::trivial_multipliers)
      .def_readonly("multipliers_finite_differences", &Analysis::multipliers_finite_differences)
      .def_readonly("text", &Analysis::text, "the report as `stridemap analyze` prints it")
      .def_readonly("markdown", &Analysis::markdown)
      .def("__repr__", [](const Analysis& a) {
        return "<stridemap.Analysis " + a.verdict +
               (a.converged ? ", spectral radius " + std::to_string(a.spectral_radius) : std::string()) + ">";
      });
  m.def("analyze", &analyze, py::arg("config"), py::arg("method") = py::none(), py::arg("segments") = py::none(),
        py::arg("slices") = py::none(),
        "The stability report of `stridemap analyze [--method] [--segments] [--slices]`.");
  m.def("simulate", &simulate, py::arg("config"), py::arg("steps") = py::none(), py::arg("record") = true,
        R"(The walk of `stridemap simulate [--steps N]`: summary (the dict of its --json, or of
summary.json with --out when record=True), the trajectory sampled every simulate.sample_dt
(t, q, qd, side, locked, torques, energies, columns) and the events.)");
  m.def("design", &design, py::arg("config"), py::arg("free"), py::arg("targets"),
        py::arg("guess_by_simulation") = false,
        "`stridemap design --free K1,K2 --target F=V,...` as its --json dict; targets a dict FEATURE: VALUE.");
}

}  // namespace stridemap::python
