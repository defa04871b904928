// The Monte Carlo campaign: missions, the three policies' flights, outcomes,
// and the worker processes (docs/campaign.md).
#include "sim_runner/campaign.hpp"

#include <poll.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "perf_model/performance_model.hpp"
#include "firmware/limits_adapter.hpp"
#include "planner/route_checker.hpp"
#include "sim_bus/rng.hpp"
#include "sim_runner/flyability.hpp"
#include "sim_runner/lockstep.hpp"
#include "uavcfg/toml_reader.hpp"

namespace sim_runner {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::uint64_t kNsPerS = 1'000'000'000ULL;

// Sub-streams of a mission's seed: each aspect draws from its own, so a
// change to one (e.g. switching engine failures on) leaves the others alone.
enum Stream : std::uint64_t {
  kStreamConditions = 1,
  kStreamPowerLoss = 2,
  kStreamCht = 3,
  kStreamDropouts = 4,
  kStreamBias = 5,
  kStreamEngineFailure = 6,
  kStreamSites = 7,
};

constexpr double kStartAboveClearanceM = 150.0;  // as the family's own endpoints
constexpr double kBelowTopM = 150.0;
constexpr double kHeadingBoxMarginM = 200.0;  // as the family's start-heading rule
constexpr std::uint64_t kFamilySeedStep = 1ULL << 32U;
constexpr int kMaxFamilyAttempts = 64;
constexpr int kStartDraws = 3;              // start altitudes tried per family scenario
constexpr double kSafeStartCheckS = 120.0;  // the no-route behaviour flown to check a start

// Messages a telemetry dropout can hit: the inputs of the limits.
constexpr std::array<hal::native::MsgId, 6> kDropoutMessages{
    hal::native::MsgId::kEngFast, hal::native::MsgId::kEngTemp, hal::native::MsgId::kEngAux,
    hal::native::MsgId::kFuelState, hal::native::MsgId::kAirData, hal::native::MsgId::kAirSpeed};

constexpr double kGlideTimeLimitS = 2400.0;  // an engine-failure flight's time after the failure

double round_to(double v, double step) { return std::round(v / step) * step; }

std::uint64_t to_ns(double s) { return static_cast<std::uint64_t>(std::llround(s * 1e9)); }

double uniform(sim_bus::Xoshiro256& r, double lo, double hi) { return lo + (hi - lo) * r.uniform(); }

// Planner heading (counter-clockwise from +x) -> simulator heading (clockwise
// from north, [0, 2 pi)).
double sim_heading(double ccw_rad) {
  double h = std::fmod(std::numbers::pi / 2.0 - ccw_rad, 2.0 * std::numbers::pi);
  return h < 0.0 ? h + 2.0 * std::numbers::pi : h;
}

bool in_share(double share) { return share > 0.0; }

}  // namespace

bool safe_airborne_start(const perf_model::Profile& profile, const uavcfg::Scenario& scenario,
                         double start_heading_deg) {
  sim_bus::FaultSchedule none;
  none.source = "campaign start check";
  Mission m = make_mission(profile, scenario, none, std::uint64_t{1});
  m.sim.start.heading_rad = sim_heading(start_heading_deg * kDegToRad);
  FixedRouteOptions fo;
  fo.duration_s = kSafeStartCheckS;
  fo.id_base = m.app.telemetry.native.base_id;
  const FixedRouteFlight f = fly_fixed_route(m.sim, {}, 0.0, fo);
  return f.summary.time_below_clearance_s <= 0.0 && !f.summary.terrain_impact;
}

namespace {
// A policy's name (JSON keys, file names) and its title (text, pictures).
struct PolicyNames {
  const char* name;
  const char* title;
};
PolicyNames names_of(Policy p) noexcept {
  switch (p) {
    case Policy::kEngineAware: return {"engine_aware", "engine-aware"};
    case Policy::kDesignPoint: return {"design_point", "design-point"};
    case Policy::kGeneric: return {"generic", "generic"};
  }
  return {"unknown", "unknown"};
}
}  // namespace

const char* to_string(Policy p) noexcept { return names_of(p).name; }

const char* title(Policy p) noexcept { return names_of(p).title; }

void validate(const CampaignOptions& o) {
  const auto share = [](double v, const char* name) {
    if (!(v >= 0.0 && v <= 1.0)) {
      throw std::invalid_argument(std::string("campaign: ") + name + " must be in [0, 1]");
    }
  };
  if (o.missions == 0 || o.missions > 1'000'000) {
    throw std::invalid_argument("campaign: missions must be 1..1000000");
  }
  if (!(o.duration_s >= 60.0 && o.duration_s <= 1e5)) {
    throw std::invalid_argument("campaign: duration_s must be 60..100000");
  }
  if (!(o.generic_theta_deg > 0.0 && o.generic_theta_deg < 90.0 && o.generic_beta_deg > 0.0 &&
        o.generic_beta_deg <= 180.0)) {
    throw std::invalid_argument("campaign: generic limits out of range");
  }
  share(o.power_loss_share, "power_loss_share");
  share(o.cht_overheat_share, "cht_overheat_share");
  share(o.dropout_share, "dropout_share");
  share(o.sensor_bias_share, "sensor_bias_share");
  share(o.engine_failure_share, "engine_failure_share");
  if (!std::isnan(o.engine_aware_climb_margin_deg) &&
      !(o.engine_aware_climb_margin_deg >= 0.0 && o.engine_aware_climb_margin_deg <= 20.0)) {
    throw std::invalid_argument("campaign: engine_aware_climb_margin_deg must be 0..20");
  }
  if (!std::isnan(o.clearance_margin_m) && !(o.clearance_margin_m >= 0.0 && o.clearance_margin_m <= 100.0)) {
    throw std::invalid_argument("campaign: clearance_margin_m must be 0..100");
  }
  if (!(o.isa_offset_min_k <= o.isa_offset_max_k && o.isa_offset_min_k >= -50.0 && o.isa_offset_max_k <= 50.0)) {
    throw std::invalid_argument("campaign: ISA offset range must be ordered and within +-50 K");
  }
  if (!(o.start_altitude_min_m <= o.start_altitude_max_m && o.start_altitude_min_m >= 0.0)) {
    throw std::invalid_argument("campaign: start altitude range must be ordered and >= 0");
  }
}

// ---- missions ---------------------------------------------------------------------------

namespace {

// Landing sites of an engine-failure mission: 1-3 runways on low flat
// ground, drawn from the mission's own stream (so the rest of the mission is
// the same with and without them). A candidate point (uniform in the box,
// 1200 m inside its edges) is kept when the terrain there is in the lowest
// fifth of the world's relief (a 24 x 24 grid's highest point), varies by at
// most 10 m over 400 m in each direction (flat), and lies 2.5 km or more
// from the sites already kept; at most 400 candidates. The runway: 800 m,
// any direction, 1.5 m above the terrain (as the paper scenarios' strips).
void draw_sites(DrawnMission& d) {
  CampaignMission& m = d.mission;
  sim_bus::Xoshiro256 r(sim_bus::derive_seed(m.seed, kStreamSites));
  const auto& w = d.scenario.world;
  const planner::Box& b = w.box();
  double relief = 0.0;
  for (int i = 0; i <= 24; ++i) {
    for (int k = 0; k <= 24; ++k) {
      const double x = b.x_min_m + (b.x_max_m - b.x_min_m) * i / 24.0;
      const double y = b.y_min_m + (b.y_max_m - b.y_min_m) * k / 24.0;
      relief = std::max(relief, w.terrain_m(x, y));
    }
  }
  const auto want = static_cast<std::size_t>(1U + r.below(kMaxCampaignSites));
  constexpr double kInsideM = 1200.0;
  constexpr double kFlatM = 10.0;
  constexpr double kFlatHalfM = 400.0;
  constexpr double kSpacingM = 2500.0;
  m.site_count = 0;
  for (int c = 0; c < 400 && m.site_count < want; ++c) {
    const double x = uniform(r, b.x_min_m + kInsideM, b.x_max_m - kInsideM);
    const double y = uniform(r, b.y_min_m + kInsideM, b.y_max_m - kInsideM);
    const double heading = round_to(uniform(r, 0.0, 180.0), 1.0);
    const double t = w.terrain_m(x, y);
    if (!(t <= 0.2 * relief)) {
      continue;
    }
    bool flat = true;
    for (const auto& [dx, dy] : {std::pair{kFlatHalfM, 0.0}, std::pair{-kFlatHalfM, 0.0}, std::pair{0.0, kFlatHalfM},
                                 std::pair{0.0, -kFlatHalfM}}) {
      flat = flat && std::fabs(w.terrain_m(x + dx, y + dy) - t) <= kFlatM;
    }
    bool apart = true;
    for (std::size_t k = 0; k < m.site_count; ++k) {
      apart = apart && std::hypot(x - m.sites[k].x_m, y - m.sites[k].y_m) >= kSpacingM;
    }
    if (!flat || !apart) {
      continue;
    }
    planner::LandingSite site;
    const std::string name = "site " + std::to_string(m.site_count + 1U);
    for (std::size_t i = 0; i < name.size() && i + 1 < site.name.size(); ++i) {
      site.name[i] = name[i];
    }
    site.x_m = round_to(x, 1.0);
    site.y_m = round_to(y, 1.0);
    site.elevation_m = round_to(w.terrain_m(site.x_m, site.y_m) + 1.5, 0.1);
    site.has_heading = true;
    site.heading_rad = heading * kDegToRad;
    site.length_m = 800.0;
    if (d.scenario.world.add_site(site) != planner::WorldStatus::kOk) {
      continue;
    }
    CampaignSite& cs = m.sites[m.site_count];
    cs.x_m = site.x_m;
    cs.y_m = site.y_m;
    cs.elevation_m = site.elevation_m;
    cs.heading_deg = heading;
    cs.length_m = site.length_m;
    ++m.site_count;
  }
}

}  // namespace

DrawnMission draw_mission(const CampaignSetup& setup, std::size_t index) {
  const CampaignOptions& o = setup.options;
  if (setup.aircraft.empty()) {
    throw std::invalid_argument("campaign: no aircraft");
  }
  DrawnMission d;
  CampaignMission& m = d.mission;
  m.index = static_cast<std::uint32_t>(index);
  m.seed = sim_bus::derive_seed(o.seed, static_cast<std::uint64_t>(index) + 1U);
  sim_bus::Xoshiro256 cond(sim_bus::derive_seed(m.seed, kStreamConditions));
  m.start_draws = 0;
  m.aircraft = static_cast<std::uint8_t>(cond.below(setup.aircraft.size()));
  m.isa_offset_k = round_to(uniform(cond, o.isa_offset_min_k, o.isa_offset_max_k), 0.1);
  const perf_model::Profile& profile = setup.aircraft[m.aircraft].profile;
  const double l_min = profile.limits.min_segment_m;

  bool placed = false;
  for (int attempt = 0; attempt < kMaxFamilyAttempts && !placed; ++attempt) {
    m.family_seed = o.seed + static_cast<std::uint64_t>(attempt) * kFamilySeedStep;
    m.family_index = static_cast<std::uint32_t>(index);
    m.family_attempts = static_cast<std::uint8_t>(attempt + 1);
    const uavcfg::FamilyScenario fs = uavcfg::make_family_scenario(m.family_seed, index);
    const std::string name = "family seed " + std::to_string(m.family_seed) + " " + fs.name;
    const uavcfg::Document doc = uavcfg::Document::from_text(name, fs.toml);
    uavcfg::Scenario sc = uavcfg::parse_scenario(doc, [](const std::string& p) -> perf_model::Profile {
      throw uavcfg::ConfigError(p + ": family scenarios name no profile");
    });
    const planner::Box b = sc.world.box();
    const planner::Vec3 s = sc.query.start_m;
    const planner::Vec3 g = sc.query.goal_m;
    const double terrain = sc.world.terrain_m(s.x(), s.y());
    const double lo = std::max(o.start_altitude_min_m, terrain + sc.world.clearance_m() + kStartAboveClearanceM);
    const double hi = std::min(o.start_altitude_max_m, b.z_max_m - kBelowTopM);
    if (!(lo <= hi)) {
      continue;  // the start lies too high for the campaign's range: next family seed
    }
    // The start heading: the family's, turned until 2 l_min of straight
    // flight fit inside the box with this aircraft's l_min (as the family
    // does with its own); else towards the goal.
    double heading_deg = std::atan2(g.y() - s.y(), g.x() - s.x()) * kRadToDeg;
    m.family_heading = false;
    if (sc.start_heading_deg) {
      for (int k = 0; k < 24 && !m.family_heading; ++k) {
        const double a = (*sc.start_heading_deg + 15.0 * k) * kDegToRad;
        const double ex = s.x() + 2.0 * l_min * std::cos(a);
        const double ey = s.y() + 2.0 * l_min * std::sin(a);
        if (ex > b.x_min_m + kHeadingBoxMarginM && ex < b.x_max_m - kHeadingBoxMarginM &&
            ey > b.y_min_m + kHeadingBoxMarginM && ey < b.y_max_m - kHeadingBoxMarginM) {
          m.family_heading = true;
          heading_deg = std::remainder(*sc.start_heading_deg + 15.0 * k, 360.0);
        }
      }
    }
    sc.start_heading_deg = heading_deg;
    sc.isa_offset_k = m.isa_offset_k;
    for (int draw = 0; draw < kStartDraws && !placed; ++draw) {
      const double z = std::clamp(round_to(lo + cond.uniform() * (hi - lo), 0.1), lo, hi);
      sc.query.start_m.z() = z;
      m.start_draws = static_cast<std::uint8_t>(m.start_draws + 1);
      if (!safe_airborne_start(profile, sc, heading_deg)) {
        continue;
      }
      m.start_heading_deg = heading_deg;
      m.family_class = fs.kind;
      m.box_top_m = b.z_max_m;
      m.start_terrain_m = terrain;
      m.start_m = {s.x(), s.y(), z};
      m.goal_m = {g.x(), g.y(), g.z()};
      m.straight_m = (g - sc.query.start_m).norm();
      d.scenario = sc;
      d.scenario_text = fs.toml;
      placed = true;
    }
  }
  if (!placed) {
    throw std::runtime_error("campaign: mission " + std::to_string(index) + ": no family scenario gives a safe start in " +
                             std::to_string(o.start_altitude_min_m) + ".." + std::to_string(o.start_altitude_max_m) +
                             " m");
  }

  // Faults. Times are drawn over the flight a straight route would take
  // (30 % longer, plus the first plan), so most of them happen en route.
  const double cruise = profile.cruise.speed_mps > 0.0 ? profile.cruise.speed_mps : 50.0;
  const double t_est = std::max(40.0, 1.3 * m.straight_m / cruise + 10.0);
  MissionFaults& f = m.faults;
  {
    sim_bus::Xoshiro256 r(sim_bus::derive_seed(m.seed, kStreamPowerLoss));
    f.power_loss = in_share(o.power_loss_share) && r.uniform() < o.power_loss_share;
    f.power_loss_fraction = round_to(uniform(r, 0.10, 0.60), 0.001);
    f.power_loss_at_s = round_to(uniform(r, 10.0, t_est), 0.1);
  }
  {
    sim_bus::Xoshiro256 r(sim_bus::derive_seed(m.seed, kStreamCht));
    f.cht_overheat = in_share(o.cht_overheat_share) && r.uniform() < o.cht_overheat_share;
    f.cooling_loss = round_to(uniform(r, 0.5, 0.9), 0.001);
    f.cht_overheat_at_s = round_to(uniform(r, 0.0, 0.5 * t_est), 0.1);
  }
  {
    sim_bus::Xoshiro256 r(sim_bus::derive_seed(m.seed, kStreamDropouts));
    const bool any = in_share(o.dropout_share) && r.uniform() < o.dropout_share;
    const std::uint64_t count = 1U + r.below(kMaxDropouts);
    for (std::size_t k = 0; k < kMaxDropouts; ++k) {
      Dropout& dr = f.dropout[k];
      dr.message = kDropoutMessages[r.below(kDropoutMessages.size())];
      dr.at_s = round_to(uniform(r, 5.0, t_est), 0.1);
      dr.duration_s = round_to(uniform(r, 0.5, 20.0), 0.1);
    }
    f.dropouts = any ? static_cast<std::uint8_t>(count) : 0U;
  }
  {
    sim_bus::Xoshiro256 r(sim_bus::derive_seed(m.seed, kStreamBias));
    f.sensor_bias = in_share(o.sensor_bias_share) && r.uniform() < o.sensor_bias_share;
    f.pressure_bias_pa = round_to(uniform(r, -300.0, 300.0), 0.1);
    f.oat_bias_k = round_to(uniform(r, -3.0, 3.0), 0.01);
    f.tas_bias_mps = round_to(uniform(r, -2.0, 2.0), 0.01);
  }
  {
    sim_bus::Xoshiro256 r(sim_bus::derive_seed(m.seed, kStreamEngineFailure));
    f.engine_failure = in_share(o.engine_failure_share) && r.uniform() < o.engine_failure_share;
    f.engine_failure_at_s = round_to(uniform(r, 10.0, t_est), 0.1);
  }
  if (!f.power_loss) {
    f.power_loss_fraction = 0.0;
    f.power_loss_at_s = 0.0;
  }
  if (!f.cht_overheat) {
    f.cooling_loss = 0.0;
    f.cht_overheat_at_s = 0.0;
  }
  for (std::size_t k = f.dropouts; k < kMaxDropouts; ++k) {
    f.dropout[k] = Dropout{};
  }
  if (!f.sensor_bias) {
    f.pressure_bias_pa = 0.0;
    f.oat_bias_k = 0.0;
    f.tas_bias_mps = 0.0;
  }
  if (!f.engine_failure) {
    f.engine_failure_at_s = 0.0;
  }
  if (f.engine_failure) {
    draw_sites(d);
  }
  return d;
}

sim_bus::FaultSchedule make_fault_schedule(const CampaignMission& m) {
  sim_bus::FaultSchedule s;
  s.name = "campaign mission " + std::to_string(m.index);
  s.source = s.name;
  const MissionFaults& f = m.faults;
  const auto add = [&s](sim_bus::FaultSpec spec, const std::string& what) {
    spec.label = "fault[" + std::to_string(s.faults.size()) + "] " + what;
    if (sim_bus::validate(spec) != sim_bus::FaultSpecStatus::kOk) {
      throw std::invalid_argument("campaign: invalid fault " + spec.label + ": " +
                                  sim_bus::to_string(sim_bus::validate(spec)));
    }
    s.faults.push_back(std::move(spec));
  };
  // A fault of `type` from `at_s` on.
  const auto starting = [](sim_bus::FaultType type, double at_s) {
    sim_bus::FaultSpec p;
    p.type = type;
    p.start_ns = to_ns(at_s);
    return p;
  };
  if (f.power_loss) {
    sim_bus::FaultSpec p = starting(sim_bus::FaultType::kEnginePowerLoss, f.power_loss_at_s);
    p.fraction = f.power_loss_fraction;
    add(p, "engine_power_loss");
  }
  if (f.cht_overheat) {
    sim_bus::FaultSpec p = starting(sim_bus::FaultType::kChtOverheat, f.cht_overheat_at_s);
    p.fraction = f.cooling_loss;
    add(p, "cht_overheat");
  }
  for (std::size_t k = 0; k < f.dropouts; ++k) {
    sim_bus::FaultSpec p = starting(sim_bus::FaultType::kStopMessage, f.dropout[k].at_s);
    p.message = f.dropout[k].message;
    p.end_ns = p.start_ns + to_ns(f.dropout[k].duration_s);
    add(p, std::string("stop_message ") + hal::native::to_string(p.message));
  }
  if (f.engine_failure) {
    add(starting(sim_bus::FaultType::kEngineFailure, f.engine_failure_at_s), "engine_failure");
  }
  if (f.sensor_bias) {
    sim_bus::AirDataConfig a;  // the default noise, plus the biases
    a.pressure_bias_pa = f.pressure_bias_pa;
    a.oat_bias_k = f.oat_bias_k;
    a.tas_bias_mps = f.tas_bias_mps;
    s.truth.air_data = a;
  }
  return s;
}

Mission make_campaign_mission(const CampaignSetup& setup, const DrawnMission& d) {
  const CampaignAircraft& ac = setup.aircraft.at(d.mission.aircraft);
  Mission m = make_mission(ac.profile, d.scenario, make_fault_schedule(d.mission), d.mission.seed);
  m.profile_name = ac.name;
  m.scenario_name = "campaign mission " + std::to_string(d.mission.index);
  if (!std::isnan(setup.options.engine_aware_climb_margin_deg)) {
    m.app.planning_margin.theta_rad = setup.options.engine_aware_climb_margin_deg * kDegToRad;
  }
  m.app.climb_transition.enabled = setup.options.engine_aware_climb_transition;
  if (!std::isnan(setup.options.clearance_margin_m)) {
    m.app.min_clearance_margin_m = setup.options.clearance_margin_m;
  }
  // Every policy starts on the same explicit heading.
  m.sim.start.heading_rad = sim_heading(d.mission.start_heading_deg * kDegToRad);
  return m;
}

// ---- limits of the offline policies -----------------------------------------------------

planner::Limits design_point_limits(const perf_model::Profile& profile) {
  perf_model::FlightLimits fl{};
  planner::Limits l = model_limits(profile, profile.design.altitude_m, profile.design.isa_offset_k, fl,
                                   "campaign: the engine model cannot evaluate the design point");
  // One value for the whole flight, as the seed computed it (no altitude bands).
  l.band_count = 0;
  return l;
}

planner::Limits generic_limits(const perf_model::Profile& profile, const CampaignOptions& o) {
  const planner::Limits d = design_point_limits(profile);
  planner::Limits l{};
  l.theta_max_rad = o.generic_theta_deg * kDegToRad;
  l.beta_max_rad = o.generic_beta_deg * kDegToRad;
  l.min_segment_m = d.min_segment_m;
  l.range_m = d.range_m;
  return l;
}

// ---- outcomes ---------------------------------------------------------------------------

namespace {

// Samples a flight after every simulator step: the stall test, the hold and
// what the flight looked like at its lowest point above the terrain.
// The campaign's reachability oracle for an engine failure, on the
// simulator's truth at the moment the engine failed (independent of the
// onboard glide planner; conservative): a site is reachable when a straight
// glide from the aircraft towards it, at 75 % of the airframe's best
// lift-to-drag ratio E_max = 1 / (2 sqrt(CD0 k)), over the straight distance
// plus 1500 m for the turns and the final, arrives at least 50 m above the
// site's elevation, and keeps the required clearance above the terrain along
// the straight line (50 m steps) until 1500 m before the site. The margin is
// the smaller of the two excesses; the best site's margin >= 0: reachable.
// The speed above the best-glide speed at the failure (its kinetic energy)
// is not counted.
double reach_margin_m(const Mission& m, const sim_bus::Simulation& sim) {
  const perf_model::AirframeData& af = m.app.profile.airframe;
  const double e_glide = 0.75 / (2.0 * std::sqrt(af.cd0 * af.k_induced));
  const sim_bus::AircraftState& a = sim.aircraft();
  double best = kNaN;
  for (const sim_bus::SiteTruth& site : m.sim.sites) {
    const double de = site.e_m - a.e_m;
    const double dn = site.n_m - a.n_m;
    const double dist = std::hypot(de, dn);
    double margin = (a.u_m - site.elevation_m) - (dist + 1500.0) / e_glide - 50.0;
    const double line = dist - 1500.0;
    for (int k = 1; k < 4000 && 50.0 * k < line; ++k) {
      const double sk = 50.0 * k;
      const double e = a.e_m + de * sk / dist;
      const double n = a.n_m + dn * sk / dist;
      const double z = a.u_m - sk / e_glide;
      margin = std::min(margin, z - sim.world().terrain_height_m(e, n) - sim.world().required_clearance_m());
    }
    best = std::isnan(best) || margin > best ? margin : best;
  }
  return best;
}

class OutcomeMonitor final : public SimObserver {
 public:
  explicit OutcomeMonitor(const Mission& m) : mission_(&m) {}
  OutcomeMonitor(const OutcomeMonitor&) = delete;
  OutcomeMonitor& operator=(const OutcomeMonitor&) = delete;
  ~OutcomeMonitor() = default;

  void observe(const sim_bus::Simulation& sim) noexcept override {
    const double t = static_cast<double>(sim.mission_time_ns()) * 1e-9;
    const double dt = any_ ? t - last_t_ : 0.0;
    any_ = true;
    last_t_ = t;
    const sim_bus::AircraftState& a = sim.aircraft();
    const sim_bus::PerformanceNow& p = sim.performance();
    if (p.stall_speed_mps > 0.0) {
      const double ratio = a.airspeed_mps / p.stall_speed_mps;
      out_.min_speed_over_stall = std::min(out_.min_speed_over_stall, ratio);
      if (ratio < 1.0) {
        out_.stall = true;
        out_.time_below_stall_s += dt;
      }
    }
    if (sim.holding()) {
      out_.hold_s += dt;
    }
    const std::uint64_t activated = sim.summary().routes_activated;
    if (activated != routes_seen_) {
      routes_seen_ = activated;
      route_since_s_ = t;
    }
    const double clearance = a.u_m - sim.world().terrain_height_m(a.e_m, a.n_m);
    if (clearance < low_) {
      low_ = clearance;
      out_.lowest = snapshot(sim, t);
    }
    if (!onset_seen_ && clearance < sim.world().required_clearance_m()) {
      onset_seen_ = true;
      out_.onset = snapshot(sim, t);
    }
    if (!failure_seen_ && sim.summary().glide.engine_failed) {
      failure_seen_ = true;
      out_.reach_margin_m = reach_margin_m(*mission_, sim);
      out_.site_reachable = out_.reach_margin_m >= 0.0;
    }
  }

  // What the flight looked like now.
  [[nodiscard]] FlightMoment snapshot(const sim_bus::Simulation& sim, double t) const noexcept {
    const sim_bus::AircraftState& a = sim.aircraft();
    const sim_bus::PerformanceNow& p = sim.performance();
    FlightMoment f;
    const bool route = sim.follower().has_route() && !sim.holding();
    f.t_s = t;
    f.clearance_m = a.u_m - sim.world().terrain_height_m(a.e_m, a.n_m);
    f.cross_track_m = route ? sim.follower().errors().cross_track_m : kNaN;
    f.vertical_m = route ? sim.follower().errors().vertical_m : kNaN;
    f.route_age_s = route ? t - route_since_s_ : kNaN;
    f.climb_limit_deg = p.gamma_climb_limit_rad * kRadToDeg;
    f.gamma_deg = a.gamma_rad * kRadToDeg;
    f.airspeed_mps = a.airspeed_mps;
    f.bank_deg = a.bank_rad * kRadToDeg;
    f.bank_limit_deg = p.bank_limit_rad * kRadToDeg;
    f.holding = sim.holding();
    return f;
  }

  // The outcome from the monitor and the simulator's summary.
  [[nodiscard]] PolicyOutcome finish(const sim_bus::Summary& s) const {
    PolicyOutcome o = out_;
    o.goal_reached = s.goal_reached;
    o.time_to_goal_s = s.goal_reached ? s.time_to_goal_s : kNaN;
    o.mission_time_s = s.mission_time_s;
    o.min_clearance_m = s.min_clearance_m;
    o.min_clearance_at_s = s.min_clearance_at_s;
    o.time_below_clearance_s = s.time_below_clearance_s;
    o.clearance_violation = s.time_below_clearance_s > 0.0;
    o.ground_contact = s.terrain_impact;
    o.ground_contact_at_s = s.terrain_impact ? s.mission_time_s : kNaN;
    o.routes_flown = static_cast<std::uint32_t>(s.routes_activated);
    o.replans = static_cast<std::uint32_t>(s.replans);
    // A hold is not a route to the goal: a flight with holds only had none.
    // (The route records stop at the history's capacity; without a hold
    // among them, any activation counts.)
    std::uint32_t to_goal = 0;
    for (const sim_bus::RouteRecord& rr : s.routes) {
      if (rr.activated) {
        (rr.reason == hal::native::ReplanReason::kHold ? o.holds : to_goal) += 1U;
      }
    }
    o.route = to_goal > 0U || (s.routes_activated > 0U && o.holds == 0U);
    o.max_vertical_m = s.tracking.max_vertical_m;
    o.max_cross_track_m = s.tracking.max_cross_track_m;
    // Engine out: the simulator's engine-out record.
    o.engine_failed = s.glide.engine_failed;
    o.engine_failed_at_s = s.glide.engine_failed ? s.glide.failed_at_s : kNaN;
    o.landed_at_site = s.glide.reached_gate;
    o.gate_crossed = s.glide.gate_crossed;
    o.gate_height_error_m = s.glide.gate_crossed ? s.glide.gate_height_error_m : kNaN;
    if (!s.glide.engine_failed) {
      o.reach_margin_m = kNaN;
      o.site_reachable = false;
    }
    return o;
  }

 private:
  static PolicyOutcome fresh() noexcept {
    PolicyOutcome o;
    o.min_speed_over_stall = std::numeric_limits<double>::infinity();
    return o;
  }
  const Mission* mission_;
  PolicyOutcome out_ = fresh();
  bool failure_seen_ = false;
  bool any_ = false;
  double last_t_ = 0.0;
  double low_ = std::numeric_limits<double>::infinity();
  bool onset_seen_ = false;
  std::uint64_t routes_seen_ = 0;
  double route_since_s_ = 0.0;
};

// The time limit of a flight: the campaign's, and for an engine failure at
// least until the glide can have ended (from the box top at a sink of
// 1.5 m/s: 2400 s after the failure), so that a glide is judged at its end
// (the gate or the ground), not cut off in the air.
double flight_duration_s(const Mission& m, const CampaignOptions& o) {
  double fail_s = -1.0;
  for (const sim_bus::FaultSpec& f : m.faults.faults) {
    if (f.type == sim_bus::FaultType::kEngineFailure) {
      fail_s = static_cast<double>(f.start_ns) * 1e-9;
    }
  }
  return fail_s >= 0.0 ? std::max(o.duration_s, fail_s + kGlideTimeLimitS) : o.duration_s;
}

void keep_trace(PolicyTrace* trace, const FlightRecorder& rec) {
  if (trace != nullptr) {
    trace->track = rec.track();
  }
}

PolicyOutcome fly_engine_aware(const Mission& m, const CampaignOptions& o, PolicyTrace* trace) {
  LockstepOptions lo;
  lo.duration_s = flight_duration_s(m, o);
  lo.sample_period_s = 1.0;
  LockstepRunner run(m, lo);
  OutcomeMonitor mon(m);
  bool have_first = false;
  double theta = 0.0;
  double beta = 0.0;
  while (run.step()) {
    mon.observe(run.sim());
    if (!have_first && run.app().active_route().valid) {
      have_first = true;
      const planner::Limits& l = run.app().active_route().planned_limits;
      theta = l.theta_max_rad * kRadToDeg;
      beta = l.beta_max_rad * kRadToDeg;
    }
  }
  mon.observe(run.sim());
  PolicyOutcome out = mon.finish(run.sim().summary());
  const firmware::AppCounters& c = run.app().counters();
  out.plans_without_route = static_cast<std::uint32_t>(c.no_solution);
  out.routes_kept = static_cast<std::uint32_t>(c.routes_kept);
  out.fallback_entries = static_cast<std::uint32_t>(c.fallback_entries);
  out.site_route = run.app().active_route().valid && run.app().active_route().emergency &&
                   out.engine_failed && !run.sim().summary().glide.site.empty();
  out.planned_theta_deg = theta;
  out.planned_beta_deg = beta;
  const auto& routes = run.routes().routes();
  out.first_route_m = routes.empty() ? 0.0 : routes.front().header.route_length_m;
  keep_trace(trace, run.recorder());
  if (trace != nullptr) {
    for (const BusRoute& r : routes) {
      trace->routes.push_back(r.waypoints);
      trace->route_times_s.push_back(static_cast<double>(r.first_seen_ns) * 1e-9);
    }
  }
  return out;
}

struct GroundRoute {
  std::vector<hal::native::RouteWaypoint> points;
  double cost_m = 0.0;
};

// The ground station's plan before take-off: the App's planner, settings,
// clearance margin floor and start lift (one plan: the planner's attempts
// are the App's whole retry policy), from the start
// state the aircraft has at mission time 0 (position and heading), under
// `limits` (the offline policies do not add the App's planning margin:
// nothing replans, so there is no churn to avoid).
GroundRoute ground_plan(const Mission& m, const planner::Limits& limits) {
  auto p = std::make_unique<firmware::AppPlanner>();
  planner::PlannerConfig pc = m.app.planner;
  pc.clearance_margin_m = std::max(pc.clearance_margin_m, m.app.min_clearance_margin_m);
  planner::Query q;
  q.start_m = planner::Vec3(m.sim.start.e_m, m.sim.start.n_m, m.sim.start.u_m);
  const double floor_m = m.app.world.terrain_m(q.start_m.x(), q.start_m.y()) + m.app.world.clearance_m() +
                         pc.clearance_margin_m;
  if (q.start_m.z() < floor_m) {
    q.start_m.z() = floor_m + m.app.start_lift_m;
  }
  q.goal_m = m.app.default_goal_m;
  q.has_start_heading = true;
  double h = std::numbers::pi / 2.0 - m.sim.start.heading_rad;
  q.start_heading_rad = std::remainder(h, 2.0 * std::numbers::pi);
  planner::CheckOptions opt{};
  opt.has_start_heading = true;
  opt.start_heading_rad = q.start_heading_rad;
  opt.check_endpoints = true;
  opt.start_m = q.start_m;
  opt.goal_m = q.goal_m;
  auto check = std::make_unique<planner::RouteCheck<firmware::kMaxRouteWaypoints>>();
  GroundRoute out;
  // One plan, as the App makes it: the planner's own attempts are the whole
  // retry policy.
  if (p->reset(m.app.world, pc) != planner::PlanStatus::kNotStarted) {
    throw std::invalid_argument("campaign: the planner refuses the world or its settings");
  }
  const auto& res = p->plan(q, limits);
  const bool usable = res.status == planner::PlanStatus::kOk ||
                      (res.status == planner::PlanStatus::kWorkBudgetExhausted && res.route.count >= 2U);
  if (usable && planner::check_route(m.app.world, res.route, limits, opt, *check)) {
    for (std::size_t i = 0; i < res.route.count; ++i) {
      out.points.push_back({res.route.points[i].x(), res.route.points[i].y(), res.route.points[i].z()});
    }
    out.cost_m = res.route.cost_m;
  }
  return out;  // no route
}

PolicyOutcome fly_offline(const Mission& m, const planner::Limits& limits, const CampaignOptions& o,
                          PolicyTrace* trace) {
  const GroundRoute route = ground_plan(m, limits);
  OutcomeMonitor mon(m);
  FlightRecorder rec(1.0);
  FixedRouteOptions fo;
  fo.duration_s = flight_duration_s(m, o);
  fo.id_base = m.app.telemetry.native.base_id;
  fo.faults = &m.faults;
  fo.observer = &mon;
  fo.recorder = trace != nullptr ? &rec : nullptr;
  const FixedRouteFlight fl = fly_fixed_route(m.sim, route.points, route.cost_m, fo);
  PolicyOutcome out = mon.finish(fl.summary);
  out.first_route_m = route.cost_m;
  out.planned_theta_deg = limits.theta_max_rad * kRadToDeg;
  out.planned_beta_deg = limits.beta_max_rad * kRadToDeg;
  keep_trace(trace, rec);
  if (trace != nullptr && !route.points.empty()) {
    trace->routes.push_back(route.points);
    trace->route_times_s.push_back(0.0);
  }
  return out;
}

}  // namespace

MissionResult run_campaign_mission(const CampaignSetup& setup, std::size_t index, MissionTraces* traces) {
  const DrawnMission d = draw_mission(setup, index);
  const Mission m = make_campaign_mission(setup, d);
  const perf_model::Profile& profile = setup.aircraft.at(d.mission.aircraft).profile;
  MissionResult r;
  r.mission = d.mission;
  const auto trace = [traces](Policy p) {
    return traces != nullptr ? &traces->policy[static_cast<std::size_t>(p)] : nullptr;
  };
  r.outcome[static_cast<std::size_t>(Policy::kEngineAware)] =
      fly_engine_aware(m, setup.options, trace(Policy::kEngineAware));
  r.outcome[static_cast<std::size_t>(Policy::kDesignPoint)] =
      fly_offline(m, design_point_limits(profile), setup.options, trace(Policy::kDesignPoint));
  r.outcome[static_cast<std::size_t>(Policy::kGeneric)] =
      fly_offline(m, generic_limits(profile, setup.options), setup.options, trace(Policy::kGeneric));
  return r;
}

// ---- worker processes -------------------------------------------------------------------

namespace {

static_assert(std::is_trivially_copyable_v<MissionResult>, "results cross a pipe as bytes");

bool write_all(int fd, const void* data, std::size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) {
      continue;
    }
    if (w <= 0) {
      return false;
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

[[noreturn]] void worker_main(const CampaignSetup& setup, std::size_t first, std::size_t stride, int fd) {
  int status = 0;
  try {
    for (std::size_t i = first; i < setup.options.missions; i += stride) {
      const MissionResult r = run_campaign_mission(setup, i);
      if (!write_all(fd, &r, sizeof r)) {
        (void)std::fprintf(stderr, "campaign worker %zu: cannot write the result of mission %zu\n", first, i);
        status = 3;
        break;
      }
    }
  } catch (const std::exception& e) {
    (void)std::fprintf(stderr, "campaign worker %zu: %s\n", first, e.what());
    status = 3;
  }
  ::close(fd);
  (void)std::fflush(stderr);
  ::_exit(status);
}

struct Worker {
  pid_t pid = -1;
  int fd = -1;
  std::vector<char> buf;
};

}  // namespace

std::vector<MissionResult> run_campaign(const CampaignSetup& setup, std::size_t jobs, CampaignProgress progress) {
  validate(setup.options);
  const std::size_t n = setup.options.missions;
  std::vector<MissionResult> results(n);
  if (jobs <= 1) {
    for (std::size_t i = 0; i < n; ++i) {
      results[i] = run_campaign_mission(setup, i);
      if (progress != nullptr) {
        progress(i + 1, n);
      }
    }
    return results;
  }
  jobs = std::min(jobs, n);
  std::vector<Worker> workers(jobs);
  (void)std::fflush(nullptr);
  std::cout.flush();
  std::cerr.flush();
  for (std::size_t j = 0; j < jobs; ++j) {
    int fds[2] = {-1, -1};
    if (::pipe(fds) != 0) {
      throw std::runtime_error(std::string("campaign: pipe: ") + std::strerror(errno));
    }
    const pid_t pid = ::fork();
    if (pid < 0) {
      ::close(fds[0]);
      ::close(fds[1]);
      throw std::runtime_error(std::string("campaign: fork: ") + std::strerror(errno));
    }
    if (pid == 0) {
      ::close(fds[0]);
      for (std::size_t k = 0; k < j; ++k) {
        ::close(workers[k].fd);
      }
      worker_main(setup, j, jobs, fds[1]);
    }
    ::close(fds[1]);
    workers[j].pid = pid;
    workers[j].fd = fds[0];
  }
  std::vector<bool> have(n, false);
  std::size_t done = 0;
  std::size_t open = jobs;
  std::vector<pollfd> pfd(jobs);
  std::array<char, 1 << 16> chunk{};
  while (open > 0) {
    std::size_t k = 0;
    for (const Worker& w : workers) {
      pfd[k].fd = w.fd;
      pfd[k].events = POLLIN;
      pfd[k].revents = 0;
      ++k;
    }
    const int pr = ::poll(pfd.data(), static_cast<nfds_t>(pfd.size()), -1);
    if (pr < 0) {
      if (errno == EINTR) {
        continue;
      }
      throw std::runtime_error(std::string("campaign: poll: ") + std::strerror(errno));
    }
    for (std::size_t j = 0; j < jobs; ++j) {
      Worker& w = workers[j];
      if (w.fd < 0 || (pfd[j].revents & (POLLIN | POLLHUP | POLLERR)) == 0) {
        continue;
      }
      const ssize_t got = ::read(w.fd, chunk.data(), chunk.size());
      if (got < 0 && errno == EINTR) {
        continue;
      }
      if (got <= 0) {
        ::close(w.fd);
        w.fd = -1;
        --open;
        continue;
      }
      w.buf.insert(w.buf.end(), chunk.data(), chunk.data() + got);
      while (w.buf.size() >= sizeof(MissionResult)) {
        MissionResult r;
        std::memcpy(&r, w.buf.data(), sizeof r);
        w.buf.erase(w.buf.begin(), w.buf.begin() + static_cast<std::ptrdiff_t>(sizeof r));
        if (r.mission.index >= n || have[r.mission.index]) {
          throw std::runtime_error("campaign: a worker sent a result for an unexpected mission");
        }
        have[r.mission.index] = true;
        results[r.mission.index] = r;
        ++done;
        if (progress != nullptr) {
          progress(done, n);
        }
      }
    }
  }
  bool ok = true;
  for (const Worker& w : workers) {
    int status = 0;
    while (::waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
    }
    ok = ok && WIFEXITED(status) && WEXITSTATUS(status) == 0 && w.buf.empty();
  }
  if (!ok || done != n) {
    throw std::runtime_error("campaign: a worker process failed (" + std::to_string(done) + " of " +
                             std::to_string(n) + " missions came back)");
  }
  return results;
}

}  // namespace sim_runner
