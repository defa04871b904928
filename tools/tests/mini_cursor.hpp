#pragma once
// The text cursor of the tests' small strict readers (mini_json.hpp,
// mini_xml.hpp): the text and the offset in it, white space, literal
// prefixes, and the one error form "<FORMAT> error at offset N: why".
#include <cstddef>
#include <stdexcept>
#include <string>

namespace minitext {

class Cursor {
 protected:
  Cursor(const std::string& text, const char* format) : t_(text), format_(format) {}

  [[noreturn]] void fail(const std::string& why) const {
    throw std::runtime_error(std::string(format_) + " error at offset " + std::to_string(p_) + ": " + why);
  }
  void skip_ws() {
    while (p_ < t_.size() && (t_[p_] == ' ' || t_[p_] == '\n' || t_[p_] == '\t' || t_[p_] == '\r')) {
      ++p_;
    }
  }
  [[nodiscard]] bool starts(const char* w) const {
    return t_.compare(p_, std::char_traits<char>::length(w), w) == 0;
  }
  // The document must end here (nothing but what the caller skipped follows).
  void expect_end(const std::string& why) const {
    if (p_ != t_.size()) {
      fail(why);
    }
  }
  // Steps over `w` when the text goes on with it.
  bool take(const char* w) {
    if (!starts(w)) {
      return false;
    }
    p_ += std::char_traits<char>::length(w);
    return true;
  }

  const std::string& t_;
  std::size_t p_ = 0;

 private:
  const char* format_;
};

}  // namespace minitext
