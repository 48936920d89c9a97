// A two-parameter family of maps x -> F(x, p), p = (p1, p2), with F_x exact where the family has it and
// F_p by central differences: what curves of codimension-one bifurcations (bifurcation_curve.hpp) and
// normal forms (normal_forms.hpp) are computed on.
//
// Concrete families:
//   FunctionMap2        F as C++ callables (test maps with closed forms: Henon, normal forms);
//   ReturnMapFamily2    a walker's return map with two numeric config keys as the parameters (F_x from
//                       the map's exact Jacobian: sensitivities and saltation matrices).
// An evaluation can fail (a fall, a parameter outside its key's range): ok = false with the outcome name,
// never an exception; the curve ends there with that label.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <functional>
#include <memory>
#include <string>

#include "stridemap/continuation/parametric_map.hpp"
#include "stridemap/returnmap/return_map.hpp"

namespace stridemap {

struct TwoParameterEvaluation {
  bool ok = false;
  std::string outcome;   // "ok", or why F could not be evaluated
  std::string detail;
  Eigen::VectorXd value;  // F(x, p)
  Eigen::MatrixXd F_x;    // n x n (with derivatives)
  Eigen::MatrixXd F_p;    // n x 2 (with derivatives)
  int structural_zeros = 0;
};

class TwoParameterMap {
 public:
  virtual ~TwoParameterMap() = default;
  virtual int dim() const = 0;
  virtual std::array<std::string, 2> parameter_names() const = 0;
  // F(x, p) and, with derivatives, F_x and F_p: evaluate_x then add_parameter_derivatives.
  TwoParameterEvaluation evaluate(const Eigen::VectorXd& x, const Eigen::Vector2d& p, bool derivatives);
  // F(x, p) and, with state_derivative, F_x; F_p is left empty. The curves' second derivatives (exact
  // Jacobians at shifted points) and the normal forms use F_x alone, and a walker's F_p is four more maps.
  virtual TwoParameterEvaluation evaluate_x(const Eigen::VectorXd& x, const Eigen::Vector2d& p,
                                            bool state_derivative) = 0;
  // Sets at.F_p (n x 2), where `at` is evaluate_x(x, p, ...); on failure at.ok = false with the reason.
  virtual void add_parameter_derivatives(const Eigen::VectorXd& x, const Eigen::Vector2d& p,
                                         TwoParameterEvaluation& at) = 0;
};

// F from callables; a missing F_x is central differences with h = 1e-6 max(1, |x_j|). F_p is always
// central differences with h = 1e-6 max(1, |p_k|).
class FunctionMap2 final : public TwoParameterMap {
 public:
  using Value = std::function<Eigen::VectorXd(const Eigen::VectorXd& x, const Eigen::Vector2d& p)>;
  using JacobianX = std::function<Eigen::MatrixXd(const Eigen::VectorXd& x, const Eigen::Vector2d& p)>;
  FunctionMap2(int n, std::array<std::string, 2> names, Value f, JacobianX f_x = {});
  int dim() const override { return n_; }
  std::array<std::string, 2> parameter_names() const override { return names_; }
  TwoParameterEvaluation evaluate_x(const Eigen::VectorXd& x, const Eigen::Vector2d& p, bool state_derivative) override;
  void add_parameter_derivatives(const Eigen::VectorXd& x, const Eigen::Vector2d& p, TwoParameterEvaluation& at) override;

 private:
  int n_;
  std::array<std::string, 2> names_;
  Value f_;
  JacobianX fx_;
};

// A walker's return map in two config keys (each checked by check_continuation_key). Values outside a
// key's documented range are failed evaluations ("parameter_out_of_bounds").
class ReturnMapFamily2 final : public TwoParameterMap {
 public:
  ReturnMapFamily2(std::unique_ptr<ReturnMap> map, const std::array<std::string, 2>& keys);
  int dim() const override { return map_->dim(); }
  std::array<std::string, 2> parameter_names() const override { return keys_; }
  TwoParameterEvaluation evaluate_x(const Eigen::VectorXd& x, const Eigen::Vector2d& p, bool state_derivative) override;
  void add_parameter_derivatives(const Eigen::VectorXd& x, const Eigen::Vector2d& p, TwoParameterEvaluation& at) override;
  ReturnMap& map() { return *map_; }

 private:
  bool set(const Eigen::Vector2d& p, std::string* why);
  std::unique_ptr<ReturnMap> map_;
  ReturnMapFamily first_;  // the map in keys[0] (borrowed)
  std::array<std::string, 2> keys_;
  Eigen::Vector2d lo_, hi_;
};

}  // namespace stridemap
