#pragma once
// The output files of one command run, shared by every host executable
// (uav-plan, uav-sim, uav-planner, gen_dbc). Rules (docs/tools.md, "Output
// files"):
//   - every output path is checked before any work: not empty, not a
//     directory, in an existing writable directory, not an input of the run,
//     not the same file as another output;
//   - every file is written to a temporary file in its own directory and
//     renamed into place only when the run ends in a way that keeps it, so a
//     file at a requested path is always complete;
//   - a run that does not keep an output leaves no file at its path: a file
//     already there (an earlier run's) could pass for this run's result, so it
//     is removed and stderr says so.
// What is kept depends on how the run ended (finish()):
//   kSucceeded (exit 0)    every output;
//   kRanButFailed (exit 1) the reports (Keep::kWhenRan: a JSON summary, a
//                          picture or a log that state the failure themselves),
//                          not the results (Keep::kOnSuccess: a route export, a
//                          generated file);
//   kBadInput (exit 2)     nothing. Also when the object is destroyed without
//                          finish() (an exception ended the run).
// "-" (stdout) is accepted where the caller allows it; writing to it prints at
// once (stdout is no file that could pass for a result).
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace uavcli {

enum class Keep : std::uint8_t { kOnSuccess, kWhenRan };
enum class Outcome : std::uint8_t { kSucceeded, kRanButFailed, kBadInput };

// Exit status (0, 1, 2) -> Outcome; anything else counts as bad input.
[[nodiscard]] Outcome outcome_of_exit_status(int status) noexcept;

class OutputFiles {
 public:
  // `program` prefixes the messages on `err` ("uav-plan plan: removed ...").
  explicit OutputFiles(std::string program, std::ostream& err);
  ~OutputFiles();
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;

  // A file the run reads: no output may name it. Call before check().
  void add_input(const std::string& path);
  // The output of option `--option` at `path`. Never throws; problems are
  // reported by check().
  void add(const std::string& option, const std::string& path, Keep keep, bool allow_stdout = false);
  // add() for an option that may not have been given: nothing when `path` is empty.
  void add_if_set(const std::string& option, const std::optional<std::string>& path, Keep keep,
                  bool allow_stdout = false);
  // Throws UsageError naming the option and the reason for the first output
  // that cannot be written. Creates each output's (empty) temporary file, so
  // the check is the operating system's own. Call again after adding more.
  void check();

  // Whether `path` was added (and is not "-").
  [[nodiscard]] bool has(const std::string& path) const;
  // The temporary file that becomes `path` (for writers that open files
  // themselves: logs, rsvg-convert). `path` must have been added and checked.
  // An output that is neither written nor asked for its temporary path is
  // not kept (its stale file is removed).
  [[nodiscard]] const std::string& temp_path(const std::string& path);
  // Writes `text` to the output (its temporary file, or stdout for "-").
  // Throws std::runtime_error naming the file.
  void write(const std::string& path, const std::string& text);

  // Keeps what `outcome` keeps (see above), removes the rest and stale files.
  // Throws std::runtime_error when a rename fails (then nothing of this run is
  // left at any requested path). Later calls do nothing.
  void finish(Outcome outcome);
  // finish(outcome_of_exit_status(status)); returns status, or 2 when
  // finishing failed (the message is on `err`).
  int finish_with(int status);

 private:
  struct Output {
    std::string option;
    std::string path;
    Keep keep = Keep::kOnSuccess;
    bool to_stdout = false;
    bool checked = false;
    bool bad = false;      // failed check(): never touched
    bool written = false;  // write() or temp_path() was called: there is something to keep
    std::string temp;
  };
  void discard(Output& o, bool remove_stale);
  [[nodiscard]] const Output* find(const std::string& path) const;
  [[nodiscard]] Output* find(const std::string& path);

  std::string program_;
  std::ostream& err_;
  std::vector<std::string> inputs_;
  std::vector<Output> outputs_;
  bool finished_ = false;
};

}  // namespace uavcli
