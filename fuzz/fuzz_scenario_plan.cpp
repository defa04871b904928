// Fuzz target 1: scenario and profile loading, then planning. The input is a
// scenario file's text, optionally followed by a line "%%profile%%" and a
// profile file's text; a [limits] profile = "..." key in the scenario then
// reads that profile (whatever path it names). Whatever the loaders accept is
// planned with the onboard planner (DefaultPlanner, its own work budget).
// Invariants beyond "no crash, no ASan/UBSan report":
//  - a rejected file is a ConfigError (any other exception is a bug);
//  - every plan ends in a named status;
//  - a route reported ok passes the independent route checker;
//  - a start where the engine model gives no usable limits plans as invalid_limits.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>

#include "planner/config.hpp"
#include "planner/route_checker.hpp"
#include "uavcfg/profile_loader.hpp"
#include "uavcfg/scenario_loader.hpp"
#include "uavcfg/toml_reader.hpp"

namespace {

constexpr std::string_view kSeparator = "\n%%profile%%\n";

bool named(const char* s) { return std::strcmp(s, "unknown") != 0; }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 64U * 1024U) {
    return -1;  // scenario files are a few kB; keep the corpus on real sizes
  }
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  const std::size_t sep = all.find(kSeparator);
  const std::string_view scenario_text = all.substr(0, sep);
  const std::string_view profile_text =
      sep == std::string_view::npos ? std::string_view() : all.substr(sep + kSeparator.size());

  uavcfg::Scenario s;
  try {
    const uavcfg::Document doc = uavcfg::Document::from_text("fuzz-scenario.toml", scenario_text);
    s = uavcfg::parse_scenario(doc, [profile_text](const std::string&) {
      const uavcfg::Document pd = uavcfg::Document::from_text("fuzz-profile.toml", profile_text);
      uavcfg::TableReader root = pd.root();
      return uavcfg::read_profile(root);
    });
  } catch (const uavcfg::ConfigError&) {
    return 0;  // bad input, named: fine
  }

  static auto planner_ptr = std::make_unique<planner::DefaultPlanner>();
  planner::DefaultPlanner& p = *planner_ptr;
  const planner::PlanStatus rs = p.reset(s.world, s.config);
  // The loader validated the world against the planner's own ranges.
  if (rs != planner::PlanStatus::kNotStarted) {
    __builtin_trap();
  }
  const auto& res = p.plan(s.query, s.limits);
  if (!named(planner::to_string(res.status))) {
    __builtin_trap();
  }
  if (s.limits_unusable && res.status != planner::PlanStatus::kInvalidLimits) {
    __builtin_trap();
  }
  if (res.status == planner::PlanStatus::kOk) {
    planner::RouteCheck<planner::kDefaultMaxWaypoints> chk{};
    const planner::CheckOptions co = uavcfg::route_check_options(s);
    if (!planner::check_route(s.world, res.route, s.limits, co, chk)) {
      __builtin_trap();
    }
  }
  return 0;
}
