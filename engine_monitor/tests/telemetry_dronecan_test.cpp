// DroneCAN decoder: float16, ids, signature seeds, the Appendix A golden
// vectors, payload decoders, and every reassembly fault.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "engine_monitor/dronecan.hpp"
#include "telemetry_test_support.hpp"

namespace dc = engine_monitor::dronecan;
using telemetry_test::appendix_a_ice_status;
using telemetry_test::kMs;
using telemetry_test::kS;
using telemetry_test::parse_cansend;
using telemetry_test::with_transfer_id;

namespace {

// Second implementation of binary16 from its definition (value formula with
// ldexp), to check every one of the 65536 codes.
double half_reference(std::uint16_t h) {
  const int sign = (h & 0x8000U) != 0U ? -1 : 1;
  const int e = (h >> 10U) & 0x1F;
  const int m = h & 0x3FF;
  if (e == 0) {
    return sign * std::ldexp(static_cast<double>(m), -24);
  }
  if (e == 31) {
    return m == 0 ? sign * std::numeric_limits<double>::infinity() : std::numeric_limits<double>::quiet_NaN();
  }
  return sign * std::ldexp(1.0 + m / 1024.0, e - 15);
}

struct Feed {
  dc::Reassembler r;
  dc::Transfer t;
  std::vector<dc::RxStatus> statuses;
  std::vector<std::uint8_t> last_payload;

  dc::RxStatus push(const hal::CanFrame& f, std::uint64_t now_ns, std::uint64_t sig = dc::kIceStatusSignature) {
    dc::MessageId id;
    EXPECT_EQ(dc::parse_message_id(f.id, id), dc::IdStatus::kOk);
    const dc::RxStatus s = r.accept(id, std::span<const std::uint8_t>(f.data.data(), f.len), sig, now_ns, t);
    statuses.push_back(s);
    if (s == dc::RxStatus::kTransferComplete) {
      last_payload.assign(t.payload.begin(), t.payload.end());
    }
    return s;
  }
  // Feeds frames 1 ms apart starting at t0; returns the last status.
  dc::RxStatus push_all(const std::vector<hal::CanFrame>& frames, std::uint64_t t0) {
    dc::RxStatus s = dc::RxStatus::kInProgress;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      s = push(frames[i], t0 + i * kMs);
    }
    return s;
  }
};

}  // namespace

TEST(DroneCanFloat16, MatchesDefinitionForEveryCode) {
  for (std::uint32_t h = 0; h <= 0xFFFFU; ++h) {
    const double ref = half_reference(static_cast<std::uint16_t>(h));
    const auto got = static_cast<double>(dc::half_to_float(static_cast<std::uint16_t>(h)));
    if (std::isnan(ref)) {
      EXPECT_TRUE(std::isnan(got)) << std::hex << h;
    } else {
      EXPECT_EQ(got, ref) << std::hex << h;
      EXPECT_EQ(std::signbit(got), (h & 0x8000U) != 0U) << std::hex << h;
    }
  }
}

TEST(DroneCanFloat16, KnownCodes) {
  EXPECT_EQ(dc::half_to_float(0x3C00), 1.0F);
  EXPECT_EQ(dc::half_to_float(0xC000), -2.0F);
  EXPECT_EQ(dc::half_to_float(0x7BFF), 65504.0F);                  // largest finite half
  EXPECT_EQ(dc::half_to_float(0x0001), std::ldexp(1.0F, -24));      // smallest subnormal
  EXPECT_EQ(dc::half_to_float(0x5C67), 281.75F);                    // Appendix A static temperature
  EXPECT_TRUE(std::isinf(dc::half_to_float(0x7C00)));
  EXPECT_TRUE(std::isnan(dc::half_to_float(0x7E00)));
}

TEST(DroneCanIds, SignatureSeedsArePublishedValues) {
  // Generated DroneCAN headers publish these seeds (docs/can-notes.md 3a, [DC-GEN]).
  EXPECT_EQ(dc::signature_crc_seed(dc::kIceStatusSignature), 0x41D9U);
  EXPECT_EQ(dc::signature_crc_seed(dc::kStaticPressureSignature), 0xEBF4U);
}

TEST(DroneCanIds, ParsesMessageIdsAndRejectsOthers) {
  dc::MessageId id;
  ASSERT_EQ(dc::parse_message_id(hal::kCanEffFlag | 0x10046014U, id), dc::IdStatus::kOk);
  EXPECT_EQ(id.priority, 16U);
  EXPECT_EQ(id.type_id, 1120U);
  EXPECT_EQ(id.source_node, 20U);
  EXPECT_EQ(dc::make_message_id(16, 1120, 20), hal::kCanEffFlag | 0x10046014U);
  EXPECT_EQ(dc::parse_message_id(0x310U, id), dc::IdStatus::kNotExtended);
  EXPECT_EQ(dc::parse_message_id(hal::kCanEffFlag | 0x10046094U, id), dc::IdStatus::kService);  // bit 7
  EXPECT_EQ(dc::parse_message_id(hal::kCanEffFlag | 0x10046000U, id), dc::IdStatus::kAnonymous);
  EXPECT_EQ(dc::parse_message_id(hal::kCanEffFlag | hal::kCanRtrFlag | 0x10046014U, id),
            dc::IdStatus::kRemoteOrError);
}

TEST(DroneCanIds, TailByte) {
  const dc::TailByte t = dc::parse_tail(0x85);
  EXPECT_TRUE(t.start_of_transfer);
  EXPECT_FALSE(t.end_of_transfer);
  EXPECT_FALSE(t.toggle);
  EXPECT_EQ(t.transfer_id, 5U);
  EXPECT_EQ(dc::make_tail(false, true, false, 5), 0x45U);
  EXPECT_EQ(dc::make_tail(true, true, false, 0), 0xC0U);
}

TEST(DroneCanGolden, AppendixAIceStatus) {
  Feed feed;
  const auto& frames = appendix_a_ice_status();
  for (std::size_t i = 0; i + 1 < frames.size(); ++i) {
    EXPECT_EQ(feed.push(frames[i], kS + i * kMs), dc::RxStatus::kInProgress);
  }
  ASSERT_EQ(feed.push(frames.back(), kS + 10 * kMs), dc::RxStatus::kTransferComplete);
  EXPECT_EQ(feed.t.transfer_id, 5U);
  EXPECT_EQ(feed.t.id.source_node, 20U);
  ASSERT_EQ(feed.last_payload.size(), 45U);  // 35 fixed + one cylinder

  dc::IceStatus s;
  ASSERT_EQ(dc::decode_ice_status(feed.last_payload, s), dc::PayloadStatus::kOk);
  // Published content of the vector (docs/can-notes.md Appendix A).
  EXPECT_EQ(s.state, 2U);
  EXPECT_EQ(s.flags, dc::ice_flag::kTemperatureSupported);
  EXPECT_EQ(s.engine_load_percent, 55U);
  EXPECT_EQ(s.engine_speed_rpm, 5200U);
  EXPECT_TRUE(std::isnan(s.spark_dwell_time_ms));
  EXPECT_EQ(s.atmospheric_pressure_kpa, 90.0F);
  EXPECT_EQ(s.intake_manifold_pressure_kpa, 85.0F);
  EXPECT_EQ(s.intake_manifold_temperature_k, 300.0F);
  EXPECT_TRUE(std::isnan(s.coolant_temperature_k));
  EXPECT_EQ(s.oil_pressure_kpa, 350.0F);
  EXPECT_EQ(s.oil_temperature_k, 368.0F);
  EXPECT_EQ(s.fuel_pressure_kpa, 300.0F);
  EXPECT_EQ(s.fuel_consumption_rate_cm3pm, 250.0F);
  EXPECT_EQ(s.estimated_consumed_fuel_volume_cm3, 1200.0F);
  EXPECT_EQ(s.throttle_position_percent, 62U);
  EXPECT_EQ(s.ecu_index, 0U);
  EXPECT_EQ(s.spark_plug_usage, 3U);
  ASSERT_EQ(s.cylinder_count, 1U);
  EXPECT_EQ(s.cylinders[0].ignition_timing_deg, 25.0F);
  EXPECT_TRUE(std::isnan(s.cylinders[0].injection_time_ms));
  EXPECT_EQ(s.cylinders[0].cylinder_head_temperature_k, 453.0F);
  EXPECT_EQ(s.cylinders[0].exhaust_gas_temperature_k, 973.0F);
  EXPECT_TRUE(std::isnan(s.cylinders[0].lambda_coefficient));
  EXPECT_EQ(feed.r.counters().transfers, 1U);
  EXPECT_EQ(feed.r.counters().multi_frame_transfers, 1U);
  EXPECT_EQ(feed.r.counters().malformed(), 0U);
}

TEST(DroneCanGolden, AppendixAAirData) {
  Feed feed;
  ASSERT_EQ(feed.push(parse_cansend("10040415#4D89AF470044C0"), kS, dc::kStaticPressureSignature),
            dc::RxStatus::kTransferComplete);
  dc::StaticPressure p;
  ASSERT_EQ(dc::decode_static_pressure(feed.last_payload, p), dc::PayloadStatus::kOk);
  EXPECT_EQ(p.static_pressure_pa, 89874.6F);
  EXPECT_EQ(p.static_pressure_variance_pa2, 4.0F);

  ASSERT_EQ(feed.push(parse_cansend("10040515#675C0034C0"), kS + kMs, dc::kStaticTemperatureSignature),
            dc::RxStatus::kTransferComplete);
  dc::StaticTemperature t;
  ASSERT_EQ(dc::decode_static_temperature(feed.last_payload, t), dc::PayloadStatus::kOk);
  EXPECT_EQ(t.static_temperature_k, 281.75F);  // 281.65 K in float16
  EXPECT_EQ(t.static_temperature_variance_k2, 0.25F);
}

TEST(DroneCanPayload, RejectsBadLengths) {
  std::vector<std::uint8_t> p(34, 0);
  dc::IceStatus s;
  EXPECT_EQ(dc::decode_ice_status(p, s), dc::PayloadStatus::kTooShort);
  p.resize(36);
  EXPECT_EQ(dc::decode_ice_status(p, s), dc::PayloadStatus::kBadLength);  // partial cylinder record
  p.resize(35 + 17 * 10);
  EXPECT_EQ(dc::decode_ice_status(p, s), dc::PayloadStatus::kTooManyCylinders);
  p.resize(35 + 16 * 10);
  EXPECT_EQ(dc::decode_ice_status(p, s), dc::PayloadStatus::kOk);
  EXPECT_EQ(s.cylinder_count, 16U);
  dc::StaticPressure sp;
  EXPECT_EQ(dc::decode_static_pressure(std::vector<std::uint8_t>(5, 0), sp), dc::PayloadStatus::kTooShort);
  EXPECT_EQ(dc::decode_static_pressure(std::vector<std::uint8_t>(7, 0), sp), dc::PayloadStatus::kBadLength);
  dc::StaticTemperature st;
  EXPECT_EQ(dc::decode_static_temperature(std::vector<std::uint8_t>(3, 0), st), dc::PayloadStatus::kTooShort);
}

TEST(DroneCanPayload, BitReaderReportsOverrun) {
  const std::array<std::uint8_t, 2> b{0xAB, 0xCD};
  dc::BitReader r(b);
  EXPECT_EQ(r.read_unsigned(16), 0xCDABU);  // little-endian scalar, byte aligned
  EXPECT_FALSE(r.overrun());
  EXPECT_EQ(r.read_unsigned(1), 0U);
  EXPECT_TRUE(r.overrun());
}

// ------------------------------------------------------------------ faults

TEST(DroneCanReassembly, BadTransferCrcIsCountedAndNextTransferDecodes) {
  Feed feed;
  auto frames = appendix_a_ice_status();
  frames[2].data[3] ^= 0x01U;  // one payload bit
  EXPECT_EQ(feed.push_all(frames, kS), dc::RxStatus::kBadCrc);
  EXPECT_EQ(feed.r.counters().crc_errors, 1U);
  EXPECT_EQ(feed.r.counters().transfers, 0U);
  // The sender's next transfer (id 6) is fine.
  EXPECT_EQ(feed.push_all(with_transfer_id(appendix_a_ice_status(), 6), kS + 100 * kMs),
            dc::RxStatus::kTransferComplete);
  EXPECT_EQ(feed.r.counters().transfers, 1U);
}

TEST(DroneCanReassembly, RepeatedFrameIsAToggleError) {
  Feed feed;
  auto frames = appendix_a_ice_status();
  frames.insert(frames.begin() + 2, frames[1]);  // frame 2 twice
  feed.push_all(frames, kS);
  EXPECT_EQ(feed.statuses[2], dc::RxStatus::kToggleError);
  for (std::size_t i = 3; i < feed.statuses.size(); ++i) {
    EXPECT_EQ(feed.statuses[i], dc::RxStatus::kDiscarded) << i;  // rest of the aborted transfer
  }
  EXPECT_EQ(feed.r.counters().toggle_errors, 1U);
  EXPECT_EQ(feed.r.counters().discarded_frames, 5U);
  EXPECT_EQ(feed.r.counters().transfers, 0U);
}

TEST(DroneCanReassembly, OutOfOrderFramesAreRejected) {
  Feed feed;
  auto frames = appendix_a_ice_status();
  std::swap(frames[2], frames[3]);
  feed.push_all(frames, kS);
  EXPECT_EQ(feed.statuses[2], dc::RxStatus::kToggleError);
  EXPECT_EQ(feed.r.counters().transfers, 0U);
  EXPECT_EQ(feed.r.counters().toggle_errors, 1U);
  // Swapping two frames with the same toggle passes the toggle check; the CRC catches it.
  auto frames2 = with_transfer_id(appendix_a_ice_status(), 7);
  std::swap(frames2[1], frames2[3]);
  EXPECT_EQ(feed.push_all(frames2, kS + 100 * kMs), dc::RxStatus::kBadCrc);
  EXPECT_EQ(feed.r.counters().crc_errors, 1U);
  EXPECT_EQ(feed.r.counters().transfers, 0U);
}

TEST(DroneCanReassembly, MissingFramesAreDetected) {
  Feed feed;
  auto one_missing = appendix_a_ice_status();
  one_missing.erase(one_missing.begin() + 3);  // toggle sequence breaks
  feed.push_all(one_missing, kS);
  EXPECT_EQ(feed.r.counters().toggle_errors, 1U);

  auto two_missing = with_transfer_id(appendix_a_ice_status(), 6);
  two_missing.erase(two_missing.begin() + 2, two_missing.begin() + 4);  // toggle still alternates
  EXPECT_EQ(feed.push_all(two_missing, kS + 100 * kMs), dc::RxStatus::kBadCrc);

  // Missing last frame: the next start frame abandons the incomplete transfer.
  auto no_end = with_transfer_id(appendix_a_ice_status(), 7);
  no_end.pop_back();
  feed.push_all(no_end, kS + 200 * kMs);
  EXPECT_EQ(feed.push_all(with_transfer_id(appendix_a_ice_status(), 8), kS + 300 * kMs),
            dc::RxStatus::kTransferComplete);
  EXPECT_EQ(feed.r.counters().abandoned, 1U);

  // Missing first frame: every continuation is counted, nothing delivered.
  auto no_start = with_transfer_id(appendix_a_ice_status(), 9);
  no_start.erase(no_start.begin());
  feed.push_all(no_start, kS + 400 * kMs);
  EXPECT_EQ(feed.r.counters().missed_start, 6U);
  EXPECT_EQ(feed.r.counters().transfers, 1U);
  EXPECT_EQ(feed.r.counters().malformed(), 1U + 1U + 1U);  // toggle + crc + abandoned
}

TEST(DroneCanReassembly, DuplicateTransferIsDroppedOnce) {
  Feed feed;
  EXPECT_EQ(feed.push_all(appendix_a_ice_status(), kS), dc::RxStatus::kTransferComplete);
  feed.push_all(appendix_a_ice_status(), kS + 50 * kMs);
  EXPECT_EQ(feed.statuses[7], dc::RxStatus::kDuplicateTransfer);
  EXPECT_EQ(feed.r.counters().duplicate_transfers, 1U);
  EXPECT_EQ(feed.r.counters().discarded_frames, 6U);
  EXPECT_EQ(feed.r.counters().transfers, 1U);
  // After the 2 s transfer-id timeout the same id is a new transfer (sender restart).
  EXPECT_EQ(feed.push_all(appendix_a_ice_status(), kS + 3 * kS), dc::RxStatus::kTransferComplete);
  EXPECT_EQ(feed.r.counters().transfers, 2U);
}

TEST(DroneCanReassembly, TransferIdGapsCountLostTransfers) {
  Feed feed;
  feed.push_all(with_transfer_id(appendix_a_ice_status(), 30), kS);
  EXPECT_EQ(feed.push_all(with_transfer_id(appendix_a_ice_status(), 2), kS + 100 * kMs),
            dc::RxStatus::kTransferComplete);  // 31, 0, 1 missing (mod 32)
  EXPECT_EQ(feed.t.skipped_transfer_ids, 3U);
  EXPECT_EQ(feed.r.counters().lost_transfers, 3U);
}

TEST(DroneCanReassembly, SilentTransferTimesOut) {
  Feed feed;
  const auto& frames = appendix_a_ice_status();
  for (std::size_t i = 0; i < 3; ++i) {
    feed.push(frames[i], kS + i * kMs);
  }
  feed.r.expire(kS + 2 * kMs + 1'999 * kMs);  // 1.999 s silent: still waiting
  EXPECT_EQ(feed.r.counters().timeouts, 0U);
  feed.r.expire(kS + 2 * kMs + 2'001 * kMs);
  EXPECT_EQ(feed.r.counters().timeouts, 1U);
  // The rest of that transfer arrives late: discarded, not delivered.
  for (std::size_t i = 3; i < frames.size(); ++i) {
    EXPECT_EQ(feed.push(frames[i], kS + 2'500 * kMs + i * kMs), dc::RxStatus::kDiscarded);
  }
  EXPECT_EQ(feed.r.counters().transfers, 0U);
  // Without expire(): a continuation more than 2 s after the previous frame also times out.
  for (std::size_t i = 0; i < 3; ++i) {
    feed.push(with_transfer_id(frames, 6)[i], 10 * kS + i * kMs);
  }
  EXPECT_EQ(feed.push(with_transfer_id(frames, 6)[3], 13 * kS), dc::RxStatus::kDiscarded);
  EXPECT_EQ(feed.r.counters().timeouts, 2U);
}

TEST(DroneCanReassembly, WrongTransferIdAbortsTransfer) {
  Feed feed;
  const auto frames = appendix_a_ice_status();
  const auto other = with_transfer_id(frames, 9);
  feed.push(frames[0], kS);
  feed.push(frames[1], kS + kMs);
  EXPECT_EQ(feed.push(other[2], kS + 2 * kMs), dc::RxStatus::kWrongTransferId);
  EXPECT_EQ(feed.r.counters().wrong_transfer_id, 1U);
}

TEST(DroneCanReassembly, MalformedFramesAreCounted) {
  Feed feed;
  auto frames = appendix_a_ice_status();
  hal::CanFrame start_with_toggle = frames[0];
  start_with_toggle.data[7] |= 0x20U;
  EXPECT_EQ(feed.push(start_with_toggle, kS), dc::RxStatus::kToggleError);

  hal::CanFrame short_middle = with_transfer_id(frames, 6)[1];
  feed.push(with_transfer_id(frames, 6)[0], kS + 10 * kMs);
  short_middle.data[4] = short_middle.data[7];  // move the tail: a 5-byte non-final frame
  short_middle.len = 5;
  EXPECT_EQ(feed.push(short_middle, kS + 11 * kMs), dc::RxStatus::kShortFrame);

  hal::CanFrame empty = frames[0];
  empty.len = 0;
  dc::MessageId id;
  ASSERT_EQ(dc::parse_message_id(empty.id, id), dc::IdStatus::kOk);
  EXPECT_EQ(feed.r.accept(id, std::span<const std::uint8_t>(empty.data.data(), 0), dc::kIceStatusSignature,
                          kS + 20 * kMs, feed.t),
            dc::RxStatus::kShortFrame);
  EXPECT_EQ(feed.r.counters().short_frames, 2U);
  EXPECT_EQ(feed.r.counters().toggle_errors, 1U);
}

TEST(DroneCanReassembly, TransferLongerThanBufferOverflows) {
  Feed feed;
  // 30 full frames = 210 bytes > 195 payload + 2 CRC.
  std::vector<hal::CanFrame> frames;
  for (int i = 0; i < 30; ++i) {
    hal::CanFrame f = parse_cansend("10046014#0000000000000000");
    f.data[7] = dc::make_tail(i == 0, false, (i % 2) == 1, 4);
    frames.push_back(f);
  }
  feed.push_all(frames, kS);
  EXPECT_EQ(feed.r.counters().overflows, 1U);
  EXPECT_EQ(std::count(feed.statuses.begin(), feed.statuses.end(), dc::RxStatus::kOverflow), 1);
}

TEST(DroneCanReassembly, SlotCapacityIsBoundedAndRecycled) {
  Feed feed;
  // Single-frame StaticTemperature from more nodes than there are slots.
  for (std::uint8_t node = 1; node <= engine_monitor::kDroneCanRxSlots + 1U; ++node) {
    hal::CanFrame f = parse_cansend("10040515#675C0034C0");
    f.id = dc::make_message_id(16, 1029, node);
    const dc::RxStatus s = feed.push(f, kS + node * kMs, dc::kStaticTemperatureSignature);
    if (node <= engine_monitor::kDroneCanRxSlots) {
      EXPECT_EQ(s, dc::RxStatus::kTransferComplete) << int{node};
    } else {
      EXPECT_EQ(s, dc::RxStatus::kSlotsExhausted);
    }
  }
  EXPECT_EQ(feed.r.slots_in_use(), engine_monitor::kDroneCanRxSlots);
  EXPECT_EQ(feed.r.counters().slots_exhausted, 1U);
  // Silent pairs are released after the 2 s timeout: the new node gets a slot.
  feed.r.expire(kS + 3 * kS);
  EXPECT_EQ(feed.r.slots_in_use(), 0U);
  hal::CanFrame late = parse_cansend("10040515#675C0034C0");
  late.id = dc::make_message_id(16, 1029, 100);
  EXPECT_EQ(feed.push(late, kS + 3 * kS + kMs, dc::kStaticTemperatureSignature), dc::RxStatus::kTransferComplete);
}
