#include "reference/geometry.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace uavref {

double heading_of(const Vec3d& a, const Vec3d& b) { return std::atan2(b.y() - a.y(), b.x() - a.x()); }

double wrap_pi(double a) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  a = std::fmod(a, kTwoPi);
  if (a > std::numbers::pi) {
    a -= kTwoPi;
  } else if (a < -std::numbers::pi) {
    a += kTwoPi;
  }
  return a;
}

namespace {

// Squared distance from (px, py) to the 2-D segment (ax, ay) + t (ex, ey), t in [t0, t1].
double dist2_to_piece(double px, double py, double ax, double ay, double ex, double ey, double t0, double t1) {
  const double e2 = ex * ex + ey * ey;
  double t = e2 > 0.0 ? ((px - ax) * ex + (py - ay) * ey) / e2 : t0;
  t = std::clamp(t, t0, t1);
  const double dx = ax + t * ex - px;
  const double dy = ay + t * ey - py;
  return dx * dx + dy * dy;
}

}  // namespace

double terrain_curvature_along(const Problem& pb, const Vec3d& a, double ex, double ey, double horiz) {
  double k = 0.0;
  for (const planner::Peak& p : pb.peaks) {
    double dperp2 = 0.0;
    if (horiz > 0.0) {
      const double cross = (p.x_m - a.x()) * ey - (p.y_m - a.y()) * ex;
      dperp2 = cross * cross / (horiz * horiz);
    }
    const double s2 = p.spread_m * p.spread_m;
    k += 2.0 * p.height_m / s2 * std::exp(-dperp2 / s2);
  }
  return k;
}

bool segment_clear(const Problem& pb, const Vec3d& a, const Vec3d& b, double margin_m, GeoCounters& work) {
  ++work.segment_tests;
  const double need = pb.clearance_m + margin_m;
  const double ex = b.x() - a.x();
  const double ey = b.y() - a.y();
  const double dz = b.z() - a.z();
  const double horiz = std::sqrt(ex * ex + ey * ey);
  auto f_at = [&](double t) {
    ++work.terrain_evals;
    return a.z() + t * dz - pb.terrain(a.x() + t * ex, a.y() + t * ey) - need;
  };
  const double f0 = f_at(0.0);
  const double f1 = f_at(1.0);
  if (f0 < 0.0 || f1 < 0.0) {
    return false;
  }
  if (pb.peaks.empty()) {
    return true;
  }
  // Curvature bound K >= f''(t) on [0, 1] (the altitude is linear in t).
  double k_curv = terrain_curvature_along(pb, a, ex, ey, horiz);
  k_curv *= horiz * horiz;

  struct Iv {
    double t0, t1, f0, f1;
    int depth;
  };
  constexpr int kMaxDepth = 40;
  constexpr std::size_t kMaxIntervals = 400000;
  // Depth-first: at most one pending sibling per level.
  std::array<Iv, kMaxDepth + 2> stack{};
  std::size_t top = 0;
  stack[top++] = Iv{0.0, 1.0, f0, f1, 0};
  std::size_t intervals = 0;
  while (top > 0) {
    const Iv iv = stack[--top];
    ++intervals;
    const double w = iv.t1 - iv.t0;
    // Chord minus the concave correction: g(u) = f0 + (f1 - f0) u - (K/2) w^2 u (1 - u).
    const double kw2 = k_curv * w * w;
    double u = kw2 > 0.0 ? 0.5 - (iv.f1 - iv.f0) / kw2 : 0.0;
    u = std::clamp(u, 0.0, 1.0);
    const double g_min = iv.f0 + (iv.f1 - iv.f0) * u - 0.5 * kw2 * u * (1.0 - u);
    if (g_min >= 0.0) {
      continue;
    }
    // Closest-point bound: every peak at most its value at the piece's closest
    // point to the peak; the altitude at least the piece's lower end.
    if (w * horiz > 50.0) {
      double t_hi = 0.0;
      for (const planner::Peak& p : pb.peaks) {
        const double d2 = dist2_to_piece(p.x_m, p.y_m, a.x(), a.y(), ex, ey, iv.t0, iv.t1);
        t_hi += p.height_m * std::exp(-d2 / (p.spread_m * p.spread_m));
      }
      const double z_lo = std::min(a.z() + iv.t0 * dz, a.z() + iv.t1 * dz);
      if (z_lo - t_hi - need >= 0.0) {
        continue;
      }
    }
    if (iv.depth >= kMaxDepth || intervals >= kMaxIntervals) {
      return false;  // not provable: treated as blocked
    }
    const double tm = 0.5 * (iv.t0 + iv.t1);
    const double fm = f_at(tm);
    if (fm < 0.0) {
      return false;
    }
    stack[top++] = Iv{tm, iv.t1, fm, iv.f1, iv.depth + 1};
    stack[top++] = Iv{iv.t0, tm, iv.f0, fm, iv.depth + 1};
  }
  return true;
}

double sampled_min_clearance(const Problem& pb, const Vec3d& a, const Vec3d& b, double step_m) {
  const double len = (b - a).norm();
  const auto n = static_cast<std::size_t>(std::max(1.0, std::ceil(len / step_m)));
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / static_cast<double>(n);
    const Vec3d p = a + t * (b - a);
    best = std::min(best, p.z() - pb.terrain(p.x(), p.y()) - pb.clearance_m);
  }
  return best;
}

bool segment_outside_no_fly(const Problem& pb, const Vec3d& a, const Vec3d& b, double margin_m) {
  const double ex = b.x() - a.x();
  const double ey = b.y() - a.y();
  const double dz = b.z() - a.z();
  for (const planner::NoFlyZone& z : pb.zones) {
    const double r = z.radius_m + margin_m;
    const double top = z.top_m + margin_m;
    if (std::max(a.z(), b.z()) > top && std::min(a.z(), b.z()) > top) {
      continue;
    }
    const double ax = a.x() - z.x_m;
    const double ay = a.y() - z.y_m;
    const double qa = ex * ex + ey * ey;
    const double qb = 2.0 * (ax * ex + ay * ey);
    const double qc = ax * ax + ay * ay - r * r;
    double t_in = 0.0;
    double t_out = 1.0;
    if (qa == 0.0) {
      if (qc > 0.0) {
        continue;
      }
    } else {
      const double disc = qb * qb - 4.0 * qa * qc;
      if (disc < 0.0) {
        continue;
      }
      const double sq = std::sqrt(disc);
      t_in = std::max(0.0, (-qb - sq) / (2.0 * qa));
      t_out = std::min(1.0, (-qb + sq) / (2.0 * qa));
      if (t_in > t_out) {
        continue;
      }
    }
    if (std::min(a.z() + t_in * dz, a.z() + t_out * dz) <= top) {
      return false;
    }
  }
  return true;
}

bool segment_shape_ok(const Problem& pb, const Vec3d& a, const Vec3d& b, const Margins& m) {
  const double ex = b.x() - a.x();
  const double ey = b.y() - a.y();
  const double dz = b.z() - a.z();
  const double horiz = std::sqrt(ex * ex + ey * ey);
  const double len = std::sqrt(horiz * horiz + dz * dz);
  if (!(len >= pb.limits.min_segment_m + m.length_m)) {
    return false;
  }
  const double theta = pb.theta_span(a.z(), b.z()) - m.angle_rad;
  if (theta <= 0.0) {
    return dz == 0.0;
  }
  return std::fabs(dz) <= std::tan(theta) * horiz;
}

bool point_free(const Problem& pb, const Vec3d& p, double margin_m) {
  if (!pb.inside_box(p)) {
    return false;
  }
  if (p.z() < pb.terrain(p.x(), p.y()) + pb.clearance_m + margin_m) {
    return false;
  }
  for (const planner::NoFlyZone& z : pb.zones) {
    const double dx = p.x() - z.x_m;
    const double dy = p.y() - z.y_m;
    const double r = z.radius_m + margin_m;
    if (dx * dx + dy * dy <= r * r && p.z() <= z.top_m + margin_m) {
      return false;
    }
  }
  return true;
}

bool inside_box(const Problem& pb, const Vec3d& p, double margin_m) {
  return p.x() >= pb.box.x_min_m + margin_m && p.x() <= pb.box.x_max_m - margin_m &&
         p.y() >= pb.box.y_min_m + margin_m && p.y() <= pb.box.y_max_m - margin_m &&
         p.z() >= pb.box.z_min_m + margin_m && p.z() <= pb.box.z_max_m - margin_m;
}

namespace {
bool endpoint_in_box(const Problem& pb, const Vec3d& p, double margin_m) {
  const bool fixed = p == pb.start || p == pb.goal;
  return inside_box(pb, p, fixed ? 0.0 : margin_m);
}
}  // namespace

bool segment_ok(const Problem& pb, const Vec3d& a, const Vec3d& b, const Margins& m, GeoCounters& work) {
  return segment_shape_ok(pb, a, b, m) && endpoint_in_box(pb, a, m.box_m) && endpoint_in_box(pb, b, m.box_m) &&
         segment_outside_no_fly(pb, a, b, m.clearance_m) && segment_clear(pb, a, b, m.clearance_m, work);
}

bool turn_ok(const Problem& pb, const Polyline& route, std::size_t k, const Margins& m) {
  if (k + 1 >= route.size()) {
    return true;  // the goal has no turn
  }
  const double out = heading_of(route[k], route[k + 1]);
  double in = 0.0;
  if (k == 0) {
    if (!pb.has_start_heading) {
      return true;
    }
    in = pb.start_heading_rad;
  } else {
    in = heading_of(route[k - 1], route[k]);
  }
  return std::fabs(wrap_pi(out - in)) <= pb.beta_at(route[k].z()) - m.angle_rad;
}

double route_length(const Polyline& route) {
  double s = 0.0;
  for (std::size_t i = 1; i < route.size(); ++i) {
    s += (route[i] - route[i - 1]).norm();
  }
  return s;
}

bool route_ok(const Problem& pb, const Polyline& route, const Margins& m, GeoCounters& work) {
  if (route.size() < 2 || (route.front() - pb.start).norm() > 1e-6 || (route.back() - pb.goal).norm() > 1e-6) {
    return false;
  }
  for (std::size_t k = 0; k + 1 < route.size(); ++k) {
    if (!segment_ok(pb, route[k], route[k + 1], m, work) || !turn_ok(pb, route, k, m)) {
      return false;
    }
  }
  return route_length(route) <= pb.limits.range_m - m.length_m;
}

}  // namespace uavref
