#pragma once
// Every capacity and bound of hal in one place (CONTRIBUTING: one config
// header per component). Headers alias these under their own names.
#include <cstddef>
#include <cstdint>

namespace hal::config {

// Route transfer: the wire format's maximum (NumWaypoints is an 8-bit field,
// 1..255). Not an onboard capacity: the application holds at most
// firmware::kMaxRouteWaypoints (its planner's route), checked there.
inline constexpr std::size_t kMaxWireRouteWaypoints = 255U;
// Signals per message: DecodeInfo/EncodeInfo masks are 32 bits wide.
inline constexpr std::size_t kMaxSignalsPerMessage = 32U;
// SocketCAN: extra receive filters per socket beyond the native block
// (kernel limit CAN_RAW_FILTER_MAX is 512; we need DroneCAN/J1939 only).
inline constexpr std::size_t kMaxExtraRxFilters = 8U;
// SocketCAN: skipped reads (invalid size, EINTR) tolerated inside one receive().
inline constexpr std::uint16_t kDefaultMaxReadsPerReceive = 32U;
// Linux interface names: IFNAMSIZ - 1.
inline constexpr std::size_t kMaxInterfaceName = 15U;

static_assert(kMaxWireRouteWaypoints >= 1U && kMaxWireRouteWaypoints <= 255U, "NumWaypoints is 8 bits");
static_assert(kMaxSignalsPerMessage <= 32U, "per-signal masks are uint32_t");
static_assert(kMaxExtraRxFilters + 1U <= 512U, "CAN_RAW_FILTER_MAX");
static_assert(kDefaultMaxReadsPerReceive >= 1U);

}  // namespace hal::config
