// ISA atmosphere (ISO 2533 constants as in docs/performance-model.md A.1).
#include "perf_model/atmosphere.hpp"

#include "detmath/detmath.hpp"

namespace perf_model {

namespace {

using namespace isa;

constexpr double clamp_altitude(double h) noexcept {
  return h < kMinAltitudeM ? kMinAltitudeM : (h > kMaxAltitudeM ? kMaxAltitudeM : h);
}

// Pressure at the tropopause from the troposphere law (so the two layers join
// without a step).
double tropopause_pressure_pa() noexcept {
  return kSeaLevelPressurePa *
         detmath::pow(kTropopauseTemperatureK / kSeaLevelTemperatureK, kPressureExponent);
}

// g0 / (R T11): pressure scale of the isothermal layer, 1/m.
constexpr double kIsothermalInvScaleHeight = kGravityMps2 / (kGasConstantJPerKgK * kTropopauseTemperatureK);

}  // namespace

double isa_temperature_k(double pressure_altitude_m) noexcept {
  const double h = clamp_altitude(pressure_altitude_m);
  return h <= kTropopauseM ? kSeaLevelTemperatureK - kLapseRateKPerM * h : kTropopauseTemperatureK;
}

double isa_pressure_pa(double pressure_altitude_m) noexcept {
  const double h = clamp_altitude(pressure_altitude_m);
  if (h <= kTropopauseM) {
    const double theta = 1.0 - kLapseRateKPerM * h / kSeaLevelTemperatureK;
    return kSeaLevelPressurePa * detmath::pow(theta, kPressureExponent);
  }
  return tropopause_pressure_pa() * detmath::exp(-kIsothermalInvScaleHeight * (h - kTropopauseM));
}

AtmosphereStatus pressure_altitude_from_pressure(double static_pressure_pa, double& altitude_m) noexcept {
  altitude_m = 0.0;
  if (static_pressure_pa != static_pressure_pa) {
    return AtmosphereStatus::kNotANumber;
  }
  // The pressure range is the image of the altitude range (pressure falls with altitude).
  if (!(static_pressure_pa <= isa_pressure_pa(kMinAltitudeM) && static_pressure_pa >= isa_pressure_pa(kMaxAltitudeM))) {
    return AtmosphereStatus::kOutOfRange;
  }
  const double p11 = tropopause_pressure_pa();
  double h = 0.0;
  if (static_pressure_pa >= p11) {
    const double ratio = detmath::pow(static_pressure_pa / kSeaLevelPressurePa, 1.0 / kPressureExponent);
    h = kSeaLevelTemperatureK / kLapseRateKPerM * (1.0 - ratio);
  } else {
    h = kTropopauseM + detmath::log(p11 / static_pressure_pa) / kIsothermalInvScaleHeight;
  }
  altitude_m = clamp_altitude(h);  // guard the last-ulp round trip at the range ends
  return AtmosphereStatus::kOk;
}

AtmosphereStatus air_at_altitude(double pressure_altitude_m, double isa_offset_k, AirState& out) noexcept {
  out = AirState{0.0, 0.0, 0.0, 0.0, 0.0};
  if (pressure_altitude_m != pressure_altitude_m || isa_offset_k != isa_offset_k) {
    return AtmosphereStatus::kNotANumber;
  }
  if (!(pressure_altitude_m >= kMinAltitudeM && pressure_altitude_m <= kMaxAltitudeM)) {
    return AtmosphereStatus::kOutOfRange;
  }
  const double t = isa_temperature_k(pressure_altitude_m) + isa_offset_k;
  if (!(t > 0.0 && t < 1.0e4)) {
    return AtmosphereStatus::kBadTemperature;
  }
  const double p = isa_pressure_pa(pressure_altitude_m);
  out = AirState{pressure_altitude_m, p, t, isa_offset_k, p / (kGasConstantJPerKgK * t)};
  return AtmosphereStatus::kOk;
}

AtmosphereStatus air_from_measurement(double static_pressure_pa, double oat_k, AirState& out) noexcept {
  out = AirState{0.0, 0.0, 0.0, 0.0, 0.0};
  if (oat_k != oat_k) {
    return AtmosphereStatus::kNotANumber;
  }
  double h = 0.0;
  const AtmosphereStatus s = pressure_altitude_from_pressure(static_pressure_pa, h);
  if (s != AtmosphereStatus::kOk) {
    return s;
  }
  if (!(oat_k > 0.0 && oat_k < 1.0e4)) {
    return AtmosphereStatus::kBadTemperature;
  }
  out = AirState{h, static_pressure_pa, oat_k, oat_k - isa_temperature_k(h),
                 static_pressure_pa / (kGasConstantJPerKgK * oat_k)};
  return AtmosphereStatus::kOk;
}

}  // namespace perf_model
