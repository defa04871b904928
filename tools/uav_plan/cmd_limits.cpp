// uav-plan limits: the engine-derived flight limits (seed formulas (3)-(33))
// of a profile at one condition, human-readable or as JSON.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>

#include "detmath/detmath.hpp"
#include "export/json_writer.hpp"
#include "perf_model/config.hpp"
#include "perf_model/performance_model.hpp"
#include "uavcfg/profile_loader.hpp"
#include "uavcli/args.hpp"
#include "uavcli/outputs.hpp"

namespace {

using perf_model::FlightCondition;
using perf_model::FlightLimits;
using perf_model::InputFault;
using perf_model::LimitsStatus;
using perf_model::Profile;

using detmath::kRadToDeg;

constexpr const char* kHelp =
    "usage: uav-plan limits --profile FILE [--pressure-pa P | --altitude-m H]\n"
    "                       [--oat-k T | --isa-offset-k dT] [--airspeed-mps V] [--mass-kg M]\n"
    "                       [--fuel-kg F] [--power-kw P_measured] [--lapse printed|corrected]\n"
    "                       [--fallback] [--json]\n"
    "\n"
    "Flight limits that the engine allows at one condition (seed formulas (3)-(33), lapse (8)\n"
    "on the given static pressure and temperature), plus the per-altitude band table.\n"
    "\n"
    "  --profile FILE       aircraft profile (TOML), e.g. profiles/uav1.toml\n"
    "  --pressure-pa P      measured static pressure [Pa] (preferred)\n"
    "  --altitude-m H       pressure altitude [m] (instead of --pressure-pa)\n"
    "                       neither: the profile's design altitude and ISA offset\n"
    "  --oat-k T            measured outside air temperature [K] (preferred)\n"
    "  --isa-offset-k dT    temperature offset from ISA [K] (instead of --oat-k; default 0)\n"
    "  --airspeed-mps V     live true airspeed [m/s]; turn limits at min(V, policy cruise speed)\n"
    "  --mass-kg M          current mass [kg] (default: take-off mass, or dry mass + --fuel-kg)\n"
    "  --fuel-kg F          fuel remaining [kg] (default: full tank, or from --mass-kg)\n"
    "  --power-kw P         measured full-throttle shaft power [kW]: engine health factor\n"
    "  --lapse LAW          override the profile's lapse law (8): corrected | printed (the\n"
    "                       design point and its cruise fraction stay on the profile's law)\n"
    "  --fallback           print the profile's conservative fallback limits instead\n"
    "  --json               JSON on stdout instead of text\n"
    "\n"
    "Exit status: 0 limits computed, 1 computed but the aircraft cannot climb or cannot\n"
    "sustain a turn there (status no_climb / no_sustained_turn), or the model's result there is\n"
    "implausible (status implausible: top speed at or above Mach 0.5), 2 bad usage or input.\n";

std::string fault_option(InputFault f) {
  switch (f) {
    case InputFault::kNoAltitudeSource: return "--pressure-pa/--altitude-m";
    case InputFault::kStaticPressure: return "--pressure-pa";
    case InputFault::kAltitude: return "--altitude-m";
    case InputFault::kOat: return "--oat-k";
    case InputFault::kIsaOffset: return "--isa-offset-k";
    case InputFault::kAirspeed: return "--airspeed-mps";
    case InputFault::kMass: return "--mass-kg";
    case InputFault::kFuel: return "--fuel-kg";
    case InputFault::kMeasuredPower: return "--power-kw";
    case InputFault::kNone: break;
  }
  return "input";
}

std::string fault_reason(InputFault f) {
  using namespace perf_model;
  std::ostringstream os;
  switch (f) {
    case InputFault::kStaticPressure:
    case InputFault::kAltitude:
      os << "pressure altitude must be in [" << kMinPressureAltitudeM << ", " << kMaxPressureAltitudeM << "] m";
      break;
    case InputFault::kOat:
      os << "OAT must be in [" << kMinOatK << ", " << kMaxOatK << "] K and within " << kMaxAbsIsaOffsetK
         << " K of ISA at that pressure altitude";
      break;
    case InputFault::kIsaOffset:
      os << "ISA offset must be within +/-" << kMaxAbsIsaOffsetK << " K (and the OAT in [" << kMinOatK << ", "
         << kMaxOatK << "] K)";
      break;
    case InputFault::kAirspeed: os << "true airspeed must be in [0, " << kMaxTrueAirspeedMps << "] m/s"; break;
    case InputFault::kMass:
      os << "mass must be in [" << kMinMassOfDryMass << " x dry mass, " << kMaxMassOfTakeoffMass
         << " x take-off mass]";
      break;
    case InputFault::kFuel:
      os << "fuel must be in [0, " << kMaxFuelOfCapacity << " x take-off fuel] and leave at least "
         << kMinMassOfDryMass << " x dry mass";
      break;
    case InputFault::kMeasuredPower:
      os << "measured power must be >= 0 and at most " << kMaxHealthFactor << " x the model power here";
      break;
    case InputFault::kNoAltitudeSource: os << "no pressure or altitude given"; break;
    case InputFault::kNone: break;
  }
  return os.str();
}

// JSON number: finite values with 12 significant digits, null otherwise.
std::string num(double v) {
  if (!std::isfinite(v)) {
    return "null";
  }
  std::ostringstream os;
  os << std::setprecision(12) << v;
  return os.str();
}

// JSON strings through the project's one quoting (escapes, UTF-8 checked).
std::string json_string(const std::string& s) { return uavexport::json_quote(s); }

const char* boolean(bool b) { return b ? "true" : "false"; }

void write_json(std::ostream& os, const std::string& path, const Profile& p, const FlightLimits& L) {
  os << "{\n";
  const auto kv = [&os](const char* key, const std::string& value, bool last = false) {
    os << "  \"" << key << "\": " << value << (last ? "\n" : ",\n");
  };
  kv("profile", json_string(path));
  kv("status", json_string(to_string(L.status)));
  kv("input_fault", json_string(to_string(L.input_fault)));
  kv("is_fallback", boolean(L.is_fallback));
  kv("lapse", json_string(to_string(p.model.lapse)));
  kv("cruise_policy", json_string(to_string(p.cruise.policy)));
  kv("climb_policy", json_string(to_string(p.climb.policy)));
  kv("pressure_altitude_m", num(L.pressure_altitude_m));
  kv("static_pressure_pa", num(L.static_pressure_pa));
  kv("oat_k", num(L.oat_k));
  kv("isa_offset_k", num(L.isa_offset_k));
  kv("density_kg_m3", num(L.density_kg_m3));
  kv("mass_kg", num(L.mass_kg));
  kv("fuel_kg", num(L.fuel_kg));
  kv("turn_airspeed_mps", num(L.turn_airspeed_mps));
  kv("cruise_speed_mps", num(L.cruise_speed_mps));
  kv("climb_speed_mps", num(L.climb_speed_mps));
  kv("model_power_kw", num(L.model_power_w / 1000.0));
  kv("health_factor", num(L.health_factor));
  kv("health_clamped", boolean(L.health_clamped));
  kv("available_power_kw", num(L.available_power_w / 1000.0));
  kv("theta_max_deg", num(L.theta_max_rad * kRadToDeg));
  kv("theta_max_exact_deg", num(L.theta_max_exact_rad * kRadToDeg));
  kv("theta_best_deg", num(L.theta_best_rad * kRadToDeg));
  kv("theta_best_speed_mps", num(L.theta_best_speed_mps));
  kv("climb_rate_max_mps", num(L.climb_rate_max_mps));
  kv("climb_possible", boolean(L.climb_possible));
  kv("n_z_max", num(L.n_z_max));
  kv("n_z_limit", json_string(to_string(L.n_z_limit)));
  kv("r_min_m", num(L.r_min_m));
  kv("beta_max_deg", num(L.beta_max_rad * kRadToDeg));
  kv("sustained_turn", boolean(L.sustained_turn));
  kv("min_segment_m", num(L.min_segment_m));
  kv("range_km", num(L.range_m / 1000.0));
  kv("endurance_h", num(L.endurance_s / 3600.0));
  kv("endurance_breguet_h", num(L.endurance_breguet_s / 3600.0));
  kv("v_stall_mps", num(L.v_stall_mps));
  kv("v_md_mps", num(L.v_md_mps));
  kv("v_mp_mps", num(L.v_mp_mps));
  kv("v_max_mps", num(L.v_max_mps));
  kv("level_flight", boolean(L.level_flight));
  kv("band_base_m", num(L.band_base_m));
  kv("band_step_m", num(L.band_step_m));
  os << "  \"bands\": [";
  for (std::uint8_t i = 0; i < L.band_count; ++i) {
    const auto& b = L.bands[i];
    os << (i == 0 ? "\n" : ",\n") << "    {\"altitude_m\": " << num(b.altitude_m)
       << ", \"theta_max_deg\": " << num(b.theta_max_rad * kRadToDeg)
       << ", \"beta_max_deg\": " << num(b.beta_max_rad * kRadToDeg) << ", \"r_min_m\": " << num(b.r_min_m)
       << ", \"climb_rate_max_mps\": " << num(b.climb_rate_max_mps)
       << ", \"sustained_turn\": " << boolean(b.sustained_turn) << "}";
  }
  os << (L.band_count > 0 ? "\n  ]\n" : "]\n") << "}\n";
}

// Fixed-point text with `prec` decimals; "n/a" for NaN.
std::string fx(double v, int prec) {
  if (std::isnan(v)) {
    return "n/a";
  }
  std::ostringstream os;
  os << std::fixed << std::setprecision(prec) << v;
  return os.str();
}

std::string radius(double r_m) {
  return r_m >= perf_model::kNoTurnRadiusM ? std::string("none") : fx(r_m, 1) + " m";
}

void write_text(std::ostream& os, const std::string& path, const Profile& p, const FlightLimits& L) {
  os << "profile    " << path << "  (lapse " << to_string(p.model.lapse) << ", cruise policy "
     << to_string(p.cruise.policy) << ", climb speed " << to_string(p.climb.policy) << ")\n";
  os << "status     " << to_string(L.status);
  if (L.is_fallback) {
    os << "  (fallback table, not a model result)";
  }
  if (L.status == LimitsStatus::kImplausible) {
    os << "  (the model's top speed " << fx(L.v_max_mps, 1) << " m/s is at or above Mach "
       << fx(perf_model::kMaxPlausibleMach, 1) << ": every limit is the most restrictive value)";
  }
  os << "\n\n";
  os << "condition  pressure altitude " << fx(L.pressure_altitude_m, 1) << " m, static pressure "
     << fx(L.static_pressure_pa, 1) << " Pa, OAT " << fx(L.oat_k, 2) << " K (ISA" << (L.isa_offset_k < 0 ? "" : "+")
     << fx(L.isa_offset_k, 2) << " K), density " << fx(L.density_kg_m3, 4) << " kg/m^3\n";
  os << "           mass " << fx(L.mass_kg, 2) << " kg, fuel " << fx(L.fuel_kg, 3) << " kg\n";
  os << "power      model " << fx(L.model_power_w / 1000.0, 3) << " kW x health " << fx(L.health_factor, 4)
     << (L.health_clamped ? " (clamped)" : "") << " = available " << fx(L.available_power_w / 1000.0, 3) << " kW\n";
  os << "speeds     v_stall " << fx(L.v_stall_mps, 2) << ", v_md " << fx(L.v_md_mps, 2) << ", v_mp "
     << fx(L.v_mp_mps, 2) << ", v_max " << fx(L.v_max_mps, 3) << ", cruise (policy) " << fx(L.cruise_speed_mps, 3)
     << " m/s\n\n";
  os << "climb      theta_max " << fx(L.theta_max_rad * kRadToDeg, 3) << " deg at " << fx(L.climb_speed_mps, 2)
     << " m/s (exact L = G cos theta: " << fx(L.theta_max_exact_rad * kRadToDeg, 3) << " deg; best angle "
     << fx(L.theta_best_rad * kRadToDeg, 3) << " deg at " << fx(L.theta_best_speed_mps, 2) << " m/s)\n";
  os << "           v_y,max " << fx(L.climb_rate_max_mps, 3) << " m/s\n";
  os << "turn       at " << fx(L.turn_airspeed_mps, 3) << " m/s: n_z,max " << fx(L.n_z_max, 4) << " ("
     << to_string(L.n_z_limit) << "), r_min " << radius(L.r_min_m) << ", beta_max "
     << fx(L.beta_max_rad * kRadToDeg, 3) << " deg" << (L.sustained_turn ? "" : "  (no sustained turn)") << "\n";
  os << "mission    l_min " << fx(L.min_segment_m, 0) << " m, range " << fx(L.range_m / 1000.0, 2)
     << " km, endurance (32) " << fx(L.endurance_s / 3600.0, 3) << " h (Breguet "
     << fx(L.endurance_breguet_s / 3600.0, 3) << " h)\n\n";
  os << "bands (same dT, health and mass; each band holds the worse of its two edges):\n";
  os << "        band [m]  theta_max_deg  beta_max_deg     r_min_m  climb_rate_mps\n";
  for (std::uint8_t i = 0; i < L.band_count; ++i) {
    const auto& b = L.bands[i];
    const std::string band = fx(b.altitude_m, 0) + "-" + fx(b.altitude_m + L.band_step_m, 0);
    os << "  " << std::setw(14) << band << "  " << std::setw(13) << fx(b.theta_max_rad * kRadToDeg, 3) << "  "
       << std::setw(12) << fx(b.beta_max_rad * kRadToDeg, 3) << "  " << std::setw(10)
       << (b.sustained_turn ? fx(b.r_min_m, 1) : std::string("none")) << "  " << std::setw(14)
       << fx(b.climb_rate_max_mps, 3) << "\n";
  }
}

}  // namespace

int cmd_limits(int argc, char** argv, uavcli::OutputFiles& /*files: writes only to stdout*/) {
  const uavcli::Args args(argc, argv,
                          {"profile", "pressure-pa", "altitude-m", "oat-k", "isa-offset-k", "airspeed-mps", "mass-kg",
                           "fuel-kg", "power-kw", "lapse"},
                          {"json", "fallback"});
  if (args.help_requested()) {
    std::cout << kHelp;
    return 0;
  }
  args.expect_positional(0, 0, "");
  args.exclusive("pressure-pa", "altitude-m");
  args.exclusive("oat-k", "isa-offset-k");
  const std::optional<std::string> path = args.value("profile");
  if (!path) {
    throw uavcli::UsageError("missing --profile FILE");
  }
  Profile profile = uavcfg::load_profile(*path);
  if (const auto law = args.value("lapse")) {
    try {
      profile.model.lapse = uavcfg::parse_lapse_law(*law, "--lapse");
    } catch (const uavcfg::ConfigError& e) {
      throw uavcli::UsageError(e.what());
    }
    if (const auto s = perf_model::validate_profile(profile); s != perf_model::ProfileStatus::kOk) {
      throw uavcli::UsageError(std::string("--lapse ") + *law + ": the profile is invalid with this law: " +
                               perf_model::to_string(s));
    }
  }

  FlightLimits limits{};
  if (args.flag("fallback")) {
    perf_model::make_fallback_limits(profile, limits);
  } else {
    FlightCondition c = FlightCondition::unknown();
    c.static_pressure_pa = args.number("pressure-pa").value_or(c.static_pressure_pa);
    c.altitude_m = args.number("altitude-m").value_or(c.altitude_m);
    c.oat_k = args.number("oat-k").value_or(c.oat_k);
    c.isa_offset_k = args.number("isa-offset-k").value_or(c.isa_offset_k);
    c.tas_mps = args.number("airspeed-mps").value_or(c.tas_mps);
    c.mass_kg = args.number("mass-kg").value_or(c.mass_kg);
    c.fuel_kg = args.number("fuel-kg").value_or(c.fuel_kg);
    if (const auto kw = args.number("power-kw")) {
      c.measured_power_w = *kw * 1000.0;
    }
    if (std::isnan(c.static_pressure_pa) && std::isnan(c.altitude_m)) {
      c.altitude_m = profile.design.altitude_m;
      if (std::isnan(c.oat_k) && std::isnan(c.isa_offset_k)) {
        c.isa_offset_k = profile.design.isa_offset_k;
      }
    }
    perf_model::compute_limits(profile, c, limits);
    if (limits.status == LimitsStatus::kInvalidInput) {
      throw uavcli::UsageError(fault_option(limits.input_fault) + ": " + fault_reason(limits.input_fault));
    }
    if (limits.status == LimitsStatus::kInvalidProfile) {  // load_profile validated it: not expected
      throw uavcfg::ConfigError(*path + ": invalid profile");
    }
  }

  if (args.flag("json")) {
    write_json(std::cout, *path, profile, limits);
  } else {
    write_text(std::cout, *path, profile, limits);
  }
  const bool degraded = limits.status == LimitsStatus::kNoClimb || limits.status == LimitsStatus::kNoSustainedTurn ||
                        limits.status == LimitsStatus::kImplausible;
  return degraded ? 1 : 0;
}
