#pragma once
// Flight limits as the planner sees them (a plain value; perf_model's
// FlightLimits is converted by firmware/limits_adapter.hpp).
//
// A route p0..pn must satisfy, with the definitions of docs/seed-scenario.md:
//   * climb/dive angle of every segment atan(|dz| / horizontal) <= theta_max,
//     where theta_max is the smallest over the altitude bands the segment spans;
//   * turn (change of horizontal heading) at every interior waypoint, and at the
//     start when a start heading is given, <= beta_max of the waypoint's band;
//   * every segment's 3-D length >= min_segment_m;
//   * total 3-D length <= range_m.
//
// Altitude bands: when band_count > 0, band i covers altitudes
// [band_base_m + i * band_step_m, band_base_m + (i + 1) * band_step_m); an
// altitude below the first band uses band 0 and one above the last band uses
// the last band, so the table should cover the flight box. The limits stored
// for a band must hold over the whole band (perf_model evaluates them at the
// band's worst altitude). With band_count == 0 the scalar theta/beta hold
// everywhere.
#include <array>
#include <cstddef>
#include <cstdint>

#include "planner/det_math.hpp"

namespace planner {

// The flight code's one band-table capacity (detmath/detmath.hpp), the same
// number as perf_model::kMaxAltitudeBands.
inline constexpr std::size_t kMaxLimitBands = det::kMaxAltitudeBands;

struct BandLimits {
  double theta_max_rad = 0.0;
  double beta_max_rad = 0.0;
};

// theta = 0 allows level segments only, beta = 0 straight flight only
// (perf_model reports those when no climb or no sustained turn is
// possible).
struct Limits {
  double theta_max_rad = 0.0;  // [0, pi/2)
  double beta_max_rad = 0.0;   // [0, pi]
  double min_segment_m = 0.0;  // [1, 1e5] m (planner/supported_ranges.hpp)
  double range_m = 0.0;        // > 0
  std::array<BandLimits, kMaxLimitBands> bands{};
  std::uint8_t band_count = 0;
  double band_base_m = 0.0;
  double band_step_m = 0.0;  // > 0 when band_count > 0
};

enum class LimitsStatus : std::uint8_t {
  kOk = 0,
  kInvalidClimb,    // theta not finite or outside [0, pi/2)
  kInvalidTurn,     // beta not finite or outside [0, pi]
  kInvalidSegment,  // min segment outside [supported::kMinSegmentM, kMaxSegmentM] (or NaN)
  kInvalidRange,    // range not finite or <= 0
  kInvalidBands,    // band count over capacity, step <= 0, or a band's angles invalid
};

[[nodiscard]] const char* to_string(LimitsStatus s) noexcept;

// Limits converted once per plan into the comparisons the planner makes:
// tan(theta) and cos(beta) per band (computed with det:: functions), with a
// tiny safety margin so that a route accepted here is also accepted by an
// independent checker that computes the angles with atan2 (the margins are
// kAngleMarginRad on each angle and kLengthMarginM on the minimum segment).
class PreparedLimits {
 public:
  static constexpr double kAngleMarginRad = 1e-7;
  static constexpr double kLengthMarginM = 1e-6;

  [[nodiscard]] LimitsStatus prepare(const Limits& limits) noexcept;

  [[nodiscard]] std::size_t band_of(double z_m) const noexcept {
    return det::band_index((z_m - base_m_) * inv_step_, band_count_);
  }
  // tan(theta_max) allowed for a segment spanning altitudes [z0, z1] (any order).
  [[nodiscard]] double tan_climb(double z0_m, double z1_m) const noexcept {
    std::size_t b0 = band_of(z0_m);
    std::size_t b1 = band_of(z1_m);
    if (b0 > b1) {
      const std::size_t t = b0;
      b0 = b1;
      b1 = t;
    }
    double t = tan_theta_[b0];
    for (std::size_t b = b0 + 1; b <= b1; ++b) {
      t = tan_theta_[b] < t ? tan_theta_[b] : t;
    }
    return t;
  }
  [[nodiscard]] double cos_turn(double z_m) const noexcept { return cos_beta_[band_of(z_m)]; }
  // The band's turn limit in radians, less the margin (what the search turns by).
  [[nodiscard]] double turn_rad(double z_m) const noexcept { return beta_rad_[band_of(z_m)]; }
  // The largest tan(theta_max) of any band (admissible climb heuristics).
  [[nodiscard]] double max_tan_climb() const noexcept { return tan_max_; }
  // The largest turn limit of any band, radians less the margin.
  [[nodiscard]] double max_turn_rad() const noexcept { return beta_max_; }
  [[nodiscard]] double min_segment_m() const noexcept { return min_segment_m_; }
  [[nodiscard]] double range_m() const noexcept { return range_m_; }
  [[nodiscard]] const Limits& source() const noexcept { return source_; }

 private:
  std::array<double, kMaxLimitBands> tan_theta_{};
  std::array<double, kMaxLimitBands> cos_beta_{};
  std::array<double, kMaxLimitBands> beta_rad_{};
  double tan_max_ = 0.0;
  double beta_max_ = 0.0;
  std::size_t band_count_ = 0;  // set by prepare(); 0 only before the first prepare()
  double base_m_ = 0.0;
  double inv_step_ = 0.0;
  double min_segment_m_ = 0.0;
  double range_m_ = 0.0;
  Limits source_{};
};

// Same limits (bitwise on every field that matters).
[[nodiscard]] bool same_limits(const Limits& a, const Limits& b) noexcept;

}  // namespace planner
