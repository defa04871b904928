#pragma once
// The planner's global search: A* over the lattice (lattice.hpp) whose labels
// carry position, arrival heading and altitude (docs/planner.md section 2).
//
// A label is a point the aircraft can reach: position (x, y, z), the
// direction it arrives in (from its parent), and its 3-D path length g from
// the start. Expanding a label generates the lattice's segments from it
// directly (no roadmap to connect, so no edge can be missing); each keeps the
// turn at the label, the climb limit of the bands it spans, l_min and the
// range by construction and is re-checked by RouteRules on the float-rounded
// end point. Altitude is part of the search: a climb-limited mission climbs
// at theta_max along whatever horizontal path the search chooses (loops and
// detours included).
//
// Goal: at every expansion the direct segment to the goal is tried (turn,
// climb, length, clearance); when only the climb limit forbids it, a dogleg
// (two segments at one gradient whose horizontal lengths add up to what the
// climb needs: the points on an ellipse with foci label and goal). The goal
// is reached when its label is the cheapest open one.
//
// Heuristic: h = sqrt(H^2 + dz^2) with H = max(turn_bound, |dz| / tan
// theta_hi): the horizontal path is at least as long as the shortest curve
// the turn limit allows (turn_bound.hpp) and long enough to climb |dz| at
// the largest climb limit of any band; the 3-D length is at least
// sqrt(H^2 + dz^2) (Minkowski). Admissible; the search may also weight it
// (weight, escalation) to settle for a route the refinement shortens.
//
// Bins: a bin keeps its cheapest open label (by f); a closed bin takes no
// more. The clearance of a label's incoming segment is certified lazily, when
// the label is popped; a blocked label frees its bin. When every slot is
// used, the open labels with the largest f (about a quarter of the capacity)
// are evicted (label_store.hpp: open labels are leaves, no parent is lost),
// and later pushes at or above that f are refused. A search that evicted
// nothing and runs out of open labels has explored its whole lattice
// (kExhausted); otherwise it ends with kCapacity.
//
// Memory: the label store (label_store.hpp) plus a few hundred bytes.
// Cost of one unit (one pop): at most one certification of the popped
// label's segment, one of its goal segment (or two per dogleg candidate that
// passes the flop-only checks), and for an expansion up to kMaxDirections x
// len_count end points (a bounds-grid lookup, and one terrain evaluation
// where a candidate altitude is near the terrain) with up to five altitude
// candidates each (limits, heuristic, bin key, hash probe and heap sift per
// push). Deterministic: no libm (det:: trig, IEEE sqrt), strict heap order.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "planner/det_math.hpp"
#include "planner/label_store.hpp"
#include "planner/lattice.hpp"
#include "planner/rules.hpp"
#include "planner/turn_bound.hpp"
#include "planner/vec3.hpp"

namespace planner {

template <std::size_t MaxLabels, class WorldT>
class LatticeSearch {
  using Store = LabelStore<MaxLabels>;

 public:
  static constexpr std::size_t kMaxLabels = MaxLabels;
  static constexpr double kInside = kLatticeInside;
  static constexpr std::size_t kMaxTurnSteps = planner::kMaxTurnSteps;
  static constexpr std::size_t kMaxStartFan = planner::kMaxStartFan;
  static constexpr std::size_t kMaxHeadingBins = planner::kMaxHeadingBins;

  constexpr LatticeSearch() noexcept = default;

  // Starts a search from the rules' query start (its slack as from
  // RouteRules::slack_at) to its goal, using at most max_labels labels.
  // Cost O(hash size) (clearing the table).
  void begin(const RouteRules<WorldT>& rules, const LatticeParams& p, double start_slack, double goal_slack,
             std::size_t max_labels) noexcept {
    params_ = p;
    start_ = rules.query().start_m;
    goal_ = rules.query().goal_m;
    goal_slack_ = goal_slack;
    box_ = rules.world().box();
    bins_.setup(box_, p);
    fan_.reset();
    tan_hi_ = rules.limits().max_tan_climb();
    {
      const double bt = rules.limits().max_turn_rad();
      cos_beta_hi_ = det::cos(bt);
      sin_beta_hi_ = det::sin(bt);
      // rho = l_min / (2 tan(beta / 2)); no bound for (nearly) free turning.
      rho_ = bt < 3.0 ? rules.limits().min_segment_m() * det::cos(0.5 * bt) / (2.0 * det::sin(0.5 * bt)) : 0.0;
      if (!(bt > 1e-3)) {
        rho_ = 0.0;  // (almost) straight flight only: no useful bound, and no overflow
      }
    }
    inv_tan_hi_ = tan_hi_ > 0.0 ? 1.0 / tan_hi_ : 0.0;
    store_.reset(max_labels);
    goal_open_ = false;
    goal_closed_ = false;
    capacity_hit_ = false;
    evicted_any_ = false;
    prune_f_ = 3.0e38F;
    goal_has_via_ = false;
    weight_ = p.weight;
    expanded_ = 0;
    escalations_ = 0;
    next_escalation_ = p.escalate_after;
    best_goal_g_ = kInf;
    outcome_ = SearchOutcome::kRunning;
    rules.work().ops += Store::hash_size() / 64 + 1;
    // The start label.
    const std::uint16_t s = store_.alloc();
    SearchLabel& l = store_[s];
    l.x = static_cast<float>(start_.x());
    l.y = static_cast<float>(start_.y());
    l.z = static_cast<float>(start_.z());
    l.g = 0.0F;
    double excess = 0.0;
    l.f = static_cast<float>(heuristic(start_, rules.heading_x(), rules.heading_y(), excess));
    l.excess = static_cast<float>(excess);
    l.slack = static_cast<float>(start_slack);
    l.key = LatticeBins::kStartKey;
    l.parent = Store::kNone;
    start_index_ = s;
    store_.push(s);
  }

  [[nodiscard]] SearchOutcome outcome() const noexcept { return outcome_; }

  // One unit: pops the cheapest label; certifies its segment; expands it.
  SearchOutcome unit(const RouteRules<WorldT>& rules) noexcept {
    if (outcome_ != SearchOutcome::kRunning) {
      return outcome_;
    }
    if (store_.empty()) {
      // Only a search that dropped nothing has explored its whole lattice.
      outcome_ = (capacity_hit_ || evicted_any_) ? SearchOutcome::kCapacity : SearchOutcome::kExhausted;
      return outcome_;
    }
    const std::uint16_t i = store_.pop();
    ++rules.work().ops;
    if (i == Store::kGoal) {
      goal_open_ = false;
      goal_closed_ = true;
      outcome_ = SearchOutcome::kFound;
      return outcome_;
    }
    SearchLabel& l = store_[i];
    if (!(l.f < prune_f_)) {
      prune_f_ = 3.0e38F;  // the frontier has reached the last cut: pushes there are needed again
    }
    if (i != start_index_) {
      const Vec3 a = pos(l.parent);
      const Vec3 b = pos(i);
      if (rules.certify(a, b, static_cast<double>(store_[l.parent].slack), static_cast<double>(l.slack)) !=
          SegmentVerdict::kClear) {
        ++rules.work().labels_blocked;
        store_.erase(l.key);
        store_.release(i);
        return outcome_;
      }
    }
    ++rules.work().labels_expanded;
    ++expanded_;
    try_goal(rules, i);
    expand(rules, i);
    if (params_.escalate_after > 0 && expanded_ >= next_escalation_ && escalations_ < params_.max_escalations) {
      escalate(rules);
    }
    return outcome_;
  }

  // The route found (kFound): start, the labels, the dogleg point if any,
  // goal. Returns the number of points, or 0 when it exceeds `cap` (the
  // caller reports capacity). O(route length).
  template <std::size_t N>
  std::size_t path(std::array<Vec3, N>& out, std::array<double, N>& slack, std::size_t cap) const noexcept {
    if (outcome_ != SearchOutcome::kFound) {
      return 0;
    }
    std::size_t n = goal_has_via_ ? 2 : 1;
    std::uint16_t c = goal_parent_;
    for (std::size_t guard = 0; guard < MaxLabels && c != Store::kNone; ++guard) {
      ++n;
      c = store_[c].parent;
    }
    if (c != Store::kNone || n > cap || n > N) {
      return 0;
    }
    out[n - 1] = goal_;
    slack[n - 1] = goal_slack_;
    std::size_t top = n - 1;
    if (goal_has_via_) {
      out[n - 2] = goal_via_;
      slack[n - 2] = goal_via_slack_;
      top = n - 2;
    }
    c = goal_parent_;
    for (std::size_t k = top; k-- > 0;) {
      out[k] = pos(c);
      slack[k] = static_cast<double>(store_[c].slack);
      c = store_[c].parent;
    }
    return n;
  }

  [[nodiscard]] double goal_cost_m() const noexcept { return best_goal_g_; }
  [[nodiscard]] std::size_t labels_in_use() const noexcept { return store_.in_use(); }
  // Label slots used this search, and the explored segment of slot i (a
  // closed label and its parent): for pictures of the search.
  [[nodiscard]] std::size_t slots_used() const noexcept { return store_.slots_used(); }
  bool explored_segment(std::size_t i, Vec3& from, Vec3& to) const noexcept {
    if (i >= store_.slots_used() || i == start_index_) {
      return false;
    }
    const SearchLabel& l = store_[static_cast<std::uint16_t>(i)];
    if (l.state != Store::kClosed || l.parent == Store::kNone) {
      return false;
    }
    from = pos(l.parent);
    to = pos(static_cast<std::uint16_t>(i));
    return true;
  }
  // True when a push found no free slot (evictions could not make room).
  [[nodiscard]] bool capacity_hit() const noexcept { return capacity_hit_; }

 private:
  static constexpr double kInf = 1e300;

  Vec3 pos(std::uint16_t i) const noexcept {
    if (i == start_index_) {
      return start_;
    }
    if (i == Store::kGoal) {
      return goal_;
    }
    const SearchLabel& l = store_[i];
    return Vec3(static_cast<double>(l.x), static_cast<double>(l.y), static_cast<double>(l.z));
  }

  // h = sqrt(H^2 + dz^2) with H = max(turn_bound(...), |dz| / tan theta_hi):
  // the horizontal path must be at least as long as the shortest turn-limited
  // curve to the goal (turn_bound.hpp) and long enough to climb |dz|; the 3-D
  // length is at least sqrt(H^2 + dz^2). (hx, hy): the unit arrival heading;
  // (0, 0) for none (the start without a heading). Also returns the detour
  // the climb limit still demands, max(0, |dz| / tan theta_hi - H_turn).
  double heuristic(const Vec3& p, double hx, double hy, double& excess) const noexcept {
    const Vec3 d = goal_ - p;
    const double adz = std::fabs(d.z());
    if (tan_hi_ <= 0.0 && adz > 0.0) {
      excess = 0.0;
      return kInf;  // level flight only: this altitude never reaches the goal's
    }
    const double hz = (hx == 0.0 && hy == 0.0)
                          ? std::sqrt(d.x() * d.x() + d.y() * d.y())
                          : turn_bound(rho_, cos_beta_hi_, sin_beta_hi_, hx, hy, d.x(), d.y());
    const double need = adz * inv_tan_hi_;
    excess = need > hz ? need - hz : 0.0;
    const double H = need > hz ? need : hz;
    return std::sqrt(H * H + adz * adz);
  }

  // Weight escalation: a search that has expanded escalate_after labels
  // without reaching the goal becomes greedier in place (the weight times
  // escalate_factor, the heap rebuilt), keeping all its work. Bounded:
  // max_escalations times. O(open labels).
  void escalate(const RouteRules<WorldT>& rules) noexcept {
    ++escalations_;
    next_escalation_ = expanded_ + params_.escalate_after;
    const double w_old = weight_;
    weight_ *= params_.escalate_factor;
    prune_f_ = 3.0e38F;  // f values change scale
    store_.reweight(w_old, weight_);
    rules.work().ops += store_.open_count();
  }

  // Makes room by evicting the worst open labels (label_store.hpp); later
  // pushes at or above the cut would only be dropped again, so they are
  // refused at once. Returns false when nothing can be freed.
  // `expanding` is the label whose children are being pushed: it may have no
  // open child yet, and it must survive the collection (its slot would
  // otherwise be reused for its own child).
  bool evict(const RouteRules<WorldT>& rules, std::uint16_t expanding) noexcept {
    // A deep search (few open labels, most slots closed) first frees its dead
    // branches (closed labels no open label descends from; every open label
    // and its ancestry stay); a wide one drops its worst open labels.
    if (store_.open_count() < store_.capacity() / 4 && collect(rules, expanding) >= store_.capacity() / 16) {
      return true;
    }
    float cut_f = 0.0F;
    const std::size_t n = store_.evict_quarter(cut_f);
    rules.work().ops += store_.open_count() + Store::hash_size() / 64;
    if (n > 0) {
      rules.work().labels_evicted += static_cast<std::uint32_t>(n);
      evicted_any_ = true;
      prune_f_ = cut_f < prune_f_ ? cut_f : prune_f_;
      return true;
    }
    return collect(rules, expanding) > 0;
  }

  std::size_t collect(const RouteRules<WorldT>& rules, std::uint16_t expanding) noexcept {
    const std::size_t dead = store_.collect(start_index_, expanding);
    rules.work().ops += store_.slots_used() + store_.open_count() * 4;
    rules.work().labels_collected += static_cast<std::uint32_t>(dead);
    if (dead > 0) {
      evicted_any_ = true;  // the lattice is no longer explored whole
    }
    return dead;
  }

  // ------------------------------------------------------------ pushes
  // A label's position (float, as stored), costs and parent; the key is the
  // caller's (an improved label keeps its own).
  static void set_label(SearchLabel& l, const Vec3& q, double g, double f, double slack, double excess,
                        std::uint16_t parent) noexcept {
    l.x = static_cast<float>(q.x());
    l.y = static_cast<float>(q.y());
    l.z = static_cast<float>(q.z());
    l.g = static_cast<float>(g);
    l.f = static_cast<float>(f);
    l.slack = static_cast<float>(slack);
    l.excess = static_cast<float>(excess);
    l.parent = parent;
  }

  // Pushes the segment parent -> (x, y, z). Positions are stored as float:
  // the limits are re-checked on the rounded point (the lattice aims a hair
  // inside them, so rounding never tips a segment over).
  void push(const RouteRules<WorldT>& rules, double x, double y, double z, double slack, double g,
            std::uint16_t parent, double dx, double dy) noexcept {
    const Vec3 q(static_cast<double>(static_cast<float>(x)), static_cast<double>(static_cast<float>(y)),
                 static_cast<double>(static_cast<float>(z)));
    const Vec3 p = pos(parent);
    const double len = (q - p).norm();
    if (!rules.segment_limits_ok(p, q, len) ||
        (parent == start_index_ ? !rules.start_turn_ok(q) : !rules.turn_ok(pos(store_[parent].parent), p, q))) {
      return;
    }
    g = static_cast<double>(store_[parent].g) + len;
    double excess = 0.0;
    const double h = heuristic(q, dx, dy, excess);
    if (g + h > rules.search_range_m() || !(h < kInf)) {
      return;
    }
    const double f = g + weight_ * h;
    if (!(static_cast<float>(f) < prune_f_)) {
      ++rules.work().labels_pruned;
      return;
    }
    const std::uint32_t key = bins_.key(q.x(), q.y(), q.z(), dx, dy);
    ++rules.work().ops;
    std::uint16_t i = store_.find(key);
    if (i != Store::kNone) {
      SearchLabel& l = store_[i];
      if (!store_.is_open(i) || !(static_cast<float>(f) < l.f)) {
        return;
      }
      set_label(l, q, g, f, slack, excess, parent);
      ++rules.work().labels_improved;
      store_.decreased(i);
      return;
    }
    i = store_.alloc();
    if (i == Store::kNone) {
      if (!evict(rules, parent)) {
        capacity_hit_ = true;
        return;
      }
      i = store_.alloc();
      if (i == Store::kNone) {
        capacity_hit_ = true;
        return;
      }
    }
    SearchLabel& l = store_[i];
    set_label(l, q, g, f, slack, excess, parent);
    l.key = key;
    store_.insert(key, i);
    store_.push(i);
    ++rules.work().labels_pushed;
  }

  void set_goal(double g, std::uint16_t parent, bool via, const Vec3& w, double w_slack) noexcept {
    best_goal_g_ = g;
    goal_parent_ = parent;
    goal_has_via_ = via;
    goal_via_ = w;
    goal_via_slack_ = w_slack;
    SearchLabel& gl = store_[Store::kGoal];
    gl.f = static_cast<float>(g);
    gl.g = gl.f;
    gl.excess = 0.0F;
    if (goal_open_) {
      store_.decreased(Store::kGoal);
    } else {
      goal_open_ = true;
      store_.push(Store::kGoal);
    }
  }

  bool arrival_ok(const RouteRules<WorldT>& rules, const Vec3& from) const noexcept {
    if (!params_.arrival_constrained) {
      return true;
    }
    const double vx = goal_.x() - from.x();
    const double vy = goal_.y() - from.y();
    const double n = std::sqrt(vx * vx + vy * vy);
    return n > 0.0 && vx * params_.arrival_x + vy * params_.arrival_y >= rules.limits().cos_turn(goal_.z()) * n;
  }

  // The direct segment to the goal; when only the climb limit forbids it, a
  // dogleg instead (try_dogleg).
  void try_goal(const RouteRules<WorldT>& rules, std::uint16_t i) noexcept {
    const Vec3 p = pos(i);
    const double len = (goal_ - p).norm();
    const double g = static_cast<double>(store_[i].g) + len;
    if (!(g < best_goal_g_) || g > rules.search_range_m() || goal_closed_) {
      return;
    }
    if (!rules.segment_limits_ok(p, goal_, len)) {
      if (len >= rules.limits().min_segment_m()) {
        try_dogleg(rules, i);
      }
      return;
    }
    if (i == start_index_ ? !rules.start_turn_ok(goal_) : !rules.turn_ok(pos(store_[i].parent), p, goal_)) {
      return;
    }
    if (!arrival_ok(rules, p)) {
      return;
    }
    ++rules.work().goal_links_tried;
    if (rules.certify(p, goal_, static_cast<double>(store_[i].slack), goal_slack_) != SegmentVerdict::kClear) {
      return;
    }
    ++rules.work().goal_links_found;
    set_goal(g, i, false, Vec3{}, 0.0);
  }

  // Climb-limited endgame: two segments p -> w -> goal at one gradient whose
  // horizontal lengths add up to exactly what the climb limit needs, so the
  // route arrives at the goal's altitude at the goal. The points w with
  // |p w| + |w goal| = L lie on an ellipse with foci p and goal: along a
  // direction e from p (cos phi = e . unit(goal - p)), w = p + r e with
  // r = (L^2 - D^2) / (2 (L - D cos phi)). The directions are those the turn
  // at p allows (as for the successors). Cost: up to 2 turn_steps + 1 (or the
  // start fan) candidates with flop-only checks, one terrain evaluation and
  // two certifications for those that pass.
  void try_dogleg(const RouteRules<WorldT>& rules, std::uint16_t i) noexcept {
    const PreparedLimits& lim = rules.limits();
    const Vec3 p = pos(i);
    const double dx = goal_.x() - p.x();
    const double dy = goal_.y() - p.y();
    const double D = std::sqrt(dx * dx + dy * dy);
    const double dz = goal_.z() - p.z();
    const double t = lim.tan_climb(p.z(), goal_.z()) * (1.0 - kInside);
    if (!(D > 0.0) || !(t > 0.0)) {
      return;
    }
    const double L = std::fabs(dz) / t;
    if (!(L > D)) {
      return;
    }
    const double ax = dx / D;
    const double ay = dy / D;
    Directions dir;
    directions(rules, i, dir, false, params_.dogleg_steps);
    const double g0 = static_cast<double>(store_[i].g);
    for (std::size_t k = 0; k < dir.n; ++k) {
      const double ex = dir.x[k];
      const double ey = dir.y[k];
      const double cphi = ex * ax + ey * ay;
      const double r = (L * L - D * D) / (2.0 * (L - D * cphi));
      // Horizontal lengths; the 3-D ones (checked below) are longer by the
      // common gradient's factor.
      const double g3 = std::sqrt(1.0 + (dz / L) * (dz / L));
      if (!(r * g3 >= lim.min_segment_m()) || !((L - r) * g3 >= lim.min_segment_m())) {
        continue;
      }
      const Vec3 w(static_cast<double>(static_cast<float>(p.x() + r * ex)),
                   static_cast<double>(static_cast<float>(p.y() + r * ey)),
                   static_cast<double>(static_cast<float>(p.z() + dz * r / L)));
      if (!rules.world().inside_box(w)) {
        continue;
      }
      const double l1 = (w - p).norm();
      const double l2 = (goal_ - w).norm();
      const double g = g0 + l1 + l2;
      if (!(g < best_goal_g_) || g > rules.search_range_m()) {
        continue;
      }
      if (!rules.segment_limits_ok(p, w, l1) || !rules.segment_limits_ok(w, goal_, l2) ||
          !rules.turn_ok(p, w, goal_) || !arrival_ok(rules, w) ||
          (i == start_index_ ? !rules.start_turn_ok(w) : !rules.turn_ok(pos(store_[i].parent), p, w))) {
        continue;
      }
      const double ws = w.z() - rules.floor_at(w.x(), w.y());
      if (!(ws >= 0.0) || rules.world().in_no_fly(w, rules.margin_m())) {
        continue;
      }
      ++rules.work().goal_links_tried;
      if (rules.certify(p, w, static_cast<double>(store_[i].slack), ws) != SegmentVerdict::kClear ||
          rules.certify(w, goal_, ws, goal_slack_) != SegmentVerdict::kClear) {
        continue;
      }
      ++rules.work().goal_links_found;
      set_goal(g, i, true, w, ws);
    }
  }

  // Directions the turn at label i allows: its arrival direction turned by
  // k/n of its band's turn limit, k = -n..n (n = `steps`, or turn_steps);
  // from a start without a heading, the start fan. With `with_goal`, also the
  // direction to the goal when the turn allows it.
  void directions(const RouteRules<WorldT>& rules, std::uint16_t i, Directions& out, bool with_goal,
                  std::size_t steps = 0) noexcept {
    const PreparedLimits& lim = rules.limits();
    const Vec3 p = pos(i);
    const bool at_start = i == start_index_;
    const double gx = goal_.x() - p.x();
    const double gy = goal_.y() - p.y();
    const double gh = std::sqrt(gx * gx + gy * gy);
    if (at_start && !rules.query().has_start_heading) {
      TurnFan::start_fan(params_.start_fan, params_.fan_phase_rad, out);
      if (with_goal && gh > 0.0) {
        out.add(gx / gh, gy / gh);
      }
      return;
    }
    double ux = 0.0;
    double uy = 0.0;
    if (at_start) {
      ux = rules.heading_x();
      uy = rules.heading_y();
    } else {
      const Vec3 a = pos(store_[i].parent);
      const double dx = p.x() - a.x();
      const double dy = p.y() - a.y();
      const double n = std::sqrt(dx * dx + dy * dy);
      if (!(n > 0.0)) {
        return;
      }
      ux = dx / n;
      uy = dy / n;
    }
    fan_.cone(ux, uy, lim.turn_rad(p.z()), steps > 0 ? steps : params_.turn_steps, out);
    if (with_goal && gh > 0.0 && ux * gx + uy * gy >= lim.cos_turn(p.z()) * gh) {
      out.add(gx / gh, gy / gh);
    }
  }

  void expand(const RouteRules<WorldT>& rules, std::uint16_t i) noexcept {
    const Vec3 p = pos(i);
    const PreparedLimits& lim = rules.limits();
    Directions dir;
    directions(rules, i, dir, true);
    const std::size_t nd = dir.n;
    const double gx = goal_.x() - p.x();
    const double gy = goal_.y() - p.y();
    const double gh = std::sqrt(gx * gx + gy * gy);
    const std::size_t nlen = params_.len_count < 1 ? 1U : (params_.len_count > kMaxLengths ? kMaxLengths : params_.len_count);
    const double g0 = static_cast<double>(store_[i].g);
    const double z = p.z();
    const double z_top = box_.z_max_m;
    for (std::size_t d = 0; d < nd; ++d) {
      for (std::size_t li = 0; li < nlen; ++li) {
        const double h = params_.len_m[li];
        const double qx = p.x() + dir.x[d] * h;
        const double qy = p.y() + dir.y[d] * h;
        if (qx < box_.x_min_m || qx > box_.x_max_m || qy < box_.y_min_m || qy > box_.y_max_m) {
          continue;
        }
        const double t0 = lim.tan_climb(z, z) * (1.0 - kInside);
        std::array<double, 5> zc{};
        std::size_t nz = 0;
        const double up = z + t0 * h;
        const double dn = z - t0 * h;
        const std::uint32_t set = params_.altitude_set;
        // The floor at the end point: when every candidate lies above the
        // bounds grid's floor, that bound serves (slacks become lower
        // bounds, which certification accepts) and no terrain is evaluated.
        double lowest = up;
        if ((set & kAltDown) != 0U || (set & kAltTowardGoal) != 0U) {
          lowest = dn;
        } else {
          if ((set & kAltLevel) != 0U) {
            lowest = z < lowest ? z : lowest;
          }
          if ((set & kAltGoalLine) != 0U) {
            const double rest = gh > h ? gh : h;
            double zl = z + (goal_.z() - z) * h / rest;
            zl = zl > up ? up : (zl < dn ? dn : zl);
            lowest = zl < lowest ? zl : lowest;
          }
        }
        const double fu = rules.floor_bound_at(qx, qy);
        const double fl = lowest >= fu ? fu : rules.floor_at(qx, qy);
        if (fl > z_top) {
          continue;
        }
        if ((set & kAltUp) != 0U) {
          zc[nz++] = up < z_top ? up : z_top;
        }
        if ((set & kAltDown) != 0U) {
          zc[nz++] = dn > fl ? dn : fl;
        }
        if ((set & kAltLevel) != 0U) {
          zc[nz++] = z > fl ? z : fl;
        }
        if ((set & kAltGoalLine) != 0U) {
          const double rest = gh > h ? gh : h;
          double zl = z + (goal_.z() - z) * h / rest;
          zl = zl > up ? up : (zl < dn ? dn : zl);
          zc[nz++] = zl > fl ? zl : fl;
        }
        if ((set & kAltTowardGoal) != 0U) {
          const double zt = goal_.z() > z ? (up < goal_.z() ? up : goal_.z()) : (dn > goal_.z() ? dn : goal_.z());
          zc[nz++] = zt > fl ? zt : fl;
        }
        for (std::size_t k = 0; k < nz; ++k) {
          double zq = zc[k];
          bool dup = false;
          for (std::size_t j = 0; j < k; ++j) {
            dup = dup || std::fabs(zc[j] - zq) < 0.01;
          }
          if (dup || zq < fl || zq > z_top || zq < box_.z_min_m) {
            continue;
          }
          // A segment spanning several bands may allow less climb than the
          // band it starts in: shrink once to the bands it spans.
          const double tc = lim.tan_climb(z, zq) * (1.0 - kInside);
          if (std::fabs(zq - z) > tc * h) {
            zq = zq > z ? z + tc * h : z - tc * h;
            if (zq < fl || zq > z_top || std::fabs(zq - z) > lim.tan_climb(z, zq) * h) {
              continue;
            }
          }
          const Vec3 q(qx, qy, zq);
          if (rules.world().in_no_fly(q, rules.margin_m())) {
            continue;
          }
          const double dzq = zq - z;
          const double len = std::sqrt(h * h + dzq * dzq);
          push(rules, qx, qy, zq, zq - fl, g0 + len, i, dir.x[d], dir.y[d]);
        }
      }
    }
    rules.work().ops += nd * 2;
  }

  LatticeParams params_{};
  LatticeBins bins_{};
  TurnFan fan_{};
  Box box_{};
  Vec3 start_{};
  Vec3 goal_{};
  double goal_slack_ = 0.0;
  double tan_hi_ = 0.0;
  double inv_tan_hi_ = 0.0;
  double rho_ = 0.0;
  double cos_beta_hi_ = 0.0;
  double sin_beta_hi_ = 0.0;
  double weight_ = 0.0;
  std::uint32_t expanded_ = 0;
  std::uint32_t escalations_ = 0;
  std::uint32_t next_escalation_ = 0;
  double best_goal_g_ = 0.0;
  std::uint16_t goal_parent_ = 0;
  bool goal_has_via_ = false;
  Vec3 goal_via_{};
  double goal_via_slack_ = 0.0;
  std::uint16_t start_index_ = 0;
  bool goal_open_ = false;
  bool goal_closed_ = false;
  bool capacity_hit_ = false;
  bool evicted_any_ = false;
  float prune_f_ = 0.0F;  // pushes with f at or above are refused (set by begin() and evictions)
  SearchOutcome outcome_ = SearchOutcome::kRunning;
  Store store_{};
};

}  // namespace planner
