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

// atan2 for the bound only: atan on [0, 1] by the polynomial of Abramowitz &
// Stegun 4.4.49 (|error| <= 1e-7 rad), octant reduction with exact
// operations. Deterministic (no libm); about 20 flops, a tenth of
// det::atan2. The bound subtracts kAngleSlack * rho for the error.
inline double fast_atan2(double y, double x) noexcept {
  const double ax = x < 0.0 ? -x : x;
  const double ay = y < 0.0 ? -y : y;
  const double mx = ax > ay ? ax : ay;
  if (!(mx > 0.0)) {
    return 0.0;
  }
  const double t = (ax > ay ? ay : ax) / mx;  // in [0, 1]
  const double t2 = t * t;
  double p = -0.0040540580;
  p = p * t2 + 0.0218612288;
  p = p * t2 - 0.0559098861;
  p = p * t2 + 0.0964200441;
  p = p * t2 - 0.1390853351;
  p = p * t2 + 0.1994653599;
  p = p * t2 - 0.3332985605;
  p = p * t2 + 0.9999993329;
  double r = t * p;
  if (ay > ax) {
    r = det::kPi / 2.0 - r;
  }
  if (x < 0.0) {
    r = det::kPi - r;
  }
  return y < 0.0 ? -r : r;
}
inline constexpr double kAngleSlack = 1e-6;  // rad: ten times the polynomial's error, per angle used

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
  using turn_detail::fast_atan2;
  using turn_detail::kAngleSlack;
  using turn_detail::wrap_2pi;
  const double euclid = std::sqrt(x * x + y * y);
  if (!(rho > 0.0)) {
    return euclid;
  }
  if (y < 0.0) {
    y = -y;  // mirror: the target is on the left
  }
  // L S: counter-clockwise on the left circle (centre (0, rho)), then
  // straight. The tangent point's angle is phi - gamma with phi the angle of
  // T - C and cos gamma = rho / |T - C|; one atan2 of the rotated vector.
  // With the target outside the left circle this is the shortest path.
  {
    const double vx = x;
    const double vy = y - rho;
    const double d2 = vx * vx + vy * vy;
    if (d2 >= rho * rho) {
      const double tan_len = std::sqrt(d2 - rho * rho);
      const double s = vy * rho - vx * tan_len;  // d^2 sin(phi - gamma)
      const double c = vx * rho + vy * tan_len;  // d^2 cos(phi - gamma)
      const double alpha = wrap_2pi(fast_atan2(s, c) + det::kPi / 2.0);
      const double l = rho * (alpha - kAngleSlack) + tan_len;
      return l > euclid ? l : euclid;
    }
  }
  double best = 1e300;
  // Inside the left circle: R S (clockwise on the right circle, centre
  // (0, -rho), then straight) or R L.
  {
    const double vx = x;
    const double vy = y + rho;
    const double d2 = vx * vx + vy * vy;
    if (d2 >= rho * rho) {
      const double tan_len = std::sqrt(d2 - rho * rho);
      // Tangent angle phi + gamma; arc pi/2 - (phi + gamma), clockwise.
      const double s = vy * rho + vx * tan_len;  // d^2 sin(phi + gamma)
      const double c = vx * rho - vy * tan_len;  // d^2 cos(phi + gamma)
      const double alpha = wrap_2pi(det::kPi / 2.0 - fast_atan2(s, c));
      const double l = rho * (alpha - kAngleSlack) + tan_len;
      best = l < best ? l : best;
    }
  }
  // R L: clockwise on the right circle to Q, then counter-clockwise on a
  // circle B (|B - C_R| = 2 rho, |B - T| = rho) to the target.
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
          const double q_ang = fast_atan2(by, bx);  // Q - C_R has the direction of B - C_R
          const double a1 = wrap_2pi(det::kPi / 2.0 - q_ang);
          // On circle B: from Q (angle q_ang + pi about B) to the target.
          const double tx = ux - bx;
          const double ty = uy - by;
          const double a2 = wrap_2pi(fast_atan2(ty, tx) - (q_ang + det::kPi));
          const double l = rho * (a1 + a2 - 2.0 * kAngleSlack);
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
