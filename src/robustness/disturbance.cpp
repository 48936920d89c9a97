// DisturbanceSpec from the config, seeded random streams, and per-step disturbances of a sample.
#include "stridemap/robustness/disturbance.hpp"

#include <cmath>
#include <stdexcept>

#include "stridemap/scenario/models.hpp"

namespace stridemap {

KeyGroup disturbance_keys() {
  return {
        number_key("disturbance.push.magnitude", "N s", 0.0, 0.0, 1e4,
            "impulse of a push on the pelvis midpoint (biped3d) or the hip (compass_gait); 0: no push"),
        vector_key("disturbance.push.direction", "-", "[1, 0, 0]", -1.0, 1.0,
            "push direction in the step's ground frame (x forward/downhill, y left, z up), normalised; planar: y = 0"),
        integer_key("disturbance.push.step", 0, 0, 1e7, "index of the pushed step (0: the first step walked)"),
        number_key("disturbance.push.phase", "-", 0.5, 0.0, 1.0, "push time as a fraction of the nominal step time"),
        number_key("disturbance.push.nominal_step_time", "s", 0.0, 0.0, 1e4,
            "step time the phase refers to; 0: the mean step time of the limit cycle found from initial.q, initial.qd"),
        number_key("disturbance.height.change", "m", 0.0, -0.5, 0.5,
            "the heel strike ending step disturbance.height.step lands this much higher (step up > 0; "
            "simplest_walker: leg lengths)"),
        integer_key("disturbance.height.step", 0, 0, 1e7, "index of the step that ends on the changed ground height"),
        number_key("disturbance.slope.change", "rad", 0.0, -0.3, 0.3,
            "from step disturbance.slope.step on, the ground slope is ground.slope + this (downhill positive)"),
        integer_key("disturbance.slope.step", 0, 0, 1e7, "first step walked on the changed slope"),
        number_key("disturbance.terrain.height_sd", "m", 0.0, 0.0, 0.5,
            "random terrain: standard deviation of each step's landing height relative to the stance foot"),
        number_key("disturbance.terrain.slope_sd", "rad", 0.0, 0.0, 0.2,
            "random terrain: standard deviation of each step's slope offset from ground.slope"),
        string_key("disturbance.terrain.distribution", "normal", {"normal", "uniform"},
            "distribution of the random terrain (uniform: the same standard deviation)"),
        integer_key("disturbance.terrain.first_step", 0, 0, 1e7, "random terrain from this step on (flat before)"),
        integer_key("disturbance.seed", 1, 0, 9007199254740992.0,
            "seed of every sample's random streams: std::mt19937_64 seeded by a hash of (seed, sample, stream)"),
        vector_key("disturbance.torque.noise_sd", "N m", "[0, 0, 0]", 0.0, 1e6,
            "biped3d torque noise: per step and joint a constant offset, normal with this standard deviation"),
        vector_key("disturbance.sensor.q_sd", "rad", "[0, 0, 0]", 0.0, 1.0,
            "biped3d sensor noise: per step a constant offset of the q1, q2, q3 the controller sees"),
        vector_key("disturbance.sensor.qd_sd", "rad/s", "[0, 0, 0]", 0.0, 10.0,
            "biped3d sensor noise: per step a constant offset of the qd1, qd2, qd3 the controller sees"),
  };
}

namespace {
Eigen::Vector3d vector3(const Config& c, const std::string& key, const Eigen::Vector3d& def) {
  if (!c.has(key)) return def;
  const std::vector<double> v = c.vector(key);
  if (v.size() != 3) throw ConfigError(key + ": expected 3 values, got " + std::to_string(v.size()));
  return Eigen::Vector3d(v[0], v[1], v[2]);
}
}  // namespace

DisturbanceSpec disturbance_spec(const Config& c) {
  DisturbanceSpec d;
  d.model_type = c.string("model.type");
  const ModelInfo& model = model_info(d.model_type);
  const bool spatial = model.has_support_side;  // lateral (y) pushes
  d.push.magnitude = c.number("disturbance.push.magnitude");
  const Eigen::Vector3d dir = vector3(c, "disturbance.push.direction", Eigen::Vector3d::UnitX());
  if (dir.norm() < 1e-12) throw ConfigError("disturbance.push.direction: must not be zero");
  d.push.direction = dir.normalized();
  d.push.step = c.integer("disturbance.push.step");
  d.push.phase = c.number("disturbance.push.phase");
  d.push.nominal_step_time = c.number("disturbance.push.nominal_step_time");
  if (d.push.active() && !model.has_push_model)
    throw ConfigError("disturbance.push.magnitude: " + d.model_type + " has no push model; use " +
                      model_names_where(&ModelInfo::has_push_model));
  if (!spatial && std::abs(d.push.direction[1]) > 1e-12)
    throw ConfigError("disturbance.push.direction: a planar model has no lateral (y) freedom");
  d.height_change = c.number("disturbance.height.change");
  d.height_step = c.integer("disturbance.height.step");
  d.slope_change = c.number("disturbance.slope.change");
  d.slope_step = c.integer("disturbance.slope.step");
  d.terrain_height_sd = c.number("disturbance.terrain.height_sd");
  d.terrain_slope_sd = c.number("disturbance.terrain.slope_sd");
  d.terrain_uniform = c.string("disturbance.terrain.distribution") == "uniform";
  d.terrain_first_step = c.integer("disturbance.terrain.first_step");
  d.seed = static_cast<std::uint64_t>(c.integer("disturbance.seed"));
  d.torque_noise_sd = vector3(c, "disturbance.torque.noise_sd", Eigen::Vector3d::Zero());
  d.q_noise_sd = vector3(c, "disturbance.sensor.q_sd", Eigen::Vector3d::Zero());
  d.qd_noise_sd = vector3(c, "disturbance.sensor.qd_sd", Eigen::Vector3d::Zero());
  if (!model.has_controller && d.controller_noise())
    throw ConfigError("disturbance.torque.noise_sd: controller noise needs the controller of " +
                      model_names_where(&ModelInfo::has_controller) + " (model.type is " + d.model_type + ")");
  return d;
}

double RandomStream::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u1 = uniform();
  while (u1 <= 0.0) u1 = uniform();
  const double u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1)), a = 2.0 * M_PI * u2;
  spare_ = r * std::sin(a);
  has_spare_ = true;
  return r * std::cos(a);
}

double RandomStream::deviate(double sd, bool uniform_distribution) {
  if (uniform_distribution) return std::sqrt(3.0) * sd * (2.0 * uniform() - 1.0);
  return sd * normal();
}

SampleDisturbances::SampleDisturbances(const DisturbanceSpec& spec, std::uint64_t sample)
    : spec_(spec),
      height_(stream_seed(spec.seed, sample, kTerrainHeightStream)),
      slope_(stream_seed(spec.seed, sample, kTerrainSlopeStream)),
      noise_(stream_seed(spec.seed, sample, kControllerNoiseStream)) {
  if (spec.push.active() && spec.push.phase > 0.0 && spec.push.nominal_step_time <= 0.0)
    throw std::logic_error("SampleDisturbances: the push phase needs a nominal step time (resolve it first)");
}

const StepDisturbance& SampleDisturbances::step(long k) {
  if (k != next_) throw std::logic_error("SampleDisturbances: steps must be generated in order");
  ++next_;
  const DisturbanceSpec& s = spec_;
  StepDisturbance d;
  const bool terrain = k >= s.terrain_first_step;
  d.ground_height = (k == s.height_step ? s.height_change : 0.0);
  if (terrain && s.terrain_height_sd > 0.0) d.ground_height += height_.deviate(s.terrain_height_sd, s.terrain_uniform);
  double slope = k >= s.slope_step ? s.slope_change : 0.0;
  if (terrain && s.terrain_slope_sd > 0.0) slope += slope_.deviate(s.terrain_slope_sd, s.terrain_uniform);
  d.slope_offset = slope;
  d.frame_rotation = slope - previous_slope_offset_;
  previous_slope_offset_ = slope;
  if (s.push.active() && k == s.push.step) {
    d.push = true;
    d.push_time = s.push.time();
    d.push_impulse = s.push.magnitude * s.push.direction;
  }
  if (s.controller_noise()) {
    d.controller_noise = true;
    for (int i = 0; i < 3; ++i) {
      d.torque_offset[i] = s.torque_noise_sd[i] > 0.0 ? noise_.deviate(s.torque_noise_sd[i], false) : 0.0;
      d.q_offset[i] = s.q_noise_sd[i] > 0.0 ? noise_.deviate(s.q_noise_sd[i], false) : 0.0;
      d.qd_offset[i] = s.qd_noise_sd[i] > 0.0 ? noise_.deviate(s.qd_noise_sd[i], false) : 0.0;
    }
  }
  current_ = d;
  return current_;
}

}  // namespace stridemap
