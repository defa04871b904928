#include "sim_runner/flyability.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

#include "perf_model/performance_model.hpp"
#include "export/format.hpp"
#include "export/json_writer.hpp"
#include "firmware/limits_adapter.hpp"
#include "hal/clock.hpp"
#include "planner/config.hpp"
#include "sim_bus/virtual_bus.hpp"
#include "sim_runner/lockstep.hpp"
#include "sim_runner/mission.hpp"

namespace sim_runner {

namespace hn = hal::native;

namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::uint64_t to_ns(double s) { return static_cast<std::uint64_t>(std::llround(s * 1e9)); }

FlightMetrics metrics_of(const sim_bus::Summary& s) {
  FlightMetrics m;
  m.flown = true;
  m.goal_reached = s.goal_reached;
  m.time_to_goal_s = s.goal_reached ? s.time_to_goal_s : kNaN;
  static_cast<sim_bus::TrackingStats&>(m) = s.tracking;
  m.min_clearance_m = s.min_clearance_m;
  m.time_below_clearance_s = s.time_below_clearance_s;
  m.terrain_impact = s.terrain_impact;
  m.replans = s.replans;
  return m;
}

// The scenario with the start at `z` (and the box ceiling raised when the
// start would sit on or above it) and the day's ISA offset.
uavcfg::Scenario variant(const uavcfg::Scenario& base, double z, double dt_k, double high_ceiling_m) {
  uavcfg::Scenario s = base;
  planner::Box b = s.world.box();
  if (z >= b.z_max_m) {
    b.z_max_m = high_ceiling_m;
    if (s.world.set_box(b) != planner::WorldStatus::kOk) {
      throw std::invalid_argument("flyability: cannot raise the box ceiling to " + uavexport::fixed(high_ceiling_m, 0) +
                                  " m");
    }
  }
  s.query.start_m.z() = z;
  s.isa_offset_k = dt_k;
  return s;
}

planner::Limits engine_limits(const perf_model::Profile& profile, double z, double dt_k, double& theta_deg,
                              double& beta_deg) {
  perf_model::FlightLimits fl{};
  const planner::Limits l =
      model_limits(profile, z, dt_k, fl, "flyability: the engine model cannot evaluate the start condition");
  theta_deg = fl.theta_max_rad * kRadToDeg;
  beta_deg = (fl.sustained_turn ? fl.beta_max_rad : 0.0) * kRadToDeg;
  return l;
}

std::string case_name(const FlyabilityCase& c) {
  return std::string(to_string(c.limits)) + " " + uavexport::fixed(c.start_altitude_m, 0) + " m ISA" +
         (c.isa_offset_k != 0.0 ? (c.isa_offset_k > 0.0 ? "+" : "") + uavexport::fixed(c.isa_offset_k, 0) : "");
}
}  // namespace

planner::Limits model_limits(const perf_model::Profile& profile, double altitude_m, double isa_offset_k,
                             perf_model::FlightLimits& fl, const char* error) {
  perf_model::FlightCondition c = perf_model::FlightCondition::unknown();
  c.altitude_m = altitude_m;
  c.isa_offset_k = isa_offset_k;
  fl = perf_model::FlightLimits{};
  (void)perf_model::compute_limits(profile, c, fl);
  planner::Limits l{};
  if (fl.status == perf_model::LimitsStatus::kInvalidInput ||
      fl.status == perf_model::LimitsStatus::kInvalidProfile ||
      firmware::to_planner_limits(fl, l) == firmware::LimitsAdaptStatus::kUnusable) {
    throw std::invalid_argument(error);
  }
  return l;
}

const char* to_string(LimitsKind k) noexcept { return k == LimitsKind::kEngine ? "engine" : "generic"; }

RouteShape route_shape(std::span<const hn::RouteWaypoint> r) noexcept {
  RouteShape s;
  double prev_course = 0.0;
  bool have_prev = false;
  for (std::size_t k = 0; k + 1 < r.size(); ++k) {
    const double dx = r[k + 1].east_m - r[k].east_m;
    const double dy = r[k + 1].north_m - r[k].north_m;
    const double dz = r[k + 1].up_m - r[k].up_m;
    const double h = std::hypot(dx, dy);
    s.max_climb_deg = std::max(s.max_climb_deg, std::atan2(std::fabs(dz), h) * kRadToDeg);
    if (h <= 0.0) {
      continue;
    }
    const double course = std::atan2(dy, dx);
    if (have_prev) {
      const double turn = std::fabs(std::remainder(course - prev_course, 2.0 * std::numbers::pi));
      s.max_turn_deg = std::max(s.max_turn_deg, turn * kRadToDeg);
    }
    prev_course = course;
    have_prev = true;
  }
  return s;
}

TurnGeometry largest_turn(const sim_bus::SimConfig& cfg, std::span<const hn::RouteWaypoint> r,
                          double start_heading_rad) {
  constexpr double kG = 9.80665;
  TurnGeometry best;
  sim_bus::Aircraft ac;
  if (ac.configure(cfg.airframe, cfg.control, sim_bus::AircraftState{}) != sim_bus::AircraftStatus::kOk) {
    throw std::invalid_argument("largest turn: bad airframe");
  }
  const double m0 = cfg.airframe.mass_empty_kg + cfg.airframe.fuel_mass_kg;
  const double w = m0 * kG;
  // The cruise policy's fraction of the top speed, as the simulator's autopilot sets it.
  double k = 1.0;
  if (cfg.cruise.policy == sim_bus::CruisePolicy::kFractionOfVmax) {
    sim_bus::Atmosphere design;
    sim_bus::AtmosphereConfig dc = cfg.atmosphere;
    dc.isa_offset_k = cfg.cruise.design_isa_offset_k;
    dc.inversion = sim_bus::InversionLayer{};
    (void)design.configure(dc);
    const sim_bus::AirState air = design.at(cfg.cruise.design_altitude_m);
    k = cfg.cruise.speed_mps /
        ac.max_level_speed_mps(air.density_kgpm3, m0, cfg.engine.rated_power_w * sim_bus::lapse_ratio(cfg.engine.lapse, air));
  }
  sim_bus::Atmosphere atmo;
  if (atmo.configure(cfg.atmosphere) != sim_bus::AtmosphereStatus::kOk) {
    throw std::invalid_argument("largest turn: bad atmosphere");
  }
  // i = 0: the turn from the start heading onto the first leg (when given).
  const bool with_start = std::isfinite(start_heading_rad);
  for (std::size_t i = with_start ? 0 : 1; i + 1 < r.size(); ++i) {
    const bool at_start = i == 0;
    const double dx0 = at_start ? std::cos(start_heading_rad) : r[i].east_m - r[i - 1].east_m;
    const double dy0 = at_start ? std::sin(start_heading_rad) : r[i].north_m - r[i - 1].north_m;
    const double dx1 = r[i + 1].east_m - r[i].east_m;
    const double dy1 = r[i + 1].north_m - r[i].north_m;
    const double h0 = std::hypot(dx0, dy0);
    if (h0 <= 0.0 || std::hypot(dx1, dy1) <= 0.0) {
      continue;
    }
    const double turn = std::fabs(std::remainder(std::atan2(dy1, dx1) - std::atan2(dy0, dx0), 2.0 * std::numbers::pi));
    const sim_bus::AirState air = atmo.at(r[i].up_m);
    const double p_full = cfg.engine.rated_power_w * sim_bus::lapse_ratio(cfg.engine.lapse, air);
    const double v_max = ac.max_level_speed_mps(air.density_kgpm3, m0, p_full);
    const double v = cfg.cruise.policy == sim_bus::CruisePolicy::kFractionOfVmax ? k * v_max : cfg.cruise.speed_mps;
    if (!(v > 0.0)) {
      continue;
    }
    const double gamma = at_start ? 0.0 : std::atan2(r[i].up_m - r[i - 1].up_m, h0);  // the leg into the turn
    const double q = 0.5 * air.density_kgpm3 * v * v;
    const double d0 = q * cfg.airframe.wing_area_m2 * cfg.airframe.cd0;
    const double dt_ind = cfg.airframe.k_induced * w * w / (q * cfg.airframe.wing_area_m2);
    const double t_full = ac.thrust_n(p_full, v) + w * std::sin(-std::min(gamma, 0.0));
    const double n_thrust = t_full > d0 ? std::sqrt((t_full - d0) / dt_ind) : 0.0;
    const double n_cl = cfg.airframe.cl_max * q * cfg.airframe.wing_area_m2 / w;
    const double n_max = std::min({n_thrust, n_cl, cfg.airframe.n_struct_max});
    const double floor_rad = cfg.control.min_bank_limit_deg * kDegToRad;
    const double bank = n_max > 1.0 / std::cos(floor_rad) ? std::acos(1.0 / n_max) : floor_rad;
    const double radius = v * v / (kG * std::tan(bank));
    if (turn * kRadToDeg > best.turn_deg) {
      best.waypoint = i;
      best.turn_deg = turn * kRadToDeg;
      best.bank_limit_deg = bank * kRadToDeg;
      best.radius_m = radius;
      best.speed_mps = v;
      // A fly-by arc tangent to both legs; at the start the turn begins at the waypoint.
      best.arc_offset_m = radius * (1.0 - std::cos(at_start ? turn : turn / 2.0));
    }
  }
  return best;
}

// ---- fixed route ---------------------------------------------------------------------------
FixedRouteFlight fly_fixed_route(const sim_bus::SimConfig& cfg, std::span<const hn::RouteWaypoint> route,
                                 double route_length_m, const FixedRouteOptions& options) {
  hn::Codec codec;
  if (codec.set_id_base(options.id_base) != hn::BaseStatus::kOk) {
    throw std::invalid_argument("fixed route: bad id base");
  }
  hn::RouteDescription d;
  d.route_id = 0;
  d.limits_epoch = 0;
  d.route_length_m = route_length_m;
  auto frames = std::make_unique<hn::RouteFrames>();
  frames->count = 0;
  if (!route.empty() && hn::encode_route(codec, d, route, *frames) != hn::RouteEncodeStatus::kOk) {
    throw std::invalid_argument("fixed route: the route does not encode (empty, too long or out of range)");
  }
  hal::ManualClock clock{0};
  sim_bus::VirtualBus bus(clock, "vcan0");
  sim_bus::PortOptions po;
  po.rx_capacity = 1024;
  sim_bus::VirtualPort& sim_port = bus.attach("sim", po);
  sim_bus::VirtualPort& planner_port = bus.attach("planner", po);
  sim_bus::SimConfig c = cfg;
  c.publish.id_base = options.id_base;
  sim_bus::Simulation sim(c, sim_port);
  if (options.faults != nullptr) {
    sim.set_fault_schedule(*options.faults, &planner_port);
  }

  FixedRouteFlight out;
  const std::uint64_t end_ns = to_ns(options.duration_s);
  std::uint64_t goal_stop = UINT64_MAX;
  for (;;) {
    const std::uint64_t t = clock.now_ns();
    sim.step(t);
    hal::CanFrame f;
    while (planner_port.receive(f) == hal::RxStatus::kFrame) {
      hn::MsgId id{};
      if (f.is_error() || codec.identify(f, id) != hn::DecodeStatus::kOk) {
        continue;
      }
      hn::DecodeInfo info;
      if (id == hn::MsgId::kPlnRouteReq) {
        hn::PlnRouteReq req;
        if (hn::is_authentic(codec.decode(f, req, info))) {
          for (std::size_t i = 0; i < frames->count; ++i) {
            (void)planner_port.send(frames->frames[i]);
          }
        }
      } else if (id == hn::MsgId::kPlnRouteAck) {
        hn::PlnRouteAck ack;
        if (hn::is_authentic(codec.decode(f, ack, info)) && ack.ack_status == hn::RouteAckStatus::kAccepted) {
          out.route_accepted = true;
        }
      }
    }
    if (options.recorder != nullptr) {
      options.recorder->observe(sim);
    }
    if (options.observer != nullptr) {
      options.observer->observe(sim);
    }
    const sim_bus::Summary& s = sim.summary();
    if (s.goal_reached && goal_stop == UINT64_MAX) {
      goal_stop = t + to_ns(options.after_goal_s);
    }
    if (s.terrain_impact || t >= end_ns || t >= goal_stop) {
      break;
    }
    std::uint64_t next = std::min({sim.next_wakeup_ns(), std::max(end_ns, t + 1U), std::max(goal_stop, t + 1U)});
    clock.set_ns(next > t ? next : t + 1'000'000U);
  }
  if (options.recorder != nullptr) {
    options.recorder->finish(sim);
  }
  out.summary = sim.summary();
  return out;
}

// ---- the study ------------------------------------------------------------------------------
FlyabilityStudy run_flyability(const perf_model::Profile& profile, const uavcfg::Scenario& scenario,
                               const FlyabilityOptions& opt) {
  if (opt.start_altitudes_m.empty() || opt.isa_offsets_k.empty()) {
    throw std::invalid_argument("flyability: no start altitude or no ISA offset");
  }
  if (!(opt.generic_theta_deg > 0.0 && opt.generic_theta_deg < 90.0 && opt.generic_beta_deg > 0.0 &&
        opt.generic_beta_deg <= 180.0)) {
    throw std::invalid_argument("flyability: generic limits out of range");
  }
  if (opt.addendum && !(std::fabs(opt.addendum_heading_off_goal_deg) <= 180.0)) {
    throw std::invalid_argument("flyability: the addendum's heading offset must be -180..180 deg");
  }
  FlyabilityStudy study;
  study.scenario_path = scenario.path;
  study.addendum_heading_off_goal_deg = opt.addendum ? opt.addendum_heading_off_goal_deg : 0.0;
  study.scenario_ceiling_m = scenario.world.box().z_max_m;
  auto planner = std::make_unique<planner::LargePlanner>();

  for (double z : opt.start_altitudes_m) {
    for (double dt : opt.isa_offsets_k) {
      const uavcfg::Scenario sc = variant(scenario, z, dt, opt.high_ceiling_m);
      // The simulator's and the application's view of this condition.
      sim_bus::FaultSchedule none;
      none.source = "flyability";
      const Mission m = make_mission(profile, sc, none, opt.seed);

      // The planner as the firmware sets it up (clearance margin floor).
      planner::PlannerConfig pc = m.app.planner;
      pc.clearance_margin_m = std::max(pc.clearance_margin_m, m.app.min_clearance_margin_m);
      planner::Query q;
      q.start_m = sc.query.start_m;
      q.goal_m = sc.query.goal_m;
      // No start heading: the route's first leg is free and the aircraft
      // starts on it (the flight measures the route's shape, not the capture
      // of a first leg that points elsewhere).
      q.has_start_heading = false;

      double eng_theta = 0.0;
      double eng_beta = 0.0;
      const planner::Limits el = engine_limits(profile, z, dt, eng_theta, eng_beta);
      // The addendum's start heading: the bearing to the goal turned clockwise.
      const double goal_bearing = std::atan2(q.goal_m.y() - q.start_m.y(), q.goal_m.x() - q.start_m.x());
      const double addendum_heading =
          std::remainder(goal_bearing - opt.addendum_heading_off_goal_deg * kDegToRad, 2.0 * std::numbers::pi);
      const auto plan_and_fly = [&](LimitsKind kind, bool addendum) {
        FlyabilityRow row;
        row.c = FlyabilityCase{kind, z, dt};
        row.addendum = addendum;
        row.ceiling_m = sc.world.box().z_max_m;
        planner::Limits lim = el;
        if (kind == LimitsKind::kGeneric) {
          lim = planner::Limits{};
          lim.theta_max_rad = opt.generic_theta_deg * kDegToRad;
          lim.beta_max_rad = opt.generic_beta_deg * kDegToRad;
          lim.min_segment_m = el.min_segment_m;
          lim.range_m = el.range_m;
          row.theta_max_deg = opt.generic_theta_deg;
          row.beta_max_deg = opt.generic_beta_deg;
        } else {
          row.theta_max_deg = eng_theta;
          row.beta_max_deg = eng_beta;
        }
        planner::Query qa = q;
        if (addendum) {
          qa.has_start_heading = true;
          qa.start_heading_rad = addendum_heading;
          row.start_heading_deg = addendum_heading * kRadToDeg;
        }
        if (planner->reset(sc.world, pc) != planner::PlanStatus::kNotStarted) {
          throw std::invalid_argument("flyability: the planner refuses the world or its settings (" + case_name(row.c) +
                                      ")");
        }
        const auto& res = planner->plan(qa, lim);
        row.plan_status = planner::to_string(res.status);
        const bool usable = res.status == planner::PlanStatus::kOk ||
                            (res.status == planner::PlanStatus::kWorkBudgetExhausted && res.route.count >= 2);
        if (usable) {
          row.route_cost_m = res.route.cost_m;
          row.waypoints = res.route.count;
          for (std::size_t i = 0; i < res.route.count; ++i) {
            row.route.push_back({res.route.points[i].x(), res.route.points[i].y(), res.route.points[i].z()});
          }
          const RouteShape sh = route_shape(row.route);
          row.route_max_climb_deg = sh.max_climb_deg;
          row.route_max_turn_deg = sh.max_turn_deg;
          const double first_leg = std::atan2(row.route[1].north_m - row.route[0].north_m,
                                              row.route[1].east_m - row.route[0].east_m);
          if (addendum) {
            row.start_turn_deg =
                std::fabs(std::remainder(first_leg - addendum_heading, 2.0 * std::numbers::pi)) * kRadToDeg;
          }
          row.turn = largest_turn(m.sim, row.route);
          if (addendum) {
            row.start_turn = largest_turn(m.sim, std::span(row.route).first(2), addendum_heading);
          }
          // The aircraft starts on the first leg, or (addendum) on the start
          // heading. The simulator's heading is clockwise from north.
          sim_bus::SimConfig flight = m.sim;
          flight.start.heading_rad = addendum ? std::numbers::pi / 2.0 - addendum_heading
                                              : std::atan2(row.route[1].east_m - row.route[0].east_m,
                                                           row.route[1].north_m - row.route[0].north_m);
          if (flight.start.heading_rad < 0.0) {
            flight.start.heading_rad += 2.0 * std::numbers::pi;
          }
          const FixedRouteFlight fl = fly_fixed_route(flight, row.route, row.route_cost_m);
          row.flight = metrics_of(fl.summary);
          row.flight.flown = fl.route_accepted;
        }
        return row;
      };
      for (LimitsKind kind : {LimitsKind::kEngine, LimitsKind::kGeneric}) {
        study.rows.push_back(plan_and_fly(kind, false));
      }
      if (opt.addendum) {
        for (LimitsKind kind : {LimitsKind::kEngine, LimitsKind::kGeneric}) {
          study.addendum.push_back(plan_and_fly(kind, true));
        }
      }

      if (opt.closed_loop) {
        FlyabilityRow row;
        row.c = FlyabilityCase{LimitsKind::kEngine, z, dt};
        row.ceiling_m = sc.world.box().z_max_m;
        LockstepRunner r(m, LockstepOptions{});
        (void)r.run();
        const auto& routes = r.routes().routes();
        row.plan_status = r.app().active_route().valid ? "ok" : "no route";
        if (!routes.empty()) {
          row.route = routes.front().waypoints;
          row.waypoints = row.route.size();
          row.route_cost_m = routes.front().header.route_length_m;
          const RouteShape sh = route_shape(row.route);
          row.route_max_climb_deg = sh.max_climb_deg;
          row.route_max_turn_deg = sh.max_turn_deg;
          row.turn = largest_turn(m.sim, row.route);
        }
        row.theta_max_deg = eng_theta;
        row.beta_max_deg = eng_beta;
        row.flight = metrics_of(r.sim().summary());
        row.flight.flown = r.sim().summary().routes_activated > 0;
        study.closed_loop.push_back(std::move(row));
      }
    }
  }
  return study;
}

double max_cross_track_ratio(const FlyabilityStudy& s, double z, double dt, bool addendum) {
  const FlyabilityRow* e = nullptr;
  const FlyabilityRow* g = nullptr;
  for (const FlyabilityRow& r : addendum ? s.addendum : s.rows) {
    if (r.c.start_altitude_m == z && r.c.isa_offset_k == dt) {
      (r.c.limits == LimitsKind::kEngine ? e : g) = &r;
    }
  }
  if (e == nullptr || g == nullptr || !e->flight.flown || !g->flight.flown || !(g->flight.max_cross_track_m > 0.0)) {
    return kNaN;
  }
  return e->flight.max_cross_track_m / g->flight.max_cross_track_m;
}

// ---- output ---------------------------------------------------------------------------------
namespace {
std::string f1(double v) { return std::isfinite(v) ? uavexport::fixed(v, 1) : "-"; }
std::string f2(double v) { return std::isfinite(v) ? uavexport::fixed(v, 2) : "-"; }
std::string day(double dt) {
  return dt == 0.0 ? "ISA" : "ISA" + std::string(dt > 0.0 ? "+" : "") + uavexport::fixed(dt, 0);
}

// A turn's "bank limit / r / arc offset" cell text (the largest turn, the addendum's start turn).
std::string turn_cell(const TurnGeometry& g) {
  return f1(g.bank_limit_deg) + " / " + uavexport::fixed(g.radius_m, 0) + " / " + f1(g.arc_offset_m);
}

void row_md(std::ostream& os, const FlyabilityRow& r, const std::string& label) {
  os << "| " << uavexport::fixed(r.c.start_altitude_m, 0) << " m | " << day(r.c.isa_offset_k) << " | " << label << " | "
     << f1(r.theta_max_deg) << " / " << f1(r.beta_max_deg) << " | ";
  if (r.route.empty()) {
    os << r.plan_status << " | - | - | - | - | - | - | - |\n";
    return;
  }
  const FlightMetrics& m = r.flight;
  os << uavexport::fixed(r.route_cost_m, 0) << " m, " << r.waypoints << " wp, " << f1(r.route_max_climb_deg) << " / "
     << f1(r.route_max_turn_deg) << " | " << turn_cell(r.turn)
     << (r.addendum ? "; start turn " + f1(r.start_turn_deg) + " deg: " + turn_cell(r.start_turn) : std::string())
     << " | " << f1(m.max_cross_track_m) << " | " << f2(m.mean_cross_track_m) << " | "
     << f1(m.max_vertical_m) << " | " << f1(m.min_clearance_m)
     << (m.time_below_clearance_s > 0.0 ? " (" + f1(m.time_below_clearance_s) + " s below)" : "")
     << (m.terrain_impact ? " IMPACT" : "") << " | " << (m.goal_reached ? f1(m.time_to_goal_s) + " s" : "not reached")
     << " | " << (label == "closed loop" ? std::to_string(m.replans) : "-") << " |\n";
}
}  // namespace

std::string cross_track_ratio_text(double q) {
  if (!std::isfinite(q)) {
    return "n/a";
  }
  return uavexport::fixed(q, 3) + (q < 1.0   ? " (" + uavexport::fixed((1.0 - q) * 100.0, 1) + " % less)"
                                   : q > 1.0 ? " (" + uavexport::fixed((q - 1.0) * 100.0, 1) + " % more)"
                                             : std::string(" (the same)"));
}

void write_flyability_markdown(const FlyabilityStudy& s, std::ostream& os) {
  os << "| start | day | limits | theta / beta planned (deg) | route (cost, waypoints, max climb / turn deg) | largest "
        "turn: bank limit (deg) / r (m) / arc offset (m) | max cross-track (m) | mean cross-track (m) | max vertical (m) | "
        "min clearance (m) | time to goal | replans |\n";
  os << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const FlyabilityRow& r : s.rows) {
    row_md(os, r, r.c.limits == LimitsKind::kEngine ? "engine model" : "generic");
    if (r.c.limits == LimitsKind::kGeneric) {
      for (const FlyabilityRow& c : s.closed_loop) {
        if (c.c.start_altitude_m == r.c.start_altitude_m && c.c.isa_offset_k == r.c.isa_offset_k) {
          row_md(os, c, "closed loop");
        }
      }
    }
  }
  for (const FlyabilityRow& r : s.addendum) {
    row_md(os, r, r.c.limits == LimitsKind::kEngine ? "addendum: engine model" : "addendum: generic");
  }
  const auto ratios = [&os, &s](bool addendum) {
    bool first = true;
    int met = 0;
    int conditions = 0;
    for (const FlyabilityRow& r : addendum ? s.addendum : s.rows) {
      if (r.c.limits != LimitsKind::kEngine) {
        continue;
      }
      const double q = max_cross_track_ratio(s, r.c.start_altitude_m, r.c.isa_offset_k, addendum);
      const std::string how = cross_track_ratio_text(q);
      met += std::isfinite(q) && q <= 0.5 ? 1 : 0;
      ++conditions;
      os << (first ? " " : "; ") << uavexport::fixed(r.c.start_altitude_m, 0) << " m " << day(r.c.isa_offset_k) << " "
         << how;
      first = false;
    }
    os << ". The goal (at least 50 % less, ratio <= 0.50) is met in " << met << " of " << conditions
       << " conditions.\n";
  };
  os << "\nMax cross-track error, engine model / generic:";
  ratios(false);
  if (!s.addendum.empty()) {
    os << "\nAddendum (start heading " << uavexport::fixed(s.addendum_heading_off_goal_deg, 0)
       << " deg right of the bearing to the goal, the aircraft starts on it; the start turn onto the first leg "
          "begins at the start point, no fly-by, arc offset r (1 - cos dpsi)), max cross-track error, "
          "engine model / generic:";
    ratios(true);
  }
}

void write_flyability_json(const FlyabilityStudy& s, std::ostream& os) {
  uavexport::JsonWriter j;
  j.begin_object();
  j.key("scenario").string(s.scenario_path);
  j.key("scenario_ceiling_m").number(s.scenario_ceiling_m, 1);
  // The figures the start turn and the largest turn both give.
  const auto turn_figures = [&j](const TurnGeometry& g) {
    j.key("bank_limit_deg").number(g.bank_limit_deg, 2);
    j.key("radius_m").number(g.radius_m, 1);
    j.key("speed_mps").number(g.speed_mps, 2);
    j.key("arc_offset_m").number(g.arc_offset_m, 2);
  };
  const auto rows = [&j, &turn_figures](const char* key, const std::vector<FlyabilityRow>& v) {
    j.key(key).begin_array();
    for (const FlyabilityRow& r : v) {
      j.begin_object();
      j.key("limits").string(to_string(r.c.limits));
      j.key("start_altitude_m").number(r.c.start_altitude_m, 1);
      j.key("isa_offset_k").number(r.c.isa_offset_k, 1);
      j.key("ceiling_m").number(r.ceiling_m, 1);
      j.key("theta_max_deg").number(r.theta_max_deg, 3);
      j.key("beta_max_deg").number(r.beta_max_deg, 3);
      j.key("plan_status").string(r.plan_status);
      j.key("route_cost_m").number(r.route_cost_m, 2);
      j.key("waypoints").unsigned_integer(r.waypoints);
      j.key("route_max_climb_deg").number(r.route_max_climb_deg, 3);
      j.key("route_max_turn_deg").number(r.route_max_turn_deg, 3);
      if (r.addendum) {
        j.key("start_heading_deg").number(r.start_heading_deg, 3);
        j.key("start_turn_deg").number(r.start_turn_deg, 3);
        j.key("start_turn").begin_object(true);
        turn_figures(r.start_turn);
        j.end_object();
      }
      j.key("largest_turn").begin_object(true);
      j.key("waypoint").unsigned_integer(r.turn.waypoint);
      j.key("turn_deg").number(r.turn.turn_deg, 2);
      turn_figures(r.turn);
      j.end_object();
      j.key("route").begin_array();
      for (const auto& w : r.route) {
        j.begin_array(true).number(w.east_m, 2).number(w.north_m, 2).number(w.up_m, 3).end_array();
      }
      j.end_array();
      const FlightMetrics& m = r.flight;
      j.key("flown").boolean(m.flown);
      j.key("goal_reached").boolean(m.goal_reached);
      j.key("time_to_goal_s").number(m.time_to_goal_s, 2);
      j.key("max_cross_track_m").number(m.max_cross_track_m, 3);
      j.key("mean_cross_track_m").number(m.mean_cross_track_m, 3);
      j.key("max_vertical_m").number(m.max_vertical_m, 3);
      j.key("mean_vertical_m").number(m.mean_vertical_m, 3);
      j.key("min_clearance_m").number(m.min_clearance_m, 3);
      j.key("time_below_clearance_s").number(m.time_below_clearance_s, 2);
      j.key("terrain_impact").boolean(m.terrain_impact);
      j.key("replans").unsigned_integer(m.replans);
      j.end_object();
    }
    j.end_array();
  };
  rows("static_plans", s.rows);
  rows("closed_loop", s.closed_loop);
  j.key("addendum_heading_off_goal_deg").number(s.addendum_heading_off_goal_deg, 1);
  rows("addendum", s.addendum);
  // Engine over generic, per engine-limits case of `of` (the addendum's or the main study's).
  const auto ratios = [&](const char* key, const std::vector<FlyabilityRow>& of, bool addendum) {
    j.key(key).begin_array();
    for (const FlyabilityRow& r : of) {
      if (r.c.limits == LimitsKind::kEngine) {
        j.begin_object(true);
        j.key("start_altitude_m").number(r.c.start_altitude_m, 1);
        j.key("isa_offset_k").number(r.c.isa_offset_k, 1);
        j.key("engine_over_generic")
            .number(max_cross_track_ratio(s, r.c.start_altitude_m, r.c.isa_offset_k, addendum), 4);
        j.end_object();
      }
    }
    j.end_array();
  };
  ratios("max_cross_track_ratio", s.rows, false);
  ratios("addendum_max_cross_track_ratio", s.addendum, true);
  j.end_object();
  os << j.str() << "\n";
}

}  // namespace sim_runner
