#pragma once
// Axis ticks, contour levels and colours shared by the pictures.
#include <cstddef>
#include <string>
#include <vector>

namespace render {

// A "nice" step (1, 2, 2.5 or 5 x 10^k) giving about `target_count` steps over `range`.
[[nodiscard]] double nice_step(double range, int target_count);

// Widens [lo, hi] outwards to multiples of nice_step(hi - lo, target_count)
// (a value axis that starts and ends on a tick); returns that step.
double round_out(double& lo, double& hi, int target_count);

// Multiples of `step` in [lo, hi] (inclusive, with a tolerance of 1e-9 step).
[[nodiscard]] std::vector<double> ticks(double lo, double hi, double step);

// Hypsometric tint for a fraction 0 (lowest band) .. 1 (highest), "#rrggbb".
[[nodiscard]] std::string terrain_colour(double fraction);

// Distinct colours for series (planned routes, replans), cycling after 8.
[[nodiscard]] std::string series_colour(std::size_t index);

}  // namespace render
