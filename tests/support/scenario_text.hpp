#pragma once
// Edits of scenario file text for the command-line tests.
#include <gtest/gtest.h>

#include <string>

namespace uavtest {

// `scenario_text` with a fixed geodetic origin added to its [mission] table,
// so the commands may export the route (the tests check the exported
// positions against this origin).
[[nodiscard]] inline std::string with_origin(const std::string& scenario_text) {
  const std::string key = "[mission]\n";
  const auto at = scenario_text.find(key);
  EXPECT_NE(at, std::string::npos);
  std::string s = scenario_text;
  s.insert(at + key.size(), "origin_lat_deg = 47.397742\norigin_lon_deg = 8.545594\norigin_alt_m = 488\n");
  return s;
}

}  // namespace uavtest
