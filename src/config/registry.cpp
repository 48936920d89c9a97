// The table of every configuration key: units, default, bounds and meaning. docs/config.md is
// generated from it (`stridemap keys --markdown`).
#include <algorithm>
#include <sstream>

#include "stridemap/config/config.hpp"

namespace stridemap {

namespace {
ParamSpec num(std::string key, std::string units, double def, double lo, double hi, std::string doc) {
  std::ostringstream d;
  d << def;
  return ParamSpec{std::move(key), ParamType::kNumber, std::move(units), d.str(), lo, hi, {}, std::move(doc)};
}
ParamSpec integer(std::string key, double def, double lo, double hi, std::string doc) {
  std::ostringstream d;
  d << def;
  return ParamSpec{std::move(key), ParamType::kInteger, "-", d.str(), lo, hi, {}, std::move(doc)};
}
ParamSpec str(std::string key, std::string def, std::vector<std::string> choices, std::string doc) {
  return ParamSpec{std::move(key), ParamType::kString, "-", std::move(def), 0, 0, std::move(choices), std::move(doc)};
}
ParamSpec vec(std::string key, std::string units, std::string def, double lo, double hi, std::string doc) {
  ParamSpec p{std::move(key), ParamType::kVector, std::move(units), std::move(def), lo, hi, {}, std::move(doc)};
  return p;
}
}  // namespace

const std::vector<ParamSpec>& parameter_table() {
  static const std::vector<ParamSpec> table = [] {
    std::vector<ParamSpec> t = {
        str("model.type", "biped3d", {"biped3d", "compass_gait", "simplest_walker"},
            "walking model: the paper's 3D biped, the planar compass gait, or Garcia's simplest walker"),
        num("model.m1", "kg", 5.0, 1e-6, 1e4, "biped3d: stance-leg point mass at the leg midpoint (Table I)"),
        num("model.m2", "kg", 10.0, 1e-6, 1e4, "biped3d: pelvis point mass at the pelvis midpoint (Table I)"),
        num("model.m3", "kg", 5.0, 1e-6, 1e4, "biped3d: swing-leg point mass at the leg midpoint (Table I)"),
        num("model.l1", "m", 1.0, 1e-3, 100, "biped3d: stance-leg length (Table I)"),
        num("model.l2", "m", 0.3, 1e-3, 100, "biped3d: pelvis length (Table I)"),
        num("model.l3", "m", 1.0, 1e-3, 100,
            "biped3d: swing-leg length (Table I); heel strike on flat ground needs l3 = l1 for the mirror"),
        num("model.g", "m/s^2", 9.81, 1e-6, 1e3, "gravitational acceleration (biped3d, compass_gait)"),
        num("model.leg_mass", "kg", 5.0, 1e-6, 1e4, "compass_gait: leg point mass m"),
        num("model.hip_mass", "kg", 10.0, 0.0, 1e4, "compass_gait: hip point mass m_h"),
        num("model.a", "m", 0.5, 0.0, 100, "compass_gait: distance from the foot to the leg mass"),
        num("model.b", "m", 0.5, 0.0, 100, "compass_gait: distance from the leg mass to the hip"),
        num("ground.slope", "rad", 0.0, -0.5, 0.5,
            "ground slope, downhill positive; the paper's controlled gaits walk on level ground (0)"),
        ParamSpec{"control.terms", ParamType::kStringList, "-", "[]", 0, 0,
                  {"decoupling", "gravity", "energy_feedback", "hip_lock", "spline_roll", "empirical_roll", "lc"},
                  "biped3d control terms; 'lc' = decoupling + gravity + energy_feedback + hip_lock (Eq. 30)"},
        num("control.energy_feedback.zeta", "1/s", 10.0, 0.0, 1e4, "energy feedback gain zeta, Eq. (13)"),
        num("control.energy_feedback.mu", "-", -1.0, -100, 100, "torque ratio tau2 = mu tau3, Eq. (16)"),
        num("control.energy_feedback.virtual_slope", "rad", 0.02, -0.5, 0.5, "virtual slope phi of Eqs. (10)-(17)"),
        num("control.energy_feedback.E0", "J", 0.0, -1e6, 1e6,
            "desired pitch-plane energy at r_Cx = 0, Eq. (12); potential measured from the stance foot"),
        num("control.energy_feedback.eps", "rad/s", 0.01, 1e-9, 10,
            "regularisation of the Eq. (17) denominator: num/den -> num den/(den^2+eps^2)"),
        num("control.spline_roll.q1_start", "rad", 0.0, -1, 1, "roll reference at t = 0 (Eq. 26, right support)"),
        num("control.spline_roll.qd1_start", "rad/s", -0.51, -10, 10, "roll reference rate at t = 0"),
        num("control.spline_roll.q1_end", "rad", 0.0, -1, 1, "roll reference at t = t_f"),
        num("control.spline_roll.qd1_end", "rad/s", 0.63, -10, 10, "roll reference rate at t = t_f"),
        num("control.spline_roll.duration", "s", 0.725, 1e-3, 100, "t_f, the spline's duration"),
        num("control.spline_roll.kp_rate", "N m/(rad s)", 1000.0, 0.0, 1e7, "k_p(t) = kp_rate t, Eq. (27)"),
        num("control.spline_roll.kd_rate", "N m s/(rad s)", 1000.0, 0.0, 1e7, "k_d(t) = kd_rate t, Eq. (27)"),
        num("control.empirical_roll.k", "N m/J", 3000.0, 0.0, 1e8, "gain k of Eq. (29)"),
        num("control.empirical_roll.sign", "-", 1.0, -1.0, 1.0, "torque sign for right support (+1 or -1)"),
        vec("control.empirical_roll.coefficients", "J", "Eq. (28), ascending powers", -1e9, 1e9,
            "the 7 coefficients of E_{d-f}(r_Cx), constant term first"),
        vec("initial.q", "rad", "model-dependent", -10, 10,
            "initial joint angles just after a heel strike (biped3d: 3, planar: 2 values)"),
        vec("initial.qd", "rad/s", "model-dependent", -1e3, 1e3, "initial joint rates (same length as initial.q)"),
        str("initial.side", "right", {"right", "left"}, "biped3d support side of the first step"),
        integer("simulate.steps", 20, 1, 1e7, "number of steps for `simulate`"),
        num("simulate.sample_dt", "s", 0.005, 1e-6, 10, "trajectory sampling interval (model time units)"),
        str("integrator.method", "adams_inline", {"adams_inline", "adams", "bdf", "erk"},
            "CVODE's Adams method on fixed-size arrays (adams_inline, the default: 3.5x faster than CVODES Adams on the stride map, the same steps), CVODES Adams or BDF, or ARKODE explicit Runge-Kutta (Fehlberg 8(7)); Jacobians always use CVODES"),
        num("integrator.rtol", "-", 1e-10, 1e-14, 1e-2, "relative tolerance"),
        num("integrator.atol", "-", 1e-10, 1e-16, 1e-2, "absolute tolerance"),
        integer("integrator.max_steps", 200000, 10, 1e9, "integrator step limit per mode"),
        num("falls.min_hip_height", "m", 0.5, 0.0, 100, "a hip below this height is a fall (planar: leg lengths)"),
        num("falls.max_roll", "rad", 0.6, 1e-3, 1.6, "biped3d: |q1| beyond this is a sideways fall"),
        num("falls.max_step_time", "s", 3.0, 1e-3, 1e4,
            "no heel strike within this step time is a fall (simplest_walker: dimensionless, default 20)"),
        str("section.map", "auto", {"auto", "step", "stride"},
            "return map: step (step map composed with the mirror) or stride (two steps); auto: step for "
            "planar models, stride for biped3d"),
        integer("section.period", 1, 1, 64, "k of the k-fold map (period-k gaits)"),
        // disturbances (hybrid/disturbance.hpp, robustness/disturbance.hpp): all off by default
        num("disturbance.push.magnitude", "N s", 0.0, 0.0, 1e4,
            "impulse of a push on the pelvis midpoint (biped3d) or the hip (compass_gait); 0: no push"),
        vec("disturbance.push.direction", "-", "[1, 0, 0]", -1.0, 1.0,
            "push direction in the step's ground frame (x forward/downhill, y left, z up), normalised; planar: y = 0"),
        integer("disturbance.push.step", 0, 0, 1e7, "index of the pushed step (0: the first step walked)"),
        num("disturbance.push.phase", "-", 0.5, 0.0, 1.0, "push time as a fraction of the nominal step time"),
        num("disturbance.push.nominal_step_time", "s", 0.0, 0.0, 1e4,
            "step time the phase refers to; 0: the mean step time of the limit cycle found from initial.q, initial.qd"),
        num("disturbance.height.change", "m", 0.0, -0.5, 0.5,
            "the heel strike ending step disturbance.height.step lands this much higher (step up > 0; "
            "simplest_walker: leg lengths)"),
        integer("disturbance.height.step", 0, 0, 1e7, "index of the step that ends on the changed ground height"),
        num("disturbance.slope.change", "rad", 0.0, -0.3, 0.3,
            "from step disturbance.slope.step on, the ground slope is ground.slope + this (downhill positive)"),
        integer("disturbance.slope.step", 0, 0, 1e7, "first step walked on the changed slope"),
        num("disturbance.terrain.height_sd", "m", 0.0, 0.0, 0.5,
            "random terrain: standard deviation of each step's landing height relative to the stance foot"),
        num("disturbance.terrain.slope_sd", "rad", 0.0, 0.0, 0.2,
            "random terrain: standard deviation of each step's slope offset from ground.slope"),
        str("disturbance.terrain.distribution", "normal", {"normal", "uniform"},
            "distribution of the random terrain (uniform: the same standard deviation)"),
        integer("disturbance.terrain.first_step", 0, 0, 1e7, "random terrain from this step on (flat before)"),
        integer("disturbance.seed", 1, 0, 9007199254740992.0,
            "seed of every sample's random streams: std::mt19937_64 seeded by a hash of (seed, sample, stream)"),
        vec("disturbance.plant.mass_scale", "-", "[1, 1, 1]", 0.01, 100,
            "biped3d model mismatch: plant masses m1, m2, m3 as multiples of model.m*; the controller keeps model.m*"),
        vec("disturbance.plant.length_scale", "-", "[1, 1, 1]", 0.01, 100,
            "biped3d model mismatch: plant lengths l1, l2, l3 as multiples of model.l* (l1 and l3 alike)"),
        vec("disturbance.torque.limit", "N m", "none", 0.0, 1e7,
            "biped3d actuator saturation: |tau| limits of ankle roll, ankle pitch, hip (a locked hip is not limited)"),
        vec("disturbance.torque.noise_sd", "N m", "[0, 0, 0]", 0.0, 1e6,
            "biped3d torque noise: per step and joint a constant offset, normal with this standard deviation"),
        vec("disturbance.sensor.q_sd", "rad", "[0, 0, 0]", 0.0, 1.0,
            "biped3d sensor noise: per step a constant offset of the q1, q2, q3 the controller sees"),
        vec("disturbance.sensor.qd_sd", "rad/s", "[0, 0, 0]", 0.0, 10.0,
            "biped3d sensor noise: per step a constant offset of the qd1, qd2, qd3 the controller sees"),
        // robustness measures (`stridemap robustness`, robustness/measures.hpp)
        integer("robustness.steps", 20, 1, 1e7,
            "steps a walk must complete to survive (survival, recovery, push_map, push_limit, basin)"),
        integer("robustness.samples", 1, 1, 1e8, "survival, recovery: number of samples, each with its own random streams"),
        str("robustness.start", "cycle", {"cycle", "initial"},
            "walks start on the limit cycle found from initial.q, initial.qd, or at that initial state itself"),
        vec("robustness.phases", "-", "[0.1, 0.3, 0.5, 0.7, 0.9]", 0.0, 0.99,
            "push phases (fractions of the nominal step time) of push_limit and push_map"),
        ParamSpec{"robustness.directions", ParamType::kStringList, "-", "[forward, backward, left, right]", 0, 0,
                  {"forward", "backward", "left", "right", "up", "down", "configured"},
                  "push_limit directions; configured: disturbance.push.direction; planar models: no left, right"},
        num("robustness.push_limit.start", "N s", 1.0, 1e-9, 1e5, "push_limit: first push tried, doubled until a fall"),
        num("robustness.push_limit.max", "N s", 1000.0, 1e-9, 1e6, "push_limit: largest push tried"),
        num("robustness.push_limit.rtol", "-", 0.002, 1e-9, 0.5,
            "push_limit: bisection ends when (fall - survived) <= rtol * fall"),
        vec("robustness.push_map.magnitudes", "N s", "[0, 5, 10, 15, 20, 25, 30]", 0.0, 1e6,
            "push_map: push magnitudes (along disturbance.push.direction), one map column each"),
        num("robustness.recovery.tolerance", "-", 1e-3, 1e-14, 10.0,
            "recovered: the post-impact state stays within this max-norm distance of the cycle's"),
        str("robustness.gsn.disturbance", "push", {"push", "height"},
            "gait sensitivity norm input: the configured push (direction, phase, step) or a landing height"),
        integer("robustness.gsn.steps", 40, 1, 1e5, "gait sensitivity norm: steps summed after the disturbance"),
        num("robustness.gsn.epsilon", "N s or m", 1e-4, 1e-12, 1.0,
            "gait sensitivity norm: size of the simulated disturbance that checks the linearisation"),
        num("robustness.gsn.fd_step", "-", 1e-6, 1e-12, 1e-2,
            "gait sensitivity norm: central-difference step for indicator gradients and the input vector"),
        ParamSpec{"robustness.basin.axes", ParamType::kStringList, "-", "first two coordinates", 0, 0,
                  {"q1", "q2", "q3", "qd1", "qd2", "qd3", "q_stance", "q_hip", "qd_stance", "qd_hip", "theta", "phi",
                   "theta_dot", "phi_dot"},
                  "basin: the two coordinates (of model.type's) perturbed from the cycle's post-impact state"},
        vec("robustness.basin.range", "rad, rad/s", "[-0.05, 0.05, -0.2, 0.2]", -100, 100,
            "basin: perturbation ranges lo1, hi1, lo2, hi2 along the two axes"),
        integer("robustness.basin.cells", 21, 1, 10000, "basin: grid points per axis"),
        vec("robustness.mfpt.roughness", "m", "[disturbance.terrain.height_sd]", 0.0, 0.5,
            "mfpt: terrain height standard deviations to evaluate (first-passage time against roughness)"),
        integer("robustness.mfpt.samples", 400, 2, 1e8, "mfpt: Monte Carlo walks per roughness"),
        integer("robustness.mfpt.max_steps", 20000, 1, 1e9, "mfpt: a Monte Carlo walk still walking is censored here"),
        num("robustness.mfpt.confidence", "-", 0.95, 0.5, 0.9999, "mfpt: confidence level of the Monte Carlo interval"),
        str("robustness.mfpt.chain", "sampled", {"mesh", "sampled"},
            "mfpt: the Markov chain's states: a mesh over the cycle's slowest modes (stand-ins on its plane), or "
            "sampled true post-impact states, each step exact and its end state snapped to the nearest one "
            "(robustness.mfpt.spacing)"),
        num("robustness.mfpt.radius", "-", 100.0, 0.5, 1e6,
            "mfpt, chain sampled: end states further from the cycle than this (in standard deviations of the "
            "linearised stationary spread, each direction's variance floored at 1% of the largest) do not become nodes"),
        num("robustness.mfpt.spacing", "-", 0.5, 1e-3, 10,
            "mfpt, chain sampled: node spacing, in standard deviations of the next state's linearised spread "
            "(a snap to a node moves the next state by at most this much)"),
        num("robustness.mfpt.spacing_own_weight", "-", 0.1, 0.0, 10,
            "mfpt, chain sampled: weight of the state's own deviation in the snapping metric, beside the next "
            "state's (the directions a step forgets at first order still act at second order)"),
        str("robustness.mfpt.mc_terrain", "continuous", {"continuous", "nodes"},
            "mfpt: the Monte Carlo's landing heights: drawn from the terrain distribution, or each draw replaced by "
            "its bin's terrain node (the chain's own terrain, same streams: separates the chain's discretisation "
            "from the terrain's)"),
        integer("robustness.mfpt.max_nodes", 200000, 1, 1e8,
                "mfpt, chain sampled: most nodes; end states left further than the spacing from every node end "
                "the chain's walk (markov_exit_probability)"),
        integer("robustness.mfpt.min_nodes", 20000, 0, 1e8,
                "mfpt, chain sampled: fewest nodes before refinement: while the exploration gives fewer, the spacing "
                "shrinks by a factor 0.8 and the end states already stepped are covered at it"),
        integer("robustness.mfpt.refine_rounds", 8, 0, 1000,
                "mfpt, chain sampled: rounds of refinement after the exploration: each adds, as nodes, the end "
                "states of the snaps that carry the largest first-order share of the chain's error"),
        num("robustness.mfpt.refine_fraction", "-", 0.1, 1e-6, 10,
            "mfpt, chain sampled: nodes each refinement round adds, as a fraction of the nodes it starts with"),
        integer("robustness.mfpt.mesh_dims", 0, 0, 3,
                "mfpt: Markov mesh dimension: the coordinates of the modes it spans, by modulus (a real multiplier: "
                "one, a complex pair: two); 0: the dominant mode's. Spanning every mode a step remembers makes "
                "the reduction exact (compass gait: 3)"),
        integer("robustness.mfpt.mesh", 51, 3, 2001,
                "mfpt: Markov mesh points per axis of the dominant mode (odd: one on the cycle)"),
        num("robustness.mfpt.mesh_sigmas_minor", "-", 0.0, 0.0, 100,
            "mfpt: mesh half-width along the modes after the dominant one, in standard deviations of their linearised stationary spread (0: robustness.mfpt.mesh_sigmas)"),
        integer("robustness.mfpt.mesh_minor", 0, 0, 2001,
                "mfpt: Markov mesh points per axis of the modes after the dominant one (mesh_dims beyond it; 0: as robustness.mfpt.mesh)"),
        num("robustness.mfpt.mesh_sigmas", "-", 8.0, 0.5, 100,
            "mfpt: mesh half-width in standard deviations of the linearised stationary spread (outside: a fall)"),
        integer("robustness.mfpt.terrain_nodes", 41, 2, 1001,
            "mfpt: equal-probability bins (represented as robustness.mfpt.node_placement says) that discretise "
            "the terrain in the Markov chain (its error falls as 1/Q: about 30/Q steps on both walkers measured)"),
        integer("robustness.mfpt.terrain_tail_bins", 4, 2, 100,
                "mfpt, terrain_bins split_tails: bins each outer equal-probability bin is cut into (equal widths out to "
                "robustness.mfpt.terrain_tail_sd, then the rest of the tail)"),
        str("robustness.mfpt.terrain_bins", "auto", {"auto", "equal_probability", "split_tails"},
            "mfpt: the chain's terrain bins: Q of equal probability, or (normal heights, chain sampled) those with each "
            "outer bin cut into robustness.mfpt.terrain_tail_bins, each with its probability (represents the tails that "
            "equal-probability bins cut off at about 2 sd: the paper's controlled gait falls from them); auto: "
            "split_tails with the sampled chain, equal_probability with the mesh chain"),
        num("robustness.mfpt.terrain_tail_sd", "-", 4.0, 0.5, 20,
            "mfpt, terrain_bins split_tails: the split outer bins reach out to this many standard deviations, the last one beyond"),
        str("robustness.mfpt.interpolation", "cubic", {"linear", "cubic"},
            "mfpt: how the Markov chain spreads a step's end state over the mesh: (bi)linear weights (a "
            "probability, but adds spread), or cubic convolution (Keys, exact for quadratics; weights may be negative)"),
        integer("robustness.mfpt.projected_samples", 0, 0, 1e8,
            "mfpt: walks of a Monte Carlo that applies the chain's reduction before every step (0: none); separates the chain's reduction error from its discretisation"),
        str("robustness.mfpt.reduction", "image", {"image", "spectral", "regression"},
            "mfpt: which chain state a step's end state goes to: the one whose stand-in's image has the end state's mesh coordinates (image; the spectral one where no stand-in in the mesh has), the projection of the state the step started from (spectral: compass gait 8% low), or that with the dropped modes at their linearised conditional mean (regression: the error changes sign)"),
        str("robustness.mfpt.node_placement", "variance_matched", {"variance_matched", "conditional_mean"},
            "mfpt: heights of the Markov chain's terrain nodes: the equal-probability bins' conditional means scaled "
            "so their variance is the terrain's, or the conditional means themselves (they lose the within-bin "
            "variance, 3.6% at 11 nodes: the chain falls too rarely)"),
        str("robustness.mfpt.fall_probability", "nodes", {"nodes", "thresholds"},
            "mfpt: a Markov state's fall probability: the fraction of its terrain nodes that fall, or the exact "
            "terrain probability outside the step's fall thresholds in the landing height (an extra sweep, "
            "bisection to 1e-3 sd; measured to change the first-passage time by 0.1-1.4%)"),
        // any measure along a branch of limit cycles (robustness/along.hpp; `--along KEY=FROM:TO:COUNT`)
        str("robustness.along.key", "", {},
            "continue the limit cycle in this numeric key and run the measure at robustness.along.count values "
            "from robustness.along.from to robustness.along.to (empty: the measure at the config alone)"),
        ParamSpec{"robustness.along.from", ParamType::kNumber, "units of the key", "the key's config value", -1e300,
                  1e300, {}, "first value of robustness.along.key (within the key's bounds)"},
        ParamSpec{"robustness.along.to", ParamType::kNumber, "units of the key", "none (required)", -1e300, 1e300, {},
                  "last value of robustness.along.key (within the key's bounds)"},
        integer("robustness.along.count", 5, 1, 10000,
            "number of equally spaced values of robustness.along.key, both ends included"),
    };
    for (ParamSpec& p : t)
      if (p.key == "initial.q" || p.key == "initial.qd" || p.key == "control.empirical_roll.coefficients" ||
          p.key == "robustness.along.from" || p.key == "robustness.along.to")
        p.has_default = false;
    return t;
  }();
  return table;
}

const ParamSpec* find_parameter(const std::string& key) {
  for (const ParamSpec& p : parameter_table())
    if (p.key == key) return &p;
  return nullptr;
}

namespace {
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}
}  // namespace

std::string nearest_parameter(const std::string& key) {
  std::string best;
  size_t best_d = SIZE_MAX;
  for (const ParamSpec& p : parameter_table()) {
    // compare with the whole key and with its last component, so 'slop' finds ground.slope
    const std::string last = p.key.substr(p.key.rfind('.') + 1);
    const size_t d = std::min(edit_distance(key, p.key), edit_distance(key, last) + 1);
    if (d < best_d) {
      best_d = d;
      best = p.key;
    }
  }
  return best;
}

std::string parameter_table_markdown() {
  std::ostringstream o;
  o << "| key | units | default | bounds / choices | meaning |\n|---|---|---|---|---|\n";
  for (const ParamSpec& p : parameter_table()) {
    std::string bounds;
    if (!p.choices.empty()) {
      for (size_t i = 0; i < p.choices.size(); ++i) bounds += (i ? ", " : "") + p.choices[i];
    } else if (p.type == ParamType::kNumber || p.type == ParamType::kInteger || p.type == ParamType::kVector) {
      std::ostringstream b;
      b << "[" << p.min << ", " << p.max << "]";
      bounds = b.str();
    }
    o << "| `" << p.key << "` | " << p.units << " | " << p.default_text << " | " << bounds << " | " << p.doc
      << " |\n";
  }
  return o.str();
}

}  // namespace stridemap
