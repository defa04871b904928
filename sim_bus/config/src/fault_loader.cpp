#include "sim_bus_config/fault_loader.hpp"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>

namespace sim_bus_config {

namespace {

constexpr double kMaxTimeS = 1.0e6;  // 11.6 days of mission time

std::uint64_t to_ns(double s) { return static_cast<std::uint64_t>(std::llround(s * 1e9)); }

std::string fault_type_names() {
  std::string s;
  for (std::size_t i = 0; i < sim_bus::kFaultTypeCount; ++i) {
    s += (i == 0 ? "" : ", ");
    s += sim_bus::to_string(static_cast<sim_bus::FaultType>(i));
  }
  return s;
}

std::string published_message_names() {
  std::string s;
  for (hal::native::MsgId m : sim_bus::kPublishedMessages) {
    s += (s.empty() ? "" : ", ");
    s += hal::native::to_string(m);
  }
  return s;
}

std::string value_signal_names(hal::native::MsgId m) {
  std::string s;
  for (const auto& sig : hal::native::message_signals(m)) {
    if (hal::proto::has_na(sig)) {
      s += (s.empty() ? "" : ", ");
      s += sig.name;
    }
  }
  return s;
}

// Comma-separated signal names -> mask over the message's signals.
std::uint32_t parse_signals(uavcfg::TableReader& t, const std::string& text, hal::native::MsgId m) {
  std::uint32_t mask = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find(',', pos);
    if (end == std::string::npos) {
      end = text.size();
    }
    std::string name = text.substr(pos, end - pos);
    const auto b = name.find_first_not_of(" \t");
    const auto e = name.find_last_not_of(" \t");
    name = b == std::string::npos ? std::string() : name.substr(b, e - b + 1);
    const int idx = sim_bus::signal_index(m, name);
    if (idx < 0 || !hal::proto::has_na(hal::native::message_signals(m)[static_cast<std::size_t>(idx)])) {
      t.fail("signals", "'" + name + "' is not a value signal of " + hal::native::to_string(m) + " (expected: " +
                            value_signal_names(m) + ")");
    }
    mask |= 1U << static_cast<unsigned>(idx);
    pos = end + 1;
  }
  return mask;
}

sim_bus::FaultSpec read_fault(uavcfg::TableReader& t, std::size_t index) {
  sim_bus::FaultSpec f;
  const std::string type = t.string("type");
  if (!sim_bus::parse_fault_type(type, f.type)) {
    t.fail("type", "unknown fault type '" + type + "' (expected one of: " + fault_type_names() + ")");
  }
  using sim_bus::FaultType;
  const bool event = sim_bus::is_event_fault(f.type);
  const auto at = f.type == FaultType::kHotDay ? t.optional_number_in("at_s", 0.0, kMaxTimeS)
                                               : std::optional<double>(t.number_in("at_s", 0.0, kMaxTimeS));
  f.start_ns = to_ns(at.value_or(0.0));
  if (event) {
    if (t.has("duration_s")) {
      t.fail("duration_s", "a " + type + " event has no duration");
    }
  } else if (auto d = t.optional_number_in("duration_s", 1e-6, kMaxTimeS)) {
    f.end_ns = f.start_ns + to_ns(*d);
  }
  if (sim_bus::is_message_fault(f.type)) {
    const std::string msg = t.string("message");
    bool published = false;
    if (sim_bus::parse_message_name(msg, f.message)) {
      for (hal::native::MsgId m : sim_bus::kPublishedMessages) {
        published = published || m == f.message;
      }
    }
    if (!published) {
      t.fail("message", "'" + msg + "' is not a message the simulator publishes (expected one of: " +
                            published_message_names() + ")");
    }
  }
  switch (f.type) {
    case FaultType::kCorruptCrc:
      f.every_n = static_cast<std::uint32_t>(t.optional_integer_in("every_n", 1, 1000000).value_or(1));
      break;
    case FaultType::kNotAvailable:
      if (auto sigs = t.optional_string("signals")) {
        f.signal_mask = parse_signals(t, *sigs, f.message);
      }
      break;
    case FaultType::kErrorFrames: {
      const std::string kind = t.optional_string("kind").value_or("bus_off");
      const sim_bus::ErrorFrameKind* k = sim_bus::find_error_frame_kind(kind);
      if (k == nullptr) {
        t.fail("kind", "unknown error-frame kind '" + kind + "' (expected one of: " +
                           sim_bus::error_frame_kind_names() + ")");
      }
      f.error_class = k->err_class;
      f.error_data = {};
      f.error_data[1] = k->data1;
      f.rate_hz = t.optional_number_in("rate_hz", 0.0, sim_bus::kMaxFaultRateHz).value_or(0.0);
      break;
    }
    case FaultType::kFlood:
      f.rate_hz = t.number_in("rate_hz", 1e-3, sim_bus::kMaxFaultRateHz);
      f.extended = t.optional_boolean("extended").value_or(true);
      break;
    case FaultType::kTxBusy: f.fraction = t.optional_number_in("probability", 1e-6, 1.0).value_or(1.0); break;
    case FaultType::kEnginePowerLoss: f.fraction = t.number_in("fraction", 1e-6, 1.0); break;
    case FaultType::kChtOverheat: f.fraction = t.optional_number_in("cooling_loss", 1e-6, 0.95).value_or(0.7); break;
    case FaultType::kOatStep: f.value_k = t.number_in("delta_k", -60.0, 60.0); break;
    case FaultType::kHotDay: f.value_k = t.number_in("offset_k", -60.0, 60.0); break;
    default: break;
  }
  f.label = "fault[" + std::to_string(index) + "] " + type;
  if (sim_bus::is_message_fault(f.type)) {
    f.label += std::string(" ") + hal::native::to_string(f.message);
  }
  const sim_bus::FaultSpecStatus st = sim_bus::validate(f);
  if (st != sim_bus::FaultSpecStatus::kOk) {
    const char* key = "type";
    switch (st) {
      case sim_bus::FaultSpecStatus::kBadInterval: key = "duration_s"; break;
      case sim_bus::FaultSpecStatus::kBadMessage: key = "message"; break;
      case sim_bus::FaultSpecStatus::kBadSignal: key = "signals"; break;
      case sim_bus::FaultSpecStatus::kBadEveryN: key = "every_n"; break;
      case sim_bus::FaultSpecStatus::kBadRate:
      case sim_bus::FaultSpecStatus::kMissingRate: key = "rate_hz"; break;
      default: break;
    }
    t.fail(key, sim_bus::to_string(st));
  }
  t.finish();
  return f;
}

}  // namespace

sim_bus::LapseLaw parse_truth_lapse(const std::string& text, const std::string& what) {
  for (sim_bus::LapseLaw l : {sim_bus::LapseLaw::kGaggFerrar, sim_bus::LapseLaw::kDensityRatio,
                              sim_bus::LapseLaw::kSeedCorrected}) {
    if (text == sim_bus::to_string(l)) {
      return l;
    }
  }
  throw uavcfg::ConfigError(what + ": unknown lapse law '" + text +
                            "' (expected gagg_ferrar, density_ratio or seed_corrected)");
}

sim_bus::FaultSchedule read_fault_schedule(uavcfg::TableReader& root) {
  sim_bus::FaultSchedule s;
  s.source = root.file();
  s.name = std::filesystem::path(root.file()).stem().string();
  if (auto sch = root.optional_table("schedule")) {
    if (auto n = sch->optional_string("name")) {
      s.name = *n;
    }
    s.description = sch->optional_string("description").value_or("");
    sch->finish();
  }
  if (auto t = root.optional_table("truth")) {
    if (auto seed = t->optional_integer_in("seed", 0, std::numeric_limits<std::int64_t>::max())) {
      s.truth.seed = static_cast<std::uint64_t>(*seed);
    }
    if (auto l = t->optional_string("lapse")) {
      try {
        s.truth.lapse = parse_truth_lapse(*l, t->key_path("lapse"));
      } catch (const uavcfg::ConfigError&) {
        t->fail("lapse", "unknown lapse law '" + *l + "' (expected gagg_ferrar, density_ratio or seed_corrected)");
      }
    }
    s.truth.sea_level_pressure_pa = t->optional_number_in("sea_level_pressure_pa", 80000.0, 110000.0);
    s.truth.isa_offset_k = t->optional_number_in("isa_offset_k", -60.0, 60.0);
    if (auto inv = t->optional_table("inversion")) {
      sim_bus::InversionLayer layer;
      layer.enabled = true;
      layer.base_m = inv->number_in("base_m", sim_bus::kMinAltitudeM, sim_bus::kMaxAltitudeM);
      layer.top_m = inv->number_in("top_m", sim_bus::kMinAltitudeM, sim_bus::kMaxAltitudeM);
      layer.jump_k = inv->number_in("jump_k", -40.0, 40.0);
      if (!(layer.top_m > layer.base_m)) {
        inv->fail("top_m", "must be above base_m");
      }
      inv->finish();
      s.truth.inversion = layer;
    }
    if (auto ad = t->optional_table("air_data")) {
      sim_bus::AirDataConfig c;
      c.pressure_noise_pa = ad->optional_number_in("pressure_noise_pa", 0.0, 1000.0).value_or(c.pressure_noise_pa);
      c.pressure_bias_pa = ad->optional_number_in("pressure_bias_pa", -5000.0, 5000.0).value_or(c.pressure_bias_pa);
      c.oat_noise_k = ad->optional_number_in("oat_noise_k", 0.0, 20.0).value_or(c.oat_noise_k);
      c.oat_bias_k = ad->optional_number_in("oat_bias_k", -50.0, 50.0).value_or(c.oat_bias_k);
      c.tas_noise_mps = ad->optional_number_in("tas_noise_mps", 0.0, 20.0).value_or(c.tas_noise_mps);
      c.tas_bias_mps = ad->optional_number_in("tas_bias_mps", -50.0, 50.0).value_or(c.tas_bias_mps);
      ad->finish();
      s.truth.air_data = c;
    }
    if (auto w = t->optional_number_array("wind_mps", 2)) {
      for (std::size_t i = 0; i < 2; ++i) {
        if (!(std::fabs((*w)[i]) <= 30.0)) {
          t->fail("wind_mps", "each component must be within +-30 m/s (the bus carries +-31.75)");
        }
      }
      s.truth.wind_en_mps = std::array<double, 2>{(*w)[0], (*w)[1]};
    }
    t->finish();
  }
  auto faults = root.array_of_tables("fault");
  s.faults.reserve(faults.size());
  for (std::size_t i = 0; i < faults.size(); ++i) {
    s.faults.push_back(read_fault(faults[i], i));
  }
  root.finish();
  return s;
}

sim_bus::FaultSchedule load_fault_schedule(const std::string& path) {
  uavcfg::Document doc(path);
  uavcfg::TableReader root = doc.root();
  return read_fault_schedule(root);
}

}  // namespace sim_bus_config
