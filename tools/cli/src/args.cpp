#include "uavcli/args.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <iostream>

namespace uavcli {

Args::Args(int argc, char** argv, std::set<std::string> value_options, std::set<std::string> flag_options) {
  for (int i = 0; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      help_ = true;
      continue;
    }
    if (a.size() > 2 && a.rfind("--", 0) == 0) {
      std::string name = a.substr(2);
      std::optional<std::string> inline_value;
      if (auto eq = name.find('='); eq != std::string::npos) {
        inline_value = name.substr(eq + 1);
        name = name.substr(0, eq);
      }
      if (value_options.count(name) != 0U) {
        if (inline_value) {
          values_.emplace_back(name, *inline_value);
        } else if (i + 1 < argc) {
          values_.emplace_back(name, argv[++i]);
        } else {
          throw UsageError("option --" + name + " needs a value");
        }
      } else if (flag_options.count(name) != 0U) {
        if (inline_value) {
          throw UsageError("option --" + name + " takes no value");
        }
        flags_set_.insert(name);
      } else {
        throw UsageError("unknown option --" + name);
      }
    } else if (a == "-") {
      positional_.push_back(a);
    } else if (!a.empty() && a[0] == '-' && a.size() > 1 && !(std::isdigit(static_cast<unsigned char>(a[1])) != 0)) {
      throw UsageError("unknown option " + a);
    } else {
      positional_.push_back(a);
    }
  }
}

bool Args::flag(const std::string& name) const { return flags_set_.count(name) != 0U; }

std::string Args::required(const std::string& name) const {
  auto v = value(name);
  if (!v || v->empty()) {
    throw UsageError("--" + name + " is required");
  }
  return *v;
}

std::optional<std::string> Args::value(const std::string& name) const {
  std::optional<std::string> out;
  int seen = 0;
  for (const auto& [k, v] : values_) {
    if (k == name) {
      out = v;
      ++seen;
    }
  }
  if (seen > 1) {
    throw UsageError("option --" + name + " given more than once");
  }
  return out;
}

std::optional<double> Args::number(const std::string& name) const {
  auto v = value(name);
  if (!v) {
    return std::nullopt;
  }
  return parse_number(*v, "--" + name);
}

std::optional<std::int64_t> Args::integer(const std::string& name) const {
  auto v = value(name);
  if (!v) {
    return std::nullopt;
  }
  return parse_integer(*v, "--" + name);
}

std::optional<double> Args::number_in(const std::string& name, double lo, double hi,
                                      const std::string& message) const {
  auto v = number(name);
  if (v && !(*v >= lo && *v <= hi)) {
    throw UsageError(message);
  }
  return v;
}

std::optional<std::int64_t> Args::integer_in(const std::string& name, std::int64_t lo, std::int64_t hi,
                                             const std::string& message) const {
  auto v = integer(name);
  if (v && (*v < lo || *v > hi)) {
    throw UsageError(message);
  }
  return v;
}

void Args::expect_positional(std::size_t min, std::size_t max, const std::string& what) const {
  if (positional_.size() < min) {
    throw UsageError("missing " + what);
  }
  if (positional_.size() > max) {
    throw UsageError("unexpected argument '" + positional_[max] + "'");
  }
}

void Args::exclusive(const std::string& a, const std::string& b) const {
  const bool has_a = value(a).has_value() || flag(a);
  const bool has_b = value(b).has_value() || flag(b);
  if (has_a && has_b) {
    throw UsageError("--" + a + " and --" + b + " cannot be used together");
  }
}

double parse_number(const std::string& text, const std::string& option) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end == nullptr || *end != '\0' || errno != 0 || !std::isfinite(v)) {
    throw UsageError(option + ": '" + text + "' is not a finite number");
  }
  return v;
}

std::int64_t parse_integer(const std::string& text, const std::string& option) {
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || end == nullptr || *end != '\0' || errno != 0) {
    throw UsageError(option + ": '" + text + "' is not an integer");
  }
  return static_cast<std::int64_t>(v);
}

int run_reporting_errors(const std::string& program, const std::function<int()>& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    std::cerr << program << ": error: " << e.what() << "\n(see " << program << " --help)\n";
  } catch (const std::exception& e) {  // ConfigError, LogError and the rest: the message says it all
    std::cerr << program << ": error: " << e.what() << "\n";
  }
  return 2;
}

}  // namespace uavcli
