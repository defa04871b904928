#pragma once
// The world as the planner sees it: a flight box, terrain as a sum of
// Gaussian peaks, the required clearance above terrain, and no-fly zones
// (vertical cylinders from the ground up to a top altitude). Fixed capacity,
// no heap. Terrain height uses det::exp so that it is bit-identical on every
// target.
//
//   z_t(x, y) = sum_i h_i * exp(-((x - x_i)^2 + (y - y_i)^2) / s_i^2)
//
// A point is free when it lies inside the box, at least clearance_m above
// the terrain, and outside every no-fly zone (inside means horizontal
// distance <= radius and altitude <= top).
//
// Landing sites (runways and fields an engine-out glide can reach) have one
// fixed capacity, kMaxLandingSites, for every world: the route planner does
// not use them, the glide planner (glide/) does.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

#include "base/fixed_vector.hpp"
#include "planner/det_math.hpp"
#include "planner/supported_ranges.hpp"
#include "planner/vec3.hpp"

namespace planner {

struct Box {
  double x_min_m = 0.0;
  double x_max_m = 0.0;
  double y_min_m = 0.0;
  double y_max_m = 0.0;
  double z_min_m = 0.0;
  double z_max_m = 0.0;
};

struct Peak {
  double x_m = 0.0;
  double y_m = 0.0;
  double height_m = 0.0;  // > 0
  double spread_m = 0.0;  // > 0; the paper's "slope" s_i
};

struct NoFlyZone {
  double x_m = 0.0;
  double y_m = 0.0;
  double radius_m = 0.0;  // > 0
  double top_m = 0.0;     // > 0; the zone spans altitudes [-inf, top]
};

// A landing site: a runway (with a direction) or a field (without one).
inline constexpr std::size_t kMaxLandingSites = 8;
inline constexpr std::size_t kLandingSiteNameCapacity = 24;  // characters + the terminating NUL
static_assert(kMaxLandingSites >= 1 && kMaxLandingSites <= 32, "landing site capacity must be 1..32");

struct LandingSite {
  std::array<char, kLandingSiteNameCapacity> name{};  // NUL-terminated, not empty
  double x_m = 0.0;          // touchdown point (the runway's threshold or the field's centre)
  double y_m = 0.0;
  double elevation_m = 0.0;  // at or above the terrain there
  bool has_heading = false;  // false: a field with no direction
  // Runway direction, clockwise from north (the bus convention); either end
  // may be landed on.
  double heading_rad = 0.0;
  double length_m = 0.0;     // > 0
};

enum class WorldStatus : std::uint8_t {
  kOk = 0,
  kCapacityExhausted,  // more peaks / zones / landing sites than the world's capacity
  // Each also when outside planner/supported_ranges.hpp:
  kInvalidBox,         // not finite, empty or thinner than kMinBoxExtentM, or outside the coordinate span
  kInvalidClearance,   // negative, not finite, or above kMaxClearanceM
  kInvalidPeak,        // not finite, height <= 0 or above the limit, spread outside its range
  kInvalidNoFly,       // not finite, radius or top outside its range
  kInvalidSite,        // empty or unterminated name, not finite, length <= 0, outside the box
  kSiteBelowTerrain,   // elevation below the terrain at the site (by more than kSiteTerrainToleranceM)
  kDuplicateSite,      // a site of that name exists
};

// How far a site's elevation may lie below the modelled terrain (the
// Gaussian terrain is a model; a runway is where the ground is).
inline constexpr double kSiteTerrainToleranceM = 0.5;

[[nodiscard]] const char* to_string(WorldStatus s) noexcept;

// Why a point is not free.
enum class PointFault : std::uint8_t {
  kNone = 0,
  kNotFinite,
  kOutsideBox,
  kBelowClearance,  // less than clearance_m above the terrain (or inside it)
  kInNoFly,
};

[[nodiscard]] const char* to_string(PointFault f) noexcept;

namespace detail {
[[nodiscard]] inline bool finite(double v) noexcept { return v == v && v - v == 0.0; }
}  // namespace detail

template <std::size_t MaxPeaks, std::size_t MaxNoFly>
class World {
  static_assert(MaxPeaks >= 1 && MaxPeaks <= 64, "peak capacity must be 1..64");
  static_assert(MaxNoFly >= 1 && MaxNoFly <= 64, "no-fly capacity must be 1..64");

 public:
  static constexpr std::size_t kMaxPeaks = MaxPeaks;
  static constexpr std::size_t kMaxNoFly = MaxNoFly;

  WorldStatus set_box(const Box& box) noexcept {
    namespace sr = supported;
    const double h = sr::kMaxAbsHorizontalM;
    const double e = sr::kMinBoxExtentM;
    // The range checks also reject NaN; together with the extents they imply finiteness.
    const bool ok = sr::in_range(box.x_min_m, -h, h) && sr::in_range(box.x_max_m, -h, h) &&
                    sr::in_range(box.y_min_m, -h, h) && sr::in_range(box.y_max_m, -h, h) &&
                    sr::in_range(box.z_min_m, sr::kMinAltitudeM, sr::kMaxAltitudeM) &&
                    sr::in_range(box.z_max_m, sr::kMinAltitudeM, sr::kMaxAltitudeM) &&
                    box.x_max_m - box.x_min_m >= e && box.y_max_m - box.y_min_m >= e && box.z_max_m - box.z_min_m >= e;
    if (!ok) {
      return WorldStatus::kInvalidBox;
    }
    box_ = box;
    return WorldStatus::kOk;
  }

  WorldStatus set_clearance(double clearance_m) noexcept {
    if (!supported::in_range(clearance_m, 0.0, supported::kMaxClearanceM)) {
      return WorldStatus::kInvalidClearance;
    }
    clearance_m_ = clearance_m;
    return WorldStatus::kOk;
  }

  WorldStatus add_peak(const Peak& p) noexcept {
    namespace sr = supported;
    if (!(sr::in_range(p.x_m, -sr::kMaxAbsHorizontalM, sr::kMaxAbsHorizontalM) &&
          sr::in_range(p.y_m, -sr::kMaxAbsHorizontalM, sr::kMaxAbsHorizontalM) && p.height_m > 0.0 &&
          p.height_m <= sr::kMaxPeakHeightM && sr::in_range(p.spread_m, sr::kMinPeakSpreadM, sr::kMaxPeakSpreadM))) {
      return WorldStatus::kInvalidPeak;
    }
    if (peaks_.full()) {
      return WorldStatus::kCapacityExhausted;
    }
    inv_spread2_[peaks_.size()] = 1.0 / (p.spread_m * p.spread_m);
    (void)peaks_.push_back(p);  // not full: checked above
    return WorldStatus::kOk;
  }

  WorldStatus add_no_fly(const NoFlyZone& z) noexcept {
    namespace sr = supported;
    if (!(sr::in_range(z.x_m, -sr::kMaxAbsHorizontalM, sr::kMaxAbsHorizontalM) &&
          sr::in_range(z.y_m, -sr::kMaxAbsHorizontalM, sr::kMaxAbsHorizontalM) &&
          sr::in_range(z.radius_m, sr::kMinNoFlyRadiusM, sr::kMaxNoFlyRadiusM) && z.top_m > 0.0 &&
          z.top_m <= sr::kMaxNoFlyTopM)) {
      return WorldStatus::kInvalidNoFly;
    }
    return zones_.push_back(z) == uav::FixedStatus::kOk ? WorldStatus::kOk : WorldStatus::kCapacityExhausted;
  }

  // Adds a landing site. Peaks first: the elevation is checked against the
  // terrain. O(sites x name length + peaks).
  WorldStatus add_site(const LandingSite& site) noexcept {
    const WorldStatus v = check_site(site);
    if (v != WorldStatus::kOk) {
      return v;
    }
    if (sites_.full()) {
      return WorldStatus::kCapacityExhausted;
    }
    for (const LandingSite& s : sites_) {
      if (same_name(s.name, site.name)) {
        return WorldStatus::kDuplicateSite;
      }
    }
    (void)sites_.push_back(site);  // not full: checked above
    return WorldStatus::kOk;
  }

  void clear_sites() noexcept { sites_.clear(); }

  // Removes zone i (later zones move down one place). Returns false when i is
  // out of range.
  bool remove_no_fly(std::size_t i) noexcept { return zones_.erase(i) == uav::FixedStatus::kOk; }

  void clear_no_fly() noexcept { zones_.clear(); }

  // Re-checks every stored value (a world copied in from outside may have been
  // built field by field).
  [[nodiscard]] WorldStatus validate() const noexcept {
    World probe;
    if (probe.set_box(box_) != WorldStatus::kOk) {
      return WorldStatus::kInvalidBox;
    }
    if (probe.set_clearance(clearance_m_) != WorldStatus::kOk) {
      return WorldStatus::kInvalidClearance;
    }
    for (const Peak& p : peaks_) {
      if (probe.add_peak(p) != WorldStatus::kOk) {
        return WorldStatus::kInvalidPeak;
      }
    }
    for (const NoFlyZone& z : zones_) {
      if (probe.add_no_fly(z) != WorldStatus::kOk) {
        return WorldStatus::kInvalidNoFly;
      }
    }
    for (const LandingSite& site : sites_) {
      const WorldStatus st = probe.add_site(site);
      if (st != WorldStatus::kOk) {
        return st;
      }
    }
    return WorldStatus::kOk;
  }

  [[nodiscard]] const Box& box() const noexcept { return box_; }
  [[nodiscard]] double clearance_m() const noexcept { return clearance_m_; }
  [[nodiscard]] std::span<const Peak> peaks() const noexcept { return peaks_.span(); }
  [[nodiscard]] std::span<const NoFlyZone> no_fly() const noexcept { return zones_.span(); }
  [[nodiscard]] std::span<const LandingSite> sites() const noexcept { return sites_.span(); }
  [[nodiscard]] double inv_spread2(std::size_t i) const noexcept { return inv_spread2_[i]; }

  // Terrain height at (x, y). Cost: one det::exp per peak.
  [[nodiscard]] double terrain_m(double x_m, double y_m) const noexcept {
    double z = 0.0;
    for (std::size_t i = 0; i < peaks_.size(); ++i) {
      const double dx = x_m - peaks_[i].x_m;
      const double dy = y_m - peaks_[i].y_m;
      z += peaks_[i].height_m * det::exp(-(dx * dx + dy * dy) * inv_spread2_[i]);
    }
    return z;
  }

  [[nodiscard]] bool inside_box(const Vec3& p) const noexcept {
    return p.x() >= box_.x_min_m && p.x() <= box_.x_max_m && p.y() >= box_.y_min_m && p.y() <= box_.y_max_m &&
           p.z() >= box_.z_min_m && p.z() <= box_.z_max_m;
  }

  // True when p is inside (or on the boundary of) a no-fly zone; `margin_m`
  // inflates radius and top.
  [[nodiscard]] bool in_no_fly(const Vec3& p, double margin_m) const noexcept {
    for (const NoFlyZone& z : zones_) {
      const double dx = p.x() - z.x_m;
      const double dy = p.y() - z.y_m;
      const double r = z.radius_m + margin_m;
      if (dx * dx + dy * dy <= r * r && p.z() <= z.top_m + margin_m) {
        return true;
      }
    }
    return false;
  }

  // Classifies a point; extra_clearance_m is added to the world's clearance
  // (the planner's internal safety margin) and to the no-fly zones.
  [[nodiscard]] PointFault classify(const Vec3& p, double extra_clearance_m) const noexcept {
    if (!(detail::finite(p.x()) && detail::finite(p.y()) && detail::finite(p.z()))) {
      return PointFault::kNotFinite;
    }
    if (!inside_box(p)) {
      return PointFault::kOutsideBox;
    }
    if (p.z() < terrain_m(p.x(), p.y()) + clearance_m_ + extra_clearance_m) {
      return PointFault::kBelowClearance;
    }
    if (in_no_fly(p, extra_clearance_m)) {
      return PointFault::kInNoFly;
    }
    return PointFault::kNone;
  }

  // True when the terrain (peaks, box, clearance) of both worlds is identical;
  // no-fly zones are compared separately.
  [[nodiscard]] bool same_terrain(const World& o) const noexcept {
    if (!(box_.x_min_m == o.box_.x_min_m && box_.x_max_m == o.box_.x_max_m && box_.y_min_m == o.box_.y_min_m &&
          box_.y_max_m == o.box_.y_max_m && box_.z_min_m == o.box_.z_min_m && box_.z_max_m == o.box_.z_max_m &&
          clearance_m_ == o.clearance_m_ && peaks_.size() == o.peaks_.size())) {
      return false;
    }
    for (std::size_t i = 0; i < peaks_.size(); ++i) {
      const Peak& a = peaks_[i];
      const Peak& b = o.peaks_[i];
      if (!(a.x_m == b.x_m && a.y_m == b.y_m && a.height_m == b.height_m && a.spread_m == b.spread_m)) {
        return false;
      }
    }
    return true;
  }

 private:
  [[nodiscard]] static bool same_name(const std::array<char, kLandingSiteNameCapacity>& a,
                                      const std::array<char, kLandingSiteNameCapacity>& b) noexcept {
    for (std::size_t i = 0; i < kLandingSiteNameCapacity; ++i) {
      if (a[i] != b[i]) {
        return false;
      }
      if (a[i] == '\0') {
        return true;
      }
    }
    return true;
  }

  [[nodiscard]] WorldStatus check_site(const LandingSite& s) const noexcept {
    bool terminated = false;
    for (const char c : s.name) {
      terminated = terminated || c == '\0';
    }
    const bool ok = terminated && s.name[0] != '\0' && detail::finite(s.x_m) && detail::finite(s.y_m) &&
                    detail::finite(s.elevation_m) && detail::finite(s.length_m) && s.length_m > 0.0 &&
                    (!s.has_heading || detail::finite(s.heading_rad)) && s.x_m >= box_.x_min_m &&
                    s.x_m <= box_.x_max_m && s.y_m >= box_.y_min_m && s.y_m <= box_.y_max_m &&
                    s.elevation_m >= box_.z_min_m && s.elevation_m <= box_.z_max_m;
    if (!ok) {
      return WorldStatus::kInvalidSite;
    }
    if (s.elevation_m < terrain_m(s.x_m, s.y_m) - kSiteTerrainToleranceM) {
      return WorldStatus::kSiteBelowTerrain;
    }
    return WorldStatus::kOk;
  }

  Box box_{};
  double clearance_m_ = 0.0;
  uav::FixedVector<Peak, MaxPeaks> peaks_{};
  std::array<double, MaxPeaks> inv_spread2_{};  // 1 / s_i^2 of peaks_[i]
  uav::FixedVector<NoFlyZone, MaxNoFly> zones_{};
  uav::FixedVector<LandingSite, kMaxLandingSites> sites_{};
};

}  // namespace planner
