#pragma once
// The engine-out glide planner (issue 11). Flight code: allocation-free,
// every loop bounded by glide/config.hpp, deterministic (IEEE operations,
// sqrt and the planner's own exp/sin/cos: the same bits on every target).
//
// Model (all heights lost are multiplied by GlideConfig::height_loss_factor):
//  - straight flight along a ground track t (unit vector) in the wind w loses
//    sink / gs per metre of ground, gs = w.t + sqrt(v_h^2 - (w x t)^2) the
//    ground speed at the best-glide horizontal airspeed v_h (a track the wind
//    does not allow, gs <= 1 m/s or |w x t| >= v_h, is not flown);
//  - a heading change of d radians loses d * height_per_rad (the gliding
//    turn at the bank limit; glide_performance.hpp); the first turn, from
//    the present track, is flown on the turn circle (right or left: both are
//    candidates), its arc checked against the terrain and sent as waypoints
//    every 45 deg; while the aircraft is still faster than best glide
//    (GlideModel::first_turn_radius_m) the wider arc it flies until it has
//    slowed is checked too, with the same heights; later turns are fly-by
//    turns at waypoints; the wind's drift in a turn is left to the replans;
//  - the route keeps world.clearance_m() + clearance_margin_m above the
//    terrain on every leg until the approach gate (sampled every 50 m); an
//    aircraft already lower than that (an engine failure low over rising
//    ground) keeps the height it has above the terrain less kLowStartSlackM (5 m)
//    (GlidePlan::clearance_kept_m), so the footprint and the routes are
//    those that do not take it lower still; a site route needs at least
//    world.clearance_m() + site_min_margin_m of it (else kNoReachableSite).
//
// The footprint: along every one of kFootprintDirections ground tracks from
// the aircraft (after the turn onto it), how far the glide keeps the
// clearance (or reaches the box edge): marched in 100 m steps, the contact
// bisected to < 1 m.
//
// Sites: every landing site, for a runway both landing directions, for a
// field the direction into the wind (straight in when calm). The approach
// gate G lies final_length_m before the touchdown point on the landing
// course; its height is the site's elevation + what the final glide needs
// in this wind + gate_margin_m (at least the clearance over the terrain at
// G). The route: the aircraft P0 -> (k vertices of an octagonal orbit of
// radius orbit_radius_factor x the turn radius, tangent to the final course
// at F, on either side) -> F -> G, with k chosen as large as the height
// allows (the orbit burns the height the aircraft has in excess, so it
// reaches G at its height, not above); the entry into the orbit turns by at
// most max_entry_turn_rad. A site's margin is the predicted height at G
// above the required one with the fewest orbit vertices its entry allows.
// Choice: an approach that can burn its excess height (the most vertices
// and the longest final leave at most final_stretch_m of final to spare)
// first, then the largest margin (in margin_bucket_m steps), then the
// shortest distance; a target given in `prefer` is kept while it still has a
// margin >= 0 (no flip-flop between replans). The chosen route's legs are
// checked against the terrain; the first candidate that passes wins.
// With more than final_excess_m to spare at the gate (the orbit or pattern
// could not burn it, or a replan late in the approach): up to
// kMaxFinalLoops full loops tangent to the final course line before the
// gate, as many as keep the gate at its height. On the final the route
// joins the course line at a point on it (not where the aircraft's track
// meets it), so the last leg is the landing course.
// Nothing reachable: status kNoReachableSite and the off-field choice: the
// lowest, flattest point (terrain height + offfield_slope_weight_m x slope)
// at 40 / 70 / 95 % of the reach along the footprint's directions, flown
// straight (the footprint's rays keep the clearance up to their reach).
//
// Cost (bounded, no heap): the footprint kFootprintDirections x (reach /
// 100 m + 7) terrain evaluations (<= 36 x 607); per candidate O(kMaxOrbit-
// Waypoints) arithmetic; per terrain-checked candidate one evaluation per
// 50 m of route (<= kMaxLegChecks per leg); kMaxCandidates candidates at
// most. Terrain evaluations are counted in GlidePlan::terrain_evals
// (docs/timing.md has the counted worst case).
#include <array>
#include <cstddef>
#include <cstdint>

#include "glide/config.hpp"
#include "planner/vec3.hpp"

namespace glide {

// What the aircraft can do gliding now (perf_model::GlidePerformance).
struct GlideModel {
  double horizontal_speed_mps = 0.0;  // v_bg cos(gamma)
  double sink_rate_mps = 0.0;         // straight glide
  double turn_radius_m = 0.0;         // at the glide bank limit
  double height_per_rad_m = 0.0;      // height lost per radian of heading change
  // The radius (still air) of the turn from the present track as the
  // aircraft flies it while it is faster than best glide (it has not yet
  // bled off a cruise speed): >= turn_radius_m; 0 = turn_radius_m. That
  // wider arc must keep the clearance too; the route and its heights are
  // planned at turn_radius_m.
  double first_turn_radius_m = 0.0;
};

struct GlideState {
  planner::Vec3 position_m{};
  double track_rad = 0.0;  // ground track, clockwise from north
  double wind_east_mps = 0.0;  // the air mass's velocity over the ground
  double wind_north_mps = 0.0;
};

struct GlideConfig {
  double clearance_margin_m = 20.0;   // kept above world.clearance_m() until the gate
  // A site route keeps at least world.clearance_m() + this (planned) until
  // the gate: an aircraft so low that it cannot (a low start, see above)
  // has no site route, since the tracking of the glide (roll-in, the turn
  // flown at the bank limit, drift) could take it below the clearance.
  double site_min_margin_m = 5.0;
  bool site_routes = true;            // false: no site route (the engine-out unit: the glide has been below the clearance)
  double final_length_m = 1000.0;     // gate to touchdown, on the landing course
  double gate_margin_m = 30.0;        // gate height above what the final glide needs
  double height_loss_factor = 1.05;   // every predicted height loss x this
  double orbit_radius_factor = 1.25;  // orbit radius / turn radius
  double max_entry_turn_rad = 2.0943951023931953;  // 120 deg: the turn into the orbit or onto final
  double margin_bucket_m = 50.0;      // site choice: the margin in these steps, then the distance
  double final_stretch_m = 2500.0;    // the final alignment may grow by this to burn what the orbit leaves
  double final_excess_m = 40.0;       // on the final: straight in when no more height than this is spare
  double offfield_slope_weight_m = 300.0;
};
[[nodiscard]] bool valid(const GlideConfig& c) noexcept;
[[nodiscard]] bool valid(const GlideModel& m) noexcept;

enum class GlideStatus : std::uint8_t {
  kSiteRoute = 0,    // a route to a site's approach gate
  kNoReachableSite,  // no site reachable with the clearance: the off-field route
  kInvalidInput,     // state not finite or outside the box, bad configuration
  kInvalidModel,     // glide model not finite or not positive
};
[[nodiscard]] const char* to_string(GlideStatus s) noexcept;

// The approach the route flies: site, landing direction, orbit side.
struct Target {
  bool valid = false;
  std::size_t site = 0;
  std::uint8_t direction = 0;  // runway: 0 its heading, 1 the reciprocal; field: into the wind, +45, -45, +90, -90 deg
  std::int8_t side = 1;        // +1 right-hand orbit, -1 left-hand
  std::int8_t turn = 1;        // the first turn, from the present track: +1 right, -1 left
  double course_rad = 0.0;     // the landing course (a field keeps its first one)
};

// One approach the planner evaluated (GlideWorkspace): the sort keys.
struct Approach {
  Target target{};
  double margin_m = 0.0;    // at the fewest orbit vertices the entry allows
  double distance_m = 0.0;  // aircraft to touchdown
  bool burnable = false;    // the path chosen leaves at most final_excess_m at the gate
};

// The planner's scratch memory (static in the caller: kMaxCandidates
// approaches do not belong on a flight stack).
struct GlideWorkspace {
  std::array<Approach, kMaxCandidates> approaches{};
  GlideRoute trial{};  // a route with loops on the final, while it is checked
  std::size_t count = 0;  // feasible approaches of the last plan, ranked
};

struct Footprint {
  // Direction i: ground track i x 360 / N deg from north, reached by the
  // shorter turn from the present track (its arc counted and checked).
  std::array<double, kFootprintDirections> reach_m{};  // horizontal, aircraft to the end point
  std::array<double, kFootprintDirections> end_e_m{};  // where the glide meets the clearance (or the box)
  std::array<double, kFootprintDirections> end_n_m{};
  std::array<bool, kFootprintDirections> clipped{};    // the box edge, not the terrain, ended the ray
  double max_reach_m = 0.0;
};

struct GlidePlan {
  GlideStatus status = GlideStatus::kInvalidInput;
  GlideRoute route{};  // waypoints with their predicted heights; the last one is the gate (or the off-field point)
  Footprint footprint{};
  Target target{};
  double final_course_rad = 0.0;   // landing course, clockwise from north
  std::size_t orbit_vertices = 0;  // k
  std::size_t turn_exit_index = 0; // route index where the first turn ends (straight legs from there)
  double excess_m = 0.0;           // predicted height at the gate above the required one
  bool on_final = false;           // the aircraft is on the final: the route goes straight to the gate
  double margin_m = 0.0;           // the site's margin (see above)
  double gate_height_m = 0.0;      // required at the gate
  double predicted_gate_height_m = 0.0;  // with the orbit vertices flown
  planner::Vec3 gate_m{};          // the gate (x, y, required height)
  planner::Vec3 touchdown_m{};     // the site's touchdown point
  double distance_m = 0.0;         // horizontal, aircraft to touchdown
  planner::Vec3 offfield_m{};      // kNoReachableSite: the point flown to
  std::uint32_t candidates = 0;    // approaches evaluated
  std::uint32_t candidates_checked = 0;  // routes checked against the terrain (variants and final loops included; <= kMaxRouteChecks + 2 kMaxFinalLoops)
  std::uint32_t terrain_evals = 0;
  double clearance_kept_m = 0.0;   // above the terrain until the gate (see the model above)
};

// The footprint alone (see above). O(kFootprintDirections x reach / 100 m).
void compute_footprint(const World& world, const GlideModel& model, const GlideState& state, const GlideConfig& cfg,
                       Footprint& out, std::uint32_t& terrain_evals) noexcept;

// Plans the glide from `state`. `prefer` (may be null) names the target of
// the route in force. Writes every field of `out`; returns out.status.
GlideStatus plan_glide(const World& world, const GlideModel& model, const GlideState& state, const GlideConfig& cfg,
                       const Target* prefer, GlideWorkspace& ws, GlidePlan& out) noexcept;

// Height lost flying straight from a to b (horizontal) in the state's wind;
// false when the wind does not allow that track. Exposed for tests.
[[nodiscard]] bool leg_loss_m(const GlideModel& model, const GlideState& state, const GlideConfig& cfg, double ax,
                              double ay, double bx, double by, double& loss_m) noexcept;

// The rest of `route` from where the aircraft is now, flying leg `leg`
// (points[leg] to points[leg + 1]): the predicted height at its last
// waypoint (-1e9 when the wind forbids a leg). O(waypoints). The engine-out
// unit compares it with the gate's height to decide whether the route in
// force still fits (a route with orbits passes the same points again: the
// leg flown is tracked, not searched for).
[[nodiscard]] double remaining_gate_height(const GlideModel& model, const GlideState& state, const GlideConfig& cfg,
                                           const GlideRoute& route, std::size_t leg) noexcept;

// Deterministic atan2 (IEEE operations and sqrt only; |error| < 1e-15).
[[nodiscard]] double det_atan2(double y, double x) noexcept;

}  // namespace glide
