// Eigen values as JSON: a vector as a list, a matrix as row-major nested lists (model/impact reports).
#pragma once

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

namespace stridemap {

template <class M>
nlohmann::json matrix_json(const Eigen::MatrixBase<M>& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json r = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) r.push_back(double(m(i, j)));
    rows.push_back(r);
  }
  return rows;
}

template <class V>
nlohmann::json vector_json(const Eigen::MatrixBase<V>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(double(v[i]));
  return a;
}

}  // namespace stridemap
