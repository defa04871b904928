// uav-plan: host command-line front end. Each subcommand lives in its own
// cmd_<name>.cpp; this file only dispatches and maps errors to exit codes
// (0 ok, 1 the command ran but its result is a failure, e.g. no route;
// 2 bad usage or bad input file).
#include <cstring>
#include <iostream>
#include <string>

#include "uavcli/args.hpp"
#include "uavcli/outputs.hpp"

// Each command declares its output files in `files` before any work and
// returns its exit status; main() then keeps or removes them
// (uavcli::OutputFiles::finish_with), also when a command throws.
int cmd_limits(int argc, char** argv, uavcli::OutputFiles& files);
int cmd_plan(int argc, char** argv, uavcli::OutputFiles& files);
int cmd_decode(int argc, char** argv, uavcli::OutputFiles& files);
int cmd_sweep(int argc, char** argv, uavcli::OutputFiles& files);
int cmd_family(int argc, char** argv, uavcli::OutputFiles& files);

namespace {
struct Subcommand {
  const char* name;
  int (*fn)(int, char**, uavcli::OutputFiles&);
  const char* summary;
};
constexpr Subcommand kSubcommands[] = {
    {"limits", cmd_limits, "flight limits from a profile at a given condition (seed formulas (3)-(33))"},
    {"plan", cmd_plan, "plan a 3-D route for a scenario file"},
    {"decode", cmd_decode, "decode a candump -L log with the bus DBC"},
    {"sweep", cmd_sweep, "success rate and cost statistics over many seeds"},
    {"family", cmd_family, "write the seeded random scenario family"},
};

void usage(std::ostream& os) {
  os << "usage: uav-plan <command> [options]   (uav-plan <command> --help for details)\n\ncommands:\n";
  for (const auto& s : kSubcommands) {
    os << "  " << s.name << std::string(10 - std::strlen(s.name), ' ') << s.summary << "\n";
  }
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    usage(argc < 2 ? std::cerr : std::cout);
    return argc < 2 ? 2 : 0;
  }
  const std::string name = argv[1];
  for (const auto& s : kSubcommands) {
    if (name == s.name) {
      uavcli::OutputFiles files("uav-plan " + name, std::cerr);
      const int status = uavcli::run_reporting_errors("uav-plan " + name,
                                                      [&] { return s.fn(argc - 2, argv + 2, files); });
      return files.finish_with(status);
    }
  }
  std::cerr << "uav-plan: unknown command '" << name << "'\n";
  usage(std::cerr);
  return 2;
}
