#include "uavcfg/toml_reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <toml++/toml.h>

namespace uavcfg {

namespace {
// Scenario, profile and fault files are a few kB; a larger file is a wrong
// path (a log, a binary), and reading it whole would only waste memory.
constexpr std::size_t kMaxFileBytes = 16U * 1024U * 1024U;

std::string describe_type(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date/time";
  }
}
}  // namespace

TableReader::TableReader(const toml::table& table, std::string file, std::string prefix)
    : table_(&table), file_(std::move(file)), prefix_(std::move(prefix)),
      used_(std::make_shared<std::map<std::string, bool>>()) {
  for (const auto& [k, v] : table) {
    (*used_)[std::string(k.str())] = false;
  }
}

std::string TableReader::key_path(std::string_view key) const {
  return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key);
}

void TableReader::fail(std::string_view key, std::string_view reason) const {
  std::ostringstream os;
  os << file_ << ": key '" << key_path(key) << "': " << reason;
  throw ConfigError(os.str());
}

bool TableReader::has(std::string_view key) const { return table_->contains(key); }

static double as_number(const TableReader& r, std::string_view key, const toml::node& n) {
  double v = 0.0;
  if (auto i = n.as_integer()) {
    v = static_cast<double>(i->get());
  } else if (auto f = n.as_floating_point()) {
    v = f->get();
  } else {
    r.fail(key, "expected a number, found " + describe_type(n));
  }
  if (!std::isfinite(v)) {
    r.fail(key, "must be finite");
  }
  return v;
}

const toml::node* TableReader::take(std::string_view key) {
  const toml::node* n = table_->get(key);
  if (n != nullptr) {
    (*used_)[std::string(key)] = true;
  }
  return n;
}

namespace {
// The required form of every optional read: the value, or "missing (required ...)".
template <class T>
T required(const TableReader& r, std::optional<T> v, std::string_view key, std::string_view what) {
  if (!v) {
    r.fail(key, "missing (required " + std::string(what) + ")");
  }
  return std::move(*v);
}

template <class T>
void check_range(const TableReader& r, std::string_view key, T v, T lo, T hi) {
  if (v < lo || v > hi) {
    std::ostringstream os;
    os << "value " << v << " is outside the allowed range [" << lo << ", " << hi << "]";
    r.fail(key, os.str());
  }
}

// A TOML value of type T (std::int64_t, std::string, bool), or a failure naming what was expected.
template <class T>
T value_of(const TableReader& r, std::string_view key, const toml::node& n, std::string_view expected) {
  auto v = n.as<T>();
  if (!v) {
    r.fail(key, "expected " + std::string(expected) + ", found " + describe_type(n));
  }
  return v->get();
}
}  // namespace

std::optional<double> TableReader::optional_number(std::string_view key) {
  const toml::node* n = take(key);
  if (n == nullptr) {
    return std::nullopt;
  }
  return as_number(*this, key, *n);
}

double TableReader::number(std::string_view key) { return required(*this, optional_number(key), key, "number"); }

std::optional<double> TableReader::optional_number_in(std::string_view key, double lo, double hi) {
  auto v = optional_number(key);
  if (v) {
    check_range(*this, key, *v, lo, hi);
  }
  return v;
}

double TableReader::number_in(std::string_view key, double lo, double hi) {
  return required(*this, optional_number_in(key, lo, hi), key, "number");
}

std::optional<std::int64_t> TableReader::optional_integer_in(std::string_view key, std::int64_t lo,
                                                             std::int64_t hi) {
  const toml::node* n = take(key);
  if (n == nullptr) {
    return std::nullopt;
  }
  const auto v = value_of<std::int64_t>(*this, key, *n, "an integer");
  check_range(*this, key, v, lo, hi);
  return v;
}

std::int64_t TableReader::integer_in(std::string_view key, std::int64_t lo, std::int64_t hi) {
  return required(*this, optional_integer_in(key, lo, hi), key, "integer");
}

std::optional<std::string> TableReader::optional_string(std::string_view key) {
  const toml::node* n = take(key);
  if (n == nullptr) {
    return std::nullopt;
  }
  return value_of<std::string>(*this, key, *n, "a string");
}

std::string TableReader::string(std::string_view key) { return required(*this, optional_string(key), key, "string"); }

std::optional<bool> TableReader::optional_boolean(std::string_view key) {
  const toml::node* n = take(key);
  if (n == nullptr) {
    return std::nullopt;
  }
  return value_of<bool>(*this, key, *n, "true or false");
}

std::optional<std::vector<double>> TableReader::optional_number_array(std::string_view key,
                                                                      std::size_t expected_len) {
  const toml::node* n = take(key);
  if (n == nullptr) {
    return std::nullopt;
  }
  auto a = n->as_array();
  if (!a) {
    fail(key, "expected an array of " + std::to_string(expected_len) + " numbers, found " + describe_type(*n));
  }
  if (a->size() != expected_len) {
    fail(key, "expected " + std::to_string(expected_len) + " numbers, found " + std::to_string(a->size()));
  }
  std::vector<double> out;
  out.reserve(expected_len);
  for (std::size_t i = 0; i < a->size(); ++i) {
    out.push_back(as_number(*this, std::string(key) + "[" + std::to_string(i) + "]", *a->get(i)));
  }
  return out;
}

std::vector<double> TableReader::number_array(std::string_view key, std::size_t expected_len) {
  return required(*this, optional_number_array(key, expected_len), key,
                  "array of " + std::to_string(expected_len) + " numbers");
}

std::optional<TableReader> TableReader::optional_table(std::string_view key) {
  const toml::node* n = take(key);
  if (n == nullptr) {
    return std::nullopt;
  }
  auto t = n->as_table();
  if (!t) {
    fail(key, "expected a table, found " + describe_type(*n));
  }
  return TableReader(*t, file_, key_path(key));
}

TableReader TableReader::table(std::string_view key) {
  return required(*this, optional_table(key), key, "table [" + key_path(key) + "]");
}

std::vector<TableReader> TableReader::array_of_tables(std::string_view key) {
  std::vector<TableReader> out;
  const toml::node* n = take(key);
  if (n == nullptr) {
    return out;
  }
  auto a = n->as_array();
  if (!a || !a->is_array_of_tables()) {
    fail(key, "expected an array of tables ([[" + key_path(key) + "]])");
  }
  for (std::size_t i = 0; i < a->size(); ++i) {
    out.emplace_back(*a->get(i)->as_table(), file_, key_path(key) + "[" + std::to_string(i) + "]");
  }
  return out;
}

void TableReader::finish() const {
  std::string unknown;
  for (const auto& [k, used] : *used_) {
    if (!used) {
      unknown += (unknown.empty() ? "" : ", ") + std::string("'") + key_path(k) + "'";
    }
  }
  if (!unknown.empty()) {
    throw ConfigError(file_ + ": unknown key(s) " + unknown);
  }
}

Document::Document(const std::string& path) : path_(path) {
  // Read the file here, not through toml::parse_file: a directory or an
  // unreadable file is then an error with the operating system's reason, not
  // an empty document (a directory read as no faults at all).
  std::string text;
  {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
      throw ConfigError(path + ": cannot read: " + std::strerror(errno));
    }
    struct stat st {};
    if (::fstat(fd, &st) != 0 || S_ISDIR(st.st_mode)) {
      const int err = S_ISDIR(st.st_mode) ? EISDIR : errno;
      ::close(fd);
      throw ConfigError(path + ": cannot read: " + std::strerror(err));
    }
    char buf[8192];
    for (;;) {
      const ssize_t n = ::read(fd, buf, sizeof buf);
      if (n > 0) {
        text.append(buf, static_cast<std::size_t>(n));
        if (text.size() > kMaxFileBytes) {
          ::close(fd);
          throw ConfigError(path + ": larger than " + std::to_string(kMaxFileBytes) + " bytes: not a configuration file");
        }
      } else if (n == 0) {
        break;
      } else if (errno != EINTR) {
        const int err = errno;
        ::close(fd);
        throw ConfigError(path + ": cannot read: " + std::strerror(err));
      }
    }
    ::close(fd);
  }
  parse(text);
}

Document Document::from_text(const std::string& name, std::string_view text) {
  Document d;
  d.path_ = name;
  d.parse(text);
  return d;
}

void Document::parse(std::string_view text) {
  try {
    table_ = std::make_unique<toml::table>(toml::parse(text, path_));
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << path_ << ":" << e.source().begin.line << ":" << e.source().begin.column << ": TOML syntax error: "
       << e.description();
    throw ConfigError(os.str());
  }
}

Document::~Document() = default;
Document::Document(Document&&) noexcept = default;
Document& Document::operator=(Document&&) noexcept = default;

TableReader Document::root() const { return TableReader(*table_, path_, ""); }

std::string resolve_relative(const std::string& base_file, const std::string& relative) {
  namespace fs = std::filesystem;
  const fs::path rel(relative);
  if (rel.is_absolute() || fs::exists(rel)) {
    return rel.string();
  }
  const fs::path candidate = fs::path(base_file).parent_path() / rel;
  if (fs::exists(candidate)) {
    return candidate.string();
  }
  // Scenario files name profiles relative to the repository root; walk up.
  fs::path dir = fs::absolute(fs::path(base_file)).parent_path();
  for (int i = 0; i < 4 && !dir.empty(); ++i) {
    if (fs::exists(dir / rel)) {
      return (dir / rel).string();
    }
    dir = dir.parent_path();
  }
  return rel.string();
}

}  // namespace uavcfg
