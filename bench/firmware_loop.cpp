// Latency of the Linux flight loop (issue 6): a benchmark, not a test; the
// figures go into docs/timing.md. Runs uav-planner's own loop
// (firmware_linux/flight_loop.hpp: epoll + timerfd CLOCK_MONOTONIC with
// absolute expiries, App::step per period) against the in-process simulator
// (sim_bus::Simulation on a VirtualBus: the aircraft, its engine and air data,
// the autopilot that receives and flies the routes), and records per period
//   wake-up jitter = time epoll_wait returned - the timer expiry that woke it,
//   step time      = App::step() duration,
//   missed periods = timerfd expirations - 1,
// for SCHED_OTHER / SCHED_FIFO, with / without mlockall, idle and with a
// background load (N x `yes`, started and stopped by this program).
//
// A plain main(), not a Google Benchmark: the quantity is a distribution of
// wall-clock latencies of one long real-time loop per process configuration
// (the scheduler policy and the memory lock are per process), which does not
// fit Google Benchmark's repeat-a-function model.
//
//   bin/bench_firmware_loop [--rate-hz 50] [--duration-s 60] [--fifo-prio 50]
//       [--load N] [--config other|other-mlock|fifo|fifo-mlock|control] [--all]
//       [--profile profiles/uav1.toml] [--scenario scenarios/paper-uav1.toml]
// Run from the repository root (the files are relative) as root (SCHED_FIFO,
// mlockall). --all runs the four configurations and the control (the bare
// loop: App not initialised, no simulator; SCHED_FIFO + mlockall) idle, then
// with --load (default 2) x `yes`, each in its own child process, and prints
// a table (markdown). BENCH_FIRMWARE_LOOP_DUMP=FILE writes the per-period
// samples of a run (index, jitter, step, simulator step in ns) for a closer look.
#include <signal.h>
#include <spawn.h>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "firmware/app.hpp"
#include "firmware_linux/flight_loop.hpp"
#include "firmware_linux/setup.hpp"
#include "firmware_linux/stderr_log.hpp"
#include "sim_bus/simulation.hpp"
#include "sim_bus/virtual_bus.hpp"
#include "sim_bus_config/sim_setup.hpp"
#include "uavcfg/profile_loader.hpp"
#include "uavcfg/scenario_loader.hpp"

extern char** environ;

namespace {

using firmware::linux_process::FlightLoop;
using firmware::linux_process::LoopOptions;

struct Config {
  const char* name;
  bool fifo;
  bool mlock;
  bool control;  // the same loop with an App that is not initialised (step() returns at once), no simulator
};
// The four configurations of issue 6, and a control: the bare loop on the
// same machine, which shows how much of the jitter is the machine's own.
constexpr std::array<Config, 5> kConfigs{{
    {"other", false, false, false},
    {"other-mlock", false, true, false},
    {"fifo", true, false, false},
    {"fifo-mlock", true, true, false},
    {"control", true, true, true},
}};

struct Options {
  double rate_hz = 50.0;
  double duration_s = 60.0;
  int fifo_prio = 50;
  int load = 0;
  bool all = false;
  int all_load = 2;
  std::string config = "fifo-mlock";
  std::string profile = "profiles/uav1.toml";
  std::string scenario = "scenarios/paper-uav1.toml";
};

// Distribution summary of one quantity, nanoseconds.
struct Dist {
  std::uint64_t n = 0;
  double p50 = 0, p99 = 0, p999 = 0, max = 0, mean = 0;
};

// One configuration's result (written by the child through a pipe).
struct Result {
  char config[16] = {};
  int load = 0;
  double rate_hz = 0.0;
  double duration_s = 0.0;
  std::uint64_t ticks = 0;
  std::uint64_t missed = 0;      // expirations - 1, summed
  std::uint64_t late_ticks = 0;  // wake-ups with at least one missed period
  Dist jitter{};
  Dist step{};
  Dist sim{};                    // the simulator's step (outside App::step, same thread)
  std::uint64_t plan_steps = 0;  // steps that ran a planner slice
  double plan_step_max_us = 0.0;
  std::uint64_t replans = 0;
  std::uint64_t routes = 0;
  std::uint64_t minor_faults = 0;  // page faults during the loop (getrusage)
  std::uint64_t major_faults = 0;
  bool ok = false;
};

std::uint64_t mono_ns() noexcept {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000ULL + static_cast<std::uint64_t>(ts.tv_nsec);
}

class MonotonicClock final : public hal::Clock {
 public:
  [[nodiscard]] std::uint64_t now_ns() const noexcept override { return mono_ns(); }
};

Dist summarize(std::vector<std::uint64_t>& v) {
  Dist d;
  d.n = v.size();
  if (v.empty()) {
    return d;
  }
  std::sort(v.begin(), v.end());
  const auto q = [&](double p) {
    // Nearest rank: the smallest value with at least p of the samples at or below it.
    const auto rank = static_cast<std::size_t>(p * static_cast<double>(v.size()) + 0.999999);
    return static_cast<double>(v[std::min(v.size(), std::max<std::size_t>(rank, 1U)) - 1U]);
  };
  d.p50 = q(0.50);
  d.p99 = q(0.99);
  d.p999 = q(0.999);
  d.max = static_cast<double>(v.back());
  double sum = 0.0;
  for (std::uint64_t x : v) {
    sum += static_cast<double>(x);
  }
  d.mean = sum / static_cast<double>(v.size());
  return d;
}

// Records one sample per period into storage reserved before the loop
// starts (and locked with it under mlockall): nothing allocates in the loop.
class Recorder final : public firmware::linux_process::LoopObserver {
 public:
  // `sim` null: the control run (nothing simulated).
  Recorder(sim_bus::Simulation* sim, const firmware::App& app, std::size_t capacity) : sim_(sim), app_(app) {
    jitter_.reserve(capacity);
    step_.reserve(capacity);
    sim_ns_.reserve(capacity);
    plan_step_.reserve(capacity);
    // Touch the storage now, so the first periods do not fault it in.
    jitter_.assign(capacity, 0);
    step_.assign(capacity, 0);
    sim_ns_.assign(capacity, 0);
    plan_step_.assign(capacity, 0);
    jitter_.clear();
    step_.clear();
    sim_ns_.clear();
    plan_step_.clear();
  }

  void on_timer(std::uint64_t deadline_ns, std::uint64_t wake_ns, std::uint64_t expirations) noexcept override {
    if (jitter_.size() < jitter_.capacity()) {
      jitter_.push_back(wake_ns >= deadline_ns ? wake_ns - deadline_ns : 0U);
    }
    missed_ += expirations - 1U;
    late_ += expirations > 1U ? 1U : 0U;
  }
  void before_step(std::uint64_t flight_now_ns) noexcept override {
    if (sim_ != nullptr) {
      const std::uint64_t t0 = mono_ns();
      sim_->step(flight_now_ns);
      if (sim_ns_.size() < sim_ns_.capacity()) {
        sim_ns_.push_back(mono_ns() - t0);
      }
    }
    plan_steps_before_ = app_.counters().plan_steps;
  }
  void after_step(std::uint64_t start_ns, std::uint64_t end_ns) noexcept override {
    const std::uint64_t d = end_ns - start_ns;
    if (step_.size() < step_.capacity()) {
      step_.push_back(d);
    }
    if (app_.counters().plan_steps != plan_steps_before_ && plan_step_.size() < plan_step_.capacity()) {
      plan_step_.push_back(d);
    }
  }

  std::vector<std::uint64_t> jitter_, step_, sim_ns_, plan_step_;
  std::uint64_t missed_ = 0;
  std::uint64_t late_ = 0;

 private:
  sim_bus::Simulation* sim_;
  const firmware::App& app_;
  std::uint64_t plan_steps_before_ = 0;
};

// The App and the simulator are large: static storage, as in uav-planner.
firmware::App g_app;

Result run_one(const Options& o, const Config& c, int load) {
  Result r;
  std::snprintf(r.config, sizeof r.config, "%s", c.name);
  r.load = load;
  r.rate_hz = o.rate_hz;
  r.duration_s = o.duration_s;

  firmware::AppConfig cfg = firmware::setup::load_app_config(o.profile, o.scenario);
  const perf_model::Profile profile = uavcfg::load_profile(o.profile);
  const uavcfg::Scenario scenario = uavcfg::load_scenario(o.scenario);
  sim_bus::SimConfig sc;
  sim_bus_config::apply_profile(profile, sc);
  sim_bus_config::apply_scenario(scenario, sc);

  const MonotonicClock clock;
  sim_bus::VirtualBus bus(clock, "vcan0");
  sim_bus::PortOptions po;
  po.rx_capacity = 1024;  // a socket receive buffer of ~16 KiB
  sim_bus::VirtualPort& app_port = bus.attach("planner", po);
  sim_bus::PortOptions so;
  so.rx_capacity = 8192;
  sim_bus::VirtualPort& sim_port = bus.attach("sim", so);
  sim_bus::Simulation sim(sc, sim_port);

  // Errors only: the loop's overrun warnings would flood the table (the
  // missed periods are counted).
  firmware::linux_process::FdLogSink sink(STDERR_FILENO, firmware::LogLevel::kError);
  std::array<hal::CanPort*, 1> ports{&app_port};
  if (!c.control && g_app.init(cfg, ports, &sink) != firmware::InitStatus::kOk) {
    std::fprintf(stderr, "bench_firmware_loop: application init failed\n");
    return r;
  }
  const auto periods = static_cast<std::size_t>(o.duration_s * o.rate_hz) + 16U;
  Recorder rec(c.control ? nullptr : &sim, g_app, periods);

  LoopOptions lo;
  lo.program = "bench_firmware_loop";
  lo.rate_hz = o.rate_hz;
  lo.mlock = c.mlock;
  if (c.fifo) {
    lo.fifo_prio = o.fifo_prio;
  }
  lo.duration_s = o.duration_s;
  FlightLoop loop(g_app, app_port, clock, lo, sink);
  if (!loop.start()) {
    std::fprintf(stderr, "bench_firmware_loop: %s\n", loop.error().c_str());
    return r;
  }
  rusage ru0{};
  ::getrusage(RUSAGE_SELF, &ru0);
  const bool ran = loop.run(&rec);
  rusage ru1{};
  ::getrusage(RUSAGE_SELF, &ru1);
  loop.close();

  if (const char* dump = std::getenv("BENCH_FIRMWARE_LOOP_DUMP")) {
    // Per-period samples (jitter, step, simulator), for a closer look.
    if (FILE* f = std::fopen(dump, "w")) {
      for (std::size_t i = 0; i < rec.jitter_.size(); ++i) {
        std::fprintf(f, "%zu %llu %llu %llu\n", i, static_cast<unsigned long long>(rec.jitter_[i]),
                     static_cast<unsigned long long>(i < rec.step_.size() ? rec.step_[i] : 0U),
                     static_cast<unsigned long long>(i < rec.sim_ns_.size() ? rec.sim_ns_[i] : 0U));
      }
      std::fclose(f);
    }
  }
  r.ticks = loop.stats().ticks;
  r.missed = rec.missed_;
  r.late_ticks = rec.late_;
  r.minor_faults = static_cast<std::uint64_t>(ru1.ru_minflt - ru0.ru_minflt);
  r.major_faults = static_cast<std::uint64_t>(ru1.ru_majflt - ru0.ru_majflt);
  r.jitter = summarize(rec.jitter_);
  r.step = summarize(rec.step_);
  r.sim = summarize(rec.sim_ns_);
  const Dist plan = summarize(rec.plan_step_);
  r.plan_steps = plan.n;
  r.plan_step_max_us = plan.max / 1000.0;
  r.replans = g_app.counters().replans_started;
  r.routes = g_app.counters().routes_activated;
  r.ok = ran && r.ticks > 0;
  return r;
}

void print_header() {
  std::printf(
      "| config | load | periods | missed | jitter p50 | p99 | p99.9 | max | step p50 | p99 | p99.9 | max | "
      "plan steps (max) | faults |\n"
      "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n");
}

void print_row(const Result& r) {
  const auto us = [](double ns) { return ns / 1000.0; };
  std::printf(
      "| %s | %s | %llu | %llu | %.0f us | %.0f us | %.0f us | %.0f us | %.0f us | %.0f us | %.0f us | %.0f us | "
      "%llu (%.0f us) | %llu |\n",
      r.config, r.load > 0 ? (std::to_string(r.load) + " x yes").c_str() : "idle",
      static_cast<unsigned long long>(r.ticks), static_cast<unsigned long long>(r.missed), us(r.jitter.p50),
      us(r.jitter.p99), us(r.jitter.p999), us(r.jitter.max), us(r.step.p50), us(r.step.p99), us(r.step.p999),
      us(r.step.max), static_cast<unsigned long long>(r.plan_steps), r.plan_step_max_us,
      static_cast<unsigned long long>(r.minor_faults + r.major_faults));
  std::fflush(stdout);
}

void print_detail(const Result& r) {
  std::fprintf(stderr,
               "%s load %d: %llu periods at %.0f Hz, %llu missed (%llu late wake-ups), simulator step p50 %.0f us "
               "max %.0f us, %llu replans, %llu routes, page faults %llu minor %llu major\n",
               r.config, r.load, static_cast<unsigned long long>(r.ticks), r.rate_hz,
               static_cast<unsigned long long>(r.missed), static_cast<unsigned long long>(r.late_ticks),
               r.sim.p50 / 1000.0, r.sim.max / 1000.0, static_cast<unsigned long long>(r.replans),
               static_cast<unsigned long long>(r.routes), static_cast<unsigned long long>(r.minor_faults),
               static_cast<unsigned long long>(r.major_faults));
}

// Background load: n x `yes > /dev/null`, by their pids.
std::vector<pid_t> start_load(int n) {
  std::vector<pid_t> pids;
  for (int i = 0; i < n; ++i) {
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    char arg0[] = "yes";
    char* argv[] = {arg0, nullptr};
    pid_t pid = 0;
    if (posix_spawnp(&pid, "yes", &fa, nullptr, argv, environ) == 0) {
      pids.push_back(pid);
    } else {
      std::fprintf(stderr, "bench_firmware_loop: cannot start yes: %s\n", std::strerror(errno));
    }
    posix_spawn_file_actions_destroy(&fa);
  }
  return pids;
}

void stop_load(const std::vector<pid_t>& pids) {
  for (pid_t p : pids) {
    ::kill(p, SIGTERM);
  }
  for (pid_t p : pids) {
    int st = 0;
    ::waitpid(p, &st, 0);
  }
}

// One configuration in a child process (scheduler policy and memory lock are
// per process and cannot be cleanly undone); its result comes back through a pipe.
bool run_in_child(const Options& o, const Config& c, int load, Result& out) {
  int fds[2];
  if (::pipe(fds) != 0) {
    return false;
  }
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    return false;
  }
  if (pid == 0) {
    ::close(fds[0]);
    Result r;
    try {
      r = run_one(o, c, load);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_firmware_loop: %s\n", e.what());
    }
    const ssize_t w = ::write(fds[1], &r, sizeof r);
    ::_exit(w == static_cast<ssize_t>(sizeof r) && r.ok ? 0 : 1);
  }
  ::close(fds[1]);
  const ssize_t n = ::read(fds[0], &out, sizeof out);
  ::close(fds[0]);
  int st = 0;
  ::waitpid(pid, &st, 0);
  return n == static_cast<ssize_t>(sizeof out) && WIFEXITED(st) && WEXITSTATUS(st) == 0;
}

int usage(const char* msg) {
  std::fprintf(stderr,
               "bench_firmware_loop: %s\nusage: bench_firmware_loop [--rate-hz HZ] [--duration-s S] [--fifo-prio P] "
               "[--load N] [--config other|other-mlock|fifo|fifo-mlock|control] [--all] [--profile F] [--scenario F]\n",
               msg);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--help") {
      std::printf("see the comment at the top of bench/firmware_loop.cpp and docs/timing.md\n");
      return 0;
    } else if (a == "--all") {
      o.all = true;
    } else if (has_value && a == "--rate-hz") {
      o.rate_hz = std::atof(argv[++i]);
    } else if (has_value && a == "--duration-s") {
      o.duration_s = std::atof(argv[++i]);
    } else if (has_value && a == "--fifo-prio") {
      o.fifo_prio = std::atoi(argv[++i]);
    } else if (has_value && a == "--load") {
      o.load = std::atoi(argv[++i]);
      o.all_load = o.load;
    } else if (has_value && a == "--config") {
      o.config = argv[++i];
    } else if (has_value && a == "--profile") {
      o.profile = argv[++i];
    } else if (has_value && a == "--scenario") {
      o.scenario = argv[++i];
    } else {
      return usage(("unknown or incomplete argument '" + a + "'").c_str());
    }
  }
  if (!(o.rate_hz >= 1.0 && o.rate_hz <= 1000.0) || !(o.duration_s > 0.0 && o.duration_s <= 3600.0) ||
      o.fifo_prio < 1 || o.fifo_prio > 99 || o.load < 0 || o.load > 16) {
    return usage("rate 1..1000 Hz, duration 0..3600 s, priority 1..99, load 0..16");
  }
  std::printf("# firmware loop: %.0f Hz, %.0f s per configuration, SCHED_FIFO priority %d, %ld CPUs\n", o.rate_hz,
              o.duration_s, o.fifo_prio, ::sysconf(_SC_NPROCESSORS_ONLN));
  print_header();
  bool all_ok = true;
  if (o.all) {
    for (const int load : {0, o.all_load}) {
      const std::vector<pid_t> pids = start_load(load);
      for (const Config& c : kConfigs) {
        Result r;
        if (run_in_child(o, c, load, r)) {
          print_row(r);
          print_detail(r);
        } else {
          std::fprintf(stderr, "bench_firmware_loop: configuration %s (load %d) failed\n", c.name, load);
          all_ok = false;
        }
      }
      stop_load(pids);
    }
    return all_ok ? 0 : 1;
  }
  const Config* chosen = nullptr;
  for (const Config& c : kConfigs) {
    if (o.config == c.name) {
      chosen = &c;
    }
  }
  if (chosen == nullptr) {
    return usage(("unknown configuration '" + o.config + "'").c_str());
  }
  const std::vector<pid_t> pids = start_load(o.load);
  Result r;
  const bool ok = run_in_child(o, *chosen, o.load, r);
  stop_load(pids);
  if (!ok) {
    std::fprintf(stderr, "bench_firmware_loop: configuration %s failed\n", chosen->name);
    return 1;
  }
  print_row(r);
  print_detail(r);
  return 0;
}
