#pragma once
// The limits a route must keep, as the planner's search and refinement test
// them: one place, so both accept exactly the same segments and turns.
//
//   * segment: 3-D length >= l_min, |dz| <= tan(theta) * horizontal with
//     theta the smallest over the bands the segment spans;
//   * turn at b between (a, b) and (b, c): u.v >= cos(beta) |u||v| on the
//     horizontal vectors, beta of b's band; at the start against the heading;
//   * clearance: certify_segment() (clearance.hpp) with the world's clearance
//     plus the planner's margin; no-fly cylinders inflated by the margin.
//
// No libm: the comparisons use the tan/cos prepared once per plan with det::
// functions (PreparedLimits) and IEEE sqrt. Cost: each predicate is a few
// flops, certify() is one exp per peak plus its bisection (clearance.hpp);
// every terrain-touching call adds its operations to WorkCounters::ops.
#include <cmath>

#include "planner/clearance.hpp"
#include "planner/limits.hpp"
#include "planner/terrain_bounds.hpp"
#include "planner/types.hpp"
#include "planner/world.hpp"

namespace planner {

// Grid of the terrain bounds the planner keeps per world (terrain_bounds.hpp).
inline constexpr std::size_t kTerrainBoundCells = 32;
using PlannerTerrainBounds = TerrainBounds<kTerrainBoundCells>;

template <class WorldT>
class RouteRules {
 public:
  constexpr RouteRules() noexcept = default;

  // Binds the rules to one plan's inputs (all owned by the planner object,
  // which outlives the plan). Cost O(1).
  void bind(const WorldT* world, const PreparedLimits* limits, const Query* query, double margin_m,
            WorkCounters* work, const PlannerTerrainBounds* bounds = nullptr) noexcept {
    world_ = world;
    bounds_ = bounds != nullptr && bounds->valid() ? bounds : nullptr;
    limits_ = limits;
    query_ = query;
    margin_m_ = margin_m;
    work_ = work;
    if (query->has_start_heading) {
      heading_x_ = det::cos(query->start_heading_rad);
      heading_y_ = det::sin(query->start_heading_rad);
    } else {
      heading_x_ = 0.0;
      heading_y_ = 0.0;
    }
  }

  [[nodiscard]] const WorldT& world() const noexcept { return *world_; }
  [[nodiscard]] const PreparedLimits& limits() const noexcept { return *limits_; }
  [[nodiscard]] const Query& query() const noexcept { return *query_; }
  [[nodiscard]] double margin_m() const noexcept { return margin_m_; }
  [[nodiscard]] double heading_x() const noexcept { return heading_x_; }
  [[nodiscard]] double heading_y() const noexcept { return heading_y_; }
  [[nodiscard]] WorkCounters& work() const noexcept { return *work_; }

  // z - terrain - clearance - margin: >= 0 where the point itself is clear.
  // One terrain evaluation.
  [[nodiscard]] double slack_at(const Vec3& p) const noexcept {
    ++work_->terrain_evals;
    work_->ops += 1 + world_->peaks().size();
    return p.z() - world_->terrain_m(p.x(), p.y()) - (world_->clearance_m() + margin_m_);
  }

  // Lowest altitude at which (x, y) itself is clear. One terrain evaluation.
  [[nodiscard]] double floor_at(double x, double y) const noexcept {
    ++work_->terrain_evals;
    work_->ops += 1 + world_->peaks().size();
    return world_->terrain_m(x, y) + world_->clearance_m() + margin_m_;
  }

  // An upper bound of floor_at(x, y) without evaluating the terrain (the
  // bounds grid), or +inf when there is none. O(1).
  [[nodiscard]] double floor_bound_at(double x, double y) const noexcept {
    if (bounds_ == nullptr) {
      return 1e300;
    }
    return bounds_->at(x, y) + world_->clearance_m() + margin_m_;
  }

  // Minimum length and climb (no terrain).
  [[nodiscard]] bool segment_limits_ok(const Vec3& a, const Vec3& b, double len) const noexcept {
    if (!(len >= limits_->min_segment_m())) {
      return false;
    }
    const double dx = b.x() - a.x();
    const double dy = b.y() - a.y();
    const double dz = b.z() - a.z();
    const double h = std::sqrt(dx * dx + dy * dy);
    return std::fabs(dz) <= limits_->tan_climb(a.z(), b.z()) * h;
  }

  // Turn at b between (a, b) and (b, c): the change of horizontal heading.
  [[nodiscard]] bool turn_ok(const Vec3& a, const Vec3& b, const Vec3& c) const noexcept {
    const double ux = b.x() - a.x();
    const double uy = b.y() - a.y();
    const double vx = c.x() - b.x();
    const double vy = c.y() - b.y();
    const double n = std::sqrt((ux * ux + uy * uy) * (vx * vx + vy * vy));
    if (!(n > 0.0)) {
      return false;
    }
    return ux * vx + uy * vy >= limits_->cos_turn(b.z()) * n;
  }

  // Turn at the start between the given heading (if any) and the first segment.
  [[nodiscard]] bool start_turn_ok(const Vec3& first) const noexcept {
    if (!query_->has_start_heading) {
      return true;
    }
    const double vx = first.x() - query_->start_m.x();
    const double vy = first.y() - query_->start_m.y();
    const double n = std::sqrt(vx * vx + vy * vy);
    if (!(n > 0.0)) {
      return false;
    }
    return heading_x_ * vx + heading_y_ * vy >= limits_->cos_turn(query_->start_m.z()) * n;
  }

  // The search accumulates lengths in float (~1e-7 relative); it keeps this
  // much below the range so that the exact length of its route fits too.
  [[nodiscard]] double search_range_m() const noexcept { return limits_->range_m() * (1.0 - 1e-6) - 1.0; }

  // Certified clearance of a -> b (terrain and no-fly); slack_a/b as from
  // slack_at(). probe_t: see certify_segment(); updated to the tightest point.
  SegmentVerdict certify(const Vec3& a, const Vec3& b, double slack_a, double slack_b,
                         double* probe_t = nullptr) const noexcept {
    const double c = world_->clearance_m() + margin_m_;
    ++work_->segments_certified;
    // Clearly above the terrain (the bounds grid) and clear of every zone:
    // proven without a terrain evaluation.
    if (bounds_ != nullptr && slack_a >= 0.0 && slack_b >= 0.0) {
      const double low = a.z() < b.z() ? a.z() : b.z();
      work_->ops += 1 + world_->no_fly().size();
      if (low >= bounds_->along(a.x(), a.y(), b.x(), b.y()) + c &&
          !segment_hits_no_fly(*world_, a, b, margin_m_)) {
        ++work_->segments_bounded;
        return SegmentVerdict::kClear;
      }
    }
    CertifyStats st;
    const SegmentVerdict v =
        certify_segment(*world_, a, b, slack_a, slack_b, c, margin_m_, st, probe_t != nullptr ? *probe_t : -1.0);
    if (probe_t != nullptr) {
      *probe_t = st.t_worst;
    }
    work_->terrain_evals += st.terrain_evals;
    work_->bound_evals += st.bound_evals;
    const std::size_t np = world_->peaks().size();
    work_->ops += 1 + world_->no_fly().size() + st.intervals + (st.terrain_evals + st.bound_evals) * np;
    return v;
  }

 private:
  const WorldT* world_ = nullptr;
  const PreparedLimits* limits_ = nullptr;
  const Query* query_ = nullptr;
  const PlannerTerrainBounds* bounds_ = nullptr;
  WorkCounters* work_ = nullptr;
  double margin_m_ = 0.0;
  double heading_x_ = 0.0;
  double heading_y_ = 0.0;
};

}  // namespace planner
