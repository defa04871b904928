// Issue 12 through the command lines, as a hostile or careless user runs them:
//  - outputs only from runs that succeeded (D2, D4): every output path is
//    checked before any work, files appear atomically, a failed run leaves no
//    file at a requested path that could pass for its result (a stale one is
//    removed, and stderr says so);
//  - bad input is exit 2 with the reason (D3): --faults DIR, a scenario that is
//    a directory or cannot be read (the OS reason), start equal to goal, an
//    output naming an input file;
//  - a DBC that matches nothing is bad input, unknown ids make a log not clean (D5);
//  - implausible values are rejected, an unflyable start is a named outcome (D6);
//  - values outside the planner's supported ranges are file errors, not crashes (D1).
// Each expectation states what a user must see; the before/after of each is in
// the commit that fixed it.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <vector>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_runner.hpp"
#include "scenario_text.hpp"
#include "temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using uavtest::Capture;
using uavtest::CliResult;
using uavtest::contains;
using uavtest::with_origin;
const auto& slurp = uavtest::read_file;

std::string src(const std::string& rel) { return uavtest::source_dir() + "/" + rel; }

// `text` with the first line starting with `key` replaced by `line`.
std::string with_line(const std::string& text, const std::string& key, const std::string& line) {
  std::istringstream in(text);
  std::string out;
  std::string l;
  bool done = false;
  while (std::getline(in, l)) {
    if (!done && l.rfind(key, 0) == 0) {
      out += line + "\n";
      done = true;
    } else {
      out += l + "\n";
    }
  }
  EXPECT_TRUE(done) << key;
  return out;
}

class CliRobustness : public uavtest::TempDirTest {
 protected:
  static std::string q(const std::string& s) { return uavtest::shell_quote(s); }
  static CliResult plan(const std::string& args) {
    return uavtest::run_cli(uavtest::bin_path("uav-plan"), "plan " + args, Capture::kSeparate);
  }
  static CliResult sim(const std::string& args) {
    return uavtest::run_cli(uavtest::bin_path("uav-sim"), args, Capture::kSeparate);
  }
  [[nodiscard]] std::string seed_with_origin() const {
    return write("seed.toml", with_origin(slurp(src("scenarios/paper-uav1.toml"))));
  }
  // Files in the test directory other than the given ones (temporary files left behind).
  [[nodiscard]] std::vector<std::string> others(const std::set<std::string>& expected) const {
    std::vector<std::string> v;
    for (const auto& e : fs::directory_iterator(dir_)) {
      if (expected.count(e.path().filename().string()) == 0U) {
        v.push_back(e.path().filename().string());
      }
    }
    return v;
  }
};

std::string lockstep_args(const std::string& extra, const std::string& scenario = src("scenarios/paper-uav1.toml"),
                          const std::string& profile = src("profiles/uav1.toml"), int duration_s = 30) {
  return "--lockstep --scenario " + uavtest::shell_quote(scenario) + " --profile " + uavtest::shell_quote(profile) +
         " --duration-s " + std::to_string(duration_s) + " --quiet " + extra;
}

// ---------------------------------------------------------------- outputs (D2, D4)

// D2: a plan that fails (walled-in goal, exit 1) must not leave the previous
// run's route exports at the same paths: a script could upload them.
TEST_F(CliRobustness, FailedPlanRemovesThePreviousRouteExport) {
  const std::string good = seed_with_origin();
  const std::string walled = write("walled.toml", with_origin(slurp(src("scenarios/goal-walled.toml"))));
  const std::string outs = " --qgc " + q(path("r.plan")) + " --geojson " + q(path("r.geojson"));
  const CliResult ok = plan(q(good) + outs);
  ASSERT_EQ(ok.status, 0) << ok.err;
  ASSERT_TRUE(fs::exists(path("r.plan")));
  ASSERT_TRUE(fs::exists(path("r.geojson")));
  const CliResult bad = plan(q(walled) + outs + " --json " + q(path("r.json")));
  EXPECT_EQ(bad.status, 1) << bad.err;
  EXPECT_FALSE(fs::exists(path("r.plan"))) << "the first route is still there";
  EXPECT_FALSE(fs::exists(path("r.geojson")));
  EXPECT_TRUE(contains(bad.err, "r.plan")) << bad.err;  // says it removed the stale file
  EXPECT_TRUE(contains(bad.err, "removed")) << bad.err;
  // The JSON reports the failure itself, so it is written (and says so).
  EXPECT_TRUE(contains(slurp(path("r.json")), "\"status\": \"no_route\"")) << slurp(path("r.json"));
  EXPECT_EQ(others({"seed.toml", "walled.toml", "r.json"}), std::vector<std::string>{});
}

// D4: an unusable output path is found before any work: nothing is written.
TEST_F(CliRobustness, BadJsonPathIsFoundBeforeAnyFileIsWritten) {
  const std::string good = seed_with_origin();
  const CliResult r = plan(q(good) + " --svg " + q(path("a.svg")) + " --qgc " + q(path("a.plan")) + " --json " +
                           q(path("nodir/x.json")));
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(contains(r.err, "--json")) << r.err;
  EXPECT_TRUE(contains(r.err, "nodir")) << r.err;
  EXPECT_FALSE(fs::exists(path("a.svg")));
  EXPECT_FALSE(fs::exists(path("a.plan")));
}

// D4: the missing geodetic origin is bad input found before the picture is written.
TEST_F(CliRobustness, MissingOriginIsFoundBeforeThePictureIsWritten) {
  const CliResult r =
      plan(q(src("scenarios/paper-uav1.toml")) + " --svg " + q(path("h.svg")) + " --qgc " + q(path("h.plan")));
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(contains(r.err, "origin")) << r.err;
  EXPECT_FALSE(fs::exists(path("h.svg")));
  EXPECT_FALSE(fs::exists(path("h.plan")));
}

// D4: uav-sim with one unusable output writes none (before: s.json said "passed").
TEST_F(CliRobustness, SimWithAnUnusableOutputWritesNone) {
  const CliResult r = sim(lockstep_args("--svg " + q(path("nodir/x.svg")) + " --json " + q(path("s.json")) +
                                        " --log " + q(path("s.log"))));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "--svg")) << r.err;
  EXPECT_FALSE(fs::exists(path("s.json")));
  EXPECT_FALSE(fs::exists(path("s.log")));
}

// A run that fails with bad usage removes a stale file at a requested output
// path and says so; an input file is never touched.
TEST_F(CliRobustness, StaleOutputOfAnEarlierRunIsRemovedWhenTheRunFails) {
  const std::string good = seed_with_origin();
  write("old.json", "{\"status\": \"ok\"}\n");
  const CliResult r = plan(q(good) + " --labels 0 --json " + q(path("old.json")));
  EXPECT_EQ(r.status, 2);
  EXPECT_FALSE(fs::exists(path("old.json")));
  EXPECT_TRUE(contains(r.err, "old.json")) << r.err;
  EXPECT_TRUE(fs::exists(good));
}

TEST_F(CliRobustness, OutputNamingAnInputFileIsBadUsage) {
  const std::string good = seed_with_origin();
  const std::string before = slurp(good);
  CliResult r = plan(q(good) + " --json " + q(good));
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(contains(r.err, "input")) << r.err;
  EXPECT_EQ(slurp(good), before);
  // The same file through another spelling of its path.
  r = plan(q(good) + " --svg " + q(dir_.string() + "/./seed.toml"));
  EXPECT_EQ(r.status, 2);
  const std::string profile = write("p.toml", slurp(src("profiles/uav1.toml")));
  r = sim(lockstep_args("--json " + q(profile), src("scenarios/paper-uav1.toml"), profile));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "input")) << r.err;
  EXPECT_EQ(slurp(profile), slurp(src("profiles/uav1.toml")));
}

// Successful runs leave exactly the requested files (no temporaries), each
// complete; uav-sim's log and picture included.
TEST_F(CliRobustness, SuccessfulRunsLeaveExactlyTheRequestedFiles) {
  const std::string good = seed_with_origin();
  CliResult r = plan(q(good) + " --svg " + q(path("p.svg")) + " --qgc " + q(path("p.plan")) + " --geojson " +
                     q(path("p.geojson")) + " --json " + q(path("p.json")));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(others({"seed.toml", "p.svg", "p.plan", "p.geojson", "p.json"}), std::vector<std::string>{});
  EXPECT_TRUE(contains(slurp(path("p.svg")), "</svg>"));
  r = sim(lockstep_args("--json " + q(path("s.json")) + " --log " + q(path("s.log")) + " --app-log " +
                        q(path("s.app.log")) + " --svg " + q(path("s.svg"))));
  EXPECT_LE(r.status, 1) << r.err;  // 30 s do not reach the goal: the mission "failed", its report is written
  EXPECT_EQ(others({"seed.toml", "p.svg", "p.plan", "p.geojson", "p.json", "s.json", "s.log", "s.app.log", "s.svg"}),
            std::vector<std::string>{});
  EXPECT_TRUE(contains(slurp(path("s.json")), "\"passed\": false"));
  EXPECT_GT(fs::file_size(path("s.log")), 1000U);
}

TEST_F(CliRobustness, GenDbcFailedRunLeavesNoOutput) {
  write("x.dbc", "stale\n");
  const CliResult r = uavtest::run_cli(uavtest::bin_path("gen_dbc"), "--base 0x301 --output " + q(path("x.dbc")),
                                       Capture::kSeparate);
  EXPECT_EQ(r.status, 2);
  EXPECT_FALSE(fs::exists(path("x.dbc")));
  const CliResult d = uavtest::run_cli(uavtest::bin_path("gen_dbc"), "--output " + q(dir_.string()), Capture::kSeparate);
  EXPECT_EQ(d.status, 2);
  EXPECT_TRUE(contains(d.err, "directory")) << d.err;
  EXPECT_TRUE(fs::is_directory(dir_));
  const CliResult ok = uavtest::run_cli(uavtest::bin_path("gen_dbc"), "--output " + q(path("y.dbc")), Capture::kSeparate);
  EXPECT_EQ(ok.status, 0) << ok.err;
  EXPECT_TRUE(contains(slurp(path("y.dbc")), "BO_ "));
  EXPECT_EQ(others({"y.dbc"}), std::vector<std::string>{});
}

// uav-planner checks --json before it opens the CAN interface (this machine
// has no CAN: the open fails, exit 2) and leaves no stale summary behind.
TEST_F(CliRobustness, FlightProcessChecksItsJsonPathFirstAndLeavesNoStaleSummary) {
  const std::string common = "--profile " + q(src("profiles/uav1.toml")) + " --scenario " +
                             q(src("scenarios/paper-uav1.toml")) + " --no-mlock --duration-s 1";
  CliResult r = uavtest::run_cli(uavtest::bin_path("uav-planner"),
                                 common + " --can vcan0 --json " + q(path("nodir/x.json")), Capture::kSeparate);
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(contains(r.err, "--json")) << r.err;
  write("old.json", "{}\n");
  r = uavtest::run_cli(uavtest::bin_path("uav-planner"), common + " --can uav_no_such_if0 --json " + q(path("old.json")),
                       Capture::kSeparate);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_FALSE(fs::exists(path("old.json")));
}

// ---------------------------------------------------------------- bad input (D3)

TEST_F(CliRobustness, FaultsDirectoryIsBadInput) {
  const CliResult r = sim(lockstep_args("--faults " + q(dir_.string())));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "directory")) << r.err;
  EXPECT_FALSE(contains(r.err + r.out, "PASSED"));
}

TEST_F(CliRobustness, ScenarioThatIsADirectoryOrUnreadableGivesTheOsReason) {
  CliResult r = plan(q(dir_.string()));
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(contains(r.err, "Is a directory")) << r.err;
  fs::create_symlink(path("missing.toml"), path("dangling.toml"));
  r = plan(q(path("dangling.toml")));
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(contains(r.err, "No such file or directory")) << r.err;
  const std::string f = write("f.toml", "x = 1\n");
  r = plan(q(f + "/y.toml"));
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(contains(r.err, "Not a directory")) << r.err;
  if (::geteuid() != 0) {  // root reads any file
    const std::string locked = write("locked.toml", slurp(src("scenarios/paper-uav1.toml")));
    ::chmod(locked.c_str(), 0);
    r = plan(q(locked));
    EXPECT_EQ(r.status, 2);
    EXPECT_TRUE(contains(r.err, "Permission denied")) << r.err;
  }
  r = sim(lockstep_args("", dir_.string()));
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(contains(r.err, "Is a directory")) << r.err;
}

TEST_F(CliRobustness, StartEqualToGoalIsBadInput) {
  const std::string s = write("same.toml", with_line(slurp(src("scenarios/paper-uav1.toml")), "goal_m",
                                                     "goal_m = [2000, 1000, 500]"));
  const CliResult r = plan(q(s));
  EXPECT_EQ(r.status, 2) << r.out << r.err;
  EXPECT_TRUE(contains(r.err, "mission.goal_m")) << r.err;
}

// ---------------------------------------------------------------- DBC and unknown ids (D5)

TEST_F(CliRobustness, EmptyOrUnrelatedDbcIsBadInputAndUnknownIdsMakeTheLogNotClean) {
  const std::string log = write("bus.log", "(1.000000) vcan0 7FF#0102\n(1.100000) vcan0 7FF#0102\n");
  const std::string empty = write("empty.dbc", "VERSION \"\"\n");
  CliResult r = uavtest::run_cli(uavtest::bin_path("uav-plan"), "decode " + q(log) + " --dbc " + q(empty),
                                 Capture::kSeparate);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_TRUE(contains(r.err, "no messages")) << r.err;
  const std::string unrelated = write("other.dbc", "VERSION \"\"\nBO_ 100 Other: 2 X\n SG_ s : 0|16@1+ (1,0) [0|65535] \"\" X\n");
  r = uavtest::run_cli(uavtest::bin_path("uav-plan"), "decode " + q(log) + " --dbc " + q(unrelated),
                       Capture::kSeparate);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_TRUE(contains(r.err, "no frame")) << r.err;
  EXPECT_FALSE(contains(r.out, "log is clean"));
  // The built-in table on an unrelated log: bad input too (wrong id base).
  r = uavtest::run_cli(uavtest::bin_path("uav-plan"), "decode " + q(log) + " --summary-only", Capture::kSeparate);
  EXPECT_EQ(r.status, 2) << r.out;
  // A clean simulator log with 2 frames of an id the table does not know
  // (at the last frame's time, so nothing goes stale): counted, not clean.
  const CliResult s = sim(lockstep_args("--log " + q(path("sim.log")), src("scenarios/paper-uav1.toml"),
                                        src("profiles/uav1.toml"), 2));
  ASSERT_LE(s.status, 1) << s.err;
  r = uavtest::run_cli(uavtest::bin_path("uav-plan"), "decode " + q(path("sim.log")) + " --summary-only",
                       Capture::kSeparate);
  ASSERT_EQ(r.status, 0) << r.out;
  std::string text = slurp(path("sim.log"));
  const std::string last = text.substr(text.rfind('\n', text.size() - 2) + 1);
  const std::string stamp = last.substr(0, last.find(' '));
  text += stamp + " vcan0 7FF#0102\n" + stamp + " vcan0 7FF#0102\n";
  write("sim.log", text);
  r = uavtest::run_cli(uavtest::bin_path("uav-plan"), "decode " + q(path("sim.log")) + " --summary-only",
                       Capture::kSeparate);
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_TRUE(contains(r.out, "2 frames with unknown ids")) << r.out;
  EXPECT_FALSE(contains(r.out, "log is clean"));
}

// ---------------------------------------------------------------- implausible values (D6)

TEST_F(CliRobustness, ImplausibleProfileValuesAreRejectedNamingTheKey) {
  const std::string profile = slurp(src("profiles/uav1.toml"));
  // issue 12: cd0 = 1e-12 gave v_max 165 765 m/s with status ok.
  const std::string tiny_drag = write("drag.toml", with_line(profile, "cd0", "cd0 = 1e-12"));
  CliResult r = uavtest::run_cli(uavtest::bin_path("uav-plan"), "limits --profile " + q(tiny_drag),
                                 Capture::kSeparate);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_TRUE(contains(r.err, "airframe.cd0")) << r.err;
  // Every field plausible on its own, together 5 MW on a light airframe: the
  // model's top speed is far above Mach 0.5.
  const std::string rocket = write(
      "rocket.toml", with_line(with_line(profile, "power_sl_kw", "power_sl_kw = 4000.0"), "cd0", "cd0 = 0.006"));
  r = uavtest::run_cli(uavtest::bin_path("uav-plan"), "limits --profile " + q(rocket), Capture::kSeparate);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_TRUE(contains(r.err, "Mach 0.5")) << r.err;
  // issue 12: a profile l_min of 1e-4 m crashed uav-sim --lockstep inside step().
  const std::string short_seg = write("seg.toml", with_line(profile, "min_segment_m", "min_segment_m = 1e-4"));
  r = sim(lockstep_args("", src("scenarios/paper-uav1.toml"), short_seg));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "limits.min_segment_m")) << r.err;
}

TEST_F(CliRobustness, ScenarioValuesOutsideThePlannersRangesAreFileErrors) {
  const std::string seed = slurp(src("scenarios/paper-uav1.toml"));
  struct Case {
    std::string key, line, named;
  };
  for (const Case& c : {Case{"min_segment_m", "min_segment_m = 5e-4", "limits.min_segment_m"},  // crashed plan
                        Case{"x_m = [0", "x_m = [0, 1e12]", "world.x_m"},                   // crashed plan
                        Case{"spread_m = 1500", "spread_m = 1e-200", "world.peak[0].spread_m"},  // NaN terrain
                        Case{"z_m", "z_m = [0, 50000]", "world.z_m"}}) {
    const std::string s = write("s.toml", with_line(seed, c.key, c.line));
    const CliResult r = plan(q(s));
    EXPECT_EQ(r.status, 2) << c.line << ": " << r.out << r.err;
    EXPECT_TRUE(contains(r.err, c.named)) << c.line << ": " << r.err;
  }
}

// issue 12: a start where the engine gives no climb (and no level flight)
// exited 2 "limits not usable", as if the file were bad. It is what the
// aircraft can do there: a named outcome, exit 1.
TEST_F(CliRobustness, StartWithoutClimbIsANamedOutcomeNotBadInput) {
  std::string s = slurp(src("scenarios/paper-uav1-profile.toml"));
  s = with_line(s, "z_m", "z_m = [0, 10000]");
  s = with_line(s, "start_m", "start_m = [2000, 1000, 9000]");
  s = with_line(s, "isa_offset_k", "isa_offset_k = 40");
  s = with_line(s, "profile", "profile = " + std::string("\"") + src("profiles/uav1.toml") + "\"");
  const std::string f = write("high.toml", s);
  const CliResult r = plan(q(f) + " --json -");
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "no_climb")) << r.out;
  EXPECT_TRUE(contains(r.out, "\"status\": \"invalid_limits\"")) << r.out;
}

// ---------------------------------------------------------------- what a newcomer tripped on

// The number after `prefix` in `text` (NaN when missing).
double number_after(const std::string& text, const std::string& prefix) {
  const auto at = text.find(prefix);
  return at == std::string::npos ? std::nan("") : std::strtod(text.c_str() + at + prefix.size(), nullptr);
}

std::string line_with(const std::string& text, const std::string& what) {
  const auto at = text.find(what);
  if (at == std::string::npos) {
    return "";
  }
  const auto b = text.rfind('\n', at);
  const auto e = text.find('\n', at);
  return text.substr(b == std::string::npos ? 0 : b + 1, e == std::string::npos ? std::string::npos : e - b - 1);
}

std::string mission_args(const std::string& faults, const std::string& extra = "") {
  return "--lockstep --scenario " + uavtest::shell_quote(src("scenarios/paper-uav1.toml")) + " --profile " +
         uavtest::shell_quote(src("profiles/uav1.toml")) + " --faults " +
         uavtest::shell_quote(src("scenarios/faults/" + faults)) + " " + extra;
}

// Item 2: two goal times in one summary, the 2 s between them unexplained.
TEST_F(CliRobustness, TheSummaryExplainsTheTimeAfterTheGoal) {
  const CliResult r = sim(mission_args("hot-day-power-loss.toml"));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string stopped = line_with(r.out, "stopped:");
  const double goal = number_after(r.out, "goal: reached at ");
  ASSERT_TRUE(std::isfinite(goal)) << r.out;
  // "stopped: at 229.5 s mission time, 2.0 s after the goal was reached (--after-goal-s)"
  EXPECT_TRUE(contains(stopped, "after the goal was reached")) << stopped;
  EXPECT_NEAR(number_after(stopped, "stopped: at ") - number_after(stopped, "mission time, "), goal, 0.051)
      << stopped;
}

// Item 4: after an engine failure the summary showed 0.00 kW "after" and
// 19.90 kW "at the end" for the same limits, and the JSON 19896.9 W.
TEST_F(CliRobustness, EngineFailureSummaryAgreesWithItself) {
  const CliResult r = sim(mission_args("engine-failure.toml", "--json " + q(path("f.json"))));
  EXPECT_EQ(r.status, 0) << r.err;  // the glide ends at a landing site's gate (issue 11)
  const std::string after = line_with(r.out, "after  (");
  const std::string last = line_with(r.out, "last limits received");
  ASSERT_FALSE(after.empty()) << r.out;
  ASSERT_FALSE(last.empty()) << r.out;
  // A failed engine gives no power: both say 0, and the last set is marked unusable.
  EXPECT_DOUBLE_EQ(number_after(after, "available power "), 0.0) << after;
  EXPECT_DOUBLE_EQ(number_after(last, "available power "), 0.0) << last;
  EXPECT_TRUE(contains(last, "NOT VALID")) << last;
  const std::string json = slurp(path("f.json"));
  const auto at = json.find("\"last\"");
  ASSERT_NE(at, std::string::npos);
  EXPECT_DOUBLE_EQ(uavtest::json_number(std::string_view(json).substr(at), "power_available_w"), 0.0);
}

// Item 7: "NOT seen" next to PASSED read as a failure.
TEST_F(CliRobustness, AFaultWithoutAVisibleReactionDoesNotReadAsAFailure) {
  const CliResult r = sim(mission_args("flood.toml"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "result: PASSED"));
  EXPECT_FALSE(contains(r.out, "NOT seen")) << r.out;
  EXPECT_TRUE(contains(line_with(r.out, "fault[0] flood"), "no visible reaction")) << r.out;
}

// Item 7: the limits epoch wraps mod 16 on the bus without a word.
TEST_F(CliRobustness, WrappedLimitsEpochsAreExplained) {
  const CliResult r = sim(mission_args("cht-overheat.toml"));
  ASSERT_LE(r.status, 1) << r.err;
  const double epochs = number_after(line_with(r.out, "onboard application:"), "kept the route in force, ");
  ASSERT_GE(epochs, 16.0) << r.out;  // this schedule changes the limits often enough to wrap
  EXPECT_TRUE(contains(r.out, "mod 16")) << r.out;
}

// Item 7: the roadmap legend said "3689 edges", the text "edges 7137". The
// lattice planner draws its explored segments: picture and text agree.
TEST_F(CliRobustness, ExploredCountsAgreeBetweenPictureAndText) {
  const CliResult r = plan(q(src("scenarios/paper-uav1.toml")) + " --show-roadmap --svg " + q(path("r.svg")));
  ASSERT_EQ(r.status, 0) << r.err;
  const double drawn = number_after(r.out, "explored   ");
  ASSERT_GT(drawn, 20.0) << r.out;
  const std::string svg = slurp(path("r.svg"));
  EXPECT_TRUE(contains(svg, "explored by the search (" + std::to_string(static_cast<int>(drawn)) + " segments)"))
      << r.out;
}

// Item 6: the route-export example of docs/tools.md runs as written (from the
// repository root, into out/).
TEST_F(CliRobustness, TheDocumentedRouteExportExampleRuns) {
  const std::string doc = slurp(src("docs/tools.md"));
  const std::string cmd =
      "uav-plan plan scenarios/paper-uav1-georeferenced.toml --qgc out/route.waypoints --geojson out/route.geojson";
  ASSERT_TRUE(contains(doc, cmd)) << "docs/tools.md no longer shows the command this test runs";
  fs::create_directories(path("out"));
  fs::create_directories(path("scenarios"));
  fs::copy_file(src("scenarios/paper-uav1-georeferenced.toml"), path("scenarios/paper-uav1-georeferenced.toml"));
  const CliResult r = uavtest::run_cli(fs::absolute(uavtest::bin_path("uav-plan")).string(),
                                       cmd.substr(std::string("uav-plan ").size()),
                                       Capture::kSeparate, dir_.string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(slurp(path("out/route.waypoints")).rfind("QGC WPL 110\n", 0), 0U);
  EXPECT_TRUE(contains(slurp(path("out/route.geojson")), "\"LineString\""));
}

}  // namespace
