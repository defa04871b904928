// Fault schedule files and the profile -> simulator mapping.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <filesystem>
#include <fstream>

#include "sim_harness.hpp"
#include "sim_bus_config/fault_loader.hpp"
#include "sim_bus_config/sim_setup.hpp"
#include "uavcfg/profile_loader.hpp"

namespace {

namespace fs = std::filesystem;
using sim_bus::FaultType;

std::string source_dir() {
  const char* d = std::getenv("UAV_SOURCE_DIR");
  return d != nullptr ? d : ".";
}

std::string write_temp(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("sim_fault_" + name + ".toml");
  std::ofstream(p) << text;
  return p.string();
}

// The message of the ConfigError a file raises ("" if none).
std::string error_of(const std::string& text) {
  const std::string path = write_temp("bad", text);
  try {
    (void)sim_bus_config::load_fault_schedule(path);
  } catch (const uavcfg::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(FaultLoader, EveryShippedScheduleLoadsAndValidates) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(fs::path(source_dir()) / "scenarios" / "faults")) {
    if (e.path().extension() != ".toml") {
      continue;
    }
    const sim_bus::FaultSchedule s = sim_bus_config::load_fault_schedule(e.path().string());
    EXPECT_FALSE(s.name.empty()) << e.path();
    for (const auto& f : s.faults) {
      EXPECT_EQ(sim_bus::validate(f), sim_bus::FaultSpecStatus::kOk) << e.path() << " " << f.label;
    }
    ++n;
  }
  EXPECT_GE(n, 13);
}

TEST(FaultLoader, TheMainJobIsAHotDayWithAThirtyPercentPowerLoss) {
  const auto s =
      sim_bus_config::load_fault_schedule(source_dir() + "/scenarios/faults/hot-day-power-loss.toml");
  ASSERT_EQ(s.faults.size(), 2U);
  EXPECT_EQ(s.faults[0].type, FaultType::kHotDay);
  EXPECT_DOUBLE_EQ(s.faults[0].value_k, 20.0);
  EXPECT_EQ(s.faults[0].start_ns, 0U);
  EXPECT_EQ(s.faults[1].type, FaultType::kEnginePowerLoss);
  EXPECT_DOUBLE_EQ(s.faults[1].fraction, 0.3);
  EXPECT_EQ(s.faults[1].start_ns, 60'000'000'000ULL);  // on the first climb (docs/simulator.md, section 12)
  EXPECT_EQ(s.faults[1].end_ns, sim_bus::kForeverNs);
  // The same flight with the loss at 90 s, where no route fits at first.
  const auto late =
      sim_bus_config::load_fault_schedule(source_dir() + "/scenarios/faults/hot-day-power-loss-late.toml");
  ASSERT_EQ(late.faults.size(), 2U);
  EXPECT_EQ(late.faults[1].type, FaultType::kEnginePowerLoss);
  EXPECT_DOUBLE_EQ(late.faults[1].fraction, 0.3);
  EXPECT_EQ(late.faults[1].start_ns, 90'000'000'000ULL);
}

TEST(FaultLoader, EachFaultTypeReadsItsKeys) {
  const std::string path = write_temp("all", R"(
[schedule]
name = "all"
[truth]
seed = 42
lapse = "density_ratio"
sea_level_pressure_pa = 100000
wind_mps = [-3.5, 7]
[truth.inversion]
base_m = 800
top_m = 1000
jump_k = 4
[truth.air_data]
tas_noise_mps = 0.5
[[fault]]
type = "not_available"
message = "AIR_DATA"
signals = "StaticPressure, OutsideAirTemp"
at_s = 1.5
duration_s = 2
[[fault]]
type = "corrupt_crc"
message = "NAV_POS"
at_s = 3
every_n = 4
[[fault]]
type = "error_frames"
kind = "rx_overflow"
rate_hz = 5
at_s = 4
duration_s = 1
[[fault]]
type = "flood"
rate_hz = 100
extended = false
at_s = 5
duration_s = 1
[[fault]]
type = "cht_overheat"
at_s = 6
[[fault]]
type = "tx_busy"
at_s = 7
duration_s = 1
)");
  const auto s = sim_bus_config::load_fault_schedule(path);
  EXPECT_EQ(s.truth.seed.value_or(0), 42U);
  EXPECT_EQ(s.truth.lapse.value_or(sim_bus::LapseLaw::kGaggFerrar), sim_bus::LapseLaw::kDensityRatio);
  ASSERT_TRUE(s.truth.inversion.has_value());
  EXPECT_TRUE(s.truth.inversion->enabled);
  EXPECT_DOUBLE_EQ(s.truth.inversion->jump_k, 4.0);
  EXPECT_DOUBLE_EQ(s.truth.air_data->tas_noise_mps, 0.5);
  EXPECT_DOUBLE_EQ(s.truth.air_data->pressure_noise_pa, sim_bus::AirDataConfig{}.pressure_noise_pa);
  ASSERT_TRUE(s.truth.wind_en_mps.has_value());
  EXPECT_DOUBLE_EQ((*s.truth.wind_en_mps)[0], -3.5);
  EXPECT_DOUBLE_EQ((*s.truth.wind_en_mps)[1], 7.0);
  ASSERT_EQ(s.faults.size(), 6U);
  EXPECT_EQ(s.faults[0].signal_mask, 0b11U);
  EXPECT_EQ(s.faults[0].start_ns, 1'500'000'000ULL);
  EXPECT_EQ(s.faults[0].end_ns, 3'500'000'000ULL);
  EXPECT_EQ(s.faults[1].every_n, 4U);
  EXPECT_EQ(s.faults[2].error_class, hal::kCanErrCrtl);
  EXPECT_EQ(s.faults[2].error_data[1], hal::kCanErrCrtlRxOverflow);
  EXPECT_FALSE(s.faults[3].extended);
  EXPECT_DOUBLE_EQ(s.faults[4].fraction, 0.7);  // default cooling loss
  EXPECT_DOUBLE_EQ(s.faults[5].fraction, 1.0);  // default refusal probability
  EXPECT_EQ(s.faults[5].label, "fault[5] tx_busy");
}

TEST(FaultLoader, BadFilesNameTheFileAndTheKey) {
  struct Case {
    const char* text;
    const char* key;
    const char* reason;
  };
  const Case cases[] = {
      {"[[fault]]\ntype = \"meltdown\"\nat_s = 1\n", "'fault[0].type'", "unknown fault type 'meltdown'"},
      {"[[fault]]\ntype = \"stop_message\"\nat_s = 1\n", "'fault[0].message'", "missing"},
      {"[[fault]]\ntype = \"stop_message\"\nmessage = \"PLN_LIMITS_A\"\nat_s = 1\n", "'fault[0].message'",
       "'PLN_LIMITS_A' is not a message the simulator publishes"},
      {"[[fault]]\ntype = \"engine_power_loss\"\nat_s = 1\nfraction = 1.5\n", "'fault[0].fraction'", "outside"},
      {"[[fault]]\ntype = \"engine_failure\"\nat_s = 1\nduration_s = 3\n", "'fault[0].duration_s'",
       "has no duration"},
      {"[[fault]]\ntype = \"oat_step\"\nat_s = 1\ndelta_k = 5\nfraction = 0.2\n", "'fault[0].fraction'",
       "unknown key"},
      {"[[fault]]\ntype = \"not_available\"\nmessage = \"ENG_FAST\"\nsignals = \"Bogus\"\nat_s = 1\n",
       "'fault[0].signals'", "not a value signal"},
      {"[[fault]]\ntype = \"flood\"\nat_s = 1\n", "'fault[0].rate_hz'", "missing"},
      {"[[fault]]\ntype = \"error_frames\"\nkind = \"gremlins\"\nat_s = 1\n", "'fault[0].kind'", "unknown error-frame"},
      {"[truth]\nlapse = \"magic\"\n", "'truth.lapse'", "unknown lapse law"},
      {"[truth]\nwind_mps = [0, 40]\n", "'truth.wind_mps'", "30 m/s"},
      {"[truth.inversion]\nbase_m = 1000\ntop_m = 900\njump_k = 3\n", "'truth.inversion.top_m'", "above base_m"},
      {"[schedule]\nnam = \"typo\"\n", "'schedule.nam'", "unknown key"},
      {"[[fault]]\ntype = \"hot_day\"\noffset_k = 20\nat_s = -3\n", "'fault[0].at_s'", "outside"},
  };
  for (const Case& c : cases) {
    const std::string err = error_of(c.text);
    EXPECT_NE(err.find("sim_fault_bad.toml"), std::string::npos) << err;
    EXPECT_NE(err.find(c.key), std::string::npos) << err;
    EXPECT_NE(err.find(c.reason), std::string::npos) << err << " / expected: " << c.reason;
  }
  EXPECT_NE(error_of("[[fault]\n").find("TOML syntax error"), std::string::npos);
  EXPECT_THROW((void)sim_bus_config::load_fault_schedule("/nonexistent/x.toml"), uavcfg::ConfigError);
}

TEST(SimSetup, ProfileParametersReachTheTruthModels) {
  const auto profile = uavcfg::load_profile(source_dir() + "/profiles/uav1.toml");
  sim_bus::SimConfig cfg;
  cfg.engine.lapse = sim_bus::LapseLaw::kGaggFerrar;
  sim_bus_config::apply_profile(profile, cfg);
  // UAV1 (docs/performance-model.md A.7): dry 86 + 25.5 kg, fuel 4.637 kg of 116.14 kg.
  EXPECT_NEAR(cfg.airframe.mass_empty_kg, 111.5, 1e-9);
  EXPECT_NEAR(cfg.airframe.fuel_mass_kg, 4.637, 1e-3);
  EXPECT_DOUBLE_EQ(cfg.airframe.wing_area_m2, 5.75);
  EXPECT_DOUBLE_EQ(cfg.airframe.prop_efficiency, 0.746971);
  EXPECT_DOUBLE_EQ(cfg.engine.rated_power_w, 22000.0);
  EXPECT_NEAR(cfg.engine.sfc_kg_per_j * 3.6e6, 0.394, 1e-12);
  EXPECT_EQ(cfg.engine.lapse, sim_bus::LapseLaw::kGaggFerrar);  // our own law stays
  EXPECT_EQ(cfg.cruise.policy, sim_bus::CruisePolicy::kFractionOfVmax);
  EXPECT_DOUBLE_EQ(cfg.cruise.speed_mps, 50.865853);
  EXPECT_DOUBLE_EQ(cfg.cruise.design_altitude_m, 1000.0);
}

TEST(SimSetup, ScenarioWorldStartAndGoal) {
  const auto sc = uavcfg::load_scenario(source_dir() + "/scenarios/paper-uav1.toml");
  sim_bus::SimConfig cfg;
  sim_bus_config::apply_scenario(sc, cfg);
  // docs/seed-scenario.md: two peaks, start (2000, 1000, 500), goal (7000, 7000, 800), 100 m clearance.
  ASSERT_EQ(cfg.peaks.size(), 2U);
  EXPECT_DOUBLE_EQ(cfg.peaks[0].x_m, 3000.0);
  EXPECT_DOUBLE_EQ(cfg.peaks[1].spread_m, 1200.0);
  EXPECT_DOUBLE_EQ(cfg.clearance_m, 100.0);
  EXPECT_DOUBLE_EQ(cfg.start.e_m, 2000.0);
  EXPECT_DOUBLE_EQ(cfg.start.u_m, 500.0);
  EXPECT_DOUBLE_EQ(cfg.goal.n_m, 7000.0);
  // The simulator's terrain is the scenario's: peak 1 top at 3000 m.
  sim_bus::World w;
  ASSERT_EQ(w.configure(cfg.peaks, cfg.zones, cfg.clearance_m), sim_bus::WorldStatus::kOk);
  EXPECT_NEAR(w.terrain_height_m(3000.0, 4000.0), 3000.0 + 3000.0 * std::exp(-(4.0 + 0.25) / 1.44), 1e-9);
  EXPECT_NEAR(w.terrain_height_m(sc.query.start_m.x(), sc.query.start_m.y()),
              sc.world.terrain_m(sc.query.start_m.x(), sc.query.start_m.y()), 1e-6);
  // A scenario heading of 90 deg (counter-clockwise from east) is north: 0 rad clockwise from north.
  auto sc2 = sc;
  sc2.start_heading_deg = 90.0;
  sim_bus_config::apply_scenario(sc2, cfg);
  EXPECT_NEAR(cfg.start.heading_rad, 0.0, 1e-12);
  sc2.start_heading_deg = 0.0;
  sim_bus_config::apply_scenario(sc2, cfg);
  EXPECT_NEAR(cfg.start.heading_rad, std::numbers::pi / 2.0, 1e-12);
}

// Every shipped schedule, flown: each fault starts (and ends, if it has an
// end) and does something on the bus or to the truth models.
TEST(FaultLoader, EveryShippedScheduleActsWhenFlown) {
  for (const auto& e : fs::directory_iterator(fs::path(source_dir()) / "scenarios" / "faults")) {
    if (e.path().extension() != ".toml") {
      continue;
    }
    const sim_bus::FaultSchedule s = sim_bus_config::load_fault_schedule(e.path().string());
    sim_bus::SimConfig cfg = sim_harness::base_config();
    sim_bus::apply_truth_options(cfg, s.truth);
    sim_harness::Harness h(cfg);
    h.sim.set_fault_schedule(s, &h.planner);
    h.tick_ns = 20'000'000;
    std::uint64_t until = 0;
    for (const auto& f : s.faults) {
      until = std::max(until, f.end_ns == sim_bus::kForeverNs ? f.start_ns : f.end_ns);
    }
    const double oat0 = h.sim.atmosphere().temperature_k(500.0);
    h.run_until(until + 2'000'000'000ULL, [](sim_harness::Harness& hh) {
      hal::CanFrame f;  // the planner keeps sending so TX refusals can happen
      (void)hh.codec.encode(sim_harness::hn::PlnHeartbeat{}, 0, f);
      (void)hh.planner.send(f);
    });
    for (const auto& r : h.sim.summary().faults) {
      SCOPED_TRACE(e.path().filename().string() + " " + r.spec.label);
      EXPECT_TRUE(r.started);
      EXPECT_EQ(r.ended, r.spec.end_ns != sim_bus::kForeverNs || sim_bus::is_event_fault(r.spec.type));
      switch (r.spec.type) {
        case FaultType::kStopMessage:
        case FaultType::kFreezeCounter:
        case FaultType::kCorruptCrc:
        case FaultType::kNotAvailable:
        case FaultType::kTxBusy: EXPECT_GT(r.frames_affected, 0U); break;
        case FaultType::kErrorFrames:
        case FaultType::kFlood: EXPECT_GT(r.frames_injected, 0U); break;
        case FaultType::kBusOff: EXPECT_GE(h.planner.counters().bus_off_events, 1U); break;
        case FaultType::kEnginePowerLoss: EXPECT_LT(h.sim.engine().health(), 1.0); break;
        case FaultType::kEngineFailure:
          EXPECT_EQ(h.sim.engine().outputs().state, sim_bus::EngineState::kFault);
          break;
        case FaultType::kChtOverheat:
          // 80 % of the cooling gone: the factor at cruise (about 0.96 intact) drops below 0.3.
          EXPECT_LT(h.sim.engine().cooling_factor(h.sim.atmosphere().at(500.0), 50.0), 0.3);
          break;
        case FaultType::kOatStep:
        case FaultType::kHotDay: EXPECT_NE(h.sim.atmosphere().temperature_k(500.0), oat0); break;
      }
    }
    if (s.truth.inversion) {
      EXPECT_TRUE(h.sim.atmosphere().config().inversion.enabled);
    }
  }
}

}  // namespace
