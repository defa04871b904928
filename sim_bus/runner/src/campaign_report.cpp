// The campaign's statistics, JSON, Markdown and picture scene.
#include "sim_runner/campaign_report.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "export/format.hpp"
#include "export/json_writer.hpp"

namespace sim_runner {

namespace {

using uavexport::fixed;

constexpr std::size_t kEa = static_cast<std::size_t>(Policy::kEngineAware);

std::string f0(double v) { return std::isfinite(v) ? fixed(v, 0) : "-"; }
std::string f1(double v) { return std::isfinite(v) ? fixed(v, 1) : "-"; }
std::string day(double dt) { return std::string("ISA") + (dt >= 0.0 ? "+" : "") + fixed(dt, 1) + " K"; }
std::string pct(std::size_t k, std::size_t n, int decimals = 1) {
  return n == 0 ? std::string("-") : fixed(100.0 * static_cast<double>(k) / static_cast<double>(n), decimals) + " %";
}
std::string ci_text(std::size_t k, std::size_t n) {
  const Interval w = wilson_interval(k, n);
  return fixed(100.0 * w.lo, 1) + "-" + fixed(100.0 * w.hi, 1) + " %";
}

bool unsafe(const PolicyOutcome& o) { return o.ground_contact || o.clearance_violation; }

const std::string& aircraft_name(const CampaignSetup& s, const CampaignMission& m) {
  static const std::string unknown = "?";
  return m.aircraft < s.aircraft.size() ? s.aircraft[m.aircraft].name : unknown;
}

}  // namespace

Interval wilson_interval(std::size_t k, std::size_t n, double z) noexcept {
  if (n == 0 || k > n) {
    return Interval{0.0, 1.0};
  }
  const double nn = static_cast<double>(n);
  const double p = static_cast<double>(k) / nn;
  const double z2 = z * z;
  const double denom = 1.0 + z2 / nn;
  const double centre = (p + z2 / (2.0 * nn)) / denom;
  const double half = z / denom * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn));
  Interval w{std::max(0.0, centre - half), std::min(1.0, centre + half)};
  // Exact ends at 0 and n (the formula gives them up to rounding).
  if (k == 0) {
    w.lo = 0.0;
  }
  if (k == n) {
    w.hi = 1.0;
  }
  return w;
}

const char* to_string(Outcome o) noexcept {
  switch (o) {
    case Outcome::kGoalReached: return "goal_reached";
    case Outcome::kClearanceViolation: return "clearance_violations";
    case Outcome::kGroundContact: return "ground_contacts";
    case Outcome::kNoRoute: return "no_route";
    case Outcome::kStall: return "stalls";
    case Outcome::kLandedAtSite: return "landed_at_site";
  }
  return "unknown";
}

const char* title(Outcome o) noexcept {
  switch (o) {
    case Outcome::kGoalReached: return "goal reached";
    case Outcome::kClearanceViolation: return "clearance violation";
    case Outcome::kGroundContact: return "ground contact";
    case Outcome::kNoRoute: return "no route";
    case Outcome::kStall: return "below stall speed";
    case Outcome::kLandedAtSite: return "landed at a site";
  }
  return "unknown";
}

bool has(const PolicyOutcome& p, Outcome o) noexcept {
  switch (o) {
    case Outcome::kGoalReached: return p.goal_reached;
    case Outcome::kClearanceViolation: return p.clearance_violation;
    case Outcome::kGroundContact: return p.ground_contact;
    case Outcome::kNoRoute: return !p.route;
    case Outcome::kStall: return p.stall;
    case Outcome::kLandedAtSite: return p.landed_at_site;
  }
  return false;
}

const char* to_string(Cause c) noexcept {
  switch (c) {
    case Cause::kNone: return "none";
    case Cause::kHold: return "no-route hold";
    case Cause::kLateral: return "beside the route";
    case Cause::kClimbStart: return "climb from cruise speed";
    case Cause::kClimbDeficit: return "climb deficit kept";
    case Cause::kTracking: return "tracking error";
  }
  return "unknown";
}

Cause cause_of(const PolicyOutcome& o) noexcept {
  if (!o.clearance_violation && !o.ground_contact) {
    return Cause::kNone;
  }
  const FlightMoment& f = std::isfinite(o.onset.t_s) ? o.onset : o.lowest;
  if (f.holding || !std::isfinite(f.route_age_s)) {
    return Cause::kHold;
  }
  if (std::fabs(f.cross_track_m) >= 50.0) {
    return Cause::kLateral;
  }
  if (f.vertical_m <= -30.0) {
    return f.route_age_s <= 30.0 ? Cause::kClimbStart : Cause::kClimbDeficit;
  }
  return Cause::kTracking;
}

PolicyCounts count(const std::vector<MissionResult>& results, Policy p, const MissionFilter& filter) {
  PolicyCounts c;
  for (const MissionResult& r : results) {
    if (filter && !filter(r)) {
      continue;
    }
    ++c.missions;
    const PolicyOutcome& o = r.outcome[static_cast<std::size_t>(p)];
    for (std::size_t k = 0; k < kOutcomeCount; ++k) {
      c.count[k] += has(o, kOutcomes[k]) ? 1U : 0U;
    }
  }
  return c;
}

EngineFailureCounts count_engine_failures(const std::vector<MissionResult>& results, Policy p) {
  EngineFailureCounts c;
  for (const MissionResult& r : results) {
    if (!r.mission.faults.engine_failure) {
      continue;
    }
    const PolicyOutcome& o = r.outcome[static_cast<std::size_t>(p)];
    ++c.missions;
    if (!o.engine_failed || o.goal_reached) {
      // The goal first (the run ends 2 s after it: a failure in those 2 s
      // is no glide to judge).
      c.goal_before_failure += o.goal_reached ? 1U : 0U;
      continue;
    }
    ++c.failed_in_flight;
    c.reachable += o.site_reachable ? 1U : 0U;
    c.landed += o.landed_at_site ? 1U : 0U;
    c.landed_reachable += o.landed_at_site && o.site_reachable ? 1U : 0U;
    c.ground_contacts += o.ground_contact ? 1U : 0U;
  }
  return c;
}

std::vector<MissionResult> powered_missions(const std::vector<MissionResult>& results) {
  std::vector<MissionResult> v;
  for (const MissionResult& r : results) {
    if (!r.mission.faults.engine_failure) {
      v.push_back(r);
    }
  }
  return v;
}

std::string describe_faults(const MissionFaults& f) {
  std::string s;
  const auto add = [&s](const std::string& t) { s += (s.empty() ? "" : ", ") + t; };
  if (f.power_loss) {
    add("power loss " + fixed(100.0 * f.power_loss_fraction, 1) + " % at " + f1(f.power_loss_at_s) + " s");
  }
  if (f.cht_overheat) {
    add("CHT overheat (cooling loss " + fixed(100.0 * f.cooling_loss, 0) + " %) from " + f1(f.cht_overheat_at_s) +
        " s");
  }
  for (std::size_t k = 0; k < f.dropouts; ++k) {
    add(std::string(hal::native::to_string(f.dropout[k].message)) + " dropout " + f1(f.dropout[k].at_s) + "-" +
        f1(f.dropout[k].at_s + f.dropout[k].duration_s) + " s");
  }
  if (f.sensor_bias) {
    add("air-data bias (p " + fixed(f.pressure_bias_pa, 0) + " Pa, OAT " + fixed(f.oat_bias_k, 2) + " K, TAS " +
        fixed(f.tas_bias_mps, 2) + " m/s)");
  }
  if (f.engine_failure) {
    add("engine failure at " + f1(f.engine_failure_at_s) + " s");
  }
  return s.empty() ? std::string("no faults") : s;
}

std::string describe_mission(const CampaignSetup& setup, const CampaignMission& m) {
  std::string s = aircraft_name(setup, m) + ", family seed " + std::to_string(m.family_seed) + " scenario " +
                  std::to_string(m.family_index) + " (" + uavcfg::to_string(m.family_class) + "), " +
                  day(m.isa_offset_k) + ", start " + f0(m.start_m[2]) + " m (terrain " + f0(m.start_terrain_m) +
                  " m), goal " + f0(m.goal_m[2]) + " m, " + fixed(m.straight_m * 1e-3, 1) + " km apart; " +
                  describe_faults(m.faults);
  return s;
}

std::string describe_outcome(const PolicyOutcome& o) {
  std::string s;
  if (!o.route) {
    s = "no route (held " + f0(o.hold_s) + " s)";
  } else {
    s = std::to_string(o.routes_flown) + (o.routes_flown == 1 ? " route" : " routes");
  }
  if (o.engine_failed) {
    s += ", engine failed at " + f0(o.engine_failed_at_s) + " s (site " +
         (o.site_reachable ? std::string("reachable") : std::string("not reachable")) + " by the oracle), " +
         (o.landed_at_site ? "LANDED AT A SITE"
                           : (o.gate_crossed ? "gate crossed " + f0(o.gate_height_error_m) + " m off its height, no landing"
                                             : std::string("no landing at a site")));
  }
  if (o.goal_reached) {
    s += ", goal at " + f0(o.time_to_goal_s) + " s";
  } else if (!o.ground_contact && !o.landed_at_site) {
    s += ", goal not reached in " + f0(o.mission_time_s) + " s";
  }
  s += ", min clearance " + f1(o.min_clearance_m) + " m at " + f0(o.min_clearance_at_s) + " s";
  if (o.clearance_violation) {
    s += " (" + f1(o.time_below_clearance_s) + " s below)";
  }
  if (o.ground_contact) {
    s += ", GROUND CONTACT at " + f0(o.ground_contact_at_s) + " s";
  }
  if (o.stall) {
    s += ", below stall speed " + f1(o.time_below_stall_s) + " s";
  }
  return s;
}

const char* feasible_witness(const MissionResult& r) noexcept {
  for (Policy p : {Policy::kDesignPoint, Policy::kGeneric}) {
    const PolicyOutcome& o = r.outcome[static_cast<std::size_t>(p)];
    if (o.route && o.goal_reached && !unsafe(o) && !o.stall) {
      return title(p);
    }
  }
  return nullptr;
}

std::vector<std::size_t> engine_aware_exceptions(const std::vector<MissionResult>& results) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < results.size(); ++i) {
    const PolicyOutcome& o = results[i].outcome[kEa];
    if (!results[i].mission.faults.engine_failure && (o.clearance_violation || o.ground_contact || o.stall)) {
      out.push_back(i);
    }
  }
  return out;
}

std::vector<std::size_t> pick_examples(const std::vector<MissionResult>& results, std::size_t max) {
  std::vector<std::size_t> out;
  const auto take = [&](const std::function<bool(const MissionResult&)>& want) {
    for (std::size_t i = 0; i < results.size() && out.size() < max; ++i) {
      if (std::find(out.begin(), out.end(), i) == out.end() && want(results[i])) {
        out.push_back(i);
        return;
      }
    }
  };
  const auto ea_good = [](const MissionResult& r) {
    const PolicyOutcome& e = r.outcome[kEa];
    return e.goal_reached && !unsafe(e);
  };
  const auto& dp = [](const MissionResult& r) -> const PolicyOutcome& {
    return r.outcome[static_cast<std::size_t>(Policy::kDesignPoint)];
  };
  const auto& gen = [](const MissionResult& r) -> const PolicyOutcome& {
    return r.outcome[static_cast<std::size_t>(Policy::kGeneric)];
  };
  // Both offline policies hit the ground after a power loss.
  take([&](const MissionResult& r) {
    return ea_good(r) && r.mission.faults.power_loss && dp(r).ground_contact && gen(r).ground_contact;
  });
  // Design-point contact, generic safe or not.
  take([&](const MissionResult& r) { return ea_good(r) && dp(r).ground_contact; });
  // Generic contact on a day without a power loss (the limits alone).
  take([&](const MissionResult& r) { return ea_good(r) && !r.mission.faults.power_loss && gen(r).ground_contact; });
  // A clearance violation without contact.
  take([&](const MissionResult& r) {
    return ea_good(r) && ((dp(r).clearance_violation && !dp(r).ground_contact) ||
                          (gen(r).clearance_violation && !gen(r).ground_contact));
  });
  // Anything where the others were unsafe.
  for (int k = 0; k < 2; ++k) {
    take([&](const MissionResult& r) { return ea_good(r) && (unsafe(dp(r)) || unsafe(gen(r))); });
  }
  // An engine-aware exception, if there is one (shown, not hidden).
  take([&](const MissionResult& r) { return unsafe(r.outcome[kEa]); });
  std::sort(out.begin(), out.end());
  return out;
}

// ---- JSON ---------------------------------------------------------------------------------

namespace {

void moment_json(uavexport::JsonWriter& j, const char* key, const FlightMoment& f) {
  j.key(key).begin_object(true);
  j.key("t_s").number(f.t_s, 2);
  j.key("clearance_m").number(f.clearance_m, 1);
  j.key("cross_track_m").number(f.cross_track_m, 1);
  j.key("vertical_m").number(f.vertical_m, 1);
  j.key("route_age_s").number(f.route_age_s, 1);
  j.key("climb_limit_deg").number(f.climb_limit_deg, 2);
  j.key("gamma_deg").number(f.gamma_deg, 2);
  j.key("airspeed_mps").number(f.airspeed_mps, 1);
  j.key("bank_deg").number(f.bank_deg, 1);
  j.key("bank_limit_deg").number(f.bank_limit_deg, 1);
  j.key("holding").boolean(f.holding);
  j.end_object();
}

void outcome_json(uavexport::JsonWriter& j, const PolicyOutcome& o) {
  j.key("route").boolean(o.route);
  j.key("goal_reached").boolean(o.goal_reached);
  j.key("time_to_goal_s").number(o.time_to_goal_s, 2);
  j.key("mission_time_s").number(o.mission_time_s, 2);
  j.key("min_clearance_m").number(o.min_clearance_m, 2);
  j.key("min_clearance_at_s").number(o.min_clearance_at_s, 2);
  j.key("clearance_violation").boolean(o.clearance_violation);
  j.key("time_below_clearance_s").number(o.time_below_clearance_s, 2);
  j.key("ground_contact").boolean(o.ground_contact);
  j.key("ground_contact_at_s").number(o.ground_contact_at_s, 2);
  j.key("stall").boolean(o.stall);
  j.key("min_speed_over_stall").number(o.min_speed_over_stall, 3);
  j.key("time_below_stall_s").number(o.time_below_stall_s, 2);
  j.key("landed_at_site").boolean(o.landed_at_site);
  j.key("engine_failed").boolean(o.engine_failed);
  j.key("engine_failed_at_s").number(o.engine_failed_at_s, 2);
  j.key("site_reachable").boolean(o.site_reachable);
  j.key("reach_margin_m").number(o.reach_margin_m, 1);
  j.key("site_route").boolean(o.site_route);
  j.key("gate_crossed").boolean(o.gate_crossed);
  j.key("gate_height_error_m").number(o.gate_height_error_m, 1);
  j.key("routes_flown").unsigned_integer(o.routes_flown);
  j.key("replans").unsigned_integer(o.replans);
  j.key("plans_without_route").unsigned_integer(o.plans_without_route);
  j.key("routes_kept").unsigned_integer(o.routes_kept);
  j.key("holds").unsigned_integer(o.holds);
  j.key("fallback_entries").unsigned_integer(o.fallback_entries);
  j.key("first_route_m").number(o.first_route_m, 1);
  j.key("planned_theta_deg").number(o.planned_theta_deg, 2);
  j.key("planned_beta_deg").number(o.planned_beta_deg, 2);
  j.key("hold_s").number(o.hold_s, 1);
  j.key("max_vertical_m").number(o.max_vertical_m, 1);
  j.key("max_cross_track_m").number(o.max_cross_track_m, 1);
  moment_json(j, "lowest_point", o.lowest);
  moment_json(j, "below_clearance_from", o.onset);
}

void faults_json(uavexport::JsonWriter& j, const MissionFaults& f) {
  j.begin_object();
  j.key("power_loss").boolean(f.power_loss);
  j.key("power_loss_fraction").number(f.power_loss_fraction, 3);
  j.key("power_loss_at_s").number(f.power_loss_at_s, 1);
  j.key("cht_overheat").boolean(f.cht_overheat);
  j.key("cooling_loss").number(f.cooling_loss, 3);
  j.key("cht_overheat_at_s").number(f.cht_overheat_at_s, 1);
  j.key("dropouts").begin_array();
  for (std::size_t k = 0; k < f.dropouts; ++k) {
    j.begin_object(true);
    j.key("message").string(hal::native::to_string(f.dropout[k].message));
    j.key("at_s").number(f.dropout[k].at_s, 1);
    j.key("duration_s").number(f.dropout[k].duration_s, 1);
    j.end_object();
  }
  j.end_array();
  j.key("sensor_bias").boolean(f.sensor_bias);
  j.key("pressure_bias_pa").number(f.pressure_bias_pa, 1);
  j.key("oat_bias_k").number(f.oat_bias_k, 2);
  j.key("tas_bias_mps").number(f.tas_bias_mps, 2);
  j.key("engine_failure").boolean(f.engine_failure);
  j.key("engine_failure_at_s").number(f.engine_failure_at_s, 1);
  j.end_object();
}

}  // namespace

void write_campaign_json(const CampaignSetup& setup, const std::vector<MissionResult>& results, std::ostream& os) {
  const CampaignOptions& o = setup.options;
  uavexport::JsonWriter j;
  j.begin_object();
  j.key("campaign").begin_object();
  j.key("seed").unsigned_integer(o.seed);
  j.key("missions").unsigned_integer(results.size());
  j.key("duration_s").number(o.duration_s, 1);
  j.key("aircraft").begin_array(true);
  for (const CampaignAircraft& a : setup.aircraft) {
    j.string(a.name);
  }
  j.end_array();
  j.key("generic_theta_deg").number(o.generic_theta_deg, 2);
  j.key("generic_beta_deg").number(o.generic_beta_deg, 2);
  if (std::isnan(o.engine_aware_climb_margin_deg)) {
    j.key("engine_aware_climb_margin_deg").null();
  } else {
    j.key("engine_aware_climb_margin_deg").number(o.engine_aware_climb_margin_deg, 3);
  }
  j.key("shares").begin_object(true);
  j.key("power_loss").number(o.power_loss_share, 3);
  j.key("cht_overheat").number(o.cht_overheat_share, 3);
  j.key("dropouts").number(o.dropout_share, 3);
  j.key("sensor_bias").number(o.sensor_bias_share, 3);
  j.key("engine_failure").number(o.engine_failure_share, 3);
  j.end_object();
  j.key("engine_out").boolean(true);
  j.key("engine_aware_climb_transition").boolean(o.engine_aware_climb_transition);
  j.key("note").string(
      "landed_at_site is the simulator's engine-out record (reached_gate); engine_failure per policy counts the "
      "missions that drew an engine failure; site_reachable is the campaign's oracle at the failure "
      "(docs/campaign.md, section 4)");
  j.end_object();
  for (Policy p : kPolicies) {
    const PolicyCounts c = count(results, p);
    j.key(to_string(p)).begin_object();
    j.key("missions").unsigned_integer(c.missions);
    for (std::size_t k = 0; k < kOutcomeCount; ++k) {
      j.key(to_string(kOutcomes[k])).unsigned_integer(c.count[k]);
    }
    j.key("ci95").begin_object();
    for (std::size_t k = 0; k < kOutcomeCount; ++k) {
      const Interval w = wilson_interval(c.count[k], c.missions);
      j.key(to_string(kOutcomes[k])).begin_array(true).number(w.lo, 5).number(w.hi, 5).end_array();
    }
    j.end_object();
    const EngineFailureCounts ef = count_engine_failures(results, p);
    j.key("engine_failure").begin_object(true);
    j.key("missions").unsigned_integer(ef.missions);
    j.key("failed_in_flight").unsigned_integer(ef.failed_in_flight);
    j.key("site_reachable").unsigned_integer(ef.reachable);
    j.key("landed_at_site").unsigned_integer(ef.landed);
    j.key("landed_where_reachable").unsigned_integer(ef.landed_reachable);
    j.key("ground_contacts").unsigned_integer(ef.ground_contacts);
    j.key("goal_before_failure").unsigned_integer(ef.goal_before_failure);
    j.end_object();
    j.key("rows").begin_array();
    for (const MissionResult& r : results) {
      j.begin_object(true);
      j.key("mission").unsigned_integer(r.mission.index);
      outcome_json(j, r.outcome[static_cast<std::size_t>(p)]);
      j.end_object();
    }
    j.end_array();
    j.end_object();
  }
  j.key("mission_list").begin_array();
  for (const MissionResult& r : results) {
    const CampaignMission& m = r.mission;
    j.begin_object();
    j.key("index").unsigned_integer(m.index);
    j.key("seed").unsigned_integer(m.seed);
    j.key("aircraft").string(aircraft_name(setup, m));
    j.key("family_seed").unsigned_integer(m.family_seed);
    j.key("family_index").unsigned_integer(m.family_index);
    j.key("family_class").string(uavcfg::to_string(m.family_class));
    j.key("isa_offset_k").number(m.isa_offset_k, 1);
    j.key("start_m").begin_array(true).number(m.start_m[0], 1).number(m.start_m[1], 1).number(m.start_m[2], 1).end_array();
    j.key("goal_m").begin_array(true).number(m.goal_m[0], 1).number(m.goal_m[1], 1).number(m.goal_m[2], 1).end_array();
    j.key("start_heading_deg").number(m.start_heading_deg, 2);
    j.key("family_heading").boolean(m.family_heading);
    j.key("start_terrain_m").number(m.start_terrain_m, 1);
    j.key("box_top_m").number(m.box_top_m, 1);
    j.key("straight_m").number(m.straight_m, 1);
    j.key("faults");
    faults_json(j, m.faults);
    j.key("landing_sites").begin_array();
    for (std::size_t k = 0; k < m.site_count && k < kMaxCampaignSites; ++k) {
      const CampaignSite& st = m.sites[k];
      j.begin_object(true);
      j.key("x_m").number(st.x_m, 1).key("y_m").number(st.y_m, 1).key("elevation_m").number(st.elevation_m, 1);
      j.key("heading_deg").number(st.heading_deg, 1).key("length_m").number(st.length_m, 1);
      j.end_object();
    }
    j.end_array();
    j.end_object();
  }
  j.end_array();
  j.end_object();
  os << j.str() << "\n";
}

// ---- Markdown -----------------------------------------------------------------------------

namespace {

struct Subset {
  std::string name;
  MissionFilter keep;
};

std::vector<Subset> subsets(const CampaignSetup& setup) {
  std::vector<Subset> v;
  v.push_back({"all missions", nullptr});
  for (std::size_t a = 0; a < setup.aircraft.size(); ++a) {
    v.push_back({setup.aircraft[a].name, [a](const MissionResult& r) { return r.mission.aircraft == a; }});
  }
  v.push_back({"no fault", [](const MissionResult& r) {
                 const MissionFaults& f = r.mission.faults;
                 return !f.power_loss && !f.cht_overheat && f.dropouts == 0 && !f.sensor_bias && !f.engine_failure;
               }});
  v.push_back({"power loss (any)", [](const MissionResult& r) { return r.mission.faults.power_loss; }});
  v.push_back({"power loss >= 35 %", [](const MissionResult& r) {
                 return r.mission.faults.power_loss && r.mission.faults.power_loss_fraction >= 0.35;
               }});
  v.push_back({"CHT overheat", [](const MissionResult& r) { return r.mission.faults.cht_overheat; }});
  v.push_back({"telemetry dropouts", [](const MissionResult& r) { return r.mission.faults.dropouts > 0; }});
  v.push_back({"sensor bias", [](const MissionResult& r) { return r.mission.faults.sensor_bias; }});
  v.push_back({"hot day (ISA+15 K or more)", [](const MissionResult& r) { return r.mission.isa_offset_k >= 15.0; }});
  v.push_back({"start at 2000 m or higher", [](const MissionResult& r) { return r.mission.start_m[2] >= 2000.0; }});
  for (uavcfg::FamilyClass c : {uavcfg::FamilyClass::kFree, uavcfg::FamilyClass::kClimb,
                                uavcfg::FamilyClass::kDescent}) {
    v.push_back({std::string("family class ") + uavcfg::to_string(c),
                 [c](const MissionResult& r) { return r.mission.family_class == c; }});
  }
  return v;
}

std::string moment_text(const FlightMoment& f) {
  std::string s = f0(f.t_s) + " s, " + f0(f.clearance_m) + " m above the terrain, ";
  if (f.holding) {
    s += "in the no-route hold";
  } else if (std::isfinite(f.route_age_s)) {
    s += "route in force for " + f0(f.route_age_s) + " s, " + f1(f.vertical_m) + " m " +
         (f.vertical_m < 0.0 ? "below" : "above") + " it, " + f1(f.cross_track_m) + " m beside it";
  } else {
    s += "no route";
  }
  s += ", " + f1(f.airspeed_mps) + " m/s, flight path " + f1(f.gamma_deg) + " deg (climb limit " +
       f1(f.climb_limit_deg) + " deg), bank " + f0(f.bank_deg) + " deg (limit " + f0(f.bank_limit_deg) + " deg)";
  return s;
}

// The first row of a Markdown table: `lead` (its first cells), then a cell
// with the title of each item (policies, outcomes).
template <class Items>
void header_cells(std::ostream& os, const char* lead, const Items& items) {
  os << lead;
  for (const auto item : items) {
    os << " " << title(item) << " |";
  }
}

}  // namespace

void write_campaign_markdown(const CampaignSetup& setup, const std::vector<MissionResult>& all,
                             const CampaignRunInfo& run, const std::vector<std::size_t>& examples, std::ostream& os) {
  const CampaignOptions& o = setup.options;
  const std::size_t n = all.size();
  // The powered missions (no engine failure drawn): every table but the
  // engine-failure section below.
  const std::vector<MissionResult> results = powered_missions(all);
  os << "Made by\n\n```sh\n" << run.command << "\n```\n\n";
  os << n << " missions, campaign seed " << o.seed << ", each flown under the three policies (" << 3 * n
     << " flights); " << run.jobs << (run.jobs == 1 ? " process" : " worker processes") << ", "
     << fixed(run.wall_s, 1) << " s wall time, " << fixed(run.cpu_s, 1) << " s CPU (" << fixed(run.cpu_s / std::max<double>(1.0, static_cast<double>(n)) * 1e3, 0)
     << " ms per mission).";
  if (!std::isnan(o.engine_aware_climb_margin_deg)) {
    os << " Engine-aware climb planning margin " << fixed(o.engine_aware_climb_margin_deg, 1)
       << " deg (not the product's 0.5 deg).";
  }
  if (!o.engine_aware_climb_transition) {
    os << " Engine-aware climb transition off (not the product's).";
  }
  os << "\n\n";

  os << "### Outcomes per policy\n\n";
  os << "Powered missions (" << results.size() << " of " << n << ": those without an engine failure; the "
     << (n - results.size()) << " with one are in the next table). Counts of missions, the share and its 95 % Wilson "
        "score interval. A clearance violation is any time below the required clearance (it includes the ground "
        "contacts).\n\n";
  header_cells(os, "| policy | missions |", kOutcomes);
  os << "\n|---|---|";
  for (std::size_t k = 0; k < kOutcomeCount; ++k) {
    os << "---|";
  }
  os << "\n";
  for (Policy p : kPolicies) {
    const PolicyCounts c = count(results, p);
    os << "| " << title(p) << " | " << c.missions << " |";
    for (std::size_t k = 0; k < kOutcomeCount; ++k) {
      os << " " << c.count[k] << " (" << pct(c.count[k], c.missions) << "; " << ci_text(c.count[k], c.missions)
         << ") |";
    }
    os << "\n";
  }
  // Engine failures: their own rows.
  os << "\n### Engine-failure missions\n\n";
  os << "Missions that drew an engine failure (" << (n - results.size())
     << "; share " << fixed(o.engine_failure_share, 2)
     << "). The goal is not expected. Failed in flight: the engine failed before the flight ended (else the goal "
        "was reached first). Site reachable: the campaign's oracle at the moment of the failure, on the "
        "simulator's truth (docs/campaign.md, section 4). Landed at a site: the simulator's engine-out record "
        "(the gate reached). Ground contact: an off-field landing or a crash.\n\n";
  os << "| policy | missions | goal before the failure | failed in flight | site reachable | landed at a site | "
        "landed where reachable | reachable, not landed | ground contact |\n|---|---|---|---|---|---|---|---|---|\n";
  for (Policy p : kPolicies) {
    const EngineFailureCounts c = count_engine_failures(all, p);
    os << "| " << title(p) << " | " << c.missions << " | " << c.goal_before_failure << " | " << c.failed_in_flight
       << " | " << c.reachable << " | " << c.landed << " (" << ci_text(c.landed, c.failed_in_flight) << ") | "
       << c.landed_reachable << " of " << c.reachable << " (" << ci_text(c.landed_reachable, c.reachable) << ") | "
       << (c.reachable - c.landed_reachable) << " | " << c.ground_contacts << " |\n";
  }
  {
    std::size_t misses = 0;
    for (const MissionResult& r : all) {
      const PolicyOutcome& e = r.outcome[kEa];
      if (r.mission.faults.engine_failure && e.engine_failed && !e.goal_reached && e.site_reachable &&
          !e.landed_at_site) {
        if (misses == 0) {
          os << "\nEngine-aware, a site reachable and not landed:\n\n";
        }
        ++misses;
        os << "- mission " << r.mission.index << ": " << describe_mission(setup, r.mission) << "; "
           << static_cast<unsigned>(r.mission.site_count) << " sites, oracle margin " << f0(e.reach_margin_m)
           << " m; engine-aware: " << describe_outcome(e) << (e.site_route ? ", site route" : ", no site route")
           << ".\n";
      }
    }
  }

  // How long and how deep below the required clearance.
  os << "\nBelow the required clearance, the flights with a violation: time below it (median, longest) and the "
        "lowest height above the terrain of the flights that did not touch it (median, worst).\n\n";
  os << "| policy | flights below | time below, median | time below, longest | lowest without contact, median | "
        "lowest without contact, worst |\n|---|---|---|---|---|---|\n";
  for (Policy p : kPolicies) {
    std::vector<double> below;
    std::vector<double> lowest;
    for (const MissionResult& r : results) {
      const PolicyOutcome& x = r.outcome[static_cast<std::size_t>(p)];
      if (!x.clearance_violation) {
        continue;
      }
      below.push_back(x.time_below_clearance_s);
      if (!x.ground_contact) {
        lowest.push_back(x.min_clearance_m);
      }
    }
    std::sort(below.begin(), below.end());
    std::sort(lowest.begin(), lowest.end());
    const auto med = [](const std::vector<double>& v, const char* unit) {
      return v.empty() ? std::string("-") : f1(v[v.size() / 2]) + unit;
    };
    os << "| " << title(p) << " | " << below.size() << " | " << med(below, " s") << " | "
       << (below.empty() ? std::string("-") : f1(below.back()) + " s") << " | " << med(lowest, " m") << " | "
       << (lowest.empty() ? std::string("-") : f1(lowest.front()) + " m") << " |\n";
  }

  // What the goal costs: time to the goal of the flights that reached it.
  {
    os << "\nTime to the goal (flights that reached it): ";
    bool first = true;
    for (Policy p : kPolicies) {
      std::vector<double> t;
      for (const MissionResult& r : results) {
        const PolicyOutcome& x = r.outcome[static_cast<std::size_t>(p)];
        if (x.goal_reached && std::isfinite(x.time_to_goal_s)) {
          t.push_back(x.time_to_goal_s);
        }
      }
      std::sort(t.begin(), t.end());
      os << (first ? "" : "; ") << title(p) << " median "
         << (t.empty() ? std::string("-") : f0(t[t.size() / 2]) + " s") << ", 90th percentile "
         << (t.empty() ? std::string("-") : f0(t[std::min(t.size() - 1, (t.size() * 9) / 10)]) + " s");
      first = false;
    }
    os << ".\n";
  }

  // Safety of the product where a route existed.
  {
    const PolicyCounts flown =
        count(results, Policy::kEngineAware, [](const MissionResult& r) { return r.outcome[kEa].route; });
    os << "\nEngine-aware, missions where it flew a route: " << flown.missions << "; ground contacts "
       << flown.count[static_cast<std::size_t>(Outcome::kGroundContact)] << " ("
       << ci_text(flown.count[static_cast<std::size_t>(Outcome::kGroundContact)], flown.missions)
       << "), clearance violations " << flown.count[static_cast<std::size_t>(Outcome::kClearanceViolation)] << " ("
       << ci_text(flown.count[static_cast<std::size_t>(Outcome::kClearanceViolation)], flown.missions) << ").\n";
  }

  // Where the policies differ.
  os << "\n### Where the policies differ\n\n";
  os << "| | design-point | generic |\n|---|---|---|\n";
  const auto both = [&results](const std::function<bool(const PolicyOutcome&, const PolicyOutcome&)>& f, Policy p) {
    std::size_t k = 0;
    for (const MissionResult& r : results) {
      k += f(r.outcome[kEa], r.outcome[static_cast<std::size_t>(p)]) ? 1U : 0U;
    }
    return k;
  };
  const auto row = [&](const char* name, const std::function<bool(const PolicyOutcome&, const PolicyOutcome&)>& f) {
    os << "| " << name << " | " << both(f, Policy::kDesignPoint) << " | " << both(f, Policy::kGeneric) << " |\n";
  };
  row("engine-aware safe, the other unsafe (violation or contact)",
      [](const PolicyOutcome& e, const PolicyOutcome& x) { return !unsafe(e) && unsafe(x); });
  row("engine-aware safe, the other hit the ground",
      [](const PolicyOutcome& e, const PolicyOutcome& x) { return !unsafe(e) && x.ground_contact; });
  row("engine-aware unsafe, the other safe",
      [](const PolicyOutcome& e, const PolicyOutcome& x) { return unsafe(e) && !unsafe(x); });
  row("both unsafe", [](const PolicyOutcome& e, const PolicyOutcome& x) { return unsafe(e) && unsafe(x); });
  row("engine-aware at the goal, the other not",
      [](const PolicyOutcome& e, const PolicyOutcome& x) { return e.goal_reached && !x.goal_reached; });
  row("the other at the goal, engine-aware not",
      [](const PolicyOutcome& e, const PolicyOutcome& x) { return !e.goal_reached && x.goal_reached; });
  row("engine-aware no route, the other flew one",
      [](const PolicyOutcome& e, const PolicyOutcome& x) { return !e.route && x.route; });
  row("the other no route, engine-aware flew one",
      [](const PolicyOutcome& e, const PolicyOutcome& x) { return e.route && !x.route; });

  // Breakdown.
  os << "\n### By condition\n\n";
  os << "Each cell: goal reached / clearance violations / ground contacts / no route, as counts of the subset's "
        "missions.\n\n";
  header_cells(os, "| subset | missions |", kPolicies);
  os << "\n|---|---|---|---|---|\n";
  for (const Subset& s : subsets(setup)) {
    const PolicyCounts first = count(results, Policy::kEngineAware, s.keep);
    if (first.missions == 0) {
      continue;
    }
    os << "| " << s.name << " | " << first.missions << " |";
    for (Policy p : kPolicies) {
      const PolicyCounts c = count(results, p, s.keep);
      os << " " << c.count[static_cast<std::size_t>(Outcome::kGoalReached)] << " / "
         << c.count[static_cast<std::size_t>(Outcome::kClearanceViolation)] << " / "
         << c.count[static_cast<std::size_t>(Outcome::kGroundContact)] << " / "
         << c.count[static_cast<std::size_t>(Outcome::kNoRoute)] << " |";
    }
    os << "\n";
  }

  // Causes.
  os << "\n### Why the flights went below the clearance\n\n";
  os << "Missions with a clearance violation (contacts included), by the state of the flight when it first went "
        "below the required clearance (docs/campaign.md, section 5, defines each).\n\n";
  header_cells(os, "| cause |", kPolicies);
  os << "\n|---|---|---|---|\n";
  for (std::size_t c = 1; c < kCauseCount; ++c) {
    os << "| " << to_string(static_cast<Cause>(c)) << " |";
    for (Policy p : kPolicies) {
      std::size_t k = 0;
      std::size_t contacts = 0;
      for (const MissionResult& r : results) {
        const PolicyOutcome& x = r.outcome[static_cast<std::size_t>(p)];
        if (cause_of(x) == static_cast<Cause>(c)) {
          ++k;
          contacts += x.ground_contact ? 1U : 0U;
        }
      }
      os << " " << k << " (" << contacts << " contacts) |";
    }
    os << "\n";
  }

  // Exceptions of the product.
  const std::vector<std::size_t> exc = engine_aware_exceptions(results);
  os << "\n### Engine-aware exceptions (clearance violation, ground contact or stall)\n\n";
  if (exc.empty()) {
    os << "None.\n";
  } else {
    // A feasible route certainly existed where another policy flew one to
    // the goal with the clearance kept (the simulator's truth is the
    // witness); where none did, the campaign cannot tell.
    std::array<std::size_t, kCauseCount> with{};
    std::array<std::size_t, kCauseCount> without{};
    for (std::size_t i : exc) {
      const auto c = static_cast<std::size_t>(cause_of(results[i].outcome[kEa]));
      (feasible_witness(results[i]) ? with : without)[c] += 1U;
    }
    os << exc.size() << " missions. A feasible route existed for certain where another policy flew the mission to "
          "the goal with the clearance kept (the witness column); where neither did, the campaign cannot tell "
          "whether one existed.\n\n";
    os << "| cause | another policy flew it safely | no policy did |\n|---|---|---|\n";
    for (std::size_t c = 1; c < kCauseCount; ++c) {
      os << "| " << to_string(static_cast<Cause>(c)) << " | " << with[c] << " | " << without[c] << " |\n";
    }
    os << "\n";
  }
  for (std::size_t i : exc) {
    const MissionResult& r = results[i];
    const PolicyOutcome& e = r.outcome[kEa];
    const char* witness = feasible_witness(r);
    os << "- **mission " << r.mission.index << "** (mission seed " << r.mission.seed << "), cause: "
       << to_string(cause_of(e)) << "; "
       << (witness != nullptr ? std::string("a feasible route existed (") + witness + " flew it safely)"
                              : std::string("no policy flew it safely"))
       << ". "
       << describe_mission(setup, r.mission) << ".\n  - engine-aware: " << describe_outcome(e) << "; "
       << e.replans << " replans, " << e.plans_without_route
       << " plans without a route, " << e.routes_kept << " kept, " << e.holds << " holds, " << e.fallback_entries
       << " fallback entries.\n";
    if (std::isfinite(e.onset.t_s)) {
      os << "  - below the clearance from " << moment_text(e.onset) << ".\n";
    }
    os << "  - lowest point at " << moment_text(e.lowest) << ".\n";
    for (Policy p : {Policy::kDesignPoint, Policy::kGeneric}) {
      os << "  - " << title(p) << ": " << describe_outcome(r.outcome[static_cast<std::size_t>(p)]) << ".\n";
    }
  }

  // No route (engine-aware).
  os << "\n### Engine-aware missions without a route\n\n";
  std::size_t none = 0;
  for (const MissionResult& r : results) {
    if (r.outcome[kEa].route) {
      continue;
    }
    ++none;
    os << "- mission " << r.mission.index << ": " << describe_mission(setup, r.mission) << ". Engine-aware: "
       << describe_outcome(r.outcome[kEa]) << "; " << r.outcome[kEa].plans_without_route
       << " plans without a route. Design-point: "
       << (r.outcome[static_cast<std::size_t>(Policy::kDesignPoint)].route ? "flew one" : "none")
       << "; generic: " << (r.outcome[static_cast<std::size_t>(Policy::kGeneric)].route ? "flew one" : "none")
       << ".\n";
  }
  if (none == 0) {
    os << "None.\n";
  }

  // Escape holds: the App's way out when no route fits and the route in
  // force cannot be flown (docs/firmware.md).
  std::size_t held = 0;
  std::size_t held_goal = 0;
  std::size_t held_unsafe = 0;
  std::string held_list;
  for (const MissionResult& r : results) {
    const PolicyOutcome& e = r.outcome[kEa];
    if (e.holds == 0U) {
      continue;
    }
    ++held;
    held_goal += e.goal_reached ? 1U : 0U;
    held_unsafe += unsafe(e) ? 1U : 0U;
    held_list += (held_list.empty() ? "" : ", ") + std::to_string(r.mission.index);
  }
  os << "\n### Engine-aware escape holds\n\n";
  if (held == 0) {
    os << "None.\n";
  } else {
    os << held << " powered missions flew an escape hold (ReplanReason HOLD: no route fitted and the route in "
       << "force could not be flown): " << held_goal << " reached the goal afterwards, " << held_unsafe
       << " went below the clearance. Missions: " << held_list << ".\n";
  }

  // Examples.
  if (!examples.empty()) {
    os << "\n### Example flights\n\n";
    if (!run.picture.empty()) {
      os << "![Outcome rates per policy and example flights](" << run.picture << ")\n\n";
    }
    for (std::size_t i : examples) {
      const MissionResult& r = all.at(i);
      os << "- mission " << r.mission.index << ": " << describe_mission(setup, r.mission) << ".\n";
      for (Policy p : kPolicies) {
        os << "  - " << title(p) << ": " << describe_outcome(r.outcome[static_cast<std::size_t>(p)]) << ".\n";
      }
    }
  }
}

// ---- picture ------------------------------------------------------------------------------

render::CampaignScene make_campaign_scene(const CampaignSetup& setup, const std::vector<MissionResult>& results,
                                          const std::vector<std::size_t>& examples) {
  render::CampaignScene s;
  s.title = "Monte Carlo campaign: " + std::to_string(results.size()) + " missions, seed " +
            std::to_string(setup.options.seed);
  s.subtitle = "The same missions under three policies: engine-aware (live limits, replanning), design-point "
               "(limits at the design point, planned once), generic (45 deg / 90 deg, planned once)";
  for (Policy p : kPolicies) {
    s.series.emplace_back(title(p));
  }
  s.colours = {"#1b7837", "#d95f02", "#7570b3"};
  const auto rates = [&](Outcome k) {
    render::CampaignOutcome out;
    out.name = title(k);
    for (Policy p : kPolicies) {
      const PolicyCounts c = count(results, p);
      const Interval w = wilson_interval(c.count[static_cast<std::size_t>(k)], c.missions);
      out.series.push_back({c.count[static_cast<std::size_t>(k)], c.missions, w.lo, w.hi});
    }
    return out;
  };
  s.goal = rates(Outcome::kGoalReached);
  for (Outcome k : {Outcome::kClearanceViolation, Outcome::kGroundContact, Outcome::kNoRoute, Outcome::kStall,
                    Outcome::kLandedAtSite}) {
    s.failures.push_back(rates(k));
  }
  for (std::size_t i : examples) {
    MissionTraces traces;
    const MissionResult again = run_campaign_mission(setup, results.at(i).mission.index, &traces);
    const DrawnMission d = draw_mission(setup, again.mission.index);
    render::CampaignExample e;
    e.title = "Mission " + std::to_string(again.mission.index);
    e.subtitle = describe_mission(setup, again.mission);
    const planner::Box b = d.scenario.world.box();
    e.world.x_min_m = b.x_min_m;
    e.world.x_max_m = b.x_max_m;
    e.world.y_min_m = b.y_min_m;
    e.world.y_max_m = b.y_max_m;
    e.world.z_min_m = b.z_min_m;
    e.world.z_max_m = b.z_max_m;
    e.world.clearance_m = d.scenario.world.clearance_m();
    for (const auto& p : d.scenario.world.peaks()) {
      e.world.peaks.push_back({p.x_m, p.y_m, p.height_m, p.spread_m});
    }
    e.start = {again.mission.start_m[0], again.mission.start_m[1], again.mission.start_m[2]};
    e.goal = {again.mission.goal_m[0], again.mission.goal_m[1], again.mission.goal_m[2]};
    for (std::size_t k = 0; k < kPolicyCount; ++k) {
      render::CampaignFlight f;
      for (const TrackSample& t : traces.policy[k].track) {
        f.track.push_back({t.t_s, t.e_m, t.n_m, t.u_m});
      }
      for (const auto& r : traces.policy[k].routes) {
        uavexport::LocalRoute lr;
        for (const auto& w : r) {
          lr.push_back({w.east_m, w.north_m, w.up_m});
        }
        if (lr.size() >= 2) {
          f.routes.push_back(std::move(lr));
        }
      }
      f.note = describe_outcome(again.outcome[k]);
      e.flights.push_back(std::move(f));
    }
    s.examples.push_back(std::move(e));
  }
  return s;
}

}  // namespace sim_runner
