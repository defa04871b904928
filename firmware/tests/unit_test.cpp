// firmware pieces without a bus: log text and rate limiter, airspeed filter,
// band lookup and limits hysteresis, reason mapping, configuration checks.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "firmware/app.hpp"
#include "firmware/log.hpp"
#include "firmware/replan_policy.hpp"
#include "seed_profile.hpp"

namespace {

using firmware::TextBuffer;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// ---------------------------------------------------------------- TextBuffer

TEST(TextBuffer, FormatsIntegersHexAndFixedPoint) {
  TextBuffer t;
  t.u64(0).chr(' ').u64(18446744073709551615ULL).chr(' ').i64(-42).chr(' ');
  t.i64(std::numeric_limits<std::int64_t>::min()).chr(' ').hex(0x300, 3).chr(' ').hex(0x5, 3).chr(' ').hex(0xABCDEF);
  EXPECT_EQ(t.view(), "0 18446744073709551615 -42 -9223372036854775808 300 005 ABCDEF");
  t.clear();
  t.fixed(3.14159, 2).chr(' ').fixed(-0.005, 2).chr(' ').fixed(0.995, 2).chr(' ').fixed(-2.5, 0).chr(' ');
  t.fixed(12.0, 3).chr(' ').fixed(1e16, 1).chr(' ').fixed(-0.0001, 2);
  // Round half away from zero; a negative value that rounds to 0 prints as 0.
  EXPECT_EQ(t.view(), "3.14 -0.01 1.00 -3 12.000 big 0.00");
  t.clear();
  t.fixed(std::nan(""), 2).chr(' ').fixed(INFINITY, 1).chr(' ').fixed(-INFINITY, 1);
  EXPECT_EQ(t.view(), "nan inf -inf");
}

TEST(TextBuffer, TruncatesVisiblyAndNeverOverruns) {
  TextBuffer t;
  const std::string long_text(300, 'x');
  t.str(long_text);
  EXPECT_TRUE(t.truncated());
  EXPECT_EQ(t.size(), firmware::kLogTextCapacity);
  EXPECT_EQ(t.view().back(), '~');
  t.str("more").u64(7);  // ignored once full
  EXPECT_EQ(t.size(), firmware::kLogTextCapacity);
  t.clear();
  EXPECT_FALSE(t.truncated());
  EXPECT_EQ(t.size(), 0U);
}

// ---------------------------------------------------------------- LogLimiter

TEST(LogLimiter, OnePerIntervalPerEventWithSuppressedCount) {
  firmware::LogLimiter lim;
  lim.set_min_interval_ns(1000);
  std::uint32_t sup = 99;
  EXPECT_TRUE(lim.admit(firmware::LogEvent::kBusState, 0, sup));
  EXPECT_EQ(sup, 0U);
  for (int i = 1; i <= 5; ++i) {
    EXPECT_FALSE(lim.admit(firmware::LogEvent::kBusState, static_cast<std::uint64_t>(i) * 100, sup));
  }
  // Other kinds have their own slot.
  EXPECT_TRUE(lim.admit(firmware::LogEvent::kTx, 500, sup));
  EXPECT_TRUE(lim.admit(firmware::LogEvent::kBusState, 1000, sup));
  EXPECT_EQ(sup, 5U);
  EXPECT_EQ(lim.total_suppressed(), 5U);
  EXPECT_FALSE(lim.admit(firmware::LogEvent::kCount, 5000, sup));  // not a kind
}

// ---------------------------------------------------------------- LowPassFilter

TEST(LowPassFilter, StepResponseIsTheBackwardEulerRecursion) {
  firmware::LowPassFilter f;
  f.configure(2.0, 1'000'000'000ULL);
  EXPECT_EQ(f.update(0.0, 0), 0.0);  // first sample initialises
  // Unit step sampled every 0.1 s: y_n = 1 - (tau / (tau + dt))^n.
  double y = 0.0;
  for (int n = 1; n <= 50; ++n) {
    y = f.update(1.0, static_cast<std::uint64_t>(n) * 100'000'000ULL);
    EXPECT_NEAR(y, 1.0 - std::pow(2.0 / 2.1, n), 1e-12) << n;
  }
  // Same sample time again: ignored.
  EXPECT_EQ(f.update(5.0, 5'000'000'000ULL), y);
  // A gap longer than reset_after: restarts at the sample.
  EXPECT_EQ(f.update(7.0, 7'000'000'000ULL), 7.0);
  // Time going backwards: restarts too.
  EXPECT_EQ(f.update(3.0, 6'000'000'000ULL), 3.0);
  // A NaN empties it.
  (void)f.update(std::nan(""), 6'100'000'000ULL);
  EXPECT_FALSE(f.has_value());
}

TEST(LowPassFilter, AttenuatesTasNoiseAsDocumented) {
  // White noise of 0.2 m/s at 10 Hz through tau = 3 s: the standard
  // deviation shrinks by about sqrt(dt / (2 tau)) = 0.13 (docs/firmware.md).
  firmware::LowPassFilter f;
  f.configure(3.0, 1'000'000'000ULL);
  std::uint64_t s = 12345;
  double sum2 = 0.0;
  int n = 0;
  for (int i = 0; i < 20000; ++i) {
    // Two uniforms -> one Gaussian (Box-Muller), own generator: deterministic.
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    const double u1 = (static_cast<double>(s >> 11U) + 1.0) / 9007199254740993.0;
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    const double u2 = static_cast<double>(s >> 11U) / 9007199254740992.0;
    const double noise = 0.2 * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
    const double y = f.update(50.0 + noise, static_cast<std::uint64_t>(i) * 100'000'000ULL);
    if (i > 300) {
      sum2 += (y - 50.0) * (y - 50.0);
      ++n;
    }
  }
  const double sd = std::sqrt(sum2 / n);
  EXPECT_NEAR(sd, 0.2 * std::sqrt(0.1 / (2.0 * 3.0 + 0.1)), 0.005);
}

// ---------------------------------------------------------------- bands and hysteresis

planner::Limits banded() {
  planner::Limits l;
  l.theta_max_rad = 20 * kDeg;
  l.beta_max_rad = 45 * kDeg;
  l.min_segment_m = 1200.0;
  l.range_m = 200000.0;
  l.band_count = 4;
  l.band_base_m = 0.0;
  l.band_step_m = 1000.0;
  for (std::size_t i = 0; i < 4; ++i) {
    l.bands[i].theta_max_rad = (30.0 - 5.0 * static_cast<double>(i)) * kDeg;
    l.bands[i].beta_max_rad = (50.0 - 3.0 * static_cast<double>(i)) * kDeg;
  }
  return l;
}

TEST(Bands, IndexFollowsThePlannerRule) {
  const planner::Limits l = banded();
  EXPECT_EQ(firmware::band_index(l, -500.0), 0U);  // below the first band
  EXPECT_EQ(firmware::band_index(l, 0.0), 0U);
  EXPECT_EQ(firmware::band_index(l, 999.999), 0U);
  EXPECT_EQ(firmware::band_index(l, 1000.0), 1U);
  EXPECT_EQ(firmware::band_index(l, 3500.0), 3U);
  EXPECT_EQ(firmware::band_index(l, 90000.0), 3U);  // above the last
  EXPECT_EQ(firmware::band_index(l, std::nan("")), 0U);
  planner::PreparedLimits p;
  ASSERT_EQ(p.prepare(l), planner::LimitsStatus::kOk);
  for (double z = -100.0; z < 5000.0; z += 37.0) {
    EXPECT_EQ(firmware::band_index(l, z), p.band_of(z)) << z;  // the planner's own lookup
  }
}

TEST(Hysteresis, OnlyBandsInsideTheBoxAndBeyondTheThresholdsCount) {
  const firmware::LimitsHysteresis h{};  // 0.5 deg, 1 deg, 10 m, 5 %
  const planner::Limits ref = banded();
  planner::Limits now = ref;
  EXPECT_FALSE(firmware::limits_differ(now, ref, h, 0.0, 3000.0));
  now.bands[1].theta_max_rad += 0.49 * kDeg;
  now.bands[2].beta_max_rad -= 0.99 * kDeg;
  now.min_segment_m += 9.0;
  now.range_m *= 0.951;
  EXPECT_FALSE(firmware::limits_differ(now, ref, h, 0.0, 3000.0));
  now.bands[1].theta_max_rad += 0.02 * kDeg;
  EXPECT_TRUE(firmware::limits_differ(now, ref, h, 0.0, 3000.0));
  // A band outside the flight box does not matter.
  now = ref;
  now.bands[3].theta_max_rad -= 5.0 * kDeg;
  EXPECT_FALSE(firmware::limits_differ(now, ref, h, 0.0, 2500.0));
  EXPECT_TRUE(firmware::limits_differ(now, ref, h, 0.0, 3000.0));
  // The range threshold is relative to the reference.
  now = ref;
  now.range_m = ref.range_m * 0.94;
  EXPECT_TRUE(firmware::limits_differ(now, ref, h, 0.0, 3000.0));
  now = ref;
  now.min_segment_m += 11.0;
  EXPECT_TRUE(firmware::limits_differ(now, ref, h, 0.0, 3000.0));
  // A different layout, a NaN: changed.
  now = ref;
  now.band_step_m = 500.0;
  EXPECT_TRUE(firmware::limits_differ(now, ref, h, 0.0, 3000.0));
  now = ref;
  now.bands[0].beta_max_rad = std::nan("");
  EXPECT_TRUE(firmware::limits_differ(now, ref, h, 0.0, 3000.0));
  // Without bands the scalars are compared.
  planner::Limits a = ref;
  a.band_count = 0;
  planner::Limits b = a;
  b.beta_max_rad += 0.9 * kDeg;
  EXPECT_FALSE(firmware::limits_differ(b, a, h, 0.0, 3000.0));
  b.theta_max_rad += 0.6 * kDeg;
  EXPECT_TRUE(firmware::limits_differ(b, a, h, 0.0, 3000.0));
  EXPECT_TRUE(firmware::valid(h));
  firmware::LimitsHysteresis bad = h;
  bad.range_fraction = 1.0;
  EXPECT_FALSE(firmware::valid(bad));
  bad = h;
  bad.theta_rad = -1.0;
  EXPECT_FALSE(firmware::valid(bad));
}

TEST(Hysteresis, PlansAreMadeInsideTheLimitsByTheMargin) {
  const firmware::LimitsHysteresis hyst{};  // 0.5 deg, 1 deg
  const firmware::PlanningMargin h{};       // the same by default
  EXPECT_EQ(h.theta_rad, hyst.theta_rad);
  EXPECT_EQ(h.beta_rad, hyst.beta_rad);
  EXPECT_TRUE(firmware::valid(h));
  firmware::PlanningMargin bad = h;
  bad.beta_rad = std::nan("");
  EXPECT_FALSE(firmware::valid(bad));
  bad = h;
  bad.theta_rad = -0.1;
  EXPECT_FALSE(firmware::valid(bad));
  planner::Limits now = banded();
  now.bands[0].theta_max_rad = 0.6 * kDeg;  // smaller than twice the margin: halved instead
  now.bands[1].beta_max_rad = 0.0;
  const planner::Limits p = firmware::with_planning_margin(now, h);
  EXPECT_DOUBLE_EQ(p.theta_max_rad, now.theta_max_rad - h.theta_rad);
  EXPECT_DOUBLE_EQ(p.beta_max_rad, now.beta_max_rad - h.beta_rad);
  EXPECT_DOUBLE_EQ(p.bands[0].theta_max_rad, 0.3 * kDeg);
  EXPECT_DOUBLE_EQ(p.bands[1].beta_max_rad, 0.0);
  for (std::size_t i = 1; i < now.band_count; ++i) {
    EXPECT_DOUBLE_EQ(p.bands[i].theta_max_rad, now.bands[i].theta_max_rad - h.theta_rad) << i;
  }
  for (std::size_t i = 2; i < now.band_count; ++i) {
    EXPECT_DOUBLE_EQ(p.bands[i].beta_max_rad, now.bands[i].beta_max_rad - h.beta_rad) << i;
  }
  EXPECT_EQ(p.band_count, now.band_count);
  EXPECT_EQ(p.min_segment_m, now.min_segment_m);
  EXPECT_EQ(p.range_m, now.range_m);
  // The point: limits that drift by less than the hysteresis (no replan)
  // still contain every angle the plan was allowed.
  planner::Limits drift = now;
  for (std::size_t i = 0; i < now.band_count; ++i) {
    drift.bands[i].theta_max_rad -= 0.49 * kDeg;
    drift.bands[i].beta_max_rad -= 0.99 * kDeg;
  }
  ASSERT_FALSE(firmware::limits_differ(drift, now, hyst, 0.0, 3000.0));
  for (std::size_t i = 1; i < now.band_count; ++i) {
    EXPECT_LE(p.bands[i].theta_max_rad, drift.bands[i].theta_max_rad) << i;
  }
  for (std::size_t i = 2; i < now.band_count; ++i) {
    EXPECT_LE(p.bands[i].beta_max_rad, drift.bands[i].beta_max_rad) << i;
  }
}

TEST(Reasons, BusReasonPriority) {
  namespace r = firmware::replan_reason;
  using hal::native::ReplanReason;
  EXPECT_EQ(firmware::to_bus_reason(r::kStartOfFlight | r::kNewGoal), ReplanReason::kStartOfFlight);
  EXPECT_EQ(firmware::to_bus_reason(r::kNewGoal | r::kLimitsChanged), ReplanReason::kNewGoal);
  EXPECT_EQ(firmware::to_bus_reason(r::kRouteViolates | r::kFallbackEntered), ReplanReason::kRouteViolatesLimits);
  EXPECT_EQ(firmware::to_bus_reason(r::kFallbackEntered | r::kLimitsChanged), ReplanReason::kFallbackEntered);
  EXPECT_EQ(firmware::to_bus_reason(r::kFallbackLeft), ReplanReason::kLimitsChanged);
  EXPECT_EQ(firmware::to_bus_reason(r::kRetry), ReplanReason::kLimitsChanged);
  EXPECT_EQ(firmware::to_bus_reason(r::kOperatorRequest), ReplanReason::kOperatorRequest);
  EXPECT_EQ(firmware::to_bus_reason(r::kLimitsChanged | r::kOperatorRequest), ReplanReason::kLimitsChanged);
  for (std::size_t i = 0; i < r::kCount; ++i) {
    EXPECT_STRNE(firmware::replan_reason_name(i), "unknown");
  }
}

// ---------------------------------------------------------------- configuration

// A port that never has anything (init only needs the interface).
class NullPort final : public hal::CanPort {
 public:
  hal::TxStatus send(const hal::CanFrame&) noexcept override { return hal::TxStatus::kOk; }
  hal::RxStatus receive(hal::CanFrame&) noexcept override { return hal::RxStatus::kEmpty; }
  [[nodiscard]] const hal::PortCounters& counters() const noexcept override { return c_; }
  [[nodiscard]] hal::BusState bus_state() const noexcept override { return hal::BusState::kErrorActive; }
  void note_tx_dropped() noexcept override { ++c_.tx_dropped; }

 private:
  hal::PortCounters c_{};
};

firmware::AppConfig valid_config() {
  firmware::AppConfig c;
  firmware_test::fill_seed_uav1_profile(c.profile);
  (void)c.world.set_box({0, 8000, 0, 8000, 0, 3000});
  (void)c.world.set_clearance(100.0);
  (void)c.world.add_peak({3000, 4000, 3000, 1500});
  return c;
}

firmware::App g_app;

TEST(Config, EveryProblemHasItsStatus) {
  using firmware::InitStatus;
  ASSERT_EQ(firmware::check_config(valid_config()), InitStatus::kOk);
  auto with = [](auto edit) {
    firmware::AppConfig c = valid_config();
    edit(c);
    return firmware::check_config(c);
  };
  EXPECT_EQ(with([](auto& c) { c.telemetry.port_count = 0; }), InitStatus::kNoPorts);
  EXPECT_EQ(with([](auto& c) { c.telemetry.port_count = 9; }), InitStatus::kTooManyPorts);
  EXPECT_EQ(with([](auto& c) { c.tx_port = 1; }), InitStatus::kBadTxPort);
  EXPECT_EQ(with([](auto& c) { c.telemetry.ports[0].native = false; c.telemetry.ports[0].dronecan = true; }),
            InitStatus::kBadTxPort);
  EXPECT_EQ(with([](auto& c) { c.telemetry.native.base_id = 0x301; }), InitStatus::kBadTelemetryConfig);
  EXPECT_EQ(with([](auto& c) { c.profile.airframe.wing_area_m2 = -1.0; }), InitStatus::kBadProfile);
  EXPECT_EQ(with([](auto& c) { (void)c.world.set_box({0, 60000, 0, 8000, 0, 3000}); }), InitStatus::kBadWorld);
  EXPECT_EQ(with([](auto& c) { (void)c.world.set_box({0, 8000, 0, 8000, 0, 8000}); }), InitStatus::kBadWorld);
  EXPECT_EQ(with([](auto& c) { c.plan_ops_per_step = 0; }), InitStatus::kBadBudget);
  EXPECT_EQ(with([](auto& c) { c.rx_frames_per_port = 0; }), InitStatus::kBadBudget);
  EXPECT_EQ(with([](auto& c) { c.rx_frames_per_port = firmware::kMaxRxFramesPerPort + 1U; }), InitStatus::kBadBudget);
  EXPECT_EQ(with([](auto& c) { c.hysteresis.beta_rad = std::nan(""); }), InitStatus::kBadHysteresis);
  EXPECT_EQ(with([](auto& c) { c.tas_filter_tau_s = 0.0; }), InitStatus::kBadFilter);
  EXPECT_EQ(with([](auto& c) { c.route_rebroadcast_ns = 0; }), InitStatus::kBadTiming);
  EXPECT_EQ(with([](auto& c) { c.start_lift_m = -1.0; }), InitStatus::kBadTiming);
  EXPECT_EQ(with([](auto& c) { c.has_default_goal = true; c.default_goal_m = {1.0, std::nan(""), 2.0}; }),
            InitStatus::kBadGoal);
  EXPECT_EQ(with([](auto& c) {
              c.coord_frame = hal::native::CoordFrame::kEnuFromOrigin;
              c.origin = {91.0, 0.0};
            }),
            InitStatus::kBadOrigin);
  EXPECT_EQ(with([](auto& c) { c.route_tx.frames_per_pump = 0; }), InitStatus::kBadRouteTx);
  for (int s = 0; s <= static_cast<int>(InitStatus::kBadRouteTx); ++s) {
    EXPECT_STRNE(firmware::to_string(static_cast<InitStatus>(s)), "unknown");
  }
}

TEST(Config, InitChecksThePortsAndStepRefusesUntilConfigured) {
  using firmware::InitStatus;
  NullPort p0;
  NullPort p1;
  std::array<hal::CanPort*, 1> one{&p0};
  std::array<hal::CanPort*, 2> two{&p0, &p1};
  std::array<hal::CanPort*, 1> null_port{nullptr};
  EXPECT_EQ(g_app.init(valid_config(), std::span<hal::CanPort* const>{}, nullptr), InitStatus::kNoPorts);
  EXPECT_EQ(g_app.init(valid_config(), null_port, nullptr), InitStatus::kNullPort);
  EXPECT_EQ(g_app.init(valid_config(), two, nullptr), InitStatus::kPortCountMismatch);
  EXPECT_FALSE(g_app.configured());
  EXPECT_EQ(g_app.step(1), firmware::StepResult::kNotConfigured);
  EXPECT_EQ(g_app.service_rx(1), firmware::StepResult::kNotConfigured);
  firmware::AppConfig c = valid_config();
  c.planner.max_labels = 60000;  // above the planner's label capacity
  EXPECT_EQ(g_app.init(c, one, nullptr), InitStatus::kBadPlannerConfig);
  c = valid_config();
  c.planner.clearance_margin_m = 0.1;
  ASSERT_EQ(g_app.init(c, one, nullptr), InitStatus::kOk);
  // The margin is raised to cover the transfer's quantisation.
  EXPECT_EQ(g_app.config().planner.clearance_margin_m, c.min_clearance_margin_m);
  EXPECT_EQ(g_app.step(1'000'000'000ULL), firmware::StepResult::kOk);
  // Time going backwards is counted and replaced by the last time.
  EXPECT_EQ(g_app.step(500'000'000ULL), firmware::StepResult::kOk);
  EXPECT_EQ(g_app.counters().clock_regressions, 1U);
  EXPECT_EQ(g_app.uptime_ns(), 0U);
  // Nothing received: fallback limits, DEGRADED, and still no plan.
  EXPECT_EQ(g_app.limits_mode(), firmware::LimitsMode::kFallback);
  EXPECT_EQ(g_app.state(), hal::native::PlannerState::kDegraded);
  EXPECT_EQ(g_app.counters().replans_started, 0U);
}

}  // namespace
