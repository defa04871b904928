// uav-sim --can IFACE: the simulator alone on a real SocketCAN interface,
// against uav-planner in its own process. The Simulation steps whenever
// something is due (Simulation::next_wakeup_ns) or the socket has frames;
// between events the process sleeps in ppoll() on the CAN socket and a
// signalfd (SIGINT/SIGTERM end the run with a summary). With --time-scale X
// the flight clock runs X times faster than CLOCK_MONOTONIC (the planner must
// be given the same X), for time-scaled runs on a slow emulated machine.
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/signalfd.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <iostream>
#include <string>

#include "export/format.hpp"
#include "uav_sim.hpp"

#ifdef UAV_SIM_HAVE_SOCKETCAN
#include "firmware_linux/can_open_error.hpp"
#include "hal/linux/monotonic_clock.hpp"
#include "hal/linux/socketcan_port.hpp"
#include "sim_bus/candump_log.hpp"
#include "sim_bus/simulation.hpp"
#endif

namespace uav_sim {

#ifndef UAV_SIM_HAVE_SOCKETCAN
int run_can(const Options&, const sim_runner::Mission&, uavcli::OutputFiles&) {
  std::cerr << "uav-sim: error: --can needs the SocketCAN backend (hal_linux), not built on this platform\n";
  return 2;
}
#else

namespace {

class ScaledClock final : public hal::Clock {
 public:
  ScaledClock(const hal::Clock& base, double scale) noexcept : base_(base), scale_(scale), t0_ns_(base.now_ns()) {}
  [[nodiscard]] std::uint64_t now_ns() const noexcept override {
    const std::uint64_t t = base_.now_ns();
    if (scale_ == 1.0) {
      return t;
    }
    const std::uint64_t dt = t >= t0_ns_ ? t - t0_ns_ : 0U;
    return t0_ns_ + static_cast<std::uint64_t>(static_cast<double>(dt) * scale_);
  }

 private:
  const hal::Clock& base_;
  double scale_;
  std::uint64_t t0_ns_;
};

}  // namespace

int run_can(const Options& o, const sim_runner::Mission& mission, uavcli::OutputFiles& files) {
  for (const sim_bus::FaultSpec& f : mission.faults.faults) {
    if (f.type == sim_bus::FaultType::kTxBusy) {
      std::cerr << "uav-sim: error: " << mission.faults.source << ": " << f.label
                << ": tx_busy refuses the planner's own frames, which only the lockstep mode can do\n";
      return 2;
    }
  }
  const hal::socketcan::MonotonicClock mono;
  const ScaledClock clock(mono, o.time_scale);
  hal::socketcan::SocketCanPort port(hal::socketcan::linux_syscalls(), &clock);
  hal::socketcan::SocketCanConfig sc;
  sc.interface = o.iface.c_str();
  sc.native_base = mission.app.telemetry.native.base_id;
  sc.allow_error_frame_tx = true;  // error_frames / bus_off faults on a real vcan
  const hal::socketcan::OpenStatus os = port.open(sc);
  if (os != hal::socketcan::OpenStatus::kOk) {
    std::cerr << "uav-sim: error: " << firmware::linux_process::can_open_error(os, port, o.iface) << "\n";
    return 2;
  }

  sim_bus::CandumpLogWriter log;
  if (o.log) {
    log.open(files.temp_path(*o.log), o.iface);  // LogError -> 2 (in main)
  }
  sim_runner::RouteCollector collector(mission.app.telemetry.native.base_id);
  sim_runner::FlightRecorder recorder(1.0);
  sim_runner::TapPort tap(port, clock);
  if (log.is_open()) {
    (void)tap.add_tap(log);
  }
  (void)tap.add_tap(collector);
  sim_bus::SimConfig cfg = mission.sim;
  cfg.publish.id_base = mission.app.telemetry.native.base_id;
  sim_bus::Simulation sim(cfg, tap);
  sim.set_fault_schedule(mission.faults, nullptr);  // bus_off -> BUSOFF/RESTARTED error frames

  if (o.fifo_prio) {
    sched_param sp{};
    sp.sched_priority = *o.fifo_prio;
    if (::sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
      std::cerr << "uav-sim: error: SCHED_FIFO " << *o.fifo_prio << " failed: " << std::strerror(errno)
                << " (needs CAP_SYS_NICE or RLIMIT_RTPRIO)\n";
      return 1;
    }
  }
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  if (::sigprocmask(SIG_BLOCK, &set, nullptr) != 0) {
    std::cerr << "uav-sim: error: sigprocmask: " << std::strerror(errno) << "\n";
    return 1;
  }
  const int sfd = ::signalfd(-1, &set, SFD_NONBLOCK | SFD_CLOEXEC);
  if (sfd < 0) {
    std::cerr << "uav-sim: error: signalfd: " << std::strerror(errno) << "\n";
    return 1;
  }
  const std::uint64_t wall0 = mono.now_ns();
  const std::uint64_t t0 = clock.now_ns();
  const auto end_ns = static_cast<std::uint64_t>(std::llround(o.duration_s * 1e9));
  const auto after_goal_ns = static_cast<std::uint64_t>(std::llround(o.after_goal_s * 1e9));
  std::uint64_t goal_stop = UINT64_MAX;
  std::string stop = "duration reached";
  int signo = 0;
  std::uint64_t poll_errors = 0;
  for (;;) {
    const std::uint64_t now = clock.now_ns();
    sim.step(now);
    collector.poll(now);
    recorder.observe(sim);
    const sim_bus::Summary& s = sim.summary();
    const std::uint64_t mission_ns = now - t0;
    if (s.terrain_impact) {
      stop = "terrain impact";
      break;
    }
    if (s.goal_reached && goal_stop == UINT64_MAX) {
      goal_stop = mission_ns + after_goal_ns;
    }
    if (mission_ns >= goal_stop) {
      stop = "goal reached";
      break;
    }
    if (mission_ns >= end_ns) {
      break;
    }
    // Sleep until the next due event (in real time) or a frame / signal.
    std::uint64_t next = sim.next_wakeup_ns();
    next = std::min(next, t0 + std::min(end_ns, goal_stop));
    const std::uint64_t now2 = clock.now_ns();
    const double wait_flight_ns = next > now2 ? static_cast<double>(next - now2) : 0.0;
    const auto wait_ns = static_cast<std::uint64_t>(std::ceil(wait_flight_ns / o.time_scale));
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(wait_ns / 1'000'000'000ULL);
    ts.tv_nsec = static_cast<long>(wait_ns % 1'000'000'000ULL);
    pollfd fds[2] = {{port.readiness_fd(), POLLIN, 0}, {sfd, POLLIN, 0}};
    const int n = ::ppoll(fds, 2, &ts, nullptr);
    if (n < 0 && errno != EINTR) {
      if (++poll_errors > 100) {
        std::cerr << "uav-sim: error: ppoll: " << std::strerror(errno) << "\n";
        stop = "poll failure";
        break;
      }
    }
    if (n > 0 && (fds[1].revents & POLLIN) != 0) {
      signalfd_siginfo si{};
      if (::read(sfd, &si, sizeof si) == static_cast<ssize_t>(sizeof si)) {
        signo = static_cast<int>(si.ssi_signo);
        stop = signo == SIGINT ? "SIGINT" : "SIGTERM";
        sim.step(clock.now_ns());
        break;
      }
    }
  }
  const double wall_s = static_cast<double>(mono.now_ns() - wall0) * 1e-9;
  recorder.finish(sim);
  log.close();
  ::close(sfd);
  port.close();

  sim_runner::ReportInputs in;
  in.mission = &mission;
  in.summary = &sim.summary();
  in.recorder = &recorder;
  in.routes = &collector;
  in.mode = "can " + o.iface + (o.time_scale != 1.0 ? " (time scale " + uavexport::fixed(o.time_scale, 2) + ")" : "");
  in.stop = stop;
  in.wall_time_s = wall_s;
  const sim_runner::MissionReport r = sim_runner::build_report(in);
  const int w = write_outputs(o, r, mission, recorder, files);
  if (w != 0) {
    return w;
  }
  if (stop == "poll failure") {
    return 1;
  }
  return r.passed ? 0 : 1;
}

#endif

}  // namespace uav_sim
