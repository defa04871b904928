// The escape-hold search workload: one firmware::find_hold on the seed world
// from a point low in the valley south-west of the peaks (2000, 2000, 600 m,
// 275 m above the terrain, heading south), where no candidate is clear: all
// 17 footprints are read (1756 grid cells), the costliest refusal on a
// 250 m grid of starts over the seed world. State in static storage.
#include "app_workload.hpp"
#include "workload.hpp"

namespace {

firmware::HoldTerrainBounds g_bounds{};
firmware::HoldSearch g_result{};
bool g_ready = false;

}  // namespace

extern "C" {

int uavw_hold_prepare(void) {
  g_bounds.build(uavw::seed_world());  // at init in the App (RouteSession::reset)
  g_result = firmware::HoldSearch{};
  g_ready = g_bounds.valid();
  return g_ready ? 0 : 1;
}

__attribute__((noinline)) void uavw_hold_search(void) {
  g_result = firmware::find_hold(uavw::seed_world(), g_bounds, planner::Vec3(2000.0, 2000.0, 600.0), 4.7, 1100.0,
                                 150.0, 30.0, firmware::HoldConfig{});
}

}  // extern "C"

namespace uavw {
const firmware::HoldSearch& hold_search_result() noexcept { return g_result; }
}  // namespace uavw
