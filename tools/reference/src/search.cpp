#include "reference/search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <queue>

namespace uavref {

double cost_to_go_bound(const Problem& pb, const Vec3d& p) {
  return std::max((pb.goal - p).norm(), pb.vertical_cost(p.z(), pb.goal.z()));
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Node {
  Vec3d p;
  double g = 0.0;
  double psi = 0.0;      // heading of the segment that ends here
  bool has_psi = false;  // false only at a start without heading
  std::uint32_t parent = 0;
};

struct OpenEntry {
  std::int64_t f_bucket;  // f in whole centimetres: near-ties prefer depth
  double g;
  std::uint32_t idx;
};
struct OpenOrder {
  bool operator()(const OpenEntry& a, const OpenEntry& b) const {
    if (a.f_bucket != b.f_bucket) {
      return a.f_bucket > b.f_bucket;
    }
    if (a.g != b.g) {
      return a.g < b.g;  // deeper first
    }
    return a.idx > b.idx;
  }
};

// Open-addressing table bin -> (best g so far, closed). Lookups only: the
// result never depends on its layout.
class BinTable {
 public:
  struct Slot {
    std::uint64_t key = 0;
    double best_g = kInf;
    bool used = false;
    bool closed = false;
  };
  BinTable() : slots_(1U << 16U) {}
  Slot& at(std::uint64_t key) {
    if (2 * (count_ + 1) > slots_.size()) {
      grow();
    }
    return place(key);
  }
  [[nodiscard]] std::size_t size() const { return count_; }

 private:
  Slot& place(std::uint64_t key) {
    std::size_t i = hash(key) & (slots_.size() - 1);
    while (slots_[i].used && slots_[i].key != key) {
      i = (i + 1) & (slots_.size() - 1);
    }
    if (!slots_[i].used) {
      slots_[i].used = true;
      slots_[i].key = key;
      ++count_;
    }
    return slots_[i];
  }
  static std::size_t hash(std::uint64_t k) {
    k ^= k >> 33U;
    k *= 0xff51afd7ed558ccdULL;
    k ^= k >> 33U;
    k *= 0xc4ceb9fe1a85ec53ULL;
    k ^= k >> 33U;
    return static_cast<std::size_t>(k);
  }
  void grow() {
    std::vector<Slot> old(slots_.size() * 2);
    old.swap(slots_);
    count_ = 0;
    for (const Slot& s : old) {
      if (s.used) {
        Slot& n = place(s.key);
        n.best_g = s.best_g;
        n.closed = s.closed;
      }
    }
  }
  std::vector<Slot> slots_;
  std::size_t count_ = 0;
};

}  // namespace

SearchResult hybrid_astar(const Problem& pb, const SearchParams& sp, GeoCounters& work) {
  SearchResult out;
  const double lmin = pb.limits.min_segment_m;
  const double bxy = std::max(1.0, sp.xy_bin_factor * lmin);
  const double bh = sp.heading_bin_deg * std::numbers::pi / 180.0;
  const double bz = std::max(0.5, sp.z_bin_m);
  const double off = sp.grid_offset;
  const Margins& mg = sp.margins;
  const double margin = mg.clearance_m;

  auto bin_key = [&](const Vec3d& p, double psi, bool has_psi) {
    const auto ix = static_cast<std::int64_t>(std::floor((p.x() - pb.box.x_min_m) / bxy + off));
    const auto iy = static_cast<std::int64_t>(std::floor((p.y() - pb.box.y_min_m) / bxy + off));
    const auto iz = static_cast<std::int64_t>(std::floor((p.z() - pb.box.z_min_m) / bz + off));
    std::int64_t ih = 0;
    if (has_psi) {
      double a = std::fmod(psi, 2.0 * std::numbers::pi);
      if (a < 0.0) {
        a += 2.0 * std::numbers::pi;
      }
      ih = 1 + static_cast<std::int64_t>(std::floor(a / bh + off));
    }
    // 16 bits per field is plenty (a 10 km box at 1/4 of 500 m is 80 bins).
    auto u = [](std::int64_t v) { return static_cast<std::uint64_t>(v + 32768) & 0xFFFFU; };
    return (u(ix) << 48U) | (u(iy) << 32U) | (u(iz) << 16U) | u(ih);
  };

  std::vector<Node> nodes;
  nodes.reserve(std::min<std::size_t>(sp.max_nodes, 1U << 20U));
  std::priority_queue<OpenEntry, std::vector<OpenEntry>, OpenOrder> open;
  BinTable bins;

  const double w = sp.heuristic_weight;
  auto push = [&](const Node& n) {
    const double f = n.g + w * cost_to_go_bound(pb, n.p);
    nodes.push_back(n);
    const auto idx = static_cast<std::uint32_t>(nodes.size() - 1);
    open.push({static_cast<std::int64_t>(std::floor(f * 100.0)), n.g, idx});
    ++out.pushes;
  };

  Node start;
  start.p = pb.start;
  start.has_psi = pb.has_start_heading;
  start.psi = pb.start_heading_rad;
  start.parent = std::numeric_limits<std::uint32_t>::max();
  push(start);
  bins.at(bin_key(start.p, start.psi, start.has_psi)).best_g = 0.0;

  double best = sp.upper_bound_m;
  // Candidates: (cost, node index of the last waypoint before the goal).
  std::vector<std::pair<double, std::uint32_t>> cands;

  auto prune_cost = [&]() { return best < kInf ? best * (1.0 + sp.keep_slack) : kInf; };

  while (!open.empty()) {
    if (out.expansions >= sp.max_expansions || nodes.size() >= sp.max_nodes) {
      break;
    }
    const OpenEntry top = open.top();
    open.pop();
    const Node cur = nodes[top.idx];
    const double f_cur = cur.g + cost_to_go_bound(pb, cur.p);  // the admissible f, for pruning
    if (f_cur >= prune_cost()) {
      if (w <= 1.0) {  // best-first on the admissible f: nothing left can beat the best by the slack
        out.converged = true;
        break;
      }
      continue;
    }
    BinTable::Slot& slot = bins.at(bin_key(cur.p, cur.psi, cur.has_psi));
    if (slot.closed || cur.g > slot.best_g) {
      continue;
    }
    slot.closed = true;
    ++out.expansions;

    // Tests use the margins; primitives are made twice as far inside, so that
    // rounding never pushes a primitive at a limit outside it.
    const double beta_test = pb.beta_at(cur.p.z()) - mg.angle_rad;
    const double beta = pb.beta_at(cur.p.z()) - 2.0 * mg.angle_rad;
    // Direct connection to the goal.
    {
      const double d = (pb.goal - cur.p).norm();
      const double total = cur.g + d;
      if (total < prune_cost() && total <= pb.limits.range_m - mg.length_m) {
        bool turn_fine = true;
        if (cur.has_psi) {
          turn_fine = std::fabs(wrap_pi(heading_of(cur.p, pb.goal) - cur.psi)) <= beta_test;
        }
        if (turn_fine && segment_shape_ok(pb, cur.p, pb.goal, mg)) {
          ++out.goal_tests;
          if (segment_outside_no_fly(pb, cur.p, pb.goal, margin) &&
              segment_clear(pb, cur.p, pb.goal, margin, work)) {
            cands.emplace_back(total, top.idx);
            best = std::min(best, total);
          }
        }
      }
    }

    // Headings of the next segment.
    std::vector<double> headings;
    if (cur.has_psi) {
      for (int k = -sp.turn_steps; k <= sp.turn_steps; ++k) {
        headings.push_back(cur.psi + beta * static_cast<double>(k) / static_cast<double>(sp.turn_steps));
      }
    } else {
      for (int k = 0; k < sp.free_start_headings; ++k) {
        headings.push_back(2.0 * std::numbers::pi * static_cast<double>(k) /
                           static_cast<double>(sp.free_start_headings));
      }
      headings.push_back(heading_of(cur.p, pb.goal));
    }
    const double theta_here = pb.theta_span(cur.p.z(), cur.p.z()) - 2.0 * mg.angle_rad;
    const double tan_here = theta_here > 0.0 ? std::tan(theta_here) : 0.0;
    const double dgoal_h = std::hypot(pb.goal.x() - cur.p.x(), pb.goal.y() - cur.p.y());
    std::vector<double> dzs;
    for (double psi : headings) {
      const double cx = std::cos(psi);
      const double cy = std::sin(psi);
      for (double lf : sp.length_factors) {
        const double len_h = lf * lmin * (1.0 + 1e-6) + 2.0 * mg.length_m;
        const double nx = cur.p.x() + len_h * cx;
        const double ny = cur.p.y() + len_h * cy;
        if (nx < pb.box.x_min_m + mg.box_m || nx > pb.box.x_max_m - mg.box_m || ny < pb.box.y_min_m + mg.box_m ||
            ny > pb.box.y_max_m - mg.box_m) {
          continue;
        }
        dzs.clear();
        for (double cf : sp.climb_fractions) {
          dzs.push_back(cf * tan_here * len_h);
        }
        if (sp.aim_goal_altitude) {
          const double aim = (pb.goal.z() - cur.p.z()) * len_h / std::max(len_h, dgoal_h);
          dzs.push_back(std::clamp(aim, -tan_here * len_h, tan_here * len_h));
        }
        std::sort(dzs.begin(), dzs.end());
        double last_dz = kInf;
        for (double dz : dzs) {
          if (std::fabs(dz - last_dz) < 1e-6) {
            continue;
          }
          last_dz = dz;
          double nz = std::clamp(cur.p.z() + dz, pb.box.z_min_m + mg.box_m, pb.box.z_max_m - mg.box_m);
          // Band tables: the segment's limit is the smallest over the bands it spans.
          const double th = pb.theta_span(cur.p.z(), nz) - 2.0 * mg.angle_rad;
          const double tmax = th > 0.0 ? std::tan(th) * len_h : 0.0;
          if (std::fabs(nz - cur.p.z()) > tmax) {
            nz = cur.p.z() + std::copysign(tmax, nz - cur.p.z());
          }
          Node nn;
          nn.p = Vec3d(nx, ny, nz);
          nn.psi = psi;
          nn.has_psi = true;
          nn.parent = top.idx;
          nn.g = cur.g + (nn.p - cur.p).norm();
          const double f = nn.g + cost_to_go_bound(pb, nn.p);
          if (f >= prune_cost() || f > pb.limits.range_m) {
            continue;
          }
          if (!point_free(pb, nn.p, margin)) {
            continue;
          }
          BinTable::Slot& s = bins.at(bin_key(nn.p, nn.psi, true));
          if (s.closed || s.best_g <= nn.g) {
            continue;
          }
          if (!segment_ok(pb, cur.p, nn.p, mg, work)) {
            continue;
          }
          s.best_g = nn.g;
          push(nn);
        }
      }
    }
  }
  out.exhausted = open.empty() && !out.converged;
  out.nodes = nodes.size();

  // Best candidates first (ties by node index: deterministic).
  std::sort(cands.begin(), cands.end());
  for (const auto& [cost, idx] : cands) {
    if (out.candidates.size() >= sp.max_candidates || cost > prune_cost()) {
      break;
    }
    Candidate c;
    c.cost_m = cost;
    c.route.push_back(pb.goal);
    for (std::uint32_t i = idx; i != std::numeric_limits<std::uint32_t>::max(); i = nodes[i].parent) {
      c.route.push_back(nodes[i].p);
    }
    std::reverse(c.route.begin(), c.route.end());
    c.route.front() = pb.start;
    out.candidates.push_back(std::move(c));
  }
  return out;
}

}  // namespace uavref
