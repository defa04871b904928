#pragma once
// The seed scenario as inputs for the tool tests, transcribed from
// docs/seed-scenario.md (box, peaks, clearance, start, goal) and
// the seed's own printed routes (hectometres there, metres here).
#include "render/plan_picture.hpp"

namespace seed {

inline render::WorldView world() {
  render::WorldView w;
  w.x_min_m = 0.0;
  w.x_max_m = 8000.0;
  w.y_min_m = 0.0;
  w.y_max_m = 8000.0;
  w.z_min_m = 0.0;
  w.z_max_m = 3000.0;
  w.peaks = {{3000.0, 4000.0, 3000.0, 1500.0}, {5000.0, 4500.0, 3000.0, 1200.0}};
  w.clearance_m = 100.0;
  return w;
}

inline render::Point3 start() {
  return {2000.0, 1000.0, 500.0};
}
inline render::Point3 goal() {
  return {7000.0, 7000.0, 800.0};
}

// UAV1 (Engine1): cost 89.41 hm in the paper.
inline uavexport::LocalRoute uav1_route() {
  return {{2000.0, 1000.0, 500.0},
          {3242.88, 1709.32, 622.507},
          {5737.77, 2607.75, 1399.62},
          {6726.58, 4560.34, 1492.76},
          {7000.0, 7000.0, 800.0}};
}

// UAV2 (Engine2): cost 91.39 hm in the paper.
inline uavexport::LocalRoute uav2_route() {
  return {{2000.0, 1000.0, 500.0},
          {3523.9, 1625.42, 695.508},
          {5546.9, 2300.89, 765.793},
          {7042.32, 4157.32, 1341.17},
          {7000.0, 7000.0, 800.0}};
}

// r_min implied by the seed's Table 2 through formulas (23)-(25) (docs/performance-model.md, appendix A.4).
inline constexpr double kUav1TurnRadius_m = 726.2;

inline render::PlanScene uav1_scene() {
  render::PlanScene s;
  s.world = world();
  s.title = "Seed scenario, UAV1 (Engine1)";
  s.subtitle = "route printed in the seed paper; r_min from Table 2";
  s.start = start();
  s.goal = goal();
  s.route = uav1_route();
  s.turn_radius_m = kUav1TurnRadius_m;
  return s;
}

}  // namespace seed
