// The uav-sim command line: --help, usage and file errors (exit 2 with one
// clear line), a lockstep mission that passes (0) and one that is cut short
// (1), its JSON parsed by an independent parser, the picture, the replay of
// its log (same routes: 0; a tampered log: 1), the flyability study, and the
// SocketCAN mode's interface errors (this machine's kernel has no CAN; the
// vcan run is the hil test hil_mission).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "require.hpp"
#include "temp_dir.hpp"
#include "uav_sim_cli.hpp"

namespace {

using Result = uavtest::CliResult;  // stdout and stderr merged in `out`
using uavtest::contains;
using uavtest::read_file;

const auto& run = simtest::run_uav_sim;

std::string tmpdir() { return uavtest::process_temp_dir("uav_sim_cli"); }

const std::string kFiles = "--scenario scenarios/paper-uav1.toml --profile profiles/uav1.toml";
const std::string kMain = kFiles + " --faults scenarios/faults/hot-day-power-loss.toml";

}  // namespace

TEST(UavSimCli, HelpListsEveryModeAndOption) {
  const Result r = run("--help");
  EXPECT_EQ(r.status, 0);
  for (const char* opt : {"--lockstep", "--can", "--replay", "--flyability", "--scenario", "--profile", "--faults",
                          "--log", "--duration-s", "--json", "--svg", "--png", "--seed", "--rate-hz", "--time-scale",
                          "--replay-tolerance-m", "--sched-fifo", "exit status"}) {
    EXPECT_TRUE(contains(r.out, opt)) << opt;
  }
}

TEST(UavSimCli, BadUsageExitsTwoWithAClearMessage) {
  struct Case {
    std::string args;
    const char* message;
  };
  for (const Case& c : {Case{kFiles, "give exactly one of"}, Case{"--lockstep --can vcan0 " + kFiles, "exactly one"},
                        Case{"--lockstep --profile profiles/uav1.toml", "--scenario is required"},
                        Case{"--lockstep --scenario scenarios/paper-uav1.toml", "--profile is required"},
                        Case{"--lockstep " + kFiles + " --duration-s -3", "--duration-s"},
                        Case{"--lockstep " + kFiles + " --duration-s abc", "duration-s"},
                        Case{"--lockstep " + kFiles + " --time-scale 4", "--time-scale is for"},
                        Case{"--lockstep " + kFiles + " --svg out.png", "must name a .svg file"},
                        Case{"--lockstep " + kFiles + " --bogus 1", "bogus"},
                        Case{"--lockstep " + kFiles + " --rate-hz 0", "--rate-hz"},
                        Case{"--replay x.log " + kFiles + " --svg a.svg", "takes no"},
                        Case{"--replay x.log " + kFiles + " --app-log a.txt", "--app-log is for --lockstep"},
                        Case{"--lockstep " + kFiles + " --app-log -", "--app-log needs a file name"},
                        Case{"--can vcan0 " + kFiles + " --sched-fifo 200", "--sched-fifo"}}) {
    const Result r = run(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.out;
    EXPECT_TRUE(contains(r.out, c.message)) << c.args << "\n" << r.out;
  }
}

TEST(UavSimCli, BadFilesExitTwoNamingTheFileAndKey) {
  const std::string bad = tmpdir() + "/bad-faults.toml";
  std::ofstream(bad) << "[[fault]]\ntype = \"engine_power_loss\"\nat_s = 10.0\nfraction = 1.5\n";
  const std::string log = tmpdir() + "/bad.log";
  std::ofstream(log) << "(0000000000.000000) vcan0 310#00\nnot a frame\n";
  struct Case {
    std::string args;
    std::vector<const char*> named;  // every one must be in the message
  };
  const Case cases[] = {
      {"--lockstep --scenario scenarios/nope.toml --profile profiles/uav1.toml", {"scenarios/nope.toml"}},
      {"--lockstep " + kFiles + " --faults " + bad, {"bad-faults.toml", "fault[0].fraction"}},
      {"--replay " + log + " " + kFiles, {"bad.log:2"}},
      {"--lockstep " + kFiles + " --log /nonexistent-dir/x.log", {"/nonexistent-dir/x.log"}},
      {"--lockstep " + kFiles + " --app-log /nonexistent-dir/app.txt", {"/nonexistent-dir/app.txt"}},
  };
  for (const Case& c : cases) {
    const Result r = run(c.args);
    EXPECT_EQ(r.status, 2) << c.args;
    for (const char* name : c.named) {
      EXPECT_TRUE(contains(r.out, name)) << c.args << "\n" << r.out;
    }
  }
}

TEST(UavSimCli, TheMainMissionPassesWithSummaryJsonLogAndPicture) {
  const std::string d = tmpdir();
  const Result r = run("--lockstep " + kMain + " --log " + d + "/m.log --json " + d + "/m.json --svg " + d +
                       "/m.svg --app-log " + d + "/app.txt");
  ASSERT_EQ(r.status, 0) << r.out;
  // The onboard application's own log: the two plans and routes, the new
  // limits epoch at the loss, each line stamped with the flight time.
  const std::string app = read_file(d + "/app.txt");
  for (const char* s : {"] info startup: planner started", "info plan: replan (start_of_flight)",
                        "info plan: replan (limits_changed)", "info route: route 0:", "info route: route 1:",
                        "info limits: limits epoch 3"}) {
    EXPECT_TRUE(contains(app, s)) << s << "\n" << app;
  }
  EXPECT_EQ(app.rfind("[0.000] ", 0), 0U) << app.substr(0, 80);
  for (const char* s : {"power loss 30 % at 60.0 s", "before", "after", "LIMITS_CHANGED", "cross-track max",
                        "clearance: min", "goal: reached", "result: PASSED"}) {
    EXPECT_TRUE(contains(r.out, s)) << s << "\n" << r.out;
  }
  const std::string svg = read_file(d + "/m.svg");
  EXPECT_TRUE(contains(svg, "<svg"));
  EXPECT_TRUE(contains(svg, "flown-track"));
  EXPECT_TRUE(contains(svg, "planned-route"));
  EXPECT_TRUE(contains(svg, "fault-event"));
  EXPECT_TRUE(contains(read_file(d + "/m.log"), "(0000000000.000000) vcan0 "));
  if (access("/usr/bin/python3", X_OK) != 0) {
    UAV_SKIP_OR_FAIL("UAV_REQUIRE_TOOLS", "needs /usr/bin/python3 to parse the JSON independently");
  }
  // An independent parser reads the JSON; the figures agree with the text.
  const std::string py =
      "import json,sys; d=json.load(open(sys.argv[1])); "
      "assert d['result']['passed'] and d['result']['goal_reached'] and d['result']['clearance_kept']; "
      "assert d['clearance']['min_m'] >= d['clearance']['required_m'] == 100; "
      "assert [r['reason'] for r in d['routes']] == ['START_OF_FLIGHT', 'LIMITS_CHANGED', 'ROUTE_VIOLATES_LIMITS']; "
      "e = d['limits']['events'][1]; assert e['label'] == 'power loss 30 %' and e['replanned']; "
      "assert e['after']['theta_max_deg'] < e['before']['theta_max_deg'] - 5; "
      "assert abs(e['after']['power_available_w'] / e['before']['power_available_w'] - 0.7) < 0.01; "
      "assert all(f['seen'] for f in d['faults']); "
      "assert len(d['limits']['over_time']) > 200; print('json ok')";
  const Result py_run = uavtest::run_cli("/usr/bin/python3", "-c \"" + py + "\" " + d + "/m.json");
  EXPECT_EQ(py_run.status, 0) << py_run.out;
  EXPECT_TRUE(contains(py_run.out, "json ok")) << py_run.out;
}

TEST(UavSimCli, AMissionCutShortRanButFailedAndExitsOne) {
  const Result r = run("--lockstep " + kMain + " --duration-s 30");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_TRUE(contains(r.out, "goal not reached")) << r.out;
}

TEST(UavSimCli, TheReplayOfALockstepLogReproducesTheRoutesAndATamperedOneDoesNot) {
  const std::string d = tmpdir();
  ASSERT_EQ(run("--lockstep " + kMain + " --log " + d + "/r.log --quiet").status, 0);
  Result r = run("--replay " + d + "/r.log " + kFiles);
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "same routes")) << r.out;
  // Without the ENG_AUX frames after 50 s the fresh planner never learns of
  // the power loss: its routes differ from the recorded ones.
  std::ifstream in(d + "/r.log");
  std::ofstream out(d + "/t.log");
  std::string line;
  while (std::getline(in, line)) {
    const bool late = line.compare(1, 10, "0000000050") >= 0;
    if (!(late && contains(line, " vcan0 312#"))) {
      out << line << "\n";
    }
  }
  out.close();
  r = run("--replay " + d + "/t.log " + kFiles);
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_TRUE(contains(r.out, "DIFFERENT")) << r.out;
}

TEST(UavSimCli, TheFlyabilityStudyWritesItsTable) {
  const std::string d = tmpdir();
  const Result r = run("--flyability " + kFiles + " --markdown " + d + "/f.md --json " + d + "/f.json");
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string md = read_file(d + "/f.md");
  EXPECT_TRUE(contains(md, "| 500 m | ISA | engine model |"));
  EXPECT_TRUE(contains(md, "| 3000 m | ISA+20 | generic |"));
  EXPECT_TRUE(contains(md, "closed loop"));
  EXPECT_TRUE(contains(read_file(d + "/f.json"), "\"max_cross_track_ratio\""));
}

TEST(UavSimCli, SocketCanModeRefusesAnUnusableInterface) {
  // Without CAN in the kernel: the one-line reason and exit 2; with it (a
  // host with vcan): a missing interface is named.
  const Result r = run("--can vcan-nope " + kMain + " --duration-s 1");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_TRUE(contains(r.out, "no CAN support") || contains(r.out, "'vcan-nope' does not exist")) << r.out;
  const Result b = run("--can vcan0 " + kFiles + " --faults scenarios/faults/tx-busy.toml");
  EXPECT_EQ(b.status, 2) << b.out;
  EXPECT_TRUE(contains(b.out, "only the lockstep mode")) << b.out;
}
