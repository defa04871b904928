#pragma once
// Shared helpers of the reference solver tests: scenario files written to a
// temporary directory, and the project's route checker run on a polyline.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "planner/route_checker.hpp"
#include "reference/problem.hpp"
#include "uavcfg/scenario_loader.hpp"

namespace reftest {

// The seed scenario's best known route (scenarios/paper-uav1.toml).
inline constexpr double kSeedBestKnownM = 8369.46;

inline std::string temp_file(const std::string& name, const std::string& text) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("uav_reference_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

// A scenario on an empty (flat) world unless `peaks` adds [[world.peak]] tables.
inline std::string scenario_text(const std::string& start, const std::string& goal, double climb_deg,
                                 double turn_deg, double lmin, const std::string& extra_mission = "",
                                 const std::string& peaks = "", const std::string& box_xy = "[0, 8000]",
                                 const std::string& box_z = "[0, 3000]") {
  return "[world]\nx_m = " + box_xy + "\ny_m = " + box_xy + "\nz_m = " + box_z + "\nclearance_m = 100\n" + peaks +
         "[mission]\nstart_m = " + start + "\ngoal_m = " + goal + "\n" + extra_mission +
         "[limits]\nmax_climb_deg = " + std::to_string(climb_deg) + "\nmax_turn_deg = " + std::to_string(turn_deg) +
         "\nmin_segment_m = " + std::to_string(lmin) + "\nrange_m = 285000\n[planner]\nsamples = 300\nseed = 1\n";
}

// planner::check_route on the scenario's own world, limits, endpoints and start heading.
inline bool project_checker_accepts(const uavcfg::Scenario& s, const uavref::Polyline& route, std::string& why) {
  planner::Route<256> r{};
  if (route.size() > r.points.size()) {
    why = "too many waypoints";
    return false;
  }
  for (std::size_t i = 0; i < route.size(); ++i) {
    r.points[i] = planner::Vec3(route[i].x(), route[i].y(), route[i].z());
  }
  r.count = route.size();
  const planner::CheckOptions co = uavcfg::route_check_options(s);
  auto chk = std::make_unique<planner::RouteCheck<256>>();
  const bool ok = planner::check_route(s.world, r, s.limits, co, *chk);
  why = "violations " + std::to_string(chk->violations);
  return ok;
}

}  // namespace reftest
