#include "reference/lower_bound.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <queue>
#include <vector>

#include "reference/geometry.hpp"

namespace uavref {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A segment or arc is only ruled out when it enters a disk by more than this
// (so rounding can only make the bound weaker, never invalid).
constexpr double kBlockTolM = 1e-6;

struct Disk {
  double x, y, r;
};

struct P2 {
  double x, y;
};

double dist2_point_segment(double px, double py, const P2& a, const P2& b) {
  const double ex = b.x - a.x;
  const double ey = b.y - a.y;
  const double e2 = ex * ex + ey * ey;
  double t = e2 > 0.0 ? ((px - a.x) * ex + (py - a.y) * ey) / e2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double dx = a.x + t * ex - px;
  const double dy = a.y + t * ey - py;
  return dx * dx + dy * dy;
}

bool in_box(const planner::Box& b, const P2& p) {
  return p.x >= b.x_min_m && p.x <= b.x_max_m && p.y >= b.y_min_m && p.y <= b.y_max_m;
}

// Shortest horizontal path from s to g inside the box that enters no open
// disk: the visibility graph of tangent segments and boundary arcs, which
// contains every shortest path among disks in a convex region (straight
// pieces tangent to the disks and arcs on their boundaries; the box walls are
// convex from inside, so a shortest path never bends at them).
double shortest_path_around_disks(const std::vector<Disk>& disks, const planner::Box& box, const P2& s,
                                  const P2& g) {
  struct TPoint {
    P2 p;
    std::size_t disk;  // SIZE_MAX for s and g
    double angle;
  };
  std::vector<TPoint> pts;
  pts.push_back({s, SIZE_MAX, 0.0});
  pts.push_back({g, SIZE_MAX, 0.0});
  struct Edge {
    std::size_t to;
    double w;
  };
  std::vector<std::vector<Edge>> adj(2);

  auto blocked = [&](const P2& a, const P2& b, std::size_t skip1, std::size_t skip2) {
    for (std::size_t k = 0; k < disks.size(); ++k) {
      if (k == skip1 || k == skip2) {
        continue;
      }
      const double rr = disks[k].r - kBlockTolM;
      if (rr > 0.0 && dist2_point_segment(disks[k].x, disks[k].y, a, b) < rr * rr) {
        return true;
      }
    }
    return false;
  };
  auto add_point = [&](const P2& p, std::size_t disk) {
    pts.push_back({p, disk, std::atan2(p.y - disks[disk].y, p.x - disks[disk].x)});
    adj.emplace_back();
    return pts.size() - 1;
  };
  auto add_edge = [&](std::size_t a, std::size_t b, double w) {
    adj[a].push_back({b, w});
    adj[b].push_back({a, w});
  };
  auto on_circle = [&](std::size_t i, double ang) {
    return P2{disks[i].x + disks[i].r * std::cos(ang), disks[i].y + disks[i].r * std::sin(ang)};
  };

  // s -> g directly.
  if (!blocked(s, g, SIZE_MAX, SIZE_MAX)) {
    return std::hypot(g.x - s.x, g.y - s.y);
  }
  // Endpoint tangents.
  for (std::size_t e = 0; e < 2; ++e) {
    const P2 p = pts[e].p;
    for (std::size_t i = 0; i < disks.size(); ++i) {
      const double dx = p.x - disks[i].x;
      const double dy = p.y - disks[i].y;
      const double d = std::hypot(dx, dy);
      if (!(d > disks[i].r)) {
        continue;
      }
      const double phi = std::atan2(dy, dx);
      const double alpha = std::acos(disks[i].r / d);
      for (double sg : {-1.0, 1.0}) {
        const P2 t = on_circle(i, phi + sg * alpha);
        if (!in_box(box, t) || blocked(p, t, i, SIZE_MAX)) {
          continue;
        }
        const std::size_t id = add_point(t, i);
        add_edge(e, id, std::hypot(t.x - p.x, t.y - p.y));
      }
    }
  }
  // Bitangents.
  for (std::size_t i = 0; i < disks.size(); ++i) {
    for (std::size_t j = i + 1; j < disks.size(); ++j) {
      const double dx = disks[j].x - disks[i].x;
      const double dy = disks[j].y - disks[i].y;
      const double dd = std::hypot(dx, dy);
      const double phi = std::atan2(dy, dx);
      const double r1 = disks[i].r;
      const double r2 = disks[j].r;
      auto try_pair = [&](double a1, double a2) {
        const P2 t1 = on_circle(i, a1);
        const P2 t2 = on_circle(j, a2);
        if (!in_box(box, t1) || !in_box(box, t2) || blocked(t1, t2, i, j)) {
          return;
        }
        const std::size_t id1 = add_point(t1, i);
        const std::size_t id2 = add_point(t2, j);
        add_edge(id1, id2, std::hypot(t2.x - t1.x, t2.y - t1.y));
      };
      if (dd > std::fabs(r1 - r2)) {  // outer tangents
        const double gam = std::acos(std::clamp((r1 - r2) / dd, -1.0, 1.0));
        try_pair(phi + gam, phi + gam);
        try_pair(phi - gam, phi - gam);
      }
      if (dd > r1 + r2) {  // inner tangents
        const double gam = std::acos(std::clamp((r1 + r2) / dd, -1.0, 1.0));
        try_pair(phi + gam, phi + gam + std::numbers::pi);
        try_pair(phi - gam, phi - gam + std::numbers::pi);
      }
    }
  }
  // Arcs between angularly consecutive tangent points of each disk. An arc is
  // dropped only when a point of it is certainly infeasible (outside the box or
  // inside another disk).
  std::vector<std::vector<std::size_t>> on_disk(disks.size());
  for (std::size_t k = 2; k < pts.size(); ++k) {
    on_disk[pts[k].disk].push_back(k);
  }
  for (std::size_t i = 0; i < disks.size(); ++i) {
    std::vector<std::size_t>& v = on_disk[i];
    if (v.size() < 2) {
      continue;
    }
    std::sort(v.begin(), v.end(), [&](std::size_t a, std::size_t b) {
      return pts[a].angle != pts[b].angle ? pts[a].angle < pts[b].angle : a < b;
    });
    for (std::size_t k = 0; k < v.size(); ++k) {
      const std::size_t a = v[k];
      const std::size_t b = v[(k + 1) % v.size()];
      double span = pts[b].angle - pts[a].angle;
      if (k + 1 == v.size()) {
        span += 2.0 * std::numbers::pi;
      }
      if (span < 0.0) {
        continue;
      }
      bool ok = true;
      const int samples = 2 + static_cast<int>(std::ceil(span * disks[i].r / 25.0));
      for (int q = 1; q < samples && ok; ++q) {
        const P2 p = on_circle(i, pts[a].angle + span * q / samples);
        if (!in_box(box, p)) {
          ok = false;
          break;
        }
        for (std::size_t m = 0; m < disks.size() && ok; ++m) {
          const double rr = disks[m].r - kBlockTolM;
          if (m != i && rr > 0.0 && std::hypot(p.x - disks[m].x, p.y - disks[m].y) < rr) {
            ok = false;
          }
        }
      }
      if (ok) {
        add_edge(a, b, span * disks[i].r);
      }
    }
  }
  // Dijkstra (ties by index; deterministic).
  std::vector<double> dist(pts.size(), kInf);
  using QE = std::pair<double, std::size_t>;
  std::priority_queue<QE, std::vector<QE>, std::greater<>> q;
  dist[0] = 0.0;
  q.push({0.0, 0});
  while (!q.empty()) {
    const auto [d, u] = q.top();
    q.pop();
    if (d > dist[u]) {
      continue;
    }
    if (u == 1) {
      return d;
    }
    for (const Edge& e : adj[u]) {
      if (d + e.w < dist[e.to]) {
        dist[e.to] = d + e.w;
        q.push({dist[e.to], e.to});
      }
    }
  }
  return kInf;
}

// Lower bound of the terrain over the closed disk (q, rho): each peak at the
// disk's farthest point from it.
double terrain_floor_over_disk(const Problem& pb, double qx, double qy, double rho) {
  double z = 0.0;
  for (const planner::Peak& p : pb.peaks) {
    const double d = std::hypot(qx - p.x_m, qy - p.y_m) + rho;
    z += p.height_m * std::exp(-(d * d) / (p.spread_m * p.spread_m));
  }
  return z;
}

// Disks certified to lie where the floor (terrain + clearance, or a no-fly
// zone's top) exceeds `level` (or where no altitude in the box is allowed).
std::vector<Disk> forbidden_disks(const Problem& pb, double level, const LowerBoundParams& lp) {
  std::vector<Disk> out;
  for (const planner::NoFlyZone& z : pb.zones) {
    if (z.top_m > level || z.top_m >= pb.box.z_max_m) {
      out.push_back({z.x_m, z.y_m, z.radius_m});
    }
  }
  const double need = level - pb.clearance_m;  // terrain above this is forbidden
  if (!pb.peaks.empty()) {
    // Candidate centres: the peaks and a grid over the box.
    std::vector<P2> centres;
    for (const planner::Peak& p : pb.peaks) {
      centres.push_back({p.x_m, p.y_m});
    }
    const double step = lp.disk_grid_m;
    const auto nx = static_cast<int>(std::floor((pb.box.x_max_m - pb.box.x_min_m) / step));
    const auto ny = static_cast<int>(std::floor((pb.box.y_max_m - pb.box.y_min_m) / step));
    for (int iy = 0; iy < ny; ++iy) {
      for (int ix = 0; ix < nx; ++ix) {
        centres.push_back({pb.box.x_min_m + (ix + 0.5) * step, pb.box.y_min_m + (iy + 0.5) * step});
      }
    }
    std::vector<Disk> cands;
    for (const P2& c : centres) {
      if (!(terrain_floor_over_disk(pb, c.x, c.y, 0.0) > need)) {
        continue;
      }
      // Largest certified radius by bisection (the floor bound decreases in rho).
      double lo = 0.0;
      double hi = 1.0;
      while (terrain_floor_over_disk(pb, c.x, c.y, hi) > need && hi < 1e6) {
        lo = hi;
        hi *= 2.0;
      }
      for (int it = 0; it < 40; ++it) {
        const double mid = 0.5 * (lo + hi);
        if (terrain_floor_over_disk(pb, c.x, c.y, mid) > need) {
          lo = mid;
        } else {
          hi = mid;
        }
      }
      if (lo > 1.0) {
        cands.push_back({c.x, c.y, lo});
      }
    }
    std::stable_sort(cands.begin(), cands.end(), [](const Disk& a, const Disk& b) { return a.r > b.r; });
    std::vector<Disk> kept;
    for (const Disk& d : cands) {
      if (kept.size() >= lp.max_disks) {
        break;
      }
      bool sticks_out = true;
      for (const Disk& k : kept) {
        if (std::hypot(d.x - k.x, d.y - k.y) + d.r <= k.r + 0.25 * d.r) {
          sticks_out = false;
          break;
        }
      }
      if (sticks_out) {
        kept.push_back(d);
      }
    }
    out.insert(out.end(), kept.begin(), kept.end());
  }
  return out;
}

// Length of the shortest path of curvature radius >= R from the origin, heading
// +x, to the point (gx, gy) with any final heading: the least of the LS, RS,
// LR and RL paths (the shortest such path is of type CS or CC).
double dubins_to_point(double gx, double gy, double R) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  auto mod2pi = [&](double a) {
    a = std::fmod(a, kTwoPi);
    return a < 0.0 ? a + kTwoPi : a;
  };
  double best = kInf;
  for (double side : {1.0, -1.0}) {  // +1: first turn left; -1: mirrored (right)
    const double y = side * gy;
    const double x = gx;
    // C S: counter-clockwise on the circle centred (0, R), then the tangent.
    const double vx = x;
    const double vy = y - R;
    const double dc = std::hypot(vx, vy);
    if (dc >= R) {
      const double phi_t = std::atan2(vy, vx) - std::acos(std::clamp(R / dc, -1.0, 1.0));
      const double arc = mod2pi(phi_t + 0.5 * std::numbers::pi);
      best = std::min(best, R * arc + std::sqrt(std::max(0.0, dc * dc - R * R)));
    }
    // C C: counter-clockwise on circle 1, then clockwise on a circle of radius
    // R centred 2R from circle 1's centre and R from the goal.
    const double c1x = 0.0;
    const double c1y = R;
    const double dg = std::hypot(x - c1x, y - c1y);
    if (dg >= R && dg <= 3.0 * R && dg > 0.0) {
      // Intersections of |c - c1| = 2R and |c - g| = R.
      const double a = (4.0 * R * R - R * R + dg * dg) / (2.0 * dg);
      const double hh = std::sqrt(std::max(0.0, 4.0 * R * R - a * a));
      const double ux = (x - c1x) / dg;
      const double uy = (y - c1y) / dg;
      for (double sg : {1.0, -1.0}) {
        const double c2x = c1x + a * ux - sg * hh * uy;
        const double c2y = c1y + a * uy + sg * hh * ux;
        const double phi_t1 = std::atan2(c2y - c1y, c2x - c1x);  // switch point seen from circle 1
        const double a1 = mod2pi(phi_t1 + 0.5 * std::numbers::pi);
        const double phi_t2 = phi_t1 + std::numbers::pi;  // the same point seen from circle 2
        const double phi_g2 = std::atan2(y - c2y, x - c2x);
        const double a2 = mod2pi(phi_t2 - phi_g2);
        best = std::min(best, R * (a1 + a2));
      }
    }
  }
  return best;
}

}  // namespace

double turn_bound_horizontal(const Problem& pb) {
  const double dh = std::hypot(pb.goal.x() - pb.start.x(), pb.goal.y() - pb.start.y());
  if (!pb.has_start_heading) {
    return dh;
  }
  double beta = pb.limits.beta_max_rad;
  if (pb.limits.band_count > 0) {
    beta = 0.0;
    for (std::size_t i = 0; i < pb.limits.band_count; ++i) {
      beta = std::max(beta, pb.limits.bands[i].beta_max_rad);
    }
  }
  const double leg = pb.limits.min_segment_m * std::cos(pb.theta_loosest());
  if (!(beta < 0.999 * std::numbers::pi) || !(leg > 0.0)) {
    return dh;
  }
  const double R = leg / (2.0 * std::tan(0.5 * beta));
  // Start half a leg behind the start along the heading (see the header).
  const double c = std::cos(pb.start_heading_rad);
  const double sn = std::sin(pb.start_heading_rad);
  const double ox = pb.start.x() - 0.5 * leg * c;
  const double oy = pb.start.y() - 0.5 * leg * sn;
  const double gx = pb.goal.x() - ox;
  const double gy = pb.goal.y() - oy;
  // Goal in the frame of that point and heading.
  const double lx = c * gx + sn * gy;
  const double ly = -sn * gx + c * gy;
  return std::max(dh, dubins_to_point(lx, ly, R) - 0.5 * leg);
}

LowerBound lower_bound(const Problem& pb, const LowerBoundParams& lp) {
  LowerBound lb;
  const double d3 = (pb.goal - pb.start).norm();
  lb.climb_m = std::max(d3, pb.vertical_cost(pb.start.z(), pb.goal.z()));
  lb.value_m = lb.climb_m;
  lb.method = "climb";

  // Start-heading trap: with a start heading every first segment has a
  // heading within beta of it and a horizontal length of at least
  // l_min cos(theta_max); if every such segment leaves the box, no route exists.
  if (pb.has_start_heading) {
    const double beta = pb.beta_at(pb.start.z());
    const double need_h = pb.limits.min_segment_m * std::cos(pb.theta_loosest());
    auto exit_distance = [&](double psi) {
      const double cx = std::cos(psi);
      const double cy = std::sin(psi);
      double t = kInf;
      if (cx > 0.0) {
        t = std::min(t, (pb.box.x_max_m - pb.start.x()) / cx);
      } else if (cx < 0.0) {
        t = std::min(t, (pb.box.x_min_m - pb.start.x()) / cx);
      }
      if (cy > 0.0) {
        t = std::min(t, (pb.box.y_max_m - pb.start.y()) / cy);
      } else if (cy < 0.0) {
        t = std::min(t, (pb.box.y_min_m - pb.start.y()) / cy);
      }
      return t;
    };
    // The exit distance over a heading interval is largest at the interval's
    // ends or at a heading towards a corner.
    std::vector<double> psis{pb.start_heading_rad - beta, pb.start_heading_rad + beta, pb.start_heading_rad};
    const double corners[4][2] = {{pb.box.x_min_m, pb.box.y_min_m},
                                  {pb.box.x_min_m, pb.box.y_max_m},
                                  {pb.box.x_max_m, pb.box.y_min_m},
                                  {pb.box.x_max_m, pb.box.y_max_m}};
    for (const auto& c : corners) {
      const double a = std::atan2(c[1] - pb.start.y(), c[0] - pb.start.x());
      if (std::fabs(wrap_pi(a - pb.start_heading_rad)) <= beta) {
        psis.push_back(a);
      }
    }
    double best_exit = 0.0;
    for (double a : psis) {
      best_exit = std::max(best_exit, exit_distance(a));
    }
    if (best_exit < need_h * (1.0 - 1e-9)) {
      lb.value_m = kInf;
      lb.infeasible = true;
      lb.method = "infeasible: every first segment the start heading allows leaves the box";
      return lb;
    }
  }
  {
    const double h = turn_bound_horizontal(pb);
    const double dz = pb.goal.z() - pb.start.z();
    lb.turn_m = std::max(std::sqrt(h * h + dz * dz), pb.vertical_cost(pb.start.z(), pb.goal.z()));
    if (lb.turn_m > lb.value_m) {
      lb.value_m = lb.turn_m;
      lb.method = "turn";
    }
  }
  if (!lp.relaxation) {
    return lb;
  }

  const P2 s{pb.start.x(), pb.start.y()};
  const P2 g{pb.goal.x(), pb.goal.y()};
  const double zs = pb.start.z();
  const double zg = pb.goal.z();
  const double zmax = pb.box.z_max_m;
  const double m0 = std::max(zs, zg);
  const double dh = std::hypot(g.x - s.x, g.y - s.y);

  // Classes: 0 = highest floor <= M_0 = max(z_s, z_g); then intervals
  // (a, b] of the highest floor. A class's bound uses H(b) (the region is
  // largest at its top) and the vertical travel to above a and back.
  auto class0_bound = [&](double h) {
    return std::max(std::sqrt(h * h + (zg - zs) * (zg - zs)), pb.vertical_cost(zs, zg));
  };
  auto interval_bound = [&](double a, double h) {
    const double v = (a - zs) + (a - zg);
    return std::max(std::sqrt(h * h + v * v), pb.vertical_cost(zs, a) + pb.vertical_cost(zg, a));
  };
  std::size_t max_disks = 0;
  std::size_t h_evals = 0;
  auto horizontal = [&](double level) {
    const std::vector<Disk> disks = forbidden_disks(pb, level, lp);
    max_disks = std::max(max_disks, disks.size());
    ++h_evals;
    return shortest_path_around_disks(disks, pb.box, s, g);
  };
  // The top class first: no horizontal path there means no route at all.
  const double h_top = horizontal(zmax);
  if (h_top == kInf) {
    lb.value_m = kInf;
    lb.relaxed_m = kInf;
    lb.infeasible = true;
    lb.method = "infeasible: no horizontal path even over the highest terrain the box allows";
    lb.levels = h_evals;
    lb.disks = max_disks;
    return lb;
  }
  const double h0 = horizontal(m0);
  double relaxed = h0 < kInf ? class0_bound(h0) : kInf;
  // Best-first over the intervals: the key is a lower bound of the class's
  // bound (with the straight distance until H(b) is known). The interval
  // popped with its exact bound is the smallest class; it is split (each half
  // can only have a larger bound) until it is narrow or the budget is spent.
  struct Iv {
    double key;
    double a, b;
    bool exact;
  };
  auto later = [](const Iv& x, const Iv& y) { return x.key != y.key ? x.key > y.key : x.a > y.a; };
  std::priority_queue<Iv, std::vector<Iv>, decltype(later)> open(later);
  const auto n_levels = static_cast<int>(std::ceil((zmax - m0) / lp.level_step_m));
  for (int i = 0; i < n_levels; ++i) {
    const double a = m0 + i * lp.level_step_m;
    const double b = std::min(zmax, a + lp.level_step_m);
    if (b > a) {
      open.push({interval_bound(a, dh), a, b, false});
    }
  }
  while (!open.empty()) {
    Iv iv = open.top();
    open.pop();
    if (iv.key >= relaxed) {
      break;  // every remaining class is at least the class-0 bound
    }
    if (!iv.exact) {
      const double h = iv.b == zmax ? h_top : horizontal(iv.b);
      iv.key = h < kInf ? interval_bound(iv.a, h) : kInf;
      iv.exact = true;
      if (iv.key < kInf) {
        open.push(iv);
      }
      continue;
    }
    if (iv.b - iv.a <= lp.min_level_width_m || h_evals >= lp.max_level_evals) {
      relaxed = std::min(relaxed, iv.key);
      break;
    }
    const double mid = 0.5 * (iv.a + iv.b);
    open.push({interval_bound(iv.a, dh), iv.a, mid, false});
    open.push({interval_bound(mid, dh), mid, iv.b, false});
  }
  lb.levels = h_evals;
  lb.disks = max_disks;
  lb.relaxed_m = relaxed;
  if (relaxed > lb.value_m) {
    lb.value_m = relaxed;
    lb.method = "relaxation";
  }
  return lb;
}

}  // namespace uavref
