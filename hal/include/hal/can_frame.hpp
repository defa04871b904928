#pragma once
// Classic CAN frame as seen by every component. The identifier uses the
// SocketCAN convention (flags in the top three bits) so frames pass between
// the SocketCAN backend, the in-process bus and log files without translation.
#include <array>
#include <cstdint>

namespace hal {

inline constexpr std::uint32_t kCanEffFlag = 0x80000000U;  // 29-bit identifier
inline constexpr std::uint32_t kCanRtrFlag = 0x40000000U;  // remote request
inline constexpr std::uint32_t kCanErrFlag = 0x20000000U;  // error frame (class in id bits)
inline constexpr std::uint32_t kCanSffMask = 0x000007FFU;
inline constexpr std::uint32_t kCanEffMask = 0x1FFFFFFFU;
inline constexpr std::uint8_t kCanMaxDlc = 8U;

// Error classes carried in the id of an error frame (linux/can/error.h values).
inline constexpr std::uint32_t kCanErrTxTimeout = 0x001U;
inline constexpr std::uint32_t kCanErrLostArb = 0x002U;
inline constexpr std::uint32_t kCanErrCrtl = 0x004U;
inline constexpr std::uint32_t kCanErrProt = 0x008U;
inline constexpr std::uint32_t kCanErrTrx = 0x010U;
inline constexpr std::uint32_t kCanErrAck = 0x020U;
inline constexpr std::uint32_t kCanErrBusOff = 0x040U;
inline constexpr std::uint32_t kCanErrBusError = 0x080U;
inline constexpr std::uint32_t kCanErrRestarted = 0x100U;
inline constexpr std::uint32_t kCanErrCnt = 0x200U;
// Controller status bits in data[1] of a CRTL error frame.
inline constexpr std::uint8_t kCanErrCrtlRxOverflow = 0x01U;
inline constexpr std::uint8_t kCanErrCrtlTxOverflow = 0x02U;
inline constexpr std::uint8_t kCanErrCrtlRxWarning = 0x04U;
inline constexpr std::uint8_t kCanErrCrtlTxWarning = 0x08U;
inline constexpr std::uint8_t kCanErrCrtlRxPassive = 0x10U;
inline constexpr std::uint8_t kCanErrCrtlTxPassive = 0x20U;
inline constexpr std::uint8_t kCanErrCrtlActive = 0x40U;

struct CanFrame {
  std::uint32_t id = 0;      // identifier plus kCan*Flag bits
  std::uint8_t len = 0;      // payload length 0..8
  std::array<std::uint8_t, kCanMaxDlc> data{};
  std::uint64_t timestamp_ns = 0;  // receive time on the port's clock; 0 = unknown

  [[nodiscard]] constexpr bool is_extended() const noexcept { return (id & kCanEffFlag) != 0U; }
  [[nodiscard]] constexpr bool is_remote() const noexcept { return (id & kCanRtrFlag) != 0U; }
  [[nodiscard]] constexpr bool is_error() const noexcept { return (id & kCanErrFlag) != 0U; }
  // Identifier without flag bits (11 or 29 bits).
  [[nodiscard]] constexpr std::uint32_t raw_id() const noexcept {
    return is_extended() ? (id & kCanEffMask) : (id & kCanSffMask);
  }
};

// The 29-bit identifier of an extended data frame, for the protocols that
// read only those (DroneCAN, J1939): Status::kOk with `out` set, or
// Status::kRemoteOrError (RTR or error frame), Status::kNotExtended (11-bit).
// `can_id` has the kCan*Flag bits.
template <typename Status>
[[nodiscard]] constexpr Status extended_data_id(std::uint32_t can_id, std::uint32_t& out) noexcept {
  if ((can_id & (kCanRtrFlag | kCanErrFlag)) != 0U) {
    return Status::kRemoteOrError;
  }
  if ((can_id & kCanEffFlag) == 0U) {
    return Status::kNotExtended;
  }
  out = can_id & kCanEffMask;
  return Status::kOk;
}

// Payload and identifier equality; timestamps are ignored.
[[nodiscard]] constexpr bool same_content(const CanFrame& a, const CanFrame& b) noexcept {
  if (a.id != b.id || a.len != b.len) {
    return false;
  }
  for (std::uint8_t i = 0; i < a.len && i < kCanMaxDlc; ++i) {
    if (a.data[i] != b.data[i]) {
      return false;
    }
  }
  return true;
}

}  // namespace hal
