#pragma once
// Truth world of the simulator: Gaussian terrain peaks and no-fly cylinders
// (the scenario's world, evaluated by our own code):
//   z_t(x, y) = sum_i h_i exp(-((x - x_i)/s_i)^2 - ((y - y_i)/s_i)^2)
// x = east, y = north, z = up (metres, scenario-local frame).
// Cost: O(peaks) exp() per height query; no allocation after configure().
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "base/fixed_vector.hpp"
#include "planner/world.hpp"

namespace sim_bus {

inline constexpr std::size_t kMaxPeaks = 32;
inline constexpr std::size_t kMaxNoFly = 32;

// The peaks and no-fly zones are the project's one world model's types
// (planner/world.hpp: a zone spans the ground up to top_m); the simulator
// keeps its own copy and its own evaluation (std::exp, not the planner's
// det::exp), so its truth stays independent of the code it tests.
using Peak = planner::Peak;
using NoFlyZone = planner::NoFlyZone;

enum class WorldStatus : std::uint8_t { kOk, kCapacityExhausted, kInvalidInput };

class World {
 public:
  WorldStatus configure(std::span<const Peak> peaks, std::span<const NoFlyZone> zones, double clearance_m) noexcept;
  [[nodiscard]] double terrain_height_m(double x_m, double y_m) const noexcept;
  // Index of the first no-fly zone containing the point, or -1.
  [[nodiscard]] int no_fly_zone_at(double x_m, double y_m, double z_m) const noexcept;
  [[nodiscard]] double required_clearance_m() const noexcept { return clearance_m_; }
  [[nodiscard]] std::size_t peak_count() const noexcept { return peaks_.size(); }
  [[nodiscard]] std::size_t zone_count() const noexcept { return zones_.size(); }

 private:
  uav::FixedVector<Peak, kMaxPeaks> peaks_{};
  uav::FixedVector<NoFlyZone, kMaxNoFly> zones_{};
  double clearance_m_ = 0.0;
};

}  // namespace sim_bus
