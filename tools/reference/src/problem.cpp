#include "reference/problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace uavref {

double Problem::terrain(double x, double y) const {
  double z = 0.0;
  for (const planner::Peak& p : peaks) {
    const double dx = x - p.x_m;
    const double dy = y - p.y_m;
    z += p.height_m * std::exp(-(dx * dx + dy * dy) / (p.spread_m * p.spread_m));
  }
  return z;
}

std::size_t Problem::band(double z) const {
  if (limits.band_count <= 1) {
    return 0;
  }
  const double f = std::floor((z - limits.band_base_m) / limits.band_step_m);
  if (!(f > 0.0)) {
    return 0;
  }
  const auto last = static_cast<std::size_t>(limits.band_count - 1);
  return f >= static_cast<double>(last) ? last : static_cast<std::size_t>(f);
}

double Problem::theta_span(double z0, double z1) const {
  if (limits.band_count == 0) {
    return limits.theta_max_rad;
  }
  std::size_t b0 = band(std::min(z0, z1));
  const std::size_t b1 = band(std::max(z0, z1));
  double t = limits.bands[b0].theta_max_rad;
  for (++b0; b0 <= b1; ++b0) {
    t = std::min(t, limits.bands[b0].theta_max_rad);
  }
  return t;
}

double Problem::beta_at(double z) const {
  return limits.band_count == 0 ? limits.beta_max_rad : limits.bands[band(z)].beta_max_rad;
}

double Problem::theta_loosest() const {
  if (limits.band_count == 0) {
    return limits.theta_max_rad;
  }
  double t = 0.0;
  for (std::size_t i = 0; i < limits.band_count; ++i) {
    t = std::max(t, limits.bands[i].theta_max_rad);
  }
  return t;
}

double Problem::vertical_cost(double z0, double z1) const {
  double lo = std::min(z0, z1);
  const double hi = std::max(z0, z1);
  if (!(hi > lo)) {
    return 0.0;
  }
  auto per_m = [](double theta) {
    const double s = std::sin(theta);
    return s > 0.0 ? 1.0 / s : std::numeric_limits<double>::infinity();
  };
  if (limits.band_count <= 1) {
    const double th = limits.band_count == 0 ? limits.theta_max_rad : limits.bands[0].theta_max_rad;
    return (hi - lo) * per_m(th);
  }
  // Piecewise over the bands; altitudes outside the table use the first/last band.
  double cost = 0.0;
  while (lo < hi) {
    const std::size_t b = band(lo);
    double top = hi;
    if (b + 1 < limits.band_count) {
      const double edge = limits.band_base_m + static_cast<double>(b + 1) * limits.band_step_m;
      top = std::min(hi, edge);
      if (!(top > lo)) {  // rounding at a band edge: step past it
        top = std::min(hi, std::nextafter(edge, std::numeric_limits<double>::infinity()));
      }
    }
    const double dz = top - lo;
    cost += dz > 0.0 ? dz * per_m(limits.bands[b].theta_max_rad) : 0.0;
    lo = top;
  }
  return cost;
}

bool Problem::inside_box(const Vec3d& p) const {
  return p.x() >= box.x_min_m && p.x() <= box.x_max_m && p.y() >= box.y_min_m && p.y() <= box.y_max_m &&
         p.z() >= box.z_min_m && p.z() <= box.z_max_m;
}

}  // namespace uavref
