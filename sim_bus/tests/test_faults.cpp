// Each fault's effect on what the planner's port receives, and the fault
// records (frames affected / injected, evidence).
#include <gtest/gtest.h>

#include <cmath>

#include "sim_harness.hpp"

namespace {

using sim_harness::Harness;
using sim_harness::hn::MsgId;
namespace hn = hal::native;
using sim_bus::FaultSchedule;
using sim_bus::FaultSpec;
using sim_bus::FaultType;

constexpr std::uint64_t kS = 1'000'000'000ULL;

FaultSchedule one(FaultSpec f) {
  FaultSchedule s;
  s.source = "test";
  f.label = std::string("fault[0] ") + sim_bus::to_string(f.type);
  s.faults.push_back(f);
  return s;
}

FaultSpec spec(FaultType t, double start_s, double end_s = -1.0) {
  FaultSpec f;
  f.type = t;
  f.start_ns = static_cast<std::uint64_t>(start_s * 1e9);
  f.end_ns = end_s < 0.0 ? sim_bus::kForeverNs : static_cast<std::uint64_t>(end_s * 1e9);
  return f;
}

// Runs `h` to `until_ns` with the one fault `f` (on f.message); returns the
// frames of that message the planner received.
std::vector<sim_harness::Received> run_message_fault(Harness& h, FaultSpec f, MsgId message, std::uint64_t until_ns) {
  f.message = message;
  h.sim.set_fault_schedule(one(f));
  h.run_until(until_ns);
  return h.of(message);
}

// A received frame decoded as message M.
template <class M>
::testing::AssertionResult decodes(const Harness& h, const sim_harness::Received& r, M& m) {
  hn::DecodeInfo info;
  const hn::DecodeStatus st = h.codec.decode(r.frame, m, info);
  if (st == hn::DecodeStatus::kOk) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "decode status " << static_cast<int>(st);
}

std::size_t count_in(const std::vector<sim_harness::Received>& v, std::uint64_t from, std::uint64_t to) {
  std::size_t n = 0;
  for (const auto& r : v) {
    n += (r.t_ns >= from && r.t_ns < to) ? 1U : 0U;
  }
  return n;
}

TEST(Faults, StopMessageSilencesOneMessageForItsInterval) {
  Harness h;
  const auto frames = run_message_fault(h, spec(FaultType::kStopMessage, 2.0, 4.0), MsgId::kEngFast, 6 * kS);
  EXPECT_EQ(count_in(frames, 2 * kS, 4 * kS), 0U);
  EXPECT_EQ(count_in(frames, 0, 2 * kS), 40U);
  EXPECT_EQ(count_in(frames, 4 * kS, 6 * kS), 40U);
  EXPECT_EQ(count_in(h.of(MsgId::kAirData), 2 * kS, 4 * kS), 40U);  // the others keep going
  const auto& rec = h.sim.summary().faults.at(0);
  EXPECT_TRUE(rec.started);
  EXPECT_TRUE(rec.ended);
  EXPECT_EQ(rec.frames_affected, 40U);
}

TEST(Faults, FreezeCounterRepeatsTheLastCounterInAuthenticFrames) {
  Harness h;
  const auto frames = run_message_fault(h, spec(FaultType::kFreezeCounter, 1.0, 2.0), MsgId::kAirData, 3 * kS);
  int duplicates = 0;
  int in_sequence = 0;
  for (std::size_t i = 1; i < frames.size(); ++i) {
    hn::AirData a, b;
    hn::DecodeInfo ia, ib;
    ASSERT_EQ(h.codec.decode(frames[i - 1].frame, a, ia), hn::DecodeStatus::kOk);
    ASSERT_EQ(h.codec.decode(frames[i].frame, b, ib), hn::DecodeStatus::kOk);
    std::uint8_t lost = 0;
    const auto c = hn::check_counter(ia.counter, ib.counter, lost);
    if (frames[i].t_ns >= 1 * kS && frames[i].t_ns < 2 * kS) {
      duplicates += c == hn::CounterCheck::kDuplicate ? 1 : 0;
    } else {
      in_sequence += c == hn::CounterCheck::kInSequence ? 1 : 0;
    }
  }
  EXPECT_EQ(duplicates, 20);
  EXPECT_EQ(in_sequence, static_cast<int>(frames.size()) - 1 - 20);
}

TEST(Faults, CorruptCrcBreaksEveryNthFrame) {
  Harness h;
  FaultSpec f = spec(FaultType::kCorruptCrc, 1.0, 3.0);
  f.message = MsgId::kEngTemp;
  f.every_n = 2;
  h.sim.set_fault_schedule(one(f));
  h.run_until(4 * kS);
  int bad = 0;
  int good = 0;
  for (const auto& r : h.of(MsgId::kEngTemp)) {
    hn::EngTemp t;
    hn::DecodeInfo info;
    const auto st = h.codec.decode(r.frame, t, info);
    if (r.t_ns >= 1 * kS && r.t_ns < 3 * kS) {
      (st == hn::DecodeStatus::kBadCrc ? bad : good) += 1;
    } else {
      EXPECT_EQ(st, hn::DecodeStatus::kOk);
    }
  }
  EXPECT_EQ(bad, 5);  // 10 frames in 2 s, every second one
  EXPECT_EQ(good, 5);
}

TEST(Faults, NotAvailableSendsTheNaPatternInAuthenticFrames) {
  Harness h;
  FaultSpec f = spec(FaultType::kNotAvailable, 1.0, 2.0);
  f.message = MsgId::kEngFast;
  f.signal_mask = 1U << static_cast<unsigned>(sim_bus::signal_index(MsgId::kEngFast, "ShaftPower"));
  FaultSpec all = spec(FaultType::kNotAvailable, 1.0, 2.0);
  all.message = MsgId::kAirData;
  FaultSchedule s = one(f);
  s.faults.push_back(all);
  h.sim.set_fault_schedule(s);
  h.run_until(3 * kS);
  int na = 0;
  for (const auto& r : h.of(MsgId::kEngFast)) {
    hn::EngFast e;
    ASSERT_TRUE(decodes(h, r, e));
    const bool in = r.t_ns >= 1 * kS && r.t_ns < 2 * kS;
    EXPECT_EQ(std::isnan(e.shaft_power_w), in);
    EXPECT_FALSE(std::isnan(e.engine_speed_rpm));  // only the selected signal
    na += in ? 1 : 0;
  }
  EXPECT_EQ(na, 20);
  for (const auto& r : h.of(MsgId::kAirData)) {
    hn::AirData a;
    ASSERT_TRUE(decodes(h, r, a));
    const bool in = r.t_ns >= 1 * kS && r.t_ns < 2 * kS;
    EXPECT_EQ(std::isnan(a.static_pressure_pa), in);
    EXPECT_EQ(std::isnan(a.oat_k), in);
  }
}

TEST(Faults, ErrorFramesArriveAtTheirRateAndMoveTheReadersState) {
  Harness h;
  FaultSpec f = spec(FaultType::kErrorFrames, 1.0, 2.0);
  const auto* k = sim_bus::find_error_frame_kind("crtl_tx_passive");
  ASSERT_NE(k, nullptr);
  f.error_class = k->err_class;
  f.error_data[1] = k->data1;
  f.rate_hz = 10.0;
  h.sim.set_fault_schedule(one(f));
  h.run_until(3 * kS);
  std::size_t errors = 0;
  for (const auto& r : h.rx) {
    if (r.frame.is_error()) {
      ++errors;
      EXPECT_EQ(r.frame.id, hal::kCanErrFlag | hal::kCanErrCrtl);
      EXPECT_EQ(r.frame.data[1], hal::kCanErrCrtlTxPassive);
    }
  }
  EXPECT_EQ(errors, 10U);
  EXPECT_EQ(h.planner.bus_state(), hal::BusState::kErrorPassive);
  EXPECT_EQ(h.planner.counters().error_frames, 10U);
  EXPECT_EQ(h.sim.summary().faults[0].frames_injected, 10U);
}

TEST(Faults, BusOffOfThePlannersControllerAndRestart) {
  Harness h;
  h.sim.set_fault_schedule(one(spec(FaultType::kBusOff, 1.0, 2.0)), &h.planner);
  hal::TxStatus during = hal::TxStatus::kOk;
  hal::TxStatus after = hal::TxStatus::kFailed;
  std::size_t frames_during = 0;
  h.run_until(3 * kS, [&](Harness& hh) {
    hn::PlnHeartbeat hb;
    hal::CanFrame fr;
    (void)hh.codec.encode(hb, 0, fr);
    const auto st = hh.planner.send(fr);
    const std::uint64_t t = hh.clock.now_ns();
    if (t > 1 * kS + 20'000'000 && t < 2 * kS) {
      during = st;
    }
    if (t > 2 * kS + 20'000'000) {
      after = st;
    }
  });
  for (const auto& r : h.rx) {
    frames_during += (!r.frame.is_error() && r.t_ns > 1 * kS + 20'000'000 && r.t_ns < 2 * kS) ? 1U : 0U;
  }
  EXPECT_EQ(during, hal::TxStatus::kRetryLater);
  EXPECT_EQ(after, hal::TxStatus::kOk);
  EXPECT_EQ(frames_during, 0U);  // a bus-off controller hears nothing
  EXPECT_EQ(h.planner.counters().bus_off_events, 1U);
  EXPECT_EQ(h.planner.bus_state(), hal::BusState::kErrorActive);  // restarted
}

TEST(Faults, BusOffWithoutAPortIsSignalledByErrorFrames) {
  Harness h;
  h.sim.set_fault_schedule(one(spec(FaultType::kBusOff, 1.0, 2.0)));
  h.run_until(3 * kS);
  std::vector<std::uint32_t> errs;
  for (const auto& r : h.rx) {
    if (r.frame.is_error()) {
      errs.push_back(r.frame.id & sim_bus::kCanErrMaskAll);
    }
  }
  ASSERT_EQ(errs.size(), 2U);
  EXPECT_EQ(errs[0], hal::kCanErrBusOff);
  EXPECT_EQ(errs[1], hal::kCanErrRestarted | hal::kCanErrCrtl);
  EXPECT_EQ(h.planner.counters().bus_off_events, 1U);
  EXPECT_EQ(h.planner.bus_state(), hal::BusState::kErrorActive);
}

TEST(Faults, FloodOfAliasingExtendedIdsIsStoppedByTheBlockFilter) {
  sim_bus::PortOptions filtered = Harness::big();
  Harness h(sim_harness::base_config(), filtered);
  // The native block filter of the SocketCAN backend: SFF only, 0x300..0x33F.
  const sim_bus::RxFilter block{0x300, hal::kCanEffFlag | hal::kCanRtrFlag | 0x7C0};
  ASSERT_EQ(h.planner.set_filters(std::vector<sim_bus::RxFilter>{block}), sim_bus::BusStatus::kOk);
  FaultSpec f = spec(FaultType::kFlood, 1.0, 1.5);
  f.rate_hz = 2000.0;
  h.sim.set_fault_schedule(one(f));
  std::vector<hal::CanFrame> wire;
  struct Tap final : sim_bus::BusTap {
    std::vector<hal::CanFrame>* out;
    void on_frame(const hal::CanFrame& fr) noexcept override { out->push_back(fr); }
  } tap;
  tap.out = &wire;
  ASSERT_TRUE(h.bus.add_tap(tap));
  h.run_until(2 * kS);
  std::size_t flood = 0;
  for (const auto& fr : wire) {
    if (fr.is_extended()) {
      ++flood;
      const std::uint32_t low = fr.raw_id() & 0x7FFU;
      EXPECT_GE(low, 0x300U);
      EXPECT_LE(low, 0x33FU);
      EXPECT_NE(fr.raw_id() >> 11U, 0U);
    }
  }
  EXPECT_EQ(flood, 1000U);
  EXPECT_EQ(h.sim.summary().faults[0].frames_injected, 1000U);
  for (const auto& r : h.rx) {
    EXPECT_FALSE(r.frame.is_extended());
  }
  EXPECT_EQ(h.planner.counters().rx_overflow, 0U);
}

TEST(Faults, TxBusyRefusesThePlannersFrames) {
  Harness h;
  FaultSpec f = spec(FaultType::kTxBusy, 1.0, 2.0);
  f.fraction = 1.0;
  EXPECT_THROW(h.sim.set_fault_schedule(one(f)), std::invalid_argument);  // needs the port
  h.sim.set_fault_schedule(one(f), &h.planner);
  int refused = 0;
  int ok = 0;
  h.run_until(3 * kS, [&](Harness& hh) {
    hn::PlnHeartbeat hb;
    hal::CanFrame fr;
    (void)hh.codec.encode(hb, 0, fr);
    const auto st = hh.planner.send(fr);
    (st == hal::TxStatus::kRetryLater ? refused : ok) += 1;
  });
  EXPECT_EQ(refused, 100);
  EXPECT_EQ(ok, 201);
  EXPECT_EQ(h.sim.summary().faults[0].frames_affected, 100U);
}

// `field` of the last frame of message `id` sent before `before_ns` that
// decodes (NaN if none).
template <typename Msg, typename Field>
double last_value(const Harness& h, MsgId id, std::uint64_t before_ns, Field Msg::*field) {
  double v = NAN;
  for (const auto& r : h.of(id)) {
    if (r.t_ns < before_ns) {
      Msg m;
      hn::DecodeInfo info;
      if (h.codec.decode(r.frame, m, info) == hn::DecodeStatus::kOk) {
        v = static_cast<double>(m.*field);
      }
    }
  }
  return v;
}

double last_max_power(const Harness& h, std::uint64_t before_ns) {
  return last_value(h, MsgId::kEngAux, before_ns, &hn::EngAux::max_available_power_w);
}

TEST(Faults, EnginePowerLossLowersTheReportedAvailablePower) {
  Harness h;
  FaultSpec f = spec(FaultType::kEnginePowerLoss, 2.0, 6.0);
  f.fraction = 0.3;
  h.sim.set_fault_schedule(one(f));
  h.run_until(8 * kS);
  const double before = last_max_power(h, 2 * kS);
  const double during = last_max_power(h, 6 * kS);
  const double after = last_max_power(h, 8 * kS);
  EXPECT_NEAR(during / before, 0.7, 0.005);
  EXPECT_NEAR(after / before, 1.0, 0.005);
}

TEST(Faults, EngineFailureIsReportedAsFault) {
  Harness h;
  h.sim.set_fault_schedule(one(spec(FaultType::kEngineFailure, 1.0)));
  h.run_until(5 * kS);
  hn::EngFast e;
  hn::DecodeInfo info;
  ASSERT_EQ(h.codec.decode(h.of(MsgId::kEngFast).back().frame, e, info), hn::DecodeStatus::kOk);
  EXPECT_EQ(e.engine_state, hn::EngineState::kFault);
  EXPECT_TRUE(e.general_error);
  EXPECT_DOUBLE_EQ(e.shaft_power_w, 0.0);
  EXPECT_DOUBLE_EQ(last_max_power(h, 6 * kS), 0.0);
}

TEST(Faults, ChtOverheatSetsTheOverheatFlag) {
  Harness h;
  FaultSpec f = spec(FaultType::kChtOverheat, 1.0);
  f.fraction = 0.8;
  h.sim.set_fault_schedule(one(f));
  h.tick_ns = 20'000'000;
  h.run_until(900 * kS);
  hn::EngFast e;
  hn::EngTemp t;
  hn::DecodeInfo info;
  ASSERT_EQ(h.codec.decode(h.of(MsgId::kEngFast).back().frame, e, info), hn::DecodeStatus::kOk);
  ASSERT_EQ(h.codec.decode(h.of(MsgId::kEngTemp).back().frame, t, info), hn::DecodeStatus::kOk);
  EXPECT_TRUE(e.overheat);
  EXPECT_GT(t.cht_max_k, h.sim.engine().params().cht_limit_k);
}

double last_oat(const Harness& h, std::uint64_t before_ns) {
  return last_value(h, MsgId::kAirData, before_ns, &hn::AirData::oat_k);
}

TEST(Faults, OatStepAndHotDayChangeTheMeasuredTemperature) {
  auto cfg = sim_harness::base_config();
  cfg.air_data.oat_noise_k = 0.0;
  Harness h(cfg);
  FaultSpec hot = spec(FaultType::kHotDay, 0.0);
  hot.value_k = 20.0;
  FaultSpec step = spec(FaultType::kOatStep, 2.0);
  step.value_k = -8.0;
  FaultSchedule s = one(hot);
  s.faults.push_back(step);
  h.sim.set_fault_schedule(s);
  h.run_until(3 * kS);
  const double isa_500 = 288.15 - 0.0065 * 500.0;
  EXPECT_NEAR(last_oat(h, 2 * kS), isa_500 + 20.0, 0.2);  // altitude within a few metres of 500 m
  EXPECT_NEAR(last_oat(h, 3 * kS), isa_500 + 12.0, 0.2);
}

TEST(Faults, EvidenceFromHeartbeatsAndLimits) {
  Harness h;
  FaultSpec stop = spec(FaultType::kStopMessage, 1.0, 3.0);
  stop.message = MsgId::kEngFast;
  FaultSpec loss = spec(FaultType::kEnginePowerLoss, 1.0);
  loss.fraction = 0.3;
  FaultSpec busy = spec(FaultType::kErrorFrames, 1.0, 1.5);
  FaultSchedule s = one(stop);
  s.faults.push_back(loss);
  s.faults.push_back(busy);
  h.sim.set_fault_schedule(s);
  hn::PlnHeartbeat hb;
  hn::PlnLimitsA la;
  la.limits_valid = true;
  la.theta_max_deg = 20.0;
  h.run_until(5 * kS, [&](Harness& hh) {
    const std::uint64_t t = hh.clock.now_ns();
    if (t % kS == 0) {
      hb.stale_eng_fast = t >= 2 * kS && t < 4 * kS;
      hh.send(hb, MsgId::kPlnHeartbeat);
    }
    if (t % 100'000'000 == 0) {
      la.limits_epoch = t >= 2 * kS ? 1 : 0;  // the planner reacts to the power loss
      hh.send(la, MsgId::kPlnLimitsA);
    }
  });
  const auto& f = h.sim.summary().faults;
  EXPECT_TRUE(f[0].seen);
  EXPECT_EQ(f[0].evidence, sim_bus::kEvidenceStale);
  EXPECT_EQ(f[0].first_evidence_ns, 2 * kS + 10'000'000);
  EXPECT_TRUE(f[1].seen);
  EXPECT_EQ(f[1].evidence, sim_bus::kEvidenceLimitsChanged);
  EXPECT_FALSE(f[2].seen);  // this planner never reported a CAN error state
  EXPECT_EQ(sim_bus::expected_evidence(f[2].spec), sim_bus::kEvidenceCanError);
}

TEST(Faults, InvalidSpecsAreRejectedBeforeTheFlight) {
  Harness h;
  FaultSpec f = spec(FaultType::kEnginePowerLoss, 5.0, 4.0);
  f.fraction = 0.3;
  EXPECT_THROW(h.sim.set_fault_schedule(one(f)), std::invalid_argument);
  f = spec(FaultType::kNotAvailable, 1.0);
  f.message = MsgId::kPlnRouteAck;  // no value signals
  EXPECT_EQ(sim_bus::validate(f), sim_bus::FaultSpecStatus::kBadSignal);
  f = spec(FaultType::kStopMessage, 1.0);
  f.message = MsgId::kPlnLimitsA;  // not ours
  EXPECT_EQ(sim_bus::validate(f), sim_bus::FaultSpecStatus::kBadMessage);
  f = spec(FaultType::kFlood, 1.0);
  EXPECT_EQ(sim_bus::validate(f), sim_bus::FaultSpecStatus::kMissingRate);
}

}  // namespace
