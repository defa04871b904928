#pragma once
// Capacities and fixed bounds of the glide planner (flight code), checked
// with static_assert. Every loop of the glide planner is bounded by one of
// these.
#include <cstddef>

#include "planner/config.hpp"
#include "planner/world.hpp"

namespace glide {

// Directions of the footprint (every 10 deg) and the sampling along each.
inline constexpr std::size_t kFootprintDirections = 36;
inline constexpr double kFootprintStepM = 100.0;
inline constexpr std::size_t kMaxFootprintSteps = 600;  // 60 km: beyond any glide of these aircraft
inline constexpr std::size_t kFootprintBisections = 7;  // the contact to 100 m / 2^7 = 0.8 m
// Terrain samples along a route leg of the clearance check.
inline constexpr double kLegCheckStepM = 50.0;
inline constexpr std::size_t kMaxLegChecks = 1200;  // 60 km
// The glide route: the aircraft, the orbit's vertices, the final alignment
// point, the gate; as many as a route transfer carries.
inline constexpr std::size_t kMaxWaypoints = planner::kDefaultMaxWaypoints;
inline constexpr std::size_t kOrbitVertices = 8;  // an orbit is an octagon (45 deg turns)
inline constexpr std::size_t kMaxArcWaypoints = 8;  // the turn from the present track, every 45 deg
inline constexpr std::size_t kMaxOrbitWaypoints = kMaxWaypoints - 3 - kMaxArcWaypoints;
// Approach candidates per site: the landing courses (a runway's two
// directions, a field's kFieldCourses) x two orbit sides x the two sides of
// the turn from the present track.
inline constexpr std::size_t kFieldCourses = 5;
inline constexpr std::size_t kCandidatesPerSite = kFieldCourses * 4;
inline constexpr std::size_t kMaxCandidates = planner::kMaxLandingSites * kCandidatesPerSite;
// The turn from the present track: its loss tabulated every 15 deg.
inline constexpr std::size_t kArcTableSteps = 24;
// A candidate whose route meets the terrain (or the box) is tried again
// with less height burnt (a shorter downwind, then one orbit less), at most
// kRouteVariants times; at most kMaxRouteChecks routes are checked per plan.
inline constexpr std::size_t kRouteVariants = 5;
inline constexpr std::size_t kMaxRouteChecks = 24;
// Height to spare at the gate: at most this many full loops before it, tried on either side.
inline constexpr std::size_t kMaxFinalLoops = 5;
// An aircraft lower than clearance + margin above the terrain keeps the
// height it has less this (glide_planner.hpp).
inline constexpr double kLowStartSlackM = 5.0;
// Off-field points tried: along every footprint direction at these fractions of its reach.
inline constexpr std::size_t kOffFieldFractions = 3;

// The worst case of one plan_glide call in terrain evaluations (each one
// det::exp per peak), from the bounds above: the height above the terrain
// at the start, the footprint (per direction
// the turn's arc, the first point, the march, the bisection), one per
// approach evaluated (all candidates, then again for each route checked),
// per route checked its turn's arcs and every leg, and the off-field points.
// GlidePlan::terrain_evals counts them; tests check the bound holds.
inline constexpr std::size_t kMaxRouteLegs = kMaxWaypoints - 1U;
// A site route's turn from the present track is checked on two arcs: the
// best-glide circle and the wider one of the speed the aircraft still has
// (the footprint's turns on the first only).
inline constexpr std::size_t kArcChecks = 2U * kMaxLegChecks;
inline constexpr std::size_t kMaxTerrainEvalsPerPlan =
    1U /* the clearance at the start */ + kFootprintDirections * (kMaxLegChecks + 1U + kMaxFootprintSteps + kFootprintBisections) +
    (kMaxCandidates + kMaxRouteChecks) +
    (kMaxRouteChecks + 2U * kMaxFinalLoops) * (kArcChecks + kMaxRouteLegs * (kMaxLegChecks + 1U)) +
    kFootprintDirections * kOffFieldFractions;
static_assert(kMaxTerrainEvalsPerPlan < 4000000U, "the counter (uint32) and the cycle budget");

using World = planner::DefaultWorld;
using GlideRoute = planner::Route<kMaxWaypoints>;

static_assert(kMaxWaypoints >= 8 && kMaxWaypoints <= 255, "a glide route must fit a route transfer");
static_assert(kFootprintDirections >= 8 && kFootprintDirections <= 360, "footprint directions 8..360");
static_assert(kMaxOrbitWaypoints >= kOrbitVertices, "room for one orbit at least");
static_assert(kMaxWaypoints >= kMaxArcWaypoints + kMaxFinalLoops * kOrbitVertices + 4U, "room for the final's loops");

}  // namespace glide
