// uav-ref: the offline reference solver (host only; not flight code).
//   uav-ref solve SCENARIO [--effort quick|normal|large] [--json OUT|-]
//   uav-ref table DIR_OR_FILES... --out FILE.csv [--routes FILE.json] [--jobs N] [--effort ...]
// Exit status: 0 ok, 1 ran but failed (no route; a table with a failed
// scenario), 2 bad usage or bad input.
#include <algorithm>
#include <atomic>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "export/format.hpp"
#include "export/json_writer.hpp"
#include "reference/report.hpp"
#include "reference/scenario.hpp"
#include "reference/solver.hpp"
#include "uavcli/args.hpp"

namespace {

constexpr const char* kUsage =
    "usage: uav-ref <command> [options]   (uav-ref <command> --help for details)\n"
    "\n"
    "The offline reference solver: the best route it finds with a large effort and a\n"
    "lower bound, to measure the onboard planner's gap. Not flight code.\n"
    "\n"
    "commands:\n"
    "  solve     solve one scenario file\n"
    "  table     solve many scenarios and write a CSV table and a JSON file of routes\n";

constexpr const char* kSolveHelp =
    "usage: uav-ref solve SCENARIO [--effort quick|normal|large] [--json OUT|-]\n"
    "                              [--time-limit S]\n"
    "\n"
    "Solves one scenario: a lower bound, several hybrid A* searches (state: position,\n"
    "heading, altitude) and a continuous refinement of the best distinct candidates.\n"
    "Prints the status (route / none), cost, lower bound, gap, waypoints and the effort\n"
    "spent (expansions, candidates, refinement moves, time). Every reported route has\n"
    "passed the project's route checker (planner::check_route) with the scenario's\n"
    "endpoints and start heading.\n"
    "\n"
    "  SCENARIO        scenario file (TOML)\n"
    "  --effort E      quick (about 1 s), normal (about 10 s, default), large (up to about 60 s)\n"
    "  --json OUT      also write the result as JSON ('-' = stdout instead of the text)\n"
    "  --time-limit S  safety net in seconds (default none); a run that hits it says so,\n"
    "                  and its result then depends on the machine\n"
    "\n"
    "Exit status: 0 a route was found, 1 none found, 2 bad usage or bad scenario file.\n";

constexpr const char* kTableHelp =
    "usage: uav-ref table DIR_OR_FILES... --out FILE.csv [--routes FILE.json] [--jobs N]\n"
    "                     [--effort quick|normal|large] [--time-limit S]\n"
    "\n"
    "Solves every scenario (each *.toml file in a directory, or the files given) and\n"
    "writes a CSV table, one row per scenario in file-name order, with the columns\n"
    "  file,status,cost_m,lower_bound_m,gap_pct,lower_bound_method,waypoints,expansions,\n"
    "  candidates,refine_moves,search_exhausted,infeasible_proven,time_s\n"
    "and optionally a JSON file with every result and route. Results do not depend on\n"
    "--jobs (only time_s does). Progress goes to stderr.\n"
    "\n"
    "  --out FILE.csv      the table (required)\n"
    "  --routes FILE.json  every result with its waypoints\n"
    "  --jobs N            scenarios solved in parallel (threads; default 1)\n"
    "  --effort E          quick | normal (default) | large\n"
    "  --time-limit S      safety net per scenario in seconds (default none)\n"
    "\n"
    "Exit status: 0 the table was written (scenarios without a route are results, not\n"
    "failures), 1 a scenario failed with an internal error, 2 bad usage or a bad\n"
    "scenario file (all files are read before any is solved).\n";

// --effort and --time-limit, which both commands take.
uavref::SolveOptions solve_options(const uavcli::Args& args) {
  uavref::SolveOptions opt;
  if (const auto v = args.value("effort")) {
    if (!uavref::parse_effort(*v, opt.effort)) {
      throw uavcli::UsageError("--effort must be quick, normal or large, not '" + *v + "'");
    }
  }
  const std::optional<double> t = args.number("time-limit");
  if (t && !(*t > 0.0)) {
    throw uavcli::UsageError("--time-limit must be > 0 seconds");
  }
  opt.time_limit_s = t ? *t : 0.0;
  return opt;
}

void write_file(const std::string& path, const std::string& text) {
  if (path == "-") {
    std::cout << text;
    return;
  }
  std::ofstream f(path);
  f << text;
  f.flush();
  if (!f) {
    throw std::runtime_error("cannot write '" + path + "'");
  }
}

int cmd_solve(int argc, char** argv) {
  const uavcli::Args args(argc, argv, {"effort", "json", "time-limit"}, {});
  if (args.help_requested()) {
    std::cout << kSolveHelp;
    return 0;
  }
  args.expect_positional(1, 1, "one SCENARIO file");
  const uavref::SolveOptions opt = solve_options(args);
  const uavref::Effort effort = opt.effort;
  const uavref::Problem pb = uavref::load_problem(args.positional()[0]);
  const uavref::SolveResult r = uavref::solve(pb, opt);
  const std::optional<std::string> json = args.value("json");
  if (!json || *json != "-") {
    std::cout << uavref::result_text(pb, r, effort);
  }
  if (json) {
    uavexport::JsonWriter w;
    uavref::write_result(w, pb, r, effort);
    write_file(*json, w.str() + "\n");
  }
  return r.status == "route" ? 0 : 1;
}

std::vector<std::string> collect_files(const std::vector<std::string>& inputs) {
  std::vector<std::string> files;
  for (const std::string& in : inputs) {
    const std::filesystem::path p(in);
    std::error_code ec;
    if (std::filesystem::is_directory(p, ec)) {
      std::vector<std::string> here;
      for (const auto& e : std::filesystem::directory_iterator(p)) {
        if (e.is_regular_file() && e.path().extension() == ".toml") {
          here.push_back(e.path().string());
        }
      }
      std::sort(here.begin(), here.end());
      if (here.empty()) {
        throw uavcli::UsageError("no *.toml scenario files in directory '" + in + "'");
      }
      files.insert(files.end(), here.begin(), here.end());
    } else if (std::filesystem::is_regular_file(p, ec)) {
      files.push_back(in);
    } else {
      throw uavcli::UsageError("'" + in + "' is neither a scenario file nor a directory");
    }
  }
  // Each file once, in file-name order (the table's order).
  std::sort(files.begin(), files.end(), [](const std::string& a, const std::string& b) {
    const std::string fa = std::filesystem::path(a).filename().string();
    const std::string fb = std::filesystem::path(b).filename().string();
    return fa != fb ? fa < fb : a < b;
  });
  files.erase(std::unique(files.begin(), files.end()), files.end());
  return files;
}

int cmd_table(int argc, char** argv) {
  const uavcli::Args args(argc, argv, {"out", "routes", "jobs", "effort", "time-limit"}, {});
  if (args.help_requested()) {
    std::cout << kTableHelp;
    return 0;
  }
  if (args.positional().empty()) {
    throw uavcli::UsageError("give at least one scenario directory or file");
  }
  const std::optional<std::string> out = args.value("out");
  if (!out) {
    throw uavcli::UsageError("--out FILE.csv is required");
  }
  const std::optional<std::string> routes = args.value("routes");
  const std::int64_t jobs = args.integer("jobs").value_or(1);
  if (jobs < 1 || jobs > 256) {
    throw uavcli::UsageError("--jobs must be 1..256");
  }
  const uavref::SolveOptions opt = solve_options(args);
  const uavref::Effort effort = opt.effort;

  const std::vector<std::string> files = collect_files(args.positional());
  std::vector<uavref::Problem> problems;
  problems.reserve(files.size());
  for (const std::string& f : files) {
    problems.push_back(uavref::load_problem(f));  // ConfigError -> exit 2 before any work
  }

  std::vector<uavref::SolveResult> results(problems.size());
  std::vector<std::string> errors(problems.size());
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::mutex log_mutex;
  auto worker = [&]() {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= problems.size()) {
        return;
      }
      try {
        results[i] = uavref::solve(problems[i], opt);
      } catch (const std::exception& e) {
        errors[i] = e.what();
        results[i].status = "error";
        results[i].reason = e.what();
      }
      const std::size_t n = done.fetch_add(1) + 1;
      const std::lock_guard<std::mutex> lock(log_mutex);
      const uavref::SolveResult& r = results[i];
      std::cerr << "[" << n << "/" << problems.size() << "] " << problems[i].name << ": " << r.status;
      if (r.status == "route") {
        std::cerr << " " << uavexport::fixed(r.cost_m, 1) << " m (bound " << uavexport::fixed(r.lower_bound.value_m, 1)
                  << " m)";
      }
      std::cerr << ", " << uavexport::fixed(r.time_s, 1) << " s\n";
    }
  };
  std::vector<std::thread> pool;
  const auto n_threads = static_cast<std::size_t>(std::min<std::int64_t>(jobs, static_cast<std::int64_t>(problems.size())));
  for (std::size_t t = 0; t < n_threads; ++t) {
    pool.emplace_back(worker);
  }
  for (std::thread& t : pool) {
    t.join();
  }

  std::string csv = uavref::csv_header() + "\n";
  for (std::size_t i = 0; i < problems.size(); ++i) {
    csv += uavref::csv_row(problems[i], results[i]) + "\n";
  }
  write_file(*out, csv);
  if (routes) {
    uavexport::JsonWriter w;
    w.begin_object();
    w.key("effort").string(uavref::to_string(effort));
    w.key("scenarios").unsigned_integer(problems.size());
    w.key("results").begin_array();
    for (std::size_t i = 0; i < problems.size(); ++i) {
      uavref::write_result(w, problems[i], results[i], effort);
    }
    w.end_array();
    w.end_object();
    write_file(*routes, w.str() + "\n");
  }
  std::size_t found = 0;
  std::size_t failed = 0;
  for (const uavref::SolveResult& r : results) {
    found += r.status == "route" ? 1U : 0U;
    failed += r.status == "error" ? 1U : 0U;
  }
  std::cerr << "uav-ref table: " << problems.size() << " scenarios, " << found << " with a route, "
            << problems.size() - found - failed << " none, " << failed << " errors; wrote " << *out << "\n";
  return failed == 0 ? 0 : 1;
}

struct Subcommand {
  const char* name;
  int (*fn)(int, char**);
};
constexpr Subcommand kSubcommands[] = {{"solve", cmd_solve}, {"table", cmd_table}};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    (argc < 2 ? std::cerr : std::cout) << kUsage;
    return argc < 2 ? 2 : 0;
  }
  const std::string name = argv[1];
  for (const Subcommand& s : kSubcommands) {
    if (name == s.name) {
      return uavcli::run_reporting_errors("uav-ref " + name, [&] { return s.fn(argc - 2, argv + 2); });
    }
  }
  std::cerr << "uav-ref: unknown command '" << name << "'\n" << kUsage;
  return 2;
}
