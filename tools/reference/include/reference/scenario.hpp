#pragma once
// Scenario files -> the reference solver's Problem, through the project's
// scenario loader (uavcfg::load_scenario; throws uavcfg::ConfigError naming the
// file and key on bad input).
#include <string>

#include "reference/problem.hpp"

namespace uavcfg {
struct Scenario;
}

namespace uavref {

[[nodiscard]] Problem problem_from_scenario(const uavcfg::Scenario& s);
[[nodiscard]] Problem load_problem(const std::string& path);

}  // namespace uavref
