#pragma once
// Interior-point polish of a valid route (fixed number of waypoints): all
// interior waypoints move together, by Newton steps on
//   length(x) - mu * sum_j log g_j(x),  mu -> 0,
// with the constraints g_j >= 0 written smoothly:
//   l_min:      |d_k| - l_min                       (per segment)
//   climb:      tan(theta) h_k -/+ dz_k              (two per segment)
//   turn:       a.b - cos(beta) |a| |b|             (horizontal vectors; also from the start heading)
//   clearance:  z(t) - z_t(x(t), y(t)) - c          (samples along each segment, dense enough
//                                                    that the curvature of the terrain between
//                                                    samples is covered by the sample margin)
//   no-fly:     outside the radius or above the top at samples (the side each sample is on at the
//               start is kept)
//   box, range: linear / the length itself.
// Exact gradients and Hessians (Eigen, dense; a regularised Cholesky when the
// Hessian is not positive definite), a backtracking line search that keeps
// every g_j > 0 and every exact band limit. The start must be strictly inside
// (refinement margins are larger than the polish's). The result is kept only
// if it is shorter and passes the local tests (geometry.hpp) with
// `accept_margins`; otherwise the input is returned.
#include <cstdint>

#include "reference/geometry.hpp"
#include "reference/problem.hpp"

namespace uavref {

struct PolishParams {
  Margins margins{0.07, 3e-7, 1.5e-5, 5e-4};  // the polish's own limits
  Margins accept_margins = kFinalMargins;     // the result must pass these
  double sample_gap_m = 0.01;                 // no-fly: sagitta allowed between samples
  double sample_max_m = 50.0;                 // clearance samples at most this far apart ...
  double sample_min_m = 0.25;                 // ... and bisected down to this near tangencies
  double mu0 = 1e-2;
  double mu_factor = 0.1;
  double mu_min = 1e-9;
  int max_newton_per_mu = 60;
};

struct PolishStats {
  std::uint64_t newton_steps = 0;
  std::uint64_t constraints = 0;  // largest constraint set
  bool improved = false;
  bool started = false;  // false when the start was not strictly inside
};

[[nodiscard]] Polyline polish_route(const Problem& pb, const Polyline& route, const PolishParams& pp,
                                    PolishStats& stats, GeoCounters& work);

}  // namespace uavref
