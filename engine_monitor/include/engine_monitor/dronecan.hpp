#pragma once
// DroneCAN (UAVCAN v0) receive side for the three message types the planner
// uses: uavcan.equipment.ice.reciprocating.Status (1120, multi-frame),
// air_data.StaticPressure (1028) and air_data.StaticTemperature (1029).
//
// Layers, each usable on its own (and tested on its own):
//  - frame id and tail byte parsing, float16, the transfer CRC;
//  - Reassembler: per (data type, source node) transfer reassembly with a
//    fixed number of slots and a fixed buffer, the toggle bit, transfer-id
//    duplicate detection and the 2 s transfer-id timeout;
//  - payload decoders: bytes of one complete transfer -> plain structs.
//
// Wire rules (DroneCAN spec 4.1 transport layer, 3. DSDL; see
// docs/telemetry.md): 29-bit id = priority[28:24] | type id[23:8] |
// service[7]=0 | source node[6:0]; the last data byte is the tail byte
// SOT[7] EOT[6] toggle[5] transfer-id[4:0]; a multi-frame transfer starts
// with CRC-16/CCITT-FALSE (little-endian) computed over the 8-byte
// little-endian data type signature followed by the payload. Scalars are
// bit-packed MSB-first; a field of L bits is its little-endian bytes with the
// last partial byte left-aligned.
//
// No heap, no exceptions; every loop is bounded by a capacity below.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "engine_monitor/telemetry_config.hpp"
#include "hal/can_frame.hpp"

namespace engine_monitor::dronecan {

inline constexpr std::uint16_t kIceStatusTypeId = 1120;
inline constexpr std::uint16_t kStaticPressureTypeId = 1028;
inline constexpr std::uint16_t kStaticTemperatureTypeId = 1029;

// Data type signatures (DSDL normalisation + CRC-64-WE; cross-checked with
// published generated headers, see docs/can-notes.md 3a).
inline constexpr std::uint64_t kIceStatusSignature = 0xD38AA3EE75537EC6ULL;
inline constexpr std::uint64_t kStaticPressureSignature = 0xCDC7C43412BDC89AULL;
inline constexpr std::uint64_t kStaticTemperatureSignature = 0x49272A6477D96271ULL;

// ice.reciprocating.Status: 280 bits of fixed fields, then cylinder_status
// with tail-array optimisation (no length prefix; count = remaining / 10).
inline constexpr std::size_t kIceStatusFixedBytes = 35;
inline constexpr std::size_t kCylinderStatusBytes = 10;
inline constexpr std::size_t kMaxCylinders = 16;
inline constexpr std::size_t kIceStatusMaxBytes = kIceStatusFixedBytes + kMaxCylinders * kCylinderStatusBytes;
static_assert(kDroneCanTransferCapacity >= kIceStatusMaxBytes, "transfer buffer cannot hold a full ICE status");
inline constexpr std::size_t kStaticPressureBytes = 6;
inline constexpr std::size_t kStaticTemperatureBytes = 4;

inline constexpr std::uint64_t kTransferIdTimeoutNs = 2'000'000'000ULL;  // spec: 2 s

// ---------------------------------------------------------------- frame level

struct MessageId {
  std::uint8_t priority = 0;   // 0 = highest
  std::uint16_t type_id = 0;
  std::uint8_t source_node = 0;  // 1..127
};

enum class IdStatus : std::uint8_t {
  kOk,
  kNotExtended,   // 11-bit frame: not DroneCAN
  kRemoteOrError, // RTR or error frame
  kService,       // service (request/response) frame: not used here
  kAnonymous,     // source node 0 (anonymous message): not used here
};

// Parses a message-frame identifier (hal::CanFrame::id with flag bits).
[[nodiscard]] IdStatus parse_message_id(std::uint32_t can_id, MessageId& out) noexcept;

// Builds the identifier of a message frame (with kCanEffFlag); for tests and
// simulators.
[[nodiscard]] constexpr std::uint32_t make_message_id(std::uint8_t priority, std::uint16_t type_id,
                                                      std::uint8_t source_node) noexcept {
  return hal::kCanEffFlag | (static_cast<std::uint32_t>(priority & 0x1FU) << 24U) |
         (static_cast<std::uint32_t>(type_id) << 8U) | (source_node & 0x7FU);
}

struct TailByte {
  bool start_of_transfer = false;
  bool end_of_transfer = false;
  bool toggle = false;
  std::uint8_t transfer_id = 0;  // 0..31
};

[[nodiscard]] constexpr TailByte parse_tail(std::uint8_t b) noexcept {
  return TailByte{(b & 0x80U) != 0U, (b & 0x40U) != 0U, (b & 0x20U) != 0U,
                  static_cast<std::uint8_t>(b & 0x1FU)};
}

[[nodiscard]] constexpr std::uint8_t make_tail(bool sot, bool eot, bool toggle, std::uint8_t transfer_id) noexcept {
  return static_cast<std::uint8_t>((sot ? 0x80U : 0U) | (eot ? 0x40U : 0U) | (toggle ? 0x20U : 0U) |
                                   (transfer_id & 0x1FU));
}

// IEEE 754 binary16 -> binary32, exact for every input (NaN stays NaN,
// infinities and subnormals included). No libm.
[[nodiscard]] float half_to_float(std::uint16_t h) noexcept;

// CRC-16/CCITT-FALSE over the signature's 8 little-endian bytes: the value the
// transfer CRC starts from.
[[nodiscard]] std::uint16_t signature_crc_seed(std::uint64_t signature) noexcept;
// Transfer CRC of a multi-frame transfer's payload (the bytes after the CRC).
[[nodiscard]] std::uint16_t transfer_crc(std::uint64_t signature, std::span<const std::uint8_t> payload) noexcept;

// Reads the DSDL bit stream: fields bit-packed MSB-first, a scalar of L bits
// being its little-endian bytes with the last partial byte left-aligned.
class BitReader {
 public:
  explicit BitReader(std::span<const std::uint8_t> bytes) noexcept : bytes_(bytes) {}
  // Reads an unsigned scalar of 1..64 bits; sets overrun() and returns 0 past the end.
  std::uint64_t read_unsigned(unsigned bits) noexcept;
  float read_float16() noexcept { return half_to_float(static_cast<std::uint16_t>(read_unsigned(16))); }
  float read_float32() noexcept;
  void skip(unsigned bits) noexcept;
  [[nodiscard]] bool overrun() const noexcept { return overrun_; }
  [[nodiscard]] std::size_t bit_offset() const noexcept { return bit_; }

 private:
  [[nodiscard]] unsigned bit_at(std::size_t pos) const noexcept;
  std::span<const std::uint8_t> bytes_;
  std::size_t bit_ = 0;
  bool overrun_ = false;
};

// ------------------------------------------------------------ payload level

// uavcan.equipment.ice.reciprocating.Status flag bits.
namespace ice_flag {
inline constexpr std::uint32_t kGeneralError = 1U;
inline constexpr std::uint32_t kCrankshaftSensorErrorSupported = 2U;
inline constexpr std::uint32_t kCrankshaftSensorError = 4U;
inline constexpr std::uint32_t kTemperatureSupported = 8U;
inline constexpr std::uint32_t kTemperatureBelowNominal = 16U;
inline constexpr std::uint32_t kTemperatureAboveNominal = 32U;
inline constexpr std::uint32_t kTemperatureOverheating = 64U;
inline constexpr std::uint32_t kTemperatureEgtAboveNominal = 128U;
inline constexpr std::uint32_t kFuelPressureSupported = 256U;
inline constexpr std::uint32_t kFuelPressureBelowNominal = 512U;
inline constexpr std::uint32_t kFuelPressureAboveNominal = 1024U;
inline constexpr std::uint32_t kDetonationSupported = 2048U;
inline constexpr std::uint32_t kDetonationObserved = 4096U;
inline constexpr std::uint32_t kMisfireSupported = 8192U;
inline constexpr std::uint32_t kMisfireObserved = 16384U;
inline constexpr std::uint32_t kOilPressureSupported = 32768U;
inline constexpr std::uint32_t kOilPressureBelowNominal = 65536U;
inline constexpr std::uint32_t kOilPressureAboveNominal = 131072U;
inline constexpr std::uint32_t kDebrisSupported = 262144U;
inline constexpr std::uint32_t kDebrisDetected = 524288U;
}  // namespace ice_flag

struct CylinderStatus {
  float ignition_timing_deg = 0.0F;
  float injection_time_ms = 0.0F;
  float cylinder_head_temperature_k = 0.0F;
  float exhaust_gas_temperature_k = 0.0F;
  float lambda_coefficient = 0.0F;
};

// Field names and units as in the DSDL (kPa and % are the message's units).
struct IceStatus {
  std::uint8_t state = 0;  // 0 STOPPED, 1 STARTING, 2 RUNNING, 3 FAULT
  std::uint32_t flags = 0;
  std::uint8_t engine_load_percent = 0;
  std::uint32_t engine_speed_rpm = 0;
  float spark_dwell_time_ms = 0.0F;
  float atmospheric_pressure_kpa = 0.0F;
  float intake_manifold_pressure_kpa = 0.0F;
  float intake_manifold_temperature_k = 0.0F;
  float coolant_temperature_k = 0.0F;
  float oil_pressure_kpa = 0.0F;
  float oil_temperature_k = 0.0F;
  float fuel_pressure_kpa = 0.0F;
  float fuel_consumption_rate_cm3pm = 0.0F;
  float estimated_consumed_fuel_volume_cm3 = 0.0F;
  std::uint8_t throttle_position_percent = 0;
  std::uint8_t ecu_index = 0;
  std::uint8_t spark_plug_usage = 0;
  std::uint8_t cylinder_count = 0;
  std::array<CylinderStatus, kMaxCylinders> cylinders{};
};

struct StaticPressure {
  float static_pressure_pa = 0.0F;
  float static_pressure_variance_pa2 = 0.0F;
};

struct StaticTemperature {
  float static_temperature_k = 0.0F;
  float static_temperature_variance_k2 = 0.0F;
};

enum class PayloadStatus : std::uint8_t {
  kOk,
  kTooShort,           // fewer bytes than the fixed part
  kBadLength,          // not fixed part + whole cylinder records, or longer than the type allows
  kTooManyCylinders,   // more than kMaxCylinders records
};

[[nodiscard]] PayloadStatus decode_ice_status(std::span<const std::uint8_t> payload, IceStatus& out) noexcept;
// Single-frame types: the payload must be exactly the type's size.
[[nodiscard]] PayloadStatus decode_static_pressure(std::span<const std::uint8_t> payload,
                                                   StaticPressure& out) noexcept;
[[nodiscard]] PayloadStatus decode_static_temperature(std::span<const std::uint8_t> payload,
                                                      StaticTemperature& out) noexcept;

// ----------------------------------------------------------- transfer level

enum class RxStatus : std::uint8_t {
  kTransferComplete,   // `out` holds a complete, CRC-checked transfer
  kInProgress,         // frame accepted into a multi-frame transfer
  kDuplicateTransfer,  // transfer id equal to the last completed one (within 2 s): dropped
  kMissedStart,        // continuation frame with no transfer in progress: dropped
  kWrongTransferId,    // continuation of a different transfer: in-progress transfer aborted
  kToggleError,        // toggle bit out of sequence (lost or reordered frame): aborted
  kShortFrame,         // non-final frame not full, or a frame without payload: aborted
  kBadCrc,             // transfer CRC mismatch: dropped
  kOverflow,           // transfer longer than the buffer: aborted
  kSlotsExhausted,     // no free reassembly slot for a new (type, node): dropped
  kDiscarded,          // further frame of a transfer already rejected above: dropped quietly
};

[[nodiscard]] constexpr const char* to_string(RxStatus s) noexcept {
  switch (s) {
    case RxStatus::kTransferComplete: return "transfer-complete";
    case RxStatus::kInProgress: return "in-progress";
    case RxStatus::kDuplicateTransfer: return "duplicate-transfer";
    case RxStatus::kMissedStart: return "missed-start";
    case RxStatus::kWrongTransferId: return "wrong-transfer-id";
    case RxStatus::kToggleError: return "toggle-error";
    case RxStatus::kShortFrame: return "short-frame";
    case RxStatus::kBadCrc: return "bad-crc";
    case RxStatus::kOverflow: return "overflow";
    case RxStatus::kSlotsExhausted: return "slots-exhausted";
    case RxStatus::kDiscarded: return "discarded";
  }
  return "unknown";
}

// Monotonic counters of one reassembler.
struct RxCounters {
  std::uint64_t frames = 0;
  std::uint64_t transfers = 0;           // completed (single + multi)
  std::uint64_t multi_frame_transfers = 0;
  std::uint64_t duplicate_transfers = 0;
  std::uint64_t lost_transfers = 0;      // transfer-id gaps between completed transfers
  std::uint64_t missed_start = 0;
  std::uint64_t wrong_transfer_id = 0;
  std::uint64_t toggle_errors = 0;
  std::uint64_t short_frames = 0;
  std::uint64_t crc_errors = 0;
  std::uint64_t overflows = 0;
  std::uint64_t abandoned = 0;           // in-progress transfer replaced by a new start frame
  std::uint64_t timeouts = 0;            // in-progress transfer silent for 2 s
  std::uint64_t slots_exhausted = 0;
  std::uint64_t discarded_frames = 0;    // rest of a rejected transfer
  // Transfers that ended without being delivered, whatever the reason.
  [[nodiscard]] std::uint64_t malformed() const noexcept {
    return wrong_transfer_id + toggle_errors + short_frames + crc_errors + overflows + abandoned + timeouts;
  }
};

// A complete transfer: payload without CRC and tail bytes. The view points
// into the reassembler and stays valid until the next accept() call.
struct Transfer {
  MessageId id{};
  std::uint8_t transfer_id = 0;
  std::span<const std::uint8_t> payload{};
  std::uint64_t start_ns = 0;  // monotonic time of the first frame
  std::uint8_t skipped_transfer_ids = 0;  // ids missing since the previous completed transfer
};

// Reassembly for every (type id, source node) pair the caller routes to it.
// Capacities: kDroneCanRxSlots pairs, kDroneCanTransferCapacity payload bytes
// (telemetry_config.hpp). Cost per frame: O(slots) search + O(7) copy; per
// complete multi-frame transfer one CRC over <= capacity bytes. No heap.
class Reassembler {
 public:
  // `signature` belongs to id.type_id (the caller knows which types it routes
  // here). `data` is the frame payload including the tail byte.
  RxStatus accept(const MessageId& id, std::span<const std::uint8_t> data, std::uint64_t signature,
                  std::uint64_t now_ns, Transfer& out) noexcept;
  // Aborts transfers silent for the 2 s timeout and forgets stale transfer ids.
  // Call once per cycle; cost O(slots).
  void expire(std::uint64_t now_ns) noexcept;
  [[nodiscard]] const RxCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] std::size_t slots_in_use() const noexcept;

 private:
  struct Slot {
    bool used = false;
    std::uint16_t type_id = 0;
    std::uint8_t node = 0;
    bool in_progress = false;
    std::uint8_t transfer_id = 0;
    bool next_toggle = false;
    std::size_t length = 0;  // bytes in buffer (CRC included for multi-frame)
    std::uint64_t start_ns = 0;
    std::uint64_t last_frame_ns = 0;
    bool have_last = false;  // last_tid / last_done_ns valid
    std::uint8_t last_tid = 0;
    std::uint64_t last_done_ns = 0;
    bool dropping = false;  // frames with dropping_tid belong to a rejected transfer
    std::uint8_t dropping_tid = 0;
    std::array<std::uint8_t, kDroneCanTransferCapacity + 2U> buffer{};  // + transfer CRC
  };

  Slot* find(const MessageId& id) noexcept;
  Slot* allocate(const MessageId& id, std::uint64_t now_ns) noexcept;
  // Ends the in-progress transfer; its remaining frames are discarded.
  static void abort(Slot& s) noexcept;
  // Transfer ids skipped between the last completed transfer and `tid`.
  [[nodiscard]] static std::uint8_t skipped_ids(const Slot& s, std::uint8_t tid) noexcept;

  std::array<Slot, kDroneCanRxSlots> slots_{};
  RxCounters counters_{};
};

}  // namespace engine_monitor::dronecan

