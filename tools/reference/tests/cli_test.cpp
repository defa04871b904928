// uav-ref end to end: help, exit statuses on bad input, the JSON of `solve`,
// and `table` giving the same results with one and two jobs. Every route the
// tool prints is read back and run through the project's route checker here.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "mini_json.hpp"
#include "reference/problem.hpp"
#include "test_util.hpp"
#include "uavcfg/scenario_loader.hpp"

namespace {

uavtest::CliResult run(const std::string& args) {
  return uavtest::run_cli(uavtest::bin_path("uav-ref"), args, uavtest::Capture::kSeparate, uavtest::source_dir());
}

std::string slurp(const std::string& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

uavref::Polyline waypoints(const minijson::Value& result) {
  uavref::Polyline r;
  const minijson::Value& w = result["waypoints"];
  for (std::size_t i = 0; i < w.size(); ++i) {
    r.emplace_back(w[i][0].num(), w[i][1].num(), w[i][2].num());
  }
  return r;
}

void expect_checker_accepts(const std::string& scenario, const minijson::Value& result) {
  const uavcfg::Scenario s = uavcfg::load_scenario(uavtest::source_dir() + "/" + scenario);
  std::string why;
  EXPECT_TRUE(reftest::project_checker_accepts(s, waypoints(result), why)) << scenario << ": " << why;
}

// The CSV without its last column (time_s, the only field that may differ between runs).
std::string without_time(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  std::string out;
  while (std::getline(in, line)) {
    out += line.substr(0, line.rfind(',')) + "\n";
  }
  return out;
}

}  // namespace

TEST(ReferenceCli, HelpOnEveryCommand) {
  for (const char* a : {"--help", "solve --help", "table --help"}) {
    const uavtest::CliResult r = run(a);
    EXPECT_EQ(r.status, 0) << a;
    EXPECT_TRUE(uavtest::contains(r.out, "usage: uav-ref")) << a;
  }
  EXPECT_EQ(run("").status, 2);
}

TEST(ReferenceCli, BadUsageAndBadInputExitWithTwoAndAMessage) {
  const std::string bad = reftest::temp_file("bad.toml", "[world]\nx_m = [0, 8000]\n");
  const std::string bad_effort = "solve scenarios/paper-uav1.toml --effort huge";
  for (const std::string& a : {std::string("solve"), std::string("solve no-such-file.toml"), "solve " + bad,
                               bad_effort, std::string("solve scenarios/paper-uav1.toml --bogus"),
                               std::string("table scenarios/paper-uav1.toml"),
                               std::string("table scenarios/paper-uav1.toml --out x.csv --jobs 0"),
                               std::string("table no-such-dir --out x.csv"), std::string("frobnicate")}) {
    const uavtest::CliResult r = run(a);
    EXPECT_EQ(r.status, 2) << a << "\n" << r.out << r.err;
    EXPECT_TRUE(uavtest::contains(r.err, "error") || uavtest::contains(r.err, "unknown")) << a << "\n" << r.err;
  }
}

TEST(ReferenceCli, SolvePrintsARouteTheCheckerAccepts) {
  const uavtest::CliResult r = run("solve scenarios/paper-uav1.toml --effort quick --json -");
  ASSERT_EQ(r.status, 0) << r.err;
  const minijson::Value j = minijson::parse(r.out);
  EXPECT_EQ(j["status"].str(), "route");
  EXPECT_LE(j["cost_m"].num(), 1.01 * reftest::kSeedBestKnownM);
  EXPECT_LE(j["lower_bound_m"].num(), j["cost_m"].num());
  EXPECT_GT(j["effort"]["expansions"].num(), 0.0);
  EXPECT_TRUE(j["checker"]["ok"].b);
  expect_checker_accepts("scenarios/paper-uav1.toml", j);
  // The text form carries the same figures.
  const uavtest::CliResult t = run("solve scenarios/paper-uav1.toml --effort quick");
  EXPECT_EQ(t.status, 0);
  for (const char* k : {"status:", "cost:", "lower bound:", "gap:", "waypoints:", "effort:", "expansions"}) {
    EXPECT_TRUE(uavtest::contains(t.out, k)) << k;
  }
}

TEST(ReferenceCli, NoRouteExitsWithOne) {
  const uavtest::CliResult r = run("solve scenarios/goal-walled.toml --effort quick --json -");
  EXPECT_EQ(r.status, 1) << r.err;
  const minijson::Value j = minijson::parse(r.out);
  EXPECT_EQ(j["status"].str(), "none");
  EXPECT_TRUE(j["infeasible_proven"].b);
  EXPECT_EQ(j["waypoints"].size(), 0U);
}

TEST(ReferenceCli, TableResultsDoNotDependOnTheNumberOfJobs) {
  const std::string dir = reftest::temp_file("dummy", "");
  const std::string base = dir.substr(0, dir.rfind('/'));
  const std::string files = "scenarios/paper-uav2.toml scenarios/goal-walled.toml";
  const uavtest::CliResult a = run("table " + files + " --effort quick --jobs 1 --out " + base + "/a.csv --routes " +
                                   base + "/a.json");
  const uavtest::CliResult b = run("table " + files + " --effort quick --jobs 2 --out " + base + "/b.csv --routes " +
                                   base + "/b.json");
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  const std::string ca = slurp(base + "/a.csv");
  EXPECT_EQ(without_time(ca), without_time(slurp(base + "/b.csv")));
  // Header, one row per scenario in file-name order.
  std::istringstream in(ca);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) {
    lines.push_back(l);
  }
  ASSERT_EQ(lines.size(), 3U);
  EXPECT_EQ(lines[0].rfind("file,status,cost_m,lower_bound_m,", 0), 0U);
  EXPECT_EQ(lines[1].rfind("goal-walled.toml,none,", 0), 0U);  // file-name order
  EXPECT_EQ(lines[2].rfind("paper-uav2.toml,route,", 0), 0U);
  const minijson::Value ja = minijson::parse(slurp(base + "/a.json"));
  const minijson::Value jb = minijson::parse(slurp(base + "/b.json"));
  ASSERT_EQ(ja["results"].size(), 2U);
  for (std::size_t i = 0; i < 2; ++i) {
    const minijson::Value& ra = ja["results"][i];
    const minijson::Value& rb = jb["results"][i];
    EXPECT_EQ(ra["status"].str(), rb["status"].str());
    ASSERT_EQ(ra["waypoints"].size(), rb["waypoints"].size());
    for (std::size_t k = 0; k < ra["waypoints"].size(); ++k) {
      for (std::size_t c = 0; c < 3; ++c) {
        EXPECT_EQ(ra["waypoints"][k][c].num(), rb["waypoints"][k][c].num());
      }
    }
    if (ra["status"].str() == "route") {
      expect_checker_accepts("scenarios/" + ra["scenario"].str(), ra);
    }
  }
}
