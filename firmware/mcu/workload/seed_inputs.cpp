// Built-in inputs of the workloads (see workload.hpp): the UAV1 profile, its
// design-point condition and the ENG_FAST sample. The profile repeats
// profiles/uav1.toml with the loader's own unit conversions (kW * 1000,
// kg/(kW h) / 3.6e6, deg * pi/180, km * 1000, h * 3600), so that
// tests/timing/seed_inputs_test can require field-by-field equality.
#include <limits>

#include "detmath/detmath.hpp"
#include "workload.hpp"

namespace uavw {
namespace {

using detmath::kDegToRad;

constexpr perf_model::Profile kUav1{
    .airframe = {.mass_kg = 86.0, .wing_area_m2 = 5.75, .cd0 = 0.033, .k_induced = 0.075, .cl_max = 1.4,
                 .n_z_structural = 3.8},
    .engine = {.power_sl_w = 22.0 * 1000.0, .mass_kg = 25.5, .sfc_kg_per_j = 0.394 / 3.6e6},
    .propeller = {.efficiency = 0.746971},
    .fuel = {.fraction = 0.039926},
    .cruise = {.speed_mps = 50.865853, .policy = perf_model::CruiseSpeedPolicy::kFractionOfVmax},
    .climb = {.policy = perf_model::ClimbSpeedPolicy::kMinDrag, .speed_mps = 0.0},
    .design = {.altitude_m = 1000.0, .isa_offset_k = 0.0},
    .limits = {.min_segment_m = 1200.0, .max_turn_rad = 90.0 * kDegToRad},
    .bands = {.base_m = 0.0, .step_m = 250.0, .count = 17},
    .fallback = {.max_climb_rad = 5.0 * kDegToRad, .max_turn_rad = 29.0 * kDegToRad, .climb_rate_mps = 2.5,
                 .range_m = 140.0 * 1000.0, .endurance_s = 1.5 * 3600.0},
    .model = {.lapse = perf_model::LapseLaw::kCorrected, .design_lapse = perf_model::LapseLaw::kCorrected},
};

// The design point: pressure altitude 1000 m, ISA day, take-off mass and full
// tank (NaN mass/fuel select them), no live airspeed, no power measurement.
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr perf_model::FlightCondition kDesign{
    .static_pressure_pa = kNaN,
    .altitude_m = 1000.0,
    .oat_k = kNaN,
    .isa_offset_k = 0.0,
    .tas_mps = kNaN,
    .mass_kg = kNaN,
    .fuel_kg = kNaN,
    .measured_power_w = kNaN,
};

// An engine in cruise: values on the signals' quantisation grid (0.125 rpm,
// 10 W, 0.4 %), so the round trip is exact.
constexpr hal::native::EngFast kEngFast{
    .engine_speed_rpm = 5512.5,
    .shaft_power_w = 17340.0,
    .throttle_pct = 76.4,
    .engine_state = hal::native::EngineState::kRunning,
    .power_source = hal::native::PowerSource::kMeasured,
    .general_error = false,
    .detonation = false,
    .misfire = false,
    .overheat = true,
};

// The seed scenario, SI units (docs/seed-scenario.md).
constexpr planner::Box kBox{.x_min_m = 0.0, .x_max_m = 8000.0, .y_min_m = 0.0, .y_max_m = 8000.0,
                            .z_min_m = 0.0, .z_max_m = 3000.0};
constexpr planner::Peak kPeak1{.x_m = 3000.0, .y_m = 4000.0, .height_m = 3000.0, .spread_m = 1500.0};
constexpr planner::Peak kPeak2{.x_m = 5000.0, .y_m = 4500.0, .height_m = 3000.0, .spread_m = 1200.0};
constexpr double kClearanceM = 100.0;

}  // namespace

const planner::DefaultWorld& seed_world() noexcept {
  // Built on first use (at uavw_prepare), not by a static constructor.
  static planner::DefaultWorld world = [] {
    planner::DefaultWorld w;
    (void)w.set_box(kBox);
    (void)w.set_clearance(kClearanceM);
    (void)w.add_peak(kPeak1);
    (void)w.add_peak(kPeak2);
    return w;
  }();
  return world;
}

const planner::Query& seed_query() noexcept {
  static const planner::Query query = [] {
    planner::Query q;
    q.start_m = planner::Vec3(2000.0, 1000.0, 500.0);
    q.goal_m = planner::Vec3(7000.0, 7000.0, 800.0);
    q.has_start_heading = false;  // "start heading free"
    return q;
  }();
  return query;
}

const planner::PlannerConfig& seed_config() noexcept {
  static const planner::PlannerConfig config = [] {
    planner::PlannerConfig c;  // the planner's defaults with seed 1
    c.seed = 1;
    return c;
  }();
  return config;
}

const planner::Limits& table2_limits() noexcept {
  static const planner::Limits limits = [] {
    planner::Limits l;
    l.theta_max_rad = 26.87 * kDegToRad;
    l.beta_max_rad = 47.34 * kDegToRad;
    l.min_segment_m = 1200.0;
    l.range_m = 285.0 * 1000.0;
    l.band_count = 0;  // the fixed limits hold at every altitude
    return l;
  }();
  return limits;
}

// The family's most expensive run (scenarios/family/f110.toml, planner seed
// 1: the largest operation count of `uav-plan sweep --seeds 1..10`,
// docs/planner.md): a descent-limited mission with a start heading.
const planner::DefaultWorld& family_worst_world() noexcept {
  static planner::DefaultWorld world = [] {
    planner::DefaultWorld w;
    (void)w.set_box(planner::Box{.x_min_m = 0.0, .x_max_m = 9200.0, .y_min_m = 0.0, .y_max_m = 7700.0,
                                 .z_min_m = 0.0, .z_max_m = 3900.0});
    (void)w.set_clearance(100.0);
    (void)w.add_peak(planner::Peak{.x_m = 2310.0, .y_m = 1630.0, .height_m = 2710.0, .spread_m = 1220.0});
    (void)w.add_peak(planner::Peak{.x_m = 3840.0, .y_m = 6880.0, .height_m = 2020.0, .spread_m = 1730.0});
    (void)w.add_peak(planner::Peak{.x_m = 6430.0, .y_m = 5170.0, .height_m = 2320.0, .spread_m = 1190.0});
    return w;
  }();
  return world;
}

const planner::Query& family_worst_query() noexcept {
  static const planner::Query query = [] {
    planner::Query q;
    q.start_m = planner::Vec3(1578.0, 5554.0, 2140.2);
    q.goal_m = planner::Vec3(3624.0, 3427.0, 784.4);
    q.has_start_heading = true;
    q.start_heading_rad = 242.7 * kDegToRad;
    return q;
  }();
  return query;
}

const planner::PlannerConfig& family_worst_config() noexcept {
  static const planner::PlannerConfig config = [] {
    planner::PlannerConfig c;
    c.seed = 1;
    return c;
  }();
  return config;
}

const planner::Limits& family_worst_limits() noexcept {
  static const planner::Limits limits = [] {
    planner::Limits l;
    l.theta_max_rad = 21.02 * kDegToRad;
    l.beta_max_rad = 31.00 * kDegToRad;
    l.min_segment_m = 1490.0;
    l.range_m = 285.0 * 1000.0;
    l.band_count = 0;
    return l;
  }();
  return limits;
}

const perf_model::Profile& uav1_profile() noexcept { return kUav1; }
const perf_model::FlightCondition& design_condition() noexcept { return kDesign; }
const hal::native::EngFast& eng_fast_input() noexcept { return kEngFast; }

}  // namespace uavw
