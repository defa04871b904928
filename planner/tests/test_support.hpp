#pragma once
// Shared fixtures of the planner tests: the seed scenario (docs/seed-scenario.md)
// built directly (not through the loader), Table 2's limits, and the check
// every test applies to every route the planner returns.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include "planner/config.hpp"

namespace ptest {

using planner::DefaultPlanner;
using planner::DefaultWorld;
using planner::Limits;
using planner::Query;
using planner::Vec3;

inline constexpr double kDeg = std::numbers::pi / 180.0;
inline constexpr double kBestKnownM = 8369.46;  // issue 3: best route known for the seed scenario
inline constexpr double kLowerBoundM = 8338.8;  // issue 3: no route can be shorter (clearance only)

inline DefaultWorld seed_world() {
  DefaultWorld w;
  EXPECT_EQ(w.set_box({0, 8000, 0, 8000, 0, 3000}), planner::WorldStatus::kOk);
  EXPECT_EQ(w.set_clearance(100.0), planner::WorldStatus::kOk);
  EXPECT_EQ(w.add_peak({3000, 4000, 3000, 1500}), planner::WorldStatus::kOk);
  EXPECT_EQ(w.add_peak({5000, 4500, 3000, 1200}), planner::WorldStatus::kOk);
  return w;
}

// Seed Table 2: climb and turn angles in degrees, l_min and range in metres.
inline Limits seed_limits(double theta_max_deg, double beta_max_deg, double min_segment_m, double range_m) {
  Limits l;
  l.theta_max_rad = theta_max_deg * kDeg;
  l.beta_max_rad = beta_max_deg * kDeg;
  l.min_segment_m = min_segment_m;
  l.range_m = range_m;
  return l;
}
inline Limits uav1_limits() { return seed_limits(26.87, 47.34, 1200.0, 285000.0); }
inline Limits uav2_limits() { return seed_limits(35.24, 58.36, 1200.0, 356000.0); }

inline Query seed_query() {
  Query q;
  q.start_m = Vec3(2000, 1000, 500);
  q.goal_m = Vec3(7000, 7000, 800);
  return q;
}

inline planner::PlannerConfig config(std::uint64_t seed) {
  planner::PlannerConfig c;
  c.seed = seed;
  return c;
}

// max(|d|, |dz| sqrt(1 + 1/tan^2 theta)): no route that keeps the climb limit
// theta can be shorter (its horizontal length is at least |dz| / tan theta).
// Geometry only, independent of the planner.
inline double climb_lower_bound(const Vec3& a, const Vec3& b, double theta_rad) {
  const Vec3 d = b - a;
  const double t = std::tan(theta_rad);
  return std::max(d.norm(), std::fabs(d.z()) * std::sqrt(1.0 + 1.0 / (t * t)));
}

// The planner is ~120 KB: tests keep it on the heap (outside any probe).
inline std::unique_ptr<DefaultPlanner> make_planner() { return std::make_unique<DefaultPlanner>(); }

// Runs the independent checker on a route the planner returned; fails the
// test with the violated limits if it does not hold.
template <class WorldT, std::size_t N>
::testing::AssertionResult checked_route(const WorldT& world, const planner::PlanResult<N>& r, const Limits& limits,
                                         const Query& q) {
  if (r.route.empty()) {
    return ::testing::AssertionFailure() << "no route (status " << planner::to_string(r.status) << ")";
  }
  planner::RouteCheck<N> chk{};
  planner::CheckOptions o;
  o.has_start_heading = q.has_start_heading;
  o.start_heading_rad = q.start_heading_rad;
  o.check_endpoints = true;
  o.start_m = q.start_m;
  o.goal_m = q.goal_m;
  if (!planner::check_route(world, r.route, limits, o, chk)) {
    std::string names;
    for (std::uint32_t b = 1; b <= planner::kViolationCapacity; b <<= 1U) {
      if ((chk.violations & b) != 0U) {
        names += std::string(" ") + planner::violation_name(b);
      }
    }
    return ::testing::AssertionFailure() << "checker rejected the route:" << names << " (first bad segment "
                                         << chk.first_bad_segment << ", waypoint " << chk.first_bad_waypoint
                                         << ", min clearance " << chk.min_clearance_m << ")";
  }
  if (std::fabs(chk.total_m - r.route.cost_m) > 1e-6 * chk.total_m) {
    return ::testing::AssertionFailure() << "route cost " << r.route.cost_m << " differs from the checker's length "
                                         << chk.total_m;
  }
  return ::testing::AssertionSuccess();
}

template <std::size_t N>
bool same_route(const planner::Route<N>& a, const planner::Route<N>& b) {
  if (a.count != b.count || !(a.cost_m == b.cost_m)) {
    return false;
  }
  for (std::size_t i = 0; i < a.count; ++i) {
    if (!(a.points[i] == b.points[i])) {
      return false;
    }
  }
  return true;
}

inline std::string source_dir() {
  const char* s = std::getenv("UAV_SOURCE_DIR");
  return s != nullptr ? s : ".";
}
inline std::string binary_dir() {
  const char* s = std::getenv("UAV_BINARY_DIR");
  return s != nullptr ? s : ".";
}

}  // namespace ptest
