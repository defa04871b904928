// Lower bounds against independent expectations: random polygons that keep
// the turn and segment limits are never shorter than the turn bound; a peak
// taller than the box forces at least the tangent path around the disk where
// it exceeds the ceiling (plane geometry); the bound never exceeds a route the
// checker accepts.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "reference/lower_bound.hpp"
#include "reference/scenario.hpp"
#include "reference/solver.hpp"
#include "test_lcg.hpp"
#include "test_util.hpp"

namespace {

constexpr double kPi = std::numbers::pi;

using uavtest::Lcg;

}  // namespace

TEST(LowerBounds, TurnBoundIsNeverAboveTheLengthOfARandomFeasiblePolygon) {
  Lcg rng{12345};
  uavref::Problem pb;
  pb.box = {-1e6, 1e6, -1e6, 1e6, 0.0, 1e4};
  pb.has_start_heading = true;
  int tight = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const double beta = (10.0 + 80.0 * rng.uniform()) * kPi / 180.0;
    const double theta = (5.0 + 30.0 * rng.uniform()) * kPi / 180.0;
    const double lmin = 300.0 + 1500.0 * rng.uniform();
    pb.limits.beta_max_rad = beta;
    pb.limits.theta_max_rad = theta;
    pb.limits.min_segment_m = lmin;
    pb.start = uavref::Vec3d(0.0, 0.0, 1000.0);
    pb.start_heading_rad = 2.0 * kPi * rng.uniform();
    // A polygon: legs of horizontal length >= l_min cos(theta) (the shortest a
    // segment of 3-D length l_min at the climb limit can be), turns within beta
    // (the first from the start heading).
    const int legs = 1 + static_cast<int>(8.0 * rng.uniform());
    // Half the polygons keep turning one way (they curl back towards the start).
    const bool curl = rng.uniform() < 0.5;
    const double side = rng.uniform() < 0.5 ? 1.0 : -1.0;
    double psi = pb.start_heading_rad;
    double x = 0.0;
    double y = 0.0;
    double length = 0.0;
    for (int k = 0; k < legs; ++k) {
      const double turn = curl ? side * (0.5 + 0.5 * rng.uniform()) : 2.0 * rng.uniform() - 1.0;
      psi += beta * turn * (rng.uniform() < 0.5 ? 1.0 : 0.999999);
      const double leg = lmin * std::cos(theta) * (1.0 + (rng.uniform() < 0.5 ? 0.0 : 2.0 * rng.uniform()));
      x += leg * std::cos(psi);
      y += leg * std::sin(psi);
      length += leg;
    }
    pb.goal = uavref::Vec3d(x, y, 1000.0);
    const double bound = uavref::turn_bound_horizontal(pb);
    ASSERT_LE(bound, length * (1.0 + 1e-9)) << "trial " << trial;
    ASSERT_GE(bound, std::hypot(x, y) * (1.0 - 1e-12));
    tight += bound > std::hypot(x, y) + 1.0 ? 1 : 0;
  }
  EXPECT_GT(tight, 1000);  // the bound says more than the straight distance in many cases
}

TEST(LowerBounds, TurnBoundIsTheDistanceAheadAndMoreThanADetourBehind) {
  uavref::Problem pb;
  pb.box = {-1e6, 1e6, -1e6, 1e6, 0.0, 1e4};
  pb.limits.beta_max_rad = 30.0 * kPi / 180.0;
  pb.limits.theta_max_rad = 0.0;  // horizontal legs of at least l_min
  pb.limits.min_segment_m = 1000.0;
  pb.start = uavref::Vec3d(0.0, 0.0, 0.0);
  pb.has_start_heading = true;
  pb.start_heading_rad = 0.0;
  pb.goal = uavref::Vec3d(5000.0, 0.0, 0.0);  // straight ahead: a straight route
  EXPECT_NEAR(uavref::turn_bound_horizontal(pb), 5000.0, 1e-6);
  // 5 km behind: the route must turn round on arcs of radius at least
  // R = 1000 / (2 tan 15 deg) = 1866 m, so it is longer than the distance plus R.
  pb.goal = uavref::Vec3d(-5000.0, 0.0, 0.0);
  const double r = 1000.0 / (2.0 * std::tan(15.0 * kPi / 180.0));
  EXPECT_GE(uavref::turn_bound_horizontal(pb), 5000.0 + r);
  // Without a start heading it is the distance.
  pb.has_start_heading = false;
  EXPECT_NEAR(uavref::turn_bound_horizontal(pb), 5000.0, 1e-6);
}

TEST(LowerBounds, APeakAboveTheCeilingForcesTheTangentPathAroundIt) {
  // 5000 m peak, spread 1000 m, under a 3000 m ceiling with 100 m clearance:
  // no route can enter the disk where the peak exceeds 2900 m, radius
  // r = 1000 sqrt(ln(5000 / 2900)); start and goal 3000 m either side of it.
  const std::string f = reftest::temp_file(
      "tall.toml", reftest::scenario_text("[1000, 4000, 500]", "[7000, 4000, 500]", 25.0, 45.0, 1000.0, "",
                                          "[[world.peak]]\nx_m = 4000\ny_m = 4000\nheight_m = 5000\nspread_m = 1000\n"));
  const uavcfg::Scenario s = uavcfg::load_scenario(f);
  const uavref::Problem pb = uavref::problem_from_scenario(s);
  const double r = 1000.0 * std::sqrt(std::log(5000.0 / 2900.0));
  const double d = 3000.0;
  const double tangent = std::sqrt(d * d - r * r);
  const double arc = r * (kPi - 2.0 * std::acos(r / d));
  const double around = 2.0 * tangent + arc;
  uavref::LowerBoundParams lp;
  const uavref::LowerBound lb = uavref::lower_bound(pb, lp);
  EXPECT_FALSE(lb.infeasible);
  EXPECT_GE(lb.value_m, around * (1.0 - 1e-9));
  // And a route exists that the checker accepts, no shorter than the bound.
  uavref::SolveOptions opt;
  opt.effort = uavref::Effort::kQuick;
  const uavref::SolveResult res = uavref::solve(pb, opt);
  ASSERT_EQ(res.status, "route");
  std::string why;
  EXPECT_TRUE(reftest::project_checker_accepts(s, res.route, why)) << why;
  EXPECT_GE(res.cost_m, lb.value_m);
}

TEST(LowerBounds, ClimbBoundIsTheAltitudeChangeAtTheClimbLimit) {
  uavref::Problem pb;
  pb.box = {0, 8000, 0, 8000, 0, 3000};
  pb.limits.theta_max_rad = 10.0 * kPi / 180.0;
  pb.limits.beta_max_rad = 1.0;
  pb.limits.min_segment_m = 500.0;
  pb.limits.range_m = 1e6;
  pb.start = uavref::Vec3d(1000, 1000, 100);
  pb.goal = uavref::Vec3d(2000, 1000, 2100);
  uavref::LowerBoundParams lp;
  lp.relaxation = false;
  EXPECT_NEAR(uavref::lower_bound(pb, lp).value_m, 2000.0 / std::sin(10.0 * kPi / 180.0), 1e-6);
  // With a band table the bound integrates 1 / sin(theta) band by band.
  pb.limits.band_count = 2;
  pb.limits.band_base_m = 0.0;
  pb.limits.band_step_m = 1100.0;  // band 0: [0, 1100), band 1: from 1100 up
  pb.limits.bands[0] = {20.0 * kPi / 180.0, 1.0};
  pb.limits.bands[1] = {10.0 * kPi / 180.0, 1.0};
  EXPECT_NEAR(uavref::lower_bound(pb, lp).value_m,
              1000.0 / std::sin(20.0 * kPi / 180.0) + 1000.0 / std::sin(10.0 * kPi / 180.0), 1e-6);
}
