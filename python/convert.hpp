// Values between the library and Python: JSON documents as Python objects (dict, list, float, int,
// str, bool, None; a non-finite number becomes None, as the command line's JSON writes it, so that a
// report equals json.loads of the command's --json output), Eigen vectors and matrices as numpy
// arrays (copies), and Python values as config values.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace stridemap::python {

namespace py = pybind11;

py::object to_python(const nlohmann::json& j);
nlohmann::json to_json(const py::handle& value, const std::string& where);

py::array_t<double> to_numpy(const Eigen::VectorXd& v);
py::array_t<double> to_numpy(const Eigen::MatrixXd& m);
py::array_t<double> to_numpy(const std::vector<double>& v);
// A finite real vector of length n (n < 0: any length), or ConfigError naming `what`.
Eigen::VectorXd to_vector(const py::handle& x, long n, const std::string& what);

}  // namespace stridemap::python
