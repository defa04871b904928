#pragma once
// ISA (ISO 2533) atmosphere: troposphere and the isothermal layer above the
// 11 km tropopause, pressure altitude from static pressure, and off-standard
// days (ISA + dT at the same pressure). Altitudes are geopotential pressure
// altitudes in metres. All functions are allocation-free, exception-free and
// cost a handful of floating-point operations plus one exp/log (own
// deterministic implementation, identical on host and Cortex-M7).
#include <cstdint>

namespace perf_model {

namespace isa {
inline constexpr double kGravityMps2 = 9.80665;                 // standard gravity g0
inline constexpr double kGasConstantJPerKgK = 287.05287;        // specific gas constant of dry air
inline constexpr double kSeaLevelTemperatureK = 288.15;         // T0
inline constexpr double kSeaLevelPressurePa = 101325.0;         // p0
inline constexpr double kSeaLevelDensityKgM3 =                  // rho0 = p0 / (R T0) = 1.2250
    kSeaLevelPressurePa / (kGasConstantJPerKgK * kSeaLevelTemperatureK);
inline constexpr double kLapseRateKPerM = 0.0065;               // troposphere temperature gradient
inline constexpr double kPressureExponent = 5.25588;            // g0 / (R * lapse), as in docs/performance-model.md assumption A1
inline constexpr double kTropopauseM = 11000.0;
inline constexpr double kTropopauseTemperatureK =               // 216.65 K
    kSeaLevelTemperatureK - kLapseRateKPerM * kTropopauseM;
// Valid range of these functions (the model does not extend the ISA above 20 km).
inline constexpr double kMinAltitudeM = -1000.0;
inline constexpr double kMaxAltitudeM = 20000.0;
}  // namespace isa

enum class AtmosphereStatus : std::uint8_t {
  kOk,
  kNotANumber,      // an input was NaN
  kOutOfRange,      // altitude or pressure outside [kMinAltitudeM, kMaxAltitudeM]
  kBadTemperature,  // resulting temperature not positive
};

// The air at one point.
struct AirState {
  double pressure_altitude_m;
  double static_pressure_pa;
  double temperature_k;
  double isa_offset_k;  // temperature_k - ISA temperature at pressure_altitude_m
  double density_kg_m3;
};

// ISA temperature and pressure at a pressure altitude. Inputs outside
// [kMinAltitudeM, kMaxAltitudeM] are clamped into it (use the status-returning
// functions below for validated input).
[[nodiscard]] double isa_temperature_k(double pressure_altitude_m) noexcept;
[[nodiscard]] double isa_pressure_pa(double pressure_altitude_m) noexcept;

// Pressure altitude for a measured static pressure (inverse of isa_pressure_pa).
[[nodiscard]] AtmosphereStatus pressure_altitude_from_pressure(double static_pressure_pa, double& altitude_m) noexcept;

// ISA + dT day at a pressure altitude: ISA pressure, T = T_ISA + dT, rho = p / (R T).
[[nodiscard]] AtmosphereStatus air_at_altitude(double pressure_altitude_m, double isa_offset_k,
                                               AirState& out) noexcept;
// Measured static pressure and outside air temperature.
[[nodiscard]] AtmosphereStatus air_from_measurement(double static_pressure_pa, double oat_k,
                                                    AirState& out) noexcept;

}  // namespace perf_model
