// uav-sim --campaign: the Monte Carlo campaign of simulated missions under
// three policies (docs/campaign.md).
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>

#include "export/format.hpp"
#include "render/campaign_picture.hpp"
#include "sim_runner/campaign.hpp"
#include "sim_runner/campaign_report.hpp"
#include "uav_sim.hpp"
#include "uavcfg/profile_loader.hpp"
#include "uavcli/outputs.hpp"

namespace uav_sim {

namespace {

double cpu_s(int who) {
  rusage u{};
  if (::getrusage(who, &u) != 0) {
    return 0.0;
  }
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

// The picture through the output files' temporary paths (PNG only: the
// renderer's own temporary SVG next to the PNG's temporary file).
void write_picture(const Options& o, const render::CampaignScene& scene, uavcli::OutputFiles& files) {
  render::write_campaign_picture(scene, o.svg ? files.temp_path(*o.svg) : std::string(),
                                 o.png ? files.temp_path(*o.png) : std::string());
}

void progress(std::size_t done, std::size_t total) {
  const std::size_t step = total >= 20 ? total / 10 : 1;
  if (done % step == 0 || done == total) {
    std::cerr << "uav-sim campaign: " << done << " of " << total << " missions\n";
  }
}

std::string stem(const std::string& path) {
  const auto slash = path.find_last_of('/');
  std::string s = slash == std::string::npos ? path : path.substr(slash + 1);
  const auto dot = s.find_last_of('.');
  return dot == std::string::npos ? s : s.substr(0, dot);
}

// The routes (with each leg's climb angle) and the track every 5 s of each
// policy's flight: what the exceptions list is written from.
void print_traces(std::ostream& os, const sim_runner::MissionTraces& traces) {
  using uavexport::fixed;
  for (sim_runner::Policy p : sim_runner::kPolicies) {
    const sim_runner::PolicyTrace& t = traces.policy[static_cast<std::size_t>(p)];
    os << "  " << sim_runner::title(p) << " routes:\n";
    for (std::size_t k = 0; k < t.routes.size(); ++k) {
      os << "    at " << fixed(t.route_times_s[k], 1) << " s:";
      const auto& r = t.routes[k];
      for (std::size_t i = 0; i < r.size(); ++i) {
        os << " [" << fixed(r[i].east_m, 0) << ", " << fixed(r[i].north_m, 0) << ", " << fixed(r[i].up_m, 0) << "]";
        if (i + 1 < r.size()) {
          const double h = std::hypot(r[i + 1].east_m - r[i].east_m, r[i + 1].north_m - r[i].north_m);
          os << " -(" << fixed(std::atan2(r[i + 1].up_m - r[i].up_m, h) * 180.0 / 3.14159265358979, 1) << " deg)-";
        }
      }
      os << "\n";
    }
    os << "  " << sim_runner::title(p)
       << " track: t s, e n u m, clearance m, TAS m/s, gamma / climb limit deg, vertical error m\n";
    double next = 0.0;
    for (const sim_runner::TrackSample& s : t.track) {
      if (s.t_s + 1e-9 < next) {
        continue;
      }
      next = s.t_s + 5.0;
      os << "    " << fixed(s.t_s, 0) << ": " << fixed(s.e_m, 0) << " " << fixed(s.n_m, 0) << " " << fixed(s.u_m, 0)
         << ", " << fixed(s.clearance_m, 0) << ", " << fixed(s.airspeed_mps, 1) << ", " << fixed(s.gamma_deg, 1)
         << " / " << fixed(s.climb_limit_deg, 1) << ", " << fixed(s.vertical_m, 0) << "\n";
    }
  }
}

}  // namespace

void declare_campaign_files(const Options& o, uavcli::OutputFiles& files) {
  using uavcli::Keep;
  for (const std::string& p : o.profiles) {
    files.add_input(p);
  }
  // Reports: kept when the campaign ran, also when it found an engine-aware
  // exception (exit 1; they list it); nothing from a run that ends with 2.
  files.add_if_set("json", o.json, Keep::kWhenRan, true);
  files.add_if_set("markdown", o.markdown, Keep::kWhenRan, true);
  files.add_if_set("svg", o.svg, Keep::kWhenRan);
  files.add_if_set("png", o.png, Keep::kWhenRan);
  files.check();
}

int run_campaign_mode(const Options& o, uavcli::OutputFiles& files) {
  sim_runner::CampaignSetup setup;
  setup.options.seed = o.seed.value_or(1);
  setup.options.missions = o.missions;
  setup.options.duration_s = o.campaign_duration_s;
  setup.options.engine_failure_share = o.engine_failure_share;
  setup.options.engine_aware_climb_transition = o.climb_transition;
  if (o.climb_margin_deg) {
    setup.options.engine_aware_climb_margin_deg = *o.climb_margin_deg;
  }
  if (o.clearance_margin_m) {
    setup.options.clearance_margin_m = *o.clearance_margin_m;
  }
  for (const std::string& p : o.profiles) {
    setup.aircraft.push_back({stem(p), uavcfg::load_profile(p)});
  }
  sim_runner::validate(setup.options);  // invalid_argument -> 2
  std::ostream& text = (o.json && *o.json == "-") ? std::cerr : std::cout;

  if (o.only_mission) {
    // One mission: its draw and the three flights, for the exceptions list.
    if (*o.only_mission >= setup.options.missions) {
      std::cerr << "uav-sim: error: --mission must be below --missions\n";
      return 2;
    }
    sim_runner::MissionTraces traces;
    const sim_runner::MissionResult r = sim_runner::run_campaign_mission(setup, *o.only_mission, &traces);
    text << "mission " << r.mission.index << " (mission seed " << r.mission.seed
         << "): " << sim_runner::describe_mission(setup, r.mission) << "\n";
    for (sim_runner::Policy p : sim_runner::kPolicies) {
      text << "  " << sim_runner::title(p) << ": "
           << sim_runner::describe_outcome(r.outcome[static_cast<std::size_t>(p)]) << "\n";
    }
    if (!o.quiet) {
      print_traces(text, traces);
    }
    const std::vector<sim_runner::MissionResult> one{r};
    if (o.json) {
      std::ostringstream js;
      sim_runner::write_campaign_json(setup, one, js);
      if (!write_text_file(files, *o.json, js.str())) {
        return 2;
      }
    }
    if (o.svg || o.png) {
      try {
        write_picture(o, sim_runner::make_campaign_scene(setup, one, {0}), files);
      } catch (const std::exception& e) {
        std::cerr << "uav-sim: error: picture: " << e.what() << "\n";
        return 2;
      }
    }
    return 0;
  }

  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = cpu_s(RUSAGE_SELF) + cpu_s(RUSAGE_CHILDREN);
  const std::vector<sim_runner::MissionResult> results =
      sim_runner::run_campaign(setup, o.jobs, o.quiet ? nullptr : progress);
  sim_runner::CampaignRunInfo run;
  run.command = o.command_line;
  run.jobs = o.jobs;
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  run.cpu_s = cpu_s(RUSAGE_SELF) + cpu_s(RUSAGE_CHILDREN) - cpu0;

  int status = 0;
  if (o.json) {
    std::ostringstream js;
    sim_runner::write_campaign_json(setup, results, js);
    if (!write_text_file(files, *o.json, js.str())) {
      status = 2;
    }
  }
  const std::vector<std::size_t> examples = sim_runner::pick_examples(results);
  if (o.svg || o.png) {
    try {
      write_picture(o, sim_runner::make_campaign_scene(setup, results, examples), files);
      const std::string& shown = o.png ? *o.png : *o.svg;
      const auto slash = shown.find_last_of('/');
      run.picture = slash == std::string::npos ? shown : shown.substr(slash + 1);
      if (shown.find("docs/") != std::string::npos) {
        run.picture = shown.substr(shown.find("docs/") + 5);
      }
    } catch (const std::exception& e) {
      std::cerr << "uav-sim: error: picture: " << e.what() << "\n";
      status = 2;
    }
  }
  if (o.markdown) {
    std::ostringstream md;
    sim_runner::write_campaign_markdown(setup, results, run, examples, md);
    if (!write_text_file(files, *o.markdown, md.str())) {
      status = 2;
    }
  }
  // The claim under test: no ground contact and no clearance violation of
  // the engine-aware policy in any mission where it flew a route.
  std::size_t unsafe = 0;
  std::size_t witnessed = 0;
  std::size_t missed_landings = 0;
  for (const sim_runner::MissionResult& r : results) {
    const sim_runner::PolicyOutcome& e = r.outcome[static_cast<std::size_t>(sim_runner::Policy::kEngineAware)];
    if (r.mission.faults.engine_failure) {
      // Engine out: where a site was reachable (the campaign's oracle), it lands.
      missed_landings += e.engine_failed && !e.goal_reached && e.site_reachable && !e.landed_at_site ? 1U : 0U;
      continue;
    }
    const bool bad = e.route && (e.ground_contact || e.clearance_violation);
    unsafe += bad ? 1U : 0U;
    witnessed += bad && sim_runner::feasible_witness(r) != nullptr ? 1U : 0U;
  }
  if (!o.quiet) {
    text << "uav-sim campaign: " << results.size() << " missions, seed " << setup.options.seed << ", " << o.jobs
         << " job" << (o.jobs == 1 ? "" : "s") << ", " << uavexport::fixed(run.wall_s, 1) << " s wall, "
         << uavexport::fixed(run.cpu_s, 1) << " s CPU\n";
    for (sim_runner::Policy p : sim_runner::kPolicies) {
      const sim_runner::PolicyCounts c = sim_runner::count(results, p);
      text << "  " << sim_runner::title(p) << ":";
      for (std::size_t k = 0; k < sim_runner::kOutcomeCount; ++k) {
        text << " " << sim_runner::to_string(sim_runner::kOutcomes[k]) << " " << c.count[k]
             << (k + 1 < sim_runner::kOutcomeCount ? "," : "");
      }
      text << "\n";
    }
    text << "  engine-aware, powered missions with a route and a clearance violation or ground contact: " << unsafe
         << " (" << witnessed << " where another policy flew the mission safely to the goal)\n";
    for (sim_runner::Policy p : sim_runner::kPolicies) {
      const sim_runner::EngineFailureCounts c = sim_runner::count_engine_failures(results, p);
      text << "  " << sim_runner::title(p) << ", engine failures: " << c.missions << " missions, "
           << c.failed_in_flight << " failed in flight, site reachable " << c.reachable << ", landed at a site "
           << c.landed << " (" << c.landed_reachable << " where reachable), ground contacts " << c.ground_contacts
           << "\n";
    }
    text << "  engine-aware, engine failures with a site reachable and no landing: " << missed_landings << "\n";
  }
  if (status != 0) {
    return status;
  }
  return unsafe == 0 && missed_landings == 0 ? 0 : 1;
}

}  // namespace uav_sim
