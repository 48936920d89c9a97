// The walker's bodies over one stride of a limit cycle (see the header). Kinematics from each system's
// drawn_bodies (hybrid/walker_traits.hpp), for any registered walker (scenario/system_commands.hpp): a
// planar walker's segments and joints as its description draws itself (model/walker_description.hpp:
// the rimless wheel with all its spokes, the kneed walker with its knee).
#include "stridemap/report/gait_animation.hpp"

#include <cmath>

#include "stridemap/scenario/system_commands.hpp"

namespace stridemap {

using nlohmann::json;

namespace {

json xyz(const Eigen::Vector3d& v) { return json::array({v[0], v[1], v[2]}); }
json segment(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return json::array({a[0], a[1], a[2], b[0], b[1], b[2]});
}
const char* part_name(LimbPart p) {
  return p == LimbPart::stance ? "stance" : p == LimbPart::swing ? "swing" : "idle";
}

}  // namespace

json gait_animation(ReturnMap& map, const Eigen::VectorXd& x, int samples) {
  const Scenario sc = build_scenario(map.config());
  const SystemCommands system = scenario_commands(sc);
  const bool is3d = system.spatial;
  const MapEvaluation ev = map.evaluate(x, false);
  json j;
  j["model"] = map.model_type();
  j["dimensions"] = is3d ? 3 : 2;
  j["slope"] = map.config().number("ground.slope");
  const bool scaled = model_info(map.model_type()).dimensionless;  // leg length l, time sqrt(l/g)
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

  json t = json::array(), side = json::array(), locked = json::array(), step = json::array();
  json foot = json::array(), hip = json::array(), pelvis = json::array(), swing_hip = json::array(),
       toe = json::array(), limbs = json::array(), joints = json::array();
  json limb_parts = json::array();  // the same segments in every sample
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
      const DrawnBodies b = system.drawn_bodies(s.head(nq), sd);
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
  j["torques"] = system.torque_channels;
  j["columns"] = cols;  // the samples of the map itself (phase portraits, torques)
  j["rows"] = rows;
  return j;
}

}  // namespace stridemap
