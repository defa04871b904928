#pragma once
// The value ranges the planner supports, one place for every check: the
// world (World::set_box, add_peak, add_no_fly, set_clearance), the limits
// (PreparedLimits::prepare) and the host loaders (scenario and profile files)
// all validate against these constants, so a value that passes a loader is a
// value the flight code was built for. Each range says why it is what it is;
// outside it the planner returns a named status (WorldStatus::kInvalidBox,
// kInvalidPeak, kInvalidNoFly, kInvalidClearance, LimitsStatus::kInvalidSegment),
// never undefined behaviour. Header-only, constexpr, no dependencies.
namespace planner::supported {

// Horizontal coordinates (box corners, peak and no-fly centres), |x|, |y|.
// Roadmap nodes are stored as float to fit the 128 KiB budget: at 1e6 m a
// float's spacing is 0.0625 m, still 16 times finer than kMinSegmentM. 1000 km
// also exceeds any mission box of a piston UAV's radio range.
inline constexpr double kMaxAbsHorizontalM = 1.0e6;

// Altitudes (box floor and ceiling, no-fly tops): the span of the ISA model the
// engine limits are computed over (perf_model: -1000 m .. 20 000 m).
inline constexpr double kMinAltitudeM = -1000.0;
inline constexpr double kMaxAltitudeM = 20000.0;

// Smallest extent of the box on each axis. A box thinner than this leaves no
// room for a climb, a turn or a sampled node apart from its neighbours.
inline constexpr double kMinBoxExtentM = 10.0;

// Shortest route segment l_min (limits, profile [limits] min_segment_m): at
// least 16 float spacings at the largest coordinate (see above), so a segment
// is resolved wherever the box is; the connection radius is derived from it.
// Above 100 km a single segment is longer than any supported box is useful for.
inline constexpr double kMinSegmentM = 1.0;
inline constexpr double kMaxSegmentM = 1.0e5;

// Gaussian peaks. The spread s (the paper's "slope"): narrower than 10 m is an
// obstacle, not terrain (model it as a no-fly zone); 1/s^2 then stays far from
// overflow and the terrain from NaN. Wider than 1000 km is a plateau across
// every supported box. Height: above 0 (a peak of 0 m is no peak), at most
// 10 km (higher than any mountain on Earth, 8849 m).
inline constexpr double kMinPeakSpreadM = 10.0;
inline constexpr double kMaxPeakSpreadM = 1.0e6;
inline constexpr double kMaxPeakHeightM = 10000.0;

// No-fly cylinders: radius at least 1 m (a smaller zone is below the route
// checker's geometric tolerance), at most the horizontal coordinate span; the
// top above 0 m and at most the top of the altitude span.
inline constexpr double kMinNoFlyRadiusM = 1.0;
inline constexpr double kMaxNoFlyRadiusM = 2.0e6;
inline constexpr double kMaxNoFlyTopM = kMaxAltitudeM;

// Required clearance above terrain: at most the altitude span (a larger value
// leaves no free space in any supported box).
inline constexpr double kMaxClearanceM = kMaxAltitudeM - kMinAltitudeM;

static_assert(kMinSegmentM > 0.0 && kMinSegmentM < kMaxSegmentM, "segment range");
static_assert(kMinBoxExtentM > 0.0 && kMinBoxExtentM < kMaxAltitudeM - kMinAltitudeM, "box extent range");
static_assert(kMinPeakSpreadM > 0.0 && kMinPeakSpreadM < kMaxPeakSpreadM, "spread range");
static_assert(kMinNoFlyRadiusM > 0.0 && kMinNoFlyRadiusM < kMaxNoFlyRadiusM, "no-fly radius range");

// lo <= v <= hi, false for NaN.
[[nodiscard]] constexpr bool in_range(double v, double lo, double hi) noexcept { return v >= lo && v <= hi; }

}  // namespace planner::supported
