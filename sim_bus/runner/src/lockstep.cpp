#include "sim_runner/lockstep.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "hal/protocol/native_table.hpp"

namespace sim_runner {

namespace {
constexpr std::uint64_t kNsPerS = 1'000'000'000ULL;
constexpr std::uint64_t kMinAdvanceNs = 1'000'000;  // guard against a wake-up that does not move time

std::uint64_t to_ns(double s) { return static_cast<std::uint64_t>(std::llround(s * 1e9)); }

sim_bus::PortOptions port_options() {
  sim_bus::PortOptions o;
  o.rx_capacity = 1024;
  return o;
}
}  // namespace

sim_bus::RxFilter native_block_rx_filter(std::uint16_t base) noexcept {
  return sim_bus::RxFilter{base, hal::kCanEffFlag | hal::kCanRtrFlag |
                                     (hal::kCanSffMask & ~(static_cast<std::uint32_t>(hal::proto::kIdBlockSize) - 1U))};
}

const char* to_string(StopReason r) noexcept {
  switch (r) {
    case StopReason::kRunning: return "running";
    case StopReason::kGoalReached: return "goal reached";
    case StopReason::kDuration: return "duration reached";
    case StopReason::kTerrainImpact: return "terrain impact";
    case StopReason::kGlideEnded: return "glide ended";
  }
  return "unknown";
}

LockstepRunner::LockstepRunner(const Mission& mission, const LockstepOptions& options)
    : mission_(mission),
      opt_(options),
      bus_(clock_, "vcan0"),
      collector_(mission.app.telemetry.native.base_id),
      recorder_(options.sample_period_s) {
  if (!(opt_.rate_hz >= 1.0 && opt_.rate_hz <= 1000.0)) {
    throw std::invalid_argument("lockstep: rate_hz must be 1..1000");
  }
  if (!(opt_.duration_s > 0.0 && opt_.duration_s <= 1e6)) {
    throw std::invalid_argument("lockstep: duration_s must be in (0, 1e6]");
  }
  if (!(opt_.after_goal_s >= 0.0 && opt_.after_goal_s <= 1e4)) {
    throw std::invalid_argument("lockstep: after_goal_s must be in [0, 1e4]");
  }
  period_ns_ = static_cast<std::uint64_t>(std::llround(1e9 / opt_.rate_hz));
  end_ns_ = to_ns(opt_.duration_s);

  sim_port_ = &bus_.attach("sim", port_options());
  planner_port_ = &bus_.attach("planner", port_options());
  const std::array<sim_bus::RxFilter, 1> filter{native_block_rx_filter(mission_.app.telemetry.native.base_id)};
  if (planner_port_->set_filters(filter) != sim_bus::BusStatus::kOk) {
    throw std::invalid_argument("lockstep: cannot install the native block filter");
  }
  mission_.sim.publish.id_base = mission_.app.telemetry.native.base_id;

  if (!opt_.log_path.empty()) {
    log_.open(opt_.log_path, bus_.iface());
  } else if (opt_.log_capture != nullptr) {
    log_.capture(opt_.log_capture, bus_.iface());
  }
  if (log_.is_open()) {
    (void)bus_.add_tap(log_);
  }
  (void)bus_.add_tap(collector_);

  sim_ = std::make_unique<sim_bus::Simulation>(mission_.sim, *sim_port_);
  sim_->set_fault_schedule(mission_.faults, planner_port_);

  firmware::AppConfig app_cfg = mission_.app;
  if (opt_.plan_ops_per_step != 0U) {
    app_cfg.plan_ops_per_step = opt_.plan_ops_per_step;
  }
  if (!opt_.app_log_path.empty()) {
    app_log_ = std::make_unique<AppLogFile>(opt_.app_log_path, opt_.app_log_level);
  }
  app_ = std::make_unique<firmware::App>();
  std::array<hal::CanPort*, 1> ports{planner_port_};
  const firmware::InitStatus st = app_->init(app_cfg, ports, app_log_.get());
  if (st != firmware::InitStatus::kOk) {
    throw std::invalid_argument(std::string("lockstep: the onboard application refuses the mission: ") +
                                firmware::to_string(st));
  }
}

LockstepRunner::~LockstepRunner() { log_.close(); }

AppLogFile::AppLogFile(const std::string& path, firmware::LogLevel level)
    : fd_(::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644)), sink_(fd_, level, "") {
  if (fd_ < 0) {
    throw std::invalid_argument("cannot write the application log " + path);
  }
}

AppLogFile::~AppLogFile() { (void)close(); }

bool AppLogFile::close() noexcept {
  if (fd_ < 0) {
    return sink_.write_errors() == 0U;
  }
  const bool closed = ::close(fd_) == 0;
  fd_ = -1;
  return closed && sink_.write_errors() == 0U;
}

double LockstepRunner::mission_time_s() const noexcept { return static_cast<double>(clock_.now_ns()) * 1e-9; }

void LockstepRunner::check_stop() noexcept {
  const std::uint64_t t = clock_.now_ns();
  const sim_bus::Summary& s = sim_->summary();
  if (opt_.stop_at_glide_end && s.glide.ended && s.glide.gate_crossed) {
    stop_ = StopReason::kGlideEnded;
    return;
  }
  if (opt_.stop_at_impact && s.terrain_impact) {
    stop_ = StopReason::kTerrainImpact;
    return;
  }
  if (opt_.stop_at_goal && s.goal_reached && goal_stop_ns_ == UINT64_MAX) {
    goal_stop_ns_ = t + to_ns(opt_.after_goal_s);
  }
  if (t >= goal_stop_ns_) {
    stop_ = StopReason::kGoalReached;
    return;
  }
  if (t >= end_ns_) {
    stop_ = StopReason::kDuration;
  }
}

bool LockstepRunner::step() {
  if (stop_ != StopReason::kRunning) {
    return false;
  }
  const std::uint64_t t = clock_.now_ns();
  sim_->step(t);
  ++sim_steps_;
  if (t >= next_app_ns_) {
    (void)app_->step(t);
    ++app_steps_;
    next_app_ns_ += period_ns_;
  }
  collector_.poll(t);
  recorder_.observe(*sim_);
  check_stop();
  if (stop_ != StopReason::kRunning) {
    recorder_.finish(*sim_);
    log_.flush();
    return false;
  }
  std::uint64_t next = std::min(sim_->next_wakeup_ns(), next_app_ns_);
  next = std::min(next, std::max(end_ns_, t + 1U));
  if (goal_stop_ns_ != UINT64_MAX) {
    next = std::min(next, std::max(goal_stop_ns_, t + 1U));
  }
  if (next <= t) {
    next = t + kMinAdvanceNs;
  }
  clock_.set_ns(next);
  return true;
}

bool LockstepRunner::run_until(double t_s) {
  const std::uint64_t until = to_ns(t_s);
  while (stop_ == StopReason::kRunning && clock_.now_ns() <= until) {
    if (!step()) {
      break;
    }
  }
  return stop_ == StopReason::kRunning;
}

StopReason LockstepRunner::run() {
  while (step()) {
  }
  return stop_;
}

}  // namespace sim_runner
