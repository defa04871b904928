// The uav-planner command line and its error paths (this machine's kernel
// has no CAN: the interface error path is what can run here; the vcan run is
// the hil test firmware_hil_smoke).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "cli_runner.hpp"

namespace {

using uavtest::CliResult;
using uavtest::contains;

CliResult run(const std::string& args) {
  return uavtest::run_cli(uavtest::bin_path("uav-planner"), args);
}

const std::string kFiles = "--profile profiles/uav1.toml --scenario scenarios/paper-uav1.toml";

TEST(UavPlannerCli, HelpListsEveryOption) {
  const CliResult r = run("--help");
  EXPECT_EQ(r.status, 0);
  for (const char* opt : {"--can", "--profile", "--scenario", "--rate-hz", "--sched-fifo", "--no-mlock",
                          "--duration-s", "--log-level", "--time-scale", "--json", "exit status"}) {
    EXPECT_TRUE(contains(r.out, opt)) << opt;
  }
}

TEST(UavPlannerCli, BadUsageExitsTwoWithOneLine) {
  CliResult r = run("");
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(contains(r.out, "--can is required")) << r.out;
  r = run("--can vcan0 --profile profiles/uav1.toml");
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(contains(r.out, "--scenario is required")) << r.out;
  r = run("--can vcan0 " + kFiles + " --bogus 1");
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(contains(r.out, "unknown option --bogus")) << r.out;
  r = run("--can vcan0 " + kFiles + " --rate-hz 0");
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(contains(r.out, "--rate-hz")) << r.out;
  r = run("--can vcan0 " + kFiles + " --time-scale -3");
  EXPECT_EQ(r.status, 2);
  r = run("--can vcan0 " + kFiles + " --sched-fifo 100");
  EXPECT_EQ(r.status, 2);
  r = run("--can vcan0 " + kFiles + " --log-level chatty");
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(contains(r.out, "chatty")) << r.out;
}

TEST(UavPlannerCli, BadFilesExitTwoNamingTheFile) {
  CliResult r = run("--can vcan0 --profile profiles/nope.toml --scenario scenarios/paper-uav1.toml");
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(contains(r.out, "profiles/nope.toml")) << r.out;
  // A scenario whose box does not fit the route transfer's coordinates.
  const char* tmp = std::getenv("TMPDIR");
  const std::string path = std::string(tmp != nullptr ? tmp : "/tmp") + "/uav_planner_cli_big_box.toml";
  {
    std::ofstream f(path);
    f << "[world]\nx_m = [0, 60000]\ny_m = [0, 8000]\nz_m = [0, 3000]\nclearance_m = 100\n"
         "[mission]\nstart_m = [2000, 1000, 500]\ngoal_m = [7000, 7000, 800]\n"
         "[limits]\nmax_climb_deg = 20\nmax_turn_deg = 40\nmin_segment_m = 1200\nrange_m = 100000\n"
         "[planner]\nseed = 1\n";
  }
  r = run("--can vcan0 --profile profiles/uav1.toml --scenario " + path);
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(contains(r.out, "cannot fly this scenario")) << r.out;
  std::remove(path.c_str());
}

TEST(UavPlannerCli, MissingInterfaceOrNoCanKernelExitsTwoWithAClearError) {
  const CliResult r = run("--can uavnope0 " + kFiles + " --no-mlock --duration-s 1");
  EXPECT_EQ(r.status, 2);
  struct stat st {};
  if (stat("/proc/net/can", &st) != 0) {
    // No CAN in this kernel (this project's build machines).
    EXPECT_TRUE(contains(r.out, "the kernel has no CAN support")) << r.out;
  } else {
    EXPECT_TRUE(contains(r.out, "'uavnope0' does not exist")) << r.out;
  }
  const CliResult bad = run("--can this-name-is-far-too-long " + kFiles + " --no-mlock");
  EXPECT_EQ(bad.status, 2);
}

}  // namespace
