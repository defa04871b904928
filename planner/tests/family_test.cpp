// The onboard planner over the whole scenario family (scenarios/family, seed
// 1 of each scenario) against the offline reference solver's committed table
// (scenarios/family/reference.csv, uav-ref table --effort large): an
// independent implementation with a finer lattice and its own refinement.
// Every route must pass the independent checker; where the reference found a
// route the planner must find one in at least 99.5 % of the scenarios, at a
// cost of at most 1.02 times the reference's at the median and 1.10 times at
// the 95th percentile. (docs/planner.md has the full sweep, seeds 1..10.)
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"
#include "uavcfg/scenario_loader.hpp"

namespace {

struct Ref {
  bool found = false;
  double cost_m = 0.0;
};

std::map<std::string, Ref> read_reference(const std::string& path) {
  std::ifstream f(path);
  std::map<std::string, Ref> out;
  std::string line;
  std::getline(f, line);  // header: file,status,cost_m,...
  while (std::getline(f, line)) {
    std::stringstream ss(line);
    std::string file;
    std::string status;
    std::string cost;
    std::getline(ss, file, ',');
    std::getline(ss, status, ',');
    std::getline(ss, cost, ',');
    Ref r;
    r.found = status == "route";
    if (r.found) {
      r.cost_m = std::stod(cost);
    }
    out[file] = r;
  }
  return out;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, k == 0 ? 0 : k - 1)];
}

}  // namespace

// Seeds 1..10 of every scenario: the measure (docs/planner.md), the
// same runs as `uav-plan sweep --family scenarios/family --seeds 1..10`.
TEST(Family, SeedsOneToTenOfEveryScenarioAgainstTheReference) {
  namespace fs = std::filesystem;
  const std::string dir = ptest::source_dir() + "/scenarios/family";
  const auto ref = read_reference(dir + "/reference.csv");
  ASSERT_GE(ref.size(), 200U);
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".toml") {
      files.push_back(e.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  ASSERT_EQ(files.size(), ref.size());
  auto p = ptest::make_planner();
  std::size_t ref_found = 0;
  std::size_t found = 0;
  std::vector<double> ratios;
  std::vector<std::string> missed;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    for (const std::string& file : files) {
      uavcfg::Scenario s = uavcfg::load_scenario(file);
      s.config.seed = seed;
      ASSERT_EQ(p->reset(s.world, s.config), planner::PlanStatus::kNotStarted) << file;
      const auto& r = p->plan(s.query, s.limits);
      const std::string name = fs::path(file).filename().string();
      const Ref& rf = ref.at(name);
      if (r.status == planner::PlanStatus::kOk) {
        EXPECT_TRUE(ptest::checked_route(s.world, r, s.limits, s.query)) << name;
      } else {
        // A named status, and the route empty.
        EXPECT_TRUE(r.status == planner::PlanStatus::kNoRoute) << name << ": " << planner::to_string(r.status);
        EXPECT_TRUE(r.route.empty()) << name;
      }
      if (rf.found) {
        ++ref_found;
        if (r.status == planner::PlanStatus::kOk) {
          ++found;
          ratios.push_back(r.route.cost_m / rf.cost_m);
        } else {
          missed.push_back(name + "/" + std::to_string(seed));
        }
      }
    }
  }
  std::string list;
  for (const auto& m : missed) {
    list += " " + m;
  }
  std::printf("family seeds 1..10: %zu/%zu where the reference found a route (missed:%s); cost / reference median %.4f "
              "p95 %.4f max %.4f\n",
              found, ref_found, list.c_str(), quantile(ratios, 0.5), quantile(ratios, 0.95), quantile(ratios, 1.0));
  EXPECT_GE(static_cast<double>(found), 0.995 * static_cast<double>(ref_found)) << "missed:" << list;
  ASSERT_FALSE(ratios.empty());
  EXPECT_LE(quantile(ratios, 0.5), 1.02);
  EXPECT_LE(quantile(ratios, 0.95), 1.10);
}
