#include "sim_runner/engine_out_study.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <ostream>
#include <stdexcept>

#include "export/format.hpp"
#include "export/json_writer.hpp"
#include "glide_outcome.hpp"
#include "firmware/app.hpp"
#include "sim_runner/lockstep.hpp"
#include "sim_runner/mission.hpp"

namespace sim_runner {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegToRad = std::numbers::pi / 180.0;

std::uint64_t to_ns(double s) { return static_cast<std::uint64_t>(std::llround(s * 1e9)); }

// The case as a fault schedule: the same run as `uav-sim --lockstep` with
// the schedule write_case_schedule prints.
sim_bus::FaultSchedule failure_at(double t_s, double dt_k, double wind_e_mps, double wind_n_mps) {
  sim_bus::FaultSchedule f;
  f.name = "engine-out-study";
  f.truth.isa_offset_k = dt_k;
  f.truth.wind_en_mps = std::array<double, 2>{wind_e_mps, wind_n_mps};
  sim_bus::FaultSpec spec;
  spec.type = sim_bus::FaultType::kEngineFailure;
  spec.start_ns = to_ns(t_s);
  spec.end_ns = sim_bus::kForeverNs;
  spec.label = "fault[0] engine_failure";
  f.faults.push_back(spec);
  return f;
}

EngineOutCase fly(const perf_model::Profile& profile, const uavcfg::Scenario& scenario, const std::string& aircraft,
                  double dt_k, double wind_from_deg, double wind_mps, double fail_s, double max_glide_s) {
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
  Mission m = make_mission(profile, scenario, failure_at(fail_s, dt_k, c.wind_east_mps, c.wind_north_mps),
                           std::uint64_t{1});
  LockstepOptions lo;
  lo.duration_s = fail_s + max_glide_s;
  lo.stop_at_goal = false;  // a failure after the goal happens over it (the autopilot loiters there)
  LockstepRunner run(m, lo);
  (void)run.run();
  const sim_bus::GlideOutcome& g = run.sim().summary().glide;
  const firmware::EngineOut& eo = run.app().engine_out();
  c.fail_at_s = fail_s;
  c.detected_at_s = eo.detected_ns() > 0U ? static_cast<double>(eo.detected_ns()) * 1e-9 : kNaN;
  detail::take_gate_outcome(g, c);
  c.glide_s = run.sim().summary().mission_time_s - fail_s;
  c.site = g.site;
  c.margin_m = kNaN;
  c.status = "no_glide_route";
  c.final_status = c.status;
  if (eo.has_detection_plan()) {
    const glide::GlidePlan& p = eo.detection_plan();
    c.status = glide::to_string(p.status);
    c.margin_m = detail::site_margin_m(p);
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
    c.model_first_turn_radius_m = md.first_turn_radius_m;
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

double mission_duration(const perf_model::Profile& profile, const uavcfg::Scenario& scenario) {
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

EngineOutStudy run_engine_out_study(const perf_model::Profile& profile, const uavcfg::Scenario& scenario,
                                    const std::string& aircraft, const EngineOutStudyOptions& o) {
  if (o.times < 1 || o.times > 10000 || !(o.first_s >= 0.0) || !(o.wind_mps >= 0.0 && o.wind_mps <= 30.0) ||
      !(o.max_glide_s > 0.0)) {
    throw std::invalid_argument("engine-out study: bad options");
  }
  EngineOutStudy st;
  st.scenario_path = scenario.path;
  st.mission_s = mission_duration(profile, scenario);
  {
    const Mission m = make_mission(profile, scenario, sim_bus::FaultSchedule{}, std::uint64_t{1});
    st.glide = m.app.engine_out.glide;
    st.clearance_m = m.app.world.clearance_m();
  }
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
  j.key("clearance_m").number(s.clearance_m, 3);
  j.key("glide_config").begin_object();
  j.key("clearance_margin_m").number(s.glide.clearance_margin_m, 6);
  j.key("site_min_margin_m").number(s.glide.site_min_margin_m, 6);
  j.key("final_length_m").number(s.glide.final_length_m, 6);
  j.key("gate_margin_m").number(s.glide.gate_margin_m, 6);
  j.key("height_loss_factor").number(s.glide.height_loss_factor, 9);
  j.end_object();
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
    j.key("first_turn_radius_m").number(c.model_first_turn_radius_m, 12);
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
  // One row per day and wind, then the whole; then every case without a
  // gate, with the schedule that flies it again in uav-sim --lockstep.
  struct Row {
    std::size_t n = 0;
    std::size_t site = 0;
    std::size_t reached = 0;
    std::size_t off = 0;
    double min_clr = std::numeric_limits<double>::infinity();
  };
  const auto add = [](Row& r, const EngineOutCase& c) {
    ++r.n;
    r.site += c.status == "site_route" ? 1U : 0U;
    r.reached += c.reached_gate ? 1U : 0U;
    r.off += c.final_status == "no_reachable_site" ? 1U : 0U;
    if (c.reached_gate) {
      r.min_clr = std::fmin(r.min_clr, c.min_clearance_m);
    }
  };
  // Appends, not operator+ chains (GCC 12 warns -Wrestrict on those, a false positive).
  const auto wind_label = [](double from_deg) {
    std::string w = "calm";
    if (std::isfinite(from_deg)) {
      w = "10 m/s from ";
      w += uavexport::fixed(from_deg, 0);
      w += " deg";
    }
    return w;
  };
  const auto day_label = [](double dt_k) {
    std::string d = "ISA";
    if (dt_k != 0.0) {
      d += dt_k > 0.0 ? "+" : "";
      d += uavexport::fixed(dt_k, 0);
    }
    return d;
  };
  const auto clr = [](double v) {
    std::string c = "-";
    if (std::isfinite(v)) {
      c = uavexport::fixed(v, 1);
      c += " m";
    }
    return c;
  };
  os << "| aircraft | day | wind | cases | site route at detection | gate reached | no reachable site (final) | "
        "min clearance before the gate |\n|---|---|---|---:|---:|---:|---:|---:|\n";
  Row all;
  for (std::size_t i = 0; i < s.cases.size();) {
    Row r;
    const EngineOutCase& first = s.cases[i];
    std::size_t j = i;
    for (; j < s.cases.size() && s.cases[j].isa_offset_k == first.isa_offset_k &&
           (s.cases[j].wind_from_deg == first.wind_from_deg ||
            (!std::isfinite(s.cases[j].wind_from_deg) && !std::isfinite(first.wind_from_deg)));
         ++j) {
      add(r, s.cases[j]);
      add(all, s.cases[j]);
    }
    os << "| " << first.aircraft << " | " << day_label(first.isa_offset_k) << " | " << wind_label(first.wind_from_deg)
       << " | " << r.n << " | " << r.site << " | " << r.reached << " | " << r.off << " | " << clr(r.min_clr) << " |\n";
    i = j;
  }
  os << "| **all** | | | **" << all.n << "** | **" << all.site << "** | **" << all.reached << "** | **" << all.off
     << "** | **" << clr(all.min_clr) << "** |\n\n";
  os << "Mission " << uavexport::fixed(s.mission_s, 1) << " s without a failure (" << s.scenario_path << ", "
     << s.profile_path << ").\n";
  bool any = false;
  for (const EngineOutCase& c : s.cases) {
    if (c.reached_gate) {
      continue;
    }
    if (!any) {
      os << "\nCases without a gate (status at the detection -> at the end; to fly one again, `uav-sim --lockstep` "
            "with a schedule holding `[truth] isa_offset_k`, `wind_mps` and one `engine_failure` at `fail_at_s`):\n\n"
            "| day | wind | fail at | detection | end | site | ground contact | min clearance |\n"
            "|---|---|---:|---|---|---|---|---:|\n";
      any = true;
    }
    os << "| " << day_label(c.isa_offset_k) << " | " << wind_label(c.wind_from_deg) << " | "
       << uavexport::fixed(c.fail_at_s, 1) << " s | " << c.status << " | " << c.final_status << " | "
       << (c.site.empty() ? "-" : c.site) << " | " << (c.ground_contact ? "yes" : "no") << " | "
       << uavexport::fixed(c.min_clearance_m, 1) << " m |\n";
  }
}

}  // namespace sim_runner
