// The engine-out glide planner (glide_planner.hpp has the model).
#include "glide/glide_planner.hpp"

#include <cmath>

#include "detmath/detmath.hpp"
#include "planner/det_math.hpp"

namespace glide {

namespace {

using detmath::finite;
using detmath::kPi;
constexpr double kTwoPi = 2.0 * kPi;

double sq(double v) noexcept { return v * v; }
double min2(double a, double b) noexcept { return a < b ? a : b; }
double max2(double a, double b) noexcept { return a > b ? a : b; }

struct V2 {
  double x = 0.0;
  double y = 0.0;
};
V2 operator+(V2 a, V2 b) noexcept { return {a.x + b.x, a.y + b.y}; }
V2 operator-(V2 a, V2 b) noexcept { return {a.x - b.x, a.y - b.y}; }
V2 operator*(V2 a, double s) noexcept { return {a.x * s, a.y * s}; }
double norm(V2 a) noexcept { return std::sqrt(a.x * a.x + a.y * a.y); }
double dot(V2 a, V2 b) noexcept { return a.x * b.x + a.y * b.y; }
double cross(V2 a, V2 b) noexcept { return a.x * b.y - a.y * b.x; }
// Unit vector of a track clockwise from north (x east, y north).
V2 course_vec(double course_rad) noexcept { return {planner::det::sin(course_rad), planner::det::cos(course_rad)}; }
V2 unit(V2 a) noexcept {
  const double n = norm(a);
  return n > 0.0 ? a * (1.0 / n) : V2{0.0, 1.0};
}
// Heading change between two unit vectors, 0..pi.
double turn_between(V2 a, V2 b) noexcept {
  const double c = cross(a, b);
  return det_atan2(c < 0.0 ? -c : c, dot(a, b));
}

// Ground speed along the unit track t in the state's wind; false when the
// crosswind reaches the airspeed or the aircraft would make under 1 m/s good.
bool ground_speed(const GlideModel& model, const GlideState& state, V2 t, double& gs) noexcept {
  const V2 w{state.wind_east_mps, state.wind_north_mps};
  const double across = cross(t, w);
  const double vh = model.horizontal_speed_mps;
  if (!(across * across < vh * vh)) {
    return false;
  }
  gs = dot(w, t) + std::sqrt(vh * vh - across * across);
  return gs > 1.0;
}
// Height lost per metre of ground along unit track t; false when not flyable.
bool height_per_metre(const GlideModel& model, const GlideState& state, const GlideConfig& cfg, V2 t,
                      double& h) noexcept {
  double gs = 0.0;
  if (!ground_speed(model, state, t, gs)) {
    return false;
  }
  h = model.sink_rate_mps / gs * cfg.height_loss_factor;
  return true;
}

// atan on [0, 1] by two half-angle reductions and the Taylor series.
double atan_unit(double x) noexcept {
  double t = x / (1.0 + std::sqrt(1.0 + x * x));
  t = t / (1.0 + std::sqrt(1.0 + t * t));  // |t| <= tan(pi / 16)
  const double t2 = t * t;
  double term = t;
  double sum = t;
  for (int k = 1; k <= 10; ++k) {  // fixed count: t^21 / 21 < 1e-17
    term *= -t2;
    sum += term / static_cast<double>(2 * k + 1);
  }
  return 4.0 * sum;
}

// Everything one planning call needs.
struct Ctx {
  const World& world;
  const GlideModel& model;
  const GlideState& state;
  const GlideConfig& cfg;
  double clearance_req_m;  // world clearance + margin (or less: required_clearance)
  std::uint32_t& terrain_evals;
  // The radius of turns over the ground: the still-air radius at the ground
  // speed a tailwind gives, ((v_h + |w|) / v_h)^2 larger, so that a turn the
  // route asks for can be flown on its downwind side at the bank limit.
  double r_ground;
  // The same for the turn from the present track as the aircraft flies it
  // while it is still faster than best glide (GlideModel::
  // first_turn_radius_m; r_ground otherwise): arc_clear checks that wider
  // arc too.
  double r_first;
  // The turn's extra loss per radian over the straight glide's (the bank's
  // added sink), for the turn from the present track.
  double turn_extra_per_rad;
  // arc_loss's tables: the loss after i x 15 deg of the turn from the
  // present track, right (arc_right) and left (fill_arc_tables).
  std::array<double, kArcTableSteps + 1U> arc_right{};
  std::array<double, kArcTableSteps + 1U> arc_left{};

  double terrain(double x, double y) const noexcept {
    ++terrain_evals;
    return world.terrain_m(x, y);
  }
  bool inside_xy(V2 p) const noexcept {
    const planner::Box& b = world.box();
    return p.x >= b.x_min_m && p.x <= b.x_max_m && p.y >= b.y_min_m && p.y <= b.y_max_m;
  }
  bool per_metre(V2 t, double& h) const noexcept { return height_per_metre(model, state, cfg, t, h); }
  double turn_loss(double angle_rad) const noexcept { return angle_rad * model.height_per_rad_m * cfg.height_loss_factor; }
  // A fly-by turn of `angle_rad` at a waypoint between legs losing hpm_in and
  // hpm_out per metre: the arc's loss, less what the legs it cuts short
  // (r tan(angle / 2) of each) would have lost.
  double flyby_loss(double angle_rad, double hpm_in, double hpm_out) const noexcept {
    const double half = 0.5 * angle_rad;
    const double cut = r_ground * planner::det::tan(half < 1.4 ? half : 1.4);
    const double l = turn_loss(angle_rad) - cut * (hpm_in + hpm_out);
    return l > 0.0 ? l : 0.0;
  }
};

// ---- the turn from the present track --------------------------------------------
// The aircraft turns on a circle of the turn radius (side +1 right, -1 left)
// until its track points at the target, then flies straight: exit point,
// direction and angle turned. Not possible when the target lies inside the
// circle.
struct Turn {
  bool ok = false;
  V2 centre{};
  V2 exit{};
  V2 dir{};
  double angle = 0.0;  // 0..2 pi, in the turn's direction
  int side = 1;
};

V2 right_of(V2 d) noexcept { return {d.y, -d.x}; }
V2 left_of(V2 d) noexcept { return {-d.y, d.x}; }

// Angle from a to b turning to the side (+1 clockwise), 0..2 pi.
double side_angle(V2 a, V2 b, int side) noexcept {
  double t = det_atan2(side > 0 ? cross(b, a) : cross(a, b), dot(a, b));
  return t < 0.0 ? t + kTwoPi : t;
}

Turn turn_towards(V2 p0, V2 d0, double r, int side, V2 target) noexcept {
  Turn t;
  t.side = side;
  t.centre = p0 + (side > 0 ? right_of(d0) : left_of(d0)) * r;
  const V2 dd = target - t.centre;
  const double l2 = dot(dd, dd);
  if (!(l2 > r * r * 1.0001)) {
    return t;  // inside the circle: cannot be pointed at from it
  }
  const double s = std::sqrt(l2 - r * r);
  // The exit direction d solves target - centre = s d - r (right or left of d).
  t.dir = side > 0 ? V2{(s * dd.x + r * dd.y) / l2, (-r * dd.x + s * dd.y) / l2}
                   : V2{(s * dd.x - r * dd.y) / l2, (r * dd.x + s * dd.y) / l2};
  t.exit = target - t.dir * s;
  t.angle = side_angle(d0, t.dir, side);
  t.ok = true;
  return t;
}

// The turn onto a given track (the footprint's rays): the shorter side.
Turn turn_onto(V2 p0, V2 d0, double r, V2 dir) noexcept {
  Turn t;
  const double a_right = side_angle(d0, dir, 1);
  const double a_left = side_angle(d0, dir, -1);
  t.side = a_right <= a_left ? 1 : -1;
  t.angle = t.side > 0 ? a_right : a_left;
  t.centre = p0 + (t.side > 0 ? right_of(d0) : left_of(d0)) * r;
  t.exit = t.centre - (t.side > 0 ? right_of(dir) : left_of(dir)) * r;
  t.dir = dir;
  t.ok = true;
  return t;
}

// Point of the turn's arc after `phi` radians of it.
V2 arc_point(const Turn& t, V2 p0, double phi) noexcept {
  const V2 v = p0 - t.centre;
  const double c = planner::det::cos(phi);
  const double s = planner::det::sin(phi);
  // Clockwise for the right side, counter-clockwise for the left.
  const double sg = t.side > 0 ? -1.0 : 1.0;
  return t.centre + V2{v.x * c - sg * v.y * s, sg * v.x * s + v.y * c};
}

// The turn from the present track is flown on the ground circle of radius
// r_ground: it loses the straight glide's loss along its arc at the ground
// speed of each track it passes, plus the bank's extra sink per radian.
// The tables hold that loss every 15 deg (the midpoint's track for each
// step; a track the wind forbids counts as 1 m/s over the ground):
// 2 x kArcTableSteps trigonometric evaluations per plan.
void fill_arc_tables(Ctx& c) noexcept {
  const double step = kTwoPi / static_cast<double>(kArcTableSteps);
  c.arc_right[0] = 0.0;
  c.arc_left[0] = 0.0;
  for (std::size_t i = 0; i < kArcTableSteps; ++i) {
    const double mid = step * (static_cast<double>(i) + 0.5);
    double h_r = 0.0;
    double h_l = 0.0;
    if (!c.per_metre(course_vec(c.state.track_rad + mid), h_r)) {
      h_r = c.model.sink_rate_mps * c.cfg.height_loss_factor;
    }
    if (!c.per_metre(course_vec(c.state.track_rad - mid), h_l)) {
      h_l = c.model.sink_rate_mps * c.cfg.height_loss_factor;
    }
    c.arc_right[i + 1U] = c.arc_right[i] + (h_r * c.r_ground + c.turn_extra_per_rad) * step;
    c.arc_left[i + 1U] = c.arc_left[i] + (h_l * c.r_ground + c.turn_extra_per_rad) * step;
  }
}

// Height lost over the first `phi` (0..2 pi) of the turn from the present
// track (side +1 right): the tables, interpolated. O(1).
double arc_loss(const Ctx& c, int side, double phi) noexcept {
  if (!(phi > 0.0)) {
    return 0.0;
  }
  const double step = kTwoPi / static_cast<double>(kArcTableSteps);
  const double x = min2(phi, kTwoPi) / step;
  auto i = static_cast<std::size_t>(x);
  i = i < kArcTableSteps ? i : kArcTableSteps - 1U;
  const double f = x - static_cast<double>(i);
  const std::array<double, kArcTableSteps + 1U>& t = side > 0 ? c.arc_right : c.arc_left;
  return t[i] + f * (t[i + 1U] - t[i]);
}

// One arc of the turn `t` (its centre moved to radius r along the same
// side) sampled every kLegCheckStepM with the height arc_loss gives at each
// angle: above the terrain + clearance, and inside the box when in_box.
bool arc_samples_clear(const Ctx& c, const Turn& t, V2 p0, double z0, double r, bool in_box = true) noexcept {
  const auto n = static_cast<std::size_t>(t.angle * r / kLegCheckStepM) + 1U;
  if (n > kMaxLegChecks) {
    return false;
  }
  Turn arc = t;
  arc.centre = p0 + (t.centre - p0) * (r / c.r_ground);
  for (std::size_t i = 1; i <= n; ++i) {
    const double phi = t.angle * static_cast<double>(i) / static_cast<double>(n);
    const V2 q = arc_point(arc, p0, phi);
    if ((in_box && !c.inside_xy(q)) || z0 - arc_loss(c, t.side, phi) < c.terrain(q.x, q.y) + c.clearance_req_m) {
      return false;
    }
  }
  return true;
}

// A site route's first turn keeps the clearance on the ground circle it is
// planned on, and, while the aircraft is faster than best glide, on the
// wider circle it flies until it has slowed (r_first): the route's heights
// stay those of the best-glide turn (the aircraft flies level while it
// bleeds the speed), but a turn whose wider arc meets the terrain is not
// taken. The wider arc is where the aircraft will be whatever is planned,
// so only its terrain counts (beyond the box edge too: the terrain model is
// defined there). (The footprint and the off-field choice keep the
// best-glide arc: with no site left, the wider check would only take
// directions away.)
bool arc_clear(const Ctx& c, const Turn& t, V2 p0, double z0) noexcept {
  return arc_samples_clear(c, t, p0, z0, c.r_ground) &&
         (!(c.r_first > c.r_ground) || arc_samples_clear(c, t, p0, z0, c.r_first, false));
}

// ---- footprint ------------------------------------------------------------------

void footprint(const Ctx& c, Footprint& out) noexcept {
  out = Footprint{};
  const V2 p0{c.state.position_m.x(), c.state.position_m.y()};
  const double z0 = c.state.position_m.z();
  const V2 d0 = course_vec(c.state.track_rad);
  for (std::size_t i = 0; i < kFootprintDirections; ++i) {
    const double course = kTwoPi * static_cast<double>(i) / static_cast<double>(kFootprintDirections);
    const V2 t = course_vec(course);
    double hpm = 0.0;
    if (!c.per_metre(t, hpm)) {
      continue;  // the wind does not allow this track: reach 0
    }
    const Turn turn = turn_onto(p0, d0, c.r_ground, t);
    // The best-glide arc only: the footprint is the reach of the glide the
    // route is planned with (the wider arc is a site route's check).
    if (!arc_samples_clear(c, turn, p0, z0, c.r_ground)) {
      continue;  // the turn onto this track already comes below the clearance
    }
    const double z_start = z0 - arc_loss(c, turn.side, turn.angle);
    const V2 q0 = turn.exit;
    const auto gap = [&](double s) {
      const V2 p = q0 + t * s;
      return z_start - s * hpm - c.terrain(p.x, p.y) - c.clearance_req_m;
    };
    if (!c.inside_xy(q0) || !(gap(0.0) >= 0.0)) {
      continue;
    }
    double good = 0.0;
    double bad = -1.0;
    bool clipped = false;
    for (std::size_t k = 1; k <= kMaxFootprintSteps; ++k) {
      const double s = kFootprintStepM * static_cast<double>(k);
      if (!c.inside_xy(q0 + t * s)) {
        // The box edge: the last step in, then the edge itself by bisection.
        double lo = good;
        double hi = s;
        for (std::size_t b = 0; b < kFootprintBisections; ++b) {
          const double mid = 0.5 * (lo + hi);
          (c.inside_xy(q0 + t * mid) && gap(mid) >= 0.0 ? lo : hi) = mid;
        }
        good = lo;
        clipped = true;
        break;
      }
      if (gap(s) < 0.0) {
        bad = s;
        break;
      }
      good = s;
    }
    if (bad > 0.0) {
      double lo = good;
      double hi = bad;
      for (std::size_t b = 0; b < kFootprintBisections; ++b) {
        const double mid = 0.5 * (lo + hi);
        (gap(mid) >= 0.0 ? lo : hi) = mid;
      }
      good = lo;
    }
    const V2 end = q0 + t * good;
    out.end_e_m[i] = end.x;
    out.end_n_m[i] = end.y;
    out.reach_m[i] = norm(end - p0);
    out.clipped[i] = clipped;
    out.max_reach_m = max2(out.max_reach_m, out.reach_m[i]);
  }
}

// ---- approach candidates ----------------------------------------------------------

struct Candidate {
  Target target{};
  bool feasible = false;
  double course_rad = 0.0;
  V2 touchdown{};
  V2 gate{};
  V2 fap{};  // F: where the orbit meets the final course
  V2 centre{};
  double radius = 0.0;
  double alpha_f = 0.0;
  double align = 0.0;  // F to G
  bool on_orbit = false;
  std::size_t ahead = 0;  // on the orbit: the vertex ahead (vertices counted back from F)
  bool on_downwind = false;
  double y_here = 0.0;    // on the downwind: how far behind F the aircraft is
  bool pattern = false;   // the path leaves the orbit at W for the downwind, base and final
  double y = 0.0;         // the downwind's length behind F
  double gate_height = 0.0;
  double margin = 0.0;  // at the fewest vertices the entry allows
  double distance = 0.0;
  std::size_t k = 0;  // vertices flown
  double predicted_gate = 0.0;
  bool burnable = false;  // what the most vertices leave the longest final can burn
  bool on_final = false;
  // On the final with height to burn: full loops (octagons of the orbit's
  // radius) tangent to the final at loop_t, flown before the gate.
  std::size_t loops = 0;
  std::int8_t loop_side = 1;
  V2 loop_t{};
  V2 loop_c{};
  double loop_a0 = 0.0;
};

V2 vertex(const Candidate& c, std::size_t j) noexcept {
  const double step = kTwoPi / static_cast<double>(kOrbitVertices);
  const double a = c.alpha_f + (c.target.side > 0 ? 1.0 : -1.0) * step * static_cast<double>(j);
  return c.centre + V2{planner::det::cos(a), planner::det::sin(a)} * c.radius;
}

// The shortest final alignment: room for the fly-by turn onto it.
double align_min(const Ctx& c, const Candidate& cand) noexcept {
  (void)c;
  return max2(cand.radius, 300.0);
}

// Places the approach for a final alignment length `align` (F to G):
// gate, F, the orbit's centre and F's angle on it.
void place(Candidate& cand, double final_length_m, double align) noexcept {
  const V2 u = course_vec(cand.course_rad);
  cand.gate = cand.touchdown - u * final_length_m;
  cand.align = align;
  cand.fap = cand.gate - u * align;
  if (cand.target.side > 0) {  // right-hand (clockwise): the centre to the right of the course
    cand.centre = cand.fap + V2{u.y, -u.x} * cand.radius;
  } else {
    cand.centre = cand.fap + V2{-u.y, u.x} * cand.radius;
  }
  const V2 rf = cand.fap - cand.centre;
  cand.alpha_f = det_atan2(rf.y, rf.x);
}

// On the final: the shortest leg onto the course line and along it to the gate.
constexpr double kFinalAlignMinM = 150.0;
// A route as built may arrive this much below the gate's height (the
// evaluation's estimate and the built route's turns differ a little); more,
// and it is not a site route.
constexpr double kGateLowToleranceM = 5.0;

// The pattern's vertex W: where the orbit meets the downwind (opposite F).
constexpr std::size_t kW = kOrbitVertices / 2;

// The turn from the present track onto one orbit vertex and what it loses.
struct Entry {
  bool ok = false;
  Turn tn{};
  double hpm = 0.0;           // the straight leg from the turn's exit to the vertex
  double loss = 0.0;          // the turn and that leg
  double turn_orbit = 0.0;    // the fly-by turn at the vertex onto the orbit's chord
  double flyby_orbit = 0.0;
  double turn_final = 0.0;    // ... or (at F, no orbit) onto the final
  double flyby_final = 0.0;
  bool tail_ok = false;       // at W (the pattern entered directly): the downwind, base and final
  double tail = 0.0;
};

// The orbit of one placement: its kOrbitVertices distinct vertices (vertex
// j and j + kOrbitVertices are the same point; vertex 0 is F), its chords
// (all of one length), the fly-by turns, the loss from vertex j to F for j
// up to kMaxOrbitWaypoints, and the entries onto each distinct vertex.
// O(kOrbitVertices) trigonometry and O(kMaxOrbitWaypoints) arithmetic.
struct Orbit {
  std::size_t count = 0;  // vertex counts 0..count-1 usable (inside the box, chords flyable)
  std::array<V2, kOrbitVertices> v{};
  std::array<V2, kOrbitVertices> chord{};  // leaving vertex r: towards r - 1 (r = 0: towards the last one)
  std::array<double, kOrbitVertices> chord_hpm{};
  std::array<double, kOrbitVertices> flyby{};  // at a vertex of residue r, not F: from the chord in onto chord[r]
  double chord_len = 0.0;
  V2 u{};            // the final course
  double h_f = 0.0;  // its loss per metre
  double flyby_f = 0.0;  // at F: from the orbit onto the final
  std::array<double, kMaxOrbitWaypoints + 1> to_f{};
  std::array<Entry, kOrbitVertices> entry{};
  bool tail_ok = false;  // the pattern from W arriving along the orbit
  double tail = 0.0;
  double per_y = 0.0;    // the pattern's loss per metre more downwind
};

// The pattern's points for a downwind of y metres behind F: D (the
// downwind's end) and B (the base's end, on the final course line).
void pattern_points(const Candidate& cand, double y, V2& w, V2& d, V2& b) noexcept {
  const V2 u = course_vec(cand.course_rad);
  const V2 n = cand.target.side > 0 ? V2{u.y, -u.x} : V2{-u.y, u.x};  // towards the orbit's centre
  w = cand.fap + n * (2.0 * cand.radius);
  d = w - u * y;
  b = cand.fap - u * y;
}

// Height lost from W (arriving along d_in, hpm_in) over the downwind of y,
// the base and the final to the gate; false when the wind forbids a leg.
bool pattern_loss(const Ctx& c, const Candidate& cand, V2 d_in, double hpm_in, double y, double& loss,
                  double& per_y) noexcept {
  const V2 u = course_vec(cand.course_rad);
  const V2 n = cand.target.side > 0 ? V2{u.y, -u.x} : V2{-u.y, u.x};
  const V2 dw = u * -1.0;
  const V2 base = n * -1.0;
  double h_dw = 0.0;
  double h_b = 0.0;
  double h_f = 0.0;
  if (!c.per_metre(dw, h_dw) || !c.per_metre(base, h_b) || !c.per_metre(u, h_f)) {
    return false;
  }
  loss = c.flyby_loss(turn_between(d_in, dw), hpm_in, h_dw) + y * h_dw + c.flyby_loss(turn_between(dw, base), h_dw, h_b) +
         2.0 * cand.radius * h_b + c.flyby_loss(turn_between(base, u), h_b, h_f) + (cand.align + y) * h_f;
  per_y = h_dw + h_f;
  return true;
}

void build_orbit(const Ctx& c, const Candidate& cand, Orbit& o) noexcept {
  o.count = 0;
  o.u = course_vec(cand.course_rad);
  if (!c.per_metre(o.u, o.h_f)) {
    return;
  }
  for (std::size_t r = 0; r < kOrbitVertices; ++r) {
    o.v[r] = vertex(cand, r);
  }
  o.chord_len = norm(o.v[0] - o.v[1]);
  bool all = true;
  for (std::size_t r = 0; r < kOrbitVertices; ++r) {
    o.chord[r] = unit(o.v[(r + kOrbitVertices - 1U) % kOrbitVertices] - o.v[r]);
    if (!c.inside_xy(o.v[r]) || !c.per_metre(o.chord[r], o.chord_hpm[r])) {
      all = false;
    }
  }
  for (std::size_t r = 0; r < kOrbitVertices; ++r) {
    const std::size_t in = (r + 1U) % kOrbitVertices;
    o.flyby[r] = c.flyby_loss(turn_between(o.chord[in], o.chord[r]), o.chord_hpm[in], o.chord_hpm[r]);
  }
  o.flyby_f = c.flyby_loss(turn_between(o.chord[1], o.u), o.chord_hpm[1], o.h_f);
  // Usable vertex counts: all of them, or those before the first vertex
  // (or chord) the box or the wind forbids.
  std::size_t usable = kMaxOrbitWaypoints + 1U;
  if (!all) {
    usable = 1;
    while (usable < kOrbitVertices && c.inside_xy(o.v[usable]) && c.per_metre(o.chord[usable], o.chord_hpm[usable])) {
      ++usable;
    }
  }
  o.to_f[0] = 0.0;
  for (std::size_t j = 1; j < usable; ++j) {
    const double turn_prev = j == 1U ? o.flyby_f : o.flyby[(j - 1U) % kOrbitVertices];
    o.to_f[j] = o.to_f[j - 1U] + o.chord_len * o.chord_hpm[j % kOrbitVertices] + turn_prev;
  }
  o.count = usable;
  o.tail_ok = usable > kW + 1U && pattern_loss(c, cand, o.chord[(kW + 1U) % kOrbitVertices],
                                               o.chord_hpm[(kW + 1U) % kOrbitVertices], cand.radius, o.tail, o.per_y);
  const V2 p0{c.state.position_m.x(), c.state.position_m.y()};
  const V2 d0 = course_vec(c.state.track_rad);
  for (std::size_t r = 0; r < kOrbitVertices && r < usable; ++r) {
    Entry& e = o.entry[r];
    e = Entry{};
    e.tn = turn_towards(p0, d0, c.r_ground, cand.target.turn, o.v[r]);
    if (!e.tn.ok || !c.per_metre(e.tn.dir, e.hpm)) {
      continue;
    }
    e.ok = true;
    e.loss = arc_loss(c, e.tn.side, e.tn.angle) + norm(o.v[r] - e.tn.exit) * e.hpm;
    e.turn_orbit = turn_between(e.tn.dir, o.chord[r]);
    e.flyby_orbit = c.flyby_loss(e.turn_orbit, e.hpm, o.chord_hpm[r]);
    if (r == 0U) {
      e.turn_final = turn_between(e.tn.dir, o.u);
      e.flyby_final = c.flyby_loss(e.turn_final, e.hpm, o.h_f);
    }
    if (r == kW && turn_between(e.tn.dir, o.u * -1.0) <= c.cfg.max_entry_turn_rad) {
      double per_y = 0.0;
      e.tail_ok = pattern_loss(c, cand, e.tn.dir, e.hpm, cand.radius, e.tail, per_y);
    }
  }
}

// The path entering the orbit at vertex k: the predicted height at the gate
// (with the pattern from W: its shortest downwind; per_y the loss per metre
// more of it); false when it cannot be flown (the entry the wind forbids, an
// entry turn beyond the limit, or not the vertex ahead while the aircraft is
// on the orbit). O(1) given the orbit.
bool path_height(const Ctx& c, const Candidate& cand, const Orbit& o, std::size_t k, bool pattern, double& z_gate,
                 double& per_y) noexcept {
  per_y = 0.0;
  if (k >= o.count || (pattern && k < kW)) {
    return false;
  }
  if (cand.on_orbit && k % kOrbitVertices != cand.ahead % kOrbitVertices) {
    return false;  // on the orbit: only the vertex ahead (and whole loops more)
  }
  const Entry& e = o.entry[k % kOrbitVertices];
  if (!e.ok) {
    return false;
  }
  double loss = 0.0;
  if (!pattern) {
    if (k == 0U) {
      if (e.turn_final > c.cfg.max_entry_turn_rad) {
        return false;
      }
      loss = e.loss + e.flyby_final + cand.align * o.h_f;
    } else {
      if (e.turn_orbit > c.cfg.max_entry_turn_rad) {
        return false;
      }
      loss = e.loss + e.flyby_orbit + o.to_f[k] + cand.align * o.h_f;
    }
  } else if (k == kW) {
    if (!e.tail_ok) {
      return false;
    }
    loss = e.loss + e.tail;
    per_y = o.per_y;
  } else {
    // Around the orbit to W (the fly-by at W is the turn onto the downwind), then the pattern.
    if (e.turn_orbit > c.cfg.max_entry_turn_rad || !o.tail_ok) {
      return false;
    }
    loss = e.loss + e.flyby_orbit + o.to_f[k] - o.to_f[kW] - o.flyby[kW % kOrbitVertices] + o.tail;
    per_y = o.per_y;
  }
  z_gate = c.state.position_m.z() - loss;
  return true;
}

// Whether the aircraft is on the orbit now (near the circle, flying along
// it) and the vertex ahead of it; or on the downwind (flying it).
void phase(const Ctx& c, Candidate& cand) noexcept {
  const V2 p0{c.state.position_m.x(), c.state.position_m.y()};
  const V2 d0 = course_vec(c.state.track_rad);
  const V2 u = course_vec(cand.course_rad);
  cand.on_orbit = false;
  cand.on_downwind = false;
  // The downwind: 2 r_c beside the final line on the orbit's side, behind
  // W, flying against the final course.
  const V2 rel_f = p0 - cand.fap;
  const double along = dot(rel_f, u);
  const double side = cand.target.side > 0 ? -cross(u, rel_f) : cross(u, rel_f);  // towards the orbit's centre
  if (along < 0.0 && side > 1.5 * cand.radius && side < 2.5 * cand.radius && turn_between(d0, u * -1.0) < 0.8) {
    cand.on_downwind = true;
    cand.y_here = -along;
    return;
  }
  const V2 rel = p0 - cand.centre;
  const double dist = norm(rel);
  if (!(dist > 0.5 * cand.radius && dist < 1.5 * cand.radius)) {
    return;
  }
  const V2 radial = unit(rel);
  const V2 tangent = cand.target.side > 0 ? right_of(radial) : left_of(radial);
  if (turn_between(d0, tangent) > 1.0) {
    return;
  }
  cand.on_orbit = true;
  // The angle still to travel along the orbit's direction from the aircraft
  // to F; the vertex ahead is the next one on that way (counted back from F).
  const double a_here = det_atan2(rel.y, rel.x);
  double travel = cand.target.side > 0 ? a_here - cand.alpha_f : cand.alpha_f - a_here;  // clockwise: angle decreases
  travel = travel < 0.0 ? travel + kTwoPi : travel;
  travel = travel >= kTwoPi ? travel - kTwoPi : travel;
  const double step = kTwoPi / static_cast<double>(kOrbitVertices);
  cand.ahead = static_cast<std::size_t>(travel / step);
}

// How far from p along unit d the box goes on (0 when p is outside).
double box_room(const Ctx& c, V2 p, V2 d) noexcept {
  if (!c.inside_xy(p)) {
    return 0.0;
  }
  const planner::Box& b = c.world.box();
  double room = 1e9;
  if (d.x > 1e-9) {
    room = min2(room, (b.x_max_m - p.x) / d.x);
  } else if (d.x < -1e-9) {
    room = min2(room, (b.x_min_m - p.x) / d.x);
  }
  if (d.y > 1e-9) {
    room = min2(room, (b.y_max_m - p.y) / d.y);
  } else if (d.y < -1e-9) {
    room = min2(room, (b.y_min_m - p.y) / d.y);
  }
  return room;
}

// The longest downwind the box leaves (behind F, D and B inside it).
double y_room(const Ctx& c, const Candidate& cand) noexcept {
  V2 w;
  V2 d;
  V2 b;
  pattern_points(cand, 0.0, w, d, b);
  const V2 back = course_vec(cand.course_rad) * -1.0;
  return min2(c.cfg.final_stretch_m, min2(box_room(c, w, back), box_room(c, cand.fap, back)) - 1.0);
}

// Chooses the path: the most orbit vertices that still reach the gate at
// its height, entering the pattern (from W: the downwind stretched to burn
// what is left) when it has a vertex to spare, else straight from the orbit
// to F. The margin is the spare height at the fewest vertices. False when
// nothing reaches the gate.
bool choose_path(const Ctx& c, Candidate& cand, const Orbit& o, double& first_margin) noexcept {
  bool have_min = false;
  bool found = false;
  const double y_max = y_room(c, cand);
  if (cand.on_downwind) {
    // Along the downwind to D, base, final: the downwind as long as the height allows.
    V2 w;
    V2 d;
    V2 b;
    const double y0 = cand.y_here + cand.radius;
    pattern_points(cand, y0, w, d, b);
    const V2 p0{c.state.position_m.x(), c.state.position_m.y()};
    const V2 d0 = course_vec(c.state.track_rad);
    const Turn tn = turn_towards(p0, d0, c.r_ground, cand.target.turn, d);
    const V2 u = course_vec(cand.course_rad);
    const V2 base = cand.target.side > 0 ? V2{-u.y, u.x} : V2{u.y, -u.x};  // from the downwind to the final line
    double h_e = 0.0;
    double h_b = 0.0;
    double h_f = 0.0;
    if (tn.ok && c.per_metre(tn.dir, h_e) && c.per_metre(base, h_b) && c.per_metre(u, h_f)) {
      const double loss = arc_loss(c, tn.side, tn.angle) + norm(d - tn.exit) * h_e + c.flyby_loss(turn_between(tn.dir, base), h_e, h_b) +
                          2.0 * cand.radius * h_b + c.flyby_loss(turn_between(base, u), h_b, h_f) +
                          (norm(cand.gate - cand.fap) + y0) * h_f;
      const double z_gate = c.state.position_m.z() - loss;
      first_margin = z_gate - cand.gate_height;
      if (first_margin >= 0.0) {
        cand.pattern = true;
        cand.k = 0;
        const double per_y = h_e + h_f;  // a longer downwind: more of it, and more final
        cand.y = min2(y0 + first_margin / per_y, max2(y0, y_max));
        cand.predicted_gate = z_gate - (cand.y - y0) * per_y;
        return true;
      }
    }
    return false;
  }
  for (std::size_t k = 0; k < o.count; ++k) {
    // The pattern when the orbit reaches W first, else straight to F.
    for (int pat = 1; pat >= 0; --pat) {
      double z_gate = 0.0;
      double per_y = 0.0;
      if (!path_height(c, cand, o, k, pat == 1, z_gate, per_y)) {
        continue;
      }
      const double margin = z_gate - cand.gate_height;
      if (!have_min) {
        have_min = true;
        first_margin = margin;
      }
      if (margin < 0.0) {
        continue;
      }
      found = true;
      cand.k = k;
      cand.pattern = pat == 1;
      cand.y = cand.radius;
      cand.predicted_gate = z_gate;
      if (cand.pattern && per_y > 0.0) {
        cand.y = min2(cand.radius + margin / per_y, max2(cand.radius, y_max));
        cand.predicted_gate = z_gate - (cand.y - cand.radius) * per_y;
      }
      break;
    }
    if (have_min && first_margin >= 0.0 && found && cand.predicted_gate - cand.gate_height < 0.0) {
      break;
    }
  }
  return found && have_min && first_margin >= 0.0;
}

// Geometry, gate height and path of one approach. O(kMaxOrbitWaypoints).
void evaluate(const Ctx& c, Candidate& cand) noexcept {
  cand.feasible = false;
  const planner::LandingSite& site = c.world.sites()[cand.target.site];
  const V2 p0{c.state.position_m.x(), c.state.position_m.y()};
  const double z0 = c.state.position_m.z();
  const V2 d0 = course_vec(c.state.track_rad);
  const V2 u = course_vec(cand.course_rad);
  cand.touchdown = V2{site.x_m, site.y_m};
  cand.radius = c.cfg.orbit_radius_factor * c.r_ground;
  place(cand, c.cfg.final_length_m, align_min(c, cand));
  cand.distance = norm(cand.touchdown - p0);
  if (!c.inside_xy(cand.gate) || !c.inside_xy(cand.fap)) {
    return;
  }
  double h_final = 0.0;
  if (!c.per_metre(u, h_final)) {
    return;  // the wind forbids this landing course
  }
  // The gate's height: what the final glide needs, unless the clearance
  // over the terrain there asks for more; by more than final_excess_m the
  // final is too steep to glide: not an approach.
  const double glide_gate = site.elevation_m + c.cfg.final_length_m * h_final + c.cfg.gate_margin_m;
  const double terrain_gate = c.terrain(cand.gate.x, cand.gate.y) + c.clearance_req_m;
  if (terrain_gate > glide_gate + c.cfg.final_excess_m) {
    return;
  }
  cand.gate_height = max2(glide_gate, terrain_gate);

  // On the final already (on the extended centreline, flying along it):
  // straight to the gate when that leaves no more than a little height in excess.
  const V2 rel = p0 - cand.gate;
  const double along = dot(rel, u);
  const double lateral = cross(u, rel);
  bool final_ok = false;
  double final_gate = 0.0;
  if (along <= 0.0 && along >= -(align_min(c, cand) + c.cfg.final_stretch_m + cand.radius) &&
      (lateral < 0.0 ? -lateral : lateral) < cand.radius && turn_between(d0, u) < 0.6) {
    double hpm = 0.0;
    const Turn tn = turn_towards(p0, d0, c.r_ground, cand.target.turn, cand.gate);
    if (tn.ok && c.per_metre(tn.dir, hpm)) {
      final_gate = z0 - arc_loss(c, tn.side, tn.angle) - norm(cand.gate - tn.exit) * hpm;
      final_ok = final_gate >= cand.gate_height;
    }
  }
  if (final_ok && final_gate - cand.gate_height <= c.cfg.final_excess_m) {
    cand.on_final = true;  // straight in: little to burn
  } else {
    phase(c, cand);
    Orbit o;
    build_orbit(c, cand, o);
    Candidate alt = cand;
    alt.feasible = choose_path(c, alt, o, alt.margin);
    if (alt.feasible || !final_ok) {
      cand = alt;  // a pattern that burns the excess (or, off the final, the only way)
    } else {
      cand.on_final = true;  // on the final and nothing else fits: straight in, high
    }
  }
  if (cand.on_final) {
    cand.k = 0;
    cand.pattern = false;
    cand.margin = final_gate - cand.gate_height;
    cand.predicted_gate = final_gate;
    cand.feasible = true;
  }
  cand.burnable = cand.feasible && cand.predicted_gate - cand.gate_height <= c.cfg.final_excess_m;
}

// The route of a candidate: waypoints with predicted heights, terrain and
// box checked leg by leg. False when a leg comes below the clearance.
// turn_failed: the first turn (from the present track) already fails; the
// variants (degrade) keep that turn (the same first point), so none is tried.
bool build_route(const Ctx& c, const Candidate& cand, GlideRoute& route, std::size_t& route_turn_exit,
                 bool& turn_failed) noexcept {
  turn_failed = false;
  route.count = 0;
  std::array<V2, kMaxWaypoints> pts{};
  std::array<double, kMaxWaypoints> z_at{};
  std::size_t n = 0;
  const V2 p0{c.state.position_m.x(), c.state.position_m.y()};
  const double z0 = c.state.position_m.z();
  const V2 d0 = course_vec(c.state.track_rad);
  V2 pw;
  V2 pd;
  V2 pb;
  pattern_points(cand, cand.y, pw, pd, pb);
  V2 first = cand.k > 0 ? vertex(cand, cand.k) : (cand.pattern ? pw : cand.fap);
  // On the final: onto the course line at a point of it (the loops' tangent
  // point, or the alignment point), so that the last leg is the landing course.
  const V2 u = course_vec(cand.course_rad);
  const double to_gate = dot(cand.gate - p0, u);
  bool align_final = cand.on_final && (cand.loops > 0U || to_gate > 2.0 * kFinalAlignMinM);
  const V2 align_pt = cand.loops > 0U ? cand.loop_t : cand.gate - u * (0.5 * to_gate);
  if (cand.on_final) {
    first = align_final ? align_pt : cand.gate;
  } else if (cand.on_downwind) {
    first = pd;
  }
  Turn tn = turn_towards(p0, d0, c.r_ground, cand.target.turn, first);
  if (align_final && cand.loops == 0U && (!tn.ok || tn.angle > 0.5 * kPi)) {
    // The alignment point is too close abeam to turn onto (it would cost a
    // loop the approach did not plan): straight to the gate.
    align_final = false;
    first = cand.gate;
    tn = turn_towards(p0, d0, c.r_ground, cand.target.turn, first);
  }
  if (!tn.ok || !arc_clear(c, tn, p0, z0)) {
    turn_failed = true;
    return false;
  }
  // The turn as waypoints every 45 deg of it, then its exit.
  pts[n] = p0;
  z_at[n++] = z0;
  constexpr double kArcStep = kPi / 4.0;
  for (std::size_t j = 1; j < kMaxArcWaypoints && static_cast<double>(j) * kArcStep < tn.angle - 0.05; ++j) {
    const double phi = static_cast<double>(j) * kArcStep;
    pts[n] = arc_point(tn, p0, phi);
    z_at[n++] = z0 - arc_loss(c, tn.side, phi);
  }
  if (tn.angle > 0.05) {
    pts[n] = tn.exit;
    z_at[n++] = z0 - arc_loss(c, tn.side, tn.angle);
  }
  const std::size_t straight_from = n - 1U;  // legs from here on are straight (turns at their waypoints)
  route_turn_exit = straight_from;
  if (cand.on_final) {
    if (align_final && cand.loops == 0U) {
      pts[n++] = align_pt;
    }
  } else if (cand.on_downwind) {
    pts[n++] = pd;
    pts[n++] = pb;
  } else {
    const std::size_t last = cand.pattern ? kW : 1U;
    for (std::size_t j = cand.k; j >= last && j >= 1U && n + 4 < kMaxWaypoints; --j) {
      pts[n++] = vertex(cand, j % kOrbitVertices);
    }
    if (cand.pattern) {
      pts[n++] = pd;
      pts[n++] = pb;
    } else {
      pts[n++] = cand.fap;
    }
  }
  if (cand.loops > 0U) {
    // T on the course line, around the loop back to T (vertex j at loop_a0 +
    // side x 45 deg x j, flown from j = 7 down to 1, as the orbits), once per loop.
    pts[n++] = cand.loop_t;
    const double step = kTwoPi / static_cast<double>(kOrbitVertices);
    for (std::size_t l = 0; l < cand.loops && n + kOrbitVertices + 1U < kMaxWaypoints; ++l) {
      for (std::size_t j = kOrbitVertices - 1U; j >= 1U; --j) {
        const double a = cand.loop_a0 + (cand.loop_side > 0 ? 1.0 : -1.0) * step * static_cast<double>(j);
        pts[n++] = cand.loop_c + V2{planner::det::cos(a), planner::det::sin(a)} * cand.radius;
      }
      pts[n++] = cand.loop_t;
    }
  }
  pts[n++] = cand.gate;
  for (std::size_t i = 0; i <= straight_from; ++i) {
    route.points[i] = planner::Vec3(pts[i].x, pts[i].y, z_at[i]);
  }
  route.cost_m = tn.angle * c.r_ground;
  double z = z_at[straight_from];
  V2 dir = tn.dir;
  double prev_hpm = 0.0;
  for (std::size_t i = straight_from; i + 1 < n; ++i) {
    const V2 a = pts[i];
    const V2 b = pts[i + 1];
    const V2 ab = b - a;
    const double len = norm(ab);
    if (len < 1.0) {
      route.points[i + 1] = planner::Vec3(b.x, b.y, z);
      continue;
    }
    const V2 t = unit(ab);
    double hpm = 0.0;
    if (!c.per_metre(t, hpm) || !c.inside_xy(b)) {
      return false;
    }
    if (i > straight_from) {
      z -= c.flyby_loss(turn_between(dir, t), prev_hpm, hpm);
    }
    prev_hpm = hpm;
    dir = t;
    const auto samples = static_cast<std::size_t>(len / kLegCheckStepM) + 1U;
    if (samples > kMaxLegChecks) {
      return false;
    }
    for (std::size_t s = 0; s <= samples; ++s) {
      const double f = static_cast<double>(s) / static_cast<double>(samples);
      const V2 p = a + ab * f;
      if (z - f * len * hpm < c.terrain(p.x, p.y) + c.clearance_req_m) {
        return false;
      }
    }
    z -= len * hpm;
    route.cost_m += len;
    route.points[i + 1] = planner::Vec3(b.x, b.y, z);
  }
  route.count = n;
  return true;
}

// The next variant of a candidate whose route failed its check: less
// height burnt (the downwind halved towards its shortest, then one orbit
// loop less). False when there is none.
bool degrade(Candidate& cand) noexcept {
  if (cand.on_final || cand.on_downwind) {
    return false;
  }
  if (cand.pattern && cand.y > cand.radius + 200.0) {
    cand.y = cand.radius + 0.4 * (cand.y - cand.radius);
    return true;
  }
  if (cand.pattern && cand.y > cand.radius) {
    cand.y = cand.radius;
    return true;
  }
  const std::size_t floor_k = cand.pattern ? kW : 0U;
  if (cand.k >= floor_k + kOrbitVertices) {
    cand.k -= kOrbitVertices;
    return true;
  }
  return false;
}

// More height than final_excess_m to spare at the gate (an orbit or pattern
// that could not burn it, a replan late in the approach): full loops
// tangent to the final course line before the gate, as many as keep
// the gate at its height (at most kMaxFinalLoops, either side; each try a
// route check). The best route found replaces out.route; w.loops says how
// many it flies.
void burn_excess(const Ctx& c, Candidate& w, GlideWorkspace& ws, GlidePlan& out) noexcept {
  // The last leg's start: the aircraft on the final, else the route's point before the gate.
  const V2 p0 = w.on_final ? V2{c.state.position_m.x(), c.state.position_m.y()}
                           : V2{out.route.points[out.route.count - 2U].x(), out.route.points[out.route.count - 2U].y()};
  const V2 u = course_vec(w.course_rad);
  const double to_gate = dot(w.gate - p0, u);
  if (!(to_gate >= 2.0 * kFinalAlignMinM)) {
    return;  // too close to the gate for a loop
  }
  // T on the course line (not on the aircraft's track: the last leg T -> G is the landing course).
  const V2 t = w.gate - u * (to_gate - (0.5 * to_gate < 600.0 ? 0.5 * to_gate : 600.0));
  double best_excess = out.route.points[out.route.count - 1U].z() - w.gate_height;
  Candidate best = w;
  for (const std::int8_t side : {std::int8_t{1}, std::int8_t{-1}}) {
    for (std::size_t n = 1; n <= kMaxFinalLoops && out.candidates_checked < kMaxRouteChecks + 2U * kMaxFinalLoops;
         ++n) {
      Candidate trial = w;
      trial.loops = n;
      trial.loop_side = side;
      trial.loop_t = t;
      trial.loop_c = t + (side > 0 ? right_of(u) : left_of(u)) * w.radius;
      const V2 rt = t - trial.loop_c;
      trial.loop_a0 = det_atan2(rt.y, rt.x);
      ++out.candidates_checked;
      bool turn_failed = false;
      std::size_t exit_index = 0;
      if (!build_route(c, trial, ws.trial, exit_index, turn_failed)) {
        break;  // the loop meets the terrain or the box: no more of them on this side
      }
      const double excess = ws.trial.points[ws.trial.count - 1U].z() - w.gate_height;
      if (excess < 0.0) {
        break;
      }
      if (excess < best_excess) {
        best_excess = excess;
        best = trial;
        out.route = ws.trial;
        out.turn_exit_index = exit_index;
      }
      if (excess <= c.cfg.final_excess_m) {
        break;
      }
    }
  }
  w = best;
}

void sort_approaches(GlideWorkspace& ws, const GlideConfig& cfg, const Target* prefer) noexcept {
  const auto bucket = [&](const Approach& a) { return std::floor(a.margin_m / cfg.margin_bucket_m); };
  const auto is_pref = [&](const Approach& a) {
    return prefer != nullptr && prefer->valid && a.target.site == prefer->site &&
           a.target.direction == prefer->direction && a.target.side == prefer->side;  // the turn side: chosen afresh
  };
  const auto better = [&](const Approach& a, const Approach& b) {
    if (is_pref(a) != is_pref(b)) {
      return is_pref(a);
    }
    if (a.burnable != b.burnable) {
      return a.burnable;
    }
    if (bucket(a) != bucket(b)) {
      return bucket(a) > bucket(b);
    }
    if (a.distance_m != b.distance_m) {
      return a.distance_m < b.distance_m;
    }
    return a.margin_m > b.margin_m;
  };
  // Insertion sort (stable: equal approaches keep their order), n <= kMaxCandidates.
  for (std::size_t i = 1; i < ws.count; ++i) {
    const Approach x = ws.approaches[i];
    std::size_t j = i;
    for (; j > 0 && better(x, ws.approaches[j - 1U]); --j) {
      ws.approaches[j] = ws.approaches[j - 1U];
    }
    ws.approaches[j] = x;
  }
}

// Off-field: the lowest, flattest point within the footprint.
void off_field(const Ctx& c, GlidePlan& out) noexcept {
  const V2 p0{c.state.position_m.x(), c.state.position_m.y()};
  const double z0 = c.state.position_m.z();
  const V2 d0 = course_vec(c.state.track_rad);
  constexpr std::array<double, kOffFieldFractions> kFractions{0.4, 0.7, 0.95};
  double best_score = 0.0;
  bool have = false;
  V2 best = p0 + d0 * 500.0;  // nothing in reach: straight ahead
  for (std::size_t i = 0; i < kFootprintDirections; ++i) {
    const double reach = out.footprint.reach_m[i];
    if (reach < 200.0) {
      continue;
    }
    const double course = kTwoPi * static_cast<double>(i) / static_cast<double>(kFootprintDirections);
    const V2 t = course_vec(course);
    for (const double f : kFractions) {
      const V2 q = p0 + t * (f * reach);
      // Terrain height and slope (analytic gradient of the Gaussian peaks).
      double h = 0.0;
      double gx = 0.0;
      double gy = 0.0;
      const auto peaks = c.world.peaks();
      for (std::size_t k = 0; k < peaks.size(); ++k) {
        const double dx = q.x - peaks[k].x_m;
        const double dy = q.y - peaks[k].y_m;
        const double e = peaks[k].height_m * planner::det::exp(-(dx * dx + dy * dy) * c.world.inv_spread2(k));
        h += e;
        gx -= 2.0 * dx * c.world.inv_spread2(k) * e;
        gy -= 2.0 * dy * c.world.inv_spread2(k) * e;
      }
      ++c.terrain_evals;
      const double score = h + c.cfg.offfield_slope_weight_m * std::sqrt(gx * gx + gy * gy);
      if (!have || score < best_score) {
        have = true;
        best_score = score;
        best = q;
      }
    }
  }
  // The route: straight to the point, heights as predicted (the footprint's
  // ray keeps the clearance up to its reach).
  const V2 to = best - p0;
  const V2 t = unit(to);
  double hpm = 0.0;
  if (!c.per_metre(t, hpm)) {
    hpm = c.model.sink_rate_mps / c.model.horizontal_speed_mps * c.cfg.height_loss_factor;
  }
  const Turn tn = turn_onto(p0, d0, c.r_ground, t);
  const double z = z0 - arc_loss(c, tn.side, tn.angle) - norm(best - tn.exit) * hpm;
  const planner::Box& b = c.world.box();
  const double bx = min2(b.x_max_m, max2(b.x_min_m, best.x));
  const double by = min2(b.y_max_m, max2(b.y_min_m, best.y));
  out.offfield_m = planner::Vec3(bx, by, max2(z, b.z_min_m));
  out.route.count = 2;
  out.route.points[0] = c.state.position_m;
  out.route.points[1] = out.offfield_m;
  out.route.cost_m = norm(V2{bx, by} - p0);
}

// The ground radius of a turn of still-air radius radius_m flown at the
// horizontal airspeed speed_mps: on its downwind side the ground speed is
// (speed + |w|), the radius ((speed + |w|) / speed)^2 larger.
double ground_radius(const GlideState& st, double radius_m, double speed_mps) noexcept {
  const double w = std::sqrt(st.wind_east_mps * st.wind_east_mps + st.wind_north_mps * st.wind_north_mps);
  const double f = (speed_mps + w) / speed_mps;
  return radius_m * f * f;
}

double ground_radius(const GlideModel& m, const GlideState& st) noexcept {
  return ground_radius(st, m.turn_radius_m, m.horizontal_speed_mps);
}

// The first turn as flown while faster than best glide: the radius grows
// with the square of the speed, so that speed is v_h sqrt(first / turn).
double first_ground_radius(const GlideModel& m, const GlideState& st) noexcept {
  if (!(m.first_turn_radius_m > m.turn_radius_m)) {
    return ground_radius(m, st);
  }
  const double speed = m.horizontal_speed_mps * std::sqrt(m.first_turn_radius_m / m.turn_radius_m);
  return ground_radius(st, m.first_turn_radius_m, speed);
}

double turn_extra(const GlideModel& m, const GlideConfig& cfg) noexcept {
  const double extra = m.height_per_rad_m - m.turn_radius_m * m.sink_rate_mps / m.horizontal_speed_mps;
  return (extra > 0.0 ? extra : 0.0) * cfg.height_loss_factor;
}

// The clearance the glide keeps: the world's plus the margin; when the
// aircraft is already lower than that above the terrain (an engine failure
// low over rising ground), the height it has now less kLowStartSlackM, so
// that the footprint holds the directions in which it does not get lower
// still (the slack covers what the 50 m sampling of the checks can miss
// over these smooth terrains: about 1.5 m).
double required_clearance(const World& world, const GlideState& st, const GlideConfig& cfg,
                          std::uint32_t& terrain_evals) noexcept {
  const double req = world.clearance_m() + cfg.clearance_margin_m;
  ++terrain_evals;
  const double agl = st.position_m.z() - world.terrain_m(st.position_m.x(), st.position_m.y());
  if (agl >= req + kLowStartSlackM) {
    return req;
  }
  return agl > kLowStartSlackM ? agl - kLowStartSlackM : 0.0;
}

}  // namespace

double det_atan2(double y, double x) noexcept {
  if (!(finite(x) && finite(y))) {
    return x != x || y != y ? x + y : 0.0;  // NaN stays NaN
  }
  if (x == 0.0 && y == 0.0) {
    return 0.0;
  }
  const double ax = x < 0.0 ? -x : x;
  const double ay = y < 0.0 ? -y : y;
  double a = ay <= ax ? atan_unit(ay / ax) : 0.5 * kPi - atan_unit(ax / ay);
  if (x < 0.0) {
    a = kPi - a;
  }
  return y < 0.0 ? -a : a;
}

bool valid(const GlideConfig& c) noexcept {
  return finite(c.clearance_margin_m) && c.clearance_margin_m >= 0.0 && finite(c.site_min_margin_m) &&
         c.site_min_margin_m >= 0.0 && c.site_min_margin_m <= c.clearance_margin_m && finite(c.final_length_m) &&
         c.final_length_m > 0.0 && finite(c.gate_margin_m) && c.gate_margin_m >= 0.0 &&
         finite(c.height_loss_factor) && c.height_loss_factor >= 1.0 && c.height_loss_factor <= 2.0 &&
         finite(c.orbit_radius_factor) && c.orbit_radius_factor >= 1.2 && c.orbit_radius_factor <= 10.0 &&
         finite(c.max_entry_turn_rad) && c.max_entry_turn_rad > 0.0 && c.max_entry_turn_rad <= kPi &&
         finite(c.margin_bucket_m) && c.margin_bucket_m > 0.0 && finite(c.final_stretch_m) &&
         c.final_stretch_m >= 0.0 && finite(c.final_excess_m) && c.final_excess_m >= 0.0 &&
         finite(c.offfield_slope_weight_m) &&
         c.offfield_slope_weight_m >= 0.0;
}

bool valid(const GlideModel& m) noexcept {
  return finite(m.horizontal_speed_mps) && m.horizontal_speed_mps > 1.0 && finite(m.sink_rate_mps) &&
         m.sink_rate_mps > 0.0 && finite(m.turn_radius_m) && m.turn_radius_m > 0.0 && m.turn_radius_m < 1e5 &&
         finite(m.height_per_rad_m) && m.height_per_rad_m >= 0.0 &&
         (m.first_turn_radius_m == 0.0 ||
          (finite(m.first_turn_radius_m) && m.first_turn_radius_m >= m.turn_radius_m && m.first_turn_radius_m < 1e5));
}

const char* to_string(GlideStatus s) noexcept {
  switch (s) {
    case GlideStatus::kSiteRoute: return "site_route";
    case GlideStatus::kNoReachableSite: return "no_reachable_site";
    case GlideStatus::kInvalidInput: return "invalid_input";
    case GlideStatus::kInvalidModel: return "invalid_model";
  }
  return "unknown";
}

double remaining_gate_height(const GlideModel& model, const GlideState& state, const GlideConfig& cfg,
                             const GlideRoute& route, std::size_t leg) noexcept {
  if (route.count < 2U || !valid(model)) {
    return state.position_m.z();
  }
  const std::size_t best_k = leg + 1U < route.count ? leg : route.count - 2U;
  const V2 q{state.position_m.x(), state.position_m.y()};
  const double r_g = ground_radius(model, state);
  double z = state.position_m.z();
  V2 dir = course_vec(state.track_rad);
  double prev_h = 0.0;
  V2 from = q;
  for (std::size_t k = best_k; k + 1 < route.count; ++k) {
    const V2 b{route.points[k + 1].x(), route.points[k + 1].y()};
    const V2 seg = b - from;
    const double len = norm(seg);
    if (len < 1.0) {
      from = b;
      continue;
    }
    const V2 t = unit(seg);
    double h = 0.0;
    if (!height_per_metre(model, state, cfg, t, h)) {
      return -1e9;  // the wind does not allow it
    }
    const double ang = turn_between(dir, t);
    const double half = 0.5 * ang;
    const double cut = k == best_k ? 0.0 : r_g * planner::det::tan(half < 1.4 ? half : 1.4);
    const double turn = ang * model.height_per_rad_m * cfg.height_loss_factor - cut * (prev_h + h);
    z -= (turn > 0.0 ? turn : 0.0) + len * h;
    dir = t;
    prev_h = h;
    from = b;
  }
  return z;
}

bool leg_loss_m(const GlideModel& model, const GlideState& state, const GlideConfig& cfg, double ax, double ay,
                double bx, double by, double& loss_m) noexcept {
  const V2 ab{bx - ax, by - ay};
  double gs = 0.0;
  if (!ground_speed(model, state, unit(ab), gs)) {
    return false;
  }
  loss_m = norm(ab) * model.sink_rate_mps / gs * cfg.height_loss_factor;
  return true;
}

void compute_footprint(const World& world, const GlideModel& model, const GlideState& state, const GlideConfig& cfg,
                       Footprint& out, std::uint32_t& terrain_evals) noexcept {
  const double req = required_clearance(world, state, cfg, terrain_evals);
  Ctx c{world, model, state, cfg, req, terrain_evals, ground_radius(model, state),
        first_ground_radius(model, state), turn_extra(model, cfg)};
  fill_arc_tables(c);
  footprint(c, out);
}

GlideStatus plan_glide(const World& world, const GlideModel& model, const GlideState& state, const GlideConfig& cfg,
                       const Target* prefer, GlideWorkspace& ws, GlidePlan& out) noexcept {
  out = GlidePlan{};
  ws.count = 0;
  const planner::Vec3& p = state.position_m;
  const planner::Box& box = world.box();
  if (!valid(cfg) || !(finite(p.x()) && finite(p.y()) && finite(p.z()) && finite(state.track_rad) &&
                       finite(state.wind_east_mps) && finite(state.wind_north_mps)) ||
      p.x() < box.x_min_m || p.x() > box.x_max_m || p.y() < box.y_min_m || p.y() > box.y_max_m) {
    out.status = GlideStatus::kInvalidInput;
    return out.status;
  }
  if (!valid(model)) {
    out.status = GlideStatus::kInvalidModel;
    return out.status;
  }
  out.clearance_kept_m = required_clearance(world, state, cfg, out.terrain_evals);
  Ctx c{world, model, state, cfg, out.clearance_kept_m, out.terrain_evals, ground_radius(model, state),
        first_ground_radius(model, state), turn_extra(model, cfg)};
  fill_arc_tables(c);
  footprint(c, out.footprint);

  ws.count = 0;
  // Too low for a site route (the kept clearance leaves the tracking no
  // room), or not allowed: the off-field choice.
  const bool sites_allowed =
      cfg.site_routes && out.clearance_kept_m >= world.clearance_m() + cfg.site_min_margin_m;
  const auto sites = world.sites();
  const double wind2 = sq(state.wind_east_mps) + sq(state.wind_north_mps);
  for (std::size_t s = 0; sites_allowed && s < sites.size() && s < planner::kMaxLandingSites; ++s) {
    // A runway: its two directions. A field: into the wind (straight in
    // when calm), 45 and 90 deg either side of that; its courses stay those
    // of the first plan that chose it.
    constexpr std::array<double, kFieldCourses> kFieldOffset{0.0, 0.25 * kPi, -0.25 * kPi, 0.5 * kPi, -0.5 * kPi};
    double field_base = 0.0;
    if (prefer != nullptr && prefer->valid && prefer->site == s) {
      field_base = prefer->course_rad - kFieldOffset[prefer->direction < kFieldCourses ? prefer->direction : 0U];
    } else if (wind2 > 1.0) {
      field_base = det_atan2(-state.wind_east_mps, -state.wind_north_mps);
    } else {
      field_base = det_atan2(sites[s].x_m - p.x(), sites[s].y_m - p.y());
    }
    for (std::uint8_t dir = 0; dir < kFieldCourses; ++dir) {
      double course = 0.0;
      if (sites[s].has_heading) {
        if (dir >= 2U) {
          continue;
        }
        course = sites[s].heading_rad + (dir == 1 ? kPi : 0.0);
      } else {
        course = field_base + kFieldOffset[dir];
      }
      for (const std::int8_t side : {std::int8_t{1}, std::int8_t{-1}}) {
        for (const std::int8_t turn : {std::int8_t{1}, std::int8_t{-1}}) {
          if (ws.count >= kMaxCandidates) {
            break;
          }
          Candidate cand;
          cand.target = Target{true, s, dir, side, turn, course};
          cand.course_rad = course;
          evaluate(c, cand);
          ++out.candidates;
          if (cand.feasible) {
            ws.approaches[ws.count++] = Approach{cand.target, cand.margin, cand.distance, cand.burnable};
          }
        }
      }
    }
  }
  sort_approaches(ws, cfg, prefer);
  for (std::size_t i = 0; i < ws.count && out.candidates_checked < kMaxRouteChecks; ++i) {
    // The approach again (evaluate is deterministic), then its route and,
    // when that meets the terrain or the box, its variants.
    Candidate w;
    w.target = ws.approaches[i].target;
    w.course_rad = w.target.course_rad;
    evaluate(c, w);
    bool ok = false;
    for (std::size_t v = 0; v < kRouteVariants && out.candidates_checked < kMaxRouteChecks; ++v) {
      if (v > 0 && !degrade(w)) {
        break;
      }
      ++out.candidates_checked;
      bool turn_failed = false;
      ok = build_route(c, w, out.route, out.turn_exit_index, turn_failed);
      if (ok || turn_failed) {
        break;
      }
    }
    if (ok && out.route.points[out.route.count - 1U].z() < w.gate_height - kGateLowToleranceM) {
      ok = false;  // the route as built (its turns) arrives below the gate: not a site route
    }
    if (ok && out.route.points[out.route.count - 1U].z() - w.gate_height > cfg.final_excess_m) {
      burn_excess(c, w, ws, out);
    }
    if (ok) {
      out.status = GlideStatus::kSiteRoute;
      out.target = w.target;
      double fc = w.course_rad;
      fc = fc >= kTwoPi ? fc - kTwoPi : (fc < 0.0 ? fc + kTwoPi : fc);
      out.final_course_rad = fc;
      out.orbit_vertices = w.k + w.loops * kOrbitVertices;
      out.margin_m = w.margin;
      out.gate_height_m = w.gate_height;
      out.predicted_gate_height_m = out.route.points[out.route.count - 1U].z();
      out.excess_m = out.predicted_gate_height_m - w.gate_height;
      out.on_final = w.on_final;
      // The gate travels at the height required there: the autopilot's target.
      out.route.points[out.route.count - 1U].z() = w.gate_height;
      out.gate_m = planner::Vec3(w.gate.x, w.gate.y, w.gate_height);
      out.touchdown_m = planner::Vec3(w.touchdown.x, w.touchdown.y, sites[w.target.site].elevation_m);
      out.distance_m = w.distance;
      return out.status;
    }
  }
  out.status = GlideStatus::kNoReachableSite;
  off_field(c, out);
  return out.status;
}

}  // namespace glide
