#pragma once
// Minimal, strict command-line parsing shared by the host executables.
// Options are "--name value" or "--name=value"; flags are "--name". Unknown
// options, missing values and malformed numbers throw UsageError, which main()
// turns into a one-line message and exit status 2.
#include <cstdint>
#include <functional>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace uavcli {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Args {
 public:
  // `value_options` take a value; `flag_options` do not. Names without "--".
  Args(int argc, char** argv, std::set<std::string> value_options, std::set<std::string> flag_options);

  [[nodiscard]] bool help_requested() const { return help_; }
  [[nodiscard]] bool flag(const std::string& name) const;
  [[nodiscard]] std::optional<std::string> value(const std::string& name) const;
  // The value of an option that must be given, and not empty ("--name is required").
  [[nodiscard]] std::string required(const std::string& name) const;
  [[nodiscard]] std::optional<double> number(const std::string& name) const;
  [[nodiscard]] std::optional<std::int64_t> integer(const std::string& name) const;
  // The option's value when given; throws UsageError(message) unless it lies
  // in [lo, hi] (NaN never does).
  [[nodiscard]] std::optional<double> number_in(const std::string& name, double lo, double hi,
                                                const std::string& message) const;
  [[nodiscard]] std::optional<std::int64_t> integer_in(const std::string& name, std::int64_t lo, std::int64_t hi,
                                                       const std::string& message) const;
  [[nodiscard]] const std::vector<std::string>& positional() const { return positional_; }
  // Throws unless 'min'..'max' positional arguments were given.
  void expect_positional(std::size_t min, std::size_t max, const std::string& what) const;
  // Throws if two mutually exclusive options were both given.
  void exclusive(const std::string& a, const std::string& b) const;

 private:
  std::set<std::string> flags_set_;
  std::vector<std::pair<std::string, std::string>> values_;
  std::vector<std::string> positional_;
  bool help_ = false;
};

// Parses a finite double; throws UsageError naming the option.
[[nodiscard]] double parse_number(const std::string& text, const std::string& option);
[[nodiscard]] std::int64_t parse_integer(const std::string& text, const std::string& option);

// Runs a program's body and reports what it throws the one way every host
// tool does: "<program>: error: <what>" on stderr, a usage error followed by
// "(see <program> --help)". Returns the body's status, or 2 after an error.
[[nodiscard]] int run_reporting_errors(const std::string& program, const std::function<int()>& body);

}  // namespace uavcli
