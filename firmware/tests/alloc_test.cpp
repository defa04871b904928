// Zero heap allocations in App::step() (and service_rx()) over a whole
// scripted mission: start of flight, route following, a resend request, a
// 30 % power loss (replan), a new goal (replan), rejected ACKs (resends),
// bus-off and recovery, an engine ECU outage (fallback, no route, hold),
// its return (replan), bad frames and a 29-bit flood, REPLAN_NOW.
// Only the application's calls are inside the probe; the scripted peer is
// test code. Negative controls in the same binary prove the probe counts.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "alloc_probe.hpp"
#include "rig.hpp"

namespace {

using hal::native::MsgId;

firmware::App g_app;

TEST(ZeroHeap, ProbeSeesAllocations) {
  alloc_probe::Scope scope;
  auto* v = new std::vector<int>(16, 1);  // operator new twice (vector + buffer)
  volatile int keep = (*v)[3];
  (void)keep;
  delete v;
  std::string s(100, 'x');  // beyond the small-string buffer
  volatile char c = s[50];
  (void)c;
  const alloc_probe::Counts n = scope.counts();
  EXPECT_GE(n.news, 3U);
  EXPECT_GE(n.deletes, 2U);
  EXPECT_GT(n.bytes, 100U);
  if (alloc_probe::observes_malloc()) {
    alloc_probe::Scope s2;
    void* volatile p = std::malloc(32);
    std::free(p);
    EXPECT_GE(s2.counts().mallocs, 1U);
    EXPECT_GE(s2.counts().frees, 1U);
  }
}

// The same measurement around step(), with a log sink that copies each
// record into a std::string: the probe must see those allocations.
class AllocatingSink final : public firmware::LogSink {
 public:
  [[nodiscard]] bool enabled(firmware::LogLevel) const noexcept override { return true; }
  void write(const firmware::LogRecord& r) noexcept override {
    std::string copy(r.text.view());
    copy += " (copied)";
    chars_ += copy.size();
  }
  std::size_t chars_ = 0;
};

TEST(ZeroHeap, ProbeSeesAnAllocationInsideStep) {
  fwtest::Rig rig(fwtest::paper_config(), g_app);
  AllocatingSink sink;
  std::array<hal::CanPort*, 1> ports{&rig.app_port};
  ASSERT_EQ(g_app.init(rig.cfg, ports, &sink), firmware::InitStatus::kOk);
  alloc_probe::Counts total{};
  for (int i = 0; i < 40; ++i) {
    const std::uint64_t now = rig.clock.now_ns();
    rig.peer.publish(now);
    alloc_probe::reset();
    alloc_probe::arm();
    (void)g_app.step(now);
    alloc_probe::disarm();
    total.news += alloc_probe::counts().news;
    rig.peer.receive(now);
    rig.clock.advance_ns(rig.step_ns);
  }
  EXPECT_GT(sink.chars_, 0U);
  EXPECT_GE(total.news, 1U);
}

TEST(ZeroHeap, WholeMissionWithReplansDoesNotAllocateInStep) {
  firmware::AppConfig cfg = fwtest::paper_config();
  // The fallback table's range is shorter than the way to the goal, so the
  // plan under it finds no route (the ECU outage below exercises no_solution).
  cfg.profile.fallback.range_m = 3000.0;
  fwtest::Rig rig(cfg, g_app);
  ASSERT_EQ(rig.init(), firmware::InitStatus::kOk);
  rig.peer.follow_route = true;
  alloc_probe::reset();
  alloc_probe::Counts total{};
  std::uint64_t armed_calls = 0;
  // One cycle with only the application's calls counted.
  const auto cycle = [&](bool extra_rx) {
    const std::uint64_t now = rig.clock.now_ns();
    rig.peer.publish(now);
    alloc_probe::reset();
    alloc_probe::arm();
    if (extra_rx) {
      (void)g_app.service_rx(now);
    }
    (void)g_app.step(now);
    alloc_probe::disarm();
    const alloc_probe::Counts c = alloc_probe::counts();
    total.news += c.news;
    total.deletes += c.deletes;
    total.mallocs += c.mallocs;
    total.frees += c.frees;
    total.bytes += c.bytes;
    ++armed_calls;
    rig.peer.receive(now);
    rig.clock.advance_ns(rig.step_ns);
  };
  const auto run = [&](double s) {
    for (int i = 0; i < static_cast<int>(s * 20.0); ++i) {
      cycle(i % 7 == 0);
    }
  };
  run(10.0);  // start of flight, first route, following it
  ASSERT_TRUE(g_app.active_route().valid);
  rig.peer.send_route_request(hal::native::RouteRequestType::kResend);
  run(3.0);
  rig.peer.truth.health = 0.7;  // 30 % power loss: limits change, replan
  run(5.0);
  rig.peer.truth.goal_east_m = 7500.0;  // new goal: replan
  rig.peer.truth.goal_id = 2;
  // Every transfer answered with a bad ACK for a while: resends, then given
  // up (how the rejections fall on routes depends on when the plan ends).
  rig.peer.reject_next_transfers = 1000;
  run(8.0);
  rig.peer.reject_next_transfers = 0;
  rig.app_port.enter_bus_off();
  run(2.0);
  rig.app_port.restart();
  run(3.0);
  rig.peer.enable(MsgId::kEngFast, false);  // engine ECU outage: fallback, no route, hold
  rig.peer.enable(MsgId::kEngAux, false);
  run(4.0);
  rig.peer.enable_all(true);  // back: fallback left, replan
  run(4.0);
  rig.peer.inject(MsgId::kAirData, fwtest::Fault::kBadCrc, 2);
  rig.peer.inject(MsgId::kEngFast, fwtest::Fault::kCounterGap, 1);
  rig.peer.inject(MsgId::kNavAlt, fwtest::Fault::kWrongDlc, 1);
  rig.peer.inject(MsgId::kAirSpeed, fwtest::Fault::kNotAvailable, 3);
  for (int i = 0; i < 3000; ++i) {
    hal::CanFrame f;
    f.id = hal::kCanEffFlag | 0x18FEF100U;
    f.len = 8;
    rig.peer.send_raw(f);
  }
  run(3.0);
  rig.peer.send_route_request(hal::native::RouteRequestType::kReplanNow);
  run(3.0);

  EXPECT_EQ(total.total(), 0U) << "news " << total.news << " mallocs " << total.mallocs << " bytes " << total.bytes;
  // The mission really exercised what it claims.
  const firmware::AppCounters& c = g_app.counters();
  EXPECT_EQ(armed_calls, 900U);
  EXPECT_GE(c.routes_activated, 5U);
  EXPECT_GE(c.replan_reasons[0], 1U);  // start of flight
  EXPECT_GE(c.replan_reasons[1], 1U);  // new goal
  EXPECT_GE(c.replan_reasons[2], 1U);  // limits changed
  EXPECT_GE(c.replan_reasons[4], 1U);  // fallback entered
  EXPECT_GE(c.replan_reasons[5], 1U);  // fallback left
  EXPECT_GE(c.replan_reasons[6], 1U);  // operator request
  EXPECT_GE(c.no_solution, 1U);
  EXPECT_GE(c.resends_on_request, 1U);
  EXPECT_GE(c.resends_on_bad_ack, 3U);
  EXPECT_GE(c.routes_given_up, 1U);
  EXPECT_EQ(c.bus_off_entries, 1U);
  EXPECT_GE(c.rx_budget_hits, 1U);
  EXPECT_GT(rig.log.count(), 20U);  // log records were formatted and written inside step()
}

}  // namespace
