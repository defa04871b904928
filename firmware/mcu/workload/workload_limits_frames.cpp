// Workloads: compute_limits at the design point, and one native-protocol
// encode (PLN_LIMITS_A) and decode (ENG_FAST).
#include "detmath/detmath.hpp"
#include "workload.hpp"

namespace {

perf_model::FlightLimits g_limits{};
uavw::FrameResults g_frames{};
const hal::native::Codec g_codec{};

using detmath::kRadToDeg;

}  // namespace

namespace uavw {
const perf_model::FlightLimits& limits() noexcept { return g_limits; }
const FrameResults& frames() noexcept { return g_frames; }
// Defined in workload_plan.cpp: the planner's part of the set-up.
int prepare_plan() noexcept;
}  // namespace uavw

extern "C" int uavw_prepare(void) {
  g_limits = perf_model::FlightLimits{};
  g_frames = uavw::FrameResults{};
  int rc = perf_model::validate_profile(uavw::uav1_profile()) == perf_model::ProfileStatus::kOk ? 0 : 1;
  // The frame decoded by uavw_decode_frame, encoded once here.
  if (g_codec.encode(uavw::eng_fast_input(), 5U, g_frames.eng_fast_frame) != hal::native::EncodeStatus::kOk) {
    rc = 1;
  }
  if (uavw::prepare_plan() != 0) {
    rc = 1;
  }
  return rc;
}

extern "C" __attribute__((noinline)) void uavw_compute_limits(void) {
  (void)perf_model::compute_limits(uavw::uav1_profile(), uavw::design_condition(), g_limits);
}

extern "C" __attribute__((noinline)) void uavw_encode_frame(void) {
  hal::native::PlnLimitsA& a = g_frames.limits_in;
  a.theta_max_deg = g_limits.theta_max_rad * kRadToDeg;
  a.beta_max_deg = g_limits.beta_max_rad * kRadToDeg;
  a.l_min_m = g_limits.min_segment_m;
  a.limits_epoch = 1U;
  a.limits_valid = g_limits.status == perf_model::LimitsStatus::kOk;
  a.degraded = g_limits.is_fallback;
  a.limits_source = hal::native::LimitsSource::kLive;
  g_frames.encode_status = g_codec.encode(a, 3U, g_frames.limits_frame);
}

extern "C" __attribute__((noinline)) void uavw_decode_frame(void) {
  g_frames.decode_status = g_codec.decode(g_frames.eng_fast_frame, g_frames.eng_fast, g_frames.decode_info);
}
