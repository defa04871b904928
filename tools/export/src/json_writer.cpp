#include "export/json_writer.hpp"

#include <cmath>
#include <stdexcept>

#include "export/format.hpp"

namespace uavexport {
namespace {

// Length of the valid UTF-8 sequence starting at s[i], 0 if invalid.
std::size_t utf8_sequence_length(std::string_view s, std::size_t i) {
  const auto b0 = static_cast<unsigned char>(s[i]);
  std::size_t len = 0;
  std::uint32_t cp = 0;
  if (b0 < 0x80U) {
    return 1;
  }
  if ((b0 & 0xE0U) == 0xC0U) {
    len = 2;
    cp = b0 & 0x1FU;
  } else if ((b0 & 0xF0U) == 0xE0U) {
    len = 3;
    cp = b0 & 0x0FU;
  } else if ((b0 & 0xF8U) == 0xF0U) {
    len = 4;
    cp = b0 & 0x07U;
  } else {
    return 0;
  }
  if (i + len > s.size()) {
    return 0;
  }
  for (std::size_t k = 1; k < len; ++k) {
    const auto b = static_cast<unsigned char>(s[i + k]);
    if ((b & 0xC0U) != 0x80U) {
      return 0;
    }
    cp = (cp << 6U) | (b & 0x3FU);
  }
  // Reject overlong forms, surrogates and values above U+10FFFF.
  const bool overlong = (len == 2 && cp < 0x80U) || (len == 3 && cp < 0x800U) || (len == 4 && cp < 0x10000U);
  if (overlong || (cp >= 0xD800U && cp <= 0xDFFFU) || cp > 0x10FFFFU) {
    return 0;
  }
  return len;
}

}  // namespace

std::string json_quote(std::string_view text) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(text.size() + 2);
  out.push_back('"');
  std::size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x80U) {
      const std::size_t n = utf8_sequence_length(text, i);
      if (n == 0) {
        out += "\\ufffd";
        ++i;
      } else {
        out.append(text.substr(i, n));
        i += n;
      }
      continue;
    }
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\f':
        out += "\\f";
        break;
      default:
        if (c < 0x20U || c == 0x7FU) {
          out += "\\u00";
          out.push_back(kHex[c >> 4U]);
          out.push_back(kHex[c & 0x0FU]);
        } else {
          out.push_back(static_cast<char>(c));
        }
    }
    ++i;
  }
  out.push_back('"');
  return out;
}

JsonWriter::JsonWriter(int indent) : indent_(indent < 0 ? 0 : indent) {}

void JsonWriter::newline_indent(std::size_t depth) {
  if (indent_ == 0) {
    return;
  }
  out_.push_back('\n');
  out_.append(depth * static_cast<std::size_t>(indent_), ' ');
}

void JsonWriter::before_value() {
  if (done_) {
    throw std::logic_error("JsonWriter: document already complete");
  }
  if (stack_.empty()) {
    return;
  }
  Level& top = stack_.back();
  if (top.is_object) {
    if (!top.expecting_value) {
      throw std::logic_error("JsonWriter: value inside an object needs a key first");
    }
    top.expecting_value = false;
    return;
  }
  next_item(top);
}

void JsonWriter::next_item(Level& top) {
  if (!top.empty) {
    out_.push_back(',');
    if (top.one_line || indent_ == 0) {
      out_.push_back(' ');
    }
  }
  if (!top.one_line) {
    newline_indent(stack_.size());
  }
  top.empty = false;
}

JsonWriter& JsonWriter::key(std::string_view name) {
  if (stack_.empty() || !stack_.back().is_object || stack_.back().expecting_value) {
    throw std::logic_error("JsonWriter: key outside an object or twice in a row");
  }
  Level& top = stack_.back();
  next_item(top);
  out_ += json_quote(name);
  out_ += ": ";
  top.expecting_value = true;
  return *this;
}

JsonWriter& JsonWriter::begin_object(bool one_line) { return open(true, one_line); }

JsonWriter& JsonWriter::begin_array(bool one_line) { return open(false, one_line); }

JsonWriter& JsonWriter::open(bool is_object, bool one_line) {
  before_value();
  // A container inside a one-line container is on that line too.
  const bool inherited = !stack_.empty() && stack_.back().one_line;
  stack_.push_back(Level{is_object, one_line || inherited});
  out_.push_back(is_object ? '{' : '[');
  return *this;
}

JsonWriter& JsonWriter::close(bool is_object) {
  if (stack_.empty() || stack_.back().is_object != is_object || stack_.back().expecting_value) {
    throw std::logic_error("JsonWriter: unbalanced end_object/end_array");
  }
  const Level top = stack_.back();
  stack_.pop_back();
  if (!top.empty && !top.one_line) {
    newline_indent(stack_.size());
  }
  out_.push_back(is_object ? '}' : ']');
  if (stack_.empty()) {
    done_ = true;
  }
  return *this;
}

JsonWriter& JsonWriter::end_object() {
  return close(true);
}
JsonWriter& JsonWriter::end_array() {
  return close(false);
}

JsonWriter& JsonWriter::string(std::string_view text) {
  before_value();
  out_ += json_quote(text);
  done_ = stack_.empty();
  return *this;
}

JsonWriter& JsonWriter::boolean(bool v) {
  before_value();
  out_ += v ? "true" : "false";
  done_ = stack_.empty();
  return *this;
}

JsonWriter& JsonWriter::integer(std::int64_t v) {
  before_value();
  out_ += std::to_string(v);
  done_ = stack_.empty();
  return *this;
}

JsonWriter& JsonWriter::unsigned_integer(std::uint64_t v) {
  before_value();
  out_ += std::to_string(v);
  done_ = stack_.empty();
  return *this;
}

JsonWriter& JsonWriter::number(double v, int decimals) {
  before_value();
  out_ += std::isfinite(v) ? fixed(v, decimals) : std::string("null");
  done_ = stack_.empty();
  return *this;
}

JsonWriter& JsonWriter::number(double v) {
  before_value();
  out_ += std::isfinite(v) ? shortest(v) : std::string("null");
  done_ = stack_.empty();
  return *this;
}

JsonWriter& JsonWriter::null() {
  before_value();
  out_ += "null";
  done_ = stack_.empty();
  return *this;
}

const std::string& JsonWriter::str() const {
  if (!done_ || !stack_.empty()) {
    throw std::logic_error("JsonWriter: document is not complete");
  }
  return out_;
}

}  // namespace uavexport
