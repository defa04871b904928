#include "sim_bus/guidance.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sim_bus {

namespace {
constexpr double kMinLegM = 1e-3;

struct Leg {
  double te = 0.0;  // unit direction (east, north)
  double tn = 0.0;
  double len = 0.0;
};

Leg leg_of(const RoutePoint& a, const RoutePoint& b) noexcept {
  const double de = b.e_m - a.e_m;
  const double dn = b.n_m - a.n_m;
  const double len = std::hypot(de, dn);
  Leg l;
  l.len = len;
  if (len > 0.0) {
    l.te = de / len;
    l.tn = dn / len;
  }
  return l;
}

// The aircraft relative to the leg from `pa` along `l`: the distance along the
// leg from `pa` and the cross-track distance (right of the leg positive).
struct LegPosition {
  double along_m = 0.0;
  double cross_m = 0.0;
};

LegPosition position_on(const Leg& l, const RoutePoint& pa, const AircraftState& a) noexcept {
  const double re = a.e_m - pa.e_m;
  const double rn = a.n_m - pa.n_m;
  return {re * l.te + rn * l.tn, l.tn * re - l.te * rn};
}

// Angle in [-pi, pi]; NaN for a non-finite input (no unbounded loop).
double wrap_pi(double a) noexcept { return std::remainder(a, 2.0 * std::numbers::pi); }

// Course over ground (the heading when no track is known).
double track_of(const AircraftState& a) noexcept { return std::isfinite(a.track_rad) ? a.track_rad : a.heading_rad; }
}  // namespace

double distance_to_segment_m(double e, double n, const RoutePoint& a, const RoutePoint& b) noexcept {
  const double de = b.e_m - a.e_m;
  const double dn = b.n_m - a.n_m;
  const double l2 = de * de + dn * dn;
  double t = 0.0;
  if (l2 > 0.0) {
    t = std::clamp(((e - a.e_m) * de + (n - a.n_m) * dn) / l2, 0.0, 1.0);
  }
  return std::hypot(e - (a.e_m + t * de), n - (a.n_m + t * dn));
}

GuidanceStatus RouteFollower::configure(const GuidanceConfig& cfg) noexcept {
  const bool ok = std::isfinite(cfg.l1_period_s) && cfg.l1_period_s > 0.0 && std::isfinite(cfg.l1_damping) &&
                  cfg.l1_damping > 0.0 && std::isfinite(cfg.l1_min_m) && cfg.l1_min_m > 0.0 &&
                  std::isfinite(cfg.altitude_time_constant_s) && cfg.altitude_time_constant_s > 0.0 &&
                  std::isfinite(cfg.goal_acceptance_m) && cfg.goal_acceptance_m >= 0.0 &&
                  std::isfinite(cfg.roll_lead_s) && cfg.roll_lead_s >= 0.0 && std::isfinite(cfg.turn_exit_rad) &&
                  cfg.turn_exit_rad > 0.0 && cfg.turn_exit_rad < 1.0 && std::isfinite(cfg.climb_preview_s) &&
                  cfg.climb_preview_s >= 0.0 && std::isfinite(cfg.loiter_radius_m) && cfg.loiter_radius_m >= 0.0 &&
                  (cfg.loiter_radius_m == 0.0 || cfg.loiter_radius_m >= cfg.l1_min_m);
  if (!ok) {
    return GuidanceStatus::kInvalidConfig;
  }
  cfg_ = cfg;
  return GuidanceStatus::kOk;
}

GuidanceStatus RouteFollower::set_route(const SimRoute& route, const AircraftState& a, bool from_first_leg) noexcept {
  if (route.count < 2 || route.count > kMaxRouteWaypoints) {
    return GuidanceStatus::kInvalidRoute;
  }
  for (std::size_t i = 0; i < route.count; ++i) {
    const RoutePoint& p = route.points[i];
    if (!std::isfinite(p.e_m) || !std::isfinite(p.n_m) || !std::isfinite(p.u_m)) {
      return GuidanceStatus::kInvalidRoute;
    }
    if (i > 0 && leg_of(route.points[i - 1], p).len < kMinLegM) {
      return GuidanceStatus::kInvalidRoute;
    }
  }
  route_ = route;
  std::size_t best = route.count - 2;
  double best_d = INFINITY;
  for (std::size_t k = 0; k + 1 < route.count; ++k) {
    const RoutePoint& pa = route.points[k];
    const Leg l = leg_of(pa, route.points[k + 1]);
    const double s = (a.e_m - pa.e_m) * l.te + (a.n_m - pa.n_m) * l.tn;
    const bool ahead = s < l.len || k + 2 == route.count;
    const double d = distance_to_segment_m(a.e_m, a.n_m, pa, route.points[k + 1]);
    if (ahead && d < best_d && (!from_first_leg || k == 0)) {
      best_d = d;
      best = k;
    }
  }
  leg_ = best;
  has_route_ = true;
  goal_reached_ = false;
  loitering_ = false;
  turning_ = false;
  compute_errors(a);
  return GuidanceStatus::kOk;
}

AircraftCommand RouteFollower::update(const AircraftState& a, double bank_limit_rad, double speed_mps) noexcept {
  AircraftCommand cmd;
  cmd.speed_mps = speed_mps;
  if (!has_route_) {
    return cmd;  // wings level, level flight
  }
  const double v = std::max(a.airspeed_mps, 1.0);
  if (loitering_) {
    return circle(a, route_.points[route_.count - 1], cfg_.loiter_radius_m, speed_mps);
  }
  // Leg switching (bounded: at most one pass over the legs).
  for (std::size_t iter = 0; iter < route_.count && leg_ + 2 < route_.count; ++iter) {
    const RoutePoint& pa = route_.points[leg_];
    const Leg l = leg_of(pa, route_.points[leg_ + 1]);
    const Leg next = leg_of(route_.points[leg_ + 1], route_.points[leg_ + 2]);
    const double rem = l.len - position_on(l, pa, a).along_m;
    const double dpsi = wrap_pi(std::atan2(next.te, next.tn) - std::atan2(l.te, l.tn));
    double d = 0.0;
    if (cfg_.anticipate_turns) {
      const double tan_bank = std::tan(std::clamp(bank_limit_rad, 1e-3, 1.5));
      const double r = v * v / (kG0 * tan_bank);
      d = std::min(r * std::tan(0.5 * std::min(std::fabs(dpsi), 3.1)) + v * cfg_.roll_lead_s, 0.5 * l.len);
    }
    if (rem > d) {
      break;
    }
    ++leg_;
    ++leg_switches_;
    // Fly-by: turn at the bank limit until the new course is reached.
    turning_ = cfg_.anticipate_turns && std::fabs(dpsi) > cfg_.turn_exit_rad;
    turn_dir_ = dpsi >= 0.0 ? 1.0 : -1.0;
  }

  const RoutePoint& pa = route_.points[leg_];
  const RoutePoint& pb = route_.points[leg_ + 1];
  const Leg l = leg_of(pa, pb);
  const LegPosition at = position_on(l, pa, a);
  const double s = at.along_m;
  const double xt = at.cross_m;
  const double course = std::atan2(l.te, l.tn);
  // Course over ground: the track, not the heading (they differ in wind).
  const double heading_error = wrap_pi(course - track_of(a));

  if (turning_ && (std::fabs(heading_error) < cfg_.turn_exit_rad || heading_error * turn_dir_ < 0.0)) {
    turning_ = false;
  }
  if (turning_) {
    cmd.bank_rad = turn_dir_ * 1.5;  // the aircraft limits it to what the engine allows
  } else {
    // L1 lateral guidance: the line of sight to the reference point makes
    // eta1 = asin(clamp(-xt / L1, +-45 deg)) with the leg (a 45 deg intercept
    // at most when far from it).
    const double l1 = std::max(cfg_.l1_min_m, cfg_.l1_damping * cfg_.l1_period_s * v / std::numbers::pi);
    const double eta1 = std::asin(std::clamp(-xt / l1, -std::numbers::sqrt2 / 2.0, std::numbers::sqrt2 / 2.0));
    const double eta = std::clamp(wrap_pi(heading_error + eta1), -std::numbers::pi / 2.0, std::numbers::pi / 2.0);
    const double a_lat = 2.0 * v * v / l1 * std::sin(eta);
    cmd.bank_rad = std::atan(a_lat / kG0);
  }

  // Vertical path.
  const double frac = std::clamp(s / l.len, 0.0, 1.0);
  const double z_ref = pa.u_m + (pb.u_m - pa.u_m) * frac;
  const double slope = (s >= 0.0 && s <= l.len) ? std::atan2(pb.u_m - pa.u_m, l.len) : 0.0;
  cmd.gamma_rad = slope + std::atan((z_ref - a.u_m) / (v * cfg_.altitude_time_constant_s));

  // Climb preview: the steepest climb starting within V * climb_preview_s.
  double preview = slope;
  double dist = l.len - s;
  for (std::size_t k = leg_ + 1; k + 1 < route_.count && dist < v * cfg_.climb_preview_s; ++k) {
    const Leg lk = leg_of(route_.points[k], route_.points[k + 1]);
    preview = std::max(preview, std::atan2(route_.points[k + 1].u_m - route_.points[k].u_m, lk.len));
    dist += lk.len;
  }
  cmd.climb_preview_rad = preview;

  if (leg_ + 2 == route_.count && (l.len - s <= cfg_.goal_acceptance_m)) {
    goal_reached_ = true;
  }
  if (goal_reached_ && cfg_.loiter_radius_m > 0.0 && s >= l.len) {
    loitering_ = true;  // past the last point: hold there
  }
  compute_errors(a);
  return cmd;
}

AircraftCommand RouteFollower::circle(const AircraftState& a, const RoutePoint& c, double radius_m,
                                      double speed_mps) noexcept {
  AircraftCommand cmd;
  cmd.speed_mps = speed_mps;
  const double v = std::max(a.airspeed_mps, 1.0);
  const double radius = std::max(radius_m, cfg_.l1_min_m);
  const double re = a.e_m - c.e_m;
  const double rn = a.n_m - c.n_m;
  const double dist = std::hypot(re, rn);
  // Clockwise: the course is the bearing from the centre + 90 deg; the
  // circle lies to the right, so "right of the path" = inside the circle.
  const double bearing = dist > 1e-6 ? std::atan2(re, rn) : track_of(a) - std::numbers::pi / 2.0;
  const double course = bearing + std::numbers::pi / 2.0;
  const double xt = radius - dist;
  const double l1 = std::max(cfg_.l1_min_m, cfg_.l1_damping * cfg_.l1_period_s * v / std::numbers::pi);
  const double eta1 = std::asin(std::clamp(-xt / l1, -std::numbers::sqrt2 / 2.0, std::numbers::sqrt2 / 2.0));
  const double eta = std::clamp(wrap_pi(wrap_pi(course - track_of(a)) + eta1), -std::numbers::pi / 2.0,
                                std::numbers::pi / 2.0);
  // Centripetal feed-forward for the circle plus the L1 correction.
  const double a_lat = v * v / radius + 2.0 * v * v / l1 * std::sin(eta);
  cmd.bank_rad = std::atan(a_lat / kG0);
  cmd.gamma_rad = std::atan((c.u_m - a.u_m) / (v * cfg_.altitude_time_constant_s));
  cmd.climb_preview_rad = 0.0;
  err_.cross_track_leg_m = -xt;
  err_.cross_track_m = std::fabs(xt);
  err_.z_ref_m = c.u_m;
  err_.vertical_m = a.u_m - c.u_m;
  err_.remaining_m = 0.0;
  return cmd;
}

void RouteFollower::compute_errors(const AircraftState& a) noexcept {
  const RoutePoint& pa = route_.points[leg_];
  const RoutePoint& pb = route_.points[leg_ + 1];
  const Leg l = leg_of(pa, pb);
  const LegPosition at = position_on(l, pa, a);
  const double s = at.along_m;
  err_.leg = leg_;
  err_.cross_track_leg_m = at.cross_m;
  double d = distance_to_segment_m(a.e_m, a.n_m, pa, pb);
  if (leg_ > 0) {
    d = std::min(d, distance_to_segment_m(a.e_m, a.n_m, route_.points[leg_ - 1], pa));
  }
  err_.cross_track_m = d;
  const double frac = std::clamp(s / l.len, 0.0, 1.0);
  err_.z_ref_m = pa.u_m + (pb.u_m - pa.u_m) * frac;
  err_.vertical_m = a.u_m - err_.z_ref_m;
  double rem = std::max(0.0, l.len - s);
  for (std::size_t k = leg_ + 1; k + 1 < route_.count; ++k) {
    rem += leg_of(route_.points[k], route_.points[k + 1]).len;
  }
  err_.remaining_m = rem;
}

}  // namespace sim_bus
