// uav-sim: the simulator that flies the aircraft against the onboard planner
// (docs/simulator.md). Modes:
//   --lockstep        the onboard application (firmware::App) and the
//                     simulator in one process on a manual clock, as fast as
//                     the CPU allows, deterministic;
//   --can IFACE       the simulator alone on a real SocketCAN interface,
//                     against uav-planner running as its own process;
//   --replay LOG      a recorded candump -L log into a fresh onboard
//                     application: the routes it sends vs the recorded ones;
//   --flyability      the flyability study (docs/campaign.md, section 7);
//   --engine-out-study the engine-out study (docs/engine-out.md);
//   --campaign        the Monte Carlo campaign of simulated missions under
//                     three policies (docs/campaign.md).
// Exit status: 0 the mission completed (goal reached, clearance kept) / the
// replay reproduced the routes / the study ran; 1 it ran but failed;
// 2 bad usage or input (files, interface).
#include <time.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <cmath>
#include <ctime>
#include <exception>
#include <iostream>
#include <sstream>
#include <string>
#include <utility>

#include "firmware_linux/setup.hpp"
#include "render/flight_picture.hpp"
#include "sim_bus/candump_log.hpp"
#include "sim_bus/summary_json.hpp"
#include "sim_runner/engine_out_study.hpp"
#include "sim_runner/flyability.hpp"
#include "sim_runner/lockstep.hpp"
#include "sim_runner/replay.hpp"
#include "uav_sim.hpp"
#include "uavcfg/profile_loader.hpp"
#include "uavcfg/scenario_loader.hpp"
#include "uavcfg/toml_reader.hpp"
#include "uavcli/args.hpp"
#include "uavcli/outputs.hpp"
#include "export/format.hpp"
#include "export/json_writer.hpp"

namespace uav_sim {
namespace {

constexpr const char* kUsage =
    "usage: uav-sim (--lockstep | --can IFACE | --replay LOG | --flyability | --engine-out-study) --scenario FILE\n"
    "               --profile FILE [options]\n"
    "       uav-sim --campaign [--missions N] [--seed S] [--jobs J] [--profile FILE[,FILE...]] [options]\n"
    "\n"
    "The simulator on the other end of the planner's CAN bus: engine ECU, air data and\n"
    "autopilot over truth models (atmosphere, piston engine, aircraft), with fault\n"
    "injection, candump logs and a mission report (docs/simulator.md).\n"
    "\n"
    "modes (exactly one):\n"
    "  --lockstep           the onboard application and the simulator in one process on a\n"
    "                       manual clock, as fast as the CPU allows; deterministic\n"
    "  --can IFACE          the simulator on a real SocketCAN interface (e.g. vcan0); the\n"
    "                       planner runs as its own process (uav-planner --can IFACE ...)\n"
    "  --replay LOG         feed a recorded candump -L log into a fresh onboard application\n"
    "                       and compare the routes it sends with the routes in the log\n"
    "  --flyability         the flyability study: engine-model vs generic limits at 500 m and\n"
    "                       3000 m start altitude, ISA and ISA+20, plus an addendum with a start\n"
    "                       heading 80 deg off the goal (docs/campaign.md, section 7)\n"
    "  --engine-out-study   the engine-out study: the engine fails at --study-times instants along\n"
    "                       the mission, ISA and ISA+20, calm and 10 m/s from N, E, S, W; each glide\n"
    "                       flown to its end (docs/engine-out.md; check with tests/glide/offline_check.py)\n"
    "  --campaign           the Monte Carlo campaign: N missions from the scenario family, both\n"
    "                       aircraft, random days, start altitudes and faults, each flown under\n"
    "                       three policies (engine-aware, design-point, generic); outcome counts\n"
    "                       with 95 % intervals (docs/campaign.md)\n"
    "\n"
    "options:\n"
    "  --scenario FILE      world, start, goal, planner settings (scenarios/*.toml)\n"
    "  --profile FILE       aircraft profile (profiles/*.toml): the planner's model and the\n"
    "                       simulator's airframe and engine\n"
    "  --faults FILE        fault schedule (scenarios/faults/*.toml); default: none\n"
    "  --app-log FILE       --lockstep: the onboard application's own log (limits epochs,\n"
    "                       replans, routes, faults; what uav-planner prints to stderr)\n"
    "  --log FILE           candump -L log (6 decimals): lockstep the whole bus, --can the\n"
    "                       frames the simulator sent and received\n"
    "  --duration-s S       mission time limit (default 1200); the run ends earlier at the goal\n"
    "  --after-goal-s S     keep flying this long after the goal is reached (default 2)\n"
    "  --json FILE|-        the summary as JSON ('-': stdout, the text summary goes to stderr)\n"
    "  --svg FILE           flight picture: flown track vs every planned route, limits and\n"
    "                       available power over time with the fault events marked\n"
    "  --png FILE           the same picture as PNG (rsvg-convert, package librsvg2-bin)\n"
    "  --markdown FILE      --flyability, --engine-out-study: the result table as Markdown (default: stdout)\n"
    "  --study-times N      --engine-out-study: failure instants per day and wind, 1..1000 (default 52)\n"
    "  --study-aircraft L   --engine-out-study: the aircraft's label in the output (default: profile name)\n"
    "  --seed N             simulator seed (air-data noise, fault generators); overrides the\n"
    "                       schedule's\n"
    "  --rate-hz N          lockstep / replay: the onboard application's loop rate, 1..1000\n"
    "                       (default 20, as uav-planner)\n"
    "  --time-scale X       --can: the flight clock runs X times faster than real time,\n"
    "                       0.01..1000 (default 1); give uav-planner the same value.\n"
    "                       --replay: the recording was made at that scale (flight time =\n"
    "                       X times the log's time)\n"
    "  --replay-tolerance-m M  --replay: accept waypoints within M metres (default 0: the routes\n"
    "                       must be identical bit for bit, as in a lockstep recording)\n"
    "  --replay-start-tolerance-m M  --replay: the same for each route's first waypoint (where\n"
    "                       the aircraft was when the plan began; default: --replay-tolerance-m)\n"
    "  --sched-fifo PRIO    --can: run under SCHED_FIFO with priority 1..99 (needs CAP_SYS_NICE)\n"
    "  --quiet              no text summary (--campaign: no progress either)\n"
    "  --help               this text\n"
    "\n"
    "campaign options:\n"
    "  --missions N         number of missions (default 1000)\n"
    "  --seed S             campaign seed (default 1): mission i is a function of (S, i) alone\n"
    "  --jobs J             worker processes, 1..64 (default 1); the results do not depend on it\n"
    "  --profile FILE[,FILE...]  the aircraft (default profiles/uav1.toml,profiles/uav2.toml)\n"
    "  --duration-s S       time limit of every flight (default 900)\n"
    "  --mission K          fly only mission K (of --missions) and print it (with --svg/--png: its\n"
    "                       picture, with --json: its row)\n"
    "  --engine-failure-share P  share of missions with an engine failure at a random time, 0..1\n"
    "                       (default 0.15; the engine-aware policy glides to a landing site)\n"
    "  --no-climb-transition the engine-aware policy plans climbing routes from where the aircraft\n"
    "                       is, without the lead-in to its climb speed (before/after comparison)\n"
    "  --climb-margin-deg M the engine-aware policy plans climbs M deg inside the live limit,\n"
    "                       0..20 (default: the product's 0.5); a sensitivity study\n"
    "  --clearance-margin-m M every policy plans with M m of clearance margin, 0..100\n"
    "                       (default: the product's 30); a sensitivity study\n"
    "  --json FILE|-        counts per policy with their intervals, and one row per mission\n"
    "  --markdown FILE      the result section of docs/campaign.md\n"
    "  --svg FILE, --png FILE  outcome rates per policy and example flights where they differ\n"
    "\n"
    "exit status: 0 mission completed (goal reached, clearance kept) / replay reproduced the\n"
    "routes / study ran / campaign ran and the engine-aware policy kept the clearance wherever it\n"
    "flew a route; 1 it ran but failed; 2 bad usage or input\n";

// --campaign's options (the campaign takes no scenario: it draws its own).
// `field` (a double or an optional one) set from --key when it is given (in
// [lo, hi], else a usage error saying `why`).
template <class Field>
void number_into(const uavcli::Args& a, Field& field, const char* key, double lo, double hi, const char* why) {
  if (auto v = a.number_in(key, lo, hi, why)) {
    field = *v;
  }
}

void parse_campaign(const uavcli::Args& a, Options& o) {
  for (const char* c : {"scenario", "faults", "log", "app-log", "replay-tolerance-m", "replay-start-tolerance-m",
                        "sched-fifo", "time-scale", "rate-hz", "after-goal-s"}) {
    if (a.value(c)) {
      throw uavcli::UsageError(std::string("--campaign takes no --") + c);
    }
  }
  const std::string profiles = a.value("profile").value_or("profiles/uav1.toml,profiles/uav2.toml");
  std::size_t pos = 0;
  while (pos <= profiles.size()) {
    const std::size_t end = std::min(profiles.find(',', pos), profiles.size());
    const std::string p = profiles.substr(pos, end - pos);
    if (p.empty()) {
      throw uavcli::UsageError("--profile: an empty file name in '" + profiles + "'");
    }
    o.profiles.push_back(p);
    pos = end + 1;
  }
  if (auto n = a.integer_in("missions", 1, 1'000'000, "--missions must be 1..1000000")) {
    o.missions = static_cast<std::size_t>(*n);
  }
  if (auto j = a.integer_in("jobs", 1, 64, "--jobs must be 1..64")) {
    o.jobs = static_cast<std::size_t>(*j);
  }
  if (auto k = a.integer("mission")) {
    if (*k < 0 || static_cast<std::size_t>(*k) >= o.missions) {
      throw uavcli::UsageError("--mission must be 0..missions-1");
    }
    o.only_mission = static_cast<std::size_t>(*k);
  }
  if (auto s = a.integer_in("seed", 0, std::numeric_limits<std::int64_t>::max(), "--seed must be >= 0")) {
    o.seed = static_cast<std::uint64_t>(*s);
  }
  number_into(a, o.campaign_duration_s, "duration-s", 60.0, 1e5, "--duration-s must be 60..100000 for --campaign");
  number_into(a, o.climb_margin_deg, "climb-margin-deg", 0.0, 20.0, "--climb-margin-deg must be 0..20");
  number_into(a, o.clearance_margin_m, "clearance-margin-m", 0.0, 100.0, "--clearance-margin-m must be 0..100");
  number_into(a, o.engine_failure_share, "engine-failure-share", 0.0, 1.0, "--engine-failure-share must be 0..1");
  o.climb_transition = !a.flag("no-climb-transition");
  for (const auto& [name, out] : {std::pair<const char*, std::optional<std::string>*>{"json", &o.json},
                                  {"markdown", &o.markdown}, {"svg", &o.svg}, {"png", &o.png}}) {
    if (auto v = a.value(name)) {
      if (v->empty()) {
        throw uavcli::UsageError(std::string("--") + name + " needs a file name");
      }
      *out = *v;
    }
  }
  if (o.svg && (o.svg->size() < 4 || o.svg->compare(o.svg->size() - 4, 4, ".svg") != 0)) {
    throw uavcli::UsageError("--svg must name a .svg file, found '" + *o.svg + "'");
  }
  if (o.png && (o.png->size() < 4 || o.png->compare(o.png->size() - 4, 4, ".png") != 0)) {
    throw uavcli::UsageError("--png must name a .png file, found '" + *o.png + "'");
  }
  if ((o.svg && *o.svg == "-") || (o.png && *o.png == "-")) {
    throw uavcli::UsageError("--svg and --png need file names");
  }
  o.quiet = a.flag("quiet");
}

// Every input and output of the run, checked before any work (issue 12):
// the reports (summary JSON, picture, bus and application logs, the study's
// Markdown) are kept when the run ran, also when the mission failed (they say
// so); nothing is kept from a run that ends with exit 2.
void declare_files(const Options& o, uavcli::OutputFiles& files) {
  using uavcli::Keep;
  files.add_input(o.scenario);
  files.add_input(o.profile);
  files.add_input(o.faults);
  files.add_input(o.replay_log);
  files.add_if_set("json", o.json, Keep::kWhenRan, true);
  files.add_if_set("svg", o.svg, Keep::kWhenRan);
  files.add_if_set("png", o.png, Keep::kWhenRan);
  files.add_if_set("log", o.log, Keep::kWhenRan);
  files.add_if_set("app-log", o.app_log, Keep::kWhenRan);
  files.add_if_set("markdown", o.markdown, Keep::kWhenRan, true);
  files.check();
}

Options parse(int argc, char** argv) {
  uavcli::Args a(argc - 1, argv + 1,
                 {"can", "replay", "scenario", "profile", "faults", "log", "app-log", "duration-s", "after-goal-s", "json", "svg",
                  "png", "markdown", "seed", "rate-hz", "time-scale", "replay-tolerance-m",
                  "replay-start-tolerance-m", "sched-fifo", "study-times", "study-aircraft", "missions", "jobs", "mission",
                  "engine-failure-share", "climb-margin-deg", "clearance-margin-m"},
                 {"lockstep", "flyability", "engine-out-study", "campaign", "quiet", "no-climb-transition"});
  Options o;
  if (a.help_requested()) {
    o.help = true;
    return o;
  }
  a.expect_positional(0, 0, "no positional arguments");
  int modes = 0;
  const auto mode = [&](bool given, Mode m) {
    if (given) {
      o.mode = m;
      ++modes;
    }
  };
  // A mode named by its option's value (--can IFACE, --replay LOG), kept in `into`.
  const auto mode_with_value = [&](const char* name, const char* needs, Mode m, std::string& into) {
    if (auto v = a.value(name)) {
      if (v->empty()) {
        throw uavcli::UsageError(std::string("--") + name + " needs " + needs);
      }
      mode(true, m);
      into = *v;
    }
  };
  mode(a.flag("lockstep"), Mode::kLockstep);
  mode_with_value("can", "an interface name", Mode::kCan, o.iface);
  mode_with_value("replay", "a log file", Mode::kReplay, o.replay_log);
  mode(a.flag("flyability"), Mode::kFlyability);
  mode(a.flag("engine-out-study"), Mode::kEngineOutStudy);
  mode(a.flag("campaign"), Mode::kCampaign);
  if (modes != 1) {
    throw uavcli::UsageError(
        "give exactly one of --lockstep, --can IFACE, --replay LOG, --flyability, --engine-out-study, --campaign");
  }
  if (o.mode == Mode::kCampaign) {
    parse_campaign(a, o);
    return o;
  }
  for (const char* c : {"missions", "jobs", "mission", "engine-failure-share", "climb-margin-deg", "clearance-margin-m"}) {
    if (a.value(c)) {
      throw uavcli::UsageError(std::string("--") + c + " is for --campaign");
    }
  }
  if (a.flag("no-climb-transition")) {
    throw uavcli::UsageError("--no-climb-transition is for --campaign");
  }
  o.scenario = a.required("scenario");
  o.profile = a.required("profile");
  if (auto v = a.value("faults")) {
    if (v->empty()) {
      throw uavcli::UsageError("--faults needs a file");
    }
    o.faults = *v;
  }
  const auto file = [&a](const char* name, std::optional<std::string>& out, const char* suffix) {
    if (auto v = a.value(name)) {
      if (v->empty()) {
        throw uavcli::UsageError(std::string("--") + name + " needs a file name");
      }
      if (suffix != nullptr && *v != "-" &&
          (v->size() < std::string(suffix).size() || v->compare(v->size() - std::string(suffix).size(),
                                                                std::string(suffix).size(), suffix) != 0)) {
        throw uavcli::UsageError(std::string("--") + name + " must name a " + suffix + " file, found '" + *v + "'");
      }
      out = *v;
    }
  };
  file("log", o.log, nullptr);
  file("app-log", o.app_log, nullptr);
  file("json", o.json, nullptr);
  file("svg", o.svg, ".svg");
  file("png", o.png, ".png");
  file("markdown", o.markdown, nullptr);
  if (o.log && *o.log == "-") {
    throw uavcli::UsageError("--log needs a file name ('-' is not supported)");
  }
  if (auto d = a.number("duration-s")) {
    if (!(*d > 0.0 && *d <= 1e6)) {
      throw uavcli::UsageError("--duration-s must be in (0, 1e6]");
    }
    o.duration_s = *d;
  }
  number_into(a, o.after_goal_s, "after-goal-s", 0.0, 1e4, "--after-goal-s must be in [0, 1e4]");
  if (auto s = a.integer_in("seed", 0, std::numeric_limits<std::int64_t>::max(), "--seed must be >= 0")) {
    o.seed = static_cast<std::uint64_t>(*s);
  }
  number_into(a, o.rate_hz, "rate-hz", 1.0, 1000.0, "--rate-hz must be 1..1000");
  if (auto x = a.number_in("time-scale", 0.01, 1000.0, "--time-scale must be 0.01..1000")) {
    if (o.mode != Mode::kCan && o.mode != Mode::kReplay) {
      throw uavcli::UsageError("--time-scale is for --can and --replay (lockstep runs as fast as the CPU allows)");
    }
    o.time_scale = *x;
  }
  number_into(a, o.replay_tolerance_m, "replay-tolerance-m", 0.0, 10000.0, "--replay-tolerance-m must be 0..10000");
  number_into(a, o.replay_start_tolerance_m, "replay-start-tolerance-m", 0.0, 10000.0,
              "--replay-start-tolerance-m must be 0..10000");
  if (auto p = a.integer_in("sched-fifo", 1, 99, "--sched-fifo must be 1..99")) {
    if (o.mode != Mode::kCan) {
      throw uavcli::UsageError("--sched-fifo is for --can");
    }
    o.fifo_prio = static_cast<int>(*p);
  }
  o.quiet = a.flag("quiet");
  bool study_option = false;
  if (auto n = a.integer_in("study-times", 1, 1000, "--study-times must be 1..1000")) {
    o.study_times = static_cast<std::size_t>(*n);
    study_option = true;
  }
  if (auto v = a.value("study-aircraft")) {
    o.study_aircraft = *v;
    study_option = true;
  }
  if (study_option && o.mode != Mode::kEngineOutStudy) {
    throw uavcli::UsageError("--study-times and --study-aircraft are for --engine-out-study");
  }
  if (o.mode == Mode::kReplay || o.mode == Mode::kFlyability || o.mode == Mode::kEngineOutStudy) {
    if (!o.faults.empty() || o.log || o.svg || o.png) {
      const char* name = o.mode == Mode::kReplay ? "--replay" : (o.mode == Mode::kFlyability ? "--flyability"
                                                                                             : "--engine-out-study");
      throw uavcli::UsageError(std::string(name) + " takes no --faults, --log, --svg or --png");
    }
  }
  if (o.app_log && (o.mode != Mode::kLockstep || *o.app_log == "-")) {
    throw uavcli::UsageError(o.mode != Mode::kLockstep ? "--app-log is for --lockstep (uav-planner logs to stderr)"
                                                       : "--app-log needs a file name ('-' is not supported)");
  }
  if (o.markdown && o.mode != Mode::kFlyability && o.mode != Mode::kEngineOutStudy) {
    throw uavcli::UsageError("--markdown is for --flyability and --engine-out-study");
  }
  if (o.svg && o.png && *o.svg == *o.png) {
    throw uavcli::UsageError("--svg and --png name the same file");
  }
  return o;
}

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

int run_lockstep(const Options& o, const sim_runner::Mission& mission, uavcli::OutputFiles& files) {
  sim_runner::LockstepOptions lo;
  lo.rate_hz = o.rate_hz;
  lo.duration_s = o.duration_s;
  lo.after_goal_s = o.after_goal_s;
  if (o.log) {
    lo.log_path = files.temp_path(*o.log);
  }
  if (o.app_log) {
    lo.app_log_path = files.temp_path(*o.app_log);
  }
  const double cpu0 = cpu_seconds();
  const auto wall0 = std::chrono::steady_clock::now();
  sim_runner::LockstepRunner runner(mission, lo);  // LogError / invalid_argument -> 2
  runner.run();  // its stop reason goes into the report
  runner.close_log();
  if (!runner.close_app_log()) {
    std::cerr << "uav-sim: error: writing the application log " << *o.app_log << " failed\n";
    return 2;
  }
  sim_runner::ReportInputs in = sim_runner::lockstep_report_inputs(runner, mission);
  in.cpu_time_s = cpu_seconds() - cpu0;
  in.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const sim_runner::MissionReport r = sim_runner::build_report(in);
  const int w = write_outputs(o, r, mission, runner.recorder(), files);
  if (w != 0) {
    return w;
  }
  return r.passed ? 0 : 1;
}

void print_routes(std::ostream& os, const char* what, const std::vector<sim_runner::BusRoute>& v) {
  os << "  " << what << ": " << v.size() << " route" << (v.size() == 1 ? "" : "s") << "\n";
  for (const sim_runner::BusRoute& r : v) {
    os << "    id " << int{r.header.route_id} << " at " << uavexport::fixed(static_cast<double>(r.first_seen_ns) * 1e-9, 3)
       << " s, " << sim_bus::value_name(hal::native::MsgId::kPlnRouteHdr, "ReplanReason",
                                         static_cast<int>(r.header.replan_reason))
       << ", epoch " << int{r.header.limits_epoch} << ", " << r.waypoints.size() << " waypoints, cost "
       << uavexport::fixed(r.header.route_length_m, 0) << " m, CRC-16 0x" << std::hex << r.crc16 << std::dec << "\n";
  }
}

void routes_json(uavexport::JsonWriter& j, const std::vector<sim_runner::BusRoute>& v) {
  j.begin_array();
  for (const sim_runner::BusRoute& r : v) {
    j.begin_object();
    j.key("route_id").unsigned_integer(r.header.route_id);
    j.key("t_s").number(static_cast<double>(r.first_seen_ns) * 1e-9, 6);
    j.key("reason").string(sim_bus::value_name(hal::native::MsgId::kPlnRouteHdr, "ReplanReason",
                                               static_cast<int>(r.header.replan_reason)));
    j.key("limits_epoch").unsigned_integer(r.header.limits_epoch);
    j.key("cost_m").number(r.header.route_length_m, 1);
    j.key("crc16").unsigned_integer(r.crc16);
    j.key("transfers").unsigned_integer(r.transfers);
    j.key("points");
    sim_runner::waypoints_json(j, r.waypoints);
    j.end_object();
  }
  j.end_array();
}

int run_replay(const Options& o, uavcli::OutputFiles& files) {
  const firmware::AppConfig cfg = firmware::setup::load_app_config(o.profile, o.scenario);
  // A recording from a real bus may have frames a few ms out of timestamp
  // order (two senders' CPUs); up to 1 s back is accepted (in order).
  const auto records = sim_bus::load_candump_log(o.replay_log, {}, 1'000'000);  // LogError -> 2
  if (records.empty()) {
    std::cerr << "uav-sim: error: " << o.replay_log << ": no frames\n";
    return 2;
  }
  sim_runner::ReplayOptions ro;
  ro.rate_hz = o.rate_hz;
  ro.time_scale = o.time_scale;
  const sim_runner::ReplayResult res = sim_runner::replay_log(records, cfg, ro);
  sim_runner::RouteTolerance tol;
  tol.waypoint_m = o.replay_tolerance_m;
  tol.start_m = o.replay_start_tolerance_m >= 0.0 ? o.replay_start_tolerance_m : o.replay_tolerance_m;
  const sim_runner::RouteComparison cmp = sim_runner::compare_routes(res.recorded_routes, res.replayed_routes, tol);
  std::ostream& text = (o.json && *o.json == "-") ? std::cerr : std::cout;
  if (!o.quiet) {
    text << "uav-sim replay: " << o.replay_log << ": " << res.records << " frames, " << res.fed
         << " fed to a fresh onboard application (" << res.planner_frames << " of the recorded planner's own, "
         << res.filtered_out << " outside the native block left out), "
         << uavexport::fixed(res.duration_s, 1) << " s\n";
    print_routes(text, "routes in the log", res.recorded_routes);
    print_routes(text, "routes of the replay", res.replayed_routes);
    text << "  comparison ("
         << (tol.exact() ? std::string("bit for bit")
                         : "waypoints within " + uavexport::fixed(tol.waypoint_m, 1) + " m, start within " +
                               uavexport::fixed(tol.start_m, 1) + " m")
         << "): " << (cmp.same ? "same routes" : "DIFFERENT: " + cmp.detail) << ", largest waypoint difference "
         << uavexport::fixed(cmp.max_point_error_m, 3) << " m\n";
  }
  if (o.json) {
    uavexport::JsonWriter j;
    j.begin_object();
    j.key("log").string(o.replay_log);
    j.key("records").unsigned_integer(res.records);
    j.key("fed").unsigned_integer(res.fed);
    j.key("planner_frames").unsigned_integer(res.planner_frames);
    j.key("filtered_out").unsigned_integer(res.filtered_out);
    j.key("duration_s").number(res.duration_s, 3);
    j.key("app_steps").unsigned_integer(res.app_steps);
    j.key("replans_started").unsigned_integer(res.replans_started);
    j.key("no_solution").unsigned_integer(res.no_solution);
    j.key("recorded_routes");
    routes_json(j, res.recorded_routes);
    j.key("replayed_routes");
    routes_json(j, res.replayed_routes);
    j.key("comparison").begin_object();
    j.key("tolerance_m").number(tol.waypoint_m, 3);
    j.key("start_tolerance_m").number(tol.start_m, 3);
    j.key("same").boolean(cmp.same);
    j.key("compared").unsigned_integer(cmp.compared);
    j.key("max_point_error_m").number(cmp.max_point_error_m, 4);
    j.key("detail").string(cmp.detail);
    j.end_object();
    j.end_object();
    if (!write_text_file(files, *o.json, j.str() + "\n")) {
      return 2;
    }
  }
  return (cmp.same && !res.recorded_routes.empty()) ? 0 : 1;
}

// A study's report: the Markdown to --markdown (else to stdout, unless quiet
// or the JSON goes there), the JSON to --json. 2 when a file cannot be written.
template <typename Study, typename WriteMarkdown, typename WriteJson>
int write_study_report(const Options& o, uavcli::OutputFiles& files, const Study& st, WriteMarkdown write_markdown,
                       WriteJson write_json) {
  std::ostringstream md;
  write_markdown(st, md);
  if (o.markdown) {
    if (!write_text_file(files, *o.markdown, md.str())) {
      return 2;
    }
  } else if (!o.quiet && !(o.json && *o.json == "-")) {
    std::cout << md.str();
  }
  if (o.json) {
    std::ostringstream js;
    write_json(st, js);
    if (!write_text_file(files, *o.json, js.str())) {
      return 2;
    }
  }
  return 0;
}

int run_flyability(const Options& o, uavcli::OutputFiles& files) {
  const perf_model::Profile profile = uavcfg::load_profile(o.profile);
  const uavcfg::Scenario scenario = uavcfg::load_scenario(o.scenario);
  sim_runner::FlyabilityOptions fo;
  if (o.seed) {
    fo.seed = *o.seed;
  }
  sim_runner::FlyabilityStudy st = sim_runner::run_flyability(profile, scenario, fo);
  st.profile_path = o.profile;
  return write_study_report(
      o, files, st, [](const auto& x, std::ostream& os) { sim_runner::write_flyability_markdown(x, os); },
      [](const auto& x, std::ostream& os) { sim_runner::write_flyability_json(x, os); });
}

int run_engine_out_study(const Options& o, uavcli::OutputFiles& files) {
  const perf_model::Profile profile = uavcfg::load_profile(o.profile);
  const uavcfg::Scenario scenario = uavcfg::load_scenario(o.scenario);
  sim_runner::EngineOutStudyOptions so;
  so.times = o.study_times;
  std::string label = o.study_aircraft;
  if (label.empty()) {
    label = o.profile.substr(o.profile.find_last_of('/') == std::string::npos ? 0 : o.profile.find_last_of('/') + 1);
    label = label.substr(0, label.rfind('.'));
  }
  sim_runner::EngineOutStudy st = sim_runner::run_engine_out_study(profile, scenario, label, so);
  st.profile_path = o.profile;
  return write_study_report(
      o, files, st, [](const auto& x, std::ostream& os) { sim_runner::write_engine_out_study_markdown(x, os); },
      [](const auto& x, std::ostream& os) { sim_runner::write_engine_out_study_json(x, os); });
}

}  // namespace

bool write_text_file(uavcli::OutputFiles& files, const std::string& path, const std::string& text) {
  try {
    files.write(path, text);
  } catch (const std::runtime_error& e) {
    std::cerr << "uav-sim: error: " << e.what() << "\n";
    return false;
  }
  return true;
}

int write_outputs(const Options& o, const sim_runner::MissionReport& r, const sim_runner::Mission& m,
                  const sim_runner::FlightRecorder& rec, uavcli::OutputFiles& files) {
  std::ostream& text = (o.json && *o.json == "-") ? std::cerr : std::cout;
  int status = 0;
  if (o.json) {
    std::ostringstream js;
    sim_runner::write_report_json(r, js);
    if (!write_text_file(files, *o.json, js.str())) {
      status = 2;
    }
  }
  if (o.svg || o.png) {
    try {
      const render::FlightScene scene = sim_runner::make_flight_scene(r, m, rec);
      render::write_flight_picture(scene, o.svg ? files.temp_path(*o.svg) : std::string(),
                                   o.png ? files.temp_path(*o.png) : std::string());
    } catch (const std::exception& e) {
      std::cerr << "uav-sim: error: picture: " << e.what() << "\n";
      status = 2;
    }
  }
  if (!o.quiet) {
    sim_runner::write_report_text(r, text);
    if (o.svg) {
      text << "  picture: " << *o.svg << (o.png ? " and " + *o.png : std::string()) << "\n";
    } else if (o.png) {
      text << "  picture: " << *o.png << "\n";
    }
  }
  return status;
}

}  // namespace uav_sim

namespace {

int run(int argc, char** argv, uavcli::OutputFiles& files) {
  using uav_sim::Mode;
  uav_sim::Options o = uav_sim::parse(argc, argv);
  if (o.help) {
    std::cout << uav_sim::kUsage;
    return 0;
  }
  if (o.mode == Mode::kCampaign) {
    for (int i = 0; i < argc; ++i) {
      o.command_line += (i > 0 ? " " : "");
      o.command_line += argv[i];
    }
    uav_sim::declare_campaign_files(o, files);
    return uav_sim::run_campaign_mode(o, files);
  }
  uav_sim::declare_files(o, files);
  if (o.mode == Mode::kReplay) {
    return uav_sim::run_replay(o, files);
  }
  if (o.mode == Mode::kFlyability) {
    return uav_sim::run_flyability(o, files);
  }
  if (o.mode == Mode::kEngineOutStudy) {
    return uav_sim::run_engine_out_study(o, files);
  }
  const sim_runner::Mission mission =
      sim_runner::load_mission(sim_runner::MissionFiles{o.scenario, o.profile, o.faults}, o.seed);
  if (o.mode == Mode::kCan) {
    return uav_sim::run_can(o, mission, files);
  }
  return uav_sim::run_lockstep(o, mission, files);
}

}  // namespace

int main(int argc, char** argv) {
  uavcli::OutputFiles files("uav-sim", std::cerr);
  const int status = uavcli::run_reporting_errors("uav-sim", [&] { return run(argc, argv, files); });
  return files.finish_with(status);
}
