#pragma once
// What the engine-out study's cases and the mission report take alike from
// a flown glide (internal to sim_runner).
#include <limits>

#include "glide/glide_planner.hpp"
#include "sim_bus/simulation.hpp"

namespace sim_runner::detail {

// The gate and the ground as the glide met them, into an EngineOutCase or an
// EngineOutReport (the same field names): the gate errors only where the
// aircraft crossed the gate, NaN otherwise.
template <class GlideReport>
void take_gate_outcome(const sim_bus::GlideOutcome& g, GlideReport& out) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  out.reached_gate = g.reached_gate;
  out.gate_crossed = g.gate_crossed;
  out.gate_lateral_error_m = g.gate_crossed ? g.gate_lateral_error_m : kNaN;
  out.gate_height_error_m = g.gate_crossed ? g.gate_height_error_m : kNaN;
  out.min_clearance_m = g.min_clearance_m;
  out.ground_contact = g.ground_contact;
  out.glide_routes = g.routes;
}

// The chosen site's margin in a glide plan; NaN when the plan leads to no site.
[[nodiscard]] inline double site_margin_m(const glide::GlidePlan& p) {
  return p.status == glide::GlideStatus::kSiteRoute ? p.margin_m : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace sim_runner::detail
