// The walker's bodies over one stride of a limit cycle (see the header). Kinematics from the models'
// own forward kinematics: Biped3d::points for the 3D biped; for the planar walkers their
// descriptions' drawing() and swing_contact() (model/walker_description.hpp), so that a walker is
// drawn as it defines itself (the rimless wheel with all its spokes, the kneed walker with its knee).
#include "stridemap/report/gait_animation.hpp"

#include <cmath>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "stridemap/control/controller.hpp"
#include "stridemap/model/walker_description.hpp"
#include "stridemap/scenario/runtime_models.hpp"
#include "stridemap/scenario/scenario.hpp"

namespace stridemap {

using nlohmann::json;

namespace {

// Bodies relative to the stance foot, in the ground frame (x, y, z), and the walker's drawing: its
// segments by part and its joints (the planar walkers' descriptions' drawing(); biped3d is drawn by
// the page from its bodies).
struct Bodies {
  Eigen::Vector3d hip, pelvis, swing_hip, toe;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> limbs;
  std::vector<LimbPart> parts;
  std::vector<Eigen::Vector3d> joints;
};

// The sink of a description's drawing (model/walker_description.hpp); planar positions (x, z).
struct DrawingSink {
  Bodies& b;
  static Eigen::Vector3d ground(const Eigen::Vector2d& p) { return {p[0], 0.0, p[1]}; }
  void limb(const Eigen::Vector2d& from, const Eigen::Vector2d& to, LimbPart part) {
    b.limbs.emplace_back(ground(from), ground(to));
    b.parts.push_back(part);
  }
  void joint(const Eigen::Vector2d& p) { b.joints.push_back(ground(p)); }
};

Bodies bodies_of(const AnySystem& system, const Config& config, const Eigen::VectorXd& q, int side) {
  Bodies b;
  std::visit(
      [&](const auto& s) {
        using System = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<System, Biped3dSystem>) {
          const Biped3dPoints<double> p = s.model().template points<double>(q.head<3>(), side);
          b.hip = p.hip, b.pelvis = p.pelvis, b.swing_hip = p.swing_hip, b.toe = p.toe;
        } else {
          using D = typename System::Description;
          static_assert(D::dim == 2, "a spatial description needs a 3D drawing sink");
          const D description(config);
          const Eigen::Matrix<double, D::nq, 1> qd = q.head<D::nq>();
          DrawingSink sink{b};
          DescriptionTraits<D>::draw(description, qd, side, sink);
          b.toe = DrawingSink::ground(description.template swing_contact<double>(qd, side));
          b.hip = b.pelvis = b.swing_hip = b.joints.empty() ? Eigen::Vector3d::Zero() : b.joints.front();
        }
      },
      system);
  return b;
}

// The recorded torque channels that carry a term of the system's controller, each named by its terms.
json torque_channels(const AnySystem& system) {
  json out = json::array();
  std::visit(
      [&](const auto& s) {
        using System = std::decay_t<decltype(s)>;
        if constexpr (System::has_controller) {
          const auto names = acting_terms_by_channel(s.control());
          for (int channel = 0; channel < kTorqueChannels; ++channel)
            if (!names[channel].empty())
              out.push_back({{"column", torque_channel_prefix(channel)}, {"terms", names[channel]}});
        }
      },
      system);
  return out;
}

const char* part_name(LimbPart p) {
  return p == LimbPart::stance ? "stance" : p == LimbPart::swing ? "swing" : "idle";
}

json xyz(const Eigen::Vector3d& v) { return json::array({v[0], v[1], v[2]}); }
json segment(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return json::array({a[0], a[1], a[2], b[0], b[1], b[2]});
}

}  // namespace

json gait_animation(ReturnMap& map, const Eigen::VectorXd& x, int samples) {
  const Scenario sc = build_scenario(map.config());
  const bool is3d = std::holds_alternative<Biped3dSystem>(compile_time_system(sc, "report"));
  const MapEvaluation ev = map.evaluate(x, false);
  json j;
  j["model"] = map.model_type();
  j["dimensions"] = is3d ? 3 : 2;
  j["slope"] = map.config().number("ground.slope");
  const bool scaled = map.model_type() == "simplest_walker";  // Garcia's units: leg length l, time sqrt(l/g)
  j["length_unit"] = scaled ? "leg lengths" : "m";
  j["time_unit"] = scaled ? "sqrt(l/g)" : "s";
  j["seconds_per_time_unit"] = scaled ? std::sqrt(1.0 / 9.81) : 1.0;  // drawn as a 1 m leg
  if (!ev.ok || ev.steps.empty()) {
    j["ok"] = false;
    j["detail"] = ev.detail;
    return j;
  }
  std::vector<std::string> cols;
  std::vector<std::vector<double>> rows;
  map.trajectory(x, ev.time / samples, cols, rows);
  const int n = map.dim(), nq = n / 2, first_q = 5;  // t, step, step_time, locked, side, then the state
  const int steps = static_cast<int>(ev.steps.size());
  if (rows.empty()) {
    j["ok"] = false;
    j["detail"] = "no samples";
    return j;
  }
  // A map of an odd number of steps ends on the other leg: its mirror image is that leg's step.
  const bool add_mirror = steps % 2 == 1;
  const Eigen::MatrixXd mirror = map.mirror_matrix();

  json limb_parts = json::array();  // the same segments in every sample
  json t = json::array(), side = json::array(), locked = json::array(), step = json::array();
  json foot = json::array(), hip = json::array(), pelvis = json::array(), swing_hip = json::array(),
       toe = json::array(), limbs = json::array(), joints = json::array();
  // The recorder samples every event, the heel strike included (before the impact): the last sample of
  // a step has the swing toe on the ground, where the next step's stance foot is.
  Eigen::Vector3d stance_foot = Eigen::Vector3d::Zero(), last_toe = Eigen::Vector3d::Zero();
  int last_step = 0;
  auto heel_strike = [&] {
    stance_foot += last_toe;
    stance_foot[2] = 0.0;
  };
  for (int copy = 0; copy < (add_mirror ? 2 : 1); ++copy) {
    for (size_t i = 0; i < rows.size(); ++i) {
      const std::vector<double>& r = rows[i];
      const int k = int(r[1]) - int(rows.front()[1]) + copy * steps;
      if (i > 0 && k != last_step) heel_strike();
      Eigen::VectorXd s = Eigen::Map<const Eigen::VectorXd>(r.data() + first_q, n);
      int sd = int(r[4]);
      if (copy == 1) s = mirror * s, sd = -sd;
      const Bodies b = bodies_of(sc.system, map.config(), s.head(nq), sd);
      t.push_back(r[0] - rows.front()[0] + copy * ev.time);
      side.push_back(sd);
      locked.push_back(int(r[3]));
      step.push_back(k);
      foot.push_back(xyz(stance_foot));
      hip.push_back(xyz(stance_foot + b.hip));
      pelvis.push_back(xyz(stance_foot + b.pelvis));
      swing_hip.push_back(xyz(stance_foot + b.swing_hip));
      toe.push_back(xyz(stance_foot + b.toe));
      json ls = json::array(), js = json::array();
      for (const auto& [from, to] : b.limbs) ls.push_back(segment(stance_foot + from, stance_foot + to));
      for (const Eigen::Vector3d& p : b.joints) js.push_back(xyz(stance_foot + p));
      limbs.push_back(ls);
      joints.push_back(js);
      if (limb_parts.empty())
        for (LimbPart p : b.parts) limb_parts.push_back(part_name(p));
      last_toe = b.toe;
      last_step = k;
    }
    heel_strike();  // the map's last heel strike, before the copy (or the next stride) starts
  }
  j["ok"] = true;
  j["duration"] = ev.time * (add_mirror ? 2 : 1);
  j["stride"] = {stance_foot[0], stance_foot[1]};
  j["t"] = t;
  j["side"] = side;
  j["locked"] = locked;
  j["step"] = step;
  j["bodies"] = {{"stance_foot", foot}, {"hip", hip}, {"swing_hip", swing_hip}, {"toe", toe}};
  if (is3d) j["bodies"]["pelvis"] = pelvis;
  if (!is3d) j["drawing"] = {{"limbs", limbs}, {"limb_parts", limb_parts}, {"joints", joints}};
  j["torques"] = torque_channels(sc.system);
  j["columns"] = cols;  // the samples of the map itself (phase portraits, torques)
  j["rows"] = rows;
  return j;
}

}  // namespace stridemap
