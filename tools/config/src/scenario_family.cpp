#include "uavcfg/scenario_family.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "uavcfg/splitmix64.hpp"

namespace uavcfg {

const char* to_string(FamilyClass c) noexcept {
  switch (c) {
    case FamilyClass::kFree: return "free";
    case FamilyClass::kClimb: return "climb";
    case FamilyClass::kDescent: return "descent";
  }
  return "?";
}

namespace {

// The family must be the same on every platform: our own generator.
using Rng = SplitMix64;

// Values are rounded to what the file prints, before anything is derived from
// them, so the file is exactly the scenario the generator reasoned about.
double round_to(double v, double step) { return std::round(v / step) * step; }

struct Peak {
  double x, y, h, s;
};

double terrain(const std::vector<Peak>& peaks, double x, double y) {
  double z = 0.0;
  for (const Peak& p : peaks) {
    const double dx = x - p.x;
    const double dy = y - p.y;
    z += p.h * std::exp(-(dx * dx + dy * dy) / (p.s * p.s));
  }
  return z;
}

std::string num(double v, int decimals) {
  std::array<char, 64> buf{};
  std::snprintf(buf.data(), buf.size(), "%.*f", decimals, v);
  return buf.data();
}

constexpr double kClearanceM = 100.0;
constexpr double kEndpointMarginM = 150.0;  // above the clearance floor
constexpr double kTopMarginM = 150.0;       // below the box top
constexpr double kMinSeparationM = 2500.0;  // horizontal start-goal distance
constexpr double kEdgeMarginM = 300.0;      // start/goal from the box sides

}  // namespace

FamilyScenario make_family_scenario(std::uint64_t family_seed, std::size_t index) {
  Rng rng(family_seed * 0x2545F4914F6CDD1DULL ^ (static_cast<std::uint64_t>(index) + 1U) * 0x9E3779B97F4A7C15ULL);
  for (int attempt = 0; attempt < 64; ++attempt) {
    const double X = round_to(rng.uniform(7000.0, 10000.0), 100.0);
    const double Y = round_to(rng.uniform(7000.0, 10000.0), 100.0);
    const double Z = round_to(rng.uniform(3000.0, 4000.0), 100.0);
    const int npk = 2 + static_cast<int>(rng.uniform() * 5.0);  // 2..6
    std::vector<Peak> peaks;
    for (int k = 0; k < npk && k < 6; ++k) {
      Peak p{};
      p.x = round_to(rng.uniform(0.1 * X, 0.9 * X), 10.0);
      p.y = round_to(rng.uniform(0.1 * Y, 0.9 * Y), 10.0);
      p.h = round_to(rng.uniform(800.0, Z - 500.0), 10.0);
      p.s = round_to(rng.uniform(700.0, 1800.0), 10.0);
      peaks.push_back(p);
    }
    const double theta_deg = round_to(rng.uniform(10.0, 30.0), 0.01);
    const double beta_deg = round_to(rng.uniform(25.0, 60.0), 0.01);
    const double lmin = round_to(rng.uniform(500.0, 1500.0), 1.0);
    const double r = rng.uniform();
    const FamilyClass kind = r < 0.4 ? FamilyClass::kFree : (r < 0.7 ? FamilyClass::kClimb : FamilyClass::kDescent);
    bool has_heading = rng.uniform() < 0.5;
    const double heading_draw = rng.uniform();
    const double steep = rng.uniform(1.05, 1.6);
    const double tan_theta = std::tan(theta_deg * std::numbers::pi / 180.0);
    const double top = Z - kTopMarginM;

    for (int tries = 0; tries < 400; ++tries) {
      const double sx = round_to(rng.uniform(kEdgeMarginM, X - kEdgeMarginM), 1.0);
      const double sy = round_to(rng.uniform(kEdgeMarginM, Y - kEdgeMarginM), 1.0);
      const double gx = round_to(rng.uniform(kEdgeMarginM, X - kEdgeMarginM), 1.0);
      const double gy = round_to(rng.uniform(kEdgeMarginM, Y - kEdgeMarginM), 1.0);
      const double H = std::hypot(gx - sx, gy - sy);
      if (H < kMinSeparationM) {
        continue;
      }
      const double floor_s = terrain(peaks, sx, sy) + kClearanceM + kEndpointMarginM;
      const double floor_g = terrain(peaks, gx, gy) + kClearanceM + kEndpointMarginM;
      if (floor_s > top || floor_g > top) {
        continue;
      }
      const double u1 = rng.uniform();
      const double u2 = rng.uniform();
      double zs = 0.0;
      double zg = 0.0;
      if (kind == FamilyClass::kFree) {
        zs = floor_s + u1 * (top - floor_s);
        zg = floor_g + u2 * (top - floor_g);
        if (std::fabs(zg - zs) > tan_theta * H) {
          continue;  // that would be a climb/descent case; "free" means not steeper than theta
        }
      } else {
        const double dz = tan_theta * steep * H;
        // Low end at lo, high end lo + dz; both inside [floor, top].
        const double floor_low = kind == FamilyClass::kClimb ? floor_s : floor_g;
        const double floor_high = kind == FamilyClass::kClimb ? floor_g : floor_s;
        const double lo = std::max(floor_low, floor_high - dz);
        const double hi = top - dz;
        if (!(hi >= lo)) {
          continue;
        }
        const double low = lo + u1 * std::min(hi - lo, 400.0);
        if (kind == FamilyClass::kClimb) {
          zs = low;
          zg = low + dz;
        } else {
          zg = low;
          zs = low + dz;
        }
      }
      zs = round_to(zs, 0.1);
      zg = round_to(zg, 0.1);
      // Rounding must not push an endpoint below its floor.
      if (zs < floor_s - kEndpointMarginM + 1.0 || zg < floor_g - kEndpointMarginM + 1.0 || zs > Z || zg > Z) {
        continue;
      }
      const double straight_deg = std::atan2(std::fabs(zg - zs), H) * 180.0 / std::numbers::pi;
      // A start heading is drawn uniformly, then turned in steps of 15 deg
      // until a straight flight of 2 l_min along it stays 200 m inside the
      // box: a heading straight into a nearby side leaves no route at all
      // when turns are tight, which says nothing about the planner.
      double heading_deg = round_to(heading_draw * 360.0, 0.1);
      if (has_heading) {
        bool fits = false;
        for (int k = 0; k < 24 && !fits; ++k) {
          const double a = (heading_deg + 15.0 * k) * std::numbers::pi / 180.0;
          const double ex = sx + 2.0 * lmin * std::cos(a);
          const double ey = sy + 2.0 * lmin * std::sin(a);
          fits = ex > 200.0 && ex < X - 200.0 && ey > 200.0 && ey < Y - 200.0;
          if (fits) {
            heading_deg = round_to(std::fmod(heading_deg + 15.0 * k, 360.0), 0.1);
          }
        }
        has_heading = fits;
      }

      std::array<char, 16> name{};
      std::snprintf(name.data(), name.size(), "f%03zu", index);
      std::ostringstream o;
      o << "# Scenario family (uav-plan family), seed " << family_seed << ", scenario " << index << ": class "
        << to_string(kind) << ".\n";
      o << "# Straight line start -> goal: " << num(H, 0) << " m horizontal, climb " << num(straight_deg, 2)
        << " deg against a limit of " << num(theta_deg, 2) << " deg"
        << (kind == FamilyClass::kFree ? "" : " (steeper: the route must lengthen its horizontal path)") << ".\n";
      o << "[world]\n";
      o << "x_m = [0.0, " << num(X, 1) << "]\n";
      o << "y_m = [0.0, " << num(Y, 1) << "]\n";
      o << "z_m = [0.0, " << num(Z, 1) << "]\n";
      o << "clearance_m = " << num(kClearanceM, 1) << "\n";
      for (const Peak& p : peaks) {
        o << "\n[[world.peak]]\n";
        o << "x_m = " << num(p.x, 1) << "\ny_m = " << num(p.y, 1) << "\nheight_m = " << num(p.h, 1)
          << "\nspread_m = " << num(p.s, 1) << "\n";
      }
      o << "\n[mission]\n";
      o << "start_m = [" << num(sx, 1) << ", " << num(sy, 1) << ", " << num(zs, 1) << "]\n";
      o << "goal_m = [" << num(gx, 1) << ", " << num(gy, 1) << ", " << num(zg, 1) << "]\n";
      if (has_heading) {
        o << "start_heading_deg = " << num(heading_deg, 1) << "\n";
      }
      o << "\n[limits]\n";
      o << "max_climb_deg = " << num(theta_deg, 2) << "\n";
      o << "max_turn_deg = " << num(beta_deg, 2) << "\n";
      o << "min_segment_m = " << num(lmin, 1) << "\n";
      o << "range_m = 285000.0\n";
      o << "\n[planner]\nsamples = 300\nseed = 1\n";
      FamilyScenario out;
      out.name = name.data();
      out.kind = kind;
      out.toml = o.str();
      return out;
    }
  }
  throw std::runtime_error("scenario family: could not place start and goal for scenario " + std::to_string(index));
}

}  // namespace uavcfg
