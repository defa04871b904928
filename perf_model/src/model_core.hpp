#pragma once
// Private building blocks of the performance model (perf_model only),
// shared by profile.cpp (design-point check) and performance_model.cpp. Not
// installed: users go through performance_model.hpp.
#include <cstdint>

#include "perf_model/flight_limits.hpp"
#include "perf_model/profile.hpp"

namespace perf_model::model_core {

// Field ranges only (no model evaluation).
[[nodiscard]] ProfileStatus validate_fields(const Profile& profile) noexcept;

// Design point (design altitude and ISA offset, take-off mass, health 1):
// checks that steady level flight exists there and, for kFractionOfVmax, that
// v_c < v_max; writes k = v_c / v_max(design) (1 for kFixed). Requires
// validate_fields() == kOk. One point evaluation and one fixed-step Newton solve.
// v_max below kMaxPlausibleMach at that temperature (false for NaN).
[[nodiscard]] bool plausible_top_speed(double v_max_mps, double temperature_k) noexcept;
[[nodiscard]] ProfileStatus design_cruise_fraction(const Profile& profile, double& fraction,
                                                   ModelWork& work) noexcept;

// Constants of the airframe derived once per call.
struct Aircraft {
  double wing_area_m2;
  double cd0;
  double k_induced;
  double cl_max;
  double n_z_structural;
  double eta;
  double cl_md;    // sqrt(C_D0 / K_D): minimum drag (L/D = E_max)
  double cl_star;  // sqrt(3 C_D0 / K_D): minimum power
  double e_max;    // 1 / (2 sqrt(C_D0 K_D))
};
[[nodiscard]] Aircraft make_aircraft(const Profile& profile) noexcept;

// Inputs of one point evaluation.
struct Point {
  double density_kg_m3;
  double weight_n;
  double thrust_power_w;  // eta * available shaft power = T_a v (formula (6))
};

// Level-flight drag D(v) = a v^2 + b / v^2 (formula (4)).
struct Polar {
  double a;  // 1/2 rho S C_D0
  double b;  // 2 K_D W^2 / (rho S)
};
[[nodiscard]] Polar make_polar(const Aircraft& ac, const Point& pt) noexcept;

struct Speeds {
  double v_stall_mps;
  double v_md_mps;
  double v_mp_mps;
  double v_floor_mps;  // max(v_mp, v_stall): slowest useful level-flight speed, speed of v_y,max
  double v_max_mps;    // 0 when !level_flight or not solved
  bool level_flight;   // eta P > power required at v_floor
};
// Speeds at one point; v_max (fixed-step Newton) only when `solve_v_max`.
[[nodiscard]] Speeds characteristic_speeds(const Aircraft& ac, const Point& pt, bool solve_v_max,
                                           ModelWork& work) noexcept;

struct Climb {
  double theta_rad;        // (11) at the climb speed, >= 0
  double theta_exact_rad;  // L = G cos(theta)
  double rate_mps;         // (14) at v_floor, >= 0
  bool possible;
};
[[nodiscard]] Climb climb_at(const Aircraft& ac, const Point& pt, const Speeds& sp, double climb_speed_mps) noexcept;

// Best-angle speed (max of excess thrust over v >= v_stall, level drag) and its angle.
void best_angle(const Aircraft& ac, const Point& pt, const Speeds& sp, double& theta_rad, double& speed_mps,
                ModelWork& work) noexcept;

struct Turn {
  double n_z_max;
  TurnLimit limit;
  double r_min_m;
  double beta_max_rad;
  bool sustained;
};
[[nodiscard]] Turn turn_at(const Aircraft& ac, const Point& pt, double speed_mps, double min_segment_m,
                           double max_turn_rad) noexcept;

// Speed of theta_max for the profile's policy, never below the stall speed.
[[nodiscard]] double climb_speed(const Profile& profile, const Speeds& sp) noexcept;
// The policy's cruise speed at a point (0 for kFractionOfVmax without level flight).
[[nodiscard]] double cruise_speed(const Profile& profile, const Speeds& sp, double fraction) noexcept;

}  // namespace perf_model::model_core
