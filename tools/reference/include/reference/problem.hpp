#pragma once
// The reference solver's own view of a scenario: terrain, box, no-fly
// cylinders, endpoints, start heading and limits, with its own terrain
// evaluation (std::exp) and its own band look-ups. Host-only, offline code:
// heap and exceptions are fine here. Nothing in this library includes or calls
// the onboard planner (planner.hpp, clearance.hpp); the only project code it
// uses are the plain data types and the independent route checker
// (planner::check_route), which is the definition of a valid route.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "planner/limits.hpp"
#include "planner/world.hpp"

namespace uavref {

using Vec3d = Eigen::Vector3d;
using Polyline = std::vector<Vec3d>;

struct Problem {
  std::string name;  // file name, for reports
  planner::Box box{};
  double clearance_m = 0.0;
  std::vector<planner::Peak> peaks;
  std::vector<planner::NoFlyZone> zones;
  Vec3d start = Vec3d::Zero();
  Vec3d goal = Vec3d::Zero();
  bool has_start_heading = false;
  double start_heading_rad = 0.0;
  planner::Limits limits{};

  // Terrain height z_t(x, y) = sum_i h_i exp(-((x - x_i)^2 + (y - y_i)^2) / s_i^2).
  [[nodiscard]] double terrain(double x, double y) const;

  // Altitude band of z exactly as limits.hpp documents it (clamped to the table).
  [[nodiscard]] std::size_t band(double z) const;
  // Climb limit of a segment spanning altitudes [z0, z1] (any order): the
  // smallest theta over the bands spanned.
  [[nodiscard]] double theta_span(double z0, double z1) const;
  // Turn limit at a waypoint at altitude z.
  [[nodiscard]] double beta_at(double z) const;
  // Largest climb limit of any band (a relaxation: used by lower bounds).
  [[nodiscard]] double theta_loosest() const;
  // Lower bound of the 3-D length any route needs to change altitude from z0 to
  // z1: integral of dz / sin(theta(z)) with theta(z) the climb limit of the band
  // containing z (a segment spanning several bands has the smallest of them,
  // so each of its metres of altitude costs at least this much).
  [[nodiscard]] double vertical_cost(double z0, double z1) const;
  // Box test (closed box).
  [[nodiscard]] bool inside_box(const Vec3d& p) const;
};

}  // namespace uavref
