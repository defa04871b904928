// candump -L writer and the replay port.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "candump_line.hpp"
#include "sim_bus/candump_log.hpp"
#include "sim_bus/virtual_bus.hpp"

namespace {

using candump_line::is_candump_line;
using hal::CanFrame;
using sim_bus::CandumpLogWriter;

CanFrame frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes, std::uint64_t t_ns) {
  CanFrame f;
  f.id = id;
  for (std::uint8_t b : bytes) {
    f.data[f.len++] = b;
  }
  f.timestamp_ns = t_ns;
  return f;
}

TEST(CandumpLog, WritesCanUtilsLinesWithSixDecimals) {
  std::string out;
  CandumpLogWriter w;
  w.capture(&out, "vcan0");
  w.write(frame(0x310, {0x80, 0xA2, 0x0A, 0x0F, 0x9B, 0x02, 0x03, 0x0A}, 1'700'000'000'000'000'000ULL));
  w.write(frame(hal::kCanEffFlag | 0x10046014, {0x6F, 0xE4}, 1'700'000'001'000'150'999ULL));
  CanFrame err = frame(hal::kCanErrFlag | hal::kCanErrBusOff, {0, 0, 0, 0, 0, 0, 0, 0}, 2'000'000ULL);
  w.write(err);
  w.write(frame(0x323, {}, 3'000'000ULL));
  // Same text as can-utils' candump -L (docs/can-notes.md Appendix A), truncated to microseconds.
  EXPECT_EQ(out,
            "(1700000000.000000) vcan0 310#80A20A0F9B02030A\n"
            "(1700000001.000150) vcan0 10046014#6FE4\n"
            "(0000000000.002000) vcan0 20000040#0000000000000000\n"
            "(0000000000.003000) vcan0 323#\n");
  EXPECT_EQ(w.lines(), 4U);
  std::istringstream is(out);
  std::string l;
  while (std::getline(is, l)) {
    EXPECT_TRUE(is_candump_line(l)) << l;
  }
}

TEST(CandumpLog, TimeOffsetAndFileRoundTrip) {
  const std::string path = (std::filesystem::temp_directory_path() / "sim_bus_log_test.log").string();
  {
    CandumpLogWriter w;
    w.open(path, "can1", 1'700'000'000'000'000ULL);
    w.write(frame(0x318, {0xBA, 0xB6, 0x0D, 0x05, 0x6E, 0x00, 0x03, 0x83}, 500'000ULL));
    w.write(frame(0x319, {0x01}, 1'500'000ULL));
    w.close();
    EXPECT_EQ(w.write_errors(), 0U);
  }
  const auto recs = sim_bus::load_candump_log(path);
  ASSERT_EQ(recs.size(), 2U);
  EXPECT_EQ(recs[0].time_us, 1'700'000'000'000'500ULL);
  EXPECT_EQ(recs[0].interface_name(), "can1");
  EXPECT_EQ(recs[0].frame.id, 0x318U);
  EXPECT_EQ(recs[0].frame.len, 8U);
  EXPECT_EQ(recs[0].frame.data[7], 0x83U);
  EXPECT_EQ(recs[1].time_us - recs[0].time_us, 1000U);
  EXPECT_TRUE(sim_bus::load_candump_log(path, "vcan0").empty());  // interface filter
  std::filesystem::remove(path);
  EXPECT_THROW((void)sim_bus::load_candump_log(path), sim_bus::LogError);
  CandumpLogWriter bad;
  EXPECT_THROW(bad.open("/nonexistent-dir/x.log", "vcan0"), sim_bus::LogError);
  EXPECT_THROW(bad.open(path, "an-interface-name-too-long"), sim_bus::LogError);
}

TEST(CandumpLog, MalformedLinesNameTheLine) {
  const std::string text =
      "# fixture\n"
      "(1.000000) vcan0 310#00\n"
      "\n"
      "(1.00000) vcan0 310#00\n";
  try {
    (void)sim_bus::parse_candump_log(text, "fixture.log");
    FAIL() << "no error";
  } catch (const sim_bus::LogError& e) {
    EXPECT_NE(std::string(e.what()).find("fixture.log:4:"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)sim_bus::parse_candump_log("(2.000000) vcan0 310#00\n(1.000000) vcan0 310#00\n", "t"),
               sim_bus::LogError);
  // Direction marks and CRLF endings are accepted.
  const auto recs = sim_bus::parse_candump_log("(1.000000) vcan0 310#00 R\r\n(1.000001) vcan0 311# T\n", "t");
  EXPECT_EQ(recs.size(), 2U);
}

TEST(CandumpReplay, ReleasesFramesAtTheirLoggedSpacing) {
  const auto recs = sim_bus::parse_candump_log(
      "(100.000000) vcan0 310#01\n"
      "(100.050000) vcan0 318#02\n"
      "(100.050000) vcan0 20000040#0000000000000000\n"
      "(101.000000) vcan0 310#03\n",
      "t");
  hal::ManualClock clock(5'000'000'000ULL);
  sim_bus::CandumpReplayPort port(recs, clock, 5'000'000'000ULL);
  CanFrame f;
  ASSERT_EQ(port.receive(f), hal::RxStatus::kFrame);
  EXPECT_EQ(f.id, 0x310U);
  EXPECT_EQ(f.timestamp_ns, 5'000'000'000ULL);
  EXPECT_EQ(port.receive(f), hal::RxStatus::kEmpty);
  EXPECT_EQ(port.next_due_ns(), 5'050'000'000ULL);
  clock.set_ns(5'060'000'000ULL);
  ASSERT_EQ(port.receive(f), hal::RxStatus::kFrame);
  EXPECT_EQ(f.id, 0x318U);
  ASSERT_EQ(port.receive(f), hal::RxStatus::kFrame);
  EXPECT_TRUE(f.is_error());
  EXPECT_EQ(port.bus_state(), hal::BusState::kBusOff);
  EXPECT_EQ(port.counters().bus_off_events, 1U);
  EXPECT_EQ(port.receive(f), hal::RxStatus::kEmpty);
  clock.set_ns(6'000'000'000ULL);
  ASSERT_EQ(port.receive(f), hal::RxStatus::kFrame);
  EXPECT_EQ(f.data[0], 3U);
  EXPECT_TRUE(port.finished());
  EXPECT_EQ(port.counters().rx_frames, 3U);
  EXPECT_EQ(port.counters().error_frames, 1U);

  struct Tap final : sim_bus::BusTap {
    int n = 0;
    void on_frame(const CanFrame&) noexcept override { ++n; }
  } tap;
  port.set_tx_tap(&tap);
  EXPECT_EQ(port.send(frame(0x320, {1}, 0)), hal::TxStatus::kOk);
  EXPECT_EQ(tap.n, 1);
  EXPECT_EQ(port.counters().tx_frames, 1U);
}

TEST(CandumpLog, WriterOnABusRecordsEveryFrameInOrder) {
  hal::ManualClock clock(0);
  sim_bus::VirtualBus bus(clock, "vcan0");
  std::string out;
  CandumpLogWriter w;
  w.capture(&out, bus.iface());
  ASSERT_TRUE(bus.add_tap(w));
  auto& a = bus.attach("a");
  auto& b = bus.attach("b");
  (void)a.send(frame(0x300, {1}, 0));
  clock.advance_ns(1'234'567);
  (void)b.send(frame(0x33F, {2}, 0));
  b.enter_bus_off();
  EXPECT_EQ(out,
            "(0000000000.000000) vcan0 300#01\n"
            "(0000000000.001234) vcan0 33F#02\n"
            "(0000000000.001234) vcan0 20000040#0000000000000000\n");
}

}  // namespace
