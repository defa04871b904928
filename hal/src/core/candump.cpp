// can-utils compact-frame and candump -L log-line parsing and formatting.
#include "hal/candump.hpp"

#include "hal/text_writer.hpp"

namespace hal::candump {
namespace {

[[nodiscard]] constexpr int hex_value(char c) noexcept {
  if (c >= '0' && c <= '9') {
    return c - '0';
  }
  if (c >= 'A' && c <= 'F') {
    return c - 'A' + 10;
  }
  if (c >= 'a' && c <= 'f') {
    return c - 'a' + 10;
  }
  return -1;
}
[[nodiscard]] constexpr bool is_blank(char c) noexcept { return c == ' ' || c == '\t'; }
[[nodiscard]] constexpr bool is_digit(char c) noexcept { return c >= '0' && c <= '9'; }

[[nodiscard]] bool frame_is_valid(const CanFrame& f) noexcept {
  if (f.len > kCanMaxDlc) {
    return false;
  }
  if (f.is_error()) {
    return !f.is_remote() && !f.is_extended() && (f.id & ~(kCanErrFlag | kCanEffMask)) == 0U;
  }
  if (f.is_extended()) {
    return (f.id & ~(kCanEffFlag | kCanRtrFlag | kCanEffMask)) == 0U;
  }
  return (f.id & ~(kCanRtrFlag | kCanSffMask)) == 0U;
}

void write_frame(TextWriter& w, const CanFrame& f) noexcept {
  if (f.is_error()) {
    w.hex(f.id & (kCanErrFlag | kCanEffMask), 8);
  } else if (f.is_extended()) {
    w.hex(f.id & kCanEffMask, 8);
  } else {
    w.hex(f.id & kCanSffMask, 3);
  }
  w.chr('#');
  if (f.is_remote()) {
    w.chr('R');
    if (f.len > 0U) {
      w.chr(static_cast<char>('0' + f.len));
    }
    return;
  }
  for (std::uint8_t i = 0; i < f.len; ++i) {
    w.hex(f.data[i], 2);
  }
}

}  // namespace

const char* to_string(ParseStatus s) noexcept {
  switch (s) {
    case ParseStatus::kOk: return "ok";
    case ParseStatus::kBlank: return "blank line";
    case ParseStatus::kComment: return "comment line";
    case ParseStatus::kNoTimestamp: return "line does not start with '(' timestamp";
    case ParseStatus::kBadTimestamp: return "timestamp is not (seconds.microseconds)";
    case ParseStatus::kTimestampNotSixDecimals: return "timestamp must have exactly 6 decimals";
    case ParseStatus::kTimestampOverflow: return "timestamp too large";
    case ParseStatus::kNoInterface: return "interface name missing";
    case ParseStatus::kInterfaceTooLong: return "interface name longer than 15 characters";
    case ParseStatus::kNoFrame: return "frame missing after interface name";
    case ParseStatus::kNoSeparator: return "frame has no '#' after the id";
    case ParseStatus::kBadIdLength: return "id must have 3 (11-bit) or 8 (29-bit) hex digits";
    case ParseStatus::kBadIdDigit: return "id contains a non-hex character";
    case ParseStatus::kIdOutOfRange: return "id out of range (11-bit above 7FF, or flag bits 30/31 set)";
    case ParseStatus::kBadDataDigit: return "data contains a non-hex character";
    case ParseStatus::kOddDataDigits: return "data has an odd number of hex digits";
    case ParseStatus::kTooManyDataBytes: return "more than 8 data bytes";
    case ParseStatus::kBadRemoteLength: return "remote frame length must be one digit 0..8";
    case ParseStatus::kRemoteErrorFrame: return "an error frame cannot be a remote request";
    case ParseStatus::kFdNotSupported: return "CAN FD frame ('##') not supported on this classic-CAN bus";
    case ParseStatus::kRawDlcNotSupported: return "raw DLC suffix ('_X') not supported";
    case ParseStatus::kTrailingGarbage: return "unexpected text after the frame";
  }
  return "unknown";
}

const char* to_string(FormatStatus s) noexcept {
  switch (s) {
    case FormatStatus::kOk: return "ok";
    case FormatStatus::kBufferTooSmall: return "buffer too small";
    case FormatStatus::kInvalidFrame: return "invalid frame (length or id flags)";
    case FormatStatus::kInvalidInterface: return "interface name empty, too long or with blanks";
  }
  return "unknown";
}

ParseStatus parse_frame(std::string_view t, CanFrame& out) noexcept {
  std::size_t hash = t.find('#');
  if (hash == std::string_view::npos) {
    return ParseStatus::kNoSeparator;
  }
  if (hash != 3U && hash != 8U) {
    return ParseStatus::kBadIdLength;
  }
  std::uint32_t idv = 0;
  for (std::size_t i = 0; i < hash; ++i) {
    const int h = hex_value(t[i]);
    if (h < 0) {
      return ParseStatus::kBadIdDigit;
    }
    idv = (idv << 4U) | static_cast<std::uint32_t>(h);
  }
  CanFrame f{};
  if (hash == 3U) {
    if (idv > kCanSffMask) {
      return ParseStatus::kIdOutOfRange;
    }
    f.id = idv;
  } else {
    if ((idv & (kCanEffFlag | kCanRtrFlag)) != 0U) {
      return ParseStatus::kIdOutOfRange;
    }
    // can-utils rule: an 8-digit id with bit 29 set is an error frame.
    f.id = (idv & kCanErrFlag) != 0U ? idv : (idv | kCanEffFlag);
  }
  std::size_t i = hash + 1U;
  if (i < t.size() && t[i] == '#') {
    return ParseStatus::kFdNotSupported;
  }
  if (i < t.size() && (t[i] == 'R' || t[i] == 'r')) {
    if (f.is_error()) {
      return ParseStatus::kRemoteErrorFrame;
    }
    f.id |= kCanRtrFlag;
    ++i;
    if (i < t.size()) {
      if (!is_digit(t[i]) || t[i] > '8' || i + 1U != t.size()) {
        return ParseStatus::kBadRemoteLength;
      }
      f.len = static_cast<std::uint8_t>(t[i] - '0');
    }
    out = f;
    return ParseStatus::kOk;
  }
  std::uint8_t n = 0;
  while (i < t.size()) {
    if (t[i] == '.') {  // optional separator before a byte (cansend)
      ++i;
      if (i >= t.size()) {
        break;
      }
    }
    if (t[i] == '_') {
      return ParseStatus::kRawDlcNotSupported;
    }
    const int hi = hex_value(t[i]);
    if (hi < 0) {
      return ParseStatus::kBadDataDigit;
    }
    if (i + 1U >= t.size()) {
      return ParseStatus::kOddDataDigits;
    }
    const int lo = hex_value(t[i + 1U]);
    if (lo < 0) {
      return t[i + 1U] == '.' || t[i + 1U] == '_' ? ParseStatus::kOddDataDigits : ParseStatus::kBadDataDigit;
    }
    if (n >= kCanMaxDlc) {
      return ParseStatus::kTooManyDataBytes;
    }
    f.data[n++] = static_cast<std::uint8_t>((hi << 4) | lo);
    i += 2U;
  }
  f.len = n;
  out = f;
  return ParseStatus::kOk;
}

ParseStatus parse_log_line(std::string_view line, LogRecord& out) noexcept {
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r' || is_blank(line.back()))) {
    line.remove_suffix(1);
  }
  std::size_t i = 0;
  while (i < line.size() && is_blank(line[i])) {
    ++i;
  }
  if (i == line.size()) {
    return ParseStatus::kBlank;
  }
  if (line[i] == '#') {
    return ParseStatus::kComment;
  }
  if (line[i] != '(') {
    return ParseStatus::kNoTimestamp;
  }
  ++i;
  // seconds
  std::uint64_t sec = 0;
  std::size_t digits = 0;
  while (i < line.size() && is_digit(line[i])) {
    if (digits == 19U) {
      return ParseStatus::kTimestampOverflow;
    }
    sec = sec * 10U + static_cast<std::uint64_t>(line[i] - '0');
    ++digits;
    ++i;
  }
  if (digits == 0U || i >= line.size() || line[i] != '.') {
    return ParseStatus::kBadTimestamp;
  }
  ++i;
  std::uint64_t usec = 0;
  std::size_t decimals = 0;
  while (i < line.size() && is_digit(line[i])) {
    if (decimals < 6U) {
      usec = usec * 10U + static_cast<std::uint64_t>(line[i] - '0');
    }
    ++decimals;
    ++i;
  }
  if (i >= line.size() || line[i] != ')') {
    return ParseStatus::kBadTimestamp;
  }
  if (decimals != 6U) {
    return ParseStatus::kTimestampNotSixDecimals;
  }
  constexpr std::uint64_t kMaxSec = (~0ULL - 999'999ULL) / 1'000'000ULL;
  if (sec > kMaxSec) {
    return ParseStatus::kTimestampOverflow;
  }
  ++i;
  // interface
  const std::size_t before_if = i;
  while (i < line.size() && is_blank(line[i])) {
    ++i;
  }
  if (i == before_if || i >= line.size()) {
    return i == before_if && i < line.size() ? ParseStatus::kBadTimestamp : ParseStatus::kNoInterface;
  }
  const std::size_t if_begin = i;
  while (i < line.size() && !is_blank(line[i])) {
    ++i;
  }
  const std::size_t if_len = i - if_begin;
  if (if_len > kMaxInterfaceLen) {
    return ParseStatus::kInterfaceTooLong;
  }
  // frame
  while (i < line.size() && is_blank(line[i])) {
    ++i;
  }
  if (i >= line.size()) {
    return ParseStatus::kNoFrame;
  }
  const std::size_t fr_begin = i;
  while (i < line.size() && !is_blank(line[i])) {
    ++i;
  }
  CanFrame f{};
  const ParseStatus fs = parse_frame(line.substr(fr_begin, i - fr_begin), f);
  if (fs != ParseStatus::kOk) {
    return fs;
  }
  // optional direction marker (candump -x)
  while (i < line.size() && is_blank(line[i])) {
    ++i;
  }
  char dir = 0;
  if (i < line.size()) {
    if ((line[i] == 'R' || line[i] == 'T') && i + 1U == line.size()) {
      dir = line[i];
    } else {
      return ParseStatus::kTrailingGarbage;
    }
  }
  out.time_us = sec * 1'000'000ULL + usec;
  out.iface = {};
  for (std::size_t k = 0; k < if_len; ++k) {
    out.iface[k] = line[if_begin + k];
  }
  out.iface_len = static_cast<std::uint8_t>(if_len);
  out.frame = f;
  out.direction = dir;
  return ParseStatus::kOk;
}

FormatStatus format_frame(const CanFrame& f, std::span<char> out, std::size_t& len) noexcept {
  len = 0;
  if (!frame_is_valid(f)) {
    return FormatStatus::kInvalidFrame;
  }
  TextWriter w(out);
  write_frame(w, f);
  if (w.overflow()) {
    return FormatStatus::kBufferTooSmall;
  }
  len = w.size();
  return FormatStatus::kOk;
}

FormatStatus format_log_line(std::uint64_t time_us, std::string_view iface, const CanFrame& f, std::span<char> out,
                             std::size_t& len) noexcept {
  len = 0;
  if (iface.empty() || iface.size() > kMaxInterfaceLen) {
    return FormatStatus::kInvalidInterface;
  }
  for (char c : iface) {
    if (is_blank(c) || c == '\n' || c == '\r' || c == '\0') {
      return FormatStatus::kInvalidInterface;
    }
  }
  if (!frame_is_valid(f)) {
    return FormatStatus::kInvalidFrame;
  }
  TextWriter w(out);
  w.chr('(');
  w.u64(time_us / 1'000'000ULL, 10);
  w.chr('.');
  w.u64(time_us % 1'000'000ULL, 6);
  w.str(") ");
  w.str(iface);
  w.chr(' ');
  write_frame(w, f);
  if (w.overflow()) {
    return FormatStatus::kBufferTooSmall;
  }
  len = w.size();
  return FormatStatus::kOk;
}

}  // namespace hal::candump
