#include "sim_runner/report.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "export/format.hpp"
#include "export/json_writer.hpp"
#include "firmware_linux/counters_json.hpp"
#include "glide_outcome.hpp"
#include "sim_bus/summary_json.hpp"
#include "sim_runner/flyability.hpp"
#include "sim_runner/lockstep.hpp"

namespace sim_runner {

namespace hn = hal::native;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr std::uint64_t kEventWindowNs = 60'000'000'000ULL;

double secs(std::uint64_t ns) { return static_cast<double>(ns) * 1e-9; }

bool is_truth(sim_bus::FaultType t) {
  return t == sim_bus::FaultType::kEnginePowerLoss || t == sim_bus::FaultType::kEngineFailure ||
         t == sim_bus::FaultType::kChtOverheat || t == sim_bus::FaultType::kOatStep ||
         t == sim_bus::FaultType::kHotDay;
}

std::string fx(double v, int d) { return std::isfinite(v) ? uavexport::fixed(v, d) : std::string("n/a"); }

std::string event_label(const sim_bus::FaultSpec& f) {
  switch (f.type) {
    case sim_bus::FaultType::kEnginePowerLoss: return "power loss " + uavexport::fixed(f.fraction * 100.0, 0) + " %";
    case sim_bus::FaultType::kEngineFailure: return "engine failure";
    case sim_bus::FaultType::kChtOverheat: return "CHT overheat (cooling loss " + uavexport::fixed(f.fraction * 100.0, 0) + " %)";
    case sim_bus::FaultType::kOatStep:
      return "OAT step " + std::string(f.value_k >= 0.0 ? "+" : "") + uavexport::fixed(f.value_k, 1) + " K";
    case sim_bus::FaultType::kHotDay:
      return "hot day ISA" + std::string(f.value_k >= 0.0 ? "+" : "") + uavexport::fixed(f.value_k, 0) + " K";
    default: break;
  }
  std::string s = sim_bus::to_string(f.type);
  if (sim_bus::is_message_fault(f.type)) {
    s += std::string(" ") + hn::to_string(f.message);
  }
  return s;
}

// Truth's available power at mission time t from the recorder's samples:
// the last sample at or before t, or (later = true) the first sample after t
// (a fault applied at t shows in the engine's outputs from the next physics
// step on).
double power_at(const FlightRecorder* rec, double t_s, bool later) {
  if (rec == nullptr || rec->track().empty()) {
    return kNaN;
  }
  const auto& tr = rec->track();
  if (later) {
    for (const TrackSample& s : tr) {
      if (s.t_s > t_s + 1e-9) {
        return s.power_available_w;
      }
    }
    return tr.back().power_available_w;
  }
  double p = tr.front().power_available_w;
  for (const TrackSample& s : tr) {
    if (s.t_s > t_s + 1e-9) {
      break;
    }
    p = s.power_available_w;
  }
  return p;
}

LimitsSnapshot snap(const sim_bus::LimitsSample& l, const FlightRecorder* rec, bool later_power = false) {
  LimitsSnapshot s;
  const double t_s = secs(l.t_ns);
  static_cast<LimitsPoint&>(s) = limits_point(l, t_s, power_at(rec, t_s, later_power));
  s.max_climb_rate_mps = l.has_b ? l.b.max_climb_rate_mps : kNaN;
  s.range_m = l.has_b ? l.b.range_m : kNaN;
  s.source = sim_bus::value_name(hn::MsgId::kPlnLimitsA, "LimitsSource", static_cast<int>(l.a.limits_source));
  return s;
}

const BusRoute* find_route(const RouteCollector* c, std::uint8_t id, std::uint16_t crc) {
  if (c == nullptr) {
    return nullptr;
  }
  for (const BusRoute& r : c->routes()) {
    if (r.header.route_id == id && r.crc16 == crc) {
      return &r;
    }
  }
  return nullptr;
}

const char* state_name(hn::PlannerState s) {
  return sim_bus::value_name(hn::MsgId::kPlnHeartbeat, "PlannerState", static_cast<int>(s));
}
const char* health_name(hn::NodeHealth h) {
  return sim_bus::value_name(hn::MsgId::kPlnHeartbeat, "Health", static_cast<int>(h));
}
}  // namespace

ReportInputs lockstep_report_inputs(const LockstepRunner& runner, const Mission& mission) {
  ReportInputs in;
  in.mission = &mission;
  in.summary = &runner.sim().summary();
  in.recorder = &runner.recorder();
  in.routes = &runner.routes();
  in.app = &runner.app();
  in.mode = "lockstep";
  in.stop = to_string(runner.stop_reason());
  return in;
}

MissionReport build_report(const ReportInputs& in) {
  MissionReport r;
  const Mission& m = *in.mission;
  const sim_bus::Summary& s = *in.summary;
  r.mode = in.mode;
  r.scenario = m.scenario_name;
  r.profile = m.profile_name;
  r.faults = m.faults.name;
  r.seed = m.sim.seed;
  r.stop = in.stop;
  r.mission_time_s = s.mission_time_s;
  r.wall_time_s = in.wall_time_s;
  r.cpu_time_s = in.cpu_time_s;
  r.goal_reached = s.goal_reached;
  r.time_to_goal_s = s.goal_reached ? s.time_to_goal_s : kNaN;
  r.tracking = s.tracking;
  r.required_clearance_m = m.sim.clearance_m;
  r.min_clearance_m = s.min_clearance_m;
  r.min_clearance_at_s = s.min_clearance_at_s;
  r.min_clearance_e_m = s.min_clearance_e_m;
  r.min_clearance_n_m = s.min_clearance_n_m;
  r.time_below_clearance_s = s.time_below_clearance_s;
  r.time_in_no_fly_s = s.time_in_no_fly_s;
  r.terrain_impact = s.terrain_impact;
  r.fuel_used_kg = s.fuel_used_kg;
  r.replans = s.replans;
  r.route_transfers_accepted = s.routes_accepted;
  r.route_rebroadcasts = s.route_rebroadcasts;
  r.routes_rejected = s.routes_rejected;
  r.route_requests = s.route_requests_sent;
  r.bad_frames = s.bad_frames;
  r.heartbeats = s.heartbeat_frames;
  r.heartbeat_flags_seen = sim_bus::evidence_names(s.heartbeat_flags_seen);
  r.worst_can_error_state = sim_bus::value_name(hn::MsgId::kPlnHeartbeat, "CanErrorState", s.worst_can_error_state);

  // Limits: those the first route was planned under (the last set received
  // before it was activated; else the first live set), every epoch, the last.
  if (!s.limits.empty()) {
    r.has_limits = true;
    std::uint64_t first_route_ns = UINT64_MAX;
    for (const sim_bus::RouteRecord& rec : s.routes) {
      if (rec.activated) {
        first_route_ns = rec.t_ns;
        break;
      }
    }
    const sim_bus::LimitsSample* first = nullptr;
    for (const sim_bus::LimitsSample& l : s.limits) {
      if (first_route_ns != UINT64_MAX) {
        if (l.t_ns > first_route_ns) {
          break;
        }
        first = &l;
      } else if (l.a.limits_source == hn::LimitsSource::kLive && !l.a.degraded && l.a.limits_valid) {
        first = &l;
        break;
      }
    }
    // The engine's power shown with a set of limits is the truth's just after
    // the set was published (a fault applied at t shows from the next physics
    // step on): the same rule for every snapshot, so "after" and "at the end"
    // cannot disagree about the same moment.
    r.limits_first = snap(first != nullptr ? *first : s.limits.front(), in.recorder, true);
    r.limits_last = snap(s.limits.back(), in.recorder, true);
    for (std::size_t i = 0; i < s.limits.size(); ++i) {
      if (i == 0 || s.limits[i].a.limits_epoch != s.limits[i - 1].a.limits_epoch) {
        r.limits_epochs.push_back(snap(s.limits[i], in.recorder, true));
      }
    }
  }
  if (in.recorder != nullptr) {
    r.limits_over_time = in.recorder->limits();
  }

  // Routes the autopilot activated.
  for (const sim_bus::RouteRecord& rec : s.routes) {
    if (!rec.activated) {
      continue;
    }
    RouteReport rr;
    rr.t_s = secs(rec.t_ns);
    rr.route_id = rec.route_id;
    rr.reason = sim_bus::value_name(hn::MsgId::kPlnRouteHdr, "ReplanReason", static_cast<int>(rec.reason));
    rr.limits_epoch = rec.limits_epoch;
    rr.cost_m = rec.declared_length_m;
    rr.length_3d_m = rec.length_m;
    if (const BusRoute* br = find_route(in.routes, rec.route_id, rec.crc16)) {
      rr.points = br->waypoints;
      const RouteShape sh = route_shape(rr.points);
      rr.max_climb_deg = sh.max_climb_deg;
      rr.max_turn_deg = sh.max_turn_deg;
    } else {
      rr.max_climb_deg = kNaN;
      rr.max_turn_deg = kNaN;
    }
    rr.theta_max_deg = kNaN;
    rr.beta_max_deg = kNaN;
    for (const sim_bus::LimitsSample& l : s.limits) {
      if (l.t_ns > rec.t_ns) {
        break;
      }
      if (l.a.limits_epoch == rec.limits_epoch) {
        rr.theta_max_deg = l.a.theta_max_deg;
        rr.beta_max_deg = l.a.beta_max_deg;
      }
    }
    r.routes.push_back(std::move(rr));
  }

  // Faults, and for truth events the limits before and after.
  for (const sim_bus::FaultRecord& f : s.faults) {
    FaultReport fr;
    fr.label = f.spec.label.empty() ? std::string(sim_bus::to_string(f.spec.type)) : f.spec.label;
    fr.type = sim_bus::to_string(f.spec.type);
    fr.start_s = secs(f.spec.start_ns);
    fr.end_s = f.spec.end_ns == sim_bus::kForeverNs || sim_bus::is_event_fault(f.spec.type) ? kNaN : secs(f.spec.end_ns);
    fr.started = f.started;
    fr.frames_affected = f.frames_affected;
    fr.frames_injected = f.frames_injected;
    fr.expected = sim_bus::evidence_names(sim_bus::expected_evidence(f.spec));
    fr.evidence = sim_bus::evidence_names(f.evidence);
    fr.first_evidence_s = f.evidence != 0U ? secs(f.first_evidence_ns) : kNaN;
    fr.seen = f.seen;
    r.faults_report.push_back(fr);
    if (!is_truth(f.spec.type) || !f.started) {
      continue;
    }
    EventLimits ev;
    ev.label = event_label(f.spec);
    ev.t_s = secs(f.started_ns);
    // Before: the last limits the simulator received strictly before the
    // event (none for an event at take-off). After: the first limits of a
    // new epoch within 60 s (after a take-off event: the first live set).
    const sim_bus::LimitsSample* before = nullptr;
    const sim_bus::LimitsSample* after = nullptr;
    for (const sim_bus::LimitsSample& l : s.limits) {
      if (l.t_ns < f.started_ns) {
        before = &l;
        continue;
      }
      if (l.t_ns > f.started_ns + kEventWindowNs) {
        break;
      }
      const bool is_new = before != nullptr ? l.a.limits_epoch != before->a.limits_epoch
                                            : (l.a.limits_source == hn::LimitsSource::kLive && !l.a.degraded);
      if (is_new && after == nullptr) {
        after = &l;
      }
      // Prefer the first record whose LIMITS_B belongs to the same epoch
      // (A and B of a new epoch arrive as two frames).
      if (after != nullptr && l.a.limits_epoch == after->a.limits_epoch && l.has_b &&
          l.b.limits_epoch == l.a.limits_epoch) {
        after = &l;
        break;
      }
    }
    if (before != nullptr) {
      ev.has_before = true;
      ev.before = snap(*before, in.recorder, true);
    }
    if (after != nullptr) {
      ev.has_after = true;
      ev.after = snap(*after, in.recorder, true);
    }
    // A replan: a route activated after the event (the first route of the
    // flight is not a replan).
    for (std::size_t k = 1; k < r.routes.size(); ++k) {
      const RouteReport& rr = r.routes[k];
      if (rr.t_s >= ev.t_s && rr.t_s <= ev.t_s + secs(kEventWindowNs)) {
        ev.replanned = true;
        ev.replan_t_s = rr.t_s;
        break;
      }
    }
    r.events.push_back(ev);
  }

  if (in.app != nullptr) {
    FirmwareReport fw;
    fw.counters = in.app->counters();
    fw.input_faults = in.app->input_fault_count();
    fw.final_state = state_name(in.app->state());
    fw.final_health = health_name(in.app->health());
    r.firmware = fw;
  }

  if (s.glide.engine_failed) {
    const sim_bus::GlideOutcome& g = s.glide;
    EngineOutReport e;
    e.failed_at_s = g.failed_at_s;
    e.detected_at_s = kNaN;
    e.site = g.emergency_route ? g.site : std::string();
    detail::take_gate_outcome(g, e);
    e.margin_m = kNaN;
    e.status = !g.emergency_route ? "no_glide_route" : (e.site.empty() ? "no_reachable_site" : "site_route");
    e.gate = {g.gate_e_m, g.gate_n_m, g.gate_u_m};
    if (in.app != nullptr) {
      const firmware::EngineOut& eo = in.app->engine_out();
      if (eo.detected_ns() > 0U || eo.active()) {
        e.detected_at_s = static_cast<double>(eo.detected_ns()) * 1e-9;
      }
      if (eo.has_plan()) {
        e.status = glide::to_string(eo.last_plan().status);
        if (eo.last_plan().status != glide::GlideStatus::kSiteRoute) {
          e.site.clear();
        }
      }
      if (eo.has_detection_plan()) {
        const glide::GlidePlan& p0 = eo.detection_plan();
        e.margin_m = detail::site_margin_m(p0);
        for (std::size_t i = 0; i < glide::kFootprintDirections; ++i) {
          e.footprint.push_back({p0.footprint.end_e_m[i], p0.footprint.end_n_m[i]});
        }
        for (std::size_t i = 0; i < p0.route.count; ++i) {
          e.first_route.push_back({p0.route.points[i].x(), p0.route.points[i].y(), p0.route.points[i].z()});
        }
      }
      if (eo.has_plan()) {
        const glide::GlideRoute& lr = eo.last_plan().route;
        for (std::size_t i = 0; i < lr.count; ++i) {
          e.last_route.push_back({lr.points[i].x(), lr.points[i].y(), lr.points[i].z()});
        }
      }
    } else {
      for (const sim_bus::HeartbeatSample& h : s.heartbeats) {
        if (h.hb.planner_state == hal::native::PlannerState::kEngineOut) {
          e.detected_at_s = static_cast<double>(h.t_ns) * 1e-9;
          break;
        }
      }
    }
    r.engine_out = e;
  }

  r.clearance_kept = !s.terrain_impact && s.min_clearance_m >= m.sim.clearance_m;
  if (r.engine_out) {
    // An engine failure ends at a site's gate (or, with none in reach, where
    // the onboard application said so): the goal is not the test.
    const EngineOutReport& e = *r.engine_out;
    const bool honest_off_field = e.status == "no_reachable_site";
    r.clearance_kept = e.min_clearance_m >= m.sim.clearance_m;
    if (!e.reached_gate && !honest_off_field) {
      r.failures.push_back(e.gate_crossed ? "engine out: the gate was crossed outside its tolerance"
                                          : "engine out: no site's gate reached");
    }
    if (!honest_off_field && !r.clearance_kept) {
      r.failures.push_back("engine out: " + uavexport::fixed(e.min_clearance_m, 1) +
                           " m above the terrain before the gate (required " + uavexport::fixed(m.sim.clearance_m, 0) +
                           " m)");
    }
    r.passed = r.failures.empty();
    return r;
  }
  if (!s.goal_reached) {
    r.failures.push_back("goal not reached");
  }
  if (s.terrain_impact) {
    r.failures.push_back("terrain impact");
  } else if (!r.clearance_kept) {
    r.failures.push_back("clearance not kept: " + uavexport::fixed(s.min_clearance_m, 1) + " m above the terrain at " +
                         uavexport::fixed(s.min_clearance_at_s, 1) + " s (required " +
                         uavexport::fixed(m.sim.clearance_m, 0) + " m, " +
                         uavexport::fixed(s.time_below_clearance_s, 2) + " s below)");
  }
  r.passed = r.failures.empty();
  return r;
}

// ---- text --------------------------------------------------------------------------------------
namespace {
void limits_line(std::ostream& os, const LimitsSnapshot& l) {
  os << "theta_max " << fx(l.theta_max_deg, 2) << " deg, beta_max " << fx(l.beta_max_deg, 2) << " deg, l_min "
     << fx(l.l_min_m, 0) << " m, planning airspeed " << fx(l.planning_airspeed_mps, 2) << " m/s, climb rate "
     << fx(l.max_climb_rate_mps, 1) << " m/s, available power " << fx(l.power_available_w / 1000.0, 2) << " kW";
}
}  // namespace

void write_report_text(const MissionReport& r, std::ostream& os) {
  os << "uav-sim " << r.mode << ": scenario " << r.scenario << ", profile " << r.profile << ", faults "
     << (r.faults.empty() ? std::string("none") : r.faults) << ", seed " << r.seed << "\n";
  if (r.goal_reached && r.stop == "goal reached") {
    // The run goes on for --after-goal-s after the goal: say so, or the end
    // time and the goal time below read as a contradiction.
    os << "  stopped: at " << fx(r.mission_time_s, 1) << " s mission time, "
       << fx(r.mission_time_s - r.time_to_goal_s, 1) << " s after the goal was reached (--after-goal-s)";
  } else {
    os << "  stopped: " << r.stop << " at " << fx(r.mission_time_s, 1) << " s mission time";
  }
  if (r.cpu_time_s > 0.0) {
    os << " (" << fx(r.cpu_time_s, 3) << " s CPU)";
  } else if (r.wall_time_s > 0.0) {
    os << " (" << fx(r.wall_time_s, 1) << " s wall)";
  }
  os << "\n";
  if (r.has_limits) {
    os << "  limits at the start (planned under; " << fx(r.limits_first.t_s, 2) << " s, epoch " << int{r.limits_first.epoch} << ", "
       << r.limits_first.source << "): ";
    limits_line(os, r.limits_first);
    os << "\n";
  } else {
    os << "  limits: none received\n";
  }
  for (const EventLimits& e : r.events) {
    if (!e.has_before) {
      os << "  " << e.label << " from take-off (in the limits at the start)\n";
      continue;
    }
    os << "  " << e.label << " at " << fx(e.t_s, 1) << " s:\n";
    if (e.has_before) {
      os << "    before (" << fx(e.before.t_s, 2) << " s, epoch " << int{e.before.epoch} << "): ";
      limits_line(os, e.before);
      os << "\n";
    }
    if (e.has_after) {
      os << "    after  (" << fx(e.after.t_s, 2) << " s, epoch " << int{e.after.epoch} << "): ";
      limits_line(os, e.after);
      os << "\n";
    } else {
      os << "    after: no new limits epoch within 60 s\n";
    }
    if (e.replanned) {
      os << "    replan: new route active at " << fx(e.replan_t_s, 2) << " s\n";
    } else {
      os << "    replan: none within 60 s\n";
    }
  }
  if (r.has_limits) {
    os << "  last limits received (" << fx(r.limits_last.t_s, 2) << " s, epoch " << int{r.limits_last.epoch}
       << (r.limits_last.valid ? "" : ", NOT VALID: unusable for planning") << "): ";
    limits_line(os, r.limits_last);
    os << "\n";
  }
  os << "  routes: " << r.routes.size() << " flown, " << r.replans << " replan" << (r.replans == 1 ? "" : "s") << ", "
     << r.route_transfers_accepted << " transfers accepted (" << r.route_rebroadcasts << " re-broadcasts), "
     << r.routes_rejected << " rejected\n";
  for (const RouteReport& rt : r.routes) {
    os << "    id " << int{rt.route_id} << " at " << fx(rt.t_s, 2) << " s, " << rt.reason << ", epoch "
       << int{rt.limits_epoch} << ": cost " << fx(rt.cost_m, 0) << " m, " << rt.points.size()
       << " waypoints, steepest segment " << fx(rt.max_climb_deg, 1) << " deg (theta_max " << fx(rt.theta_max_deg, 1)
       << "), largest turn " << fx(rt.max_turn_deg, 1) << " deg (beta_max " << fx(rt.beta_max_deg, 1) << ")\n";
  }
  os << "  tracking: cross-track max " << fx(r.tracking.max_cross_track_m, 1) << " m, mean "
     << fx(r.tracking.mean_cross_track_m, 2) << " m; vertical max " << fx(r.tracking.max_vertical_m, 1) << " m, mean "
     << fx(r.tracking.mean_vertical_m, 2) << " m\n";
  os << "  clearance: min " << fx(r.min_clearance_m, 1) << " m above the terrain at " << fx(r.min_clearance_at_s, 1)
     << " s (" << fx(r.min_clearance_e_m, 0) << " E, " << fx(r.min_clearance_n_m, 0) << " N), required "
     << fx(r.required_clearance_m, 0) << " m: " << (r.clearance_kept ? "kept" : "NOT kept") << "\n";
  os << "  goal: " << (r.goal_reached ? "reached at " + fx(r.time_to_goal_s, 1) + " s" : std::string("not reached"))
     << "; fuel used " << fx(r.fuel_used_kg, 3) << " kg\n";
  std::size_t seen = 0;
  for (const FaultReport& f : r.faults_report) {
    seen += f.seen ? 1U : 0U;
  }
  // "Seen" is whether the onboard application showed any reaction on the bus;
  // it is reported, not judged (the result below does not depend on it).
  os << "  faults: " << r.faults_report.size() << " scheduled, " << seen
     << " with a visible reaction of the onboard application\n";
  for (const FaultReport& f : r.faults_report) {
    os << "    " << f.label << " at " << fx(f.start_s, 1) << " s: "
       << (f.seen ? "reaction seen" : "no visible reaction (expected for faults it rides through)");
    if (!f.evidence.empty()) {
      os << " (";
      for (std::size_t i = 0; i < f.evidence.size(); ++i) {
        os << (i == 0 ? "" : ", ") << f.evidence[i];
      }
      os << ", first at " << fx(f.first_evidence_s, 2) << " s)";
    }
    if (f.frames_affected + f.frames_injected > 0U) {
      os << ", " << f.frames_affected << " frames affected, " << f.frames_injected << " injected";
    }
    os << "\n";
  }
  if (r.firmware) {
    const FirmwareReport& fw = *r.firmware;
    const firmware::AppCounters& c = fw.counters;
    os << "  onboard application: " << c.steps << " steps, " << c.replans_started << " plans started, "
       << c.routes_activated << " routes, " << c.no_solution << " without a solution, "
       << c.routes_kept << " kept the route in force, "
       << c.limits_epochs
       << " limits epochs, " << c.holds_entered << " escape holds (" << c.hold_search_failures
       << " searches without a clear one), final state " << fw.final_state << " / " << fw.final_health << "\n";
    if (c.limits_epochs >= 16U) {
      os << "    (the bus numbers limits epochs mod 16: with " << c.limits_epochs
         << " epochs in this flight the epoch numbers above repeat)\n";
    }
  }
  if (r.engine_out) {
    const EngineOutReport& e = *r.engine_out;
    os << "  engine out: failed at " << fx(e.failed_at_s, 1) << " s, detected at " << fx(e.detected_at_s, 2) << " s ("
       << fx(e.detected_at_s - e.failed_at_s, 2) << " s later), " << e.glide_routes << " glide routes, " << e.status;
    if (!e.site.empty()) {
      os << " to " << e.site;
      if (std::isfinite(e.margin_m)) {
        os << " (margin " << fx(e.margin_m, 0) << " m at detection)";
      }
    }
    os << "\n    ";
    if (e.gate_crossed) {
      os << "gate " << (e.reached_gate ? "reached" : "crossed outside its tolerance") << " at "
         << fx(r.mission_time_s, 1) << " s: lateral error " << fx(e.gate_lateral_error_m, 1) << " m, height error "
         << fx(e.gate_height_error_m, 1) << " m";
    } else if (e.ground_contact) {
      os << "on the ground";
    } else {
      os << "no gate crossed";
    }
    os << "; min clearance before the gate " << fx(e.min_clearance_m, 1) << " m (required "
       << fx(r.required_clearance_m, 0) << " m)\n";
  }
  os << "  result: " << (r.passed ? "PASSED" : "FAILED");
  for (std::size_t i = 0; i < r.failures.size(); ++i) {
    os << (i == 0 ? " (" : "; ") << r.failures[i];
  }
  os << (r.failures.empty() ? "" : ")") << "\n";
}

// ---- JSON --------------------------------------------------------------------------------------
namespace {
void limits_json(uavexport::JsonWriter& j, const LimitsSnapshot& l) {
  j.begin_object();
  j.key("t_s").number(l.t_s, 3);
  j.key("epoch").unsigned_integer(l.epoch);
  j.key("source").string(l.source);
  j.key("valid").boolean(l.valid);
  j.key("degraded").boolean(l.degraded);
  j.key("theta_max_deg").number(l.theta_max_deg, 2);
  j.key("beta_max_deg").number(l.beta_max_deg, 2);
  j.key("l_min_m").number(l.l_min_m, 0);
  j.key("planning_airspeed_mps").number(l.planning_airspeed_mps, 2);
  j.key("max_climb_rate_mps").number(l.max_climb_rate_mps, 1);
  j.key("range_m").number(l.range_m, 0);
  j.key("power_available_w").number(l.power_available_w, 1);
  j.end_object();
}
void strings(uavexport::JsonWriter& j, const std::vector<std::string>& v) {
  j.begin_array(true);
  for (const std::string& s : v) {
    j.string(s);
  }
  j.end_array();
}
}  // namespace

void waypoints_json(uavexport::JsonWriter& j, const std::vector<hal::native::RouteWaypoint>& points) {
  j.begin_array();
  for (const auto& p : points) {
    j.begin_array(true).number(p.east_m, 1).number(p.north_m, 1).number(p.up_m, 3).end_array();
  }
  j.end_array();
}

void write_report_json(const MissionReport& r, std::ostream& os) {
  uavexport::JsonWriter j;
  j.begin_object();
  j.key("mode").string(r.mode);
  j.key("scenario").string(r.scenario);
  j.key("profile").string(r.profile);
  j.key("faults").string(r.faults);
  j.key("seed").unsigned_integer(r.seed);
  j.key("stop").string(r.stop);
  j.key("mission_time_s").number(r.mission_time_s, 3);
  j.key("result").begin_object();
  j.key("passed").boolean(r.passed);
  j.key("goal_reached").boolean(r.goal_reached);
  j.key("clearance_kept").boolean(r.clearance_kept);
  j.key("failures");
  strings(j, r.failures);
  j.end_object();
  j.key("time_to_goal_s").number(r.time_to_goal_s, 2);
  j.key("tracking").begin_object();
  j.key("max_cross_track_m").number(r.tracking.max_cross_track_m, 3);
  j.key("mean_cross_track_m").number(r.tracking.mean_cross_track_m, 3);
  j.key("max_vertical_m").number(r.tracking.max_vertical_m, 3);
  j.key("mean_vertical_m").number(r.tracking.mean_vertical_m, 3);
  j.key("tracked_s").number(r.tracking.tracked_s, 2);
  j.end_object();
  j.key("clearance").begin_object();
  j.key("required_m").number(r.required_clearance_m, 1);
  j.key("min_m").number(r.min_clearance_m, 3);
  j.key("min_at_s").number(r.min_clearance_at_s, 2);
  j.key("min_east_m").number(r.min_clearance_e_m, 1);
  j.key("min_north_m").number(r.min_clearance_n_m, 1);
  j.key("time_below_required_s").number(r.time_below_clearance_s, 2);
  j.key("time_in_no_fly_s").number(r.time_in_no_fly_s, 2);
  j.key("terrain_impact").boolean(r.terrain_impact);
  j.end_object();
  j.key("fuel_used_kg").number(r.fuel_used_kg, 4);
  j.key("replans").unsigned_integer(r.replans);
  j.key("routes").begin_array();
  for (const RouteReport& rt : r.routes) {
    j.begin_object();
    j.key("t_s").number(rt.t_s, 3);
    j.key("route_id").unsigned_integer(rt.route_id);
    j.key("reason").string(rt.reason);
    j.key("limits_epoch").unsigned_integer(rt.limits_epoch);
    j.key("cost_m").number(rt.cost_m, 1);
    j.key("length_3d_m").number(rt.length_3d_m, 2);
    j.key("waypoints").unsigned_integer(rt.points.size());
    j.key("max_climb_deg").number(rt.max_climb_deg, 3);
    j.key("max_turn_deg").number(rt.max_turn_deg, 3);
    j.key("theta_max_deg").number(rt.theta_max_deg, 2);
    j.key("beta_max_deg").number(rt.beta_max_deg, 2);
    j.key("points");
    waypoints_json(j, rt.points);
    j.end_object();
  }
  j.end_array();
  j.key("route_transfers").begin_object();
  j.key("accepted").unsigned_integer(r.route_transfers_accepted);
  j.key("rebroadcasts").unsigned_integer(r.route_rebroadcasts);
  j.key("rejected").unsigned_integer(r.routes_rejected);
  j.key("requests").unsigned_integer(r.route_requests);
  j.key("bad_frames").unsigned_integer(r.bad_frames);
  j.end_object();
  j.key("limits").begin_object();
  j.key("received").boolean(r.has_limits);
  if (r.has_limits) {
    j.key("first");
    limits_json(j, r.limits_first);
    j.key("last");
    limits_json(j, r.limits_last);
  }
  j.key("epochs").begin_array();
  for (const LimitsSnapshot& l : r.limits_epochs) {
    limits_json(j, l);
  }
  j.end_array();
  j.key("events").begin_array();
  for (const EventLimits& e : r.events) {
    j.begin_object();
    j.key("label").string(e.label);
    j.key("t_s").number(e.t_s, 3);
    if (e.has_before) {
      j.key("before");
      limits_json(j, e.before);
    }
    if (e.has_after) {
      j.key("after");
      limits_json(j, e.after);
    }
    j.key("replanned").boolean(e.replanned);
    j.key("replan_t_s").number(e.replanned ? e.replan_t_s : kNaN, 3);
    j.end_object();
  }
  j.end_array();
  j.key("over_time").begin_array();
  for (const LimitsPoint& l : r.limits_over_time) {
    j.begin_object(true);
    j.key("t_s").number(l.t_s, 2);
    j.key("theta_max_deg").number(l.theta_max_deg, 2);
    j.key("beta_max_deg").number(l.beta_max_deg, 2);
    j.key("power_available_w").number(l.power_available_w, 0);
    j.key("epoch").unsigned_integer(l.epoch);
    j.end_object();
  }
  j.end_array();
  j.end_object();
  j.key("faults").begin_array();
  for (const FaultReport& f : r.faults_report) {
    j.begin_object();
    j.key("label").string(f.label);
    j.key("type").string(f.type);
    j.key("start_s").number(f.start_s, 3);
    j.key("end_s").number(f.end_s, 3);
    j.key("started").boolean(f.started);
    j.key("frames_affected").unsigned_integer(f.frames_affected);
    j.key("frames_injected").unsigned_integer(f.frames_injected);
    j.key("expected");
    strings(j, f.expected);
    j.key("evidence");
    strings(j, f.evidence);
    j.key("first_evidence_s").number(f.first_evidence_s, 3);
    j.key("seen").boolean(f.seen);
    j.end_object();
  }
  j.end_array();
  j.key("heartbeats").begin_object();
  j.key("frames").unsigned_integer(r.heartbeats);
  j.key("flags_seen");
  strings(j, r.heartbeat_flags_seen);
  j.key("worst_can_error_state").string(r.worst_can_error_state);
  j.end_object();
  if (r.engine_out) {
    const EngineOutReport& e = *r.engine_out;
    j.key("engine_out").begin_object();
    j.key("detected_at_s").number(e.detected_at_s, 3);
    j.key("site").string(e.site);
    j.key("reached_gate").boolean(e.reached_gate);
    j.key("gate_lateral_error_m").number(e.gate_lateral_error_m, 2);
    j.key("gate_height_error_m").number(e.gate_height_error_m, 2);
    j.key("min_clearance_m").number(e.min_clearance_m, 2);
    j.key("status").string(e.status);
    j.end_object();
  }
  if (r.firmware) {
    const FirmwareReport& fw = *r.firmware;
    const firmware::AppCounters& c = fw.counters;
    j.key("firmware").begin_object();
    firmware::linux_process::app_counters_json(j, c);
    j.key("input_faults").unsigned_integer(fw.input_faults);
    j.key("final_state").string(fw.final_state);
    j.key("final_health").string(fw.final_health);
    j.end_object();
  }
  j.end_object();
  os << j.str() << "\n";
}

// ---- picture -----------------------------------------------------------------------------------
render::FlightScene make_flight_scene(const MissionReport& r, const Mission& m, const FlightRecorder& rec) {
  render::FlightScene sc;
  sc.world.set_world(m.box, m.sim.clearance_m, m.sim.peaks, m.sim.zones);
  sc.title = "uav-sim " + r.mode + ": " + r.scenario + ", " + r.profile +
             (r.faults.empty() ? std::string() : ", " + r.faults);
  sc.subtitle = (r.goal_reached ? "goal reached at " + fx(r.time_to_goal_s, 1) + " s" : std::string("goal not reached")) +
                ", " + std::to_string(r.replans) + " replan" + (r.replans == 1 ? "" : "s") + ", cross-track max " +
                fx(r.tracking.max_cross_track_m, 1) + " m, min clearance " + fx(r.min_clearance_m, 1) + " m";
  sc.start = {m.sim.start.e_m, m.sim.start.n_m, m.sim.start.u_m};
  sc.goal = {m.sim.goal.e_m, m.sim.goal.n_m, m.sim.goal.u_m};
  for (const TrackSample& t : rec.track()) {
    sc.track.push_back({t.t_s, t.e_m, t.n_m, t.u_m});
  }
  for (const RouteReport& rt : r.routes) {
    if (rt.points.size() < 2 || (r.engine_out && rt.reason == "ENGINE_OUT")) {
      continue;  // the glide routes are drawn as the glide's (first and last)
    }
    render::PlannedRoute pr;
    pr.time_s = rt.t_s;
    pr.label = rt.reason;
    pr.id = rt.route_id;  // the id the summary and the JSON give
    for (const auto& p : rt.points) {
      pr.waypoints.push_back({p.east_m, p.north_m, p.up_m});
    }
    sc.routes.push_back(std::move(pr));
  }
  for (const LimitsPoint& l : rec.limits()) {
    sc.limits.push_back({l.t_s, l.theta_max_deg * kDegToRad, l.beta_max_deg * kDegToRad, l.power_available_w});
  }
  for (const sim_bus::FaultSpec& f : m.faults.faults) {
    if (f.start_ns <= static_cast<std::uint64_t>(r.mission_time_s * 1e9)) {
      sc.events.push_back({secs(f.start_ns), event_label(f)});
    }
  }
  std::stable_sort(sc.events.begin(), sc.events.end(),
                   [](const render::FlightEvent& a, const render::FlightEvent& c) { return a.time_s < c.time_s; });
  if (r.engine_out) {
    const EngineOutReport& e = *r.engine_out;
    render::GlideView& g = sc.glide;
    g.present = true;
    for (const auto& site : m.app.world.sites()) {
      g.sites.push_back({site.name.data(), site.x_m, site.y_m, site.has_heading, site.heading_rad, site.length_m});
    }
    for (const auto& q : e.footprint) {
      g.footprint.emplace_back(q[0], q[1]);
    }
    for (const auto& p : e.first_route) {
      g.first_route.push_back({p[0], p[1], p[2]});
    }
    for (const auto& p : e.last_route) {
      g.last_route.push_back({p[0], p[1], p[2]});
    }
    g.has_gate = std::isfinite(e.gate[0]) && std::isfinite(e.gate[1]);
    g.gate = {e.gate[0], e.gate[1], e.gate[2]};
    g.outcome = e.reached_gate ? "reached (" + e.site + "), height error " + fx(e.gate_height_error_m, 1) + " m"
                               : (e.status == "no_reachable_site" ? std::string("no reachable site: off-field")
                                                                  : std::string("not reached"));
    sc.subtitle = "engine out at " + fx(e.failed_at_s, 1) + " s, detected " + fx(e.detected_at_s - e.failed_at_s, 2) +
                  " s later; " + e.status + (e.site.empty() ? std::string() : " to " + e.site) + "; gate " +
                  g.outcome + "; min clearance before the gate " + fx(e.min_clearance_m, 1) + " m";
  }
  return sc;
}

}  // namespace sim_runner
