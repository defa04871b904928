// firmware::make_climb_transition and rise_above_envelope_m against
// independent values: the engine model's own theta_max (engine_monitor's
// formula (11) at its climb speed, a second implementation of the steady
// climb gradient), the lead-in length written out, and hand-made routes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "perf_model/performance_model.hpp"
#include "firmware/climb_transition.hpp"
#include "uavcfg/profile_loader.hpp"

namespace {

std::string profile_path(const std::string& name) {
  const char* src = std::getenv("UAV_SOURCE_DIR");
  return std::string(src != nullptr ? src : ".") + "/profiles/" + name;
}

perf_model::FlightLimits limits_at(const perf_model::Profile& p, double altitude_m, double isa_k) {
  perf_model::FlightCondition c = perf_model::FlightCondition::unknown();
  c.altitude_m = altitude_m;
  c.isa_offset_k = isa_k;
  perf_model::FlightLimits fl{};
  (void)perf_model::compute_limits(p, c, fl);
  return fl;
}

constexpr double kDeg = 3.14159265358979323846 / 180.0;

}  // namespace

TEST(ClimbTransition, AtTheClimbSpeedTheLeadInClimbsAtTheModelsThetaMaxLessTheMargin) {
  for (const char* name : {"uav1.toml", "uav2.toml"}) {
    const perf_model::Profile p = uavcfg::load_profile(profile_path(name));
    for (double alt : {500.0, 1500.0, 3000.0}) {
      const perf_model::FlightLimits fl = limits_at(p, alt, 10.0);
      ASSERT_TRUE(fl.climb_possible) << name << " " << alt;
      firmware::ClimbTransitionConfig cfg;
      cfg.min_speed_excess_mps = 0.0;
      const firmware::ClimbTransition t =
          firmware::make_climb_transition(p, fl, fl.climb_speed_mps, 1200.0, 0.5 * kDeg, cfg);
      ASSERT_EQ(t.status, firmware::TransitionStatus::kOk);
      EXPECT_NEAR(std::atan(t.tan_lead_climb), fl.theta_max_rad - 0.5 * kDeg, 1e-9) << name << " " << alt;
      // (V - V_climb) / rate + settle at V = V_climb: V * settle, at least l_min.
      EXPECT_NEAR(t.length_m, std::max(fl.climb_speed_mps * cfg.speed_settle_s, 1200.0 * (1.0 + 1e-6) + 1e-3), 1e-6);
    }
  }
}

TEST(ClimbTransition, FasterMeansAShallowerLongerLeadIn) {
  const perf_model::Profile p = uavcfg::load_profile(profile_path("uav1.toml"));
  const perf_model::FlightLimits fl = limits_at(p, 1000.0, 0.0);
  firmware::ClimbTransitionConfig cfg;
  const double v0 = fl.climb_speed_mps;
  const firmware::ClimbTransition slow = firmware::make_climb_transition(p, fl, v0 + 5.0, 1200.0, 0.0, cfg);
  const firmware::ClimbTransition fast = firmware::make_climb_transition(p, fl, v0 + 20.0, 1200.0, 0.0, cfg);
  ASSERT_EQ(slow.status, firmware::TransitionStatus::kOk);
  ASSERT_EQ(fast.status, firmware::TransitionStatus::kOk);
  EXPECT_LT(fast.tan_lead_climb, slow.tan_lead_climb);
  EXPECT_LT(slow.tan_lead_climb, std::tan(fl.theta_max_rad));
  EXPECT_NEAR(fast.length_m, std::max((v0 + 20.0) * (20.0 / cfg.speed_change_rate_mps2 + cfg.speed_settle_s), 1200.0),
              1e-3);
  // Below climb speed + the excess, no transition; fallback limits, none either.
  EXPECT_EQ(firmware::make_climb_transition(p, fl, v0 + 0.5, 1200.0, 0.0, cfg).status,
            firmware::TransitionStatus::kAtClimbSpeed);
  perf_model::FlightLimits fb{};
  perf_model::make_fallback_limits(p, fb);
  EXPECT_EQ(firmware::make_climb_transition(p, fb, v0 + 20.0, 1200.0, 0.0, cfg).status,
            firmware::TransitionStatus::kNoModel);
  EXPECT_EQ(firmware::make_climb_transition(p, fl, std::nan(""), 1200.0, 0.0, cfg).status,
            firmware::TransitionStatus::kNoAirspeed);
  cfg.enabled = false;
  EXPECT_EQ(firmware::make_climb_transition(p, fl, v0 + 20.0, 1200.0, 0.0, cfg).status,
            firmware::TransitionStatus::kDisabled);
  cfg.enabled = true;
  cfg.speed_change_rate_mps2 = 0.0;
  EXPECT_FALSE(firmware::valid(cfg));
}

TEST(ClimbTransition, RiseAboveTheEnvelopeOnHandMadeRoutes) {
  firmware::AppRoute r{};
  // 1000 m level, then 1000 m climbing 200 m (east), then 1000 m north climbing 100 m.
  r.points[0] = planner::Vec3(0.0, 0.0, 1000.0);
  r.points[1] = planner::Vec3(1000.0, 0.0, 1000.0);
  r.points[2] = planner::Vec3(2000.0, 0.0, 1200.0);
  r.points[3] = planner::Vec3(2000.0, 1000.0, 1300.0);
  r.count = 4;
  // Envelope 5 % up to 1500 m: at 1000 m the route is 50 m below it, at
  // 1500 m it is 1100 - 1075 = 25 m above.
  EXPECT_NEAR(firmware::rise_above_envelope_m(r, 0.05, 1500.0), 25.0, 1e-9);
  // Up to 2500 m: at 2000 m 1200 - 1100 = 100, at 2500 m 1250 - 1125 = 125.
  EXPECT_NEAR(firmware::rise_above_envelope_m(r, 0.05, 2500.0), 125.0, 1e-9);
  // Within 800 m the route is level: 40 m below a 5 % envelope.
  EXPECT_NEAR(firmware::rise_above_envelope_m(r, 0.05, 800.0), -40.0, 1e-9);
  // Longer than the route: the waypoints' worst, 1300 - (1000 + 0.05 * 3000) = 150.
  EXPECT_NEAR(firmware::rise_above_envelope_m(r, 0.05, 9000.0), 150.0, 1e-9);
}
