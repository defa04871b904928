// QGC WPL 110 and GeoJSON export: read back with parsers written here and
// converted back to the scenario frame with an independent geodetic
// implementation (this file's own), so the test does not trust the code
// under test for the inverse.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "export/origin_config.hpp"
#include "export/route_export.hpp"
#include "mini_json.hpp"
#include "seed_scenario.hpp"
#include "temp_dir.hpp"
#include "uavcfg/toml_reader.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kA = 6378137.0;
constexpr double kF = 1.0 / 298.257223563;
constexpr double kE2 = kF * (2.0 - kF);

// Test-local geodetic (deg, deg, ellipsoidal m) -> ECEF.
std::array<double, 3> ecef(double lat_deg, double lon_deg, double h) {
  const double la = lat_deg * kPi / 180.0;
  const double lo = lon_deg * kPi / 180.0;
  const double n = kA / std::sqrt(1.0 - kE2 * std::sin(la) * std::sin(la));
  return {(n + h) * std::cos(la) * std::cos(lo), (n + h) * std::cos(la) * std::sin(lo),
          (n * (1.0 - kE2) + h) * std::sin(la)};
}

// Test-local ECEF -> ENU of an origin.
std::array<double, 3> enu(const std::array<double, 3>& p, double lat0_deg, double lon0_deg, double h0) {
  const auto o = ecef(lat0_deg, lon0_deg, h0);
  const double la = lat0_deg * kPi / 180.0;
  const double lo = lon0_deg * kPi / 180.0;
  const double d[3] = {p[0] - o[0], p[1] - o[1], p[2] - o[2]};
  return {-std::sin(lo) * d[0] + std::cos(lo) * d[1],
          -std::sin(la) * std::cos(lo) * d[0] - std::sin(la) * std::sin(lo) * d[1] + std::cos(la) * d[2],
          std::cos(la) * std::cos(lo) * d[0] + std::cos(la) * std::sin(lo) * d[1] + std::sin(la) * d[2]};
}

struct QgcItem {
  int index, current, frame, command;
  double p1, p2, p3, p4, lat, lon, alt;
  int autocontinue;
  std::string lat_text, lon_text;
};

// Strict reader of the QGC WPL 110 text format.
std::vector<QgcItem> parse_qgc(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line != "QGC WPL 110") {
    throw std::runtime_error("first line is not 'QGC WPL 110'");
  }
  std::vector<QgcItem> items;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    std::vector<std::string> f;
    std::size_t p = 0;
    for (;;) {
      const std::size_t t = line.find('\t', p);
      f.push_back(line.substr(p, t == std::string::npos ? std::string::npos : t - p));
      if (t == std::string::npos) {
        break;
      }
      p = t + 1;
    }
    if (f.size() != 12) {
      throw std::runtime_error("line " + std::to_string(line_no) + ": " + std::to_string(f.size()) +
                               " fields, need 12");
    }
    // Field i read whole by `parse` (std::stod, std::stoi); `what` names it in the error.
    auto field = [&](std::size_t i, auto parse, const char* what) {
      std::size_t used = 0;
      const auto v = parse(f[i], &used);
      if (used != f[i].size()) {
        throw std::runtime_error("line " + std::to_string(line_no) + ": bad " + what + " '" + f[i] + "'");
      }
      return v;
    };
    auto num = [&](std::size_t i) {
      return field(i, [](const std::string& t, std::size_t* used) { return std::stod(t, used); }, "number");
    };
    auto integer = [&](std::size_t i) {
      return field(i, [](const std::string& t, std::size_t* used) { return std::stoi(t, used); }, "integer");
    };
    items.push_back({integer(0), integer(1), integer(2), integer(3), num(4), num(5), num(6), num(7), num(8), num(9),
                     num(10), integer(11), f[8], f[9]});
  }
  return items;
}

int decimals(const std::string& s) {
  const auto dot = s.find('.');
  return dot == std::string::npos ? 0 : static_cast<int>(s.size() - dot - 1);
}

const uavexport::GeodeticOrigin kOrigin{47.397742, 8.545594, 488.0, 47.3};

uavexport::ScenarioGeoreference georef() {
  uavexport::ScenarioGeoreference g;
  EXPECT_EQ(uavexport::ScenarioGeoreference::make(kOrigin, g), uavexport::GeoStatus::kOk);
  return g;
}

TEST(QgcExport, SeedRouteRoundTripsWithinTenCentimetres) {
  const auto route = seed::uav1_route();
  const std::string text = uavexport::qgc_wpl_text(route, georef(), {0.0, 30.0});
  const std::vector<QgcItem> items = parse_qgc(text);
  ASSERT_EQ(items.size(), route.size() + 1);  // home + every route point
  for (std::size_t i = 0; i < items.size(); ++i) {
    const QgcItem& it = items[i];
    EXPECT_EQ(it.index, static_cast<int>(i));
    EXPECT_EQ(it.current, i == 0 ? 1 : 0);
    EXPECT_EQ(it.frame, 0);     // MAV_FRAME_GLOBAL (AMSL)
    EXPECT_EQ(it.command, 16);  // MAV_CMD_NAV_WAYPOINT
    EXPECT_EQ(it.autocontinue, 1);
    EXPECT_GE(decimals(it.lat_text), 8);
    EXPECT_GE(decimals(it.lon_text), 8);
    if (i > 0) {
      EXPECT_DOUBLE_EQ(it.p2, 30.0);  // acceptance radius
    }
    // Back to the scenario frame with this file's own geodesy: AMSL + N = ellipsoidal height.
    const std::size_t k = i == 0 ? 0 : i - 1;
    const auto local = enu(ecef(it.lat, it.lon, it.alt + kOrigin.geoid_undulation_m), kOrigin.lat_deg, kOrigin.lon_deg,
                           kOrigin.alt_amsl_m + kOrigin.geoid_undulation_m);
    EXPECT_NEAR(local[0], route[k].x_m, 0.1) << "item " << i;
    EXPECT_NEAR(local[1], route[k].y_m, 0.1) << "item " << i;
    EXPECT_NEAR(local[2], route[k].z_m, 0.1) << "item " << i;
    // What the format's precision allows is far better than 0.1 m.
    EXPECT_NEAR(local[0], route[k].x_m, 0.005);
    EXPECT_NEAR(local[1], route[k].y_m, 0.005);
    EXPECT_NEAR(local[2], route[k].z_m, 0.005);
  }
  // Home is the route's start.
  EXPECT_EQ(items[0].lat_text, items[1].lat_text);
  EXPECT_EQ(items[0].lon_text, items[1].lon_text);
}

TEST(QgcExport, RejectsRoutesThatCannotBeExported) {
  const auto geo = georef();
  EXPECT_THROW((void)uavexport::qgc_wpl_text({{0.0, 0.0, 100.0}}, geo), std::invalid_argument);
  uavexport::LocalRoute bad = seed::uav1_route();
  bad[2].z_m = std::nan("");
  try {
    (void)uavexport::qgc_wpl_text(bad, geo);
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("waypoint 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)uavexport::qgc_wpl_text(seed::uav1_route(), geo, {-1.0, 0.0}), std::invalid_argument);
}

TEST(GeoJsonExport, StructureAndCoordinates) {
  const auto route = seed::uav1_route();
  uavexport::GeoJsonOptions o;
  o.route_name = "seed \"UAV1\"";
  o.turn_radius_m = 726.2;
  const std::string text = uavexport::geojson_text(route, georef(), o);
  const minijson::Value doc = minijson::parse(text);
  EXPECT_EQ(doc["type"].str(), "FeatureCollection");
  const minijson::Value& features = doc["features"];
  ASSERT_EQ(features.size(), route.size() + 1);
  const minijson::Value& line = features[0];
  EXPECT_EQ(line["type"].str(), "Feature");
  EXPECT_EQ(line["geometry"]["type"].str(), "LineString");
  EXPECT_EQ(line["properties"]["name"].str(), "seed \"UAV1\"");
  EXPECT_NEAR(line["properties"]["turn_radius_m"].num(), 726.2, 1e-9);
  const minijson::Value& coords = line["geometry"]["coordinates"];
  ASSERT_EQ(coords.size(), route.size());
  double length = 0.0;
  for (std::size_t i = 0; i < route.size(); ++i) {
    ASSERT_EQ(coords[i].size(), 3U);
    // [lon, lat, ellipsoidal height] (RFC 7946 order).
    const auto local = enu(ecef(coords[i][1].num(), coords[i][0].num(), coords[i][2].num()), kOrigin.lat_deg,
                           kOrigin.lon_deg, kOrigin.alt_amsl_m + kOrigin.geoid_undulation_m);
    EXPECT_NEAR(local[0], route[i].x_m, 0.01);
    EXPECT_NEAR(local[1], route[i].y_m, 0.01);
    EXPECT_NEAR(local[2], route[i].z_m, 0.01);
    if (i > 0) {
      length += std::sqrt(std::pow(route[i].x_m - route[i - 1].x_m, 2) + std::pow(route[i].y_m - route[i - 1].y_m, 2) +
                          std::pow(route[i].z_m - route[i - 1].z_m, 2));
    }
  }
  // The seed paper prints cost 89.41 hm for this route.
  EXPECT_NEAR(line["properties"]["length_3d_m"].num(), 8941.0, 1.0);
  EXPECT_NEAR(line["properties"]["length_3d_m"].num(), length, 1e-3);

  // The seed's printed climb angles of the four legs (deg).
  const double printed_climb[] = {4.89, 16.34, 2.44, 15.76};
  for (std::size_t i = 0; i < route.size(); ++i) {
    const minijson::Value& pt = features[i + 1];
    EXPECT_EQ(pt["geometry"]["type"].str(), "Point");
    const minijson::Value& pr = pt["properties"];
    EXPECT_EQ(static_cast<std::size_t>(pr["index"].num()), i);
    EXPECT_EQ(pr["role"].str(), i == 0 ? "start" : (i + 1 == route.size() ? "goal" : "waypoint"));
    EXPECT_NEAR(pr["z_m"].num(), route[i].z_m, 1e-3);
    // The point repeats the line's vertex; ellipsoidal height = AMSL + N.
    EXPECT_NEAR(pt["geometry"]["coordinates"][0].num(), coords[i][0].num(), 1e-12);
    EXPECT_NEAR(pt["geometry"]["coordinates"][2].num() - pr["alt_amsl_m"].num(), kOrigin.geoid_undulation_m, 2e-3);
    if (i > 0) {
      EXPECT_NEAR(std::fabs(pr["leg_climb_angle_deg"].num()), printed_climb[i - 1], 0.01) << "leg " << i;
    } else {
      EXPECT_FALSE(pr.has("leg_climb_angle_deg"));
    }
    EXPECT_EQ(pr.has("turn_angle_deg"), i > 0 && i + 1 < route.size());
  }
}

using TempDir = uavtest::TempDirTest;

using WriteTextFile = TempDir;

TEST_F(WriteTextFile, WritesAtomicallyAndNamesThePathOnFailure) {
  const std::string p = (dir_ / "a.txt").string();
  uavexport::write_text_file(p, "hello\n");
  std::ifstream f(p);
  std::string s((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_EQ(s, "hello\n");
  EXPECT_FALSE(std::filesystem::exists(p + ".tmp"));
  const std::string bad = (dir_ / "no" / "such" / "dir" / "b.txt").string();
  try {
    uavexport::write_text_file(bad, "x");
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
}

using OriginConfig = TempDir;

TEST_F(OriginConfig, ReadsTheMissionOriginAndRejectsPartialOnes) {
  auto load = [&](const std::string& toml) {
    const std::string p = (dir_ / "s.toml").string();
    std::ofstream(p) << toml;
    return uavcfg::Document(p);
  };
  {
    const uavcfg::Document d =
        load("[mission]\norigin_lat_deg = 47.397742\norigin_lon_deg = 8.545594\norigin_alt_m = 488\n");
    uavcfg::TableReader root = d.root();
    uavcfg::TableReader mission = root.table("mission");
    const auto o = uavexport::read_geodetic_origin(mission);
    ASSERT_TRUE(o.has_value());
    EXPECT_DOUBLE_EQ(o->lat_deg, 47.397742);
    EXPECT_DOUBLE_EQ(o->lon_deg, 8.545594);
    EXPECT_DOUBLE_EQ(o->alt_amsl_m, 488.0);
    EXPECT_DOUBLE_EQ(o->geoid_undulation_m, 0.0);
    EXPECT_NO_THROW(mission.finish());  // every key was consumed
  }
  {
    const uavcfg::Document d = load("[mission]\nname = \"x\"\n");
    uavcfg::TableReader root = d.root();
    uavcfg::TableReader mission = root.table("mission");
    EXPECT_FALSE(uavexport::read_geodetic_origin(mission).has_value());
  }
  {
    const uavcfg::Document d = load("[mission]\norigin_lat_deg = 47.0\norigin_alt_m = 488\n");
    uavcfg::TableReader root = d.root();
    uavcfg::TableReader mission = root.table("mission");
    try {
      (void)uavexport::read_geodetic_origin(mission);
      FAIL() << "expected ConfigError";
    } catch (const uavcfg::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("mission.origin_lon_deg"), std::string::npos) << e.what();
    }
  }
  {
    const uavcfg::Document d = load("[mission]\norigin_lat_deg = 97.0\norigin_lon_deg = 8.5\norigin_alt_m = 488\n");
    uavcfg::TableReader root = d.root();
    uavcfg::TableReader mission = root.table("mission");
    EXPECT_THROW((void)uavexport::read_geodetic_origin(mission), uavcfg::ConfigError);
  }
}

}  // namespace
