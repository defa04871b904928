#include "reference/refine.hpp"

#include <algorithm>
#include <cmath>

#include "uavcfg/splitmix64.hpp"

namespace uavref {

namespace {

// Seeded, reproducible everywhere (splitmix64), plus directions.
class Rng : public uavcfg::SplitMix64 {
 public:
  using SplitMix64::SplitMix64;
  // Uniform on the unit sphere (normalised Gaussian by Box-Muller would need
  // log/cos; the rejection method needs only arithmetic).
  Vec3d unit() {
    for (;;) {
      const Vec3d v(2.0 * uniform() - 1.0, 2.0 * uniform() - 1.0, 2.0 * uniform() - 1.0);
      const double n2 = v.squaredNorm();
      if (n2 > 1e-6 && n2 <= 1.0) {
        return v / std::sqrt(n2);
      }
    }
  }
};

class Refiner {
 public:
  Refiner(const Problem& pb, const RefineParams& rp, RefineStats& st, GeoCounters& work, Polyline route)
      : pb_(pb), rp_(rp), st_(st), work_(work), rng_(rp.seed), r_(std::move(route)), cost_(route_length(r_)) {}

  Polyline run() {
    remove_waypoints();
    descend(rp_.initial_step_factor * pb_.limits.min_segment_m);
    for (int round = 0; round < rp_.perturb_rounds && budget(); ++round) {
      if (!perturb()) {
        break;
      }
    }
    return r_;
  }

 private:
  [[nodiscard]] bool budget() const { return st_.moves < rp_.max_moves; }
  [[nodiscard]] std::size_t n() const { return r_.size(); }

  // Segments [s0, s1] and turns at waypoints [t0, t1] of the current route.
  bool local_ok(std::size_t s0, std::size_t s1, std::size_t t0, std::size_t t1) {
    for (std::size_t k = s0; k <= s1; ++k) {
      if (!segment_shape_ok(pb_, r_[k], r_[k + 1], rp_.margins)) {
        return false;
      }
      if (k + 1 + 1 < n() && !inside_box(pb_, r_[k + 1], rp_.margins.box_m)) {
        return false;
      }
    }
    for (std::size_t k = t0; k <= t1; ++k) {
      if (!turn_ok(pb_, r_, k, rp_.margins)) {
        return false;
      }
    }
    for (std::size_t k = s0; k <= s1; ++k) {
      if (!segment_outside_no_fly(pb_, r_[k], r_[k + 1], rp_.margins.clearance_m)) {
        return false;
      }
    }
    for (std::size_t k = s0; k <= s1; ++k) {
      if (!segment_clear(pb_, r_[k], r_[k + 1], rp_.margins.clearance_m, work_)) {
        return false;
      }
    }
    return true;
  }

  // Shift waypoints i..j (1 <= i <= j <= n-2) by d; keep it when shorter and valid.
  bool try_block(std::size_t i, std::size_t j, const Vec3d& d) {
    ++st_.moves;
    const double before = (r_[i] - r_[i - 1]).norm() + (r_[j + 1] - r_[j]).norm();
    const double after = (r_[i] + d - r_[i - 1]).norm() + (r_[j + 1] - r_[j] - d).norm();
    const double delta = after - before;
    if (!(delta < -1e-9) || cost_ + delta > pb_.limits.range_m - rp_.margins.length_m) {
      return false;
    }
    ++st_.checked;
    for (std::size_t k = i; k <= j; ++k) {
      r_[k] += d;
    }
    if (local_ok(i - 1, j, i - 1, std::min(j + 1, n() - 2))) {
      cost_ += delta;
      ++st_.accepted;
      return true;
    }
    for (std::size_t k = i; k <= j; ++k) {
      r_[k] -= d;
    }
    return false;
  }

  // Removes waypoints where the route stays valid without them (the longest
  // run first from each kept waypoint: a greedy shortcut).
  void remove_waypoints() {
    if (!rp_.remove) {
      return;
    }
    bool changed = true;
    while (changed && budget()) {
      changed = false;
      for (std::size_t k = 1; k + 1 < n() && budget(); ++k) {
        // Try to join k-1 directly to m, dropping k..m-1; longest first.
        for (std::size_t m = n() - 1; m > k; --m) {
          ++st_.moves;
          Polyline trial;
          trial.reserve(n() - (m - k));
          trial.insert(trial.end(), r_.begin(), r_.begin() + static_cast<std::ptrdiff_t>(k));
          trial.insert(trial.end(), r_.begin() + static_cast<std::ptrdiff_t>(m), r_.end());
          Polyline saved;
          saved.swap(r_);
          r_ = std::move(trial);
          // New segment k-1 -> k; turns at k-1 and k.
          if (local_ok(k - 1, k - 1, k - 1, std::min(k, n() - 2))) {
            st_.removed += m - k;
            cost_ = route_length(r_);
            changed = true;
            break;
          }
          r_.swap(saved);
        }
      }
    }
  }

  std::vector<Vec3d> directions(std::size_t i, std::size_t j) {
    std::vector<Vec3d> dirs;
    const Vec3d a = r_[i] - r_[i - 1];
    const Vec3d b = r_[j + 1] - r_[j];
    const Vec3d grad = a.normalized() - b.normalized();
    const double gn = grad.norm();
    if (gn > 1e-12) {
      const Vec3d desc = -grad / gn;
      dirs.push_back(desc);
      const Vec3d h(desc.x(), desc.y(), 0.0);
      if (h.norm() > 1e-9) {
        dirs.push_back(h.normalized());
      }
      if (std::fabs(desc.z()) > 1e-9) {
        dirs.emplace_back(0.0, 0.0, desc.z() > 0.0 ? 1.0 : -1.0);
      }
    }
    for (int ax = 0; ax < 3; ++ax) {
      Vec3d e = Vec3d::Zero();
      e[ax] = 1.0;
      dirs.push_back(e);
      dirs.push_back(-e);
    }
    for (int k = 0; k < rp_.random_directions; ++k) {
      dirs.push_back(rng_.unit());
    }
    // Only directions along which the length decreases to first order.
    std::vector<Vec3d> out;
    for (const Vec3d& d : dirs) {
      if (d.dot(grad) < -1e-12) {
        out.push_back(d);
      }
    }
    return out;
  }

  // One sweep over all blocks at one step size; true if anything improved.
  bool sweep(double step) {
    bool improved = false;
    for (int bs = 1; bs <= rp_.max_block; ++bs) {
      const auto block = static_cast<std::size_t>(bs);
      for (std::size_t i = 1; i + block < n() && budget(); ++i) {
        const std::size_t j = i + block - 1;
        for (const Vec3d& d : directions(i, j)) {
          double s = step;
          int repeats = 0;
          while (budget() && try_block(i, j, s * d)) {
            improved = true;
            if (++repeats >= 6) {
              break;
            }
            s *= 2.0;
          }
        }
      }
    }
    return improved;
  }

  void descend(double step0) {
    double step = std::max(step0, rp_.min_step_m);
    while (budget()) {
      int passes = 0;
      while (budget() && sweep(step) && ++passes < 50) {
      }
      remove_waypoints();
      if (step <= rp_.min_step_m) {
        break;
      }
      step = std::max(rp_.min_step_m, step * rp_.step_shrink);
    }
    cost_ = route_length(r_);
  }

  // Perturbations in a fixed order; keeps the first that ends shorter after a
  // descent. False when none helped.
  bool perturb() {
    const double lmin = pb_.limits.min_segment_m;
    bool any = false;
    for (std::size_t k = 0; k + 1 < n() && budget(); ++k) {
      // (a) Split a long segment at its midpoint.
      if ((r_[k + 1] - r_[k]).norm() >= 2.0 * (lmin + rp_.margins.length_m) * (1.0 + 1e-6)) {
        Polyline trial = r_;
        trial.insert(trial.begin() + static_cast<std::ptrdiff_t>(k + 1), 0.5 * (r_[k] + r_[k + 1]));
        any = try_perturbation(std::move(trial)) || any;
      }
      // (b) Split the corner at waypoint k+1 into two points on its segments.
      const std::size_t c = k + 1;
      if (c + 1 < n()) {
        const Vec3d u_in = (r_[c] - r_[c - 1]).normalized();
        const Vec3d u_out = (r_[c + 1] - r_[c]).normalized();
        const double cos_half = std::max(0.2, 0.5 * (u_in + u_out).norm());
        const double a = 0.5 * lmin / cos_half * (1.0 + 1e-4);
        if ((r_[c] - r_[c - 1]).norm() > a + lmin && (r_[c + 1] - r_[c]).norm() > a + lmin) {
          Polyline trial = r_;
          trial[c] = r_[c] - a * u_in;
          trial.insert(trial.begin() + static_cast<std::ptrdiff_t>(c + 1), r_[c] + a * u_out);
          any = try_perturbation(std::move(trial)) || any;
        }
      }
    }
    return any;
  }

  bool try_perturbation(Polyline trial) {
    ++st_.perturbations;
    GeoCounters tmp;
    if (!route_ok(pb_, trial, rp_.margins, tmp)) {
      work_.terrain_evals += tmp.terrain_evals;
      return false;
    }
    work_.terrain_evals += tmp.terrain_evals;
    const Polyline saved = r_;
    const double saved_cost = route_length(saved);
    r_ = std::move(trial);
    cost_ = route_length(r_);
    descend(0.125 * pb_.limits.min_segment_m);
    if (cost_ < saved_cost - 1e-6) {
      ++st_.perturbations_kept;
      return true;
    }
    r_ = saved;
    cost_ = saved_cost;
    return false;
  }

  const Problem& pb_;
  const RefineParams& rp_;
  RefineStats& st_;
  GeoCounters& work_;
  Rng rng_;
  Polyline r_;
  double cost_;
};

}  // namespace

Polyline refine_route(const Problem& pb, Polyline route, const RefineParams& rp, RefineStats& stats,
                      GeoCounters& work) {
  if (route.size() < 3) {
    return route;
  }
  Refiner r(pb, rp, stats, work, std::move(route));
  return r.run();
}

}  // namespace uavref
