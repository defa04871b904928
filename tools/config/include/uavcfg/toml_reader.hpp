#pragma once
// Checked TOML access for profile and scenario files (host tools and init
// only; never linked into the flight loop). Every error names the file and
// the dotted key, and TableReader::finish() rejects keys nobody asked for,
// so a misspelt key is an error instead of a silently ignored setting.
#include <array>
#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace toml {
inline namespace v3 {
class table;
class node;
}
}  // namespace toml

namespace uavcfg {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class TableReader {
 public:
  // `prefix` is the dotted path of this table inside the file ("" = root).
  TableReader(const toml::table& table, std::string file, std::string prefix);

  [[nodiscard]] bool has(std::string_view key) const;

  // Numbers accept TOML integers and floats; they must be finite.
  [[nodiscard]] double number(std::string_view key);
  [[nodiscard]] double number_in(std::string_view key, double lo, double hi);
  [[nodiscard]] std::optional<double> optional_number(std::string_view key);
  [[nodiscard]] std::optional<double> optional_number_in(std::string_view key, double lo, double hi);
  [[nodiscard]] std::int64_t integer_in(std::string_view key, std::int64_t lo, std::int64_t hi);
  [[nodiscard]] std::optional<std::int64_t> optional_integer_in(std::string_view key, std::int64_t lo,
                                                                std::int64_t hi);
  [[nodiscard]] std::string string(std::string_view key);
  [[nodiscard]] std::optional<std::string> optional_string(std::string_view key);
  [[nodiscard]] std::optional<bool> optional_boolean(std::string_view key);
  // Fixed-length numeric array, e.g. x_m = [0, 8000].
  [[nodiscard]] std::vector<double> number_array(std::string_view key, std::size_t expected_len);
  [[nodiscard]] std::optional<std::vector<double>> optional_number_array(std::string_view key,
                                                                         std::size_t expected_len);

  [[nodiscard]] TableReader table(std::string_view key);
  [[nodiscard]] std::optional<TableReader> optional_table(std::string_view key);
  // [[name]] arrays of tables; empty when absent.
  [[nodiscard]] std::vector<TableReader> array_of_tables(std::string_view key);

  // Throws if any key of this table was never read (sub-tables must be
  // finished by their own readers).
  void finish() const;

  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] std::string key_path(std::string_view key) const;
  // Error helper for checks made by the caller ("impossible value").
  [[noreturn]] void fail(std::string_view key, std::string_view reason) const;

 private:
  // The key's node, marked as read; nullptr when the key is absent.
  const toml::node* take(std::string_view key);
  const toml::table* table_;
  std::string file_;
  std::string prefix_;
  std::shared_ptr<std::map<std::string, bool>> used_;
};

// Parses a TOML file; syntax errors become ConfigError with line and column.
class Document {
 public:
  // Reads and parses the file; ConfigError with the OS reason when it cannot
  // be read (missing, a directory, no permission) or with line and column
  // when it is not TOML.
  explicit Document(const std::string& path);
  // Parses `text` as if it were the file `name` (fuzzing, tests).
  [[nodiscard]] static Document from_text(const std::string& name, std::string_view text);
  ~Document();
  Document(Document&&) noexcept;
  Document& operator=(Document&&) noexcept;
  [[nodiscard]] TableReader root() const;
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  Document() = default;
  void parse(std::string_view text);
  std::string path_;
  std::unique_ptr<toml::table> table_;
};

// Resolves `relative` against the directory of `base_file` unless it is
// absolute or exists as given relative to the working directory.
[[nodiscard]] std::string resolve_relative(const std::string& base_file, const std::string& relative);

}  // namespace uavcfg
