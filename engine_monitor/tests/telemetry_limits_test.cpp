// limits_from_telemetry(): the profile's fallback table while the monitor is
// degraded, the model on the live condition otherwise (with the engine's
// measured available power calibrating it). Uses the shipped uav1 profile.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "engine_monitor/telemetry_limits.hpp"
#include "engine_monitor/telemetry_monitor.hpp"
#include "hal/clock.hpp"
#include "monitor_fixture.hpp"
#include "telemetry_test_support.hpp"
#include "uavcfg/profile_loader.hpp"

using namespace engine_monitor;
using namespace perf_model;  // the model this test feeds
using hal::native::MsgId;
using telemetry_test::air_data;
using telemetry_test::eng_aux;
using telemetry_test::eng_fast;
using telemetry_test::kMs;
using telemetry_test::kS;

namespace {

class LimitsTest : public telemetry_test::MonitorFixture {
 protected:
  template <typename M>
  hal::CanFrame make(const M& m, MsgId id) {
    hal::CanFrame f;
    EXPECT_EQ(codec.encode(m, counters.next(id), f), hal::native::EncodeStatus::kOk);
    return f;
  }
};

}  // namespace

TEST_F(LimitsTest, SwitchToTheFallbackTableWhenDegradedAndBack) {
  const std::string src = std::getenv("UAV_SOURCE_DIR") != nullptr ? std::getenv("UAV_SOURCE_DIR") : ".";
  const Profile profile = uavcfg::load_profile(src + "/profiles/uav1.toml");
  FlightLimits expected_fallback{};
  make_fallback_limits(profile, expected_fallback);

  FlightLimits out{};
  LimitsOrigin origin = LimitsOrigin::kLive;
  update();  // nothing received
  EXPECT_EQ(limits_from_telemetry(profile, mon, out, origin), LimitsStatus::kFallback);
  EXPECT_EQ(origin, LimitsOrigin::kFallback);
  EXPECT_TRUE(out.is_fallback);
  EXPECT_EQ(out.theta_max_rad, expected_fallback.theta_max_rad);
  EXPECT_EQ(out.beta_max_rad, expected_fallback.beta_max_rad);
  EXPECT_EQ(out.range_m, expected_fallback.range_m);

  // What the test puts on the bus, in SI (AIR_DATA: 0.1 Pa and 0.01 K
  // resolution, so both values are exact on the bus).
  constexpr double kBusPressurePa = 89874.6;
  constexpr double kBusOatK = 281.65;
  // The engine delivers 80 % of its full-throttle power at this condition:
  // the corrected lapse (8) written out here from the profile's sea-level
  // power, P = P0 (1.11 (p/p0) sqrt(T0/T) - 0.11), not taken from the model.
  const double lapse_w =
      profile.engine.power_sl_w * (1.11 * (kBusPressurePa / 101325.0) * std::sqrt(288.15 / kBusOatK) - 0.11);
  const double measured_w = std::round(0.8 * lapse_w / 10.0) * 10.0;  // 10 W resolution
  feed(make(eng_fast(), MsgId::kEngFast));
  feed(make(eng_aux(measured_w), MsgId::kEngAux));
  feed(make(air_data(kBusPressurePa, kBusOatK), MsgId::kAirData));
  update();
  ASSERT_FALSE(mon.degraded());
  EXPECT_EQ(limits_from_telemetry(profile, mon, out, origin), LimitsStatus::kOk);
  EXPECT_EQ(origin, LimitsOrigin::kLive);
  EXPECT_FALSE(out.is_fallback);
  EXPECT_NEAR(out.health_factor, 0.8, 1e-3);
  // The condition the limits were computed for is the one on the bus.
  EXPECT_NEAR(out.static_pressure_pa, kBusPressurePa, 1e-6);
  EXPECT_NEAR(out.oat_k, kBusOatK, 1e-9);
  EXPECT_NEAR(out.available_power_w, measured_w, 1e-6);
  FlightCondition full = FlightCondition::unknown();
  full.static_pressure_pa = kBusPressurePa;
  full.oat_k = kBusOatK;
  FlightLimits model_only{};
  ASSERT_EQ(compute_limits(profile, full, model_only), LimitsStatus::kOk);
  EXPECT_LT(out.theta_max_rad, model_only.theta_max_rad);  // a weaker engine climbs less
  // Same as calling the model by hand with the values put on the bus (not the
  // decoded state, which would hide a scaling error of the decoder); the bus
  // values come back within their resolution, hence a near-equality.
  FlightCondition fc = FlightCondition::unknown();
  fc.static_pressure_pa = kBusPressurePa;
  fc.oat_k = kBusOatK;
  fc.measured_power_w = measured_w;
  FlightLimits by_hand{};
  ASSERT_EQ(compute_limits(profile, fc, by_hand), LimitsStatus::kOk);
  EXPECT_NEAR(out.theta_max_rad, by_hand.theta_max_rad, 1e-9);
  EXPECT_NEAR(out.beta_max_rad, by_hand.beta_max_rad, 1e-9);
  EXPECT_NEAR(out.range_m, by_hand.range_m, 1e-6);
  EXPECT_NEAR(out.available_power_w, by_hand.available_power_w, 1e-6);

  // AIR_DATA goes stale: the next cycle is the fallback again.
  clock.advance_ns(151 * kMs);
  update();
  EXPECT_EQ(limits_from_telemetry(profile, mon, out, origin), LimitsStatus::kFallback);
  EXPECT_EQ(origin, LimitsOrigin::kFallback);
}
