// A one-parameter family of maps x -> F(x, p) on R^n with the derivatives continuation needs:
// F_x (n x n) and F_p (n). Continuation, bifurcation detection and branch switching see only this
// interface, so they are tested on maps whose bifurcations are known in closed form (Henon, delayed
// logistic) before they run on walkers.
//
// Concrete families:
//   FunctionMap       F given as C++ callables (derivatives given, or central differences);
//   IteratedMap       F^k = F o ... o F (k times) of another family, by the chain rule: period-k points
//                     are its fixed points;
//   ReturnMapFamily   a stridemap::ReturnMap with one numeric config key as the parameter: F_x exact
//                     (ReturnMap::evaluate(x, true), sensitivities and saltation matrices), F_p by central
//                     differences with h = 1e-6 max(1, |p|).
//
// An evaluation can fail (a walker falls, finds no heel strike, has an invalid impact, the parameter
// leaves its documented range): ok = false with the map's outcome name. The continuation turns that into
// a labelled branch end (fall boundary); it is never an exception.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "stridemap/returnmap/return_map.hpp"

namespace stridemap {

struct ParametricEvaluation {
  bool ok = false;
  std::string outcome;      // "ok", or why F could not be evaluated (walkers: outcome_name(), or
                            // "parameter_out_of_bounds"; generic maps: "not_finite")
  std::string detail;
  Eigen::VectorXd value;    // F(x, p)
  Eigen::MatrixXd F_x;      // dF/dx (only with derivatives)
  Eigen::VectorXd F_p;      // dF/dp (only with derivatives)
  int structural_zeros = 0; // multipliers that vanish for structural reasons (ReturnMap::structural_zero_count)
  std::string structural_explanation;
  double time = std::numeric_limits<double>::quiet_NaN();         // walkers: duration of the map
  double step_length = std::numeric_limits<double>::quiet_NaN();  // walkers: mean step length
  std::vector<double> step_lengths;  // walkers: each step's length in order (a period-2 orbit's two differ)
  std::string events;       // walkers: one letter per step, 'L' hip lock before heel strike, 'H' heel
                            // strike without lock; empty for generic maps
};

class ParametricMap {
 public:
  virtual ~ParametricMap() = default;
  virtual int dim() const = 0;
  virtual std::string parameter_name() const = 0;
  virtual std::vector<std::string> coordinate_names() const;  // default x1 ... xn
  // How many applications of the underlying map one evaluation is (period of its fixed points).
  virtual int iterates() const { return 1; }
  // F(x, p) and, with derivatives, F_x and F_p: evaluate_x then add_parameter_derivative.
  ParametricEvaluation evaluate(const Eigen::VectorXd& x, double p, bool derivatives);
  // F(x, p) and, with state_derivative, F_x; F_p is left empty. The corrector's first iterate starts from
  // F_p extrapolated along the branch and its accepted point keeps the previous iterate's, which saves
  // a walker the two parameter-shifted maps of F_p's differences there (continuation.hpp).
  virtual ParametricEvaluation evaluate_x(const Eigen::VectorXd& x, double p, bool state_derivative) = 0;
  // Sets at.F_p, where `at` is evaluate_x(x, p, ...) (its value is a one-sided difference's centre). On
  // failure at.ok = false with outcome "derivative_failed" and the reason in at.detail.
  virtual void add_parameter_derivative(const Eigen::VectorXd& x, double p, ParametricEvaluation& at) = 0;
  // The family F o F (fixed points: period-2 points of F), for branch switching at period doubling.
  virtual std::unique_ptr<ParametricMap> doubled() const = 0;
};

// F from callables. Missing derivatives (empty std::function) are central differences with
// h = 1e-6 max(1, |.|) (error ~1e-12 |F'''|, fine for Newton, not for 1e-8 bifurcation location).
class FunctionMap final : public ParametricMap {
 public:
  using Value = std::function<Eigen::VectorXd(const Eigen::VectorXd& x, double p)>;
  using JacobianX = std::function<Eigen::MatrixXd(const Eigen::VectorXd& x, double p)>;
  using JacobianP = std::function<Eigen::VectorXd(const Eigen::VectorXd& x, double p)>;
  FunctionMap(int n, std::string parameter, Value f, JacobianX f_x = {}, JacobianP f_p = {});
  int dim() const override { return n_; }
  std::string parameter_name() const override { return parameter_; }
  ParametricEvaluation evaluate_x(const Eigen::VectorXd& x, double p, bool state_derivative) override;
  void add_parameter_derivative(const Eigen::VectorXd& x, double p, ParametricEvaluation& at) override;
  std::unique_ptr<ParametricMap> doubled() const override;

 private:
  int n_;
  std::string parameter_;
  Value f_;
  JacobianX fx_;
  JacobianP fp_;
};

// F^k by the chain rule: (F^k)_x = F_x(x_{k-1}) ... F_x(x_0), (F^k)_p = sum_i [prod_{j>i} F_x(x_j)] F_p(x_i).
// Pitfall: the product of k Jacobians loses relative accuracy in its small eigenvalues (see floquet.hpp).
// The last evaluate_x with derivatives keeps its iterates, which add_parameter_derivative at the same
// (x, p) uses instead of iterating again.
class IteratedMap final : public ParametricMap {
 public:
  IteratedMap(std::shared_ptr<ParametricMap> base, int k);
  int dim() const override { return base_->dim(); }
  std::string parameter_name() const override { return base_->parameter_name(); }
  std::vector<std::string> coordinate_names() const override { return base_->coordinate_names(); }
  int iterates() const override { return k_ * base_->iterates(); }
  ParametricEvaluation evaluate_x(const Eigen::VectorXd& x, double p, bool state_derivative) override;
  void add_parameter_derivative(const Eigen::VectorXd& x, double p, ParametricEvaluation& at) override;
  std::unique_ptr<ParametricMap> doubled() const override;

 private:
  std::shared_ptr<ParametricMap> base_;
  int k_;
  Eigen::VectorXd last_x_;                 // the last evaluate_x with derivatives: its start and parameter,
  double last_p_ = 0.0;                    // and the base's evaluation at each iterate (x_{i+1}, F_x(x_i))
  std::vector<ParametricEvaluation> steps_;
};

// A walker's return map with one numeric config key as the parameter. The key must be a number in the
// config table (ConfigError otherwise, with the nearest key suggested); values outside the key's
// documented range are failed evaluations ("parameter_out_of_bounds"), not exceptions.
// The map is rebuilt (ReturnMap::set_parameter) whenever p changes; the integrator options are kept.
class ReturnMapFamily final : public ParametricMap {
 public:
  ReturnMapFamily(ReturnMap& map, const std::string& key);                  // borrows the map
  ReturnMapFamily(std::unique_ptr<ReturnMap> map, const std::string& key);  // owns it
  int dim() const override { return map_->dim(); }
  std::string parameter_name() const override { return key_; }
  std::vector<std::string> coordinate_names() const override { return map_->coordinate_names(); }
  int iterates() const override { return map_->period(); }
  ParametricEvaluation evaluate_x(const Eigen::VectorXd& x, double p, bool state_derivative) override;
  void add_parameter_derivative(const Eigen::VectorXd& x, double p, ParametricEvaluation& at) override;
  // The same config with section.period doubled (make_return_map), same integrator options.
  std::unique_ptr<ParametricMap> doubled() const override;
  ReturnMap& map() { return *map_; }
  double lower_bound() const { return lo_; }  // the key's documented range
  double upper_bound() const { return hi_; }

 private:
  bool set(double p, std::string* why);
  std::unique_ptr<ReturnMap> owned_;
  ReturnMap* map_;
  std::string key_;
  double lo_, hi_;
};

// Throws ConfigError unless `key` names a continuous numeric config key (used by the adapter and the CLI
// before anything is computed): unknown keys get the nearest known one suggested.
void check_continuation_key(const std::string& key);

}  // namespace stridemap
