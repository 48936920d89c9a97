// The config section `disturbance` as data (DisturbanceSpec), the random streams of a sample, and the
// per-step disturbances of one sample's walk (SampleDisturbances -> hybrid/disturbance.hpp).
//
// Determinism: every sample owns its random streams, one per kind of disturbance (terrain heights,
// terrain slopes, controller noise), each a std::mt19937_64 seeded by a hash (splitmix64) of
// (disturbance.seed, sample index, stream). Normal deviates come from our own Box-Muller on 53-bit
// uniforms, not from std::normal_distribution (whose algorithm the standard leaves open). A sample's
// disturbances therefore depend on its index alone: results are bit-identical whatever the number of
// threads or processes and whichever worker ran the sample. Turning one kind on or off does not
// change the draws of another.
//
// Model-independent persistent differences (plant masses and lengths, torque limits) are not here:
// they change the system itself and are applied by build_scenario (scenario/scenario.cpp).
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <random>
#include <string>

#include "stridemap/config/config.hpp"
#include "stridemap/hybrid/disturbance.hpp"
#include "stridemap/config/keys.hpp"
#include "stridemap/parallel/seeds.hpp"

namespace stridemap {

// The disturbance.* keys read here (push, height, slope, terrain, seed, controller noise).
KeyGroup disturbance_keys();

struct PushSpec {
  double magnitude = 0.0;                              // [N s]
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // unit vector, ground frame
  long step = 0;                                       // index of the pushed step
  double phase = 0.5;                                  // fraction of the nominal step time
  double nominal_step_time = 0.0;                      // [s]; 0: to be resolved from the limit cycle
  bool active() const { return magnitude > 0.0; }
  double time() const { return phase * nominal_step_time; }
};

struct DisturbanceSpec {
  std::string model_type;
  PushSpec push;
  double height_change = 0.0;  // landing height of step height_step [m]
  long height_step = 0;
  double slope_change = 0.0;   // slope offset from step slope_step on [rad]
  long slope_step = 0;
  double terrain_height_sd = 0.0, terrain_slope_sd = 0.0;
  bool terrain_uniform = false;
  long terrain_first_step = 0;
  std::uint64_t seed = 1;
  Eigen::Vector3d torque_noise_sd = Eigen::Vector3d::Zero();  // biped3d
  Eigen::Vector3d q_noise_sd = Eigen::Vector3d::Zero(), qd_noise_sd = Eigen::Vector3d::Zero();

  bool random() const { return terrain_height_sd > 0.0 || terrain_slope_sd > 0.0 || controller_noise(); }
  bool controller_noise() const {
    return torque_noise_sd.maxCoeff() > 0.0 || q_noise_sd.maxCoeff() > 0.0 || qd_noise_sd.maxCoeff() > 0.0;
  }
  bool any() const { return push.active() || height_change != 0.0 || slope_change != 0.0 || random(); }
};

// Reads and checks the section (ConfigError naming the key: pushes on the simplest walker, lateral
// pushes on planar models, a zero direction, controller noise on passive models).
DisturbanceSpec disturbance_spec(const Config& config);

// The seed hash, splitmix64 of (seed, sample, stream): stream_seed in parallel/seeds.hpp.

// One random stream: uniform on [0, 1) from the top 53 bits, normal by Box-Muller (both deviates used).
class RandomStream {
 public:
  RandomStream() = default;
  explicit RandomStream(std::uint64_t s) : g_(s) {}
  double uniform() { return double(g_() >> 11) * 0x1.0p-53; }
  double normal();
  // Standard deviation sd: normal, or uniform on [-sqrt(3) sd, sqrt(3) sd].
  double deviate(double sd, bool uniform_distribution);

 private:
  std::mt19937_64 g_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

enum StreamKind : std::uint64_t { kTerrainHeightStream = 1, kTerrainSlopeStream = 2, kControllerNoiseStream = 3 };

// The per-step disturbances of one sample, generated in step order (step(k) for k = 0, 1, 2, ...).
class SampleDisturbances {
 public:
  SampleDisturbances(const DisturbanceSpec& spec, std::uint64_t sample);
  // The disturbance of step k; k must be the previous call's k + 1 (starting at 0).
  const StepDisturbance& step(long k);
  const DisturbanceSpec& spec() const { return spec_; }

 private:
  DisturbanceSpec spec_;
  RandomStream height_, slope_, noise_;
  long next_ = 0;
  double previous_slope_offset_ = 0.0;
  StepDisturbance current_;
};

}  // namespace stridemap
