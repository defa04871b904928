#pragma once
// Independent route checker. It shares no geometry code with the planner:
// angles come from std::atan2 / std::atan in degrees exactly as defined in
// docs/seed-scenario.md, terrain from std::exp, and clearance is checked by
// sampling every segment at steps of at most kCheckStepM PLUS a Lipschitz
// bound between samples (adaptive subdivision where the bound is not enough),
// so a violation between samples cannot slip through. It reports
// per-segment length and climb, per-waypoint turn, the minimum clearance and
// every violated limit.
//
// Flight code too: the firmware runs it to decide whether the current route
// still holds after a limits or world change. Because it uses libm, a result
// that sits within ~1e-12 of a limit may differ between host and target; the
// planner keeps tiny margins (PreparedLimits, clearance_margin_m) so that its
// routes are never that close.
//
// Cost: O(route length / kCheckStepM) terrain evaluations plus the
// subdivisions near tangencies (bounded by kCheckMaxIntervals per segment).
// No heap. RouteCheckSession (below) does the same check in bounded slices.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <cstddef>
#include <cstdint>

#include "planner/limits.hpp"
#include "planner/types.hpp"
#include "planner/world.hpp"

namespace planner {

inline constexpr double kCheckStepM = 10.0;
inline constexpr std::uint32_t kCheckMaxDepth = 24;
inline constexpr std::uint32_t kCheckMaxIntervals = 200000;  // per segment

// Violation flags (bitmask in RouteCheck::violations).
enum CheckViolation : std::uint32_t {
  kViolationNone = 0,
  kViolationTooFewPoints = 1U << 0U,
  kViolationNotFinite = 1U << 1U,
  kViolationOutsideBox = 1U << 2U,
  kViolationClearance = 1U << 3U,           // a point below terrain + clearance was found
  kViolationClearanceUnproven = 1U << 4U,   // clearance could not be proven between samples
  kViolationNoFly = 1U << 5U,
  kViolationClimb = 1U << 6U,
  kViolationTurn = 1U << 7U,
  kViolationStartTurn = 1U << 8U,
  kViolationSegmentShort = 1U << 9U,
  kViolationRange = 1U << 10U,
  kViolationInvalidLimits = 1U << 11U,
  kViolationStartMismatch = 1U << 12U,
  kViolationGoalMismatch = 1U << 13U,
  kViolationCapacity = 1U << 14U,
};

template <std::size_t MaxWaypoints>
struct RouteCheck {
  bool ok = false;
  std::uint32_t violations = kViolationNone;
  std::size_t segments = 0;
  std::array<double, MaxWaypoints> length_m{};   // per segment
  std::array<double, MaxWaypoints> climb_deg{};  // per segment, signed (+ = climb)
  std::array<double, MaxWaypoints> turn_deg{};   // per waypoint, signed; [0] = start turn (0 without heading), last = 0
  double total_m = 0.0;
  double min_clearance_m = 0.0;  // smallest sampled height above terrain over the route
  std::size_t min_clearance_segment = 0;
  std::uint32_t terrain_evals = 0;
  // First offending segment / waypoint per kind (or MaxWaypoints when none).
  std::size_t first_bad_segment = MaxWaypoints;
  std::size_t first_bad_waypoint = MaxWaypoints;
};

struct CheckOptions {
  bool has_start_heading = false;
  double start_heading_rad = 0.0;
  // When set, the route must begin at `start_m` and end at `goal_m` (within 1 mm).
  bool check_endpoints = false;
  Vec3 start_m = Vec3::Zero();
  Vec3 goal_m = Vec3::Zero();
};

namespace check_detail {

inline double wrap_deg(double a) {
  while (a > 180.0) {
    a -= 360.0;
  }
  while (a < -180.0) {
    a += 360.0;
  }
  return a;
}

// Band index exactly as documented in limits.hpp, computed independently.
inline std::size_t band(const Limits& l, double z) {
  if (l.band_count <= 1) {
    return 0;
  }
  const double f = std::floor((z - l.band_base_m) / l.band_step_m);
  if (f < 0.0) {
    return 0;
  }
  const auto last = static_cast<double>(l.band_count - 1);
  return f > last ? static_cast<std::size_t>(l.band_count - 1) : static_cast<std::size_t>(f);
}
inline double theta_deg(const Limits& l, std::size_t b) {
  return (l.band_count == 0 ? l.theta_max_rad : l.bands[b].theta_max_rad) * 180.0 / std::numbers::pi;
}
inline double beta_deg(const Limits& l, std::size_t b) {
  return (l.band_count == 0 ? l.beta_max_rad : l.bands[b].beta_max_rad) * 180.0 / std::numbers::pi;
}

template <class WorldT>
double terrain_libm(const WorldT& w, double x, double y) {
  double z = 0.0;
  for (const Peak& p : w.peaks()) {
    const double rx = (x - p.x_m) / p.spread_m;
    const double ry = (y - p.y_m) / p.spread_m;
    z += p.height_m * std::exp(-(rx * rx) - (ry * ry));
  }
  return z;
}

// Largest terrain gradient magnitude over all points whose distance to peak
// i lies in [r_lo, r_hi], summed over peaks. |grad| of h e^{-r^2/s^2} is
// 2 h r / s^2 e^{-r^2/s^2}, largest at r = s / sqrt(2).
template <class WorldT>
double gradient_bound(const WorldT& w, double ax, double ay, double bx, double by) {
  double g = 0.0;
  for (const Peak& p : w.peaks()) {
    const double s = p.spread_m;
    auto grad = [&](double r) { return 2.0 * p.height_m * r / (s * s) * std::exp(-(r * r) / (s * s)); };
    // Distance range of the 2-D segment to the peak centre.
    const double ex = bx - ax;
    const double ey = by - ay;
    const double e2 = ex * ex + ey * ey;
    double t = e2 > 0.0 ? ((p.x_m - ax) * ex + (p.y_m - ay) * ey) / e2 : 0.0;
    t = std::fmin(1.0, std::fmax(0.0, t));
    auto dist = [](double x, double y) { return std::sqrt(x * x + y * y); };  // no overflow at map scales
    const double r_lo = dist(ax + t * ex - p.x_m, ay + t * ey - p.y_m);
    const double r_hi = std::fmax(dist(ax - p.x_m, ay - p.y_m), dist(bx - p.x_m, by - p.y_m));
    const double r_star = s / std::sqrt(2.0);
    if (r_star >= r_lo && r_star <= r_hi) {
      g += grad(r_star);
    } else {
      g += std::fmax(grad(r_lo), grad(r_hi));
    }
  }
  return g;
}

}  // namespace check_detail

// Resumable form of the check (the firmware runs it in time slices, so one
// control step never checks a whole route in one piece):
//
//   RouteCheckSession<WorldT, N> s;
//   s.begin(world, route, limits, opt, out);     // O(waypoints): validation, endpoints
//   while (!s.step(kFirmwareBudget)) { ...next control step... }
//   out.ok                                       // the verdict
//
// The check is the same computation whatever the slicing: `out` is bit for
// bit what check_route() gives (check_route is this session run with an
// unlimited budget). world, route and out must stay alive and unchanged
// until step() returns true.
//
// Work is counted in evaluation units of about equal cost: a terrain height
// (O(peaks) std::exp) is 1, a gradient bound of the clearance proof
// (O(peaks) std::exp and std::sqrt, measured at ~3.3 heights with 8 peaks)
// is 3, a segment's set-up 5 (its first height, its gradient bound, its
// no-fly chords, O(zones)). step(budget) stops before the action that
// would exceed the budget once it has done at least `budget`, so one step
// does at most budget + 5 units plus O(waypoints) for the turns at the end.
// The whole check is bounded by segments x (ceil(len / kCheckStepM) + 1 +
// 4 x kCheckMaxIntervals + 5) units. No heap; the session is ~1.2 KiB plus
// 8 B per waypoint.
template <class WorldT, std::size_t MaxWaypoints>
class RouteCheckSession {
 public:
  // Starts a check of `route`; O(waypoints). Returns done() (a route that
  // fails validation is decided at once).
  bool begin(const WorldT& world, const Route<MaxWaypoints>& route, const Limits& limits, const CheckOptions& opt,
             RouteCheck<MaxWaypoints>& out) noexcept {
    world_ = &world;
    route_ = &route;
    limits_ = limits;
    opt_ = opt;
    out_ = &out;
    work_ = 0;
    out = RouteCheck<MaxWaypoints>{};
    phase_ = Phase::kDone;
    n_ = route.count;
    if (n_ < 2 || n_ > MaxWaypoints) {
      out.violations |= n_ > MaxWaypoints ? kViolationCapacity : kViolationTooFewPoints;
      return true;
    }
    PreparedLimits probe;
    if (probe.prepare(limits) != LimitsStatus::kOk) {
      out.violations |= kViolationInvalidLimits;
      return true;
    }
    const Box& box = world.box();
    for (std::size_t i = 0; i < n_; ++i) {
      const Vec3& p = route.points[i];
      if (!(std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()))) {
        out.violations |= kViolationNotFinite;
        return true;
      }
      if (p.x() < box.x_min_m || p.x() > box.x_max_m || p.y() < box.y_min_m || p.y() > box.y_max_m ||
          p.z() < box.z_min_m || p.z() > box.z_max_m) {
        out.violations |= kViolationOutsideBox;
        out.first_bad_waypoint = std::min(out.first_bad_waypoint, i);
      }
    }
    if (opt.check_endpoints) {
      if ((route.points[0] - opt.start_m).norm() > 1e-3) {
        out.violations |= kViolationStartMismatch;
      }
      if ((route.points[n_ - 1] - opt.goal_m).norm() > 1e-3) {
        out.violations |= kViolationGoalMismatch;
      }
    }
    out.segments = n_ - 1;
    c_ = world.clearance_m();
    out.min_clearance_m = std::numeric_limits<double>::infinity();
    k_ = 0;
    phase_ = Phase::kSegment;
    return false;
  }

  // Continues the check with about `budget_evals` evaluations (see above);
  // true when the check is complete (out.ok is the verdict). A step after
  // completion does nothing and returns true.
  bool step(std::uint64_t budget_evals) noexcept {
    std::uint64_t used = 0;
    // Bounded: every pass does at least one evaluation or moves to a later
    // phase, and the work of a check is bounded (see above).
    while (phase_ != Phase::kDone) {
      if (phase_ == Phase::kTurns) {
        finish_turns();
        return true;
      }
      if (used >= budget_evals) {
        return false;
      }
      if (phase_ == Phase::kSegment) {
        if (k_ + 1 >= n_) {
          phase_ = Phase::kTurns;
          continue;
        }
        setup_segment();
        used += 5;
      } else if (phase_ == Phase::kSample) {
        used += sample();
      } else {
        used += subdivide();
      }
    }
    return true;
  }

  [[nodiscard]] bool done() const noexcept { return phase_ == Phase::kDone; }
  // Evaluation units done so far (see above).
  [[nodiscard]] std::uint64_t work() const noexcept { return work_; }

 private:
  enum class Phase : std::uint8_t { kSegment, kSample, kSubdivide, kTurns, kDone };
  struct Iv {
    double t0, t1, f0, f1;
    std::uint32_t depth;
  };

  double f_at(double t, double& height_above) noexcept {
    const double x = a_.x() + t * dx_;
    const double y = a_.y() + t * dy_;
    const double z = a_.z() + t * dz_;
    ++out_->terrain_evals;
    ++work_;
    height_above = z - check_detail::terrain_libm(*world_, x, y);
    return height_above - c_;
  }
  void note_height(double h) noexcept {
    if (h < out_->min_clearance_m) {
      out_->min_clearance_m = h;
      out_->min_clearance_segment = k_;
    }
  }

  void setup_segment() noexcept {
    using namespace check_detail;
    RouteCheck<MaxWaypoints>& out = *out_;
    const Limits& limits = limits_;
    a_ = route_->points[k_];
    b_ = route_->points[k_ + 1];
    dx_ = b_.x() - a_.x();
    dy_ = b_.y() - a_.y();
    dz_ = b_.z() - a_.z();
    horiz_ = std::hypot(dx_, dy_);
    const double len = std::sqrt(horiz_ * horiz_ + dz_ * dz_);
    out.length_m[k_] = len;
    out.total_m += len;
    heading_deg_[k_] = std::atan2(dy_, dx_) * 180.0 / std::numbers::pi;
    const double climb = std::atan2(std::fabs(dz_), horiz_) * 180.0 / std::numbers::pi;
    out.climb_deg[k_] = dz_ >= 0.0 ? climb : -climb;
    // Climb limit: the smallest theta_max over the bands the segment spans.
    const std::size_t b0 = band(limits, std::fmin(a_.z(), b_.z()));
    const std::size_t b1 = band(limits, std::fmax(a_.z(), b_.z()));
    double theta_lim = theta_deg(limits, b0);
    for (std::size_t bb = b0 + 1; bb <= b1; ++bb) {
      theta_lim = std::fmin(theta_lim, theta_deg(limits, bb));
    }
    if (climb > theta_lim) {
      out.violations |= kViolationClimb;
      out.first_bad_segment = std::min(out.first_bad_segment, k_);
    }
    if (len < limits.min_segment_m) {
      out.violations |= kViolationSegmentShort;
      out.first_bad_segment = std::min(out.first_bad_segment, k_);
    }
    // No-fly zones: the horizontal chord inside each circle, then the lowest
    // altitude on it (z is linear along the segment).
    for (const NoFlyZone& zone : world_->no_fly()) {
      const double e2 = dx_ * dx_ + dy_ * dy_;
      double t_lo = 0.0;
      double t_hi = 1.0;
      bool inside;
      if (e2 == 0.0) {
        inside = std::hypot(a_.x() - zone.x_m, a_.y() - zone.y_m) <= zone.radius_m;
      } else {
        const double tc = ((zone.x_m - a_.x()) * dx_ + (zone.y_m - a_.y()) * dy_) / e2;
        const double d = std::hypot(a_.x() + tc * dx_ - zone.x_m, a_.y() + tc * dy_ - zone.y_m);
        inside = d <= zone.radius_m;
        if (inside) {
          const double half = std::sqrt(zone.radius_m * zone.radius_m - d * d) / std::sqrt(e2);
          t_lo = std::fmax(0.0, tc - half);
          t_hi = std::fmin(1.0, tc + half);
          inside = t_lo <= t_hi;
        }
      }
      if (inside && std::fmin(a_.z() + t_lo * dz_, a_.z() + t_hi * dz_) <= zone.top_m) {
        out.violations |= kViolationNoFly;
        out.first_bad_segment = std::min(out.first_bad_segment, k_);
      }
    }
    // Clearance: samples at <= kCheckStepM, Lipschitz bound between them.
    const auto steps = static_cast<std::size_t>(std::ceil(len / kCheckStepM));
    ns_ = steps < 1 ? 1 : steps;
    double h0 = 0.0;
    f_prev_ = f_at(0.0, h0);
    note_height(h0);
    seg_bad_ = false;
    seg_unproven_ = false;
    intervals_ = 0;
    work_ += 3;
    lip_segment_ = std::fabs(dz_) + gradient_bound(*world_, a_.x(), a_.y(), b_.x(), b_.y()) * horiz_;
    ++work_;  // the no-fly chords
    s_ = 1;
    phase_ = Phase::kSample;
  }

  // The next sample of the segment: one evaluation.
  std::uint64_t sample() noexcept {
    if (s_ > ns_ || seg_bad_) {
      end_segment();
      return 0;
    }
    t0_ = static_cast<double>(s_ - 1) / static_cast<double>(ns_);
    const double t1 = static_cast<double>(s_) / static_cast<double>(ns_);
    double h1 = 0.0;
    f1_ = f_at(t1, h1);
    note_height(h1);
    if (f_prev_ < 0.0 || f1_ < 0.0) {
      seg_bad_ = true;
      end_segment();
      return 1;
    }
    // Adaptive subdivision of [t0, t1] with an explicit stack.
    top_ = 0;
    st_[top_++] = Iv{t0_, t1, f_prev_, f1_, 0};
    phase_ = Phase::kSubdivide;
    return 1;
  }

  // One interval of the subdivision: at most a gradient bound and a height (4 units).
  std::uint64_t subdivide() noexcept {
    if (top_ == 0) {  // [t0, t1] proven: the next sample
      f_prev_ = f1_;
      ++s_;
      phase_ = Phase::kSample;
      return 0;
    }
    const Iv iv = st_[--top_];
    ++intervals_;
    // |df/dt| <= |dz| + |grad z_t| * horizontal length; min f on the
    // interval >= (f0 + f1)/2 - lip * w / 2. First with the whole
    // segment's gradient bound, then with the interval's own (tighter).
    const double w = iv.t1 - iv.t0;
    if (0.5 * (iv.f0 + iv.f1) - 0.5 * lip_segment_ * w >= 0.0) {
      return 0;
    }
    const double xa = a_.x() + iv.t0 * dx_;
    const double ya = a_.y() + iv.t0 * dy_;
    const double xb = a_.x() + iv.t1 * dx_;
    const double yb = a_.y() + iv.t1 * dy_;
    work_ += 3;
    const double lip = std::fabs(dz_) + check_detail::gradient_bound(*world_, xa, ya, xb, yb) * horiz_;
    if (0.5 * (iv.f0 + iv.f1) - 0.5 * lip * w >= 0.0) {
      return 3;
    }
    if (iv.depth >= kCheckMaxDepth || intervals_ >= kCheckMaxIntervals) {
      seg_unproven_ = true;
      end_segment();
      return 3;
    }
    const double tm = 0.5 * (iv.t0 + iv.t1);
    double hm = 0.0;
    const double fm = f_at(tm, hm);
    note_height(hm);
    if (fm < 0.0) {
      seg_bad_ = true;
      end_segment();
      return 4;
    }
    st_[top_++] = Iv{tm, iv.t1, fm, iv.f1, iv.depth + 1};
    st_[top_++] = Iv{iv.t0, tm, iv.f0, fm, iv.depth + 1};
    return 4;
  }

  void end_segment() noexcept {
    RouteCheck<MaxWaypoints>& out = *out_;
    if (seg_bad_) {
      out.violations |= kViolationClearance;
      out.first_bad_segment = std::min(out.first_bad_segment, k_);
    } else if (seg_unproven_) {
      out.violations |= kViolationClearanceUnproven;
      out.first_bad_segment = std::min(out.first_bad_segment, k_);
    }
    ++k_;
    phase_ = Phase::kSegment;
  }

  void finish_turns() noexcept {
    using namespace check_detail;
    RouteCheck<MaxWaypoints>& out = *out_;
    const Limits& limits = limits_;
    const Route<MaxWaypoints>& route = *route_;
    if (opt_.has_start_heading) {
      const double t = wrap_deg(heading_deg_[0] - opt_.start_heading_rad * 180.0 / std::numbers::pi);
      out.turn_deg[0] = t;
      if (std::fabs(t) > beta_deg(limits, band(limits, route.points[0].z()))) {
        out.violations |= kViolationStartTurn;
        out.first_bad_waypoint = std::min(out.first_bad_waypoint, std::size_t{0});
      }
    }
    for (std::size_t k = 1; k + 1 < n_; ++k) {
      const double t = wrap_deg(heading_deg_[k] - heading_deg_[k - 1]);
      out.turn_deg[k] = t;
      if (std::fabs(t) > beta_deg(limits, band(limits, route.points[k].z()))) {
        out.violations |= kViolationTurn;
        out.first_bad_waypoint = std::min(out.first_bad_waypoint, k);
      }
    }
    if (out.total_m > limits.range_m) {
      out.violations |= kViolationRange;
    }
    out.ok = out.violations == kViolationNone;
    phase_ = Phase::kDone;
  }

  const WorldT* world_ = nullptr;
  const Route<MaxWaypoints>* route_ = nullptr;
  RouteCheck<MaxWaypoints>* out_ = nullptr;
  Limits limits_{};
  CheckOptions opt_{};
  Phase phase_ = Phase::kDone;
  std::size_t n_ = 0;
  double c_ = 0.0;
  std::uint64_t work_ = 0;
  std::array<double, MaxWaypoints> heading_deg_{};
  // the segment being checked
  std::size_t k_ = 0;
  Vec3 a_ = Vec3::Zero();
  Vec3 b_ = Vec3::Zero();
  double dx_ = 0.0;
  double dy_ = 0.0;
  double dz_ = 0.0;
  double horiz_ = 0.0;
  double lip_segment_ = 0.0;
  std::size_t ns_ = 1;
  std::size_t s_ = 1;
  double t0_ = 0.0;
  double f_prev_ = 0.0;
  double f1_ = 0.0;
  bool seg_bad_ = false;
  bool seg_unproven_ = false;
  std::uint32_t intervals_ = 0;
  std::array<Iv, kCheckMaxDepth + 2> st_{};
  std::size_t top_ = 0;
};

// Checks `route` against `limits` in `world` (clearance from world.clearance_m()
// with no margin). Returns true when every limit holds; `out` gets details.
// One RouteCheckSession run to completion in one call.
template <class WorldT, std::size_t MaxWaypoints>
bool check_route(const WorldT& world, const Route<MaxWaypoints>& route, const Limits& limits,
                 const CheckOptions& opt, RouteCheck<MaxWaypoints>& out) {
  RouteCheckSession<WorldT, MaxWaypoints> session;
  if (!session.begin(world, route, limits, opt, out)) {
    (void)session.step(std::numeric_limits<std::uint64_t>::max());
  }
  return out.ok;
}

[[nodiscard]] const char* violation_name(std::uint32_t single_flag) noexcept;

}  // namespace planner
