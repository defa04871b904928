#pragma once
// The seeded random scenario family that measures the planner away from the
// seed scenario (docs/planner.md, "The family"). Host tools only.
//
// Scenario i of family seed S is a pure function of (S, i): its own
// generator is seeded from both, so one scenario can be regenerated alone and
// adding scenarios never changes the earlier ones. Each scenario has:
//   * a box of 7-10 km by 7-10 km, 3000-4000 m high, clearance 100 m;
//   * 2-6 Gaussian peaks (800 m up to the box top less 500 m, spreads
//     700-1800 m), anywhere in the box;
//   * theta_max 10-30 deg, beta_max 25-60 deg, l_min 500-1500 m, range 285 km;
//   * start and goal at least 2.5 km apart horizontally, each at least 150 m
//     above the clearance floor;
//   * a class, by construction: "free" (altitudes drawn independently and
//     the straight line no steeper than theta), "climb" or "descent" (the
//     straight line from start to goal is 1.05-1.6 times as steep as theta
//     allows, so the route must lengthen its horizontal path);
//   * a start heading in half of the scenarios (uniform direction).
#include <cstddef>
#include <cstdint>
#include <string>

namespace uavcfg {

enum class FamilyClass : std::uint8_t { kFree = 0, kClimb, kDescent };

[[nodiscard]] const char* to_string(FamilyClass c) noexcept;

struct FamilyScenario {
  std::string name;  // "f000" ... (index, zero-padded)
  FamilyClass kind = FamilyClass::kFree;
  std::string toml;  // the complete scenario file
};

// Scenario `index` of family `family_seed`. Throws std::runtime_error only if
// the generator cannot place start and goal after its bounded attempts (it
// then redraws the whole scenario, also bounded; never seen in practice).
[[nodiscard]] FamilyScenario make_family_scenario(std::uint64_t family_seed, std::size_t index);

}  // namespace uavcfg
