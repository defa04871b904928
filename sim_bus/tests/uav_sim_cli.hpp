#pragma once
// The uav-sim program as the command-line tests run it: through /bin/sh from
// the source directory (ctest's working directory), stdout and stderr merged.
#include <string>

#include "cli_runner.hpp"

namespace simtest {

[[nodiscard]] inline uavtest::CliResult run_uav_sim(const std::string& args) {
  return uavtest::run_cli(uavtest::bin_path("uav-sim"), args);
}

}  // namespace simtest
