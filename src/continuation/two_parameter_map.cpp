// Two-parameter families: callables, and a walker's return map in two config keys.
#include "stridemap/continuation/two_parameter_map.hpp"

#include <cmath>

#include "stridemap/config/config.hpp"
#include "stridemap/continuation/parametric_map.hpp"

namespace stridemap {

namespace {

// Central difference of `f` in parameter k, h = 1e-6 max(1, |p_k|); empty if either side fails.
template <class F>
Eigen::VectorXd parameter_difference(F&& f, const Eigen::Vector2d& p, int k) {
  const double h = 1e-6 * std::max(1.0, std::abs(p[k]));
  Eigen::Vector2d a = p, b = p;
  a[k] += h;
  b[k] -= h;
  Eigen::VectorXd fa, fb;
  if (!f(a, fa) || !f(b, fb)) return {};
  return (fa - fb) / (2.0 * h);
}

}  // namespace

TwoParameterEvaluation TwoParameterMap::evaluate(const Eigen::VectorXd& x, const Eigen::Vector2d& p,
                                                 bool derivatives) {
  TwoParameterEvaluation e = evaluate_x(x, p, derivatives);
  if (derivatives && e.ok) add_parameter_derivatives(x, p, e);
  return e;
}

FunctionMap2::FunctionMap2(int n, std::array<std::string, 2> names, Value f, JacobianX f_x)
    : n_(n), names_(std::move(names)), f_(std::move(f)), fx_(std::move(f_x)) {}

TwoParameterEvaluation FunctionMap2::evaluate_x(const Eigen::VectorXd& x, const Eigen::Vector2d& p,
                                                bool state_derivative) {
  TwoParameterEvaluation out;
  out.value = f_(x, p);
  if (!out.value.allFinite()) {
    out.outcome = "not_finite";
    return out;
  }
  out.ok = true;
  out.outcome = "ok";
  if (!state_derivative) return out;
  if (fx_) {
    out.F_x = fx_(x, p);
  } else {
    out.F_x.resize(n_, n_);
    for (int j = 0; j < n_; ++j) {
      const double h = 1e-6 * std::max(1.0, std::abs(x[j]));
      Eigen::VectorXd a = x, b = x;
      a[j] += h;
      b[j] -= h;
      out.F_x.col(j) = (f_(a, p) - f_(b, p)) / (2.0 * h);
    }
  }
  return out;
}

void FunctionMap2::add_parameter_derivatives(const Eigen::VectorXd& x, const Eigen::Vector2d& p,
                                             TwoParameterEvaluation& at) {
  at.F_p.resize(n_, 2);
  for (int k = 0; k < 2; ++k) {
    const Eigen::VectorXd d = parameter_difference(
        [&](const Eigen::Vector2d& q, Eigen::VectorXd& v) {
          v = f_(x, q);
          return v.allFinite();
        },
        p, k);
    if (d.size() == 0) {  // F not finite on a side: no column to assign
      at.ok = false;
      at.outcome = "not_finite";
      at.detail = "F(x, p) is not finite next to " + names_[k] + " = " + std::to_string(p[k]);
      return;
    }
    at.F_p.col(k) = d;
  }
}

ReturnMapFamily2::ReturnMapFamily2(std::unique_ptr<ReturnMap> map, const std::array<std::string, 2>& keys)
    : map_(std::move(map)), first_(*map_, keys[0]), keys_(keys) {
  if (keys[0] == keys[1]) throw ConfigError("--params: " + keys[0] + " twice; a curve needs two keys");
  for (int k = 0; k < 2; ++k) {
    check_continuation_key(keys[k]);
    const ParamSpec* s = find_parameter(keys[k]);
    lo_[k] = s->min;
    hi_[k] = s->max;
  }
}

bool ReturnMapFamily2::set(const Eigen::Vector2d& p, std::string* why) {
  for (int k = 0; k < 2; ++k)
    if (!(p[k] >= lo_[k] && p[k] <= hi_[k])) {
      if (why) *why = keys_[k] + " = " + std::to_string(p[k]) + " is outside its range";
      return false;
    }
  for (int k = 0; k < 2; ++k)
    if (map_->parameter(keys_[k]) != p[k]) map_->set_parameter(keys_[k], p[k]);
  return true;
}

// The first key through ReturnMapFamily (value, exact F_x, F_p1, failures labelled), the second key's
// derivative by the same central difference.
TwoParameterEvaluation ReturnMapFamily2::evaluate_x(const Eigen::VectorXd& x, const Eigen::Vector2d& p,
                                                    bool state_derivative) {
  TwoParameterEvaluation out;
  std::string why;
  if (!set(p, &why)) {
    out.outcome = "parameter_out_of_bounds";
    out.detail = why;
    return out;
  }
  ParametricEvaluation e = first_.evaluate_x(x, p[0], state_derivative);
  out.ok = e.ok;
  out.outcome = e.outcome;
  out.detail = e.detail;
  out.value = std::move(e.value);
  out.structural_zeros = e.structural_zeros;
  if (out.ok && state_derivative) out.F_x = std::move(e.F_x);
  return out;
}

void ReturnMapFamily2::add_parameter_derivatives(const Eigen::VectorXd& x, const Eigen::Vector2d& p,
                                                 TwoParameterEvaluation& at) {
  set(p, nullptr);  // where evaluate_x left it (then a no-op)
  ParametricEvaluation e;
  e.ok = true;
  e.value = at.value;  // the centre of a one-sided difference
  first_.add_parameter_derivative(x, p[0], e);
  if (!e.ok) {
    at.ok = false;
    at.outcome = e.outcome;
    at.detail = e.detail;
    return;
  }
  at.F_p.resize(dim(), 2);
  at.F_p.col(0) = e.F_p;
  const Eigen::VectorXd d = parameter_difference(
      [&](const Eigen::Vector2d& q, Eigen::VectorXd& v) {
        if (!set(q, nullptr)) return false;
        const MapEvaluation m = map_->evaluate(x, false);
        v = m.x_next;
        return m.ok;
      },
      p, 1);
  set(p, nullptr);
  if (d.size() == 0) {
    at.ok = false;
    at.outcome = "parameter_derivative_failed";
    at.detail = "the map cannot be evaluated on both sides of " + keys_[1] + " = " + std::to_string(p[1]);
    return;
  }
  at.F_p.col(1) = d;
}

}  // namespace stridemap
