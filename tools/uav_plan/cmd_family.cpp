// uav-plan family: writes the seeded random scenario family
// (uavcfg/scenario_family.hpp) as scenario files, one per scenario, plus an
// index of their classes.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>

#include "uavcfg/scenario_family.hpp"
#include "uavcfg/scenario_loader.hpp"
#include "uavcli/args.hpp"
#include "uavcli/outputs.hpp"

namespace {

constexpr const char* kHelp =
    "usage: uav-plan family --out DIR [--count N] [--seed S]\n"
    "\n"
    "Writes scenarios 0..N-1 of the seeded random scenario family as DIR/fNNN.toml and\n"
    "DIR/index.csv (file, class). Each scenario has 2-6 Gaussian peaks, random start and\n"
    "goal positions and altitudes, theta 10-30 deg, beta 25-60 deg, l_min 500-1500 m, a\n"
    "start heading in about half of them, and by construction about 30 % climb-limited\n"
    "and 30 % descent-limited cases (the straight line 1.05-1.6 times steeper than theta).\n"
    "Scenario i depends only on (S, i). Every file is loaded back and validated.\n"
    "\n"
    "  --out DIR    output directory (created; existing fNNN.toml files are replaced)\n"
    "  --count N    number of scenarios (1..10000, default 240)\n"
    "  --seed S     family seed (default 1)\n"
    "\n"
    "Exit status: 0 written, 2 bad usage or a file that cannot be written.\n";

void write_file(const std::filesystem::path& p, const std::string& text) {
  const std::filesystem::path tmp = p.string() + ".tmp";
  {
    std::ofstream f(tmp);
    f << text;
    f.flush();
    if (!f) {
      throw std::runtime_error("cannot write '" + tmp.string() + "'");
    }
  }
  std::filesystem::rename(tmp, p);
}

}  // namespace

// The family's files are a generated directory, not outputs of one path:
// they are written each through a temporary file and a rename, and the index
// last, so an interrupted run leaves no index that lists missing files.
int cmd_family(int argc, char** argv, uavcli::OutputFiles& /*files*/) {
  const uavcli::Args args(argc, argv, {"out", "count", "seed"}, {});
  if (args.help_requested()) {
    std::cout << kHelp;
    return 0;
  }
  args.expect_positional(0, 0, "no positional arguments");
  const std::optional<std::string> out = args.value("out");
  if (!out) {
    throw uavcli::UsageError("--out DIR is required");
  }
  const std::int64_t count = args.integer("count").value_or(240);
  if (count < 1 || count > 10000) {
    throw uavcli::UsageError("--count must be in 1..10000");
  }
  const std::int64_t seed = args.integer("seed").value_or(1);
  if (seed < 0) {
    throw uavcli::UsageError("--seed must be >= 0");
  }
  const std::filesystem::path dir(*out);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw std::runtime_error("cannot create directory '" + dir.string() + "'" + (ec ? ": " + ec.message() : ""));
  }
  std::string index = "file,class\n";
  std::size_t per_class[3] = {0, 0, 0};
  for (std::int64_t i = 0; i < count; ++i) {
    const uavcfg::FamilyScenario fs =
        uavcfg::make_family_scenario(static_cast<std::uint64_t>(seed), static_cast<std::size_t>(i));
    const std::filesystem::path file = dir / (fs.name + ".toml");
    write_file(file, fs.toml);
    (void)uavcfg::load_scenario(file.string());  // throws ConfigError if the generator wrote a bad file
    index += fs.name + ".toml," + uavcfg::to_string(fs.kind) + "\n";
    ++per_class[static_cast<int>(fs.kind)];
  }
  write_file(dir / "index.csv", index);
  std::cout << "wrote " << count << " scenarios to " << dir.string() << " (free " << per_class[0] << ", climb "
            << per_class[1] << ", descent " << per_class[2] << ")\n";
  return 0;
}
