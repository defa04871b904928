#pragma once
// The lattice the search moves on (it takes the place of a roadmap): which
// segments leave a point, and which bin a point falls in. Nothing here is
// stored per plan beyond LatticeParams and two small caches.
//
//   * headings: the arrival direction turned by k/n of the turn limit of the
//     point's altitude band, k = -n..n (TurnFan::cone), plus the exact
//     direction to the goal when the turn allows it; from a start without a
//     heading, a fan of directions (TurnFan::start_fan) plus the goal's;
//   * horizontal lengths (LatticeParams::len_m): the shortest a segment at
//     the steepest climb may have (its 3-D length then l_min), l_min, and a
//     long one, with seeded jitter;
//   * altitudes at the end (kAlt* bits): the steepest climb, the steepest dive
//     not below the floor, level, the line to the goal's altitude, the
//     steepest toward the goal's altitude; each raised to the terrain floor
//     where the climb limit allows, kept inside the box;
//   * bins (LatticeBins): cell of the end point (at most 512 per axis),
//     arrival heading (heading_bins per turn, by the "diamond angle", so no
//     atan2) and altitude band of bin_z_m, packed in 32 bits.
//
// Every generated segment aims kInside inside the turn and climb limits:
// float-rounded end points move a segment's angles by ~1e-7 relative, and the
// search re-checks the limits on the rounded points anyway.
//
// Cost: LatticeBins::key O(1), TurnFan::cone O(2n + 1) with det::cos/sin only
// when the band's turn limit changes (two cached tables), start_fan O(fan)
// det::cos/sin (once per search). No heap.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "planner/det_math.hpp"
#include "planner/world.hpp"

namespace planner {

// Altitude candidates at a segment's end (LatticeParams::altitude_set bits).
inline constexpr std::uint32_t kAltUp = 1U;           // steepest climb
inline constexpr std::uint32_t kAltDown = 2U;         // steepest dive, not below the floor
inline constexpr std::uint32_t kAltLevel = 4U;        // level
inline constexpr std::uint32_t kAltGoalLine = 8U;     // on the line to the goal's altitude
inline constexpr std::uint32_t kAltTowardGoal = 16U;  // steepest toward the goal's altitude, not past it

inline constexpr double kLatticeInside = 1e-5;        // relative margin inside the turn and climb limits
inline constexpr std::size_t kMaxTurnSteps = 4;       // headings per side of the turn cone (successors)
inline constexpr std::size_t kMaxDirSteps = 12;       // per side, for the dogleg's directions
inline constexpr std::size_t kMaxStartFan = 48;
inline constexpr std::size_t kMaxHeadingBins = 48;
inline constexpr std::size_t kMaxDirections =
    kMaxStartFan + 1 > 2 * kMaxDirSteps + 2 ? kMaxStartFan + 1 : 2 * kMaxDirSteps + 2;
inline constexpr std::size_t kMaxLengths = 3;

// Lattice of one search attempt (derived by the planner from its
// configuration, the limits and the seed).
struct LatticeParams {
  // Horizontal segment lengths; a segment's 3-D length must still be >= l_min.
  std::array<double, kMaxLengths> len_m{};
  std::uint8_t len_count = 0;
  double bin_xy_m = 0.0;
  double bin_z_m = 0.0;
  double offset_x_m = 0.0;     // bin grid offsets (seeded)
  double offset_y_m = 0.0;
  double heading_phase = 0.0;  // fraction of a heading bin, [0, 1) (seeded)
  double fan_phase_rad = 0.0;  // rotation of the start fan (seeded)
  // (Every field defaults to zero: the planner object must be all-zero so
  // that it lives in .bss, see planner.hpp; the planner sets every field.)
  double weight = 0.0;         // f = g + weight * h
  std::uint8_t heading_bins = 0;
  std::uint8_t turn_steps = 0;
  std::uint8_t start_fan = 0;
  std::uint8_t altitude_set = 0;
  std::uint8_t dogleg_steps = 0;  // directions per side of the turn cone tried by the dogleg
  // Arrival constraint at the goal (a backward search: the route's first
  // segment, reversed, must keep the start heading's turn limit): the last
  // segment's horizontal direction v must satisfy v . a >= cos(beta) |v|,
  // beta of the goal's band.
  bool arrival_constrained = false;
  double arrival_x = 0.0;
  double arrival_y = 0.0;
  std::uint32_t escalate_after = 0;  // expansions between weight escalations (0: never)
  double escalate_factor = 0.0;
  std::uint32_t max_escalations = 0;
};

// Bin keys: (cell x, cell y) 9 bits each, heading 6 bits, altitude 8 bits.
class LatticeBins {
 public:
  // Key 0xFFFFFFFE is never produced (heading bins < 48): the start's.
  static constexpr std::uint32_t kStartKey = 0xFFFFFFFEU;

  void setup(const Box& b, const LatticeParams& p) noexcept {
    box_ = b;
    offset_x_m_ = p.offset_x_m;
    offset_y_m_ = p.offset_y_m;
    phase_ = p.heading_phase;
    // At most 512 cells per axis; a huge box gets coarser cells rather than
    // aliasing.
    cell_m_ = p.bin_xy_m;
    const double ext = (b.x_max_m - b.x_min_m) > (b.y_max_m - b.y_min_m) ? (b.x_max_m - b.x_min_m)
                                                                           : (b.y_max_m - b.y_min_m);
    if (!(ext / cell_m_ < 500.0)) {
      cell_m_ = ext / 500.0;
    }
    zbin_m_ = p.bin_z_m;
    if (!((b.z_max_m - b.z_min_m) / zbin_m_ < 250.0)) {
      zbin_m_ = (b.z_max_m - b.z_min_m) / 250.0;
    }
    hbins_ = p.heading_bins < 4 ? 4U
                                : (p.heading_bins > kMaxHeadingBins ? static_cast<std::uint32_t>(kMaxHeadingBins)
                                                                    : p.heading_bins);
  }

  // Bin of the point (x, y, z) reached heading (dx, dy).
  [[nodiscard]] std::uint32_t key(double x, double y, double z, double dx, double dy) const noexcept {
    const std::uint32_t cx = cell(x - box_.x_min_m + offset_x_m_, cell_m_, 512U);
    const std::uint32_t cy = cell(y - box_.y_min_m + offset_y_m_, cell_m_, 512U);
    const std::uint32_t cz = cell(z - box_.z_min_m, zbin_m_, 256U);
    const double a = diamond(dx, dy) * 0.25 * static_cast<double>(hbins_) + phase_;
    auto hb = static_cast<std::uint32_t>(a > 0.0 ? a : 0.0);
    hb %= hbins_;
    return (((cx << 9U) | cy) << 14U) | (hb << 8U) | cz;
  }

  // A monotone stand-in for the heading angle (the "diamond angle", in [0, 4)).
  static double diamond(double dx, double dy) noexcept {
    const double s = std::fabs(dx) + std::fabs(dy);
    if (!(s > 0.0)) {
      return 0.0;
    }
    if (dy >= 0.0) {
      return dx >= 0.0 ? dy / s : 1.0 - dx / s;
    }
    return dx < 0.0 ? 2.0 - dy / s : 3.0 + dx / s;
  }

 private:
  static std::uint32_t cell(double rel, double size, std::uint32_t n) noexcept {
    const double c = rel / size;
    if (!(c > 0.0)) {
      return 0;
    }
    return static_cast<std::uint32_t>(c < static_cast<double>(n - 1) ? c : static_cast<double>(n - 1));
  }

  Box box_{};
  double offset_x_m_ = 0.0;
  double offset_y_m_ = 0.0;
  double phase_ = 0.0;
  double cell_m_ = 0.0;  // set by setup(); zero so that the planner stays all-zero
  double zbin_m_ = 0.0;
  std::uint32_t hbins_ = 0;
};

// Unit horizontal directions a point's turn allows.
struct Directions {
  std::array<double, kMaxDirections> x{};
  std::array<double, kMaxDirections> y{};
  std::size_t n = 0;
  void add(double dx, double dy) noexcept {
    if (n < kMaxDirections) {
      x[n] = dx;
      y[n] = dy;
      ++n;
    }
  }
};

class TurnFan {
 public:
  // Forget the cached rotations (the limits may have changed).
  void reset() noexcept {
    for (RotationTable& t : cache_) {
      t.n = 0;  // no table has n = 0
    }
  }

  // (ux, uy) turned by beta k/n (less the margin), k = -n..n; n is clamped to
  // 1..kMaxDirSteps; beta <= 0 gives the straight direction only.
  void cone(double ux, double uy, double beta, std::size_t n, Directions& out) noexcept {
    n = n < 1 ? 1U : (n > kMaxDirSteps ? kMaxDirSteps : n);
    const RotationTable& rot = rotations(beta, n);
    for (std::size_t k = 0; k <= 2 * n; ++k) {
      out.add(ux * rot.c[k] - uy * rot.s[k], ux * rot.s[k] + uy * rot.c[k]);
      if (beta <= 0.0) {
        break;
      }
    }
  }

  // `fan` directions (4..kMaxStartFan) evenly spread, rotated by phase_rad.
  static void start_fan(std::size_t fan, double phase_rad, Directions& out) noexcept {
    fan = fan < 4 ? 4U : (fan > kMaxStartFan ? kMaxStartFan : fan);
    for (std::size_t k = 0; k < fan; ++k) {
      const double a = phase_rad + 2.0 * det::kPi * static_cast<double>(k) / static_cast<double>(fan);
      out.add(det::cos(a), det::sin(a));
    }
  }

 private:
  // cos/sin of the turns beta k/n, cached for the last two (beta, n) pairs:
  // the band, and so beta, rarely changes between expansions.
  struct RotationTable {
    double beta = 0.0;
    std::size_t n = 0;  // 0: empty
    std::array<double, 2 * kMaxDirSteps + 1> c{};
    std::array<double, 2 * kMaxDirSteps + 1> s{};
  };
  const RotationTable& rotations(double beta, std::size_t n) noexcept {
    for (const RotationTable& t : cache_) {
      if (t.beta == beta && t.n == n) {
        return t;
      }
    }
    RotationTable& t = cache_[next_];
    next_ = (next_ + 1U) % cache_.size();
    t.beta = beta;
    t.n = n;
    for (std::size_t k = 0; k <= 2 * n; ++k) {
      const double a =
          beta * (static_cast<double>(k) - static_cast<double>(n)) / static_cast<double>(n) * (1.0 - kLatticeInside);
      t.c[k] = det::cos(a);
      t.s[k] = det::sin(a);
    }
    return t;
  }

  std::array<RotationTable, 2> cache_{};
  std::size_t next_ = 0;
};

}  // namespace planner
