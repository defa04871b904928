#pragma once
// Local refinement of a route (the planner's last stage; docs/planner.md
// section 5): greedy shortcutting, then a pattern search with shrinking
// steps on the waypoints (single moves along 26 directions, pair moves that
// slide a minimum-length segment, removals), and optional perturbation
// rounds. A move is accepted only when the route gets strictly shorter and
// every limit still holds (RouteRules: length, climb, turns at the three
// affected waypoints and the start, box, no-fly, certified clearance), so the
// route is valid after every unit and the best route so far can be published
// whenever the work budget runs out.
//
// Cost of one unit: at most one candidate move, i.e. up to three segment
// certifications and two terrain evaluations; bounded in total by
// PlannerConfig::refine_max_candidates. Memory: about 6 doubles per
// waypoint capacity plus the best route kept aside.
#include <array>
#include <cstddef>
#include <cstdint>

#include "planner/rules.hpp"
#include "planner/types.hpp"
#include "planner/vec3.hpp"

namespace planner {

template <std::size_t MaxWaypoints, class WorldT>
class Refiner {
 public:
  constexpr Refiner() noexcept = default;

  // Takes a valid route (points and their slacks as from RouteRules::slack_at)
  // to refine. `rules` and `cfg` must outlive the refinement. O(count).
  void begin(const RouteRules<WorldT>& rules, const PlannerConfig& cfg, const std::array<Vec3, MaxWaypoints>& pts,
             const std::array<double, MaxWaypoints>& slack, std::size_t count) noexcept {
    rules_ = &rules;
    cfg_ = &cfg;
    wp_count_ = count;
    for (std::size_t k = 0; k < count && k < MaxWaypoints; ++k) {
      wp_[k] = pts[k];
      wslack_[k] = slack[k];
    }
    done_ = false;
    init_state();
  }

  // One unit of refinement. Returns true when the refinement has converged
  // (or used its candidate budget); route() is then final.
  bool unit() noexcept {
    if (done_) {
      return true;
    }
    if (stage_ == Stage::kShortcut) {
      unit_shortcut();
    } else {
      unit_pattern();
    }
    return done_;
  }

  // The best valid route so far (also while running: a perturbation round's
  // longer intermediate route is never returned). O(count).
  template <class RouteT>
  void publish(RouteT& out) noexcept {
    keep_best_of_perturbation();
    out.count = wp_count_;
    double total = 0.0;
    for (std::size_t i = 0; i < wp_count_; ++i) {
      out.points[i] = wp_[i];
      if (i > 0) {
        total += (wp_[i] - wp_[i - 1]).norm();
      }
    }
    out.cost_m = total;
  }

  [[nodiscard]] double total_m() const noexcept { return total_m_; }
  [[nodiscard]] std::size_t count() const noexcept { return wp_count_; }

 private:
  enum class Stage : std::uint8_t { kShortcut, kPattern };

  void finish_refinement() noexcept {
    keep_best_of_perturbation();
    done_ = true;
  }

  // During a perturbation round the current route may be longer than the
  // best one kept aside: keep whichever is shorter.
  void keep_best_of_perturbation() noexcept {
    if (perturb_active_) {
      perturb_active_ = false;
      if (!(total_m_ < best_total_m_ - kMinGainM)) {
        restore_best();
      }
    }
  }


  double seg_len(std::size_t i) const noexcept { return (wp_[i + 1] - wp_[i]).norm(); }

  void recompute_lengths() noexcept {
    total_m_ = 0.0;
    for (std::size_t i = 0; i + 1 < wp_count_; ++i) {
      seglen_[i] = seg_len(i);
      total_m_ += seglen_[i];
      probe_[i] = -1.0;
    }
  }

  void init_state() noexcept {
    recompute_lengths();
    sc_i_ = 0;
    sc_j_ = wp_count_ - 1;
    refine_candidates_ = 0;
    insert_rounds_done_ = 0;
    split_rounds_done_ = 0;
    perturb_active_ = false;
    perturb_saved_ = false;
    start_pattern(cfg_->refine_initial_step_m);
    stage_ = Stage::kShortcut;
    ++rules_->work().ops;
  }

  // The two turns where a change of the route between waypoints ia and ib
  // meets the rest of it: at wp_[ia] into `first` (the change's first point
  // after wp_[ia]; at ia == 0 the start heading) and at wp_[ib] coming from
  // `last` (its last point before wp_[ib]), when the route goes on past ib.
  // Evaluated in that order, each only if the one before holds (the work
  // counters see the same calls as the two checks written out).
  bool ends_turn_ok(std::size_t ia, const Vec3& first, const Vec3& last, std::size_t ib) noexcept {
    if (ia == 0 ? !rules_->start_turn_ok(first) : !rules_->turn_ok(wp_[ia - 1], wp_[ia], first)) {
      return false;
    }
    return ib + 1 >= wp_count_ || rules_->turn_ok(last, wp_[ib], wp_[ib + 1]);
  }

  // Two new points p1, p2 in place of the waypoints between wp_[ia] and
  // wp_[ib]: every turn of wp_[ia] -> p1 -> p2 -> wp_[ib] and where it joins
  // the route, then (counted as a certification) the clearance slack s1, s2
  // at the points, both non-negative, and neither point in a no-fly zone.
  // The segments themselves are the caller's (their probes differ).
  bool pair_ok(std::size_t ia, const Vec3& p1, const Vec3& p2, std::size_t ib, double& s1, double& s2) noexcept {
    if (!rules_->turn_ok(wp_[ia], p1, p2) || !rules_->turn_ok(p1, p2, wp_[ib]) || !ends_turn_ok(ia, p1, p2, ib)) {
      return false;
    }
    ++rules_->work().refine_certified;
    s1 = rules_->slack_at(p1);
    s2 = rules_->slack_at(p2);
    return s1 >= 0.0 && s2 >= 0.0 && !rules_->world().in_no_fly(p1, cfg_->clearance_margin_m) &&
           !rules_->world().in_no_fly(p2, cfg_->clearance_margin_m);
  }

  // Can waypoints i..j be joined by one segment (dropping those between),
  // making the route strictly shorter?
  bool try_join(std::size_t i, std::size_t j) noexcept {
    const Vec3& a = wp_[i];
    const Vec3& b = wp_[j];
    const double len = (b - a).norm();
    double old_len = 0.0;
    for (std::size_t k = i; k < j; ++k) {
      old_len += seglen_[k];
    }
    if (!(len < old_len - kMinGainM)) {
      return false;
    }
    if (!rules_->segment_limits_ok(a, b, len)) {
      return false;
    }
    if (!ends_turn_ok(i, b, a, j)) {
      return false;
    }
    ++rules_->work().refine_certified;
    if (rules_->certify(a, b, wslack_[i], wslack_[j]) != SegmentVerdict::kClear) {
      return false;
    }
    // Remove i+1 .. j-1.
    const std::size_t gap = j - i - 1;
    for (std::size_t k = j; k < wp_count_; ++k) {
      wp_[k - gap] = wp_[k];
      wslack_[k - gap] = wslack_[k];
      dirty_[k - gap] = dirty_[k];
    }
    wp_count_ -= gap;
    rules_->work().refine_removed += static_cast<std::uint32_t>(gap);
    recompute_lengths();
    return true;
  }

  bool refine_budget_left() const noexcept { return refine_candidates_ < cfg_->refine_max_candidates; }

  void count_candidate() noexcept {
    ++refine_candidates_;
    ++rules_->work().refine_candidates;
    ++rules_->work().ops;
  }

  // Greedy shortcutting: from each kept waypoint, the farthest later one that
  // can be joined directly. One join attempt per unit.
  void unit_shortcut() noexcept {
    if (sc_i_ + 2 >= wp_count_ || !refine_budget_left()) {
      stage_ = Stage::kPattern;
      return;
    }
    if (sc_j_ < sc_i_ + 2) {
      ++sc_i_;
      sc_j_ = wp_count_ - 1;
      return;
    }
    count_candidate();
    if (try_join(sc_i_, sc_j_)) {
      ++rules_->work().refine_accepted;
      ++sc_i_;
      sc_j_ = wp_count_ - 1;
    } else {
      --sc_j_;
    }
  }

  // Pattern directions: the 6 axes, then the 8 cube corners, then the 12
  // face diagonals (unit length); config.refine_directions uses the first 6,
  // 14 or 26.
  static Vec3 direction(std::size_t d) noexcept {
    constexpr double kC = 0.57735026918962576451;  // 1/sqrt(3)
    constexpr double kF = 0.70710678118654752440;  // 1/sqrt(2)
    if (d < 6) {
      const double sgn = (d & 1U) != 0U ? -1.0 : 1.0;
      return d < 2 ? Vec3(sgn, 0.0, 0.0) : (d < 4 ? Vec3(0.0, sgn, 0.0) : Vec3(0.0, 0.0, sgn));
    }
    if (d < 14) {
      const std::size_t c = d - 6;
      return Vec3((c & 1U) != 0U ? -kC : kC, (c & 2U) != 0U ? -kC : kC, (c & 4U) != 0U ? -kC : kC);
    }
    const std::size_t f = d - 14;  // 0..11: plane (xy, xz, yz) x 4 sign pairs
    const double s1 = (f & 1U) != 0U ? -kF : kF;
    const double s2 = (f & 2U) != 0U ? -kF : kF;
    const std::size_t plane = f / 4;
    return plane == 0 ? Vec3(s1, s2, 0.0) : (plane == 1 ? Vec3(s1, 0.0, s2) : Vec3(0.0, s1, s2));
  }

  // Local frame at a waypoint: e1 = the descent direction of the route length
  // (the sum of the two unit segment directions), e2 = vertical made
  // orthogonal to e1, e3 = e1 x e2. Every direction has a positive e1
  // component (the only ones that can shorten the route, the length being
  // convex), mixed with e2/e3 so that a move can slide along an active
  // clearance or angle limit instead of running into it.
  static constexpr std::size_t kLocalDirections = 13;
  static bool local_direction(const Vec3& descent, std::size_t d, Vec3& out) noexcept {
    const double gn = descent.norm();
    if (!(gn > 1e-12)) {
      return false;  // straight through: nothing to gain at this waypoint
    }
    const Vec3 e1 = descent / gn;
    Vec3 e2 = Vec3(0.0, 0.0, 1.0) - e1 * e1.z();
    double n2 = e2.norm();
    if (!(n2 > 1e-9)) {
      e2 = Vec3(1.0, 0.0, 0.0) - e1 * e1.x();
      n2 = e2.norm();
    }
    e2 = e2 / n2;
    const Vec3 e3(e1.y() * e2.z() - e1.z() * e2.y(), e1.z() * e2.x() - e1.x() * e2.z(),
                  e1.x() * e2.y() - e1.y() * e2.x());
    constexpr double kTable[kLocalDirections][3] = {
        {1.0, 0.0, 0.0},  {1.0, 1.0, 0.0},  {1.0, -1.0, 0.0}, {1.0, 0.0, 1.0},  {1.0, 0.0, -1.0},
        {1.0, 1.0, 1.0},  {1.0, 1.0, -1.0}, {1.0, -1.0, 1.0}, {1.0, -1.0, -1.0}, {0.3, 1.0, 0.0},
        {0.3, -1.0, 0.0}, {0.3, 0.0, 1.0},  {0.3, 0.0, -1.0},
    };
    const Vec3 v = e1 * kTable[d][0] + e2 * kTable[d][1] + e3 * kTable[d][2];
    out = v / v.norm();
    return true;
  }

  // Moves waypoint i to q if the route gets shorter and every limit holds.
  bool try_move(std::size_t i, const Vec3& q) noexcept {
    if (!rules_->world().inside_box(q)) {
      return false;
    }
    const Vec3& a = wp_[i - 1];
    const Vec3& b = wp_[i + 1];
    const double la = (q - a).norm();
    const double lb = (b - q).norm();
    const double old_len = seglen_[i - 1] + seglen_[i];
    if (!(la + lb < old_len - kMinGainM)) {
      return false;
    }
    if (!rules_->segment_limits_ok(a, q, la) || !rules_->segment_limits_ok(q, b, lb)) {
      return false;
    }
    if (!rules_->turn_ok(a, q, b)) {
      return false;
    }
    if (!ends_turn_ok(i - 1, q, q, i + 1)) {
      return false;
    }
    ++rules_->work().refine_certified;
    const double sq = rules_->slack_at(q);
    if (!(sq >= 0.0) || rules_->world().in_no_fly(q, cfg_->clearance_margin_m)) {
      return false;
    }
    if (rules_->certify(a, q, wslack_[i - 1], sq, &probe_[i - 1]) != SegmentVerdict::kClear) {
      return false;
    }
    if (rules_->certify(q, b, sq, wslack_[i + 1], &probe_[i]) != SegmentVerdict::kClear) {
      return false;
    }
    wp_[i] = q;
    wslack_[i] = sq;
    total_m_ += la + lb - old_len;
    seglen_[i - 1] = la;
    seglen_[i] = lb;
    return true;
  }

  // Moves waypoints i and i+1 by the same displacement t (the segment
  // between them keeps its length and climb). This lets a segment that sits
  // at the minimum length slide along the route, which single-waypoint moves
  // cannot do without breaking that limit.
  bool try_move_pair(std::size_t i, const Vec3& t) noexcept {
    const Vec3 q1 = wp_[i] + t;
    const Vec3 q2 = wp_[i + 1] + t;
    if (!rules_->world().inside_box(q1) || !rules_->world().inside_box(q2)) {
      return false;
    }
    const Vec3& a = wp_[i - 1];
    const Vec3& b = wp_[i + 2];
    const double la = (q1 - a).norm();
    const double lb = (b - q2).norm();
    const double old_len = seglen_[i - 1] + seglen_[i + 1];
    if (!(la + lb < old_len - kMinGainM)) {
      return false;
    }
    if (!rules_->segment_limits_ok(a, q1, la) || !rules_->segment_limits_ok(q2, b, lb)) {
      return false;
    }
    // The middle segment is only translated; its climb band may change.
    if (!rules_->segment_limits_ok(q1, q2, seglen_[i])) {
      return false;
    }
    double s1 = 0.0;
    double s2 = 0.0;
    if (!pair_ok(i - 1, q1, q2, i + 2, s1, s2)) {
      return false;
    }
    if (rules_->certify(a, q1, wslack_[i - 1], s1, &probe_[i - 1]) != SegmentVerdict::kClear ||
        rules_->certify(q2, b, s2, wslack_[i + 2], &probe_[i + 1]) != SegmentVerdict::kClear ||
        rules_->certify(q1, q2, s1, s2, &probe_[i]) != SegmentVerdict::kClear) {
      return false;
    }
    wp_[i] = q1;
    wp_[i + 1] = q2;
    wslack_[i] = s1;
    wslack_[i + 1] = s2;
    total_m_ += la + lb - old_len;
    seglen_[i - 1] = la;
    seglen_[i + 1] = lb;
    return true;
  }

  // Corner split: replaces waypoint i by two points a minimum segment apart,
  // on the two adjacent segments (outward = 0: a corner cut, shorter) or
  // moved outward so that the chord between them passes `outward` of the way
  // back to the old corner (1: through it; longer). Every limit is checked as
  // for any move; the length is not (the caller keeps the best route).
  bool try_cut(std::size_t i, double outward) noexcept {
    if (wp_count_ + 1 > MaxWaypoints) {
      return false;
    }
    const Vec3& w = wp_[i];
    const Vec3 ua = (wp_[i - 1] - w) / seglen_[i - 1];
    const Vec3 ub = (wp_[i + 1] - w) / seglen_[i];
    const double spread = (ub - ua).norm();
    if (!(spread > 1e-6)) {
      return false;
    }
    const double d = rules_->limits().min_segment_m() * (1.0 + 1e-3) / spread;
    const double lmin = rules_->limits().min_segment_m();
    if (!(d + lmin * 1.01 < seglen_[i - 1] && d + lmin * 1.01 < seglen_[i])) {
      return false;
    }
    const Vec3 shift = (ua + ub) * (-0.5 * d * outward);
    const Vec3 p1 = w + ua * d + shift;
    const Vec3 p2 = w + ub * d + shift;
    if (!rules_->world().inside_box(p1) || !rules_->world().inside_box(p2)) {
      return false;
    }
    const Vec3& a = wp_[i - 1];
    const Vec3& b = wp_[i + 1];
    const double l1 = (p1 - a).norm();
    const double l2 = (p2 - p1).norm();
    const double l3 = (b - p2).norm();
    if (!rules_->segment_limits_ok(a, p1, l1) || !rules_->segment_limits_ok(p1, p2, l2) || !rules_->segment_limits_ok(p2, b, l3)) {
      return false;
    }
    if (!(total_m_ - seglen_[i - 1] - seglen_[i] + l1 + l2 + l3 <= rules_->search_range_m())) {
      return false;  // an outward split lengthens the route
    }
    double s1 = 0.0;
    double s2 = 0.0;
    if (!pair_ok(i - 1, p1, p2, i + 1, s1, s2)) {
      return false;
    }
    if (rules_->certify(p1, p2, s1, s2) != SegmentVerdict::kClear || rules_->certify(a, p1, wslack_[i - 1], s1) != SegmentVerdict::kClear ||
        rules_->certify(p2, b, s2, wslack_[i + 1]) != SegmentVerdict::kClear) {
      return false;
    }
    for (std::size_t j = wp_count_; j > i + 1; --j) {
      wp_[j] = wp_[j - 1];
      wslack_[j] = wslack_[j - 1];
    }
    wp_[i] = p1;
    wp_[i + 1] = p2;
    wslack_[i] = s1;
    wslack_[i + 1] = s2;
    ++wp_count_;
    recompute_lengths();
    return true;
  }

  // Pattern search with shrinking steps. At each step size every interior
  // waypoint is "dirty" until it has been examined without success; a
  // successful move (or removal) makes the waypoint and the two on either side
  // dirty again (turn limits couple waypoints two apart). The step shrinks
  // when no waypoint is dirty. A waypoint's examination, one unit per
  // candidate: first its removal, then each direction (a successful
  // direction is repeated, up to kMaxRepeat times).
  void start_pattern(double step_m) noexcept {
    step_m_ = step_m;
    mark_all_dirty();
    pat_i_ = 0;
  }

  void mark_all_dirty() noexcept {
    for (std::size_t k = 0; k < wp_count_; ++k) {
      dirty_[k] = (k > 0 && k + 1 < wp_count_) ? 1U : 0U;
    }
    pat_scan_ = 1;
  }

  void mark_dirty_around(std::size_t i) noexcept {
    const std::size_t lo = i > 2 ? i - 2 : 1;
    for (std::size_t k = lo; k <= i + 2 && k + 1 < wp_count_; ++k) {
      dirty_[k] = 1U;
    }
  }

  void unit_pattern() noexcept {
    if (!refine_budget_left() || wp_count_ <= 2) {
      finish_refinement();
      return;
    }
    if (pat_i_ == 0) {
      // Pick the next dirty waypoint, cyclically from pat_scan_.
      const std::size_t interior = wp_count_ - 2;
      std::size_t found = 0;
      for (std::size_t t = 0; t < interior; ++t) {
        const std::size_t k = 1 + (pat_scan_ - 1 + t) % interior;
        if (dirty_[k] != 0U) {
          found = k;
          break;
        }
      }
      ++rules_->work().ops;
      if (found == 0) {
        end_pattern_level();
        return;
      }
      pat_i_ = found;
      pat_d_ = 0;
      pat_repeat_ = 0;
      pat_removal_tried_ = false;
      pat_success_ = false;
      return;
    }
    const std::size_t i = pat_i_;
    if (i + 1 >= wp_count_) {
      pat_i_ = 0;  // the route got shorter under us
      return;
    }
    if (!pat_removal_tried_) {
      pat_removal_tried_ = true;
      count_candidate();
      if (try_join(i - 1, i + 1)) {
        ++rules_->work().refine_accepted;
        // Waypoint i is now the former i+1: examine it afresh.
        if (i + 1 < wp_count_) {
          mark_dirty_around(i);
        }
        pat_removal_tried_ = false;
        pat_success_ = false;
        pat_d_ = 0;
        pat_repeat_ = 0;
        if (i + 1 >= wp_count_) {
          pat_i_ = 0;
        }
      }
      return;
    }
    const std::size_t ndir = cfg_->refine_directions == 0 ? kLocalDirections : cfg_->refine_directions;
    // Pair moves (directions ndir..2*ndir-1) when the segment to the next
    // waypoint sits at the minimum length.
    const bool pair = i + 2 < wp_count_ && seglen_[i] <= rules_->limits().min_segment_m() * kPairTrigger;
    if (pat_d_ >= (pair ? 2 * ndir : ndir)) {
      // Examination of waypoint i finished.
      if (pat_success_) {
        mark_dirty_around(i);
      } else {
        dirty_[i] = 0U;
      }
      pat_scan_ = i + 1 < wp_count_ - 1 ? i + 1 : 1;
      pat_i_ = 0;
      return;
    }
    const bool pair_move = pat_d_ >= ndir;
    const std::size_t d = pair_move ? pat_d_ - ndir : pat_d_;
    const std::size_t last = pair_move ? i + 1 : i;
    const Vec3 u_in = (wp_[i] - wp_[i - 1]) / seglen_[i - 1];
    const Vec3 u_out = (wp_[last + 1] - wp_[last]) / seglen_[last];
    const Vec3 descent = u_out - u_in;
    ++rules_->work().ops;
    Vec3 dir;
    if (cfg_->refine_directions == 0) {
      if (!local_direction(descent, d, dir)) {
        pat_d_ = pair_move || !pair ? 2 * ndir : ndir;  // straight through: nothing to gain
        return;
      }
    } else {
      dir = direction(d);
      // Skip directions that cannot shorten the route to first order (the
      // length is convex in the waypoint, so they cannot shorten it at all).
      if (!(dir.dot(descent) > 0.0)) {
        ++pat_d_;
        pat_repeat_ = 0;
        return;
      }
    }
    count_candidate();
    if (pair_move ? try_move_pair(i, dir * step_m_) : try_move(i, wp_[i] + step_m_ * dir)) {
      ++rules_->work().refine_accepted;
      pat_success_ = true;
      if (++pat_repeat_ >= kMaxRepeat) {
        ++pat_d_;
        pat_repeat_ = 0;
      }
    } else {
      ++pat_d_;
      pat_repeat_ = 0;
    }
  }
  static constexpr std::uint32_t kMaxRepeat = 8;
  static constexpr double kMinGainM = 1e-6;
  static constexpr double kPairTrigger = 1.02;

  void end_pattern_level() noexcept {
    const double next = step_m_ * cfg_->refine_step_factor;
    if (next >= cfg_->refine_min_step_m) {
      start_pattern(next);
      return;
    }
    // Converged at the finest step. Split rounds: every segment at least
    // 2 l_min long gets its midpoint as a new waypoint (a straight-through
    // point: no limit changes), and the pattern search runs again from
    // refine_split_step_m. A route that wraps a terrain shoulder with a few
    // long segments can then bend closer to it; the length never grows
    // (only shortening moves are accepted; useless points are removed).
    if (split_rounds_done_ < cfg_->refine_split_rounds) {
      ++split_rounds_done_;
      if (split_long_segments()) {
        start_pattern(cfg_->refine_split_step_m);
        return;
      }
    }
    // Perturbation rounds (iterated local
    // search): keep the best route, split one corner into two points a
    // minimum segment apart (a cut, or pushed outward until feasible), search
    // again from a moderate step and keep the result only if it is shorter.
    // This lets the route bend around the terrain with more, shorter segments
    // than the roadmap gave it.
    if (perturb_active_) {
      perturb_active_ = false;
      if (total_m_ < best_total_m_ - kMinGainM) {
        save_best();
      } else {
        restore_best();
      }
    }
    for (std::size_t guard = 0; guard < MaxWaypoints && insert_rounds_done_ < cfg_->refine_insert_rounds; ++guard) {
      ++insert_rounds_done_;
      if (!perturb_saved_) {
        save_best();
        perturb_saved_ = true;
      }
      // Corner to split: round-robin over the interior waypoints.
      const std::size_t interior = wp_count_ - 2;
      if (interior == 0) {
        break;
      }
      const std::size_t i = 1 + (insert_rounds_done_ - 1) % interior;
      for (std::size_t l = 0; l < kCutLevels; ++l) {
        count_candidate();
        if (try_cut(i, static_cast<double>(l) / static_cast<double>(kCutLevels - 1))) {
          perturb_active_ = true;
          start_pattern(cfg_->refine_insert_step_m);
          return;
        }
      }
    }
    finish_refinement();
  }
  static constexpr std::size_t kCutLevels = 5;

  // Inserts the midpoint of every segment of at least 2 l_min (capacity
  // permitting). Returns true when any was inserted. O(count), one terrain
  // evaluation per new point.
  bool split_long_segments() noexcept {
    const double two_lmin = 2.0 * rules_->limits().min_segment_m() * (1.0 + 1e-9);
    bool any = false;
    for (std::size_t i = 0; i + 1 < wp_count_ && wp_count_ < MaxWaypoints; ++i) {
      if (!(seglen_[i] >= two_lmin)) {
        continue;
      }
      const Vec3 m = (wp_[i] + wp_[i + 1]) * 0.5;
      const double sm = rules_->slack_at(m);
      if (!(sm >= 0.0)) {
        continue;  // cannot happen on a certified segment; kept for safety
      }
      for (std::size_t k = wp_count_; k > i + 1; --k) {
        wp_[k] = wp_[k - 1];
        wslack_[k] = wslack_[k - 1];
      }
      wp_[i + 1] = m;
      wslack_[i + 1] = sm;
      ++wp_count_;
      recompute_lengths();
      any = true;
      ++i;  // skip the new second half
    }
    return any;
  }

  void save_best() noexcept {
    best_count_ = wp_count_;
    best_total_m_ = total_m_;
    for (std::size_t k = 0; k < wp_count_; ++k) {
      best_wp_[k] = wp_[k];
      best_slack_[k] = wslack_[k];
    }
  }
  void restore_best() noexcept {
    wp_count_ = best_count_;
    for (std::size_t k = 0; k < wp_count_; ++k) {
      wp_[k] = best_wp_[k];
      wslack_[k] = best_slack_[k];
    }
    recompute_lengths();
  }


  const RouteRules<WorldT>* rules_ = nullptr;
  const PlannerConfig* cfg_ = nullptr;
  Stage stage_ = Stage::kShortcut;
  bool done_ = false;
  std::array<Vec3, MaxWaypoints> wp_{};
  std::array<double, MaxWaypoints> wslack_{};
  std::array<double, MaxWaypoints> seglen_{};
  std::array<double, MaxWaypoints> probe_{};  // per segment: where its clearance was tightest / failed last
  std::size_t wp_count_ = 0;
  double total_m_ = 0.0;
  std::size_t sc_i_ = 0;
  std::size_t sc_j_ = 0;
  double step_m_ = 0.0;
  std::size_t pat_i_ = 0;
  std::size_t pat_d_ = 0;
  std::uint32_t pat_repeat_ = 0;
  bool pat_success_ = false;
  bool pat_removal_tried_ = false;
  std::size_t pat_scan_ = 0;
  std::uint32_t insert_rounds_done_ = 0;
  std::uint32_t split_rounds_done_ = 0;
  bool perturb_active_ = false;
  bool perturb_saved_ = false;
  std::size_t best_count_ = 0;
  double best_total_m_ = 0.0;
  std::array<Vec3, MaxWaypoints> best_wp_{};
  std::array<double, MaxWaypoints> best_slack_{};
  std::array<std::uint8_t, MaxWaypoints> dirty_{};
  std::uint32_t refine_candidates_ = 0;
};

}  // namespace planner
