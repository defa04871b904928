#include "reference/polish.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace uavref {

namespace {

using Mat3 = Eigen::Matrix3d;
constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

// A vector argument u = c0 P_i0 + c1 P_i1 of a constraint (i1 may be kNone).
struct Arg {
  std::size_t i0 = kNone;
  double c0 = 0.0;
  std::size_t i1 = kNone;
  double c1 = 0.0;
};

// A smooth function of one or two vector arguments: value, gradient and
// Hessian with respect to the arguments.
struct Term {
  Term() {
    for (auto& row : h) {
      for (Mat3& m : row) {
        m.setZero();
      }
    }
  }
  int nargs = 1;
  std::array<Arg, 2> arg{};
  double g = 0.0;
  std::array<Vec3d, 2> gu{Vec3d::Zero(), Vec3d::Zero()};
  std::array<std::array<Mat3, 2>, 2> h;
};

struct Sample {
  std::size_t seg;
  double t;
  double need;  // required value of the sampled quantity
};
struct ZoneSample {
  std::size_t seg;
  double t;
  std::size_t zone;
  bool radial;  // true: stay outside radius `need`; false: stay above altitude `need`
  double need;
};

// The constraint set of one barrier level (built from the current route).
struct Plan {
  std::vector<double> tan_theta;   // per segment
  std::vector<double> cos_beta;    // per waypoint (0 = start heading, used only with one)
  std::vector<Sample> clearance;
  std::vector<ZoneSample> zones;
  double l_min = 0.0;
  double range = 0.0;
  Vec3d heading = Vec3d::Zero();  // start heading as a unit vector (z = 0)
};

class Polisher {
 public:
  Polisher(const Problem& pb, const PolishParams& pp, PolishStats& st, GeoCounters& work)
      : pb_(pb), pp_(pp), st_(st), work_(work) {}

  Polyline run(const Polyline& input) {
    const std::size_t n = input.size();
    if (n < 3) {
      return input;
    }
    nvar_ = 3 * (n - 2);
    Polyline p = input;
    double mu = pp_.mu0;
    bool started = false;
    while (mu >= pp_.mu_min) {
      Plan plan = build_plan(p);
      double phi = 0.0;
      // Constraints the start does not satisfy strictly are shifted by their
      // deficit (the acceptance test at the end has the last word).
      calibrating_ = true;
      shifts_.clear();
      const bool inside = evaluate(p, plan, mu, false, phi);
      calibrating_ = false;
      if (!inside || !evaluate(p, plan, mu, false, phi)) {
        break;  // an exact limit fails: keep what we have
      }
      started = true;
      for (int it = 0; it < pp_.max_newton_per_mu; ++it) {
        if (!newton_step(p, plan, mu)) {
          break;
        }
      }
      mu *= pp_.mu_factor;
    }
    st_.started = started;
    const double before = route_length(input);
    if (started && route_length(p) < before - 1e-9 && route_ok(pb_, p, pp_.accept_margins, work_)) {
      st_.improved = true;
      return p;
    }
    return input;
  }

 private:
  [[nodiscard]] std::size_t var_of(std::size_t point, std::size_t n) const {
    return point >= 1 && point + 1 < n ? 3 * (point - 1) : kNone;
  }

  // Clearance samples of segment k: a sample's own requirement is the
  // clearance margin plus the largest dip the curvature bound allows between it
  // and its neighbours (K w^2 / 8), so the samples prove the whole segment.
  // Intervals are bisected until that dip is at most half the slack the route
  // has there now (or the interval is sample_min_m long): dense only near the
  // tangencies, and the start is strictly inside wherever it has any slack.
  void add_clearance_samples(Plan& plan, const Polyline& p, std::size_t k, double horiz, double kcurv) const {
    const Vec3d& a = p[k];
    const Vec3d& b = p[k + 1];
    const double base = pb_.clearance_m + pp_.margins.clearance_m;
    auto slack = [&](double t) {
      const Vec3d q = a + t * (b - a);
      return q.z() - pb_.terrain(q.x(), q.y()) - base;
    };
    std::vector<std::pair<double, double>> pts;  // (t, slack), increasing t
    const auto n0 = static_cast<std::size_t>(std::ceil(horiz / pp_.sample_max_m)) + 1;
    for (std::size_t i = 0; i <= n0; ++i) {
      const double t = static_cast<double>(i) / static_cast<double>(n0);
      pts.emplace_back(t, slack(t));
    }
    const double tmin = horiz > 0.0 ? pp_.sample_min_m / horiz : 1.0;
    std::vector<std::pair<double, double>> out;
    out.push_back(pts.front());
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
      // Depth-first bisection of [pts[i], pts[i+1]].
      std::vector<std::pair<std::pair<double, double>, std::pair<double, double>>> st{{pts[i], pts[i + 1]}};
      while (!st.empty()) {
        const auto [lo, hi] = st.back();
        st.pop_back();
        const double w = (hi.first - lo.first) * horiz;
        const double dip = kcurv * w * w / 8.0;
        const double room = 0.5 * std::max(0.0, std::min(lo.second, hi.second));
        if (dip <= room || hi.first - lo.first <= tmin || out.size() > 20000) {
          out.push_back(hi);
          continue;
        }
        const double tm = 0.5 * (lo.first + hi.first);
        const std::pair<double, double> mid{tm, slack(tm)};
        st.push_back({mid, hi});
        st.push_back({lo, mid});
      }
    }
    for (std::size_t i = 0; i < out.size(); ++i) {
      double dip = 0.0;
      for (std::size_t j : {i == 0 ? i : i - 1, i}) {
        if (j + 1 < out.size()) {
          const double w = (out[j + 1].first - out[j].first) * horiz;
          dip = std::max(dip, kcurv * w * w / 8.0);
        }
      }
      plan.clearance.push_back({k, out[i].first, base + dip});
    }
  }

  Plan build_plan(const Polyline& p) const {
    Plan plan;
    const std::size_t n = p.size();
    const Margins& m = pp_.margins;
    plan.l_min = pb_.limits.min_segment_m + m.length_m;
    plan.range = pb_.limits.range_m - m.length_m;
    plan.heading = Vec3d(std::cos(pb_.start_heading_rad), std::sin(pb_.start_heading_rad), 0.0);
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const double th = pb_.theta_span(p[k].z(), p[k + 1].z()) - m.angle_rad;
      plan.tan_theta.push_back(th > 0.0 ? std::tan(th) : 0.0);
    }
    for (std::size_t k = 0; k + 1 < n; ++k) {
      plan.cos_beta.push_back(std::cos(std::max(0.0, pb_.beta_at(p[k].z()) - m.angle_rad)));
    }
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const Vec3d& a = p[k];
      const Vec3d& b = p[k + 1];
      const double ex = b.x() - a.x();
      const double ey = b.y() - a.y();
      const double horiz = std::hypot(ex, ey);
      // Curvature of the terrain along the segment's line (per metre^2);
      // 1.5x because the segment moves a little during the level.
      double kcurv = terrain_curvature_along(pb_, a, ex, ey, horiz);
      kcurv *= 1.5;
      add_clearance_samples(plan, p, k, horiz, kcurv);
      // No-fly zones near the segment.
      for (std::size_t zi = 0; zi < pb_.zones.size(); ++zi) {
        const planner::NoFlyZone& z = pb_.zones[zi];
        const double r = z.radius_m + m.clearance_m;
        double tc = horiz > 0.0 ? ((z.x_m - a.x()) * ex + (z.y_m - a.y()) * ey) / (horiz * horiz) : 0.0;
        tc = std::clamp(tc, 0.0, 1.0);
        if (std::hypot(a.x() + tc * ex - z.x_m, a.y() + tc * ey - z.y_m) > r + 300.0) {
          continue;
        }
        const double wz = std::clamp(std::sqrt(8.0 * r * pp_.sample_gap_m), 0.5, 50.0);
        const auto nz = static_cast<std::size_t>(std::ceil(horiz / wz)) + 1;
        const double slope = horiz > 0.0 ? std::fabs(b.z() - a.z()) / horiz : 0.0;
        const double wzr = horiz / static_cast<double>(nz);
        for (std::size_t i = 0; i <= nz; ++i) {
          const double t = static_cast<double>(i) / static_cast<double>(nz);
          const Vec3d q = a + t * (b - a);
          const double d = std::hypot(q.x() - z.x_m, q.y() - z.y_m);
          const double need_r = r + wzr * wzr / (8.0 * r);
          if (d > need_r) {
            plan.zones.push_back({k, t, zi, true, need_r});
          } else {
            plan.zones.push_back({k, t, zi, false, z.top_m + m.clearance_m + slope * wzr});
          }
        }
      }
    }
    return plan;
  }

  // Adds f's contribution: G += wg * grad f; H += wo * grad f grad f^T + wh * hess f.
  void add(const Term& t, std::size_t n, double wg, double wo, double wh, Eigen::VectorXd* G,
           Eigen::MatrixXd* H) const {
    // Point gradients (merge repeated points).
    std::array<std::size_t, 4> pts{};
    std::array<Vec3d, 4> pg{};
    int np = 0;
    auto acc = [&](std::size_t pt, const Vec3d& g) {
      if (var_of(pt, n) == kNone) {
        return;
      }
      for (int i = 0; i < np; ++i) {
        if (pts[i] == pt) {
          pg[i] += g;
          return;
        }
      }
      pts[np] = pt;
      pg[np] = g;
      ++np;
    };
    for (int a = 0; a < t.nargs; ++a) {
      acc(t.arg[a].i0, t.arg[a].c0 * t.gu[a]);
      if (t.arg[a].i1 != kNone) {
        acc(t.arg[a].i1, t.arg[a].c1 * t.gu[a]);
      }
    }
    for (int i = 0; i < np; ++i) {
      G->segment<3>(static_cast<Eigen::Index>(var_of(pts[i], n))) += wg * pg[i];
    }
    if (wo != 0.0) {
      for (int i = 0; i < np; ++i) {
        for (int j = 0; j < np; ++j) {
          H->block<3, 3>(static_cast<Eigen::Index>(var_of(pts[i], n)), static_cast<Eigen::Index>(var_of(pts[j], n))) +=
              wo * pg[i] * pg[j].transpose();
        }
      }
    }
    if (wh != 0.0) {
      for (int a = 0; a < t.nargs; ++a) {
        for (int b = 0; b < t.nargs; ++b) {
          const std::array<std::pair<std::size_t, double>, 2> pa{{{t.arg[a].i0, t.arg[a].c0}, {t.arg[a].i1, t.arg[a].c1}}};
          const std::array<std::pair<std::size_t, double>, 2> pbb{{{t.arg[b].i0, t.arg[b].c0}, {t.arg[b].i1, t.arg[b].c1}}};
          for (const auto& [ia, ca] : pa) {
            if (ia == kNone || var_of(ia, n) == kNone) {
              continue;
            }
            for (const auto& [ib, cb] : pbb) {
              if (ib == kNone || var_of(ib, n) == kNone) {
                continue;
              }
              H->block<3, 3>(static_cast<Eigen::Index>(var_of(ia, n)), static_cast<Eigen::Index>(var_of(ib, n))) +=
                  wh * ca * cb * t.h[a][b];
            }
          }
        }
      }
    }
  }

  static Arg seg_arg(std::size_t k) { return Arg{k + 1, 1.0, k, -1.0}; }
  static Arg point_on(std::size_t k, double t) { return Arg{k, 1.0 - t, k + 1, t}; }

  static Vec3d eval_arg(const Polyline& p, const Arg& a) {
    Vec3d v = a.c0 * p[a.i0];
    if (a.i1 != kNone) {
      v += a.c1 * p[a.i1];
    }
    return v;
  }

  // phi = length - mu sum log g; false when some g <= 0 or an exact limit fails.
  bool evaluate(const Polyline& p, const Plan& plan, double mu, bool derivs, double& phi,
                Eigen::VectorXd* G = nullptr, Eigen::MatrixXd* H = nullptr) {
    const std::size_t n = p.size();
    if (derivs) {
      G->setZero(static_cast<Eigen::Index>(nvar_));
      H->setZero(static_cast<Eigen::Index>(nvar_), static_cast<Eigen::Index>(nvar_));
    }
    // Exact tests first (bands may change the limits as waypoints move).
    for (std::size_t k = 0; k + 1 < n; ++k) {
      if (!segment_shape_ok(pb_, p[k], p[k + 1], pp_.accept_margins) || !turn_ok(pb_, p, k, pp_.accept_margins)) {
        return false;
      }
    }
    phi = 0.0;
    double barrier = 0.0;
    std::size_t count = 0;
    bool ok = true;
    auto use = [&](Term t) {
      if (calibrating_) {
        shifts_.push_back(t.g > 0.0 ? 0.0 : -t.g + 1e-9 * (1.0 + std::fabs(t.g)));
      }
      t.g += count < shifts_.size() ? shifts_[count] : 0.0;
      if (!(t.g > 0.0)) {
        ok = false;
        return;
      }
      ++count;
      barrier += std::log(t.g);
      if (derivs) {
        add(t, n, -mu / t.g, mu / (t.g * t.g), -mu / t.g, G, H);
      }
    };
    // Length (objective) and l_min; climb.
    double length = 0.0;
    Eigen::VectorXd len_grad;
    Eigen::MatrixXd len_hess;
    if (derivs) {
      len_grad.setZero(static_cast<Eigen::Index>(nvar_));
      len_hess.setZero(static_cast<Eigen::Index>(nvar_), static_cast<Eigen::Index>(nvar_));
    }
    for (std::size_t k = 0; k + 1 < n && ok; ++k) {
      const Vec3d d = p[k + 1] - p[k];
      const double L = d.norm();
      length += L;
      Term t;
      t.arg[0] = seg_arg(k);
      t.gu[0] = d / L;
      t.h[0][0] = (Mat3::Identity() - t.gu[0] * t.gu[0].transpose()) / L;
      if (derivs) {
        t.g = L;
        add(t, n, 1.0, 0.0, 1.0, &len_grad, &len_hess);
      }
      t.g = L - plan.l_min;
      use(t);
      // Climb: tan(theta) h -/+ dz >= 0.
      const double hz = std::hypot(d.x(), d.y());
      if (!(hz > 0.0)) {
        ok = false;
        break;
      }
      const Vec3d uh(d.x() / hz, d.y() / hz, 0.0);
      Mat3 hh = Mat3::Zero();
      hh(0, 0) = (1.0 - uh.x() * uh.x()) / hz;
      hh(1, 1) = (1.0 - uh.y() * uh.y()) / hz;
      hh(0, 1) = hh(1, 0) = -uh.x() * uh.y() / hz;
      const double T = plan.tan_theta[k];
      for (double sgn : {1.0, -1.0}) {
        Term c;
        c.arg[0] = seg_arg(k);
        c.g = T * hz - sgn * d.z();
        c.gu[0] = T * uh - sgn * Vec3d::UnitZ();
        c.h[0][0] = T * hh;
        use(c);
      }
    }
    // Turns.
    for (std::size_t k = 0; k + 1 < n && ok; ++k) {
      const double cb = plan.cos_beta[k];
      if (k == 0) {
        if (!pb_.has_start_heading) {
          continue;
        }
        const Vec3d b = p[1] - p[0];
        const Vec3d bh(b.x(), b.y(), 0.0);
        const double nb = bh.norm();
        Term t;
        t.arg[0] = seg_arg(0);
        t.g = plan.heading.dot(bh) - cb * nb;
        const Vec3d ub = bh / nb;
        t.gu[0] = plan.heading - cb * ub;
        Mat3 pj = Mat3::Zero();
        pj.topLeftCorner<2, 2>() = Eigen::Matrix2d::Identity() - ub.head<2>() * ub.head<2>().transpose();
        t.h[0][0] = -cb * pj / nb;
        use(t);
        continue;
      }
      const Vec3d a3 = p[k] - p[k - 1];
      const Vec3d b3 = p[k + 1] - p[k];
      const Vec3d a(a3.x(), a3.y(), 0.0);
      const Vec3d b(b3.x(), b3.y(), 0.0);
      const double na = a.norm();
      const double nb = b.norm();
      const Vec3d ua = a / na;
      const Vec3d ub = b / nb;
      Term t;
      t.nargs = 2;
      t.arg[0] = seg_arg(k - 1);
      t.arg[1] = seg_arg(k);
      t.g = a.dot(b) - cb * na * nb;
      t.gu[0] = b - cb * nb * ua;
      t.gu[1] = a - cb * na * ub;
      Mat3 pa = Mat3::Zero();
      pa.topLeftCorner<2, 2>() = Eigen::Matrix2d::Identity() - ua.head<2>() * ua.head<2>().transpose();
      Mat3 pbm = Mat3::Zero();
      pbm.topLeftCorner<2, 2>() = Eigen::Matrix2d::Identity() - ub.head<2>() * ub.head<2>().transpose();
      Mat3 i2 = Mat3::Zero();
      i2(0, 0) = i2(1, 1) = 1.0;
      t.h[0][0] = -cb * nb * pa / na;
      t.h[1][1] = -cb * na * pbm / nb;
      t.h[0][1] = i2 - cb * ua * ub.transpose();
      t.h[1][0] = t.h[0][1].transpose();
      use(t);
    }
    // The samples of a kind (clearance, no-fly) that a variable moves: `term`
    // gets each one's point as an argument and its position.
    const auto moving_samples = [&](const auto& samples, const auto& term) {
      for (const auto& s : samples) {
        if (!ok) {
          break;
        }
        const Arg arg = point_on(s.seg, s.t);
        if (var_of(arg.i0, n) == kNone && var_of(arg.i1, n) == kNone) {
          continue;
        }
        term(s, arg, eval_arg(p, arg));
      }
    };
    // Clearance samples.
    moving_samples(plan.clearance, [&](const Sample& s, const Arg& arg, const Vec3d& q) {
      double T = 0.0;
      double tx = 0.0;
      double ty = 0.0;
      double txx = 0.0;
      double tyy = 0.0;
      double txy = 0.0;
      for (const planner::Peak& pk : pb_.peaks) {
        const double dx = q.x() - pk.x_m;
        const double dy = q.y() - pk.y_m;
        const double is2 = 1.0 / (pk.spread_m * pk.spread_m);
        const double e = pk.height_m * std::exp(-(dx * dx + dy * dy) * is2);
        T += e;
        tx += -2.0 * dx * is2 * e;
        ty += -2.0 * dy * is2 * e;
        txx += (4.0 * dx * dx * is2 * is2 - 2.0 * is2) * e;
        tyy += (4.0 * dy * dy * is2 * is2 - 2.0 * is2) * e;
        txy += 4.0 * dx * dy * is2 * is2 * e;
      }
      ++work_.terrain_evals;
      Term t;
      t.arg[0] = arg;
      t.g = q.z() - T - s.need;
      t.gu[0] = Vec3d(-tx, -ty, 1.0);
      t.h[0][0] = Mat3::Zero();
      t.h[0][0](0, 0) = -txx;
      t.h[0][0](1, 1) = -tyy;
      t.h[0][0](0, 1) = t.h[0][0](1, 0) = -txy;
      use(t);
    });
    // No-fly samples.
    moving_samples(plan.zones, [&](const ZoneSample& s, const Arg& arg, const Vec3d& q) {
      const planner::NoFlyZone& z = pb_.zones[s.zone];
      Term t;
      t.arg[0] = arg;
      if (s.radial) {
        const double dx = q.x() - z.x_m;
        const double dy = q.y() - z.y_m;
        const double d = std::hypot(dx, dy);
        t.g = d - s.need;
        if (d > 0.0) {
          const Vec3d u(dx / d, dy / d, 0.0);
          t.gu[0] = u;
          t.h[0][0] = Mat3::Zero();
          t.h[0][0].topLeftCorner<2, 2>() = (Eigen::Matrix2d::Identity() - u.head<2>() * u.head<2>().transpose()) / d;
        } else {
          t.h[0][0] = Mat3::Zero();
        }
      } else {
        t.g = q.z() - s.need;
        t.gu[0] = Vec3d::UnitZ();
        t.h[0][0] = Mat3::Zero();
      }
      use(t);
    });
    // Box (interior waypoints).
    const double bm = pp_.margins.box_m;
    for (std::size_t k = 1; k + 1 < n && ok; ++k) {
      const std::array<double, 3> lo{pb_.box.x_min_m, pb_.box.y_min_m, pb_.box.z_min_m};
      const std::array<double, 3> hi{pb_.box.x_max_m, pb_.box.y_max_m, pb_.box.z_max_m};
      for (int ax = 0; ax < 3 && ok; ++ax) {
        for (double sgn : {1.0, -1.0}) {
          Term t;
          t.arg[0] = Arg{k, 1.0, kNone, 0.0};
          const double v = p[k][ax];
          t.g = sgn > 0.0 ? v - lo[static_cast<std::size_t>(ax)] - bm : hi[static_cast<std::size_t>(ax)] - bm - v;
          t.gu[0] = Vec3d::Zero();
          t.gu[0][ax] = sgn;
          t.h[0][0] = Mat3::Zero();
          use(t);
        }
      }
    }
    if (!ok) {
      return false;
    }
    // Range: g = range - length.
    const double gr = plan.range - length;
    if (!(gr > 0.0)) {
      return false;
    }
    barrier += std::log(gr);
    ++count;
    if (derivs) {
      *G += len_grad + (mu / gr) * len_grad;
      *H += len_hess + (mu / (gr * gr)) * len_grad * len_grad.transpose() + (mu / gr) * len_hess;
    }
    st_.constraints = std::max<std::uint64_t>(st_.constraints, count);
    phi = length - mu * barrier;
    return true;
  }

  bool newton_step(Polyline& p, const Plan& plan, double mu) {
    Eigen::VectorXd G;
    Eigen::MatrixXd H;
    double phi = 0.0;
    if (!evaluate(p, plan, mu, true, phi, &G, &H)) {
      return false;
    }
    ++st_.newton_steps;
    const auto dim = static_cast<Eigen::Index>(nvar_);
    Eigen::VectorXd step;
    double lambda = 0.0;
    const double scale = std::max(1e-12, H.diagonal().cwiseAbs().maxCoeff());
    for (int tries = 0; tries < 30; ++tries) {
      Eigen::MatrixXd Hr = H;
      Hr.diagonal().array() += lambda;
      Eigen::LLT<Eigen::MatrixXd> llt(Hr);
      if (llt.info() == Eigen::Success) {
        step = llt.solve(-G);
        if (step.allFinite()) {
          break;
        }
      }
      lambda = lambda == 0.0 ? 1e-10 * scale : lambda * 10.0;
      step.resize(0);
    }
    if (step.size() != dim) {
      return false;
    }
    const double slope = G.dot(step);
    if (!(slope < 0.0) || -slope < 1e-12) {
      return false;  // converged (Newton decrement ~ 0)
    }
    double alpha = 1.0;
    const std::size_t n = p.size();
    Polyline trial = p;
    for (int ls = 0; ls < 50; ++ls) {
      for (std::size_t k = 1; k + 1 < n; ++k) {
        trial[k] = p[k] + alpha * step.segment<3>(static_cast<Eigen::Index>(3 * (k - 1)));
      }
      double phi_t = 0.0;
      if (evaluate(trial, plan, mu, false, phi_t) && phi_t <= phi + 1e-4 * alpha * slope) {
        p = trial;
        return alpha * step.norm() > 1e-9;
      }
      alpha *= 0.5;
    }
    return false;
  }

  const Problem& pb_;
  const PolishParams& pp_;
  PolishStats& st_;
  GeoCounters& work_;
  std::size_t nvar_ = 0;
  bool calibrating_ = false;
  std::vector<double> shifts_;  // per constraint, in evaluation order
};

}  // namespace

Polyline polish_route(const Problem& pb, const Polyline& route, const PolishParams& pp, PolishStats& stats,
                      GeoCounters& work) {
  Polisher p(pb, pp, stats, work);
  return p.run(route);
}

}  // namespace uavref
