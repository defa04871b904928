#include "render/world.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace render {

double gaussian_terrain_m(const std::vector<Peak>& peaks, double x_m, double y_m) {
  double z = 0.0;
  for (const Peak& p : peaks) {
    const double dx = (x_m - p.x_m) / p.spread_m;
    const double dy = (y_m - p.y_m) / p.spread_m;
    z += p.height_m * std::exp(-dx * dx - dy * dy);
  }
  return z;
}

void WorldView::set_world(const planner::Box& box, double clearance, std::span<const Peak> world_peaks,
                          std::span<const NoFlyZone> world_zones) {
  static_cast<planner::Box&>(*this) = box;
  clearance_m = clearance;
  peaks.assign(world_peaks.begin(), world_peaks.end());
  no_fly.assign(world_zones.begin(), world_zones.end());
}

double WorldView::terrain_at(double x_m, double y_m) const {
  return terrain_height_m ? terrain_height_m(x_m, y_m) : gaussian_terrain_m(peaks, x_m, y_m);
}

void WorldView::validate() const {
  const double v[] = {x_min_m, x_max_m, y_min_m, y_max_m, z_min_m, z_max_m, clearance_m};
  for (double d : v) {
    if (!std::isfinite(d)) {
      throw std::invalid_argument("picture: world box or clearance is not finite");
    }
  }
  if (!(x_max_m > x_min_m) || !(y_max_m > y_min_m) || !(z_max_m > z_min_m)) {
    throw std::invalid_argument("picture: world box is empty (need x_max > x_min, y_max > y_min, z_max > z_min)");
  }
  for (std::size_t i = 0; i < peaks.size(); ++i) {
    const Peak& p = peaks[i];
    if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m) || !std::isfinite(p.height_m) || !std::isfinite(p.spread_m) ||
        !(p.spread_m > 0.0)) {
      throw std::invalid_argument(std::string("picture: peak ") + std::to_string(i + 1) +
                                  " needs finite values and spread > 0");
    }
  }
  for (std::size_t i = 0; i < no_fly.size(); ++i) {
    const NoFlyZone& z = no_fly[i];
    if (!std::isfinite(z.x_m) || !std::isfinite(z.y_m) || !std::isfinite(z.radius_m) || !(z.radius_m > 0.0) ||
        !std::isfinite(z.top_m)) {
      throw std::invalid_argument(std::string("picture: no-fly zone ") + std::to_string(i + 1) +
                                  " needs a finite centre, radius > 0 and a finite top");
    }
  }
}

}  // namespace render
