// Engine-out detection (firmware/engine_out.hpp) on scripted telemetry: the
// debounce, one indication alone, a spurious episode, a partial power loss,
// stale inputs, and a restart. The expectations are the rule as the header
// states it (two of three indications for confirm_ns; all three "running"
// for restart_ns), written out here against the clock.
#include <gtest/gtest.h>

#include <memory>

#include "firmware/engine_out.hpp"
#include "seed_profile.hpp"

namespace {

using engine_monitor::EngineState;
using engine_monitor::Quantity;
using engine_monitor::QuantityValidity;
using firmware::kMs;
using firmware::kS;

struct Fixture {
  std::unique_ptr<firmware::AppConfig> cfg = std::make_unique<firmware::AppConfig>();
  firmware::AppCounters counters{};
  firmware::Logger log{};  // no sink: logging is off
  std::unique_ptr<firmware::EngineOut> eo = std::make_unique<firmware::EngineOut>();
  engine_monitor::TelemetryState s{};

  Fixture() {
    firmware::AppConfig& c = *cfg;
    firmware_test::fill_seed_uav1_profile(c.profile);
    EXPECT_TRUE(firmware::valid(c.engine_out));
    eo->reset(c, counters, log);
    // Sea level ISA: the model's available power is the rated 22 kW.
    set(Quantity::kStaticPressure, 101325.0);
    s.static_pressure_pa = 101325.0;
    set(Quantity::kOat, 288.15);
    s.oat_k = 288.15;
    healthy();
  }
  void set(Quantity q, double, QuantityValidity v = QuantityValidity::kFresh) {
    s.meta[engine_monitor::to_index(q)].validity = v;
    s.meta[engine_monitor::to_index(q)].has_value = true;
  }
  void healthy() {
    s.engine_state = EngineState::kRunning;
    s.engine_speed_rpm = 5200.0;
    s.available_power_w = 20000.0;
    set(Quantity::kEngineState, 0.0);
    set(Quantity::kEngineSpeed, 0.0);
    set(Quantity::kAvailablePower, 0.0);
  }
  void failed() {
    s.engine_state = EngineState::kFault;
    s.engine_speed_rpm = 0.0;
    s.available_power_w = 0.0;
  }
  // Runs detect() every 50 ms (the 20 Hz loop) from t0 for `dur_ns`;
  // returns the time it first said true (0: never).
  std::uint64_t run(std::uint64_t t0, std::uint64_t dur_ns) {
    for (std::uint64_t t = t0; t <= t0 + dur_ns; t += 50 * kMs) {
      if (eo->detect(s, t)) {
        return t;
      }
    }
    return 0;
  }
};

TEST(EngineOutDetection, ConfirmedAfterTheDebounceTime) {
  Fixture f;
  EXPECT_EQ(f.run(1 * kS, 2 * kS), 0U);  // healthy: nothing
  f.failed();
  const std::uint64_t t0 = 10 * kS;
  const std::uint64_t confirm = f.cfg->engine_out.confirm_ns;
  const std::uint64_t at = f.run(t0, 5 * kS);
  ASSERT_NE(at, 0U);
  EXPECT_GE(at - t0, confirm);             // not earlier than the debounce time
  EXPECT_LT(at - t0, confirm + 50 * kMs);  // and within one cycle of it
  EXPECT_TRUE(f.eo->active());
  EXPECT_EQ(f.eo->detected_ns(), at);
  EXPECT_EQ(f.counters.engine_out_detections, 1U);
  EXPECT_EQ(f.counters.engine_out_evidence_rejected, 0U);
  // Already active: detect() says nothing more.
  EXPECT_EQ(f.run(at + 50 * kMs, 1 * kS), 0U);
}

// Two of the three indications are enough (e.g. the state message lost).
TEST(EngineOutDetection, TwoIndicationsWithoutTheStateMessage) {
  Fixture f;
  f.failed();
  f.set(Quantity::kEngineState, 0.0, QuantityValidity::kStale);
  EXPECT_NE(f.run(1 * kS, 2 * kS), 0U);
}

// One indication alone, however long: a failed sensor, not an engine failure.
TEST(EngineOutDetection, OneIndicationAloneNever) {
  {
    Fixture f;
    f.s.engine_speed_rpm = 0.0;  // the speed sensor reads 0, state and power say running
    EXPECT_EQ(f.run(1 * kS, 20 * kS), 0U);
  }
  {
    Fixture f;
    f.s.engine_state = EngineState::kFault;  // the ECU flags a fault, the engine still turns and gives power
    EXPECT_EQ(f.run(1 * kS, 20 * kS), 0U);
    EXPECT_FALSE(f.eo->active());
    EXPECT_EQ(f.counters.engine_out_detections, 0U);
  }
}

// Stale or missing values are not evidence: a failed state and speed that
// stopped arriving do not confirm a failure.
TEST(EngineOutDetection, StaleValuesAreNoEvidence) {
  Fixture f;
  f.failed();
  f.set(Quantity::kEngineState, 0.0, QuantityValidity::kStale);
  f.set(Quantity::kEngineSpeed, 0.0, QuantityValidity::kStale);
  f.set(Quantity::kAvailablePower, 0.0, QuantityValidity::kNotAvailable);
  EXPECT_EQ(f.run(1 * kS, 10 * kS), 0U);
}

// A spurious episode shorter than the debounce is counted and forgotten;
// a break in the evidence restarts the debounce.
TEST(EngineOutDetection, SpuriousEpisodeRejected) {
  Fixture f;
  const std::uint64_t confirm = f.cfg->engine_out.confirm_ns;
  f.failed();
  EXPECT_EQ(f.run(1 * kS, confirm - 150 * kMs), 0U);
  f.healthy();
  EXPECT_EQ(f.run(2 * kS, 1 * kS), 0U);
  EXPECT_EQ(f.counters.engine_out_evidence_rejected, 1U);
  // Two short episodes with one good sample between: no sum of the two.
  f.failed();
  EXPECT_EQ(f.run(5 * kS, confirm - 150 * kMs), 0U);
  f.healthy();
  EXPECT_FALSE(f.eo->detect(f.s, 5 * kS + confirm - 50 * kMs));
  f.failed();
  const std::uint64_t t1 = 5 * kS + confirm;
  const std::uint64_t at = f.run(t1, 3 * kS);
  EXPECT_EQ(f.counters.engine_out_evidence_rejected, 2U);
  ASSERT_NE(at, 0U);
  EXPECT_GE(at - t1, confirm);  // the debounce from the second episode's start
}

// A partial power loss (30 %): the engine runs at speed with most of its
// power: no indication; the application goes on replanning under the limits.
TEST(EngineOutDetection, PartialPowerLossIsNotEngineOut) {
  Fixture f;
  f.s.available_power_w = 0.7 * 22000.0;
  f.s.engine_speed_rpm = 4300.0;
  EXPECT_EQ(f.run(1 * kS, 20 * kS), 0U);
  // Even a deep loss with the engine still turning is one indication only.
  f.s.available_power_w = 0.03 * 22000.0;
  EXPECT_EQ(f.run(30 * kS, 20 * kS), 0U);
  EXPECT_EQ(f.counters.engine_out_evidence_rejected, 0U);
}

// A restart: the engine running again (state, speed, power) for restart_ns ends
// the mode; shorter, or with one of the three missing, it does not. Then a new
// failure is detected again.
TEST(EngineOutDetection, RestartEndsTheModeAfterItsDebounce) {
  Fixture f;
  f.failed();
  const std::uint64_t at = f.run(1 * kS, 2 * kS);
  ASSERT_NE(at, 0U);
  const std::uint64_t restart = f.cfg->engine_out.restart_ns;
  // Running, but the power not back (a windmilling engine with the ECU's state RUNNING).
  f.healthy();
  f.s.available_power_w = 0.1 * 22000.0;
  for (std::uint64_t t = 5 * kS; t < 5 * kS + 2 * restart; t += 50 * kMs) {
    EXPECT_FALSE(f.eo->detect_restart(f.s, t));
  }
  // Running for less than restart_ns, then a stumble.
  f.healthy();
  for (std::uint64_t t = 20 * kS; t < 20 * kS + restart - 100 * kMs; t += 50 * kMs) {
    EXPECT_FALSE(f.eo->detect_restart(f.s, t));
  }
  f.s.engine_speed_rpm = 800.0;
  EXPECT_FALSE(f.eo->detect_restart(f.s, 20 * kS + restart));
  EXPECT_TRUE(f.eo->active());
  // Running for restart_ns: the mode ends.
  f.healthy();
  const std::uint64_t t0 = 40 * kS;
  std::uint64_t ended = 0;
  for (std::uint64_t t = t0; t <= t0 + 2 * restart && ended == 0; t += 50 * kMs) {
    ended = f.eo->detect_restart(f.s, t) ? t : 0;
  }
  ASSERT_NE(ended, 0U);
  EXPECT_GE(ended - t0, restart);
  EXPECT_LT(ended - t0, restart + 50 * kMs);
  EXPECT_FALSE(f.eo->active());
  EXPECT_EQ(f.counters.engine_out_restarts, 1U);
  // The engine fails again: detected again, after the debounce.
  f.failed();
  const std::uint64_t again = f.run(60 * kS, 2 * kS);
  ASSERT_NE(again, 0U);
  EXPECT_GE(again - 60 * kS, f.cfg->engine_out.confirm_ns);
  EXPECT_EQ(f.counters.engine_out_detections, 2U);
}

TEST(EngineOutDetection, DisabledNeverDetects) {
  Fixture f;
  f.cfg->engine_out.enabled = false;
  f.failed();
  EXPECT_EQ(f.run(1 * kS, 10 * kS), 0U);
}

TEST(EngineOutConfig, OutOfRangeIsInvalid) {
  firmware::EngineOutConfig c;
  EXPECT_TRUE(firmware::valid(c));
  c.confirm_ns = 0;
  EXPECT_FALSE(firmware::valid(c));
  c = firmware::EngineOutConfig{};
  c.restart_power_fraction = c.out_power_fraction;  // no hysteresis
  EXPECT_FALSE(firmware::valid(c));
  c = firmware::EngineOutConfig{};
  c.glide.final_length_m = -1.0;
  EXPECT_FALSE(firmware::valid(c));
}

}  // namespace
