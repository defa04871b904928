#pragma once
// GTEST_SKIP for a test that needs a tool this machine lacks, unless the
// environment variable names it as required (CI sets UAV_REQUIRE_TOOLS=1
// through .ci/run): then the skip is a failure, so CI never passes a test
// by skipping it. Header-only; tests/support is on the include path of every
// test that uses it.
//   if (!have_rsvg) { UAV_SKIP_OR_FAIL("UAV_REQUIRE_TOOLS", "rsvg-convert not installed"); }
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

namespace uavtest {
[[nodiscard]] inline bool required(const char* env_var) {
  const char* v = std::getenv(env_var);
  return v != nullptr && std::strcmp(v, "1") == 0;
}
}  // namespace uavtest

#define UAV_SKIP_OR_FAIL(env_var, message)                                      \
  do {                                                                          \
    if (::uavtest::required(env_var)) {                                         \
      FAIL() << "required (" << (env_var) << "=1) but cannot run: " << message; \
    } else {                                                                    \
      GTEST_SKIP() << message;                                                  \
    }                                                                           \
  } while (false)
