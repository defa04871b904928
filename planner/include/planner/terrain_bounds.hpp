#pragma once
// A coarse grid of rigorous upper bounds of the terrain, so that the search
// can accept a point or a segment that is clearly high enough without
// evaluating the terrain (each evaluation is one exp per peak).
//
// Cell bound: sum_i h_i exp(-d_i^2 / s_i^2) with d_i the distance from peak
// i's centre to the cell rectangle: every Gaussian is largest at the point of
// the cell nearest its centre, so the sum bounds the terrain anywhere in the
// cell. A segment is bounded by the largest cell bound in the 3 x 3
// neighbourhood of sample points at most half a cell apart: every point of
// the segment lies within a quarter cell of a sample, hence in a cell next to
// the sample's.
//
// Cost: build() N^2 * peaks det::exp (once per world, not per plan); at() O(1);
// along() O(segment length / half a cell) reads of 9 cells. Memory N^2 floats.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "planner/det_math.hpp"
#include "planner/world.hpp"

namespace planner {

template <std::size_t N>
class TerrainBounds {
  static_assert(N >= 2 && N <= 128, "grid must be 2..128 cells per side");

 public:
  constexpr TerrainBounds() noexcept = default;

  template <class WorldT>
  void build(const WorldT& w) noexcept {
    const Box& b = w.box();
    x0_ = b.x_min_m;
    y0_ = b.y_min_m;
    cw_ = (b.x_max_m - b.x_min_m) / static_cast<double>(N);
    ch_ = (b.y_max_m - b.y_min_m) / static_cast<double>(N);
    const auto peaks = w.peaks();
    for (std::size_t j = 0; j < N; ++j) {
      const double ylo = y0_ + ch_ * static_cast<double>(j);
      const double yhi = ylo + ch_;
      for (std::size_t i = 0; i < N; ++i) {
        const double xlo = x0_ + cw_ * static_cast<double>(i);
        const double xhi = xlo + cw_;
        double u = 0.0;
        for (std::size_t k = 0; k < peaks.size(); ++k) {
          const double px = peaks[k].x_m;
          const double py = peaks[k].y_m;
          const double dx = px < xlo ? xlo - px : (px > xhi ? px - xhi : 0.0);
          const double dy = py < ylo ? ylo - py : (py > yhi ? py - yhi : 0.0);
          u += peaks[k].height_m * det::exp(-(dx * dx + dy * dy) * w.inv_spread2(k));
        }
        // A hair above, against rounding in the sum and in det::exp.
        cell_[j * N + i] = static_cast<float>(u * (1.0 + 1e-6) + 1e-6);
      }
    }
    valid_ = true;
  }

  [[nodiscard]] bool valid() const noexcept { return valid_; }
  void invalidate() noexcept { valid_ = false; }

  // Upper bound of the terrain at (x, y) (inside the box).
  [[nodiscard]] double at(double x, double y) const noexcept {
    return static_cast<double>(cell_[index(col(x), row(y))]);
  }

  // Upper bound of the terrain within r_m of the horizontal segment a-b (a
  // point when a = b): the largest bound of every cell whose centre lies
  // within r_m plus half a cell diagonal of it, so every cell the region
  // touches is read. Only the cells inside the grid: the caller keeps the
  // region inside the box. `cells` counts the cells read. O(cells of the
  // region's bounding box).
  [[nodiscard]] double near_segment(double xa, double ya, double xb, double yb, double r_m,
                                    std::uint32_t& cells) const noexcept {
    const double reach = r_m + 0.5 * std::sqrt(cw_ * cw_ + ch_ * ch_);
    const std::size_t i0 = col((xa < xb ? xa : xb) - r_m);
    const std::size_t i1 = col((xa > xb ? xa : xb) + r_m);
    const std::size_t j0 = row((ya < yb ? ya : yb) - r_m);
    const std::size_t j1 = row((ya > yb ? ya : yb) + r_m);
    const double dx = xb - xa;
    const double dy = yb - ya;
    const double l2 = dx * dx + dy * dy;
    double m = 0.0;
    for (std::size_t j = j0; j <= j1; ++j) {
      const double cy = y0_ + (static_cast<double>(j) + 0.5) * ch_;
      for (std::size_t i = i0; i <= i1; ++i) {
        const double cx = x0_ + (static_cast<double>(i) + 0.5) * cw_;
        double t = l2 > 0.0 ? ((cx - xa) * dx + (cy - ya) * dy) / l2 : 0.0;
        t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
        const double ex = cx - (xa + dx * t);
        const double ey = cy - (ya + dy * t);
        if (ex * ex + ey * ey <= reach * reach) {
          ++cells;
          const double v = static_cast<double>(cell_[index(i, j)]);
          m = v > m ? v : m;
        }
      }
    }
    return m;
  }

  // Upper bound of the terrain along the horizontal segment (x0, y0)-(x1, y1).
  [[nodiscard]] double along(double xa, double ya, double xb, double yb) const noexcept {
    const double dx = xb - xa;
    const double dy = yb - ya;
    const double len_cells = std::sqrt((dx / cw_) * (dx / cw_) + (dy / ch_) * (dy / ch_));
    // Samples at most half a cell apart (in cell units), bounded by the grid.
    const double steps_d = std::ceil(len_cells * 2.0);
    const std::size_t steps = steps_d < 1.0 ? 1U : (steps_d > 4.0 * N ? 4U * N : static_cast<std::size_t>(steps_d));
    double m = 0.0;
    for (std::size_t s = 0; s <= steps; ++s) {
      const double t = static_cast<double>(s) / static_cast<double>(steps);
      const std::size_t ci = col(xa + dx * t);
      const std::size_t rj = row(ya + dy * t);
      const std::size_t i0 = ci > 0 ? ci - 1 : 0;
      const std::size_t i1 = ci + 1 < N ? ci + 1 : N - 1;
      const std::size_t j0 = rj > 0 ? rj - 1 : 0;
      const std::size_t j1 = rj + 1 < N ? rj + 1 : N - 1;
      for (std::size_t j = j0; j <= j1; ++j) {
        for (std::size_t i = i0; i <= i1; ++i) {
          const double v = static_cast<double>(cell_[index(i, j)]);
          m = v > m ? v : m;
        }
      }
    }
    return m;
  }

 private:
  std::size_t col(double x) const noexcept {
    const double c = (x - x0_) / cw_;
    return c > 0.0 ? (c < static_cast<double>(N - 1) ? static_cast<std::size_t>(c) : N - 1) : 0;
  }
  std::size_t row(double y) const noexcept {
    const double c = (y - y0_) / ch_;
    return c > 0.0 ? (c < static_cast<double>(N - 1) ? static_cast<std::size_t>(c) : N - 1) : 0;
  }
  static constexpr std::size_t index(std::size_t i, std::size_t j) noexcept { return j * N + i; }

  std::array<float, N * N> cell_{};
  double x0_ = 0.0;
  double y0_ = 0.0;
  double cw_ = 0.0;  // set by build(); zero so that the planner stays all-zero
  double ch_ = 0.0;
  bool valid_ = false;
};

}  // namespace planner
