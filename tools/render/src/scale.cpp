#include "render/scale.hpp"

#include <array>
#include <cmath>
#include <stdexcept>

namespace render {

double nice_step(double range, int target_count) {
  if (!std::isfinite(range) || !(range > 0.0) || target_count < 1) {
    return 1.0;
  }
  const double raw = range / static_cast<double>(target_count);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  double nice = 10.0;
  if (f <= 1.0) {
    nice = 1.0;
  } else if (f <= 2.0) {
    nice = 2.0;
  } else if (f <= 2.5) {
    nice = 2.5;
  } else if (f <= 5.0) {
    nice = 5.0;
  }
  return nice * mag;
}

double round_out(double& lo, double& hi, int target_count) {
  const double step = nice_step(hi - lo, target_count);
  hi = std::ceil(hi / step) * step;
  lo = std::floor(lo / step) * step;
  return step;
}

std::vector<double> ticks(double lo, double hi, double step) {
  std::vector<double> out;
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(step > 0.0) || hi < lo) {
    return out;
  }
  const double eps = 1e-9 * step;
  const double first = std::ceil((lo - eps) / step);
  const double last = std::floor((hi + eps) / step);
  if (last - first > 10000.0) {
    throw std::invalid_argument("ticks: more than 10000 ticks requested");
  }
  for (double k = first; k <= last; k += 1.0) {
    const double v = k * step;
    out.push_back(v == 0.0 ? 0.0 : v);  // no negative zero
  }
  return out;
}

namespace {
struct Rgb {
  double r, g, b;
};
// Green lowlands -> yellow-tan -> brown -> pale rock, a classic hypsometric ramp.
constexpr std::array<std::pair<double, Rgb>, 6> kRamp = {{
    {0.00, {0.776, 0.878, 0.690}},
    {0.20, {0.635, 0.808, 0.541}},
    {0.45, {0.906, 0.859, 0.588}},
    {0.65, {0.824, 0.671, 0.447}},
    {0.85, {0.663, 0.502, 0.380}},
    {1.00, {0.941, 0.925, 0.910}},
}};

std::string hex(const Rgb& c) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string s = "#";
  for (double v : {c.r, c.g, c.b}) {
    const long q = std::lround(std::fmin(1.0, std::fmax(0.0, v)) * 255.0);
    s.push_back(kHex[(q >> 4) & 0xF]);
    s.push_back(kHex[q & 0xF]);
  }
  return s;
}
}  // namespace

std::string terrain_colour(double fraction) {
  const double f = std::isfinite(fraction) ? std::fmin(1.0, std::fmax(0.0, fraction)) : 0.0;
  for (std::size_t i = 1; i < kRamp.size(); ++i) {
    if (f <= kRamp[i].first) {
      const double t = (f - kRamp[i - 1].first) / (kRamp[i].first - kRamp[i - 1].first);
      const Rgb& a = kRamp[i - 1].second;
      const Rgb& b = kRamp[i].second;
      return hex({a.r + t * (b.r - a.r), a.g + t * (b.g - a.g), a.b + t * (b.b - a.b)});
    }
  }
  return hex(kRamp.back().second);
}

std::string series_colour(std::size_t index) {
  static constexpr std::array<const char*, 8> kColours = {"#1f4e9c", "#d9480f", "#2b8a3e", "#862e9c",
                                                          "#0b7285", "#c2255c", "#5c940d", "#e67700"};
  return kColours[index % kColours.size()];
}

}  // namespace render
