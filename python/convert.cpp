// Conversions between the library's values and Python's (python/convert.hpp).
#include "convert.hpp"

#include <cmath>
#include <cstring>

#include "stridemap/config/config.hpp"

namespace stridemap::python {

py::object to_python(const nlohmann::json& j) {
  using T = nlohmann::json::value_t;
  switch (j.type()) {
    case T::null:
    case T::discarded:
      return py::none();
    case T::boolean:
      return py::bool_(j.get<bool>());
    case T::number_integer:
      return py::int_(j.get<long long>());
    case T::number_unsigned:
      return py::int_(j.get<unsigned long long>());
    case T::number_float: {
      const double v = j.get<double>();
      return std::isfinite(v) ? py::object(py::float_(v)) : py::object(py::none());
    }
    case T::string:
      return py::str(j.get_ref<const std::string&>());
    case T::array: {
      py::list l;
      for (const nlohmann::json& e : j) l.append(to_python(e));
      return std::move(l);
    }
    case T::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = to_python(it.value());
      return std::move(d);
    }
    case T::binary:
      break;
  }
  return py::none();
}

nlohmann::json to_json(const py::handle& v, const std::string& where) {
  if (v.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>();
  if (py::isinstance<py::int_>(v)) return v.cast<long long>();
  if (py::isinstance<py::float_>(v)) return v.cast<double>();
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::dict>(v)) {
    nlohmann::json o = nlohmann::json::object();
    for (const auto& [k, e] : v.cast<py::dict>()) {
      const std::string key = py::str(k);
      o[key] = to_json(e, where.empty() ? key : where + "." + key);
    }
    return o;
  }
  if (py::hasattr(v, "tolist") && !py::isinstance<py::str>(v)) return to_json(v.attr("tolist")(), where);  // numpy
  if (py::isinstance<py::sequence>(v)) {
    nlohmann::json a = nlohmann::json::array();
    for (const py::handle e : v.cast<py::sequence>()) a.push_back(to_json(e, where));
    return a;
  }
  throw ConfigError(where + ": a " + std::string(py::str(py::type::of(v).attr("__name__"))) +
                    " is not a config value (a number, string or list of them)");
}

py::array_t<double> to_numpy(const Eigen::VectorXd& v) {
  py::array_t<double> a(v.size());
  if (v.size()) std::memcpy(a.mutable_data(), v.data(), sizeof(double) * size_t(v.size()));
  return a;
}

py::array_t<double> to_numpy(const Eigen::MatrixXd& m) {
  py::array_t<double> a({m.rows(), m.cols()});
  auto r = a.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index k = 0; k < m.cols(); ++k) r(i, k) = m(i, k);
  return a;
}

py::array_t<double> to_numpy(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  if (!v.empty()) std::memcpy(a.mutable_data(), v.data(), sizeof(double) * v.size());
  return a;
}

Eigen::VectorXd to_vector(const py::handle& x, long n, const std::string& what) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(x);
  } catch (const py::error_already_set&) {
  }
  if (!a || a.ndim() != 1) throw ConfigError(what + ": expected a vector of numbers");
  if (n >= 0 && a.shape(0) != n)
    throw ConfigError(what + ": expected " + std::to_string(n) + " values, got " + std::to_string(a.shape(0)));
  Eigen::VectorXd v(a.shape(0));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    v[i] = a.at(i);
    if (!std::isfinite(v[i])) throw ConfigError(what + "[" + std::to_string(i) + "]: not a finite number");
  }
  return v;
}

}  // namespace stridemap::python
