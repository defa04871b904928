// The glide-plan workload (issue 11): one glide::plan_glide from an engine
// failure on the seed mission (UAV1, 10 m/s from the north, on the climb
// towards the peaks: the first plan of a study case that flies an orbit to
// the east strip), the glide model from perf_model::glide_performance at
// the design condition. State in static storage (no heap).
#include <cstring>

#include "app_workload.hpp"
#include "detmath/detmath.hpp"
#include "perf_model/glide_performance.hpp"
#include "workload.hpp"

namespace {

glide::World g_world{};
glide::GlideModel g_model{};
glide::GlideState g_state{};
glide::GlideConfig g_cfg{};
glide::GlideWorkspace g_ws{};
glide::GlidePlan g_plan{};
bool g_ready = false;

planner::LandingSite site(const char* name, double x, double y, double elev, bool runway, double heading_rad,
                          double length_m) noexcept {
  planner::LandingSite s;
  std::strncpy(s.name.data(), name, s.name.size() - 1U);
  s.x_m = x;
  s.y_m = y;
  s.elevation_m = elev;
  s.has_heading = runway;
  s.heading_rad = heading_rad;
  s.length_m = length_m;
  return s;
}

constexpr double kDeg = detmath::kDegToRad;

bool prepare() noexcept {
  g_world = uavw::seed_world();
  if (!uavw::add_seed_sites(g_world)) {
    return false;
  }
  perf_model::GlidePerformance perf{};
  if (perf_model::glide_performance(uavw::uav1_profile(), uavw::design_condition(), 30.0 * kDeg, perf) !=
      perf_model::GlideStatus::kOk) {
    return false;
  }
  g_model = glide::GlideModel{perf.horizontal_speed_mps, perf.sink_rate_mps, perf.turn_radius_m, perf.height_per_rad_m};
  g_state.position_m = planner::Vec3(3398.85, 1893.8, 846.17);
  g_state.track_rad = 1.0177;
  g_state.wind_east_mps = 0.0;
  g_state.wind_north_mps = -10.0;
  return true;
}

}  // namespace

extern "C" {

int uavw_glide_prepare(void) {
  g_ready = prepare();
  return g_ready ? 0 : 1;
}

__attribute__((noinline)) void uavw_glide_plan(void) {
  (void)glide::plan_glide(g_world, g_model, g_state, g_cfg, nullptr, g_ws, g_plan);
}

}  // extern "C"

namespace uavw {
const glide::GlidePlan& glide_plan_result() noexcept { return g_plan; }

bool add_seed_sites(glide::World& w) noexcept {
  // scenarios/paper-uav1.toml's landing sites.
  return w.add_site(site("start strip", 1600.0, 800.0, 15.0, true, 70.0 * kDeg, 700.0)) == planner::WorldStatus::kOk &&
         w.add_site(site("east strip", 7000.0, 1800.0, 3.0, true, 20.0 * kDeg, 800.0)) == planner::WorldStatus::kOk &&
         w.add_site(site("goal field", 6800.0, 7000.0, 6.0, false, 0.0, 400.0)) == planner::WorldStatus::kOk;
}
}  // namespace uavw
