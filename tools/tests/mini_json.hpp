#pragma once
// A small, strict JSON reader for the tests (RFC 8259 subset: everything
// except surrogate-pair \u escapes, which the writers under test never emit).
// Any syntax error throws std::runtime_error, so parsing is itself a check.
#include <cctype>
#include <cstdlib>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "mini_cursor.hpp"

namespace minijson {

struct Value {
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject } type = Type::kNull;
  bool b = false;
  double n = 0.0;
  std::string s;
  std::vector<Value> a;
  std::vector<std::pair<std::string, Value>> o;  // keeps key order

  [[nodiscard]] bool is_null() const { return type == Type::kNull; }
  [[nodiscard]] const Value& operator[](const std::string& k) const {
    if (type != Type::kObject) {
      throw std::runtime_error("not an object (looking for key " + k + ")");
    }
    for (const auto& [key, v] : o) {
      if (key == k) {
        return v;
      }
    }
    throw std::runtime_error("no key " + k);
  }
  [[nodiscard]] bool has(const std::string& k) const {
    if (type != Type::kObject) {
      return false;
    }
    for (const auto& kv : o) {
      if (kv.first == k) {
        return true;
      }
    }
    return false;
  }
  [[nodiscard]] const Value& operator[](std::size_t i) const {
    if (type != Type::kArray || i >= a.size()) {
      throw std::runtime_error("array index out of range");
    }
    return a[i];
  }
  [[nodiscard]] double num() const {
    if (type != Type::kNumber) {
      throw std::runtime_error("not a number");
    }
    return n;
  }
  [[nodiscard]] const std::string& str() const {
    if (type != Type::kString) {
      throw std::runtime_error("not a string");
    }
    return s;
  }
  [[nodiscard]] std::size_t size() const { return type == Type::kArray ? a.size() : o.size(); }
};

class Parser : minitext::Cursor {
 public:
  explicit Parser(const std::string& t) : Cursor(t, "JSON") {}
  Value parse() {
    Value v = value();
    skip_ws();
    expect_end("trailing characters");
    return v;
  }

 private:
  // The character a one-letter escape stands for ('\0' for 'u' and bad escapes).
  static char unescaped(char e) {
    static constexpr std::pair<char, char> kEscapes[] = {{'"', '"'},  {'\\', '\\'}, {'/', '/'},  {'b', '\b'},
                                                         {'f', '\f'}, {'n', '\n'},   {'r', '\r'}, {'t', '\t'}};
    for (const auto& [letter, c] : kEscapes) {
      if (letter == e) {
        return c;
      }
    }
    return '\0';
  }
  // The members of an object or the elements of an array, up to `close`:
  // `member` reads one; they are separated by ','.
  template <class Member>
  void members(char close, Member member) {
    ++p_;
    skip_ws();
    if (t_[p_] == close) {
      ++p_;
      return;
    }
    for (;;) {
      member();
      skip_ws();
      if (t_[p_] == ',') {
        ++p_;
        continue;
      }
      if (t_[p_] == close) {
        ++p_;
        return;
      }
      fail(std::string("expected ',' or '") + close + "'");
    }
  }
  bool digit() const { return p_ < t_.size() && std::isdigit(static_cast<unsigned char>(t_[p_])) != 0; }
  void digits() {
    while (digit()) {
      ++p_;
    }
  }
  std::string string() {
    if (t_[p_] != '"') {
      fail("expected string");
    }
    ++p_;
    std::string out;
    while (p_ < t_.size() && t_[p_] != '"') {
      const auto c = static_cast<unsigned char>(t_[p_]);
      if (c < 0x20U) {
        fail("raw control character in string");
      }
      if (c == '\\') {
        ++p_;
        if (p_ >= t_.size()) {
          fail("bad escape");
        }
        const char e = t_[p_];
        if (const char plain = unescaped(e); plain != '\0') {
          out.push_back(plain);
        } else if (e == 'u') {
          if (p_ + 4 >= t_.size()) {
            fail("short \\u escape");
          }
          const unsigned long cp = std::strtoul(t_.substr(p_ + 1, 4).c_str(), nullptr, 16);
          if (cp < 0x80) {
            out.push_back(static_cast<char>(cp));
          } else if (cp < 0x800) {
            out.push_back(static_cast<char>(0xC0 | (cp >> 6)));
            out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
          } else {
            out.push_back(static_cast<char>(0xE0 | (cp >> 12)));
            out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
            out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
          }
          p_ += 4;
        } else {
          fail("bad escape");
        }
        ++p_;
      } else {
        out.push_back(static_cast<char>(c));
        ++p_;
      }
    }
    if (p_ >= t_.size()) {
      fail("unterminated string");
    }
    ++p_;
    return out;
  }
  Value value() {
    skip_ws();
    if (p_ >= t_.size()) {
      fail("unexpected end");
    }
    Value v;
    const char c = t_[p_];
    if (c == '{') {
      v.type = Value::Type::kObject;
      members('}', [&] {
        skip_ws();
        std::string k = string();
        skip_ws();
        if (t_[p_] != ':') {
          fail("expected ':'");
        }
        ++p_;
        v.o.emplace_back(std::move(k), value());
      });
      return v;
    }
    if (c == '[') {
      v.type = Value::Type::kArray;
      members(']', [&] { v.a.push_back(value()); });
      return v;
    }
    if (c == '"') {
      v.type = Value::Type::kString;
      v.s = string();
      return v;
    }
    if (take("true")) {
      v.type = Value::Type::kBool;
      v.b = true;
      return v;
    }
    if (take("false")) {
      v.type = Value::Type::kBool;
      return v;
    }
    if (take("null")) {
      return v;
    }
    // Number: -?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?
    const std::size_t b = p_;
    if (t_[p_] == '-') {
      ++p_;
    }
    if (!digit()) {
      fail("bad value");
    }
    if (t_[p_] == '0' && p_ + 1 < t_.size() && std::isdigit(static_cast<unsigned char>(t_[p_ + 1])) != 0) {
      fail("leading zero");
    }
    digits();
    if (p_ < t_.size() && t_[p_] == '.') {
      ++p_;
      if (!digit()) {
        fail("digit expected after '.'");
      }
      digits();
    }
    if (p_ < t_.size() && (t_[p_] == 'e' || t_[p_] == 'E')) {
      ++p_;
      if (p_ < t_.size() && (t_[p_] == '+' || t_[p_] == '-')) {
        ++p_;
      }
      digits();
    }
    v.type = Value::Type::kNumber;
    v.n = std::strtod(t_.substr(b, p_ - b).c_str(), nullptr);
    return v;
  }
};

inline Value parse(const std::string& text) {
  return Parser(text).parse();
}

}  // namespace minijson
