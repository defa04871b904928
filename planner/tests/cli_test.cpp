// uav-plan plan / sweep end to end: spawns <build>/bin/uav-plan on the
// shipped scenarios and checks JSON fields, exit codes and error messages.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_runner.hpp"
#include "test_support.hpp"

namespace {

using uavtest::CliResult;
using uavtest::count_of;

// From the source tree: the arguments name scenarios/*.toml relative to it.
CliResult run(const std::string& args) {
  return uavtest::run_cli(uavtest::bin_path("uav-plan"), args, uavtest::Capture::kMerged, uavtest::source_dir());
}

double field(const std::string& json, const char* key) { return uavtest::json_number(json, key); }
std::string text(const std::string& json, const char* key) { return uavtest::json_text(json, key); }

}  // namespace

TEST(Cli, PlanWritesTheRequiredJsonFields) {
  const CliResult r = run("plan scenarios/paper-uav1.toml --json -");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(text(r.out, "status"), "ok");
  const double cost = field(r.out, "cost_m");
  EXPECT_GE(cost, ptest::kLowerBoundM);
  EXPECT_LE(cost, 8453.0);
  for (const char* k : {"waypoints", "length_m", "climb_deg", "turn_deg", "min_clearance_m", "plan_time_us",
                        "labels", "seed", "work", "labels_expanded", "terrain_evals", "refine_candidates",
                        "last_search", "attempts"}) {
    EXPECT_NE(r.out.find(std::string("\"") + k + "\""), std::string::npos) << k;
  }
  EXPECT_EQ(field(r.out, "labels"), static_cast<double>(planner::DefaultPlanner::kMaxLabels));
  EXPECT_EQ(field(r.out, "seed"), 1.0);
  EXPECT_GE(field(r.out, "min_clearance_m"), 100.0);
  EXPECT_NE(r.out.find("\"ok\": true"), std::string::npos);
  // Overrides.
  const CliResult r2 = run("plan scenarios/paper-uav2.toml --seed 5 --labels 2000 --json -");
  ASSERT_EQ(r2.status, 0) << r2.out;
  EXPECT_EQ(field(r2.out, "seed"), 5.0);
  EXPECT_EQ(field(r2.out, "labels"), 2000.0);
}

TEST(Cli, PlanIsDeterministic) {
  const CliResult a = run("plan scenarios/paper-uav1.toml --seed 3 --json -");
  const CliResult b = run("plan scenarios/paper-uav1.toml --seed 3 --json -");
  ASSERT_EQ(a.status, 0);
  const auto strip = [](std::string s) {  // plan_time_us is wall time
    const std::size_t at = s.find("\"plan_time_us\"");
    return s.erase(at, s.find('\n', at) - at);
  };
  EXPECT_EQ(strip(a.out), strip(b.out));
}

TEST(Cli, PlanSummaryAndFailureExitCodes) {
  const CliResult ok = run("plan scenarios/paper-nofly.toml");
  EXPECT_EQ(ok.status, 0) << ok.out;
  EXPECT_NE(ok.out.find("checker    ok"), std::string::npos) << ok.out;
  const CliResult none = run("plan scenarios/goal-walled.toml --json -");
  EXPECT_EQ(none.status, 1) << none.out;
  EXPECT_EQ(text(none.out, "status"), "no_route");
  const CliResult bad = run("plan /nonexistent.toml");
  EXPECT_EQ(bad.status, 2);
  const CliResult usage = run("plan scenarios/paper-uav1.toml --labels 0");
  EXPECT_EQ(usage.status, 2);
  EXPECT_NE(usage.out.find("--labels"), std::string::npos);
  const CliResult tune = run("plan scenarios/paper-uav1.toml --tune nonsense=1");
  EXPECT_EQ(tune.status, 2);
  EXPECT_NE(tune.out.find("nonsense"), std::string::npos);
  const CliResult help = run("plan --help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("usage: uav-plan plan"), std::string::npos);
}

// A bad landing site is bad input: exit 2, the message names the key.
TEST(Cli, BadLandingSiteIsExit2NamingTheKey) {
  std::string text;
  {
    std::ifstream in(uavtest::source_dir() + "/scenarios/paper-uav1.toml");
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  const std::string from = "name = \"goal field\"";
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "name = \"start strip\"");
  const std::string path = (std::filesystem::temp_directory_path() / "planner_cli_dup_site.toml").string();
  std::ofstream(path) << text;
  const CliResult r = run("plan " + path);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("world.landing_site[2].name"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("duplicate"), std::string::npos) << r.out;
}

TEST(Cli, SweepReportsStatistics) {
  const CliResult r = run("sweep scenarios/paper-uav1.toml --seeds 1..8 --best-known 8369.46 --json -");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(field(r.out, "runs"), 8.0);
  EXPECT_EQ(field(r.out, "routes"), 8.0);
  EXPECT_EQ(field(r.out, "checker_failures"), 0.0);
  EXPECT_EQ(field(r.out, "within_1pct"), 8.0);
  EXPECT_EQ(count_of(r.out, "\"seed\":"), 8U);
  for (const char* k : {"min", "median", "mean", "p95", "max"}) {
    EXPECT_NE(r.out.find(std::string("\"") + k + "\""), std::string::npos) << k;
  }
  // Text summary, and no progress line when stdout/stderr are not a terminal.
  const CliResult t = run("sweep scenarios/paper-uav2.toml --seeds 3..4");
  EXPECT_EQ(t.status, 0) << t.out;
  EXPECT_NE(t.out.find("success          2/2"), std::string::npos) << t.out;
  EXPECT_EQ(t.out.find('\r'), std::string::npos);
  EXPECT_EQ(run("sweep scenarios/paper-uav1.toml --seeds 5..2").status, 2);
  EXPECT_EQ(run("sweep scenarios/paper-uav1.toml").status, 2);
  // No route at all: exit 1.
  EXPECT_EQ(run("sweep scenarios/goal-walled.toml --seeds 1..2").status, 1);
}

TEST(Cli, FamilySweepAgainstTheReferenceTable) {
  // A two-scenario family and a reference table written here: the sweep
  // counts success only where the reference found a route and divides costs
  // by the reference's.
  const std::string dir = ptest::binary_dir() + "/cli_family";
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(ptest::source_dir() + "/scenarios/paper-uav1.toml", dir + "/a.toml",
                             std::filesystem::copy_options::overwrite_existing);
  std::filesystem::copy_file(ptest::source_dir() + "/scenarios/goal-walled.toml", dir + "/b.toml",
                             std::filesystem::copy_options::overwrite_existing);
  {
    std::ofstream f(dir + "/reference.csv");
    f << "scenario,status,cost_m,lower_bound_m\na.toml,route,8369.46,8338.8\nb.toml,none,,7816.0\n";
  }
  const CliResult r = run("sweep --family " + dir + " --seeds 1..3 --json -");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(field(r.out, "runs"), 6.0);
  EXPECT_EQ(field(r.out, "reference_found_runs"), 3.0);
  EXPECT_EQ(field(r.out, "success_where_reference_found"), 3.0);
  EXPECT_EQ(field(r.out, "reference_none_runs"), 3.0);
  EXPECT_EQ(field(r.out, "routes_where_reference_found_none"), 0.0);
  // The seed scenario's routes cost within 1 % of its best known route.
  const std::size_t at = r.out.find("\"cost_ratio\"");
  ASSERT_NE(at, std::string::npos);
  EXPECT_LE(field(r.out.substr(at), "max"), 1.01);
  EXPECT_GE(field(r.out.substr(at), "median"), 0.99);
  EXPECT_EQ(run("sweep --family /nonexistent --seeds 1..2").status, 2);
}
