#pragma once
// Streaming JSON writer for the host tools' --json output and GeoJSON.
// Output is deterministic: keys are written in call order, numbers through
// export/format.hpp. Misuse (a value where a key is needed, unbalanced
// containers, str() on an unfinished document) throws std::logic_error,
// because it is a programming error, not bad input.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace uavexport {

// JSON string literal with quotes. Control characters are escaped; invalid
// UTF-8 bytes become U+FFFD so the output is always valid JSON.
[[nodiscard]] std::string json_quote(std::string_view text);

class JsonWriter {
 public:
  // indent = spaces per level; 0 writes everything on one line.
  explicit JsonWriter(int indent = 2);

  // `one_line` writes this container (and everything inside it) on one line,
  // e.g. coordinate triples.
  JsonWriter& begin_object(bool one_line = false);
  JsonWriter& end_object();
  JsonWriter& begin_array(bool one_line = false);
  JsonWriter& end_array();

  JsonWriter& key(std::string_view name);
  JsonWriter& string(std::string_view text);
  JsonWriter& boolean(bool v);
  JsonWriter& integer(std::int64_t v);
  JsonWriter& unsigned_integer(std::uint64_t v);
  // Fixed decimals; NaN and infinities are written as null (JSON has no NaN).
  JsonWriter& number(double v, int decimals);
  // Shortest round-trip form; NaN and infinities are written as null.
  JsonWriter& number(double v);
  JsonWriter& null();

  // Whole document; throws std::logic_error unless exactly one complete value was written.
  [[nodiscard]] const std::string& str() const;

 private:
  struct Level {
    bool is_object;
    bool one_line;
    bool empty = true;
    bool expecting_value = false;  // objects: a key was written
  };
  void before_value();
  // The separator and line break before the next member or element of `top`.
  void next_item(Level& top);
  void newline_indent(std::size_t depth);
  JsonWriter& open(bool is_object, bool one_line);
  JsonWriter& close(bool is_object);

  int indent_;
  std::string out_;
  std::vector<Level> stack_;
  bool done_ = false;
};

}  // namespace uavexport
