// The campaign's smoke test (label sim): `uav-sim --campaign` with 50
// missions on two worker processes, its JSON read by Python's own parser:
// every policy with every count; each count equal to its rows (the rows are
// the flights, the counts their sums); the intervals around the counts; the
// exit status as the engine-aware rows say (0 only without a clearance
// violation or contact where it flew a route); the same JSON from one
// process; the Markdown and the picture written; bad usage exits 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_runner.hpp"
#include "temp_dir.hpp"
#include "uav_sim_cli.hpp"

namespace {

using Result = uavtest::CliResult;  // stdout and stderr merged in `out`
using uavtest::contains;
using uavtest::read_file;

const auto& sim = simtest::run_uav_sim;

std::string tmpdir() { return uavtest::process_temp_dir("uav_campaign_cli"); }

}  // namespace

TEST(CampaignCli, FiftyMissionsOnTwoProcesses) {
  const std::string d = tmpdir();
  const std::string common = "--campaign --missions 50 --seed 11 --engine-failure-share 0.3 --quiet";
  const Result r = sim(common + " --jobs 2 --json " + d + "/c2.json --markdown " + d + "/c.md --svg " + d + "/c.svg");
  ASSERT_TRUE(r.status == 0 || r.status == 1) << r.out;
  // The JSON, checked by an independent parser; prints the engine-aware
  // missions with a route and a violation or contact.
  const std::string py =
      "import json,sys\n"
      "d=json.load(open(sys.argv[1]))\n"
      "keys=['goal_reached','clearance_violations','ground_contacts','no_route','stalls','landed_at_site']\n"
      "row={'goal_reached':lambda x:x['goal_reached'],'clearance_violations':lambda x:x['clearance_violation'],"
      "'ground_contacts':lambda x:x['ground_contact'],'no_route':lambda x:not x['route'],"
      "'stalls':lambda x:x['stall'],'landed_at_site':lambda x:x['landed_at_site']}\n"
      "assert d['campaign']['missions']==50 and len(d['mission_list'])==50\n"
      "for p in ['engine_aware','design_point','generic']:\n"
      "  q=d[p]; assert q['missions']==50 and len(q['rows'])==50\n"
      "  for k in keys:\n"
      "    n=sum(1 for x in q['rows'] if row[k](x)); assert q[k]==n,(p,k,q[k],n)\n"
      "    lo,hi=q['ci95'][k]; assert 0<=lo<=n/50<=hi<=1,(p,k,lo,hi)\n"
      "  for x in q['rows']:\n"
      "    assert (not x['ground_contact']) or x['clearance_violation']\n"
      "    assert x['clearance_violation']==(x['time_below_clearance_s']>0)\n"
      "    assert (not x['clearance_violation']) or x['min_clearance_m']<100.0\n"
      // Engine failures: landed_at_site against the simulator's own record of the flight: a landed flight
      // had its engine fail, did not touch the terrain, did not reach the goal, and ended before the time
      // limit (the glide ends at the gate); a flight that ended early otherwise touched the ground or reached
      // the goal. The offline policies have no glide route: they never land.
      "  fail=[m['faults']['engine_failure'] for m in d['mission_list']]\n"
      "  lim=[max(d['campaign']['duration_s'],m['faults']['engine_failure_at_s']+2400.0) if m['faults']['engine_failure']"
      " else d['campaign']['duration_s'] for m in d['mission_list']]\n"
      "  for x,f,t in zip(q['rows'],fail,lim):\n"
      "    if x['landed_at_site']:\n"
      "      assert f and x['engine_failed'] and x['gate_crossed'] and not x['ground_contact'],x\n"
      "      assert not x['goal_reached'] and x['mission_time_s']<t,x\n"
      "      assert -30.0<=x['gate_height_error_m']<=150.0,x\n"
      "    elif x['mission_time_s']<t-0.5:\n"
      "      assert x['ground_contact'] or x['goal_reached'] or x['gate_crossed'],x\n"
      "    assert f or not x['engine_failed']\n"
      "  if p!='engine_aware': assert q['landed_at_site']==0,p\n"
      "  e=q['engine_failure']; rs=[x for x,f in zip(q['rows'],fail) if f]\n"
      "  assert e['missions']==len(rs)==sum(fail)\n"
      "  ff=[x for x in rs if x['engine_failed'] and not x['goal_reached']]\n"
      "  assert e['failed_in_flight']==len(ff) and e['landed_at_site']==sum(x['landed_at_site'] for x in ff)\n"
      "  assert e['site_reachable']==sum(x['site_reachable'] for x in ff)\n"
      "  assert e['landed_where_reachable']==sum(x['landed_at_site'] and x['site_reachable'] for x in ff)\n"
      "for i,m in enumerate(d['mission_list']):\n"
      "  assert m['index']==i and -10<=m['isa_offset_k']<=30 and 300<=m['start_m'][2]<=3000\n"
      "  assert (len(m['landing_sites'])>0)<=m['faults']['engine_failure'] and len(m['landing_sites'])<=3\n"
      "ea=d['engine_aware']['engine_failure']\n"
      "assert sum(m['faults']['engine_failure'] for m in d['mission_list'])>=5\n"
      "assert d['engine_aware']['landed_at_site']>=1\n"
      "bad=sum(1 for x,m in zip(d['engine_aware']['rows'],d['mission_list'])"
      " if not m['faults']['engine_failure'] and x['route'] and x['clearance_violation'])\n"
      "bad+=ea['site_reachable']-ea['landed_where_reachable']\n"
      "print('unsafe', bad)\n";
  {
    std::ofstream f(d + "/check.py");
    f << py;
  }
  const Result c = uavtest::run_cli("/usr/bin/python3", d + "/check.py " + d + "/c2.json");
  ASSERT_EQ(c.status, 0) << c.out;
  ASSERT_TRUE(contains(c.out, "unsafe ")) << c.out;
  const bool safe = contains(c.out, "unsafe 0\n");
  EXPECT_EQ(r.status, safe ? 0 : 1) << c.out;

  // One process: the same JSON.
  const Result one = sim(common + " --jobs 1 --json " + d + "/c1.json");
  ASSERT_EQ(one.status, r.status) << one.out;
  EXPECT_EQ(read_file(d + "/c1.json"), read_file(d + "/c2.json"));

  const std::string md = read_file(d + "/c.md");
  EXPECT_TRUE(contains(md, "### Outcomes per policy")) << md.substr(0, 400);
  EXPECT_TRUE(contains(md, "--campaign --missions 50 --seed 11")) << md.substr(0, 400);
  const std::string svg = read_file(d + "/c.svg");
  EXPECT_TRUE(contains(svg, "class=\"rate-bar\""));
  EXPECT_TRUE(contains(svg, "uav:series=\"engine-aware\""));
}

// Bad input found after the outputs were declared (a profile that does not
// load, an output in a missing directory, an output that names an input):
// exit 2, a message naming the file, and no file at any requested path - an
// earlier run's file there is removed, so it cannot pass for this run's.
TEST(CampaignCli, BadInputLeavesNoOutputFile) {
  namespace fs = std::filesystem;
  const std::string d = tmpdir() + "/bad";
  fs::create_directories(d);
  const std::string bad_profile = d + "/broken.toml";
  {
    std::ofstream f(bad_profile);
    f << "[airframe\nmass_kg = 1\n";  // a TOML syntax error on line 1
  }
  const auto stale = [&d](const char* name) {
    std::ofstream f(d + "/" + name);
    f << "an earlier run's file\n";
    return d + "/" + name;
  };
  const std::string json = stale("c.json");
  const std::string md = stale("c.md");
  const std::string svg = stale("c.svg");
  const Result r = sim("--campaign --missions 2 --quiet --profile profiles/uav1.toml," + bad_profile +
                       " --json " + json + " --markdown " + md + " --svg " + svg);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_TRUE(contains(r.out, "broken.toml")) << r.out;
  EXPECT_FALSE(fs::exists(json)) << r.out;
  EXPECT_FALSE(fs::exists(md)) << r.out;
  EXPECT_FALSE(fs::exists(svg)) << r.out;

  const Result missing = sim("--campaign --missions 2 --quiet --json " + d + "/no/such/dir/c.json");
  EXPECT_EQ(missing.status, 2) << missing.out;
  EXPECT_TRUE(contains(missing.out, "--json")) << missing.out;

  const Result onto_input =
      sim("--campaign --missions 2 --quiet --profile profiles/uav1.toml --json profiles/uav1.toml");
  EXPECT_EQ(onto_input.status, 2) << onto_input.out;
  EXPECT_TRUE(fs::exists("profiles/uav1.toml"));

  // Nothing of the temporary files is left in the directory either.
  for (const auto& e : fs::directory_iterator(d)) {
    EXPECT_EQ(e.path().filename().string(), "broken.toml") << e.path();
  }
}

TEST(CampaignCli, BadUsageExitsTwo) {
  for (const char* args : {"--campaign --jobs 0", "--campaign --missions 0", "--campaign --mission 5 --missions 5",
                           "--campaign --scenario scenarios/paper-uav1.toml", "--campaign --profile nonexistent.toml",
                           "--lockstep --missions 5 --scenario scenarios/paper-uav1.toml --profile profiles/uav1.toml",
                           "--campaign --svg out.png", "--campaign --climb-margin-deg 21",
                           "--lockstep --climb-margin-deg 1 --scenario scenarios/paper-uav1.toml --profile profiles/uav1.toml"}) {
    const Result r = sim(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_TRUE(contains(r.out, "uav-sim: error:")) << args << "\n" << r.out;
  }
}
