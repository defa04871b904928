// End to end through `uav-plan plan`: the real planner's route for the seed
// scenario, drawn and exported by the hook in cmd_plan.cpp, read back here.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_runner.hpp"
#include "mini_json.hpp"
#include "mini_xml.hpp"
#include "svg_test_util.hpp"
#include "scenario_text.hpp"
#include "temp_dir.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;

const auto& slurp = uavtest::read_file;
using uavtest::with_origin;

class CliPlan : public uavtest::TempDirTest {
 protected:
  static uavtest::CliResult run(const std::string& args) {
    return uavtest::run_cli(UAV_PLAN_BIN, "plan " + args, uavtest::Capture::kSeparate);
  }
};

TEST_F(CliPlan, SeedScenarioPictureAndQgcExportOfThePlannersRoute) {
  const std::string scenario = path("seed.toml");
  std::ofstream(scenario) << with_origin(slurp(std::string(UAV_TOOLS_SOURCE_DIR) + "/scenarios/paper-uav1.toml"));
  const uavtest::CliResult r = run(scenario + " --json - --svg " + path("p.svg") + " --qgc " + path("p.waypoints") +
                                   " --geojson " + path("p.geojson"));
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const minijson::Value j = minijson::parse(r.out);
  ASSERT_EQ(j["status"].str(), "ok");
  const minijson::Value& wps = j["waypoints"];
  ASSERT_GE(wps.size(), 2U);

  // Picture: one polyline point per planner waypoint, one arc (or marked skip) per interior waypoint.
  const auto root = minixml::parse(slurp(path("p.svg")));
  EXPECT_EQ(svgtest::non_svg11(*root), "");
  const svgtest::MapTransform t(*root->by_id("map"));
  const auto lines = root->by_id("route")->all("polyline", "route");
  ASSERT_EQ(lines.size(), 1U);
  const auto pts = svgtest::parse_points(lines[0]->attr("points"));
  ASSERT_EQ(pts.size(), wps.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_NEAR(pts[i].first, t.px(wps[i][0].num()), 0.01);
    EXPECT_NEAR(pts[i].second, t.py(wps[i][1].num()), 0.01);
  }
  const std::size_t arcs =
      root->by_id("route")->all("path", "turn-arc").size() + root->by_id("route")->all("g", "turn-arc-skipped").size();
  EXPECT_EQ(arcs, wps.size() - 2);
  EXPECT_FALSE(root->by_id("terrain")->all("path", "contour-band").empty());
  const minixml::Element* prof = root->by_id("profile");
  ASSERT_NE(prof, nullptr);
  EXPECT_EQ(prof->all("polyline", "profile-terrain").size(), 1U);
  EXPECT_EQ(prof->all("polyline", "profile-clearance").size(), 1U);
  // The route checker accepted the route, so it never dips below the clearance line.
  EXPECT_GE(std::stod(prof->all("g", "profile-min-margin")[0]->attr("uav:min-margin-m")), 0.0);

  // QGC: home + every waypoint; back to local metres with this file's own geodesy.
  std::istringstream q(slurp(path("p.waypoints")));
  std::string line;
  ASSERT_TRUE(std::getline(q, line));
  EXPECT_EQ(line, "QGC WPL 110");
  const double a = 6378137.0;
  const double f = 1.0 / 298.257223563;
  const double e2 = f * (2.0 - f);
  auto ecef = [&](double lat_deg, double lon_deg, double h) {
    const double la = lat_deg * kPi / 180.0;
    const double lo = lon_deg * kPi / 180.0;
    const double n = a / std::sqrt(1.0 - e2 * std::sin(la) * std::sin(la));
    return std::array<double, 3>{(n + h) * std::cos(la) * std::cos(lo), (n + h) * std::cos(la) * std::sin(lo),
                                 (n * (1.0 - e2) + h) * std::sin(la)};
  };
  const auto o = ecef(47.397742, 8.545594, 488.0);
  const double la0 = 47.397742 * kPi / 180.0;
  const double lo0 = 8.545594 * kPi / 180.0;
  std::size_t item = 0;
  while (std::getline(q, line)) {
    std::istringstream fs(line);
    std::vector<std::string> col;
    std::string c;
    while (std::getline(fs, c, '\t')) {
      col.push_back(c);
    }
    ASSERT_EQ(col.size(), 12U) << line;
    const auto p = ecef(std::stod(col[8]), std::stod(col[9]), std::stod(col[10]));
    const double d[3] = {p[0] - o[0], p[1] - o[1], p[2] - o[2]};
    const double east = -std::sin(lo0) * d[0] + std::cos(lo0) * d[1];
    const double north =
        -std::sin(la0) * std::cos(lo0) * d[0] - std::sin(la0) * std::sin(lo0) * d[1] + std::cos(la0) * d[2];
    const double up =
        std::cos(la0) * std::cos(lo0) * d[0] + std::cos(la0) * std::sin(lo0) * d[1] + std::sin(la0) * d[2];
    const std::size_t k = item == 0 ? 0 : item - 1;
    ASSERT_LT(k, wps.size());
    EXPECT_NEAR(east, wps[k][0].num(), 0.1) << "item " << item;
    EXPECT_NEAR(north, wps[k][1].num(), 0.1) << "item " << item;
    EXPECT_NEAR(up, wps[k][2].num(), 0.1) << "item " << item;
    ++item;
  }
  EXPECT_EQ(item, wps.size() + 1);
  const minijson::Value g = minijson::parse(slurp(path("p.geojson")));
  EXPECT_EQ(g["features"][0]["geometry"]["coordinates"].size(), wps.size());
  EXPECT_EQ(j["outputs"]["svg"].str(), path("p.svg"));
  EXPECT_EQ(j["outputs"]["qgc"].str(), path("p.waypoints"));
}

TEST_F(CliPlan, ExportWithoutOriginIsAClearError) {
  const uavtest::CliResult r =
      run(std::string(UAV_TOOLS_SOURCE_DIR) + "/scenarios/paper-uav1.toml --qgc " + path("x.waypoints"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("origin_lat_deg"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(path("x.waypoints")));
}

}  // namespace
