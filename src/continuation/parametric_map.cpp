// Parametric map families (see the header).
#include "stridemap/continuation/parametric_map.hpp"

#include <cmath>

namespace stridemap {

std::vector<std::string> ParametricMap::coordinate_names() const {
  std::vector<std::string> names;
  for (int i = 0; i < dim(); ++i) names.push_back("x" + std::to_string(i + 1));
  return names;
}

ParametricEvaluation ParametricMap::evaluate(const Eigen::VectorXd& x, double p, bool derivatives) {
  ParametricEvaluation ev = evaluate_x(x, p, derivatives);
  if (derivatives && ev.ok) add_parameter_derivative(x, p, ev);
  return ev;
}

// ---------------------------------------------------------------------------------------------------
FunctionMap::FunctionMap(int n, std::string parameter, Value f, JacobianX f_x, JacobianP f_p)
    : n_(n), parameter_(std::move(parameter)), f_(std::move(f)), fx_(std::move(f_x)), fp_(std::move(f_p)) {}

ParametricEvaluation FunctionMap::evaluate_x(const Eigen::VectorXd& x, double p, bool state_derivative) {
  ParametricEvaluation ev;
  ev.value = f_(x, p);
  if (state_derivative) {
    if (fx_) {
      ev.F_x = fx_(x, p);
    } else {
      ev.F_x.resize(n_, n_);
      for (int j = 0; j < n_; ++j) {
        const double h = 1e-6 * std::max(1.0, std::abs(x[j]));
        Eigen::VectorXd xp = x, xm = x;
        xp[j] += h;
        xm[j] -= h;
        ev.F_x.col(j) = (f_(xp, p) - f_(xm, p)) / (2.0 * h);
      }
    }
  }
  ev.ok = ev.value.allFinite() && (!state_derivative || ev.F_x.allFinite());
  ev.outcome = ev.ok ? "ok" : "not_finite";
  if (!ev.ok) ev.detail = "F(x, p) or its derivatives are not finite";
  return ev;
}

void FunctionMap::add_parameter_derivative(const Eigen::VectorXd& x, double p, ParametricEvaluation& at) {
  if (fp_) {
    at.F_p = fp_(x, p);
  } else {
    const double h = 1e-6 * std::max(1.0, std::abs(p));
    at.F_p = (f_(x, p + h) - f_(x, p - h)) / (2.0 * h);
  }
  if (!at.F_p.allFinite()) {
    at.ok = false;
    at.outcome = "not_finite";
    at.detail = "F(x, p) or its derivatives are not finite";
  }
}

std::unique_ptr<ParametricMap> FunctionMap::doubled() const {
  return std::make_unique<IteratedMap>(std::make_shared<FunctionMap>(*this), 2);
}

// ---------------------------------------------------------------------------------------------------
IteratedMap::IteratedMap(std::shared_ptr<ParametricMap> base, int k) : base_(std::move(base)), k_(k) {
  if (k_ < 1) throw std::invalid_argument("IteratedMap: k must be at least 1");
}

ParametricEvaluation IteratedMap::evaluate_x(const Eigen::VectorXd& x0, double p, bool state_derivative) {
  ParametricEvaluation out;
  const int n = dim();
  Eigen::VectorXd x = x0;
  if (state_derivative) {
    out.F_x = Eigen::MatrixXd::Identity(n, n);
    last_x_.resize(0);
    steps_.clear();
  }
  double time = 0.0, length = 0.0;
  int steps = 0;
  for (int i = 0; i < k_; ++i) {
    ParametricEvaluation e = base_->evaluate_x(x, p, state_derivative);
    if (!e.ok) {
      e.detail = "iterate " + std::to_string(i + 1) + " of " + std::to_string(k_) + ": " + e.detail;
      e.value.resize(0);
      return e;
    }
    if (state_derivative) out.F_x = e.F_x * out.F_x;  // chain rule, Eq. in the header
    out.events += e.events;
    out.structural_zeros = std::max(out.structural_zeros, e.structural_zeros);
    out.structural_explanation = e.structural_explanation;
    time += e.time;
    length += e.step_length;
    out.step_lengths.insert(out.step_lengths.end(), e.step_lengths.begin(), e.step_lengths.end());
    ++steps;
    x = e.value;
    if (state_derivative) steps_.push_back(std::move(e));
  }
  if (state_derivative) {
    last_x_ = x0;
    last_p_ = p;
  }
  out.ok = true;
  out.outcome = "ok";
  out.value = x;
  out.time = time;
  out.step_length = length / steps;
  return out;
}

void IteratedMap::add_parameter_derivative(const Eigen::VectorXd& x0, double p, ParametricEvaluation& at) {
  if (!(last_x_.size() == x0.size() && last_x_ == x0 && last_p_ == p)) {
    const ParametricEvaluation again = evaluate_x(x0, p, true);
    if (!again.ok) {
      at.ok = false;
      at.outcome = again.outcome;
      at.detail = again.detail;
      return;
    }
  }
  at.F_p = Eigen::VectorXd::Zero(dim());
  for (int i = 0; i < k_; ++i) {
    ParametricEvaluation& e = steps_[static_cast<size_t>(i)];
    base_->add_parameter_derivative(i == 0 ? last_x_ : steps_[static_cast<size_t>(i - 1)].value, p, e);
    if (!e.ok) {
      last_x_.resize(0);  // e no longer holds its iterate's evaluation
      at.ok = false;
      at.outcome = e.outcome;
      at.detail = "iterate " + std::to_string(i + 1) + " of " + std::to_string(k_) + ": " + e.detail;
      return;
    }
    at.F_p = e.F_x * at.F_p + e.F_p;  // chain rule, Eq. in the header
  }
}

std::unique_ptr<ParametricMap> IteratedMap::doubled() const { return std::make_unique<IteratedMap>(base_, 2 * k_); }

// ---------------------------------------------------------------------------------------------------
void check_continuation_key(const std::string& key) {
  const ParamSpec* s = find_parameter(key);
  if (!s) throw ConfigError("unknown config key '" + key + "' (did you mean '" + nearest_parameter(key) + "'?)");
  if (s->type != ParamType::kNumber) {
    const char* what = s->type == ParamType::kInteger  ? "an integer"
                       : s->type == ParamType::kString ? "a string"
                       : s->type == ParamType::kVector ? "a vector"
                                                       : "a list of strings";
    throw ConfigError(key + ": cannot be continued, it is " + std::string(what) +
                      " key; continuation needs a real-valued (number) key");
  }
}

ReturnMapFamily::ReturnMapFamily(ReturnMap& map, const std::string& key) : map_(&map), key_(key) {
  check_continuation_key(key);
  const ParamSpec* s = find_parameter(key);
  lo_ = s->min;
  hi_ = s->max;
}

ReturnMapFamily::ReturnMapFamily(std::unique_ptr<ReturnMap> map, const std::string& key)
    : ReturnMapFamily(*map, key) {
  owned_ = std::move(map);
}

bool ReturnMapFamily::set(double p, std::string* why) {
  if (!(p >= lo_ && p <= hi_)) {
    if (why) *why = key_ + " = " + std::to_string(p) + " is outside its range [" + std::to_string(lo_) + ", " +
                    std::to_string(hi_) + "]";
    return false;
  }
  if (map_->parameter(key_) != p) map_->set_parameter(key_, p);
  return true;
}

ParametricEvaluation ReturnMapFamily::evaluate_x(const Eigen::VectorXd& x, double p, bool state_derivative) {
  ParametricEvaluation out;
  std::string why;
  if (!set(p, &why)) {
    out.outcome = "parameter_out_of_bounds";
    out.detail = why;
    return out;
  }
  const MapEvaluation ev = map_->evaluate(x, state_derivative);
  if (!ev.ok) {
    out.outcome = outcome_name(ev.outcome);
    out.detail = ev.detail;
    return out;
  }
  out.ok = true;
  out.outcome = "ok";
  out.value = ev.x_next;
  out.time = ev.time;
  out.step_length = ev.steps.empty() ? 0.0 : ev.length / static_cast<double>(ev.steps.size());
  for (const StepSummary& s : ev.steps) {
    out.events += s.lock_time >= 0.0 ? 'L' : 'H';
    out.step_lengths.push_back(s.step_length);
  }
  out.structural_zeros = map_->structural_zero_count(ev);
  out.structural_explanation = map_->structural_zero_explanation(ev);
  if (state_derivative) out.F_x = ev.jacobian;
  return out;
}

// F_p by central differences, h = 1e-6 max(1, |p|); one-sided where a side cannot be evaluated (a bound
// of the key, or the map failing on one side of a fall boundary).
void ReturnMapFamily::add_parameter_derivative(const Eigen::VectorXd& x, double p, ParametricEvaluation& at) {
  const double h = 1e-6 * std::max(1.0, std::abs(p));
  Eigen::VectorXd plus, minus;
  if (set(p + h, nullptr)) {
    const MapEvaluation e = map_->evaluate(x, false);
    if (e.ok) plus = e.x_next;
  }
  if (set(p - h, nullptr)) {
    const MapEvaluation e = map_->evaluate(x, false);
    if (e.ok) minus = e.x_next;
  }
  set(p, nullptr);
  if (plus.size() && minus.size()) {
    at.F_p = (plus - minus) / (2.0 * h);
  } else if (plus.size()) {
    at.F_p = (plus - at.value) / h;
  } else if (minus.size()) {
    at.F_p = (at.value - minus) / h;
  } else {
    at = ParametricEvaluation{};
    at.outcome = "derivative_failed";
    at.detail = "dF/d" + key_ + ": the map fails on both sides of " + key_ + " = " + std::to_string(p);
  }
}

std::unique_ptr<ParametricMap> ReturnMapFamily::doubled() const {
  Config c = map_->config();
  c.set_value("section.period", static_cast<double>(2 * map_->period()));
  std::unique_ptr<ReturnMap> m = make_return_map(c);
  m->set_integrator(map_->integrator());
  return std::make_unique<ReturnMapFamily>(std::move(m), key_);
}

}  // namespace stridemap
