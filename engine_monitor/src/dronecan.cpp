// DroneCAN frame parsing, float16, transfer CRC, payload decoders and the
// fixed-capacity reassembler. See dronecan.hpp for the wire rules.
#include "engine_monitor/dronecan.hpp"

#include <bit>

#include "hal/crc.hpp"

namespace engine_monitor::dronecan {

namespace {

// Time since `then`, 0 if the clock went backwards (the monitor also counts that).
[[nodiscard]] constexpr std::uint64_t elapsed(std::uint64_t now_ns, std::uint64_t then_ns) noexcept {
  return now_ns > then_ns ? now_ns - then_ns : 0U;
}

}  // namespace

std::uint8_t Reassembler::skipped_ids(const Slot& s, std::uint8_t tid) noexcept {
  if (!s.have_last) {
    return 0U;
  }
  const unsigned d = (static_cast<unsigned>(tid) - s.last_tid) & 0x1FU;
  return static_cast<std::uint8_t>(d > 1U ? d - 1U : 0U);
}

IdStatus parse_message_id(std::uint32_t can_id, MessageId& out) noexcept {
  std::uint32_t id = 0;
  if (const IdStatus s = hal::extended_data_id<IdStatus>(can_id, id); s != IdStatus::kOk) {
    return s;
  }
  if ((id & 0x80U) != 0U) {
    return IdStatus::kService;
  }
  const auto node = static_cast<std::uint8_t>(id & 0x7FU);
  if (node == 0U) {
    return IdStatus::kAnonymous;
  }
  out.priority = static_cast<std::uint8_t>((id >> 24U) & 0x1FU);
  out.type_id = static_cast<std::uint16_t>((id >> 8U) & 0xFFFFU);
  out.source_node = node;
  return IdStatus::kOk;
}

float half_to_float(std::uint16_t h) noexcept {
  const std::uint32_t sign = (static_cast<std::uint32_t>(h) & 0x8000U) << 16U;
  const std::uint32_t exponent = (static_cast<std::uint32_t>(h) >> 10U) & 0x1FU;
  std::uint32_t mantissa = static_cast<std::uint32_t>(h) & 0x3FFU;
  std::uint32_t bits = 0;
  if (exponent == 0U) {
    if (mantissa == 0U) {
      bits = sign;  // signed zero
    } else {
      // Subnormal: m * 2^-24. Shift the leading one up to bit 10 (at most 10
      // steps), lowering the exponent once per step.
      std::int32_t e = -14;
      for (int i = 0; i < 10 && (mantissa & 0x400U) == 0U; ++i) {
        mantissa <<= 1U;
        --e;
      }
      mantissa &= 0x3FFU;
      bits = sign | (static_cast<std::uint32_t>(e + 127) << 23U) | (mantissa << 13U);
    }
  } else if (exponent == 0x1FU) {
    bits = sign | 0x7F800000U | (mantissa << 13U);  // infinity, or NaN with its payload
  } else {
    bits = sign | ((exponent + 112U) << 23U) | (mantissa << 13U);  // 112 = 127 - 15
  }
  return std::bit_cast<float>(bits);
}

std::uint16_t signature_crc_seed(std::uint64_t signature) noexcept {
  std::array<std::uint8_t, 8> le{};
  for (std::size_t i = 0; i < le.size(); ++i) {
    le[i] = static_cast<std::uint8_t>((signature >> (8U * i)) & 0xFFU);
  }
  return hal::crc16_ccitt_false(le);
}

std::uint16_t transfer_crc(std::uint64_t signature, std::span<const std::uint8_t> payload) noexcept {
  return hal::crc16_ccitt_false(payload, signature_crc_seed(signature));
}

// ----------------------------------------------------------------- BitReader

unsigned BitReader::bit_at(std::size_t pos) const noexcept {
  const std::uint8_t byte = bytes_[pos / 8U];
  return (static_cast<unsigned>(byte) >> (7U - static_cast<unsigned>(pos % 8U))) & 1U;
}

std::uint64_t BitReader::read_unsigned(unsigned bits) noexcept {
  if (bits == 0U || bits > 64U || overrun_ || bit_ + bits > bytes_.size() * 8U) {
    overrun_ = true;
    return 0U;
  }
  // Gather the stream bits MSB-first into little-endian bytes; the last
  // partial byte arrives left-aligned and is shifted down.
  std::array<std::uint8_t, 8> tmp{};
  for (unsigned i = 0; i < bits; ++i) {
    if (bit_at(bit_ + i) != 0U) {
      tmp[i / 8U] = static_cast<std::uint8_t>(tmp[i / 8U] | (0x80U >> (i % 8U)));
    }
  }
  const unsigned tail_bits = bits % 8U;
  if (tail_bits != 0U) {
    tmp[bits / 8U] = static_cast<std::uint8_t>(tmp[bits / 8U] >> (8U - tail_bits));
  }
  bit_ += bits;
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < tmp.size(); ++i) {
    v |= static_cast<std::uint64_t>(tmp[i]) << (8U * i);
  }
  return v;
}

float BitReader::read_float32() noexcept {
  return std::bit_cast<float>(static_cast<std::uint32_t>(read_unsigned(32)));
}

void BitReader::skip(unsigned bits) noexcept {
  if (overrun_ || bit_ + bits > bytes_.size() * 8U) {
    overrun_ = true;
    return;
  }
  bit_ += bits;
}

// ------------------------------------------------------------------ payloads

PayloadStatus decode_ice_status(std::span<const std::uint8_t> payload, IceStatus& out) noexcept {
  if (payload.size() < kIceStatusFixedBytes) {
    return PayloadStatus::kTooShort;
  }
  const std::size_t tail = payload.size() - kIceStatusFixedBytes;
  if (tail % kCylinderStatusBytes != 0U) {
    return PayloadStatus::kBadLength;
  }
  const std::size_t cylinders = tail / kCylinderStatusBytes;
  if (cylinders > kMaxCylinders) {
    return PayloadStatus::kTooManyCylinders;
  }
  BitReader r(payload);
  IceStatus s{};
  s.state = static_cast<std::uint8_t>(r.read_unsigned(2));
  s.flags = static_cast<std::uint32_t>(r.read_unsigned(30));
  r.skip(16);  // void16
  s.engine_load_percent = static_cast<std::uint8_t>(r.read_unsigned(7));
  s.engine_speed_rpm = static_cast<std::uint32_t>(r.read_unsigned(17));
  s.spark_dwell_time_ms = r.read_float16();
  s.atmospheric_pressure_kpa = r.read_float16();
  s.intake_manifold_pressure_kpa = r.read_float16();
  s.intake_manifold_temperature_k = r.read_float16();
  s.coolant_temperature_k = r.read_float16();
  s.oil_pressure_kpa = r.read_float16();
  s.oil_temperature_k = r.read_float16();
  s.fuel_pressure_kpa = r.read_float16();
  s.fuel_consumption_rate_cm3pm = r.read_float32();
  s.estimated_consumed_fuel_volume_cm3 = r.read_float32();
  s.throttle_position_percent = static_cast<std::uint8_t>(r.read_unsigned(7));
  s.ecu_index = static_cast<std::uint8_t>(r.read_unsigned(6));
  s.spark_plug_usage = static_cast<std::uint8_t>(r.read_unsigned(3));
  s.cylinder_count = static_cast<std::uint8_t>(cylinders);
  for (std::size_t i = 0; i < cylinders; ++i) {
    CylinderStatus& c = s.cylinders[i];
    c.ignition_timing_deg = r.read_float16();
    c.injection_time_ms = r.read_float16();
    c.cylinder_head_temperature_k = r.read_float16();
    c.exhaust_gas_temperature_k = r.read_float16();
    c.lambda_coefficient = r.read_float16();
  }
  if (r.overrun()) {
    return PayloadStatus::kBadLength;  // unreachable with the length checks above; kept as a guard
  }
  out = s;
  return PayloadStatus::kOk;
}

namespace {

// The single-frame air-data types: a value (float32 or float16) then its
// float16 variance, the payload exactly `bytes` long; `out` is written only
// when the payload is valid.
template <typename T>
PayloadStatus decode_value_and_variance(std::span<const std::uint8_t> payload, std::size_t bytes, bool value_float32,
                                        float T::*value, float T::*variance, T& out) noexcept {
  if (payload.size() < bytes) {
    return PayloadStatus::kTooShort;
  }
  if (payload.size() != bytes) {
    return PayloadStatus::kBadLength;
  }
  BitReader r(payload);
  out.*value = value_float32 ? r.read_float32() : r.read_float16();
  out.*variance = r.read_float16();
  return PayloadStatus::kOk;
}

}  // namespace

PayloadStatus decode_static_pressure(std::span<const std::uint8_t> payload, StaticPressure& out) noexcept {
  return decode_value_and_variance(payload, kStaticPressureBytes, true, &StaticPressure::static_pressure_pa,
                                   &StaticPressure::static_pressure_variance_pa2, out);
}

PayloadStatus decode_static_temperature(std::span<const std::uint8_t> payload, StaticTemperature& out) noexcept {
  return decode_value_and_variance(payload, kStaticTemperatureBytes, false, &StaticTemperature::static_temperature_k,
                                   &StaticTemperature::static_temperature_variance_k2, out);
}

// --------------------------------------------------------------- Reassembler

Reassembler::Slot* Reassembler::find(const MessageId& id) noexcept {
  for (Slot& s : slots_) {
    if (s.used && s.type_id == id.type_id && s.node == id.source_node) {
      return &s;
    }
  }
  return nullptr;
}

Reassembler::Slot* Reassembler::allocate(const MessageId& id, std::uint64_t now_ns) noexcept {
  Slot* pick = nullptr;
  for (Slot& s : slots_) {
    if (!s.used) {
      pick = &s;
      break;
    }
  }
  if (pick == nullptr) {
    // Reuse a pair that has been silent for the transfer-id timeout: its
    // state would be forgotten anyway.
    for (Slot& s : slots_) {
      const std::uint64_t last = s.last_frame_ns > s.last_done_ns ? s.last_frame_ns : s.last_done_ns;
      if (!s.in_progress && elapsed(now_ns, last) > kTransferIdTimeoutNs) {
        pick = &s;
        break;
      }
    }
  }
  if (pick == nullptr) {
    return nullptr;
  }
  *pick = Slot{};
  pick->used = true;
  pick->type_id = id.type_id;
  pick->node = id.source_node;
  pick->last_frame_ns = now_ns;
  return pick;
}

void Reassembler::abort(Slot& s) noexcept {
  s.in_progress = false;
  s.dropping = true;
  s.dropping_tid = s.transfer_id;
  s.length = 0;
}

std::size_t Reassembler::slots_in_use() const noexcept {
  std::size_t n = 0;
  for (const Slot& s : slots_) {
    n += s.used ? 1U : 0U;
  }
  return n;
}

RxStatus Reassembler::accept(const MessageId& id, std::span<const std::uint8_t> data, std::uint64_t signature,
                             std::uint64_t now_ns, Transfer& out) noexcept {
  ++counters_.frames;
  if (data.empty() || data.size() > hal::kCanMaxDlc) {
    ++counters_.short_frames;
    return RxStatus::kShortFrame;
  }
  const TailByte tail = parse_tail(data[data.size() - 1U]);
  const std::span<const std::uint8_t> body = data.first(data.size() - 1U);
  Slot* s = find(id);

  if (tail.start_of_transfer) {
    if (s == nullptr) {
      s = allocate(id, now_ns);
      if (s == nullptr) {
        ++counters_.slots_exhausted;
        return RxStatus::kSlotsExhausted;
      }
    }
    if (s->have_last && elapsed(now_ns, s->last_done_ns) > kTransferIdTimeoutNs) {
      s->have_last = false;  // transfer-id timeout: any id is new again
    }
    if (s->have_last && tail.transfer_id == s->last_tid) {
      ++counters_.duplicate_transfers;
      s->dropping = true;
      s->dropping_tid = tail.transfer_id;
      s->last_frame_ns = now_ns;
      return RxStatus::kDuplicateTransfer;
    }
    if (s->in_progress) {
      if (elapsed(now_ns, s->last_frame_ns) > kTransferIdTimeoutNs) {
        ++counters_.timeouts;
      } else {
        ++counters_.abandoned;  // its end never came; a new transfer starts
      }
      abort(*s);
    }
    s->dropping = false;
    s->last_frame_ns = now_ns;
    if (tail.toggle) {
      ++counters_.toggle_errors;  // a transfer always starts with toggle 0
      s->dropping = true;
      s->dropping_tid = tail.transfer_id;
      return RxStatus::kToggleError;
    }
    if (tail.end_of_transfer) {
      // Single-frame transfer: no CRC. Copy so the view outlives the frame.
      for (std::size_t i = 0; i < body.size(); ++i) {
        s->buffer[i] = body[i];
      }
      const std::uint8_t skipped = skipped_ids(*s, tail.transfer_id);
      counters_.lost_transfers += skipped;
      s->have_last = true;
      s->last_tid = tail.transfer_id;
      s->last_done_ns = now_ns;
      ++counters_.transfers;
      out = Transfer{id, tail.transfer_id, std::span<const std::uint8_t>(s->buffer.data(), body.size()), now_ns,
                     skipped};
      return RxStatus::kTransferComplete;
    }
    if (data.size() != hal::kCanMaxDlc) {
      ++counters_.short_frames;  // every frame but the last must be full
      s->dropping = true;
      s->dropping_tid = tail.transfer_id;
      return RxStatus::kShortFrame;
    }
    for (std::size_t i = 0; i < body.size(); ++i) {
      s->buffer[i] = body[i];
    }
    s->length = body.size();
    s->in_progress = true;
    s->transfer_id = tail.transfer_id;
    s->next_toggle = true;
    s->start_ns = now_ns;
    return RxStatus::kInProgress;
  }

  // Continuation frame.
  if (s == nullptr) {
    ++counters_.missed_start;
    return RxStatus::kMissedStart;
  }
  if (!s->in_progress) {
    if (s->dropping && tail.transfer_id == s->dropping_tid) {
      ++counters_.discarded_frames;
      return RxStatus::kDiscarded;
    }
    ++counters_.missed_start;
    return RxStatus::kMissedStart;
  }
  if (elapsed(now_ns, s->last_frame_ns) > kTransferIdTimeoutNs) {
    ++counters_.timeouts;
    abort(*s);
    ++counters_.discarded_frames;
    return RxStatus::kDiscarded;
  }
  if (tail.transfer_id != s->transfer_id) {
    ++counters_.wrong_transfer_id;
    abort(*s);
    return RxStatus::kWrongTransferId;
  }
  if (tail.toggle != s->next_toggle) {
    ++counters_.toggle_errors;
    abort(*s);
    return RxStatus::kToggleError;
  }
  if (body.empty() || (!tail.end_of_transfer && data.size() != hal::kCanMaxDlc)) {
    ++counters_.short_frames;
    abort(*s);
    return RxStatus::kShortFrame;
  }
  if (s->length + body.size() > s->buffer.size()) {
    ++counters_.overflows;
    abort(*s);
    return RxStatus::kOverflow;
  }
  for (std::size_t i = 0; i < body.size(); ++i) {
    s->buffer[s->length + i] = body[i];
  }
  s->length += body.size();
  s->last_frame_ns = now_ns;
  s->next_toggle = !s->next_toggle;
  if (!tail.end_of_transfer) {
    return RxStatus::kInProgress;
  }

  s->in_progress = false;
  const std::uint16_t crc_rx =
      static_cast<std::uint16_t>(s->buffer[0] | static_cast<std::uint16_t>(s->buffer[1] << 8U));
  const std::span<const std::uint8_t> payload(s->buffer.data() + 2, s->length - 2U);
  if (transfer_crc(signature, payload) != crc_rx) {
    ++counters_.crc_errors;
    s->dropping = true;
    s->dropping_tid = s->transfer_id;
    return RxStatus::kBadCrc;
  }
  const std::uint8_t skipped = skipped_ids(*s, s->transfer_id);
  counters_.lost_transfers += skipped;
  s->have_last = true;
  s->last_tid = s->transfer_id;
  s->last_done_ns = now_ns;
  ++counters_.transfers;
  ++counters_.multi_frame_transfers;
  out = Transfer{id, s->transfer_id, payload, s->start_ns, skipped};
  return RxStatus::kTransferComplete;
}

void Reassembler::expire(std::uint64_t now_ns) noexcept {
  for (Slot& s : slots_) {
    if (!s.used) {
      continue;
    }
    if (s.in_progress && elapsed(now_ns, s.last_frame_ns) > kTransferIdTimeoutNs) {
      ++counters_.timeouts;
      abort(s);  // keep the slot this pass: late frames of it are then discarded, not "missed start"
      continue;
    }
    if (s.have_last && elapsed(now_ns, s.last_done_ns) > kTransferIdTimeoutNs) {
      s.have_last = false;
    }
    if (!s.in_progress && !s.have_last && elapsed(now_ns, s.last_frame_ns) > kTransferIdTimeoutNs) {
      s = Slot{};  // pair silent for 2 s: free its slot
    }
  }
}

}  // namespace engine_monitor::dronecan
