#pragma once
// uav-plan sweep --family: the planner over every scenario of a family
// directory and a seed range, against the reference solver's table.
#include <cstdint>
#include <optional>
#include <string>

#include "uavcli/args.hpp"
#include "uavcli/outputs.hpp"

namespace uavplan {

// Returns the exit status (0: every route passed the checker and at least one
// was found; 1 otherwise). Throws UsageError / ConfigError on bad input.
int sweep_family(const std::string& dir, std::uint64_t seed_lo, std::uint64_t seed_hi,
                 const std::optional<std::string>& reference_path, const std::optional<std::string>& json_path,
                 const uavcli::Args& args, uavcli::OutputFiles& files);

}  // namespace uavplan
