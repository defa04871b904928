// Fuzz target 3: the onboard application, App::step, over frame sequences
// (frame_stream.hpp) on one CAN port, with the shipped configuration (UAV1 on
// the seed scenario, as uav-planner loads it). A record with the evaluate bit
// runs one step at the current time; the stream's time advances are the
// cycle's jitter. Invariants beyond "no crash, no ASan/UBSan report":
//  - every application counter only increases;
//  - the active route, when there is one, has 2..capacity finite waypoints
//    and a finite positive cost;
//  - every frame the application sends is a valid classic CAN frame.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "firmware/app.hpp"
#include "firmware_linux/setup.hpp"
#include "frame_stream.hpp"
#include "hal/can_port.hpp"

namespace {

class FuzzPort final : public hal::CanPort {
 public:
  static constexpr std::size_t kCapacity = 512;  // a socket buffer's worth of frames

  hal::TxStatus send(const hal::CanFrame& f) noexcept override {
    UAV_FUZZ_CHECK(f.len <= hal::kCanMaxDlc);
    UAV_FUZZ_CHECK((f.id & hal::kCanErrFlag) == 0U);
    ++counters_.tx_frames;
    return hal::TxStatus::kOk;
  }
  hal::RxStatus receive(hal::CanFrame& out) noexcept override {
    if (head_ == tail_) {
      return hal::RxStatus::kEmpty;
    }
    out = queue_[head_ % kCapacity];
    ++head_;
    ++counters_.rx_frames;
    return hal::RxStatus::kFrame;
  }
  [[nodiscard]] const hal::PortCounters& counters() const noexcept override { return counters_; }
  [[nodiscard]] hal::BusState bus_state() const noexcept override { return hal::BusState::kErrorActive; }
  void note_tx_dropped() noexcept override { ++counters_.tx_dropped; }

  void push(const hal::CanFrame& f, std::uint64_t now_ns) noexcept {
    if (tail_ - head_ >= kCapacity) {
      ++counters_.rx_overflow;
      return;
    }
    queue_[tail_ % kCapacity] = f;
    queue_[tail_ % kCapacity].timestamp_ns = now_ns;
    ++tail_;
  }
  void reset() noexcept {
    head_ = tail_ = 0;
    counters_ = {};
  }

 private:
  std::array<hal::CanFrame, kCapacity> queue_{};
  std::size_t head_ = 0;
  std::size_t tail_ = 0;
  hal::PortCounters counters_{};
};

constexpr std::size_t kCounterWords = sizeof(firmware::AppCounters) / sizeof(std::uint64_t);
static_assert(sizeof(firmware::AppCounters) == kCounterWords * sizeof(std::uint64_t), "AppCounters: counters only");

std::array<std::uint64_t, kCounterWords> words(const firmware::AppCounters& c) {
  std::array<std::uint64_t, kCounterWords> w{};
  std::memcpy(w.data(), &c, sizeof c);
  return w;
}

firmware::App g_app;  // large: static storage, initialised per input
FuzzPort g_port;

void check(const firmware::App& app, std::array<std::uint64_t, kCounterWords>& last) {
  const auto now = words(app.counters());
  for (std::size_t i = 0; i < kCounterWords; ++i) {
    UAV_FUZZ_CHECK(now[i] >= last[i]);
  }
  last = now;
  const firmware::ActiveRoute& r = app.active_route();
  if (r.valid) {
    UAV_FUZZ_CHECK(r.route.count >= 2U && r.route.count <= r.route.points.size());
    for (std::size_t i = 0; i < r.route.count; ++i) {
      UAV_FUZZ_CHECK(std::isfinite(r.route.points[i].x()) && std::isfinite(r.route.points[i].y()) &&
                     std::isfinite(r.route.points[i].z()));
    }
    UAV_FUZZ_CHECK(std::isfinite(r.cost_m) && r.cost_m > 0.0);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const firmware::AppConfig cfg = firmware::setup::load_app_config(
      UAV_FUZZ_SOURCE_DIR "/profiles/uav1.toml", UAV_FUZZ_SOURCE_DIR "/scenarios/paper-uav1.toml");
  g_port.reset();
  std::array<hal::CanPort*, 1> ports{&g_port};
  UAV_FUZZ_CHECK(g_app.init(cfg, ports, nullptr) == firmware::InitStatus::kOk);
  std::uint64_t now = 10'000'000'000ULL;
  auto last = words(g_app.counters());
  uavfuzz::FrameStream in(data, size);
  uavfuzz::FrameRecord r;
  for (std::size_t n = 0; n < 2048U && in.next(r); ++n) {
    now += r.advance_ns;
    g_port.push(r.frame, now);
    if (r.evaluate) {
      (void)g_app.step(now);
      check(g_app, last);
    }
  }
  // A few quiet cycles at 20 Hz: whatever planning the frames started goes on.
  for (int i = 0; i < 8; ++i) {
    now += 50'000'000ULL;
    (void)g_app.step(now);
    check(g_app, last);
  }
  return 0;
}
