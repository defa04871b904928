#pragma once
// Heading- and altitude-aware A* over a lattice of flyable segments (the
// planner's global search; docs/planner.md section 2).
//
// A label is a point the aircraft can reach: position (x, y, z), the
// direction it arrives in (from its parent), and its 3-D path length g from
// the start. Expanding a label generates the segments the limits allow from
// it, directly (no roadmap to connect, so no edge can be "missing"):
//   * headings: the arrival direction turned by k/n of the turn limit of the
//     label's altitude band, k = -n..n, plus the exact direction to the goal
//     when it lies inside the turn cone; from a start without a heading, a
//     fan of directions plus the goal's;
//   * horizontal lengths: a short and a long one (multiples of l_min, so the
//     3-D length is always >= l_min);
//   * altitudes at the end: the steepest climb and the steepest dive the
//     bands allow, level, and the altitude on the line to the goal's altitude,
//     each raised to the terrain floor at the end point where that is still
//     within the climb limit, and kept inside the box.
// Altitude is therefore part of the search: a climb-limited mission climbs at
// theta_max along whatever horizontal path the search chooses (loops and
// detours included) instead of needing random nodes on its climb cone.
// At every expansion the direct segment to the goal is tried (turn, climb,
// length, clearance); the goal is reached when that label is the cheapest.
//
// Heuristic: h = max(|d|, |dz| sqrt(1 + 1/tan^2 theta_hi)), theta_hi the
// largest climb limit of any band. Every route that keeps the climb limit
// is at least that long (its horizontal length is >= |dz|/tan theta_hi and
// >= the horizontal distance, and each segment is >= the Euclidean distance),
// and h is a norm of the displacement, so it is admissible and consistent.
//
// Labels are merged in bins (cell of the end point, arrival heading, altitude
// band of bin_z_m): a bin keeps its cheapest label (by f = g + w h); a closed
// bin takes no more labels. The clearance of a label's incoming segment is
// certified lazily, when the label is popped; a blocked label frees its bin.
//
// Memory: MaxLabels labels of 32 B plus a 2-byte hash slot pair, heap and
// free-list entry each (see sizeof in docs/planner.md). When every slot is
// used, the open labels with the largest f (about a quarter of the capacity)
// are evicted: open labels are leaves, so no parent is lost. When only closed
// labels remain, the search ends with kCapacity.
//
// Cost of one unit (one pop): at most one certification of the popped
// label's segment, one of its goal segment, and for an expansion up to
// kMaxDirections * 2 end points (one terrain evaluation each) and four
// pushes per end point (a hash probe and a heap sift each). Deterministic:
// no libm (det:: trig, IEEE sqrt), ties broken by label index.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "planner/det_math.hpp"
#include "planner/rules.hpp"
#include "planner/turn_bound.hpp"
#include "planner/vec3.hpp"

namespace planner {

// Lattice of one search attempt (derived by the planner from its
// configuration, the limits and the seed).
// Altitude candidates at a segment's end (LatticeParams::altitude_set bits).
inline constexpr std::uint32_t kAltUp = 1U;          // steepest climb
inline constexpr std::uint32_t kAltDown = 2U;        // steepest dive, not below the floor
inline constexpr std::uint32_t kAltLevel = 4U;       // level
inline constexpr std::uint32_t kAltGoalLine = 8U;    // on the line to the goal's altitude
inline constexpr std::uint32_t kAltTowardGoal = 16U; // steepest toward the goal's altitude, not past it

struct LatticeParams {
  // Horizontal segment lengths, each >= l_min (the 3-D length is then too).
  std::array<double, 3> len_m{};
  std::uint8_t len_count = 0;
  double bin_xy_m = 0.0;
  double bin_z_m = 0.0;
  double offset_x_m = 0.0;  // bin grid offsets (seeded)
  double offset_y_m = 0.0;
  double heading_phase = 0.0;  // fraction of a heading bin, [0, 1) (seeded)
  double fan_phase_rad = 0.0;  // rotation of the start fan (seeded)
  double weight = 1.0;         // f = g + weight * h
  std::uint8_t heading_bins = 24;
  std::uint8_t turn_steps = 2;
  std::uint8_t start_fan = 24;
  std::uint8_t altitude_set = 0x0F;
  std::uint8_t dogleg_steps = 6;  // directions per side of the turn cone tried by the dogleg
  // Arrival constraint at the goal (a backward search: the route's first
  // segment, reversed, must keep the start heading's turn limit): the last
  // segment's horizontal direction v must satisfy v . a >= cos(beta) |v|,
  // beta of the goal's band.
  bool arrival_constrained = false;
  double arrival_x = 0.0;
  double arrival_y = 0.0;
  std::uint32_t escalate_after = 0;  // expansions between weight escalations (0: never)
  double escalate_factor = 1.5;
  std::uint32_t max_escalations = 0;
};


template <std::size_t MaxLabels, class WorldT>
class LatticeSearch {
  static_assert(MaxLabels >= 64 && MaxLabels <= 16000, "label capacity must be 64..16000");

 public:
  static constexpr std::size_t kMaxLabels = MaxLabels;
  // Relative margin inside the turn and climb limits for generated segments
  // (float-rounded end points move a segment's angles by ~1e-7 relative).
  static constexpr double kInside = 1e-5;
  static constexpr std::size_t kMaxTurnSteps = 4;
  static constexpr std::size_t kMaxDirSteps = 12;  // per side, for the dogleg's directions
  static constexpr std::size_t kMaxStartFan = 48;
  static constexpr std::size_t kMaxHeadingBins = 48;
  static constexpr std::size_t kMaxDirections = kMaxStartFan + 1 > 2 * kMaxDirSteps + 2 ? kMaxStartFan + 1
                                                                                         : 2 * kMaxDirSteps + 2;

  constexpr LatticeSearch() noexcept = default;

  // Starts a search from `start` (its slack as from RouteRules::slack_at) to
  // `goal`. Cost O(hash size) (clearing the table).
  void begin(const RouteRules<WorldT>& rules, const LatticeParams& p, double start_slack, double goal_slack,
             std::size_t max_labels) noexcept {
    params_ = p;
    cap_ = max_labels < 64 ? 64 : (max_labels > MaxLabels ? MaxLabels : max_labels);
    start_ = rules.query().start_m;
    goal_ = rules.query().goal_m;
    goal_slack_ = goal_slack;
    const Box& b = rules.world().box();
    box_ = b;
    // Cells: at most 512 per axis (9 bits of the key each); a huge box gets
    // coarser cells rather than aliasing.
    cell_m_ = p.bin_xy_m;
    const double ext = (b.x_max_m - b.x_min_m) > (b.y_max_m - b.y_min_m) ? (b.x_max_m - b.x_min_m)
                                                                           : (b.y_max_m - b.y_min_m);
    if (!(ext / cell_m_ < 500.0)) {
      cell_m_ = ext / 500.0;
    }
    zbin_m_ = p.bin_z_m;
    if (!((b.z_max_m - b.z_min_m) / zbin_m_ < 250.0)) {
      zbin_m_ = (b.z_max_m - b.z_min_m) / 250.0;
    }
    hbins_ = p.heading_bins < 4 ? 4U : (p.heading_bins > kMaxHeadingBins ? static_cast<std::uint32_t>(kMaxHeadingBins) : p.heading_bins);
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
    climb_norm_ = tan_hi_ > 0.0 ? std::sqrt(1.0 + inv_tan_hi_ * inv_tan_hi_) : 0.0;
    for (std::size_t i = 0; i < kHashSize; ++i) {
      hash_[i] = 0;
    }
    used_ = 0;
    free_count_ = 0;
    heap_size_ = 0;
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
    rules.work().ops += kHashSize / 64 + 1;
    // The start label.
    const std::uint16_t s = alloc();
    Label& l = labels_[s];
    l.x = static_cast<float>(start_.x());
    l.y = static_cast<float>(start_.y());
    l.z = static_cast<float>(start_.z());
    l.g = 0.0F;
    double excess = 0.0;
    l.f = static_cast<float>(heuristic(start_, rules.heading_x(), rules.heading_y(), excess));
    l.excess = static_cast<float>(excess);
    l.slack = static_cast<float>(start_slack);
    l.key = kStartKey;
    l.parent = kNone;
    start_index_ = s;
    heap_push(s);
  }

  [[nodiscard]] SearchOutcome outcome() const noexcept { return outcome_; }

  // One unit: pops the cheapest label; certifies its segment; expands it.
  SearchOutcome unit(const RouteRules<WorldT>& rules) noexcept {
    if (outcome_ != SearchOutcome::kRunning) {
      return outcome_;
    }
    if (heap_size_ == 0) {
      // Only a search that dropped nothing has explored its whole lattice.
      outcome_ = (capacity_hit_ || evicted_any_) ? SearchOutcome::kCapacity : SearchOutcome::kExhausted;
      return outcome_;
    }
    const std::uint16_t i = heap_pop();
    ++rules.work().ops;
    if (i == kGoalIndex) {
      goal_open_ = false;
      goal_closed_ = true;
      outcome_ = SearchOutcome::kFound;
      return outcome_;
    }
    Label& l = labels_[i];
    if (i != start_index_) {
      const Vec3 a = pos(l.parent);
      const Vec3 b = pos(i);
      if (rules.certify(a, b, static_cast<double>(labels_[l.parent].slack), static_cast<double>(l.slack)) !=
          SegmentVerdict::kClear) {
        ++rules.work().labels_blocked;
        hash_erase(l.key);
        release(i);
        return outcome_;
      }
    }
    l.state = kClosed;
    ++rules.work().labels_expanded;
    ++expanded_;
    try_goal(rules, i);
    expand(rules, i);
    if (params_.escalate_after > 0 && expanded_ >= next_escalation_ && escalations_ < params_.max_escalations) {
      escalate(rules);
    }
    return outcome_;
  }

  // The route found (kFound): start, the labels, goal. Returns the number of
  // points, or 0 when it exceeds `cap` (the caller reports capacity).
  template <std::size_t N>
  std::size_t path(std::array<Vec3, N>& out, std::array<double, N>& slack, std::size_t cap) const noexcept {
    if (outcome_ != SearchOutcome::kFound) {
      return 0;
    }
    std::size_t n = goal_has_via_ ? 2 : 1;  // the goal and its dogleg point
    std::uint16_t c = goal_parent_;
    for (std::size_t guard = 0; guard < MaxLabels && c != kNone; ++guard) {
      ++n;
      c = labels_[c].parent;
    }
    if (c != kNone || n > cap || n > N) {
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
      slack[k] = static_cast<double>(labels_[c].slack);
      c = labels_[c].parent;
    }
    return n;
  }

  [[nodiscard]] double goal_cost_m() const noexcept { return best_goal_g_; }
  [[nodiscard]] std::size_t labels_in_use() const noexcept { return used_ - free_count_; }
  // Label slots ever used this search, and the explored segment of slot i
  // (a closed label and its parent): for pictures of the search.
  [[nodiscard]] std::size_t slots_used() const noexcept { return used_; }
  bool explored_segment(std::size_t i, Vec3& from, Vec3& to) const noexcept {
    if (i >= used_ || i == start_index_ || labels_[i].state != kClosed || labels_[i].parent == kNone) {
      return false;
    }
    from = pos(labels_[i].parent);
    to = pos(static_cast<std::uint16_t>(i));
    return true;
  }
  // True when a push found no free slot (evictions could not make room).
  [[nodiscard]] bool capacity_hit() const noexcept { return capacity_hit_; }

 private:
  static constexpr std::uint16_t kNone = 0xFFFF;
  static constexpr std::uint16_t kGoalIndex = static_cast<std::uint16_t>(MaxLabels);
  static constexpr std::uint16_t kClosed = 0xFFFF;
  static constexpr std::uint16_t kFreed = 0xFFFE;
  static constexpr std::uint32_t kStartKey = 0xFFFFFFFEU;
  static constexpr double kInf = 1e300;

  static constexpr float kTieInv = 1.0F;  // 1 / (f resolution of the heap order, m)
  static constexpr std::size_t hash_size_for(std::size_t n) noexcept {
    std::size_t s = 64;
    while (2 * s < 3 * n) {  // load <= 2/3 (linear probing, backward-shift deletion)
      s *= 2;
    }
    return s;
  }
  static constexpr std::size_t kHashSize = hash_size_for(MaxLabels);

  struct Label {
    float x = 0.0F;
    float y = 0.0F;
    float z = 0.0F;
    float g = 0.0F;      // 3-D length from the start
    float f = 0.0F;      // g + weight * h
    float slack = 0.0F;  // z - floor at (x, y)
    float excess = 0.0F; // horizontal detour still needed to reach the goal's altitude (m)
    std::uint32_t key = 0;
    std::uint16_t parent = 0;
    std::uint16_t state = 0;  // heap position, or kClosed / kFreed
  };

  Vec3 pos(std::uint16_t i) const noexcept {
    if (i == start_index_) {
      return start_;
    }
    if (i == kGoalIndex) {
      return goal_;
    }
    const Label& l = labels_[i];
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

  // ------------------------------------------------------------ bins
  // A monotone stand-in for the heading angle (the "diamond angle", in [0, 4)),
  // so that binning needs no atan2.
  static double diamond(double dx, double dy) noexcept {
    const double s = std::fabs(dx) + std::fabs(dy);
    if (!(s > 0.0)) {
      return 0.0;
    }
    if (dy >= 0.0) {
      return dx >= 0.0 ? dy / s : 1.0 - dx / s;
    }
    return dx < 0.0 ? 2.0 - dy / s : 3.0 + dx / s;
  }

  std::uint32_t key_of(double x, double y, double z, double dx, double dy) const noexcept {
    auto cell = [](double rel, double size, std::uint32_t n) {
      const double c = rel / size;
      if (!(c > 0.0)) {
        return std::uint32_t{0};
      }
      const auto ci = static_cast<std::uint32_t>(c < static_cast<double>(n - 1) ? c : static_cast<double>(n - 1));
      return ci;
    };
    const std::uint32_t cx = cell(x - box_.x_min_m + params_.offset_x_m, cell_m_, 512U);
    const std::uint32_t cy = cell(y - box_.y_min_m + params_.offset_y_m, cell_m_, 512U);
    const std::uint32_t cz = cell(z - box_.z_min_m, zbin_m_, 256U);
    const double a = diamond(dx, dy) * 0.25 * static_cast<double>(hbins_) + params_.heading_phase;
    auto hb = static_cast<std::uint32_t>(a > 0.0 ? a : 0.0);
    hb %= hbins_;
    return (((cx << 9U) | cy) << 14U) | (hb << 8U) | cz;
  }

  std::size_t hash_slot(std::uint32_t key) const noexcept {
    return static_cast<std::size_t>((key * 0x9E3779B1U) >> 7U) & (kHashSize - 1);
  }

  // Label index of `key`, or kNone.
  std::uint16_t hash_find(std::uint32_t key) const noexcept {
    std::size_t s = hash_slot(key);
    for (std::size_t guard = 0; guard < kHashSize; ++guard) {
      const std::uint16_t e = hash_[s];
      if (e == 0) {
        return kNone;
      }
      if (labels_[e - 1].key == key) {
        return static_cast<std::uint16_t>(e - 1);
      }
      s = (s + 1) & (kHashSize - 1);
    }
    return kNone;
  }

  void hash_insert(std::uint32_t key, std::uint16_t idx) noexcept {
    std::size_t s = hash_slot(key);
    for (std::size_t guard = 0; guard < kHashSize; ++guard) {
      if (hash_[s] == 0) {
        hash_[s] = static_cast<std::uint16_t>(idx + 1);
        return;
      }
      s = (s + 1) & (kHashSize - 1);
    }
  }

  // Linear-probing deletion with backward shift (no tombstones).
  void hash_erase(std::uint32_t key) noexcept {
    std::size_t s = hash_slot(key);
    std::size_t guard = 0;
    for (; guard < kHashSize; ++guard) {
      const std::uint16_t e = hash_[s];
      if (e == 0) {
        return;
      }
      if (labels_[e - 1].key == key) {
        break;
      }
      s = (s + 1) & (kHashSize - 1);
    }
    if (guard == kHashSize) {
      return;
    }
    std::size_t hole = s;
    std::size_t j = s;
    for (std::size_t g2 = 0; g2 < kHashSize; ++g2) {
      j = (j + 1) & (kHashSize - 1);
      const std::uint16_t e = hash_[j];
      if (e == 0) {
        break;
      }
      const std::size_t home = hash_slot(labels_[e - 1].key);
      // Move e into the hole if its home is not cyclically in (hole, j].
      const bool stays = hole <= j ? (home > hole && home <= j) : (home > hole || home <= j);
      if (!stays) {
        hash_[hole] = e;
        hole = j;
      }
    }
    hash_[hole] = 0;
  }

  // ------------------------------------------------------------ slots
  std::uint16_t alloc() noexcept {
    if (free_count_ > 0) {
      return free_[--free_count_];
    }
    if (used_ < cap_) {
      return static_cast<std::uint16_t>(used_++);
    }
    return kNone;
  }
  void release(std::uint16_t i) noexcept {
    labels_[i].state = kFreed;
    free_[free_count_++] = i;
  }

  // ------------------------------------------------------------ heap
  // Order: f in whole metres, then the larger g (deeper first), then the
  // index. Climb- and descent-limited missions have a plateau of equal f
  // (every segment at the climb limit keeps g + h constant); preferring the
  // deeper label follows one climb to its end instead of widening all of them.
  float f_of(std::uint16_t i) const noexcept { return i == kGoalIndex ? goal_f_ : labels_[i].f; }
  float g_of(std::uint16_t i) const noexcept { return i == kGoalIndex ? goal_f_ : labels_[i].g; }
  float excess_of(std::uint16_t i) const noexcept { return i == kGoalIndex ? 0.0F : labels_[i].excess; }
  bool less(std::uint16_t a, std::uint16_t b) const noexcept {
    // f > 0, so truncation is the floor.
    const auto fa = static_cast<std::uint32_t>(f_of(a) * kTieInv);
    const auto fb = static_cast<std::uint32_t>(f_of(b) * kTieInv);
    if (fa != fb) {
      return fa < fb;
    }
    // On a climb plateau, the label with the least detour still to fly is
    // nearest to a route that arrives at the goal's altitude at the goal.
    const float ea = excess_of(a);
    const float eb = excess_of(b);
    if (ea != eb) {
      return ea < eb;
    }
    const float ga = g_of(a);
    const float gb = g_of(b);
    return ga > gb || (ga == gb && a < b);
  }
  void set_pos(std::uint16_t i, std::size_t p) noexcept {
    if (i == kGoalIndex) {
      goal_pos_ = static_cast<std::uint16_t>(p);
    } else {
      labels_[i].state = static_cast<std::uint16_t>(p);
    }
  }
  std::size_t pos_of(std::uint16_t i) const noexcept { return i == kGoalIndex ? goal_pos_ : labels_[i].state; }
  void sift_up(std::size_t k) noexcept {
    const std::uint16_t v = heap_[k];
    for (std::size_t guard = 0; guard < 32 && k > 0; ++guard) {
      const std::size_t p = (k - 1) / 2;
      if (!less(v, heap_[p])) {
        break;
      }
      heap_[k] = heap_[p];
      set_pos(heap_[k], k);
      k = p;
    }
    heap_[k] = v;
    set_pos(v, k);
  }
  void sift_down(std::size_t k) noexcept {
    const std::uint16_t v = heap_[k];
    for (std::size_t guard = 0; guard < 32; ++guard) {
      const std::size_t l = 2 * k + 1;
      if (l >= heap_size_) {
        break;
      }
      std::size_t m = l;
      if (l + 1 < heap_size_ && less(heap_[l + 1], heap_[l])) {
        m = l + 1;
      }
      if (!less(heap_[m], v)) {
        break;
      }
      heap_[k] = heap_[m];
      set_pos(heap_[k], k);
      k = m;
    }
    heap_[k] = v;
    set_pos(v, k);
  }
  void heap_push(std::uint16_t i) noexcept {
    heap_[heap_size_] = i;
    ++heap_size_;
    sift_up(heap_size_ - 1);
  }
  std::uint16_t heap_pop() noexcept {
    const std::uint16_t top = heap_[0];
    --heap_size_;
    if (heap_size_ > 0) {
      heap_[0] = heap_[heap_size_];
      set_pos(heap_[0], 0);
      sift_down(0);
    }
    return top;
  }

  // Weight escalation: a search that has expanded escalate_after labels
  // without reaching the goal becomes greedier in place (f = g + w h with w
  // times escalate_factor, h = (f - g) / w of each open label; heap rebuilt),
  // keeping all its work. Bounded: max_escalations times. O(open labels).
  void escalate(const RouteRules<WorldT>& rules) noexcept {
    ++escalations_;
    next_escalation_ = expanded_ + params_.escalate_after;
    const double w_old = weight_;
    weight_ *= params_.escalate_factor;
    prune_f_ = 3.0e38F;  // f values change scale
    for (std::size_t k = 0; k < heap_size_; ++k) {
      const std::uint16_t i = heap_[k];
      if (i == kGoalIndex) {
        continue;
      }
      Label& l = labels_[i];
      const double h = (static_cast<double>(l.f) - static_cast<double>(l.g)) / w_old;
      l.f = static_cast<float>(static_cast<double>(l.g) + weight_ * h);
    }
    for (std::size_t k = heap_size_ / 2 + 1; k-- > 0;) {
      if (k < heap_size_) {
        sift_down(k);
      }
    }
    rules.work().ops += heap_size_;
  }

  // Frees about a quarter of the capacity by evicting the open labels with
  // the largest f (never the goal). Returns false when nothing is evictable.
  bool evict(const RouteRules<WorldT>& rules) noexcept {
    if (heap_size_ == 0) {
      return false;
    }
    float lo = f_of(heap_[0]);
    float hi = lo;
    for (std::size_t k = 0; k < heap_size_; ++k) {
      const float f = f_of(heap_[k]);
      hi = f > hi ? f : hi;
    }
    constexpr std::size_t kBins = 32;
    std::array<std::uint16_t, kBins> count{};
    const float span = hi - lo;
    auto bin = [&](float f) {
      if (!(span > 0.0F)) {
        return kBins - 1;
      }
      const auto b = static_cast<std::size_t>((f - lo) / span * static_cast<float>(kBins - 1));
      return b < kBins ? b : kBins - 1;
    };
    for (std::size_t k = 0; k < heap_size_; ++k) {
      if (heap_[k] != kGoalIndex) {
        ++count[bin(f_of(heap_[k]))];
      }
    }
    const std::size_t want = cap_ / 4;
    std::size_t take = 0;
    std::size_t cut = kBins;
    while (cut > 1 && take < want) {
      --cut;
      take += count[cut];
    }
    if (take == 0) {
      return false;
    }
    // Labels at or above the cut are what an eviction drops: later pushes
    // there would only be dropped again, so they are refused at once.
    const float cut_f = lo + span * static_cast<float>(cut) / static_cast<float>(kBins - 1);
    prune_f_ = cut_f < prune_f_ ? cut_f : prune_f_;
    std::size_t keep = 0;
    for (std::size_t k = 0; k < heap_size_; ++k) {
      const std::uint16_t i = heap_[k];
      if (i != kGoalIndex && bin(f_of(i)) >= cut) {
        hash_erase(labels_[i].key);
        release(i);
        ++rules.work().labels_evicted;
        evicted_any_ = true;
      } else {
        heap_[keep++] = i;
      }
    }
    heap_size_ = keep;
    for (std::size_t k = 0; k < heap_size_; ++k) {
      set_pos(heap_[k], k);
    }
    for (std::size_t k = heap_size_ / 2 + 1; k-- > 0;) {
      if (k < heap_size_) {
        sift_down(k);
      }
    }
    rules.work().ops += heap_size_ + kHashSize / 64;
    return true;
  }

  // ------------------------------------------------------------ pushes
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
        (parent == start_index_ ? !rules.start_turn_ok(q) : !rules.turn_ok(pos(labels_[parent].parent), p, q))) {
      return;
    }
    g = static_cast<double>(labels_[parent].g) + len;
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
    const std::uint32_t key = key_of(q.x(), q.y(), q.z(), dx, dy);
    ++rules.work().ops;
    std::uint16_t i = hash_find(key);
    if (i != kNone) {
      Label& l = labels_[i];
      if (l.state == kClosed || !(static_cast<float>(f) < l.f)) {
        return;
      }
      l.x = static_cast<float>(q.x());
      l.y = static_cast<float>(q.y());
      l.z = static_cast<float>(q.z());
      l.g = static_cast<float>(g);
      l.f = static_cast<float>(f);
      l.slack = static_cast<float>(slack);
      l.excess = static_cast<float>(excess);
      l.parent = parent;
      ++rules.work().labels_improved;
      sift_up(l.state);
      return;
    }
    i = alloc();
    if (i == kNone) {
      if (!evict(rules)) {
        capacity_hit_ = true;
        return;
      }
      i = alloc();
      if (i == kNone) {
        capacity_hit_ = true;
        return;
      }
    }
    Label& l = labels_[i];
    l.x = static_cast<float>(q.x());
    l.y = static_cast<float>(q.y());
    l.z = static_cast<float>(q.z());
    l.g = static_cast<float>(g);
    l.f = static_cast<float>(f);
    l.slack = static_cast<float>(slack);
    l.excess = static_cast<float>(excess);
    l.key = key;
    l.parent = parent;
    hash_insert(key, i);
    heap_push(i);
    ++rules.work().labels_pushed;
  }

  void set_goal(double g, std::uint16_t parent, bool via, const Vec3& w, double w_slack) noexcept {
    best_goal_g_ = g;
    goal_parent_ = parent;
    goal_has_via_ = via;
    goal_via_ = w;
    goal_via_slack_ = w_slack;
    goal_f_ = static_cast<float>(g);
    if (goal_open_) {
      sift_up(goal_pos_);
    } else {
      goal_open_ = true;
      heap_push(kGoalIndex);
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
    const double g = static_cast<double>(labels_[i].g) + len;
    if (!(g < best_goal_g_) || g > rules.search_range_m() || goal_closed_) {
      return;
    }
    if (!rules.segment_limits_ok(p, goal_, len)) {
      if (len >= rules.limits().min_segment_m()) {
        try_dogleg(rules, i);
      }
      return;
    }
    if (i == start_index_ ? !rules.start_turn_ok(goal_) : !rules.turn_ok(pos(labels_[i].parent), p, goal_)) {
      return;
    }
    if (!arrival_ok(rules, p)) {
      return;
    }
    ++rules.work().goal_links_tried;
    if (rules.certify(p, goal_, static_cast<double>(labels_[i].slack), goal_slack_) != SegmentVerdict::kClear) {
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
    std::array<double, kMaxDirections> ex{};
    std::array<double, kMaxDirections> ey{};
    const std::size_t ne = directions(rules, i, ex, ey, false, params_.dogleg_steps);
    const double g0 = static_cast<double>(labels_[i].g);
    for (std::size_t k = 0; k < ne; ++k) {
      const double cphi = ex[k] * ax + ey[k] * ay;
      const double r = (L * L - D * D) / (2.0 * (L - D * cphi));
      // Horizontal lengths; the 3-D ones (checked below) are longer by the
      // common gradient's factor.
      const double g3 = std::sqrt(1.0 + (dz / L) * (dz / L));
      if (!(r * g3 >= lim.min_segment_m()) || !((L - r) * g3 >= lim.min_segment_m())) {
        continue;
      }
      const Vec3 w(static_cast<double>(static_cast<float>(p.x() + r * ex[k])),
                   static_cast<double>(static_cast<float>(p.y() + r * ey[k])),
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
          (i == start_index_ ? !rules.start_turn_ok(w) : !rules.turn_ok(pos(labels_[i].parent), p, w))) {
        continue;
      }
      const double ws = w.z() - rules.floor_at(w.x(), w.y());
      if (!(ws >= 0.0) || rules.world().in_no_fly(w, rules.margin_m())) {
        continue;
      }
      ++rules.work().goal_links_tried;
      if (rules.certify(p, w, static_cast<double>(labels_[i].slack), ws) != SegmentVerdict::kClear ||
          rules.certify(w, goal_, ws, goal_slack_) != SegmentVerdict::kClear) {
        continue;
      }
      ++rules.work().goal_links_found;
      set_goal(g, i, true, w, ws);
    }
  }

  // Directions the turn at label i allows (unit, horizontal): its arrival
  // direction turned by k/n of the turn limit, k = -n..n; from a start
  // without a heading, the start fan. With `with_goal`, also the direction to
  // the goal when the turn allows it. Returns the count.
  std::size_t directions(const RouteRules<WorldT>& rules, std::uint16_t i, std::array<double, kMaxDirections>& dxs,
                         std::array<double, kMaxDirections>& dys, bool with_goal,
                         std::size_t steps = 0) const noexcept {
    const PreparedLimits& lim = rules.limits();
    const Vec3 p = pos(i);
    const bool at_start = i == start_index_;
    const bool free_heading = at_start && !rules.query().has_start_heading;
    std::size_t nd = 0;
    const double gx = goal_.x() - p.x();
    const double gy = goal_.y() - p.y();
    const double gh = std::sqrt(gx * gx + gy * gy);
    if (free_heading) {
      const std::size_t fan =
          params_.start_fan < 4 ? 4U : (params_.start_fan > kMaxStartFan ? kMaxStartFan : params_.start_fan);
      for (std::size_t k = 0; k < fan; ++k) {
        const double a = params_.fan_phase_rad + 2.0 * det::kPi * static_cast<double>(k) / static_cast<double>(fan);
        dxs[nd] = det::cos(a);
        dys[nd] = det::sin(a);
        ++nd;
      }
      if (with_goal && gh > 0.0) {
        dxs[nd] = gx / gh;
        dys[nd] = gy / gh;
        ++nd;
      }
      return nd;
    }
    double ux = 0.0;
    double uy = 0.0;
    if (at_start) {
      ux = rules.heading_x();
      uy = rules.heading_y();
    } else {
      const Vec3 a = pos(labels_[i].parent);
      const double dx = p.x() - a.x();
      const double dy = p.y() - a.y();
      const double n = std::sqrt(dx * dx + dy * dy);
      if (!(n > 0.0)) {
        return 0;
      }
      ux = dx / n;
      uy = dy / n;
    }
    const double beta = lim.turn_rad(p.z());
    const std::size_t want = steps > 0 ? steps : params_.turn_steps;
    const std::size_t n = want < 1 ? 1U : (want > kMaxDirSteps ? kMaxDirSteps : want);
    for (std::size_t k = 0; k <= 2 * n; ++k) {
      const double a =
          beta * (static_cast<double>(k) - static_cast<double>(n)) / static_cast<double>(n) * (1.0 - kInside);
      const double c = det::cos(a);
      const double sn = det::sin(a);
      dxs[nd] = ux * c - uy * sn;
      dys[nd] = ux * sn + uy * c;
      ++nd;
      if (beta <= 0.0) {
        break;  // straight flight only
      }
    }
    if (with_goal && gh > 0.0 && ux * gx + uy * gy >= lim.cos_turn(p.z()) * gh) {
      dxs[nd] = gx / gh;
      dys[nd] = gy / gh;
      ++nd;
    }
    return nd;
  }

  void expand(const RouteRules<WorldT>& rules, std::uint16_t i) noexcept {
    const Vec3 p = pos(i);
    const PreparedLimits& lim = rules.limits();
    std::array<double, kMaxDirections> dxs{};
    std::array<double, kMaxDirections> dys{};
    const std::size_t nd = directions(rules, i, dxs, dys, true);
    const double gx = goal_.x() - p.x();
    const double gy = goal_.y() - p.y();
    const double gh = std::sqrt(gx * gx + gy * gy);
    const std::size_t nlen = params_.len_count < 1 ? 1U : (params_.len_count > 3 ? 3U : params_.len_count);
    const double g0 = static_cast<double>(labels_[i].g);
    const double z = p.z();
    const double z_top = box_.z_max_m;
    for (std::size_t d = 0; d < nd; ++d) {
      for (std::size_t li = 0; li < nlen; ++li) {
        const double h = params_.len_m[li];
        const double qx = p.x() + dxs[d] * h;
        const double qy = p.y() + dys[d] * h;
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
          push(rules, qx, qy, zq, zq - fl, g0 + len, i, dxs[d], dys[d]);
        }
      }
    }
    rules.work().ops += nd * 2;
  }

  LatticeParams params_{};
  Box box_{};
  Vec3 start_{};
  Vec3 goal_{};
  double goal_slack_ = 0.0;
  double cell_m_ = 0.0;
  double zbin_m_ = 0.0;
  double tan_hi_ = 0.0;
  double inv_tan_hi_ = 0.0;
  double climb_norm_ = 0.0;
  double rho_ = 0.0;
  double weight_ = 1.0;
  std::uint32_t expanded_ = 0;
  std::uint32_t escalations_ = 0;
  std::uint32_t next_escalation_ = 0;
  double cos_beta_hi_ = 1.0;
  double sin_beta_hi_ = 0.0;
  double best_goal_g_ = 0.0;
  float goal_f_ = 0.0F;
  std::uint16_t goal_parent_ = 0;
  bool goal_has_via_ = false;
  Vec3 goal_via_{};
  double goal_via_slack_ = 0.0;
  std::uint16_t goal_pos_ = 0;
  std::uint16_t start_index_ = 0;
  bool goal_open_ = false;
  bool goal_closed_ = false;
  bool capacity_hit_ = false;
  bool evicted_any_ = false;
  float prune_f_ = 3.0e38F;  // pushes with f at or above are refused (set by evictions)
  std::uint32_t hbins_ = 0;
  SearchOutcome outcome_ = SearchOutcome::kRunning;
  std::size_t cap_ = 0;
  std::size_t used_ = 0;
  std::size_t free_count_ = 0;
  std::size_t heap_size_ = 0;
  std::array<Label, MaxLabels> labels_{};
  std::array<std::uint16_t, kHashSize> hash_{};
  std::array<std::uint16_t, MaxLabels + 1> heap_{};
  std::array<std::uint16_t, MaxLabels> free_{};
};

}  // namespace planner
