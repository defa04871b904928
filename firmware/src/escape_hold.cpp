// The escape hold: the search for a hold point whose footprint is clear.
#include "firmware/escape_hold.hpp"

#include <array>
#include <cmath>

#include "detmath/detmath.hpp"

namespace firmware {

namespace {

struct Candidate {
  std::uint8_t ring;   // 0: lead_m, 1: near_m, 2: far_m
  double bearing_rad;  // from the heading, counter-clockwise
};

constexpr double kQ = detmath::kPi / 4.0;
// Ahead first (no turn), then the smallest turns, right before left (the
// autopilot circles clockwise), the near ring before the far one.
constexpr std::array<Candidate, kHoldCandidates> kCandidates{{
    {0, 0.0},
    {1, 0.0}, {1, -kQ}, {1, kQ}, {1, -2.0 * kQ}, {1, 2.0 * kQ}, {1, -3.0 * kQ}, {1, 3.0 * kQ}, {1, 4.0 * kQ},
    {2, 0.0}, {2, -kQ}, {2, kQ}, {2, -2.0 * kQ}, {2, 2.0 * kQ}, {2, -3.0 * kQ}, {2, 3.0 * kQ}, {2, 4.0 * kQ},
}};

bool finite_all(const planner::Vec3& p) noexcept {
  return detmath::finite(p.x()) && detmath::finite(p.y()) && detmath::finite(p.z());
}

// Distance from (px, py) to the segment a-b.
double distance_to_segment(double px, double py, double ax, double ay, double bx, double by) noexcept {
  const double dx = bx - ax;
  const double dy = by - ay;
  const double l2 = dx * dx + dy * dy;
  double t = l2 > 0.0 ? ((px - ax) * dx + (py - ay) * dy) / l2 : 0.0;
  t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
  const double ex = px - (ax + dx * t);
  const double ey = py - (ay + dy * t);
  return std::sqrt(ex * ex + ey * ey);
}

// Upper bound of the terrain over the capsule of radius r around a-b, cut
// into pieces no longer than r: each peak at its distance from the piece
// (every Gaussian is largest at the piece's point nearest its centre). For
// the part of a footprint outside the box, where the grid does not reach.
// At most kMaxCapsulePieces x peaks det::exp.
double gaussian_bound_over_capsule(const AppWorld& world, double ax, double ay, double bx, double by,
                                   double r) noexcept {
  const double len = std::sqrt((bx - ax) * (bx - ax) + (by - ay) * (by - ay));
  std::size_t n = 1;
  while (n < kMaxCapsulePieces && len > r * static_cast<double>(n)) {
    ++n;
  }
  const auto peaks = world.peaks();
  double worst = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t0 = static_cast<double>(i) / static_cast<double>(n);
    const double t1 = static_cast<double>(i + 1U) / static_cast<double>(n);
    const double x0 = ax + (bx - ax) * t0;
    const double y0 = ay + (by - ay) * t0;
    const double x1 = ax + (bx - ax) * t1;
    const double y1 = ay + (by - ay) * t1;
    double u = 0.0;
    for (std::size_t k = 0; k < peaks.size(); ++k) {
      const double out = distance_to_segment(peaks[k].x_m, peaks[k].y_m, x0, y0, x1, y1) - r;
      const double d = out > 0.0 ? out : 0.0;
      u += peaks[k].height_m * detmath::exp(-(d * d) * world.inv_spread2(k));
    }
    worst = u > worst ? u : worst;
  }
  return worst * (1.0 + 1e-6) + 1e-6;  // a hair above, against rounding in the sum and in det::exp
}

bool inside_xy(const planner::Box& box, double x0, double y0, double x1, double y1) noexcept {
  return x0 >= box.x_min_m && x1 <= box.x_max_m && y0 >= box.y_min_m && y1 <= box.y_max_m;
}

// A zone (spanning [-inf, top]) within `reach_m` of the segment a-b (a point
// when a = b) that the aircraft, at z0 or above, would meet.
bool zone_near(const AppWorld& world, double ax, double ay, double bx, double by, double reach_m, double z0_m,
               double extra_m) noexcept {
  for (const planner::NoFlyZone& zn : world.no_fly()) {
    if (z0_m <= zn.top_m + extra_m &&
        distance_to_segment(zn.x_m, zn.y_m, ax, ay, bx, by) <= reach_m + zn.radius_m + extra_m) {
      return true;
    }
  }
  return false;
}

}  // namespace

bool valid(const HoldConfig& c) noexcept {
  return detmath::finite(c.loiter_radius_m) && c.loiter_radius_m >= 50.0 && c.loiter_radius_m <= 5000.0 &&
         detmath::finite(c.lead_m) && c.lead_m > 0.0 && detmath::finite(c.near_m) && c.near_m >= c.lead_m &&
         detmath::finite(c.far_m) && c.far_m >= c.near_m && c.far_m <= 20000.0 && detmath::finite(c.margin_m) &&
         c.margin_m >= 0.0 && c.margin_m <= 5000.0;
}

const char* to_string(HoldStatus s) noexcept {
  switch (s) {
    case HoldStatus::kFound: return "found";
    case HoldStatus::kDisabled: return "disabled";
    case HoldStatus::kNoClearHold: return "no clear hold";
    case HoldStatus::kInvalidInput: return "invalid input";
  }
  return "?";
}

HoldSearch find_hold(const AppWorld& world, const HoldTerrainBounds& bounds, const planner::Vec3& aircraft_m,
                     double heading_ccw_rad, double hold_z_m, double turn_radius_m, double extra_clearance_m,
                     const HoldConfig& cfg) noexcept {
  HoldSearch out;
  if (!cfg.enabled) {
    out.status = HoldStatus::kDisabled;
    return out;
  }
  if (!finite_all(aircraft_m) || !detmath::finite(heading_ccw_rad) || !detmath::finite(hold_z_m) ||
      !detmath::finite(turn_radius_m) || !(turn_radius_m > 0.0) || !detmath::finite(extra_clearance_m) ||
      !bounds.valid()) {
    out.status = HoldStatus::kInvalidInput;
    return out;
  }
  const planner::Box& box = world.box();
  const double ax = aircraft_m.x();
  const double ay = aircraft_m.y();
  const double z0 = aircraft_m.z();
  const double z1 = hold_z_m > box.z_max_m ? box.z_max_m : (hold_z_m < z0 ? z0 : hold_z_m);
  const double ceiling_m = z0 - world.clearance_m() - extra_clearance_m;  // the highest terrain allowed
  const double rho = cfg.loiter_radius_m + cfg.margin_m;
  const double width = 2.0 * turn_radius_m + cfg.margin_m;
  out.status = HoldStatus::kNoClearHold;
  if (!world.inside_box(aircraft_m)) {
    return out;
  }
  for (std::size_t i = 0; i < kCandidates.size(); ++i) {
    const Candidate& c = kCandidates[i];
    const double d = c.ring == 0U ? cfg.lead_m : (c.ring == 1U ? cfg.near_m : cfg.far_m);
    const double b = heading_ccw_rad + c.bearing_rad;
    const double px = ax + d * detmath::cos(b);
    const double py = ay + d * detmath::sin(b);
    // The circle inside the box. The turn and the leg may reach past its
    // edge (the aircraft is inside); there the grid does not bound the
    // terrain, and the capsule's own Gaussian bound must hold as well.
    if (!inside_xy(box, px - rho, py - rho, px + rho, py + rho)) {
      continue;
    }
    const bool capsule_inside = inside_xy(box, (ax < px ? ax : px) - width, (ay < py ? ay : py) - width,
                                          (ax > px ? ax : px) + width, (ay > py ? ay : py) + width);
    if (zone_near(world, px, py, px, py, rho, z0, extra_clearance_m) ||
        zone_near(world, ax, ay, px, py, width, z0, extra_clearance_m)) {
      continue;
    }
    if (bounds.near_segment(ax, ay, px, py, width, out.cells_read) > ceiling_m ||
        bounds.near_segment(px, py, px, py, rho, out.cells_read) > ceiling_m) {
      continue;
    }
    if (!capsule_inside && gaussian_bound_over_capsule(world, ax, ay, px, py, width) > ceiling_m) {
      continue;
    }
    out.status = HoldStatus::kFound;
    out.point_m = planner::Vec3(px, py, z1);
    out.footprint_radius_m = rho;
    out.candidate = i;
    return out;
  }
  return out;
}

}  // namespace firmware
