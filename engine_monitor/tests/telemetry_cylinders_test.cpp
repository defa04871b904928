// Issue 12: one implausible cylinder must not void the others. The DroneCAN
// ICE status carries CHT and EGT per cylinder; the monitor reports their
// maximum. A cylinder outside the plausibility range is counted and left out
// of the maximum over the valid ones (before: the maximum was taken first, so
// one cylinder at 65504 K made cht_max_k invalid for the whole engine).
// The transfers are built here from the Appendix A vector (45-byte payload,
// one cylinder at 453 K CHT, 973 K EGT) with extra cylinders appended.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "engine_monitor/dronecan.hpp"
#include "engine_monitor/telemetry_monitor.hpp"
#include "hal/clock.hpp"
#include "telemetry_test_support.hpp"

namespace {

namespace dc = engine_monitor::dronecan;
using engine_monitor::FrameStatus;
using engine_monitor::Quantity;
using engine_monitor::TelemetryMessage;
using engine_monitor::TelemetryMonitor;
using telemetry_test::kMs;
using telemetry_test::kS;

// The Appendix A transfer's payload (without the 2 CRC bytes).
std::vector<std::uint8_t> appendix_payload() {
  std::vector<std::uint8_t> bytes;
  for (const hal::CanFrame& f : telemetry_test::appendix_a_ice_status()) {
    bytes.insert(bytes.end(), f.data.begin(), f.data.begin() + f.len - 1);  // without the tail byte
  }
  return std::vector<std::uint8_t>(bytes.begin() + 2, bytes.end());
}

// binary16 codes (little-endian in the payload): 65504 = largest finite half.
constexpr std::uint16_t kHalf65504 = 0x7BFF;
constexpr std::uint16_t kHalf470 = 0x5F58;   // 470.0 (a hotter, valid cylinder)
constexpr std::uint16_t kHalf1000 = 0x63D0;  // 1000.0

// Appends a cylinder: Appendix A's cylinder 0 with the given CHT and EGT codes.
void add_cylinder(std::vector<std::uint8_t>& payload, std::uint16_t cht, std::uint16_t egt) {
  const std::size_t c0 = dc::kIceStatusFixedBytes;
  std::vector<std::uint8_t> cyl(payload.begin() + static_cast<std::ptrdiff_t>(c0),
                                payload.begin() + static_cast<std::ptrdiff_t>(c0 + dc::kCylinderStatusBytes));
  cyl[4] = static_cast<std::uint8_t>(cht & 0xFFU);
  cyl[5] = static_cast<std::uint8_t>(cht >> 8U);
  cyl[6] = static_cast<std::uint8_t>(egt & 0xFFU);
  cyl[7] = static_cast<std::uint8_t>(egt >> 8U);
  payload.insert(payload.end(), cyl.begin(), cyl.end());
}

// A multi-frame transfer (CRC first, 7 bytes per frame, toggle from 0), the
// id of the Appendix A frames (priority 16, type 1120, node 20).
std::vector<hal::CanFrame> frames_of(const std::vector<std::uint8_t>& payload, std::uint8_t tid) {
  const std::uint16_t crc = dc::transfer_crc(dc::kIceStatusSignature, payload);
  std::vector<std::uint8_t> stream = {static_cast<std::uint8_t>(crc & 0xFFU), static_cast<std::uint8_t>(crc >> 8U)};
  stream.insert(stream.end(), payload.begin(), payload.end());
  std::vector<hal::CanFrame> out;
  bool toggle = false;
  for (std::size_t at = 0; at < stream.size(); at += 7) {
    hal::CanFrame f;
    f.id = telemetry_test::appendix_a_ice_status()[0].id;
    const std::size_t n = std::min<std::size_t>(7, stream.size() - at);
    for (std::size_t i = 0; i < n; ++i) {
      f.data[i] = stream[at + i];
    }
    f.data[n] = dc::make_tail(at == 0, at + 7 >= stream.size(), toggle, tid);
    f.len = static_cast<std::uint8_t>(n + 1);
    toggle = !toggle;
    out.push_back(f);
  }
  return out;
}

struct Rig {
  TelemetryMonitor mon;
  hal::ManualClock clock{10 * kS};
  Rig() { EXPECT_EQ(mon.init(telemetry_test::two_bus_config()), engine_monitor::ConfigStatus::kOk); }
  FrameStatus feed_transfer(const std::vector<std::uint8_t>& payload, std::uint8_t tid) {
    FrameStatus last = FrameStatus::kPartial;
    for (const hal::CanFrame& f : frames_of(payload, tid)) {
      last = mon.on_frame(0, f, clock.now_ns());
      clock.advance_ns(kMs);
    }
    mon.update(clock.now_ns());
    return last;
  }
  std::uint64_t rejected() const { return mon.counters(TelemetryMessage::kDroneCanIceStatus).range_rejected; }
};

TEST(DroneCanCylinders, TheBuiltTransferReproducesTheAppendixVector) {
  Rig rig;
  ASSERT_EQ(rig.feed_transfer(appendix_payload(), 5), FrameStatus::kAccepted);
  EXPECT_DOUBLE_EQ(rig.mon.state().cht_max_k, 453.0);
  EXPECT_DOUBLE_EQ(rig.mon.state().egt_max_k, 973.0);
  EXPECT_EQ(rig.rejected(), 0U);
}

TEST(DroneCanCylinders, AnImplausibleCylinderIsCountedAndLeftOut) {
  Rig rig;
  std::vector<std::uint8_t> p = appendix_payload();
  add_cylinder(p, kHalf65504, kHalf1000);  // CHT 65504 K: a broken sensor
  add_cylinder(p, kHalf470, kHalf65504);   // EGT 65504 K on another cylinder
  ASSERT_EQ(rig.feed_transfer(p, 6), FrameStatus::kAccepted);
  // The maxima over the valid cylinders: CHT 470 (cylinder 2), EGT 1000 (cylinder 1).
  EXPECT_DOUBLE_EQ(rig.mon.state().cht_max_k, 470.0);
  EXPECT_DOUBLE_EQ(rig.mon.state().egt_max_k, 1000.0);
  EXPECT_EQ(rig.mon.state().info(Quantity::kChtMax).validity, engine_monitor::QuantityValidity::kFresh);
  EXPECT_EQ(rig.rejected(), 2U);  // one CHT, one EGT
  EXPECT_EQ(rig.mon.fault_summary().range_rejected, 2U);
}

TEST(DroneCanCylinders, WhenEveryCylinderIsImplausibleTheQuantityIsRejectedOnce) {
  Rig rig;
  ASSERT_EQ(rig.feed_transfer(appendix_payload(), 5), FrameStatus::kAccepted);  // a valid reading first
  std::vector<std::uint8_t> p = appendix_payload();
  // Cylinder 0 itself broken: CHT 65504 K, the only cylinder.
  p[dc::kIceStatusFixedBytes + 4] = kHalf65504 & 0xFFU;
  p[dc::kIceStatusFixedBytes + 5] = kHalf65504 >> 8U;
  ASSERT_EQ(rig.feed_transfer(p, 6), FrameStatus::kAccepted);
  EXPECT_EQ(rig.rejected(), 1U);
  // Nothing valid this time: the last valid value stays and ages (not replaced by 65504).
  EXPECT_DOUBLE_EQ(rig.mon.state().cht_max_k, 453.0);
  EXPECT_DOUBLE_EQ(rig.mon.state().egt_max_k, 973.0);
}

}  // namespace
