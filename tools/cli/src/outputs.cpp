#include "uavcli/outputs.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <system_error>

#include "uavcli/args.hpp"

namespace uavcli {

namespace {

namespace fs = std::filesystem;

std::string in_quotes(const std::string& s) { return "'" + s + "'"; }

// The directory a path's file lives in ("." for a bare name).
std::string parent_of(const std::string& path) {
  const fs::path p(path);
  const fs::path d = p.parent_path();
  return d.empty() ? std::string(".") : d.string();
}

// Same file: the same inode when both exist, else the same normalised path
// (symlinks in the existing part resolved).
bool same_file(const std::string& a, const std::string& b) {
  struct stat sa {};
  struct stat sb {};
  if (::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0) {
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  }
  std::error_code ea;
  std::error_code eb;
  const fs::path ca = fs::weakly_canonical(fs::absolute(a), ea);
  const fs::path cb = fs::weakly_canonical(fs::absolute(b), eb);
  return !ea && !eb && ca == cb;
}

// Why `path` cannot be an output (empty when it can).
std::string unusable_reason(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) {
      return in_quotes(path) + " is a directory";
    }
    if (!S_ISREG(st.st_mode)) {
      // Renaming over a device or a FIFO would replace it: refuse.
      return in_quotes(path) + " exists and is not a regular file";
    }
  }
  const std::string dir = parent_of(path);
  if (::stat(dir.c_str(), &st) != 0) {
    return "cannot write " + in_quotes(path) + ": directory " + in_quotes(dir) + ": " + std::strerror(errno);
  }
  if (!S_ISDIR(st.st_mode)) {
    return "cannot write " + in_quotes(path) + ": " + in_quotes(dir) + " is not a directory";
  }
  return "";
}

}  // namespace

Outcome outcome_of_exit_status(int status) noexcept {
  if (status == 0) {
    return Outcome::kSucceeded;
  }
  return status == 1 ? Outcome::kRanButFailed : Outcome::kBadInput;
}

OutputFiles::OutputFiles(std::string program, std::ostream& err) : program_(std::move(program)), err_(err) {}

OutputFiles::~OutputFiles() {
  if (!finished_) {
    try {
      finish(Outcome::kBadInput);
    } catch (...) {  // a destructor must not throw; finish() has printed the reason
    }
  }
}

void OutputFiles::add_input(const std::string& path) {
  if (!path.empty() && path != "-") {
    inputs_.push_back(path);
  }
}

void OutputFiles::add(const std::string& option, const std::string& path, Keep keep, bool allow_stdout) {
  Output o;
  o.option = option;
  o.path = path;
  o.keep = keep;
  o.to_stdout = allow_stdout && path == "-";
  outputs_.push_back(std::move(o));
}

void OutputFiles::add_if_set(const std::string& option, const std::optional<std::string>& path, Keep keep,
                             bool allow_stdout) {
  if (path) {
    add(option, *path, keep, allow_stdout);
  }
}

void OutputFiles::check() {
  std::optional<std::string> first_error;
  const auto fail = [&first_error](Output& o, const std::string& why) {
    o.bad = true;
    if (!first_error) {
      first_error = "--" + o.option + ": " + why;
    }
  };
  for (std::size_t i = 0; i < outputs_.size(); ++i) {
    Output& o = outputs_[i];
    if (o.bad) {
      continue;
    }
    if (o.checked) {
      // Inputs may be added after the first check (a profile named inside a scenario).
      for (const std::string& in : inputs_) {
        if (!o.to_stdout && same_file(o.path, in)) {
          (void)::unlink(o.temp.c_str());
          o.temp.clear();
          o.checked = false;
          fail(o, in_quotes(o.path) + " is an input file of this run (" + in_quotes(in) + "); it would be overwritten");
          break;
        }
      }
      continue;
    }
    if (o.to_stdout) {
      o.checked = true;
      continue;
    }
    if (o.path.empty()) {
      fail(o, "needs a file name");
      continue;
    }
    if (o.path == "-") {
      fail(o, "needs a file name ('-', stdout, is not supported here)");
      continue;
    }
    if (const std::string why = unusable_reason(o.path); !why.empty()) {
      fail(o, why);
      continue;
    }
    bool clash = false;
    for (const std::string& in : inputs_) {
      if (same_file(o.path, in)) {
        fail(o, in_quotes(o.path) + " is an input file of this run (" + in_quotes(in) + "); it would be overwritten");
        clash = true;
        break;
      }
    }
    for (std::size_t k = 0; !clash && k < outputs_.size(); ++k) {
      const Output& other = outputs_[k];
      if (k != i && !other.to_stdout && !other.path.empty() && (k < i || other.checked) &&
          same_file(o.path, other.path)) {
        fail(o, "names the same file as --" + other.option + " (" + in_quotes(o.path) + ")");
        clash = true;
      }
    }
    if (clash) {
      continue;
    }
    // The temporary file: hidden, next to the output (same file system, so
    // the final rename is atomic), created here so that the check is the
    // operating system's own (permissions, read-only file systems, quotas).
    const fs::path p(o.path);
    const std::string name = p.filename().string();
    for (int attempt = 0; attempt < 100; ++attempt) {
      const std::string tmp = (fs::path(parent_of(o.path)) /
                               ("." + name + "." + std::to_string(::getpid()) + "." + std::to_string(i) + "." +
                                std::to_string(attempt) + ".tmp"))
                                  .string();
      const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if (fd >= 0) {
        ::close(fd);
        o.temp = tmp;
        break;
      }
      if (errno != EEXIST) {
        fail(o, "cannot write " + in_quotes(o.path) + ": " + std::strerror(errno));
        break;
      }
    }
    if (o.bad) {
      continue;
    }
    if (o.temp.empty()) {
      fail(o, "cannot create a temporary file next to " + in_quotes(o.path));
      continue;
    }
    o.checked = true;
  }
  if (first_error) {
    throw UsageError(*first_error);
  }
}

const OutputFiles::Output* OutputFiles::find(const std::string& path) const {
  for (const Output& o : outputs_) {
    if (o.path == path && o.checked) {
      return &o;
    }
  }
  return nullptr;
}

OutputFiles::Output* OutputFiles::find(const std::string& path) {
  for (Output& o : outputs_) {
    if (o.path == path && o.checked) {
      return &o;
    }
  }
  return nullptr;
}

bool OutputFiles::has(const std::string& path) const {
  const Output* o = find(path);
  return o != nullptr && !o->to_stdout;
}

const std::string& OutputFiles::temp_path(const std::string& path) {
  Output* o = find(path);
  if (o == nullptr || o->to_stdout) {
    throw std::logic_error("OutputFiles: '" + path + "' was not added and checked as a file output");
  }
  o->written = true;
  return o->temp;
}

void OutputFiles::write(const std::string& path, const std::string& text) {
  Output* o = find(path);
  if (o == nullptr) {
    throw std::logic_error("OutputFiles: '" + path + "' was not added and checked");
  }
  if (o->to_stdout) {
    std::cout << text << std::flush;
    if (!std::cout) {
      throw std::runtime_error("cannot write to stdout");
    }
    return;
  }
  std::ofstream f(o->temp, std::ios::binary | std::ios::trunc);
  f.write(text.data(), static_cast<std::streamsize>(text.size()));
  f.flush();
  if (!f) {
    throw std::runtime_error("cannot write " + in_quotes(path) + ": " + std::strerror(errno));
  }
  o->written = true;
}

void OutputFiles::discard(Output& o, bool remove_stale) {
  if (!o.temp.empty()) {
    (void)::unlink(o.temp.c_str());
    o.temp.clear();
  }
  if (!remove_stale || !o.checked || o.bad || o.to_stdout) {
    return;
  }
  struct stat st {};
  if (::lstat(o.path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) {
    return;
  }
  for (const std::string& in : inputs_) {
    if (same_file(o.path, in)) {
      return;  // never an input (check() refused it; this guards a late input)
    }
  }
  if (::unlink(o.path.c_str()) == 0) {
    err_ << program_ << ": removed " << in_quotes(o.path) << " (--" << o.option
         << "): an earlier run's file, and this run produced none\n";
  } else {
    err_ << program_ << ": warning: could not remove the earlier run's " << in_quotes(o.path) << ": "
         << std::strerror(errno) << "\n";
  }
}

void OutputFiles::finish(Outcome outcome) {
  if (finished_) {
    return;
  }
  finished_ = true;
  std::optional<std::string> error;
  std::vector<Output*> renamed;
  for (Output& o : outputs_) {
    if (o.to_stdout || !o.checked) {
      continue;
    }
    const bool keep = outcome == Outcome::kSucceeded || (outcome == Outcome::kRanButFailed && o.keep == Keep::kWhenRan);
    if (!keep || !o.written || error) {
      discard(o, true);
      continue;
    }
    if (::rename(o.temp.c_str(), o.path.c_str()) != 0) {
      error = "cannot write " + in_quotes(o.path) + ": " + std::strerror(errno);
      discard(o, true);
      continue;
    }
    o.temp.clear();
    renamed.push_back(&o);
  }
  if (error) {
    // All or nothing: what this run already renamed into place goes too.
    for (Output* o : renamed) {
      (void)::unlink(o->path.c_str());
    }
    err_ << program_ << ": error: " << *error << "\n";
    throw std::runtime_error(*error);
  }
}

int OutputFiles::finish_with(int status) {
  try {
    finish(outcome_of_exit_status(status));
  } catch (const std::exception&) {
    return 2;
  }
  return status;
}

}  // namespace uavcli
