#pragma once
// The fixture the monitor tests share: a TelemetryMonitor on the two-bus
// configuration (telemetry_test::two_bus_config), a manual clock at 10 s, and
// a native encoder with its per-message counters. Each test file adds its own
// frame builders (what they accept from the encoder differs).
#include <gtest/gtest.h>

#include <cstdint>

#include "engine_monitor/telemetry_monitor.hpp"
#include "hal/clock.hpp"
#include "hal/protocol/native.hpp"
#include "telemetry_test_support.hpp"

namespace telemetry_test {

class MonitorFixture : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(mon.init(two_bus_config()), engine_monitor::ConfigStatus::kOk); }
  engine_monitor::FrameStatus feed(const hal::CanFrame& f, std::uint8_t port = 0) {
    return mon.on_frame(port, f, clock.now_ns());
  }
  void update() { mon.update(clock.now_ns()); }

  engine_monitor::TelemetryMonitor mon;
  hal::ManualClock clock{10 * kS};
  hal::native::Codec codec;
  hal::native::TxCounters counters;
};

}  // namespace telemetry_test
