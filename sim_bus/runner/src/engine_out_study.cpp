#include "sim_runner/engine_out_study.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <ostream>
#include <stdexcept>

#include "export/format.hpp"
#include "export/json_writer.hpp"
#include "firmware/app.hpp"
#include "sim_runner/lockstep.hpp"
#include "sim_runner/mission.hpp"

namespace sim_runner {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegToRad = std::numbers::pi / 180.0;

std::uint64_t to_ns(double s) { return static_cast<std::uint64_t>(std::llround(s * 1e9)); }

sim_bus::FaultSchedule failure_at(double t_s) {
  sim_bus::FaultSchedule f;
  f.name = "engine-out-study";
  sim_bus::FaultSpec spec;
  spec.type = sim_bus::FaultType::kEngineFailure;
  spec.start_ns = to_ns(t_s);
  spec.end_ns = sim_bus::kForeverNs;
  spec.label = "fault[0] engine_failure";
  f.faults.push_back(spec);
  return f;
}

EngineOutCase fly(const engine_monitor::Profile& profile, const uavcfg::Scenario& scenario, const std::string& aircraft,
                  double dt_k, double wind_from_deg, double wind_mps, double fail_s, double max_glide_s) {
  Mission m = make_mission(profile, scenario, failure_at(fail_s), std::uint64_t{1});
  m.sim.atmosphere.isa_offset_k = dt_k;
  EngineOutCase c;
  c.aircraft = aircraft;
  c.isa_offset_k = dt_k;
  c.wind_from_deg = wind_from_deg;
  if (std::isfinite(wind_from_deg)) {
    // From the north means the air moves south.
    c.wind_east_mps = -wind_mps * std::sin(wind_from_deg * kDegToRad);
    c.wind_north_mps = -wind_mps * std::cos(wind_from_deg * kDegToRad);
    c.wind_east_mps = std::fabs(c.wind_east_mps) < 1e-9 ? 0.0 : c.wind_east_mps;
    c.wind_north_mps = std::fabs(c.wind_north_mps) < 1e-9 ? 0.0 : c.wind_north_mps;
  }
  m.sim.wind_east_mps = c.wind_east_mps;
  m.sim.wind_north_mps = c.wind_north_mps;
  LockstepOptions lo;
  lo.duration_s = fail_s + max_glide_s;
  lo.stop_at_goal = false;  // a failure after the goal happens over it (the autopilot loiters there)
  LockstepRunner run(m, lo);
  (void)run.run();
  const sim_bus::GlideOutcome& g = run.sim().summary().glide;
  const firmware::EngineOut& eo = run.app().engine_out();
  c.fail_at_s = fail_s;
  c.detected_at_s = eo.detected_ns() > 0U ? static_cast<double>(eo.detected_ns()) * 1e-9 : kNaN;
  c.reached_gate = g.reached_gate;
  c.gate_crossed = g.gate_crossed;
  c.gate_lateral_error_m = g.gate_crossed ? g.gate_lateral_error_m : kNaN;
  c.gate_height_error_m = g.gate_crossed ? g.gate_height_error_m : kNaN;
  c.min_clearance_m = g.min_clearance_m;
  c.ground_contact = g.ground_contact;
  c.glide_s = run.sim().summary().mission_time_s - fail_s;
  c.glide_routes = g.routes;
  c.site = g.site;
  c.margin_m = kNaN;
  c.status = "no_glide_route";
  c.final_status = c.status;
  if (eo.has_detection_plan()) {
    const glide::GlidePlan& p = eo.detection_plan();
    c.status = glide::to_string(p.status);
    c.margin_m = p.status == glide::GlideStatus::kSiteRoute ? p.margin_m : kNaN;
    c.detection_terrain_evals = p.terrain_evals;
    const glide::GlideState& st = eo.detection_state();
    const glide::GlideModel& md = eo.detection_model();
    c.position_m = {st.position_m.x(), st.position_m.y(), st.position_m.z()};
    c.track_rad = st.track_rad;
    c.plan_wind_east_mps = st.wind_east_mps;
    c.plan_wind_north_mps = st.wind_north_mps;
    c.model_horizontal_speed_mps = md.horizontal_speed_mps;
    c.model_sink_rate_mps = md.sink_rate_mps;
    c.model_turn_radius_m = md.turn_radius_m;
    c.model_height_per_rad_m = md.height_per_rad_m;
    c.reach_m = p.footprint.reach_m;
  }
  if (eo.has_plan()) {
    c.final_status = glide::to_string(eo.last_plan().status);
    if (eo.last_plan().status != glide::GlideStatus::kSiteRoute) {
      c.site.clear();
    }
  }
  return c;
}

double mission_duration(const engine_monitor::Profile& profile, const uavcfg::Scenario& scenario) {
  Mission m = make_mission(profile, scenario, sim_bus::FaultSchedule{}, std::uint64_t{1});
  LockstepOptions lo;
  LockstepRunner run(m, lo);
  (void)run.run();
  const sim_bus::Summary& s = run.sim().summary();
  if (!s.goal_reached) {
    throw std::invalid_argument("engine-out study: the mission does not reach its goal without a failure");
  }
  return s.time_to_goal_s;
}

}  // namespace

EngineOutStudy run_engine_out_study(const engine_monitor::Profile& profile, const uavcfg::Scenario& scenario,
                                    const std::string& aircraft, const EngineOutStudyOptions& o) {
  if (o.times < 1 || o.times > 10000 || !(o.first_s >= 0.0) || !(o.wind_mps >= 0.0 && o.wind_mps <= 30.0) ||
      !(o.max_glide_s > 0.0)) {
    throw std::invalid_argument("engine-out study: bad options");
  }
  EngineOutStudy st;
  st.scenario_path = scenario.path;
  st.mission_s = mission_duration(profile, scenario);
  const double last = o.last_s > 0.0 ? o.last_s : 0.95 * st.mission_s;
  if (!(last > o.first_s) && o.times > 1) {
    throw std::invalid_argument("engine-out study: the last failure time must follow the first");
  }
  std::vector<double> winds;
  if (o.calm) {
    winds.push_back(kNaN);
  }
  for (const double w : o.wind_from_deg) {
    winds.push_back(w);
  }
  for (const double dt : o.isa_offsets_k) {
    for (const double w : winds) {
      for (std::size_t i = 0; i < o.times; ++i) {
        const double t = o.times == 1 ? o.first_s
                                      : o.first_s + (last - o.first_s) * static_cast<double>(i) /
                                                        static_cast<double>(o.times - 1);
        st.cases.push_back(fly(profile, scenario, aircraft, dt, w, o.wind_mps, std::round(t * 10.0) / 10.0,
                               o.max_glide_s));
      }
    }
  }
  return st;
}

void write_engine_out_study_json(const EngineOutStudy& s, std::ostream& os) {
  uavexport::JsonWriter j;
  j.begin_object();
  j.key("scenario").string(s.scenario_path);
  j.key("profile").string(s.profile_path);
  j.key("mission_s").number(s.mission_s, 2);
  j.key("footprint_directions").unsigned_integer(glide::kFootprintDirections);
  j.key("cases").begin_array();
  for (const EngineOutCase& c : s.cases) {
    j.begin_object();
    j.key("aircraft").string(c.aircraft);
    j.key("isa_offset_k").number(c.isa_offset_k, 1);
    j.key("wind_from_deg").number(c.wind_from_deg, 1);
    j.key("wind_en_mps").begin_array(true).number(c.wind_east_mps, 3).number(c.wind_north_mps, 3).end_array();
    j.key("fail_at_s").number(c.fail_at_s, 2);
    j.key("detected_at_s").number(c.detected_at_s, 3);
    j.key("status").string(c.status);
    j.key("final_status").string(c.final_status);
    j.key("site").string(c.site);
    j.key("margin_m").number(c.margin_m, 1);
    j.key("reached_gate").boolean(c.reached_gate);
    j.key("gate_crossed").boolean(c.gate_crossed);
    j.key("gate_lateral_error_m").number(c.gate_lateral_error_m, 2);
    j.key("gate_height_error_m").number(c.gate_height_error_m, 2);
    j.key("min_clearance_m").number(c.min_clearance_m, 2);
    j.key("ground_contact").boolean(c.ground_contact);
    j.key("glide_s").number(c.glide_s, 1);
    j.key("glide_routes").unsigned_integer(c.glide_routes);
    j.key("detection_terrain_evals").unsigned_integer(c.detection_terrain_evals);
    j.key("detection").begin_object();
    j.key("position_m")
        .begin_array(true)
        .number(c.position_m[0], 6)
        .number(c.position_m[1], 6)
        .number(c.position_m[2], 6)
        .end_array();
    j.key("track_rad").number(c.track_rad, 12);
    j.key("wind_en_mps").begin_array(true).number(c.plan_wind_east_mps, 6).number(c.plan_wind_north_mps, 6).end_array();
    j.key("horizontal_speed_mps").number(c.model_horizontal_speed_mps, 12);
    j.key("sink_rate_mps").number(c.model_sink_rate_mps, 12);
    j.key("turn_radius_m").number(c.model_turn_radius_m, 12);
    j.key("height_per_rad_m").number(c.model_height_per_rad_m, 12);
    j.key("reach_m").begin_array(true);
    for (const double r : c.reach_m) {
      j.number(r, 3);
    }
    j.end_array();
    j.end_object();
    j.end_object();
  }
  j.end_array();
  j.end_object();
  os << j.str() << "\n";
}

void write_engine_out_study_markdown(const EngineOutStudy& s, std::ostream& os) {
  std::size_t n = 0;
  std::size_t site = 0;
  std::size_t reached = 0;
  std::size_t off = 0;
  double min_clr = std::numeric_limits<double>::infinity();
  for (const EngineOutCase& c : s.cases) {
    ++n;
    site += c.status == "site_route" ? 1U : 0U;
    reached += c.reached_gate ? 1U : 0U;
    off += c.final_status == "no_reachable_site" ? 1U : 0U;
    if (c.reached_gate) {
      min_clr = std::fmin(min_clr, c.min_clearance_m);
    }
  }
  os << "| scenario | cases | site route at detection | gate reached | no reachable site (final) | min clearance "
        "before the gate (reached) |\n|---|---:|---:|---:|---:|---:|\n";
  os << "| " << s.scenario_path << " | " << n << " | " << site << " | " << reached << " | " << off << " | "
     << uavexport::fixed(min_clr, 1) << " m |\n";
}

}  // namespace sim_runner
