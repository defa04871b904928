// Callgrind probe of the workloads (firmware/mcu/workload): sets up the
// inputs, runs the named workload's prerequisites, then the workload once.
// callgrind_budget.sh counts only inside the workload's uavw_* entry
// (--toggle-collect), so set-up and prerequisites cost nothing.
//   uav_timing_probe plan_full|replan_limits|plan_family_worst|compute_limits|encode_frame|decode_frame|
//                    firmware_step|firmware_step_plan|telemetry_frame
// Exit 0 when the workload produced a valid result, 1 when not, 2 on usage.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <type_traits>

#include "app_workload.hpp"
#include "workload.hpp"

namespace {

// A workload's staging and measured entries, run in order: an entry that
// returns an int (the staging ones) stops the probe unless it returns 0.
template <class... Steps>
bool run_steps(Steps... steps) {
  const auto one = [](auto step) {
    if constexpr (std::is_void_v<decltype(step())>) {
      step();
      return true;
    } else {
      return step() == 0;
    }
  };
  return (one(steps) && ...);
}

bool run(const char* name) {
  using planner::PlanStatus;
  if (std::strcmp(name, "plan_full") == 0) {
    uavw_plan_full();
    return uavw::plan_result().status == PlanStatus::kOk;
  }
  if (std::strcmp(name, "plan_family_worst") == 0) {
    uavw_plan_family_worst();
    return uavw::family_worst_result().status == PlanStatus::kOk;
  }
  if (std::strcmp(name, "replan_limits") == 0) {
    uavw_plan_full();
    uavw_replan_limits();
    return uavw::plan_result().status == PlanStatus::kOk && uavw::replan_result().status == PlanStatus::kOk;
  }
  if (std::strcmp(name, "compute_limits") == 0) {
    uavw_compute_limits();
    return uavw::limits().status == perf_model::LimitsStatus::kOk;
  }
  if (std::strcmp(name, "encode_frame") == 0) {
    uavw_compute_limits();
    uavw_encode_frame();
    return uavw::frames().encode_status == hal::native::EncodeStatus::kOk;
  }
  if (std::strcmp(name, "decode_frame") == 0) {
    uavw_decode_frame();
    return uavw::frames().decode_status == hal::native::DecodeStatus::kOk;
  }
  // The application workloads (app_workload.hpp): staging runs outside the
  // measured entries.
  if (std::strcmp(name, "firmware_step_plan") == 0) {
    if (!run_steps(uavw_app_prepare, uavw_firmware_step_plan, uavw_app_finish)) {
      return false;
    }
    const uavw::StepRecord& s = uavw::plan_step();
    return s.done && s.result == firmware::StepResult::kOk && s.planning_before && s.planning_after;
  }
  if (std::strcmp(name, "firmware_step") == 0) {
    if (!run_steps(uavw_app_prepare, uavw_firmware_step_plan, uavw_app_stage_steady, uavw_firmware_step,
                   uavw_app_finish)) {
      return false;
    }
    const uavw::StepRecord& s = uavw::steady_step();
    return s.done && s.result == firmware::StepResult::kOk && !s.planning_after && s.route_valid_after;
  }
  if (std::strcmp(name, "telemetry_frame") == 0) {
    if (!run_steps(uavw_app_prepare, uavw_telemetry_frame)) {
      return false;
    }
    return uavw::telemetry_frame().status == engine_monitor::FrameStatus::kAccepted;
  }
  // The adversarial workloads (app_workload.hpp, worst_case.cpp).
  if (std::strcmp(name, "firmware_step_plan_crowded") == 0) {
    if (!run_steps(uavw_crowded_prepare, uavw_firmware_step_plan_crowded, uavw_app_finish)) {
      return false;
    }
    const uavw::StepRecord& s = uavw::crowded_plan_step();
    return s.done && s.planning_before && s.planning_after && s.after.plan_steps == s.before.plan_steps + 1U;
  }
  if (std::strcmp(name, "firmware_step_finish_crowded") == 0) {
    if (!run_steps(uavw_crowded_prepare, uavw_firmware_step_plan_crowded, uavw_crowded_stage_finish,
                   uavw_firmware_step_finish_crowded, uavw_app_finish)) {
      return false;
    }
    const uavw::StepRecord& s = uavw::crowded_finish_step();
    return s.done && s.planning_before && !s.planning_after && s.route_valid_after &&
           s.after.check_evals > s.before.check_evals && s.after.plan_steps == s.before.plan_steps + 1U;
  }
  if (std::strcmp(name, "check_step_worst") == 0 || std::strncmp(name, "check_step_at=", 14) == 0) {
    const bool at = name[0] == 'c' && name[10] == 'a';
    const int rc = at ? uavw_check_step_prepare_at(std::strtoull(name + 14, nullptr, 10)) : uavw_check_step_prepare();
    if (rc != 0) {
      return false;
    }
    uavw_check_step_worst();
    (void)uavw_check_step_finish();
    const uavw::CheckStepRecord& c = uavw::check_step();
    std::printf("probe: check step %llu work %llu of budget %llu, total %llu, verdict %s\n",
                static_cast<unsigned long long>(c.step_index),
                static_cast<unsigned long long>(c.work_after - c.work_before),
                static_cast<unsigned long long>(c.budget), static_cast<unsigned long long>(c.total_work),
                c.verdict_ok ? "ok" : "violation");
    return !c.done_after && c.work_after - c.work_before >= c.budget;
  }
  if (std::strcmp(name, "glide_plan") == 0) {
    if (!run_steps(uavw_glide_prepare, uavw_glide_plan)) {
      return false;
    }
    const glide::GlidePlan& p = uavw::glide_plan_result();
    std::printf("probe: glide plan %s, %u terrain evaluations, %u routes checked\n", glide::to_string(p.status),
                static_cast<unsigned>(p.terrain_evals), static_cast<unsigned>(p.candidates_checked));
    return p.status == glide::GlideStatus::kSiteRoute;
  }
  if (std::strcmp(name, "hold_search") == 0) {
    if (!run_steps(uavw_hold_prepare, uavw_hold_search)) {
      return false;
    }
    const firmware::HoldSearch& h = uavw::hold_search_result();
    std::printf("probe: hold search %s, %u cells read\n", firmware::to_string(h.status),
                static_cast<unsigned>(h.cells_read));
    return h.status == firmware::HoldStatus::kNoClearHold && h.cells_read > 0U;
  }
  if (std::strcmp(name, "firmware_step_engine_out") == 0) {
    if (!run_steps(uavw_engine_out_prepare, uavw_firmware_step_engine_out, uavw_engine_out_finish)) {
      return false;
    }
    const uavw::StepRecord& s = uavw::engine_out_step();
    std::printf("probe: engine-out step, %llu glide plan(s), %llu terrain evaluations\n",
                static_cast<unsigned long long>(s.after.glide_plans - s.before.glide_plans),
                static_cast<unsigned long long>(s.after.glide_terrain_evals - s.before.glide_terrain_evals));
    return s.done && s.after.engine_out_detections == s.before.engine_out_detections + 1U &&
           s.after.glide_plans == s.before.glide_plans + 1U;
  }
  std::fprintf(stderr, "uav_timing_probe: unknown workload '%s'\n", name);
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 || std::strcmp(argv[1], "--help") == 0) {
    std::fprintf(argc == 2 ? stdout : stderr,
                 "usage: uav_timing_probe plan_full|replan_limits|plan_family_worst|compute_limits|encode_frame|decode_frame|\n"
                 "                        firmware_step|firmware_step_plan|telemetry_frame|\n"
                 "                        firmware_step_plan_crowded|firmware_step_finish_crowded|check_step_worst|\n"
                 "                        glide_plan|firmware_step_engine_out|hold_search\n"
                 "       uav_timing_probe check_step_at=K   (the adversarial check's step K: to find the costliest)\n");
    return argc == 2 ? 0 : 2;
  }
  if (uavw_prepare() != 0) {
    std::fprintf(stderr, "uav_timing_probe: workload inputs invalid\n");
    return 1;
  }
  const bool ok = run(argv[1]);
  std::printf("probe: %s %s\n", argv[1], ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
