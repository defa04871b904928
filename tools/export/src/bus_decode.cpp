#include "export/bus_decode.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <cstring>
#include <initializer_list>
#include <map>
#include <stdexcept>

#include "export/format.hpp"
#include "hal/crc.hpp"
#include "hal/protocol/native.hpp"

namespace uavexport::bus {
namespace {

constexpr std::uint64_t kRouteTimeoutUs = 1000000;  // the receiver's 1000 ms transfer timeout

std::string hex(std::uint64_t v, int digits) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string s(static_cast<std::size_t>(digits), '0');
  for (int i = digits - 1; i >= 0; --i) {
    s[static_cast<std::size_t>(i)] = kHex[v & 0xFU];
    v >>= 4U;
  }
  return s;
}

std::string id_text(const hal::CanFrame& f) {
  return f.is_extended() || f.is_error() ? hex(f.id & hal::kCanEffMask, 8) : hex(f.id & hal::kCanSffMask, 3);
}

std::string data_text(const hal::CanFrame& f) {
  std::string s;
  for (std::uint8_t i = 0; i < f.len && i < hal::kCanMaxDlc; ++i) {
    s += hex(f.data[i], 2);
  }
  return s;
}

// Smallest number of decimals that shows every step of factor and offset exactly.
int decimals_for(double factor, double offset) {
  auto need = [](double v) {
    for (int d = 0; d <= 9; ++d) {
      const double s = v * std::pow(10.0, d);
      if (std::fabs(s - std::round(s)) <= 1e-9 * std::max(1.0, std::fabs(s))) {
        return d;
      }
    }
    return 9;
  };
  return std::max(need(factor), need(offset));
}

std::int64_t sign_extend(std::uint64_t raw, unsigned length) {
  if (length >= 64) {
    return static_cast<std::int64_t>(raw);
  }
  const std::uint64_t sign = 1ULL << (length - 1U);
  return static_cast<std::int64_t>((raw ^ sign) - sign);
}

std::uint64_t mask_bits(unsigned length) {
  return length >= 64 ? ~0ULL : ((1ULL << length) - 1ULL);
}

bool parse_int(const std::string& s, std::int64_t& out) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (errno != 0 || end == nullptr || *end != '\0' || s.empty()) {
    return false;
  }
  out = v;
  return true;
}

// Each signal kind: the protocol table's, the decoder's, and its name.
struct KindNames {
  hal::proto::SignalKind native;
  SignalKind kind;
  const char* name;
};
constexpr KindNames kKinds[] = {
    {hal::proto::SignalKind::kValue, SignalKind::kValue, "value"},
    {hal::proto::SignalKind::kInteger, SignalKind::kInteger, "integer"},
    {hal::proto::SignalKind::kEnum, SignalKind::kEnum, "enum"},
    {hal::proto::SignalKind::kFlag, SignalKind::kFlag, "flag"},
    {hal::proto::SignalKind::kCounter, SignalKind::kCounter, "counter"},
    {hal::proto::SignalKind::kCrc8, SignalKind::kCrc8, "crc8"},
};

SignalKind native_kind(hal::proto::SignalKind k) {
  for (const KindNames& n : kKinds) {
    if (n.native == k) {
      return n.kind;
    }
  }
  return SignalKind::kValue;
}

// Raw range of a physical [min, max] (same rounding as the codec: half away from zero).
void raw_range(const SignalSpec& s, std::int64_t& lo, std::int64_t& hi) {
  const std::int64_t a = std::llround((s.min - s.offset) / s.factor);
  const std::int64_t b = std::llround((s.max - s.offset) / s.factor);
  lo = std::min(a, b);
  hi = std::max(a, b);
}

const char* kind_name(SignalKind k) {
  for (const KindNames& n : kKinds) {
    if (n.kind == k) {
      return n.name;
    }
  }
  return "value";
}

// A bit of an error frame's class (or of its controller status) and its text.
struct ErrorBit {
  std::uint32_t bit;
  const char* text;
};

// The texts of the bits of `bits` that are set, in table order.
void add_set_bits(std::uint32_t bits, std::initializer_list<ErrorBit> table, std::vector<std::string>& out) {
  for (const ErrorBit& b : table) {
    if ((bits & b.bit) != 0U) {
      out.emplace_back(b.text);
    }
  }
}

std::string error_frame_text(const hal::CanFrame& f) {
  const std::uint32_t cls = f.id & hal::kCanEffMask;
  std::vector<std::string> parts;
  add_set_bits(cls, {{hal::kCanErrTxTimeout, "tx timeout"}, {hal::kCanErrLostArb, "lost arbitration"}}, parts);
  if ((cls & hal::kCanErrCrtl) != 0U) {
    std::string c = "controller";
    const std::uint8_t d1 = f.len > 1 ? f.data[1] : 0U;
    std::vector<std::string> st;
    add_set_bits(d1,
                 {{hal::kCanErrCrtlRxOverflow, "rx overflow"},
                  {hal::kCanErrCrtlTxOverflow, "tx overflow"},
                  {hal::kCanErrCrtlRxWarning, "rx warning"},
                  {hal::kCanErrCrtlTxWarning, "tx warning"},
                  {hal::kCanErrCrtlRxPassive, "rx passive"},
                  {hal::kCanErrCrtlTxPassive, "tx passive"},
                  {hal::kCanErrCrtlActive, "back to error-active"}},
                 st);
    for (std::size_t i = 0; i < st.size(); ++i) {
      c += (i == 0 ? " (" : ", ") + st[i];
    }
    if (!st.empty()) {
      c += ")";
    }
    parts.push_back(c);
  }
  add_set_bits(cls,
               {{hal::kCanErrProt, "protocol violation"},
                {hal::kCanErrTrx, "transceiver"},
                {hal::kCanErrAck, "no ACK"},
                {hal::kCanErrBusOff, "bus-off"},
                {hal::kCanErrBusError, "bus error"},
                {hal::kCanErrRestarted, "controller restarted"}},
               parts);
  if ((cls & hal::kCanErrCnt) != 0U) {
    parts.push_back(std::string("error counters tx ") + std::to_string(f.len > 6 ? f.data[6] : 0) + " rx " +
                    std::to_string(f.len > 7 ? f.data[7] : 0));
  }
  std::string s = "ERROR FRAME: ";
  if (parts.empty()) {
    s += "class 0x" + hex(cls, 3);
  }
  for (std::size_t i = 0; i < parts.size(); ++i) {
    s += (i == 0 ? "" : ", ") + parts[i];
  }
  return s;
}

double signal_value(const SignalSpec& s, std::uint64_t raw) {
  if (s.value_type == DbcValueType::kFloat32) {
    const auto bits = static_cast<std::uint32_t>(raw);
    float f = 0.0F;
    std::memcpy(&f, &bits, sizeof f);
    return static_cast<double>(f) * s.factor + s.offset;
  }
  if (s.value_type == DbcValueType::kFloat64) {
    double d = 0.0;
    std::memcpy(&d, &raw, sizeof d);
    return d * s.factor + s.offset;
  }
  const std::int64_t r = s.is_signed ? sign_extend(raw, s.length) : static_cast<std::int64_t>(raw);
  return static_cast<double>(r) * s.factor + s.offset;
}

const std::string* value_name(const SignalSpec& s, std::int64_t raw) {
  for (const auto& [code, name] : s.values) {
    if (code == raw) {
      return &name;
    }
  }
  return nullptr;
}

DecodedSignal decode_signal(const SignalSpec& s, const hal::CanFrame& f) {
  DecodedSignal d;
  d.spec = &s;
  std::uint64_t raw = 0;
  (void)extract_bits(f.data.data(), f.len, s.start_bit, s.length, s.little_endian, raw);  // fits: DLC checked
  d.raw = raw;
  if (s.na_bits && raw == *s.na_bits) {
    d.not_available = true;
    d.value = std::nan("");
    d.text = "n/a";
    return d;
  }
  const std::int64_t r = s.is_signed ? sign_extend(raw, s.length) : static_cast<std::int64_t>(raw);
  d.value = signal_value(s, raw);
  if (s.value_type == DbcValueType::kInteger && s.has_range) {
    std::int64_t lo = 0;
    std::int64_t hi = 0;
    raw_range(s, lo, hi);
    d.out_of_range = r < lo || r > hi;
  } else if (s.has_range) {
    d.out_of_range = d.value < s.min || d.value > s.max;
  }
  switch (s.kind) {
    case SignalKind::kEnum: {
      const std::string* n = value_name(s, r);
      if (n != nullptr) {
        d.text = *n;
      } else {
        d.text = std::to_string(r) + "?";
        d.out_of_range = true;
      }
      break;
    }
    case SignalKind::kFlag:
    case SignalKind::kInteger:
    case SignalKind::kCounter:
      d.text = std::to_string(r);
      break;
    case SignalKind::kCrc8:
      d.text = "0x" + hex(raw, 2);
      break;
    case SignalKind::kValue: {
      const std::string* n = value_name(s, r);
      if (n != nullptr) {
        d.text = *n;
      } else {
        d.text = fixed_trim(d.value, s.decimals);
        if (!s.unit.empty()) {
          d.text += " " + s.unit;
        }
      }
      break;
    }
  }
  return d;
}

bool is_route_transfer(const std::string& name) {
  return name == "PLN_ROUTE_HDR" || name == "PLN_ROUTE_ORIGIN" || name == "PLN_ROUTE_WP" || name == "PLN_ROUTE_END";
}

const DecodedSignal* find_decoded(const DecodedFrame& f, const char* name) {
  for (const DecodedSignal& s : f.signals) {
    if (s.spec->name == name) {
      return &s;
    }
  }
  return nullptr;
}

std::uint32_t as_u32(const DecodedFrame& f, const char* name) {
  const DecodedSignal* s = find_decoded(f, name);
  return s == nullptr ? 0U : static_cast<std::uint32_t>(s->raw);
}

// What the flight code's signal table and a DBC signal describe alike (under
// the same names): name, bits, signedness, scaling, range and unit.
template <class SignalDescription>
SignalSpec layout_and_scaling(const SignalDescription& d) {
  SignalSpec s;
  s.name = d.name;
  s.start_bit = d.start_bit;
  s.length = d.length;
  s.is_signed = d.is_signed;
  s.factor = d.factor;
  s.offset = d.offset;
  s.min = d.min;
  s.max = d.max;
  s.unit = d.unit;
  return s;
}

// The integrity counters of the log's summary and of each message's
// statistics, in the order both objects give them.
void integrity_json(JsonWriter& w, const FrameCounters& c) {
  w.key("bad_crc").unsigned_integer(c.bad_crc);
  w.key("wrong_dlc").unsigned_integer(c.wrong_dlc);
  w.key("counter_gaps").unsigned_integer(c.counter_gaps);
  w.key("frames_lost").unsigned_integer(c.frames_lost);
  w.key("counter_repeats").unsigned_integer(c.counter_repeats);
  w.key("stale_periods").unsigned_integer(c.stale_periods);
}

}  // namespace

const MessageSpec* MessageSet::find(const hal::CanFrame& f) const {
  if (f.is_error() || f.is_remote()) {
    return nullptr;
  }
  const std::uint32_t id = f.raw_id();
  for (const MessageSpec& m : messages) {
    if (m.id == id && m.extended == f.is_extended()) {
      return &m;
    }
  }
  return nullptr;
}

MessageSet native_message_set(std::uint16_t id_base) {
  hal::native::Codec codec;
  if (codec.set_id_base(id_base) != hal::native::BaseStatus::kOk) {
    throw std::invalid_argument("id base 0x" + hex(id_base, 3) +
                                " is not a multiple of 0x40 in 0x000..0x7C0 (the native block is 64 ids)");
  }
  MessageSet set;
  set.description = "built-in native table, id base 0x" + hex(id_base, 3);
  for (std::size_t i = 0; i < hal::native::kMessageCount; ++i) {
    const auto m = static_cast<hal::native::MsgId>(i);
    const hal::proto::MessageDef& md = hal::native::message_def(m);
    MessageSpec spec;
    spec.id = codec.can_id(m);
    spec.name = md.name;
    spec.dlc = md.dlc;
    spec.stale_timeout_us = static_cast<std::uint64_t>(md.stale_timeout_ms) * 1000U;
    spec.e2e = md.protected_e2e;
    for (const hal::proto::SignalDef& sd : hal::native::message_signals(m)) {
      SignalSpec s = layout_and_scaling(sd);
      s.kind = native_kind(sd.kind);
      s.has_range = sd.kind != hal::proto::SignalKind::kCounter && sd.kind != hal::proto::SignalKind::kCrc8;
      if (hal::proto::has_na(sd)) {
        s.na_bits = hal::proto::na_pattern(sd);
      }
      for (std::size_t v = sd.values_begin; v < static_cast<std::size_t>(sd.values_begin) + sd.values_count; ++v) {
        s.values.emplace_back(hal::native::kValueNames[v].raw, hal::native::kValueNames[v].name);
      }
      s.decimals = decimals_for(s.factor, s.offset);
      spec.signals.push_back(std::move(s));
    }
    set.messages.push_back(std::move(spec));
  }
  return set;
}

MessageSet dbc_message_set(const DbcDatabase& db) {
  MessageSet set;
  set.description = "DBC " + db.file;
  for (const DbcMessage& m : db.messages) {
    MessageSpec spec;
    spec.id = m.id;
    spec.extended = m.extended;
    spec.name = m.name;
    spec.dlc = m.dlc;
    std::int64_t v = 0;
    if (auto st = db.attribute(m, "StaleTimeoutMs"); st && parse_int(*st, v) && v > 0) {
      spec.stale_timeout_us = static_cast<std::uint64_t>(v) * 1000U;
    } else if (auto cy = db.attribute(m, "GenMsgCycleTime"); cy && parse_int(*cy, v) && v > 0) {
      spec.stale_timeout_us = 3U * static_cast<std::uint64_t>(v) * 1000U;  // the project's rule: 3 periods
    }
    const DbcSignal* counter = nullptr;
    const DbcSignal* crc = nullptr;
    for (const DbcSignal& s : m.signals) {
      if (s.name == "Counter" && s.start_bit == 48 && s.length == 4 && s.little_endian) {
        counter = &s;
      }
      if (s.name == "Crc8" && s.start_bit == 56 && s.length == 8 && s.little_endian) {
        crc = &s;
      }
    }
    if (auto e = db.attribute(m, "E2EProtected"); e && m.attributes.count("E2EProtected") != 0) {
      spec.e2e = *e == "1" || *e == "Yes";
    } else {
      spec.e2e = counter != nullptr && crc != nullptr;
    }
    if (spec.e2e && (counter == nullptr || crc == nullptr || m.dlc != 8 || m.extended)) {
      throw DbcError(db.file + ":" + std::to_string(m.line) + ": message " + m.name +
                     " is E2E protected but lacks Counter 48|4 / Crc8 56|8 in an 8-byte standard frame");
    }
    for (const DbcSignal& ds : m.signals) {
      SignalSpec s = layout_and_scaling(ds);
      s.little_endian = ds.little_endian;
      s.has_range = !(ds.min == 0.0 && ds.max == 0.0);
      s.values = ds.values;
      s.value_type = ds.value_type;
      if (auto it = ds.attributes.find("NotAvailableRaw"); it != ds.attributes.end()) {
        std::int64_t na = 0;
        if (!parse_int(it->second, na)) {
          throw DbcError(db.file + ":" + std::to_string(ds.line) + ": NotAvailableRaw of " + ds.name +
                         " is not an integer");
        }
        s.na_bits = static_cast<std::uint64_t>(na) & mask_bits(ds.length);
      }
      if (spec.e2e && &ds == counter) {
        s.kind = SignalKind::kCounter;
        s.has_range = false;
      } else if (spec.e2e && &ds == crc) {
        s.kind = SignalKind::kCrc8;
        s.has_range = false;
      } else if (!ds.values.empty() && ds.factor == 1.0 && ds.offset == 0.0 && !s.na_bits) {
        // A value table that spans the signal's whole range is an enumeration;
        // otherwise it names special values of a physical signal.
        std::int64_t lo = ds.values.front().first;
        std::int64_t hi = lo;
        for (const auto& kv : ds.values) {
          lo = std::min(lo, kv.first);
          hi = std::max(hi, kv.first);
        }
        s.kind = (ds.min >= static_cast<double>(lo) && ds.max <= static_cast<double>(hi)) ? SignalKind::kEnum
                                                                                          : SignalKind::kValue;
      } else if (ds.length == 1 && ds.factor == 1.0 && ds.offset == 0.0) {
        s.kind = SignalKind::kFlag;
      } else if (ds.factor == 1.0 && ds.offset == 0.0 && !s.na_bits && ds.unit.empty() &&
                 ds.value_type == DbcValueType::kInteger) {
        s.kind = SignalKind::kInteger;
      }
      s.decimals = decimals_for(s.factor, s.offset);
      spec.signals.push_back(std::move(s));
    }
    set.messages.push_back(std::move(spec));
  }
  return set;
}

LogDecoder::LogDecoder(const MessageSet& set) : set_(set), state_(set.messages.size()) {
  for (const MessageSpec& m : set.messages) {
    MessageStats st;
    st.name = m.name;
    summary_.per_message.push_back(st);
  }
}

void LogDecoder::count(MessageStats& st, std::uint64_t FrameCounters::*counter, std::uint64_t n) {
  st.*counter += n;
  summary_.*counter += n;
}

void LogDecoder::fail_route(DecodedFrame* out, std::vector<std::string>* notes, const std::string& text) {
  RouteReport r;
  r.complete = false;
  r.route_id = xfer_.route_id;
  r.waypoints = xfer_.received;
  r.crc_computed = xfer_.crc;
  r.text = text;
  xfer_.open = false;
  ++summary_.routes_failed;
  if (out != nullptr) {
    out->problems |= kRouteFailed;
    out->notes.push_back("ROUTE FAILED: " + text);
    out->routes.push_back(r);
  }
  if (notes != nullptr) {
    notes->push_back("ROUTE FAILED: " + text);
  }
}

void LogDecoder::route_timeout(std::uint64_t now_us, DecodedFrame* out, std::vector<std::string>* notes) {
  if (xfer_.open && now_us > xfer_.started_us + kRouteTimeoutUs) {
    fail_route(out, notes,
               "route " + std::to_string(xfer_.route_id) + " incomplete: no END within 1000 ms of its header (" +
                   std::to_string(xfer_.received) + " of " + std::to_string(xfer_.expected) + " waypoints)");
  }
}

void LogDecoder::route_frame(DecodedFrame& out) {
  const std::string& name = out.msg->name;
  auto step_crc = [&]() {
    xfer_.crc = hal::crc16_ccitt_false(std::span<const std::uint8_t>(out.frame.data.data(), 8), xfer_.crc);
  };
  if (name == "PLN_ROUTE_HDR") {
    if (xfer_.open) {
      fail_route(&out, nullptr,
                 "route " + std::to_string(xfer_.route_id) + " abandoned: a new header arrived after " +
                     std::to_string(xfer_.received) + " of " + std::to_string(xfer_.expected) + " waypoints");
    }
    xfer_ = Transfer{};
    xfer_.open = true;
    xfer_.started_us = out.time_us;
    xfer_.route_id = as_u32(out, "RouteId");
    xfer_.expected = as_u32(out, "NumWaypoints");
    xfer_.expect_origin = as_u32(out, "CoordFrame") == 1U;
    step_crc();
    return;
  }
  if (!xfer_.open) {
    out.notes.emplace_back("route frame outside a transfer (no header before it)");
    return;
  }
  if (name == "PLN_ROUTE_ORIGIN") {
    if (!xfer_.expect_origin || xfer_.have_origin || xfer_.received != 0) {
      fail_route(&out, nullptr, "route " + std::to_string(xfer_.route_id) + ": unexpected ORIGIN frame");
      return;
    }
    xfer_.have_origin = true;
    step_crc();
    return;
  }
  if (name == "PLN_ROUTE_WP") {
    const std::uint32_t idx = as_u32(out, "WpIndex");
    if (xfer_.expect_origin && !xfer_.have_origin) {
      fail_route(&out, nullptr, "route " + std::to_string(xfer_.route_id) + ": waypoint before the ORIGIN frame");
      return;
    }
    if (idx != xfer_.received || idx >= xfer_.expected) {
      fail_route(&out, nullptr,
                 "route " + std::to_string(xfer_.route_id) + ": sequence error, expected waypoint " +
                     std::to_string(xfer_.received) + ", got " + std::to_string(idx));
      return;
    }
    ++xfer_.received;
    step_crc();
    return;
  }
  if (name == "PLN_ROUTE_END") {
    const std::uint32_t id = as_u32(out, "RouteId");
    const std::uint32_t n = as_u32(out, "NumWaypoints");
    const auto sent = static_cast<std::uint16_t>(as_u32(out, "RouteCrc16"));
    const std::string r = "route " + std::to_string(xfer_.route_id);
    if (id != xfer_.route_id || n != xfer_.expected) {
      fail_route(&out, nullptr,
                 r + ": END (route " + std::to_string(id) + ", " + std::to_string(n) +
                     " waypoints) does not match its header (" + std::to_string(xfer_.expected) + " waypoints)");
      return;
    }
    if (xfer_.received != xfer_.expected) {
      fail_route(
          &out, nullptr,
          r + ": END after " + std::to_string(xfer_.received) + " of " + std::to_string(xfer_.expected) + " waypoints");
      return;
    }
    if (sent != xfer_.crc) {
      fail_route(&out, nullptr,
                 r + ": CRC-16 mismatch, computed 0x" + hex(xfer_.crc, 4) + ", END carries 0x" + hex(sent, 4));
      return;
    }
    RouteReport rep;
    rep.complete = true;
    rep.route_id = xfer_.route_id;
    rep.waypoints = xfer_.received;
    rep.crc_computed = xfer_.crc;
    rep.crc_sent = sent;
    rep.text = r + " complete: " + std::to_string(xfer_.received) + " waypoints, CRC-16 0x" + hex(sent, 4) + " ok";
    out.routes.push_back(rep);
    xfer_.open = false;
    ++summary_.routes_complete;
  }
}

DecodedFrame LogDecoder::decode(std::uint64_t time_us, std::string_view iface, const hal::CanFrame& frame) {
  DecodedFrame out;
  out.time_us = time_us;
  out.iface = std::string(iface);
  out.frame = frame;
  ++summary_.frames;
  if (summary_.frames == 1) {
    summary_.first_us = time_us;
  }
  summary_.last_us = std::max(summary_.last_us, time_us);
  if (have_time_ && time_us < last_time_us_) {
    out.problems |= kTimeBackwards;
    out.notes.push_back("TIME BACKWARDS: " + format_time(time_us) + " is before the previous frame's " +
                        format_time(last_time_us_));
    ++summary_.time_backwards;
  }
  have_time_ = true;
  last_time_us_ = std::max(last_time_us_, time_us);
  route_timeout(time_us, &out, nullptr);

  if (frame.is_error()) {
    out.problems |= kErrorFrame;
    out.notes.push_back(error_frame_text(frame));
    ++summary_.error_frames;
    return out;
  }
  if (frame.is_remote()) {
    out.problems |= kRemoteFrame;
    out.notes.push_back("REMOTE FRAME: request for " + std::to_string(frame.len) + " bytes");
    ++summary_.remote_frames;
    return out;
  }
  const MessageSpec* m = set_.find(frame);
  if (m == nullptr) {
    out.problems |= kUnknownId;
    out.notes.emplace_back("UNKNOWN ID");
    ++summary_.unknown_ids;
    const std::uint32_t key = frame.raw_id() | (frame.is_extended() ? hal::kCanEffFlag : 0U);
    auto it = std::lower_bound(summary_.unknown.begin(), summary_.unknown.end(), key,
                               [](const auto& p, std::uint32_t k) { return p.first < k; });
    if (it != summary_.unknown.end() && it->first == key) {
      ++it->second;
    } else {
      summary_.unknown.insert(it, {key, 1});
    }
    return out;
  }
  out.msg = m;
  const auto mi = static_cast<std::size_t>(m - set_.messages.data());
  MessageStats& st = summary_.per_message[mi];
  MsgState& ms = state_[mi];
  ++st.frames;

  if (frame.len != m->dlc) {
    out.problems |= kWrongDlc;
    out.notes.push_back("WRONG DLC: " + std::to_string(frame.len) + " bytes, " + m->name + " has " +
                        std::to_string(m->dlc));
    count(st, &FrameCounters::wrong_dlc);
    if (is_route_transfer(m->name) && xfer_.open) {
      fail_route(&out, nullptr, "route " + std::to_string(xfer_.route_id) + ": malformed " + m->name + " frame");
    }
    return out;
  }
  if (m->e2e) {
    const std::uint8_t want = hal::native::frame_crc8(frame.raw_id(), frame.data);
    if (want != frame.data[7]) {
      out.problems |= kBadCrc;
      out.notes.push_back("BAD CRC: byte 7 is 0x" + hex(frame.data[7], 2) + ", expected 0x" + hex(want, 2));
      count(st, &FrameCounters::bad_crc);
      return out;
    }
  }
  ++summary_.decoded;
  bool repeat = false;
  for (const SignalSpec& s : m->signals) {
    DecodedSignal d = decode_signal(s, frame);
    if (d.not_available) {
      out.problems |= kNotAvailable;
      count(st, &FrameCounters::not_available);
    }
    if (d.out_of_range) {
      out.problems |= kOutOfRange;
      out.notes.push_back("OUT OF RANGE: " + s.name + " = " + d.text);
      count(st, &FrameCounters::out_of_range);
    }
    if (s.kind == SignalKind::kCounter) {
      const auto c = static_cast<std::uint8_t>(d.raw & 0x0FU);
      if (ms.have_counter) {
        std::uint8_t lost = 0;
        const hal::native::CounterCheck cc = hal::native::check_counter(ms.counter, c, lost);
        if (cc == hal::native::CounterCheck::kDuplicate) {
          repeat = true;
          out.problems |= kCounterRepeat;
          out.notes.push_back("COUNTER REPEAT: " + std::to_string(c) + " again (duplicate or frozen sender)");
          count(st, &FrameCounters::counter_repeats);
        } else if (cc == hal::native::CounterCheck::kGap) {
          out.problems |= kCounterGap;
          out.notes.push_back("COUNTER GAP: " + std::to_string(ms.counter) + " -> " + std::to_string(c) + ", " +
                              std::to_string(lost) + (lost == 1 ? " frame" : " frames") + " lost");
          count(st, &FrameCounters::counter_gaps);
          count(st, &FrameCounters::frames_lost, lost);
        }
      }
      ms.have_counter = true;
      ms.counter = c;
    }
    out.signals.push_back(std::move(d));
  }
  // Staleness: time since the previous accepted frame of this id. A repeated
  // counter is dropped by a receiver, so it neither ends nor refreshes a stale period.
  if (!repeat) {
    if (ms.seen && time_us >= ms.last_us) {
      const std::uint64_t gap = time_us - ms.last_us;
      st.longest_gap_us = std::max(st.longest_gap_us, gap);
      if (m->stale_timeout_us > 0 && gap > m->stale_timeout_us) {
        out.problems |= kStale;
        out.notes.push_back("STALE: " + fixed_trim(static_cast<double>(gap) / 1000.0, 3) + " ms since the previous " +
                            m->name + " (timeout " + std::to_string(m->stale_timeout_us / 1000U) + " ms)");
        count(st, &FrameCounters::stale_periods);
      }
    }
    ms.seen = true;
    ms.last_us = std::max(ms.last_us, time_us);
  }
  std::vector<std::string> na;
  for (const DecodedSignal& d : out.signals) {
    if (d.not_available) {
      na.push_back(d.spec->name);
    }
  }
  if (!na.empty()) {
    std::string n = "NOT AVAILABLE: ";
    for (std::size_t i = 0; i < na.size(); ++i) {
      n += (i == 0 ? "" : ", ") + na[i];
    }
    out.notes.push_back(n);
  }
  if (is_route_transfer(m->name)) {
    route_frame(out);
  }
  return out;
}

std::vector<std::string> LogDecoder::finish() {
  std::vector<std::string> notes;
  route_timeout(std::numeric_limits<std::uint64_t>::max(), nullptr, &notes);
  for (std::size_t i = 0; i < set_.messages.size(); ++i) {
    const MessageSpec& m = set_.messages[i];
    MessageStats& st = summary_.per_message[i];
    if (state_[i].seen && m.stale_timeout_us > 0 && summary_.last_us - state_[i].last_us > m.stale_timeout_us) {
      st.stale_at_end = true;
      count(st, &FrameCounters::stale_periods);
      notes.push_back("STALE AT END: last " + m.name + " at " + format_time(state_[i].last_us) + ", " +
                      fixed_trim(static_cast<double>(summary_.last_us - state_[i].last_us) / 1000.0, 3) +
                      " ms before the end of the log (timeout " + std::to_string(m.stale_timeout_us / 1000U) + " ms)");
    }
  }
  return notes;
}

std::string format_time(std::uint64_t time_us) {
  std::string us = std::to_string(time_us % 1000000U);
  return std::to_string(time_us / 1000000U) + "." + std::string(6 - us.size(), '0') + us;
}

std::string format_frame_text(const DecodedFrame& f) {
  std::string s = format_time(f.time_us);
  s += ' ';
  s += f.iface;
  s += ' ';
  s += id_text(f.frame);
  if (f.msg != nullptr) {
    s += ' ';
    s += f.msg->name;
  }
  if (f.signals.empty()) {
    // Nothing trusted to decode: show the bytes.
    s += " [";
    s += std::to_string(f.frame.len);
    s += "] ";
    s += f.frame.is_remote() ? std::string("R") : data_text(f.frame);
  } else {
    bool first = true;
    for (const DecodedSignal& d : f.signals) {
      if (d.spec->kind == SignalKind::kCrc8) {
        continue;  // checked; shown only when wrong
      }
      s += first ? " " : ", ";
      first = false;
      s += d.spec->name;
      s += '=';
      s += d.text;
    }
  }
  for (const std::string& n : f.notes) {
    s += " [";
    s += n;
    s += ']';
  }
  for (const RouteReport& r : f.routes) {
    if (r.complete) {
      s += " [";
      s += r.text;
      s += ']';
    }
  }
  return s;
}

std::string format_summary_text(const Summary& s) {
  std::string o = "summary: " + std::to_string(s.frames) + " frames";
  if (s.frames > 0) {
    o += " over " + fixed(static_cast<double>(s.last_us - s.first_us) / 1e6, 3) + " s";
  }
  o += ", " + std::to_string(s.decoded) + " decoded\n";
  o += "  integrity: " + std::to_string(s.bad_crc) + " bad CRC, " + std::to_string(s.wrong_dlc) + " wrong DLC, " +
       std::to_string(s.counter_gaps) + " counter gaps (" + std::to_string(s.frames_lost) + " frames lost), " +
       std::to_string(s.counter_repeats) + " counter repeats, " + std::to_string(s.stale_periods) + " stale periods, " +
       std::to_string(s.error_frames) + " error frames\n";
  o += "  values: " + std::to_string(s.not_available) + " not available, " + std::to_string(s.out_of_range) +
       " out of range; " + std::to_string(s.unknown_ids) + " frames with unknown ids, " +
       std::to_string(s.remote_frames) + " remote frames\n";
  o += "  route transfers: " + std::to_string(s.routes_complete) + " complete, " + std::to_string(s.routes_failed) +
       " failed\n";
  if (s.recorder_drops > 0) {
    o += "  recorder: " + std::to_string(s.recorder_drops) +
         " DROPCOUNT lines (frames lost before they reached the log)\n";
  }
  for (const MessageStats& m : s.per_message) {
    if (m.frames == 0) {
      continue;
    }
    o += "  " + m.name + ": " + std::to_string(m.frames) + (m.frames == 1 ? " frame" : " frames");
    if (m.longest_gap_us > 0) {
      o += ", longest gap " + fixed_trim(static_cast<double>(m.longest_gap_us) / 1000.0, 3) + " ms";
    }
    const std::uint64_t bad = m.bad_crc + m.wrong_dlc + m.counter_gaps + m.counter_repeats + m.stale_periods;
    if (bad > 0) {
      o += " (" + std::to_string(m.bad_crc) + " bad CRC, " + std::to_string(m.wrong_dlc) + " wrong DLC, " +
           std::to_string(m.counter_gaps) + " gaps, " + std::to_string(m.counter_repeats) + " repeats, " +
           std::to_string(m.stale_periods) + " stale" + (m.stale_at_end ? " incl. at end" : "") + ")";
    }
    o += "\n";
  }
  for (const auto& [id, n] : s.unknown) {
    const bool ext = (id & hal::kCanEffFlag) != 0U;
    o += "  unknown id " + hex(id & hal::kCanEffMask, ext ? 8 : 3) + ": " + std::to_string(n) +
         (n == 1 ? " frame\n" : " frames\n");
  }
  o += s.healthy() ? "  result: log is clean\n" : "  result: INTEGRITY PROBLEMS (see above)\n";
  return o;
}

void write_frame_json(JsonWriter& w, const DecodedFrame& f) {
  w.begin_object();
  w.key("time").string(format_time(f.time_us));
  w.key("time_us").unsigned_integer(f.time_us);
  w.key("iface").string(f.iface);
  w.key("id").string(id_text(f.frame));
  w.key("extended").boolean(f.frame.is_extended());
  w.key("dlc").unsigned_integer(f.frame.len);
  w.key("data").string(f.frame.is_remote() ? std::string() : data_text(f.frame));
  if (f.msg != nullptr) {
    w.key("message").string(f.msg->name);
  } else {
    w.key("message").null();
  }
  w.key("signals").begin_array();
  for (const DecodedSignal& d : f.signals) {
    w.begin_object(true);
    w.key("name").string(d.spec->name);
    w.key("kind").string(kind_name(d.spec->kind));
    w.key("raw").unsigned_integer(d.raw);
    if (d.not_available) {
      w.key("value").null();
    } else {
      w.key("value").number(d.value);
    }
    w.key("unit").string(d.spec->unit);
    w.key("text").string(d.text);
    w.key("not_available").boolean(d.not_available);
    w.key("out_of_range").boolean(d.out_of_range);
    w.end_object();
  }
  w.end_array();
  w.key("problems").begin_array(true);
  for (const std::string& n : f.notes) {
    w.string(n);
  }
  w.end_array();
  if (!f.routes.empty()) {
    w.key("routes").begin_array();
    for (const RouteReport& r : f.routes) {
      w.begin_object(true);
      w.key("route_id").unsigned_integer(r.route_id);
      w.key("complete").boolean(r.complete);
      w.key("waypoints").unsigned_integer(r.waypoints);
      w.key("crc16").string("0x" + hex(r.crc_computed, 4));
      w.key("text").string(r.text);
      w.end_object();
    }
    w.end_array();
  }
  w.end_object();
}

void write_summary_json(JsonWriter& w, const Summary& s) {
  w.begin_object();
  w.key("frames").unsigned_integer(s.frames);
  w.key("decoded").unsigned_integer(s.decoded);
  w.key("duration_s").number(s.frames > 0 ? static_cast<double>(s.last_us - s.first_us) / 1e6 : 0.0, 6);
  integrity_json(w, s);
  w.key("error_frames").unsigned_integer(s.error_frames);
  w.key("remote_frames").unsigned_integer(s.remote_frames);
  w.key("unknown_id_frames").unsigned_integer(s.unknown_ids);
  w.key("not_available").unsigned_integer(s.not_available);
  w.key("out_of_range").unsigned_integer(s.out_of_range);
  w.key("time_backwards").unsigned_integer(s.time_backwards);
  w.key("recorder_drop_lines").unsigned_integer(s.recorder_drops);
  w.key("routes_complete").unsigned_integer(s.routes_complete);
  w.key("routes_failed").unsigned_integer(s.routes_failed);
  w.key("healthy").boolean(s.healthy());
  w.key("messages").begin_array();
  for (const MessageStats& m : s.per_message) {
    if (m.frames == 0) {
      continue;
    }
    w.begin_object(true);
    w.key("name").string(m.name);
    w.key("frames").unsigned_integer(m.frames);
    integrity_json(w, m);
    w.key("stale_at_end").boolean(m.stale_at_end);
    w.key("longest_gap_ms").number(static_cast<double>(m.longest_gap_us) / 1000.0, 3);
    w.end_object();
  }
  w.end_array();
  w.key("unknown_ids").begin_array();
  for (const auto& [id, n] : s.unknown) {
    const bool ext = (id & hal::kCanEffFlag) != 0U;
    w.begin_object(true)
        .key("id")
        .string(hex(id & hal::kCanEffMask, ext ? 8 : 3))
        .key("frames")
        .unsigned_integer(n)
        .end_object();
  }
  w.end_array();
  w.end_object();
}

}  // namespace uavexport::bus
