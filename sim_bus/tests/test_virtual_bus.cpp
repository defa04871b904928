// VirtualBus / VirtualPort: vcan semantics, CAN_RAW filters, queues, error
// frames, controller faults, TX fault hook, and no allocation per frame.
#include <gtest/gtest.h>

#include <vector>

#include "alloc_probe.hpp"
#include "sim_bus/virtual_bus.hpp"

namespace {

using hal::CanFrame;
using hal::RxStatus;
using hal::TxStatus;
using sim_bus::PortOptions;
using sim_bus::RxFilter;
using sim_bus::VirtualBus;
using sim_bus::VirtualPort;

// A bus on a manual clock (the arrangement most tests start from).
class BusWithClock : public ::testing::Test {
 protected:
  hal::ManualClock clock;
  VirtualBus bus{clock};
};

CanFrame data_frame(std::uint32_t id, std::uint8_t tag) {
  CanFrame f;
  f.id = id;
  f.len = 2;
  f.data[0] = tag;
  f.data[1] = 0xA5;
  return f;
}

std::vector<CanFrame> drain(VirtualPort& p) {
  std::vector<CanFrame> out;
  CanFrame f;
  while (p.receive(f) == RxStatus::kFrame) {
    out.push_back(f);
  }
  return out;
}

struct Recorder final : sim_bus::BusTap {
  std::vector<CanFrame> frames;
  void on_frame(const CanFrame& f) noexcept override { frames.push_back(f); }
};

TEST(VirtualBus, FansOutToEveryOtherPortInOrderWithClockTimestamps) {
  hal::ManualClock clock(1000);
  VirtualBus bus(clock);
  VirtualPort& a = bus.attach("a");
  VirtualPort& b = bus.attach("b");
  VirtualPort& c = bus.attach("c");
  ASSERT_EQ(a.send(data_frame(0x310, 1)), TxStatus::kOk);
  clock.advance_ns(500);
  ASSERT_EQ(c.send(data_frame(0x318, 2)), TxStatus::kOk);

  const auto at_a = drain(a);
  const auto at_b = drain(b);
  const auto at_c = drain(c);
  ASSERT_EQ(at_a.size(), 1U);  // only c's frame: no own frames by default
  EXPECT_EQ(at_a[0].id, 0x318U);
  EXPECT_EQ(at_a[0].timestamp_ns, 1500U);
  ASSERT_EQ(at_b.size(), 2U);
  EXPECT_EQ(at_b[0].id, 0x310U);
  EXPECT_EQ(at_b[0].data[0], 1U);
  EXPECT_EQ(at_b[0].timestamp_ns, 1000U);
  EXPECT_EQ(at_b[1].id, 0x318U);
  ASSERT_EQ(at_c.size(), 1U);
  EXPECT_EQ(at_c[0].id, 0x310U);
  EXPECT_EQ(a.counters().tx_frames, 1U);
  EXPECT_EQ(b.counters().rx_frames, 2U);
  EXPECT_EQ(bus.frames_on_wire(), 2U);
  CanFrame f;
  EXPECT_EQ(b.receive(f), RxStatus::kEmpty);
  EXPECT_EQ(b.readiness_fd(), -1);
}

TEST_F(BusWithClock, ReceiveOwnDeliversOwnFramesToo) {
  PortOptions own;
  own.receive_own = true;
  VirtualPort& a = bus.attach("a", own);
  VirtualPort& b = bus.attach("b");
  ASSERT_EQ(a.send(data_frame(0x123, 7)), TxStatus::kOk);
  EXPECT_EQ(drain(a).size(), 1U);
  EXPECT_EQ(drain(b).size(), 1U);
}

TEST_F(BusWithClock, LoopbackOffMeansNobodyHearsTheSender) {
  Recorder tap;
  ASSERT_TRUE(bus.add_tap(tap));
  PortOptions quiet;
  quiet.loopback = false;
  VirtualPort& a = bus.attach("a", quiet);
  VirtualPort& b = bus.attach("b");
  EXPECT_EQ(a.send(data_frame(0x123, 7)), TxStatus::kOk);  // accepted by the "driver"
  EXPECT_EQ(a.counters().tx_frames, 1U);
  EXPECT_TRUE(drain(b).empty());
  EXPECT_TRUE(tap.frames.empty());
}

TEST_F(BusWithClock, FullQueueLosesTheNewestFramesAndCountsThem) {
  VirtualPort& a = bus.attach("a");
  PortOptions small;
  small.rx_capacity = 4;
  VirtualPort& b = bus.attach("b", small);
  for (std::uint8_t i = 0; i < 6; ++i) {
    ASSERT_EQ(a.send(data_frame(0x300, i)), TxStatus::kOk);
  }
  EXPECT_EQ(b.counters().rx_overflow, 2U);
  EXPECT_EQ(bus.total_rx_overflow(), 2U);
  const auto got = drain(b);
  ASSERT_EQ(got.size(), 4U);
  for (std::uint8_t i = 0; i < 4; ++i) {
    EXPECT_EQ(got[i].data[0], i);  // the first four survive, in order
  }
  // Room again: the next frame arrives, the overflow count stays.
  ASSERT_EQ(a.send(data_frame(0x300, 9)), TxStatus::kOk);
  EXPECT_EQ(drain(b).size(), 1U);
  EXPECT_EQ(b.counters().rx_overflow, 2U);
}

TEST(VirtualBus, FiltersFollowCanRawSemantics) {
  // Block filter of the native profile: SFF only, 0x300..0x33F.
  const RxFilter block{0x300, hal::kCanEffFlag | hal::kCanRtrFlag | 0x7C0};
  const std::vector<RxFilter> only_block{block};
  EXPECT_TRUE(sim_bus::filters_pass(only_block, false, 0x310));
  EXPECT_TRUE(sim_bus::filters_pass(only_block, false, 0x33F));
  EXPECT_FALSE(sim_bus::filters_pass(only_block, false, 0x340));
  EXPECT_FALSE(sim_bus::filters_pass(only_block, false, hal::kCanEffFlag | 0x1ABCD310));
  EXPECT_FALSE(sim_bus::filters_pass(only_block, false, hal::kCanRtrFlag | 0x310));
  // The documented pitfall: an 11-bit mask alone also passes 29-bit ids with the same low bits.
  const std::vector<RxFilter> sff_mask{{0x310, 0x7FF}};
  EXPECT_TRUE(sim_bus::filters_pass(sff_mask, false, hal::kCanEffFlag | 0x1ABCD310));
  // EFF flag in the mask with an SFF id: only the 11 bits and the flags count.
  const std::vector<RxFilter> sff_only{{0x310, hal::kCanEffFlag | 0x1FFFFFFF}};
  EXPECT_TRUE(sim_bus::filters_pass(sff_only, false, 0x310));
  EXPECT_FALSE(sim_bus::filters_pass(sff_only, false, hal::kCanEffFlag | 0x310));
  // Inverted filter: everything but 0x310.
  const std::vector<RxFilter> inv{{sim_bus::kCanInvFilter | 0x310, 0x7FF}};
  EXPECT_FALSE(sim_bus::filters_pass(inv, false, 0x310));
  EXPECT_TRUE(sim_bus::filters_pass(inv, false, 0x311));
  // OR of several filters, AND when joined.
  const std::vector<RxFilter> two{{0x310, 0x7FF}, {0x318, 0x7FF}};
  EXPECT_TRUE(sim_bus::filters_pass(two, false, 0x318));
  EXPECT_FALSE(sim_bus::filters_pass(two, true, 0x318));
  const std::vector<RxFilter> joined{block, {sim_bus::kCanInvFilter | 0x310, 0x7FF}};
  EXPECT_TRUE(sim_bus::filters_pass(joined, true, 0x318));
  EXPECT_FALSE(sim_bus::filters_pass(joined, true, 0x310));
  // No filter at all receives nothing.
  EXPECT_FALSE(sim_bus::filters_pass({}, false, 0x310));
}

TEST_F(BusWithClock, PortFiltersSelectWhatArrives) {
  VirtualPort& tx = bus.attach("tx");
  VirtualPort& rx = bus.attach("rx");
  VirtualPort& deaf = bus.attach("deaf");
  const RxFilter block{0x300, hal::kCanEffFlag | hal::kCanRtrFlag | 0x7C0};
  ASSERT_EQ(rx.set_filters(std::vector<RxFilter>{block}), sim_bus::BusStatus::kOk);
  ASSERT_EQ(deaf.set_filters({}), sim_bus::BusStatus::kOk);
  ASSERT_EQ(tx.send(data_frame(0x310, 1)), TxStatus::kOk);
  ASSERT_EQ(tx.send(data_frame(hal::kCanEffFlag | 0x10046014, 2)), TxStatus::kOk);
  ASSERT_EQ(tx.send(data_frame(0x123, 3)), TxStatus::kOk);
  const auto got = drain(rx);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].id, 0x310U);
  EXPECT_TRUE(drain(deaf).empty());
  const std::vector<RxFilter> too_many(sim_bus::kMaxFiltersPerPort + 1, block);
  EXPECT_EQ(rx.set_filters(too_many), sim_bus::BusStatus::kCapacityExhausted);
}

TEST_F(BusWithClock, ErrorFramesPassTheErrorMaskAndAreFoldedWhenRead) {
  VirtualPort& sim = bus.attach("sim");
  VirtualPort& fw = bus.attach("fw");
  PortOptions no_errors;
  no_errors.err_mask = 0;
  VirtualPort& plain = bus.attach("plain", no_errors);
  // Data filters do not apply to error frames.
  ASSERT_EQ(fw.set_filters(std::vector<RxFilter>{{0x300, 0x7C0}}), sim_bus::BusStatus::kOk);

  CanFrame busoff;
  busoff.id = hal::kCanErrFlag | hal::kCanErrBusOff;
  busoff.len = 8;
  ASSERT_EQ(sim.send(busoff), TxStatus::kOk);
  EXPECT_EQ(fw.bus_state(), hal::BusState::kErrorActive);  // not read yet
  CanFrame f;
  ASSERT_EQ(fw.receive(f), RxStatus::kFrame);
  EXPECT_TRUE(f.is_error());
  EXPECT_EQ(fw.bus_state(), hal::BusState::kBusOff);
  EXPECT_EQ(fw.counters().error_frames, 1U);
  EXPECT_EQ(fw.counters().bus_off_events, 1U);
  EXPECT_EQ(fw.counters().rx_frames, 0U);
  EXPECT_EQ(plain.receive(f), RxStatus::kEmpty);

  CanFrame passive;
  passive.id = hal::kCanErrFlag | hal::kCanErrCrtl;
  passive.len = 8;
  passive.data[1] = hal::kCanErrCrtlTxPassive;
  CanFrame warning = passive;
  warning.data[1] = hal::kCanErrCrtlRxWarning;
  CanFrame restarted;
  restarted.id = hal::kCanErrFlag | hal::kCanErrRestarted;
  restarted.len = 8;
  ASSERT_EQ(sim.send(restarted), TxStatus::kOk);
  ASSERT_EQ(fw.receive(f), RxStatus::kFrame);
  EXPECT_EQ(fw.bus_state(), hal::BusState::kErrorActive);
  ASSERT_EQ(sim.send(warning), TxStatus::kOk);
  ASSERT_EQ(fw.receive(f), RxStatus::kFrame);
  EXPECT_EQ(fw.bus_state(), hal::BusState::kErrorWarning);
  ASSERT_EQ(sim.send(passive), TxStatus::kOk);
  ASSERT_EQ(fw.receive(f), RxStatus::kFrame);
  EXPECT_EQ(fw.bus_state(), hal::BusState::kErrorPassive);
  ASSERT_EQ(sim.send(busoff), TxStatus::kOk);
  ASSERT_EQ(fw.receive(f), RxStatus::kFrame);
  EXPECT_EQ(fw.counters().bus_off_events, 2U);
  EXPECT_EQ(fw.counters().error_frames, 5U);
}

TEST_F(BusWithClock, ControllerOverflowAndErrorCountersAreFoldedLikeSocketCan) {
  VirtualPort& sim = bus.attach("sim");
  VirtualPort& fw = bus.attach("fw");
  CanFrame ovfl;
  ovfl.id = hal::kCanErrFlag | hal::kCanErrCrtl;
  ovfl.len = 8;
  ovfl.data[1] = hal::kCanErrCrtlRxOverflow;
  ASSERT_EQ(sim.send(ovfl), TxStatus::kOk);
  CanFrame f;
  ASSERT_EQ(fw.receive(f), RxStatus::kFrame);
  EXPECT_EQ(fw.counters().rx_overflow, 1U);  // a frame was lost in the controller FIFO
  EXPECT_EQ(fw.bus_state(), hal::BusState::kErrorActive);
  // CNT class: TEC 100 -> warning, REC 130 -> passive (ISO 11898 limits 96 / 128).
  CanFrame cnt;
  cnt.id = hal::kCanErrFlag | hal::kCanErrCnt;
  cnt.len = 8;
  cnt.data[6] = 100;
  ASSERT_EQ(sim.send(cnt), TxStatus::kOk);
  ASSERT_EQ(fw.receive(f), RxStatus::kFrame);
  EXPECT_EQ(fw.bus_state(), hal::BusState::kErrorWarning);
  cnt.data[7] = 130;
  ASSERT_EQ(sim.send(cnt), TxStatus::kOk);
  ASSERT_EQ(fw.receive(f), RxStatus::kFrame);
  EXPECT_EQ(fw.bus_state(), hal::BusState::kErrorPassive);
  // Bus-off is left only by a restart, not by an error-active report.
  CanFrame busoff;
  busoff.id = hal::kCanErrFlag | hal::kCanErrBusOff;
  busoff.len = 8;
  CanFrame active = ovfl;
  active.data[1] = hal::kCanErrCrtlActive;
  ASSERT_EQ(sim.send(busoff), TxStatus::kOk);
  ASSERT_EQ(sim.send(active), TxStatus::kOk);
  ASSERT_EQ(fw.receive(f), RxStatus::kFrame);
  ASSERT_EQ(fw.receive(f), RxStatus::kFrame);
  EXPECT_EQ(fw.bus_state(), hal::BusState::kBusOff);
}

TEST_F(BusWithClock, ControllerBusOffStopsTrafficUntilRestart) {
  Recorder tap;
  ASSERT_TRUE(bus.add_tap(tap));
  VirtualPort& sim = bus.attach("sim");
  VirtualPort& fw = bus.attach("fw");
  fw.enter_bus_off();
  EXPECT_TRUE(fw.controller_bus_off());
  EXPECT_EQ(fw.send(data_frame(0x300, 1)), TxStatus::kRetryLater);
  EXPECT_EQ(fw.counters().tx_retry, 1U);
  ASSERT_EQ(sim.send(data_frame(0x310, 2)), TxStatus::kOk);  // fw's controller hears nothing
  auto got = drain(fw);
  ASSERT_EQ(got.size(), 1U);  // only its own controller's bus-off report
  EXPECT_EQ(got[0].id, hal::kCanErrFlag | hal::kCanErrBusOff);
  EXPECT_EQ(fw.bus_state(), hal::BusState::kBusOff);
  EXPECT_TRUE(drain(sim).empty());  // the bus-off report is local to fw

  fw.restart();
  EXPECT_FALSE(fw.controller_bus_off());
  got = drain(fw);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].id & sim_bus::kCanErrMaskAll, hal::kCanErrRestarted | hal::kCanErrCrtl);
  EXPECT_EQ(fw.bus_state(), hal::BusState::kErrorActive);
  EXPECT_EQ(fw.send(data_frame(0x300, 3)), TxStatus::kOk);
  EXPECT_EQ(drain(sim).size(), 1U);
  // The log tap saw both controller reports and the two frames that went on the wire.
  ASSERT_EQ(tap.frames.size(), 4U);
  EXPECT_TRUE(tap.frames[0].is_error());
  EXPECT_EQ(tap.frames[1].id, 0x310U);
  EXPECT_TRUE(tap.frames[2].is_error());
  EXPECT_EQ(tap.frames[3].id, 0x300U);
}

struct BusyForId final : sim_bus::TxFaultHook {
  std::uint32_t id = 0;
  int calls = 0;
  hal::TxStatus before_send(const CanFrame& f, std::uint64_t /*now_ns*/) noexcept override {
    ++calls;
    return f.id == id ? TxStatus::kRetryLater : TxStatus::kOk;
  }
};

TEST_F(BusWithClock, TxFaultsAnswerRetryLaterWithoutSending) {
  VirtualPort& fw = bus.attach("fw");
  VirtualPort& sim = bus.attach("sim");
  fw.force_tx_status(TxStatus::kRetryLater, 2);
  EXPECT_EQ(fw.send(data_frame(0x320, 1)), TxStatus::kRetryLater);
  EXPECT_EQ(fw.send(data_frame(0x320, 1)), TxStatus::kRetryLater);
  EXPECT_EQ(fw.send(data_frame(0x320, 1)), TxStatus::kOk);
  EXPECT_EQ(fw.counters().tx_retry, 2U);
  EXPECT_EQ(fw.counters().tx_frames, 1U);
  EXPECT_EQ(drain(sim).size(), 1U);

  BusyForId hook;
  hook.id = 0x322;
  fw.set_tx_fault_hook(&hook);
  EXPECT_EQ(fw.send(data_frame(0x322, 1)), TxStatus::kRetryLater);
  EXPECT_EQ(fw.send(data_frame(0x323, 1)), TxStatus::kOk);
  fw.note_tx_dropped();
  EXPECT_EQ(hook.calls, 2);
  EXPECT_EQ(fw.counters().tx_retry, 3U);
  EXPECT_EQ(fw.counters().tx_dropped, 1U);
  fw.set_tx_fault_hook(nullptr);
  EXPECT_EQ(fw.send(data_frame(0x322, 1)), TxStatus::kOk);
  fw.force_tx_status(TxStatus::kFailed, 1);
  EXPECT_EQ(fw.send(data_frame(0x322, 1)), TxStatus::kFailed);
  EXPECT_EQ(fw.counters().tx_failed, 1U);
}

TEST_F(BusWithClock, BadFramesAndLinkDownFail) {
  VirtualPort& a = bus.attach("a");
  VirtualPort& b = bus.attach("b");
  CanFrame long_frame = data_frame(0x300, 1);
  long_frame.len = 9;
  EXPECT_EQ(a.send(long_frame), TxStatus::kFailed);
  EXPECT_EQ(a.send(data_frame(0x800, 1)), TxStatus::kFailed);  // 12-bit id without the EFF flag
  EXPECT_EQ(a.counters().tx_failed, 2U);
  EXPECT_TRUE(drain(b).empty());

  ASSERT_EQ(a.send(data_frame(0x300, 1)), TxStatus::kOk);
  b.set_link_up(false);
  EXPECT_EQ(b.bus_state(), hal::BusState::kLinkDown);
  CanFrame f;
  EXPECT_EQ(b.receive(f), RxStatus::kError);
  EXPECT_EQ(b.send(data_frame(0x300, 1)), TxStatus::kFailed);
  b.set_link_up(true);
  EXPECT_EQ(b.bus_state(), hal::BusState::kErrorActive);
  EXPECT_EQ(b.receive(f), RxStatus::kEmpty);  // the queue was flushed with the link
}

TEST_F(BusWithClock, AttachRejectsBadCapacityAndTooManyPorts) {
  PortOptions zero;
  zero.rx_capacity = 0;
  EXPECT_THROW((void)bus.attach("z", zero), std::invalid_argument);
  for (std::size_t i = 0; i < sim_bus::kMaxPorts; ++i) {
    (void)bus.attach("p");
  }
  EXPECT_THROW((void)bus.attach("one-too-many"), std::length_error);
}

TEST_F(BusWithClock, SendAndReceiveDoNotAllocate) {
  Recorder tap;  // allocates: not installed in the measured region
  VirtualPort& a = bus.attach("a");
  VirtualPort& b = bus.attach("b");
  {
    alloc_probe::Scope negative;
    std::vector<int> v(16);  // negative control: the probe must see this
    EXPECT_GT(negative.counts().total(), 0U);
  }
  alloc_probe::Scope scope;
  CanFrame f;
  for (std::uint8_t i = 0; i < 200; ++i) {
    (void)a.send(data_frame(0x310, i));
    (void)b.receive(f);
  }
  b.enter_bus_off();
  b.restart();
  (void)b.receive(f);
  EXPECT_EQ(scope.counts().total(), 0U);
}

}  // namespace
