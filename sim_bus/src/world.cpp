#include "sim_bus/world.hpp"

#include <cmath>

namespace sim_bus {

WorldStatus World::configure(std::span<const Peak> peaks, std::span<const NoFlyZone> zones,
                             double clearance_m) noexcept {
  if (peaks.size() > kMaxPeaks || zones.size() > kMaxNoFly) {
    return WorldStatus::kCapacityExhausted;
  }
  for (const Peak& p : peaks) {
    if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m) || !std::isfinite(p.height_m) || !std::isfinite(p.spread_m) ||
        !(p.spread_m > 0.0)) {
      return WorldStatus::kInvalidInput;
    }
  }
  for (const NoFlyZone& z : zones) {
    if (!std::isfinite(z.x_m) || !std::isfinite(z.y_m) || !std::isfinite(z.radius_m) || !(z.radius_m > 0.0) ||
        std::isnan(z.top_m)) {
      return WorldStatus::kInvalidInput;
    }
  }
  if (!std::isfinite(clearance_m) || clearance_m < 0.0) {
    return WorldStatus::kInvalidInput;
  }
  peaks_.clear();
  zones_.clear();
  for (const Peak& p : peaks) {
    (void)peaks_.push_back(p);  // fits: checked above
  }
  for (const NoFlyZone& z : zones) {
    (void)zones_.push_back(z);
  }
  clearance_m_ = clearance_m;
  return WorldStatus::kOk;
}

double World::terrain_height_m(double x_m, double y_m) const noexcept {
  double z = 0.0;
  for (const Peak& p : peaks_) {
    const double dx = (x_m - p.x_m) / p.spread_m;
    const double dy = (y_m - p.y_m) / p.spread_m;
    z += p.height_m * std::exp(-dx * dx - dy * dy);
  }
  return z;
}

int World::no_fly_zone_at(double x_m, double y_m, double z_m) const noexcept {
  for (std::size_t i = 0; i < zones_.size(); ++i) {
    const NoFlyZone& c = zones_[i];
    const double dx = x_m - c.x_m;
    const double dy = y_m - c.y_m;
    if (dx * dx + dy * dy <= c.radius_m * c.radius_m && z_m <= c.top_m) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

}  // namespace sim_bus
