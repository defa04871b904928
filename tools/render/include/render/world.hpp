#pragma once
// What the pictures show of the world: the scenario box, the terrain (sum of
// Gaussian peaks as in docs/seed-scenario.md, or any height function),
// no-fly zones and the clearance. The tools' own plain type (its peaks are the
// planner's); adapters fill it from the planner's world model.
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "export/local_types.hpp"
#include "planner/world.hpp"

namespace render {

using Point3 = uavexport::LocalPoint;

// z = height_m * exp(-((x - x_m)/spread_m)^2 - ((y - y_m)/spread_m)^2): the
// planner's peak (planner/world.hpp), the one definition.
using Peak = planner::Peak;

// Vertical cylinder: forbidden between floor_m and ceiling_m (floor -inf = from the
// ground up, as the planner's zones; ceiling +inf = no top).
struct NoFlyZone {
  double x_m = 0.0;
  double y_m = 0.0;
  double radius_m = 0.0;
  double floor_m = 0.0;
  double ceiling_m = std::numeric_limits<double>::infinity();
  std::string name;  // optional label
};

struct WorldView {
  double x_min_m = 0.0;
  double x_max_m = 0.0;
  double y_min_m = 0.0;
  double y_max_m = 0.0;
  double z_min_m = 0.0;
  double z_max_m = 0.0;
  std::vector<Peak> peaks;
  std::vector<NoFlyZone> no_fly;
  double clearance_m = 0.0;  // required height above terrain
  // Terrain height at (x, y). Empty: the sum of `peaks`.
  std::function<double(double, double)> terrain_height_m;

  [[nodiscard]] double terrain_at(double x_m, double y_m) const;
  // Throws std::invalid_argument with a clear message (empty box, NaN, ...).
  void validate() const;
};

[[nodiscard]] double gaussian_terrain_m(const std::vector<Peak>& peaks, double x_m, double y_m);

}  // namespace render
