#include "reference/scenario.hpp"

#include <filesystem>

#include "uavcfg/scenario_loader.hpp"

namespace uavref {

Problem problem_from_scenario(const uavcfg::Scenario& s) {
  Problem pb;
  pb.name = std::filesystem::path(s.path).filename().string();
  pb.box = s.world.box();
  pb.clearance_m = s.world.clearance_m();
  for (const planner::Peak& p : s.world.peaks()) {
    pb.peaks.push_back(p);
  }
  for (const planner::NoFlyZone& z : s.world.no_fly()) {
    pb.zones.push_back(z);
  }
  pb.start = Vec3d(s.query.start_m.x(), s.query.start_m.y(), s.query.start_m.z());
  pb.goal = Vec3d(s.query.goal_m.x(), s.query.goal_m.y(), s.query.goal_m.z());
  pb.has_start_heading = s.query.has_start_heading;
  pb.start_heading_rad = s.query.start_heading_rad;
  pb.limits = s.limits;
  return pb;
}

Problem load_problem(const std::string& path) { return problem_from_scenario(uavcfg::load_scenario(path)); }

}  // namespace uavref
