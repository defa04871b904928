// uav-planner: the Linux flight process. Loads a profile and a scenario
// (init only), opens one SocketCAN interface, and runs firmware::App::step()
// on a timerfd (CLOCK_MONOTONIC, absolute expiries) in an epoll loop that also
// watches the CAN socket and a signalfd (SIGINT/SIGTERM: clean stop with a
// summary); the loop is firmware_linux/flight_loop.hpp (shared with the loop
// latency benchmark, bench/firmware_loop.cpp). See docs/firmware.md.
//
// Exit status: 0 clean stop; 1 it ran (or started) but failed (mlockall,
// SCHED_FIFO, epoll); 2 bad usage, bad files, or the CAN interface cannot be
// used (missing, down, not CAN, no CAN in the kernel).
#include <signal.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <exception>
#include <iostream>
#include <optional>
#include <string>

#include "export/json_writer.hpp"
#include "firmware/app.hpp"
#include "firmware_linux/can_open_error.hpp"
#include "firmware_linux/counters_json.hpp"
#include "firmware_linux/flight_loop.hpp"
#include "firmware_linux/setup.hpp"
#include "firmware_linux/stderr_log.hpp"
#include "hal/clock.hpp"
#include "hal/linux/monotonic_clock.hpp"
#include "hal/linux/socketcan_port.hpp"
#include "uavcfg/toml_reader.hpp"
#include "uavcli/args.hpp"
#include "uavcli/outputs.hpp"

namespace {

using firmware::LogLevel;
using firmware::linux_process::FdLogSink;

constexpr const char* kUsage =
    "usage: uav-planner --can IFACE --profile FILE --scenario FILE [options]\n"
    "\n"
    "The onboard route planner as a Linux flight process: reads engine, air-data,\n"
    "navigation and goal frames from a SocketCAN interface, recomputes the flight\n"
    "limits every cycle, replans the route when they change, and publishes limits,\n"
    "routes and a heartbeat (docs/firmware.md, docs/bus-protocol.md).\n"
    "\n"
    "  --can IFACE          SocketCAN interface (e.g. can0, vcan0); must exist and be up\n"
    "  --profile FILE       aircraft profile (profiles/*.toml)\n"
    "  --scenario FILE      world, planner settings and default goal (scenarios/*.toml)\n"
    "  --rate-hz N          control-loop rate, 1..1000 (default 20)\n"
    "  --sched-fifo PRIO    run under SCHED_FIFO with priority 1..99 (needs CAP_SYS_NICE)\n"
    "  --no-mlock           do not mlockall(MCL_CURRENT|MCL_FUTURE) (default: lock, fail if impossible)\n"
    "  --duration-s S       stop after S seconds of flight time (default: run until SIGINT/SIGTERM)\n"
    "  --log-level LEVEL    error | warning | info | debug (default info)\n"
    "  --time-scale X       flight clock runs X times faster than real time, 0.01..1000\n"
    "                       (default 1; flight use is 1, >1 only for time-scaled test runs)\n"
    "  --plan-ops-per-step N  planner work per cycle (default 10000)\n"
    "  --json FILE          write the final summary as JSON\n"
    "  --help               this text\n"
    "\n"
    "exit status: 0 clean stop, 1 run-time failure, 2 bad usage / files / CAN interface\n";

struct Options {
  bool help = false;
  std::string iface;
  std::string profile;
  std::string scenario;
  double rate_hz = 20.0;
  std::optional<int> fifo_prio;
  bool mlock = true;
  std::optional<double> duration_s;
  LogLevel level = LogLevel::kInfo;
  double time_scale = 1.0;
  std::uint64_t plan_ops_per_step = 10000;
  std::optional<std::string> json;
};

// The option's value if it was given; UsageError(message) unless lo <= value <= hi.
template <typename T>
std::optional<T> in_range(std::optional<T> v, T lo, T hi, const char* message) {
  if (v && !(*v >= lo && *v <= hi)) {  // also rejects NaN
    throw uavcli::UsageError(message);
  }
  return v;
}

Options parse(int argc, char** argv) {
  uavcli::Args a(argc - 1, argv + 1,
                 {"can", "profile", "scenario", "rate-hz", "sched-fifo", "duration-s", "log-level", "time-scale",
                  "plan-ops-per-step", "json"},
                 {"no-mlock"});
  Options o;
  if (a.help_requested()) {
    o.help = true;
    return o;
  }
  a.expect_positional(0, 0, "no positional arguments");
  const auto need = [&a](const char* name) {
    auto v = a.value(name);
    if (!v || v->empty()) {
      throw uavcli::UsageError(std::string("--") + name + " is required");
    }
    return *v;
  };
  o.iface = need("can");
  o.profile = need("profile");
  o.scenario = need("scenario");
  o.rate_hz = in_range(a.number("rate-hz"), 1.0, 1000.0, "--rate-hz must be 1..1000").value_or(o.rate_hz);
  if (auto p = in_range<std::int64_t>(a.integer("sched-fifo"), 1, 99, "--sched-fifo must be 1..99")) {
    o.fifo_prio = static_cast<int>(*p);
  }
  o.mlock = !a.flag("no-mlock");
  if (auto d = a.number("duration-s")) {
    if (!(*d > 0.0 && *d <= 1e7)) {
      throw uavcli::UsageError("--duration-s must be > 0");
    }
    o.duration_s = *d;
  }
  if (auto l = a.value("log-level")) {
    if (!firmware::linux_process::parse_log_level(l->c_str(), o.level)) {
      throw uavcli::UsageError("--log-level must be error, warning, info or debug, found '" + *l + "'");
    }
  }
  o.time_scale =
      in_range(a.number("time-scale"), 0.01, 1000.0, "--time-scale must be 0.01..1000").value_or(o.time_scale);
  if (auto n = in_range<std::int64_t>(a.integer("plan-ops-per-step"), 1, 100000000,
                                      "--plan-ops-per-step must be 1..100000000")) {
    o.plan_ops_per_step = static_cast<std::uint64_t>(*n);
  }
  o.json = a.value("json");
  return o;
}

using firmware::linux_process::LoopStats;

// %llu takes unsigned long long, which need not be std::uint64_t's type.
constexpr unsigned long long ull(std::uint64_t v) noexcept { return v; }

// The App is large (it holds the planner): static storage.
firmware::App g_app;

void write_summary(FdLogSink& sink, const Options& o, const LoopStats& ls, const hal::socketcan::SocketCanPort& port,
                   uavcli::OutputFiles& files) {
  const firmware::AppCounters& c = g_app.counters();
  const firmware::ActiveRoute& r = g_app.active_route();
  sink.host_printf(LogLevel::kInfo,
                   "summary: %s after %.1f s flight time (%.1f s wall), %llu steps, %llu timer overruns, state %u, "
                   "health %u",
                   ls.stop_signal != 0 ? (ls.stop_signal == SIGINT ? "SIGINT" : "SIGTERM") : "duration reached",
                   ls.flight_time_s, ls.wall_time_s, ull(c.steps), ull(ls.overruns),
                   static_cast<unsigned>(g_app.state()), static_cast<unsigned>(g_app.health()));
  sink.host_printf(LogLevel::kInfo,
                   "summary: rx %llu frames (%llu budget hits, %llu overflow), tx: %llu LIMITS_A %llu LIMITS_B %llu "
                   "heartbeats, %llu dropped, %llu failed; bus-off %llu, link-down %llu",
                   ull(c.rx_frames), ull(c.rx_budget_hits), ull(port.counters().rx_overflow), ull(c.limits_a_sent),
                   ull(c.limits_b_sent), ull(c.heartbeats_sent), ull(c.tx_dropped), ull(c.tx_failed),
                   ull(c.bus_off_entries), ull(c.link_down_entries));
  sink.host_printf(LogLevel::kInfo,
                   "summary: %llu replans, %llu routes, %llu no-solution, %llu kept, %llu holds (%llu none clear), "
                   "%llu route transfers, %llu ACK accepted, %llu rejected; route %s id %u %.1f m; limits %s epoch %u",
                   ull(c.replans_started), ull(c.routes_activated), ull(c.no_solution), ull(c.routes_kept),
                   ull(c.holds_entered), ull(c.hold_search_failures), ull(c.route_transfers),
                   ull(c.acks_accepted), ull(c.acks_rejected), r.valid ? "active" : "none",
                   static_cast<unsigned>(r.route_id), r.valid ? r.cost_m : 0.0,
                   firmware::to_string(g_app.limits_mode()), static_cast<unsigned>(g_app.limits_epoch()));
  if (!o.json) {
    return;
  }
  const engine_monitor::TelemetryFaultSummary tf = g_app.telemetry().fault_summary();
  const perf_model::FlightLimits& fl = g_app.flight_limits();
  uavexport::JsonWriter j;
  j.begin_object();
  j.key("interface").string(o.iface);
  j.key("stop").string(ls.stop_signal == SIGINT ? "SIGINT" : (ls.stop_signal == SIGTERM ? "SIGTERM" : "duration"));
  j.key("flight_time_s").number(ls.flight_time_s, 3);
  j.key("wall_time_s").number(ls.wall_time_s, 3);
  j.key("time_scale").number(o.time_scale);
  j.key("rate_hz").number(o.rate_hz);
  j.key("ticks").unsigned_integer(ls.ticks);
  j.key("timer_overruns").unsigned_integer(ls.overruns);
  j.key("planner_state").unsigned_integer(static_cast<std::uint64_t>(g_app.state()));
  j.key("health").unsigned_integer(static_cast<std::uint64_t>(g_app.health()));
  j.key("limits").begin_object();
  j.key("mode").string(firmware::to_string(g_app.limits_mode()));
  j.key("usable").boolean(g_app.limits_usable());
  j.key("epoch").unsigned_integer(g_app.limits_epoch());
  j.key("theta_max_deg").number(fl.theta_max_rad * 180.0 / M_PI, 4);
  j.key("beta_max_deg").number(fl.beta_max_rad * 180.0 / M_PI, 4);
  j.key("min_segment_m").number(fl.min_segment_m, 1);
  j.key("range_m").number(fl.range_m, 1);
  j.end_object();
  j.key("route").begin_object();
  j.key("valid").boolean(r.valid);
  j.key("id").unsigned_integer(r.route_id);
  j.key("waypoints").unsigned_integer(r.valid ? r.route.count : 0U);
  j.key("cost_m").number(r.valid ? r.cost_m : 0.0, 2);
  j.key("acknowledged").boolean(g_app.route_acknowledged());
  j.end_object();
  j.key("counters").begin_object();
  firmware::linux_process::app_counters_json(j, c);
  j.key("log_suppressed").unsigned_integer(g_app.log_suppressed());
  j.end_object();
  j.key("telemetry").begin_object();
  j.key("frames").unsigned_integer(tf.frames);
  j.key("accepted").unsigned_integer(tf.accepted);
  j.key("crc_errors").unsigned_integer(tf.crc_errors);
  j.key("dlc_errors").unsigned_integer(tf.dlc_errors);
  j.key("lost").unsigned_integer(tf.lost);
  j.key("duplicates").unsigned_integer(tf.duplicates);
  j.key("foreign").unsigned_integer(tf.foreign);
  j.key("error_frames").unsigned_integer(tf.error_frames);
  j.key("stale_mask").unsigned_integer(tf.stale_mask);
  j.key("degraded_reasons").unsigned_integer(tf.degraded_reasons);
  j.end_object();
  j.key("port").begin_object();
  j.key("rx_frames").unsigned_integer(port.counters().rx_frames);
  j.key("tx_frames").unsigned_integer(port.counters().tx_frames);
  j.key("rx_overflow").unsigned_integer(port.counters().rx_overflow);
  j.key("tx_retry").unsigned_integer(port.counters().tx_retry);
  j.key("tx_dropped").unsigned_integer(port.counters().tx_dropped);
  j.key("error_frames").unsigned_integer(port.counters().error_frames);
  j.key("bus_state").string(hal::to_string(port.bus_state()));
  j.end_object();
  j.end_object();
  try {
    files.write(*o.json, j.str() + "\n");  // put in place when the process ends
  } catch (const std::exception& e) {
    sink.host_line(LogLevel::kError, e.what());
  }
}

int run(const Options& o, uavcli::OutputFiles& files) {
  // The summary path is checked before anything starts (issue 12); the summary
  // is kept when the process ran (exit 0 or 1), never after exit 2.
  files.add_input(o.profile);
  files.add_input(o.scenario);
  if (o.json) {
    files.add("json", *o.json, uavcli::Keep::kWhenRan);
  }
  files.check();
  FdLogSink sink(STDERR_FILENO, o.level);
  firmware::AppConfig cfg = firmware::setup::load_app_config(o.profile, o.scenario);  // ConfigError -> 2
  cfg.plan_ops_per_step = o.plan_ops_per_step;

  const hal::socketcan::MonotonicClock mono;
  const hal::ScaledClock clock(mono, o.time_scale);  // flight clock
  hal::socketcan::SocketCanPort port(hal::socketcan::linux_syscalls(), &clock);
  hal::socketcan::SocketCanConfig sc;
  sc.interface = o.iface.c_str();
  sc.native_base = cfg.telemetry.native.base_id;
  const hal::socketcan::OpenStatus os = port.open(sc);
  if (os != hal::socketcan::OpenStatus::kOk) {
    std::cerr << "uav-planner: error: " << firmware::linux_process::can_open_error(os, port, o.iface) << "\n";
    return 2;
  }
  std::array<hal::CanPort*, 1> ports{&port};
  const firmware::InitStatus is = g_app.init(cfg, ports, &sink);
  if (is != firmware::InitStatus::kOk) {
    std::cerr << "uav-planner: error: application init failed: " << firmware::to_string(is) << "\n";
    return 2;
  }

  firmware::linux_process::LoopOptions lo;
  lo.program = "uav-planner";
  lo.rate_hz = o.rate_hz;
  lo.time_scale = o.time_scale;
  lo.fifo_prio = o.fifo_prio;
  lo.mlock = o.mlock;
  lo.duration_s = o.duration_s;
  firmware::linux_process::FlightLoop loop(g_app, port, clock, lo, sink);
  if (!loop.start()) {
    std::cerr << "uav-planner: error: " << loop.error() << "\n";
    return 1;
  }

  sink.host_printf(LogLevel::kInfo, "running on %s at %.1f Hz%s%s, time scale %.2f, %s", o.iface.c_str(), o.rate_hz,
                   o.fifo_prio ? ", SCHED_FIFO" : "", o.mlock ? ", memory locked" : "", o.time_scale,
                   cfg.has_default_goal ? "default goal from the scenario" : "no default goal");

  (void)loop.run();
  loop.close();
  const LoopStats& ls = loop.stats();
  write_summary(sink, o, ls, port, files);
  port.close();
  return ls.epoll_errors != 0U ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  uavcli::OutputFiles files("uav-planner", std::cerr);
  const int status = uavcli::run_reporting_errors("uav-planner", [&] {
    const Options o = parse(argc, argv);
    if (o.help) {
      std::cout << kUsage;
      return 0;
    }
    return run(o, files);
  });
  return files.finish_with(status);
}
