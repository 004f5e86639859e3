// Uniform cell list over discs in the map rectangle: the kernel's neighbour search.
#pragma once

#include "geometry.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace ei {

/// A counting-sort cell list, rebuilt from scratch in O(N + cells) each time the centres change.
/// Centres outside the map are filed in the nearest border cell, so every disc is always found.
/// The grid stores indices only; callers read current centres themselves, which lets the fleet stepper
/// query a grid built at the start of a step while robots move within it (it pads the reach).
class NeighbourGrid {
 public:
  /// cell_size > 0; choose it near the typical query reach (too small costs memory, too large costs scans).
  NeighbourGrid(const MapRect& map, double cell_size);

  /// Re-files all centres. Afterwards indices 0..rows-1 of `centres` are searchable.
  void rebuild(const CentresRef& centres);
  /// Files only the listed indices of `centres` (ascending, each < rows); the others are not searchable.
  void rebuild(const CentresRef& centres, const std::vector<std::int32_t>& members);

  /// Calls visit(index) for every disc filed in a cell that overlaps the square [p - reach, p + reach].
  /// A superset of the discs within `reach` of p: callers apply the exact test.
  template <class Visit>
  void for_each_candidate(const Vec2& p, double reach, Visit&& visit) const {
    const int cx0 = cell_x(p.x() - reach), cx1 = cell_x(p.x() + reach);
    const int cy0 = cell_y(p.y() - reach), cy1 = cell_y(p.y() + reach);
    for (int cy = cy0; cy <= cy1; ++cy) {
      for (int cx = cx0; cx <= cx1; ++cx) {
        const int cell = cy * columns_ + cx;
        for (std::int32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) visit(sorted_[k]);
      }
    }
  }

  /// True as soon as pred(index) is true for a candidate (same candidates as for_each_candidate).
  template <class Predicate>
  bool any_candidate(const Vec2& p, double reach, Predicate&& pred) const {
    const int cx0 = cell_x(p.x() - reach), cx1 = cell_x(p.x() + reach);
    const int cy0 = cell_y(p.y() - reach), cy1 = cell_y(p.y() + reach);
    for (int cy = cy0; cy <= cy1; ++cy) {
      for (int cx = cx0; cx <= cx1; ++cx) {
        const int cell = cy * columns_ + cx;
        for (std::int32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
          if (pred(sorted_[k])) return true;
        }
      }
    }
    return false;
  }

  /// Calls block(first, a0, a1, b0, b1, same_cell) for blocks of candidate pairs: every unordered pair of filed
  /// discs in the same or adjacent cells (8-way) is (first[a], first[b]) for exactly one block and one a in
  /// [a0, a1), b in [b0, b1) (b > a when same_cell). With cells at least `reach` wide, a superset of the pairs
  /// whose centres are within `reach`.
  template <class Block>
  void for_each_adjacent_block(Block&& block) const {
    const std::int32_t* first = sorted_.data();
    for (int cy = 0; cy < rows_; ++cy) {
      for (int cx = 0; cx < columns_; ++cx) {
        const int cell = cy * columns_ + cx;
        const std::int32_t a0 = cell_start_[cell], a1 = cell_start_[cell + 1];
        if (a0 == a1) continue;
        block(first, a0, a1, a0, a1, true);
        // Half stencil: east, then north-west, north and north-east (contiguous in memory).
        if (cx + 1 < columns_) block(first, a0, a1, cell_start_[cell + 1], cell_start_[cell + 2], false);
        if (cy + 1 < rows_) {
          const int up = cell + columns_;
          const int left = cx > 0 ? up - 1 : up, right = cx + 1 < columns_ ? up + 1 : up;
          block(first, a0, a1, cell_start_[left], cell_start_[right + 1], false);
        }
      }
    }
  }

  /// The filed disc indices in cell order: what for_each_adjacent_block's `first` points to.
  const std::vector<std::int32_t>& filed_in_cell_order() const { return sorted_; }
  double cell_size() const { return cell_size_; }
  int columns() const { return columns_; }
  int rows() const { return rows_; }

 private:
  // Inline: every query and every rebuild maps coordinates to cells.
  static int clamp_cell(double coordinate, double inverse_cell_size, int count) {
    const double cell = coordinate * inverse_cell_size;
    if (!(cell >= 0.0)) return 0;
    if (cell >= count - 1) return count - 1;
    return static_cast<int>(cell);
  }
  void file(const CentresRef& centres, const std::vector<std::int32_t>& members);
  int cell_x(double x) const { return clamp_cell(x, inverse_cell_size_, columns_); }
  int cell_y(double y) const { return clamp_cell(y, inverse_cell_size_, rows_); }

  MapRect map_;
  double cell_size_;
  double inverse_cell_size_;
  int columns_;
  int rows_;
  std::vector<std::int32_t> cell_of_;     // per disc
  std::vector<std::int32_t> cell_start_;  // prefix sums, size cells + 1
  std::vector<std::int32_t> sorted_;      // disc indices ordered by cell
  std::vector<std::int32_t> members_;     // 0..n-1 for a rebuild of every disc
};

/// All pairs (i < j) of discs whose surfaces are at most `gap` apart: |c_i - c_j| - r_i - r_j <= gap.
/// Pairs are sorted lexicographically, so the result is identical to a brute-force double loop.
std::vector<std::array<std::int32_t, 2>> pairs_within(const CentresRef& centres, const RadiiRef& radii,
                                                      const MapRect& map, double gap);

/// Indices (ascending) of the discs whose surfaces are at most `gap` from the query disc.
/// `exclude` (or -1) drops one index, typically the querying disc itself.
std::vector<std::int32_t> neighbours_of(const NeighbourGrid& grid, const CentresRef& centres, const RadiiRef& radii,
                                        double max_radius, const Vec2& centre, double radius, double gap,
                                        std::int32_t exclude = -1);

}  // namespace ei
