#include "uavcfg/profile_loader.hpp"

#include <cmath>
#include <string_view>

#include "detmath/detmath.hpp"
#include "perf_model/config.hpp"

namespace uavcfg {

namespace {

using perf_model::ClimbSpeedPolicy;
using perf_model::CruiseSpeedPolicy;
using perf_model::LapseLaw;
using perf_model::Profile;
using perf_model::ProfileStatus;

using detmath::kDegToRad;
constexpr double kWPerKw = 1000.0;
constexpr double kJPerKwh = 3.6e6;
constexpr double kMPerKm = 1000.0;
constexpr double kSPerH = 3600.0;

// Where a validation failure is reported: table and key in the file.
struct StatusKey {
  ProfileStatus status;
  const char* table;
  const char* key;
};
constexpr StatusKey kStatusKeys[] = {
    {ProfileStatus::kBadAirframeMass, "airframe", "mass_kg"},
    {ProfileStatus::kBadWingArea, "airframe", "wing_area_m2"},
    {ProfileStatus::kBadCd0, "airframe", "cd0"},
    {ProfileStatus::kBadInducedDrag, "airframe", "k_induced"},
    {ProfileStatus::kBadClMax, "airframe", "cl_max"},
    {ProfileStatus::kBadStructuralLimit, "airframe", "n_z_structural"},
    {ProfileStatus::kBadEnginePower, "engine", "power_sl_kw"},
    {ProfileStatus::kBadEngineMass, "engine", "mass_kg"},
    {ProfileStatus::kBadSfc, "engine", "sfc_kg_per_kwh"},
    {ProfileStatus::kBadPropellerEfficiency, "propeller", "efficiency"},
    {ProfileStatus::kBadFuelFraction, "fuel", "fraction"},
    {ProfileStatus::kBadCruiseSpeed, "cruise", "speed_mps"},
    {ProfileStatus::kBadCruisePolicy, "cruise", "policy"},
    {ProfileStatus::kBadClimbPolicy, "climb", "policy"},
    {ProfileStatus::kBadClimbSpeed, "climb", "speed_mps"},
    {ProfileStatus::kBadDesignAltitude, "design", "altitude_m"},
    {ProfileStatus::kBadDesignIsaOffset, "design", "isa_offset_k"},
    {ProfileStatus::kBadMinSegment, "limits", "min_segment_m"},
    {ProfileStatus::kBadMaxTurn, "limits", "max_turn_deg"},
    {ProfileStatus::kBadBandLayout, "bands", ""},
    {ProfileStatus::kBadFallback, "fallback", ""},
    {ProfileStatus::kBadLapseLaw, "model", "lapse"},
    {ProfileStatus::kDesignNotFlyable, "design", ""},
    {ProfileStatus::kCruiseAboveVmax, "cruise", "speed_mps"},
    {ProfileStatus::kDesignImplausible, "design", ""},
};

std::string dotted(const char* table, const char* key) {
  return std::string_view(key).empty() ? std::string(table) : std::string(table) + "." + key;
}

CruiseSpeedPolicy parse_cruise_policy(TableReader& t) {
  const std::string s = t.optional_string("policy").value_or("fraction_of_vmax");
  if (s == "fraction_of_vmax") return CruiseSpeedPolicy::kFractionOfVmax;
  if (s == "fixed") return CruiseSpeedPolicy::kFixed;
  t.fail("policy", "'" + s + "' is not one of \"fraction_of_vmax\", \"fixed\"");
}

ClimbSpeedPolicy parse_climb_policy(TableReader& t, const std::string& s) {
  if (s == "min_drag") return ClimbSpeedPolicy::kMinDrag;
  if (s == "min_power") return ClimbSpeedPolicy::kMinPower;
  if (s == "fixed") return ClimbSpeedPolicy::kFixed;
  t.fail("policy", "'" + s + "' is not one of \"min_drag\", \"min_power\", \"fixed\"");
}

// Numbers: TableReader checks presence, type and finiteness; the physical
// ranges are validate_profile's (one source of truth), reported below.
void read_airframe(TableReader& t, Profile& p) {
  p.airframe.mass_kg = t.number("mass_kg");
  p.airframe.wing_area_m2 = t.number("wing_area_m2");
  p.airframe.cd0 = t.number("cd0");
  p.airframe.k_induced = t.number("k_induced");
  p.airframe.cl_max = t.number("cl_max");
  p.airframe.n_z_structural = t.number("n_z_structural");
  t.finish();
}

void read_engine(TableReader& t, Profile& p) {
  p.engine.power_sl_w = t.number("power_sl_kw") * kWPerKw;
  p.engine.mass_kg = t.number("mass_kg");
  p.engine.sfc_kg_per_j = t.number("sfc_kg_per_kwh") / kJPerKwh;
  t.finish();
}

void read_climb(std::optional<TableReader> t, Profile& p) {
  p.climb.policy = ClimbSpeedPolicy::kMinDrag;
  p.climb.speed_mps = 0.0;
  if (!t) {
    return;
  }
  p.climb.policy = parse_climb_policy(*t, t->optional_string("policy").value_or("min_drag"));
  const std::optional<double> v = t->optional_number("speed_mps");
  if (p.climb.policy == ClimbSpeedPolicy::kFixed) {
    if (!v) {
      t->fail("speed_mps", "missing (required with policy = \"fixed\")");
    }
    p.climb.speed_mps = *v;
  } else if (v) {
    t->fail("speed_mps", "only allowed with policy = \"fixed\"");
  }
  t->finish();
}

void read_bands(std::optional<TableReader> t, Profile& p) {
  p.bands.base_m = 0.0;
  p.bands.step_m = 250.0;
  p.bands.count = 17;
  if (!t) {
    return;
  }
  p.bands.base_m = t->optional_number("base_m").value_or(0.0);
  p.bands.step_m = t->optional_number("step_m").value_or(250.0);
  p.bands.count = static_cast<std::uint8_t>(
      t->optional_integer_in("count", 1, static_cast<std::int64_t>(perf_model::kMaxAltitudeBands)).value_or(17));
  t->finish();
}

void read_fallback(TableReader& t, Profile& p) {
  p.fallback.max_climb_rad = t.number("max_climb_deg") * kDegToRad;
  p.fallback.max_turn_rad = t.number("max_turn_deg") * kDegToRad;
  p.fallback.climb_rate_mps = t.number("climb_rate_mps");
  p.fallback.range_m = t.number("range_km") * kMPerKm;
  p.fallback.endurance_s = t.number("endurance_h") * kSPerH;
  t.finish();
}

}  // namespace

LapseLaw parse_lapse_law(const std::string& text, const std::string& what) {
  if (text == "corrected") return LapseLaw::kCorrected;
  if (text == "printed") return LapseLaw::kPrinted;
  throw ConfigError(what + ": '" + text + "' is not one of \"corrected\", \"printed\"");
}

Profile read_profile(TableReader& root) {
  Profile p{};
  {
    TableReader t = root.table("airframe");
    read_airframe(t, p);
  }
  {
    TableReader t = root.table("engine");
    read_engine(t, p);
  }
  {
    TableReader t = root.table("propeller");
    p.propeller.efficiency = t.number("efficiency");
    t.finish();
  }
  {
    TableReader t = root.table("fuel");
    p.fuel.fraction = t.number("fraction");
    t.finish();
  }
  {
    TableReader t = root.table("cruise");
    p.cruise.speed_mps = t.number("speed_mps");
    p.cruise.policy = parse_cruise_policy(t);
    t.finish();
  }
  read_climb(root.optional_table("climb"), p);
  {
    TableReader t = root.table("design");
    p.design.altitude_m = t.number("altitude_m");
    p.design.isa_offset_k = t.optional_number("isa_offset_k").value_or(0.0);
    t.finish();
  }
  {
    TableReader t = root.table("limits");
    p.limits.min_segment_m = t.number("min_segment_m");
    p.limits.max_turn_rad = t.optional_number("max_turn_deg").value_or(90.0) * kDegToRad;
    t.finish();
  }
  read_bands(root.optional_table("bands"), p);
  {
    TableReader t = root.table("fallback");
    read_fallback(t, p);
  }
  p.model.lapse = LapseLaw::kCorrected;
  if (std::optional<TableReader> t = root.optional_table("model")) {
    if (std::optional<std::string> s = t->optional_string("lapse")) {
      try {
        p.model.lapse = parse_lapse_law(*s, t->key_path("lapse"));
      } catch (const ConfigError&) {
        t->fail("lapse", "'" + *s + "' is not one of \"corrected\", \"printed\"");
      }
    }
    t->finish();
  }
  p.model.design_lapse = p.model.lapse;
  root.finish();

  const ProfileStatus status = perf_model::validate_profile(p);
  if (status != ProfileStatus::kOk) {
    for (const StatusKey& sk : kStatusKeys) {
      if (sk.status == status) {
        throw ConfigError(root.file() + ": key '" + dotted(sk.table, sk.key) +
                          "': invalid profile: " + perf_model::to_string(status));
      }
    }
    throw ConfigError(root.file() + ": invalid profile: " + perf_model::to_string(status));
  }
  return p;
}

Profile load_profile(const std::string& path) {
  const Document doc(path);
  TableReader root = doc.root();
  return read_profile(root);
}

}  // namespace uavcfg
