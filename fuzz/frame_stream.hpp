#pragma once
// The byte format the telemetry and App::step fuzz targets read: a sequence
// of records, each
//   ctl   1 byte   bit 0: port (telemetry: 0 flight bus, 1 engine bus)
//                  bit 1: evaluate after this frame (update() / step())
//                  bits 2..7: time advance before the frame, in 5 ms units
//   id    4 bytes  hal::CanFrame::id, little-endian (EFF/RTR/ERR flags included)
//   len   1 byte   hal::CanFrame::len as given (values above 8 are kept: the
//                  receivers must reject them)
//   data  min(len, 8) bytes
// A truncated record ends the stream. fuzz/make_corpus.py writes the seeds in
// this format from simulator bus logs and the published vectors.
#include <cstddef>
#include <cstdint>

#include "hal/can_frame.hpp"

namespace uavfuzz {

struct FrameRecord {
  std::uint8_t port = 0;
  bool evaluate = false;
  std::uint64_t advance_ns = 0;
  hal::CanFrame frame{};
};

class FrameStream {
 public:
  FrameStream(const std::uint8_t* data, std::size_t size) noexcept : data_(data), size_(size) {}

  bool next(FrameRecord& r) noexcept {
    if (size_ - at_ < 6U) {
      return false;
    }
    const std::uint8_t ctl = data_[at_];
    std::uint32_t id = 0;
    for (std::size_t i = 0; i < 4U; ++i) {
      id |= static_cast<std::uint32_t>(data_[at_ + 1U + i]) << (8U * i);
    }
    const std::uint8_t len = data_[at_ + 5U];
    const std::size_t n = len < 8U ? len : 8U;
    if (size_ - at_ - 6U < n) {
      return false;
    }
    r = FrameRecord{};
    r.port = static_cast<std::uint8_t>(ctl & 1U);
    r.evaluate = (ctl & 2U) != 0U;
    r.advance_ns = static_cast<std::uint64_t>(ctl >> 2U) * 5'000'000ULL;
    r.frame.id = id;
    r.frame.len = len;
    for (std::size_t i = 0; i < n; ++i) {
      r.frame.data[i] = data_[at_ + 6U + i];
    }
    at_ += 6U + n;
    return true;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

// A failed invariant: abort so libFuzzer records the input as a crash.
[[noreturn]] inline void invariant_failed() noexcept { __builtin_trap(); }
#define UAV_FUZZ_CHECK(cond)       \
  do {                             \
    if (!(cond)) {                 \
      ::uavfuzz::invariant_failed(); \
    }                              \
  } while (false)

}  // namespace uavfuzz
