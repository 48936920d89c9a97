// A traced row of the bifurcation curves (bifurcation_curves.hpp) as JSON and back, bit for bit: what
// MPI ranks exchange when they share the rows (issue 18 part 4). A finite double's JSON text (nlohmann's
// shortest round-trip form) reads back as the same double; non-finite ones are the strings "nan", "inf",
// "-inf".
#include <cmath>
#include <limits>
#include <stdexcept>

#include "stridemap/diagrams/bifurcation_curves.hpp"

namespace stridemap {

namespace {
using nlohmann::json;

json exact(double v) {
  if (std::isfinite(v)) return v;
  return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
}
double exact_double(const json& j) {
  if (j.is_number()) return j.get<double>();
  const std::string s = j.get<std::string>();
  if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
  if (s == "inf") return std::numeric_limits<double>::infinity();
  if (s == "-inf") return -std::numeric_limits<double>::infinity();
  throw std::invalid_argument("bifurcation row: '" + s + "' is not a number");
}
json exact(const std::complex<double>& z) { return json::array({exact(z.real()), exact(z.imag())}); }
std::complex<double> exact_complex(const json& j) { return {exact_double(j.at(0)), exact_double(j.at(1))}; }

template <class V>
json exact_vector(const V& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(exact(v[i]));
  return a;
}
Eigen::VectorXd vector_from(const json& j) {
  Eigen::VectorXd v(Eigen::Index(j.size()));
  for (size_t i = 0; i < j.size(); ++i) v[Eigen::Index(i)] = exact_double(j[i]);
  return v;
}
Eigen::VectorXcd complex_vector_from(const json& j) {
  Eigen::VectorXcd v(Eigen::Index(j.size()));
  for (size_t i = 0; i < j.size(); ++i) v[Eigen::Index(i)] = exact_complex(j[i]);
  return v;
}

json multiplier_json(const Multiplier& m) { return {{"value", exact(m.value)}, {"vector", exact_vector(m.vector)}}; }
Multiplier multiplier_from(const json& j) {
  Multiplier m;
  m.value = exact_complex(j.at("value"));
  m.vector = complex_vector_from(j.at("vector"));
  return m;
}
json multipliers_json(const std::vector<Multiplier>& ms) {
  json a = json::array();
  for (const Multiplier& m : ms) a.push_back(multiplier_json(m));
  return a;
}
std::vector<Multiplier> multipliers_from(const json& j) {
  std::vector<Multiplier> ms;
  for (const json& e : j) ms.push_back(multiplier_from(e));
  return ms;
}

json point_json(const BifurcationCurvePoint& p) {
  const FloquetResult& f = p.floquet;
  return {{"type", static_cast<int>(p.type)},
          {"x", exact(p.x)},
          {"y", exact(p.y)},
          {"row", p.row},
          {"branch", p.branch},
          {"fixed_point", exact_vector(p.fixed_point)},
          {"floquet",
           {{"multipliers", multipliers_json(f.multipliers)},
            {"trivial", multipliers_json(f.trivial)},
            {"expected_trivial", f.expected_trivial},
            {"trivial_split_ok", f.trivial_split_ok},
            {"trivial_explanation", f.trivial_explanation},
            {"spectral_radius", exact(f.spectral_radius)},
            {"stable", f.stable}}},
          {"critical", multiplier_json(p.critical)},
          {"accuracy", exact(p.accuracy)},
          {"located", p.located},
          {"detail", p.detail}};
}
BifurcationCurvePoint point_from(const json& j) {
  BifurcationCurvePoint p;
  p.type = static_cast<BifurcationType>(j.at("type").get<int>());
  p.x = exact_double(j.at("x"));
  p.y = exact_double(j.at("y"));
  p.row = j.at("row").get<int>();
  p.branch = j.at("branch").get<int>();
  p.fixed_point = vector_from(j.at("fixed_point"));
  const json& f = j.at("floquet");
  p.floquet.multipliers = multipliers_from(f.at("multipliers"));
  p.floquet.trivial = multipliers_from(f.at("trivial"));
  p.floquet.expected_trivial = f.at("expected_trivial").get<int>();
  p.floquet.trivial_split_ok = f.at("trivial_split_ok").get<bool>();
  p.floquet.trivial_explanation = f.at("trivial_explanation").get<std::string>();
  p.floquet.spectral_radius = exact_double(f.at("spectral_radius"));
  p.floquet.stable = f.at("stable").get<bool>();
  p.critical = multiplier_from(j.at("critical"));
  p.accuracy = exact_double(j.at("accuracy"));
  p.located = j.at("located").get<bool>();
  p.detail = j.at("detail").get<std::string>();
  return p;
}
}  // namespace

json bifurcation_row_to_json(const BifurcationCurveRow& row) {
  json branches = json::array(), points = json::array();
  for (const BifurcationCurveBranch& b : row.branches)
    branches.push_back({{"start_cell", b.start_cell}, {"start_x", exact(b.start_x)}, {"start_stable", b.start_stable},
                        {"x_min", exact(b.x_min)}, {"x_max", exact(b.x_max)}, {"end_down", b.end_down},
                        {"end_up", b.end_up}, {"detail_down", b.detail_down}, {"detail_up", b.detail_up},
                        {"points", b.points}, {"corrections", b.corrections}});
  for (const BifurcationCurvePoint& p : row.points) points.push_back(point_json(p));
  return {{"row", row.row}, {"y", exact(row.y)}, {"branches", branches}, {"points", points}, {"note", row.note}};
}

BifurcationCurveRow bifurcation_row_from_json(const json& j) {
  BifurcationCurveRow row;
  row.row = j.at("row").get<int>();
  row.y = exact_double(j.at("y"));
  for (const json& b : j.at("branches")) {
    BifurcationCurveBranch br;
    br.start_cell = b.at("start_cell").get<int>();
    br.start_x = exact_double(b.at("start_x"));
    br.start_stable = b.at("start_stable").get<bool>();
    br.x_min = exact_double(b.at("x_min"));
    br.x_max = exact_double(b.at("x_max"));
    br.end_down = b.at("end_down").get<std::string>();
    br.end_up = b.at("end_up").get<std::string>();
    br.detail_down = b.at("detail_down").get<std::string>();
    br.detail_up = b.at("detail_up").get<std::string>();
    br.points = b.at("points").get<int>();
    br.corrections = b.at("corrections").get<long>();
    row.branches.push_back(std::move(br));
  }
  for (const json& p : j.at("points")) row.points.push_back(point_from(p));
  row.note = j.at("note").get<std::string>();
  return row;
}

}  // namespace stridemap
