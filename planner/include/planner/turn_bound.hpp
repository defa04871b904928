#pragma once
// A lower bound on the horizontal length of a route that must keep a turn
// limit: the search's heuristic uses it so that a label heading away from the
// goal is not mistaken for one that can fly straight at it.
//
// Why it bounds: a polyline whose segments are >= l_min long and whose turns
// are <= beta can be smoothed by replacing each vertex with a circular arc of
// radius rho = l_min / (2 tan(beta / 2)) tangent to both segments (each arc
// uses at most l_min / 2 of each neighbouring segment), which only shortens
// it. The smoothed curve has curvature <= 1/rho, so it is at least as long as
// the shortest such curve to the goal (the "relaxed Dubins" distance, free
// final heading). Only the first vertex cannot be smoothed backwards: its
// turn is taken as a free initial rotation of at most beta.
//
// dubins_to_point(): shortest curve of curvature <= 1/rho from the origin,
// heading +x, to (x, y), over the path types C S and C C (which contain the
// optimum for a free final heading). Cost: a few det::atan2 and sqrt, about
// 200 flops; no libm (deterministic).
#include <cmath>

#include "planner/det_math.hpp"

namespace planner {

namespace turn_detail {
inline double wrap_2pi(double a) noexcept {
  constexpr double k2Pi = 2.0 * det::kPi;
  // |a| stays within a few turns here; bounded loops.
  for (int i = 0; i < 8 && a < 0.0; ++i) {
    a += k2Pi;
  }
  for (int i = 0; i < 8 && a >= k2Pi; ++i) {
    a -= k2Pi;
  }
  return a;
}
}  // namespace turn_detail

[[nodiscard]] inline double dubins_to_point(double rho, double x, double y) noexcept {
  using turn_detail::wrap_2pi;
  const double euclid = std::sqrt(x * x + y * y);
  if (!(rho > 0.0)) {
    return euclid;
  }
  if (y < 0.0) {
    y = -y;  // mirror: the target is on the left
  }
  double best = 1e300;
  // L S: counter-clockwise on the left circle (centre (0, rho)), then straight.
  {
    const double vx = x;
    const double vy = y - rho;
    const double d2 = vx * vx + vy * vy;
    if (d2 >= rho * rho) {
      const double tan_len = std::sqrt(d2 - rho * rho);
      const double phi = det::atan2(vy, vx);
      const double gamma = det::atan2(tan_len, rho);
      const double alpha = wrap_2pi(phi - gamma + det::kPi / 2.0);
      best = rho * alpha + tan_len;
    }
  }
  // R S: clockwise on the right circle (centre (0, -rho)), then straight.
  {
    const double vx = x;
    const double vy = y + rho;
    const double d2 = vx * vx + vy * vy;
    if (d2 >= rho * rho) {
      const double tan_len = std::sqrt(d2 - rho * rho);
      const double phi = det::atan2(vy, vx);
      const double gamma = det::atan2(tan_len, rho);
      const double alpha = wrap_2pi(det::kPi / 2.0 - phi - gamma);
      const double l = rho * alpha + tan_len;
      best = l < best ? l : best;
    }
  }
  // R L: clockwise on the right circle to Q, then counter-clockwise on a
  // circle B (|B - C_R| = 2 rho, |B - T| = rho) to the target. Needed when
  // the target lies inside the left circle.
  {
    const double ux = x;
    const double uy = y + rho;
    const double du = std::sqrt(ux * ux + uy * uy);
    if (du > 0.0) {
      const double a = (3.0 * rho * rho + du * du) / (2.0 * du);
      const double h2 = 4.0 * rho * rho - a * a;
      if (h2 >= 0.0) {
        const double h = std::sqrt(h2);
        const double ex = ux / du;
        const double ey = uy / du;
        for (int side = -1; side <= 1; side += 2) {
          const double bx = a * ex - static_cast<double>(side) * h * ey;  // relative to C_R
          const double by = a * ey + static_cast<double>(side) * h * ex;
          const double q_ang = det::atan2(by, bx);  // Q - C_R has the direction of B - C_R
          const double a1 = wrap_2pi(det::kPi / 2.0 - q_ang);
          // On circle B: from Q (angle q_ang + pi about B) to the target.
          const double tx = ux - bx;
          const double ty = uy - by;
          const double a2 = wrap_2pi(det::atan2(ty, tx) - (q_ang + det::kPi));
          const double l = rho * (a1 + a2);
          best = l < best ? l : best;
        }
      }
    }
  }
  return best > euclid ? best : euclid;
}

// Lower bound on the horizontal length from a point heading (hx, hy) (unit)
// to a target at (dx, dy) relative to it, when the first turn may be up to
// beta (taken free; cos_beta, sin_beta given) and later turns follow radius
// rho. Turning toward the target by the whole first turn is taken as the best
// start (it is for targets outside the turning circles).
[[nodiscard]] inline double turn_bound(double rho, double cos_beta, double sin_beta, double hx, double hy, double dx,
                                       double dy) noexcept {
  const double d = std::sqrt(dx * dx + dy * dy);
  if (!(rho > 0.0) || !(d > 0.0)) {
    return d;
  }
  // Inside the first-turn cone: straight at it.
  if (hx * dx + hy * dy >= cos_beta * d) {
    return d;
  }
  // Rotate the heading by beta toward the target's side.
  const double cross = hx * dy - hy * dx;
  const double s = cross >= 0.0 ? sin_beta : -sin_beta;
  const double c = cos_beta;
  const double gx = hx * c - hy * s;
  const double gy = hx * s + hy * c;
  // Target in the frame of the rotated heading.
  const double fx = dx * gx + dy * gy;
  const double fy = -dx * gy + dy * gx;
  return dubins_to_point(rho, fx, fy);
}

}  // namespace planner
