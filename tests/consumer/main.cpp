// Finds the simplest walker's stable gait through the installed library.
#include <stridemap/fixedpoint/fixed_point.hpp>
#include <stridemap/returnmap/return_map.hpp>

#include <cstdio>

int main() {
  stridemap::Config c = stridemap::Config::from_yaml_text(
      "model: {type: simplest_walker}\nground: {slope: 0.009}\ninitial: {q: [0.2, 0.4], qd: [-0.2, -0.016]}");
  auto map = stridemap::make_return_map(c);
  const auto r = stridemap::find_fixed_point(*map, map->initial_state());
  std::printf("theta* = %.9f (%s)\n", r.x[0], r.reason.c_str());
  return r.converged && std::abs(r.x[0] - 0.2003109) < 1e-6 ? 0 : 1;
}
