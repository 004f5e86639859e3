#include "neighbour_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ei {
namespace {

// Guards against a cell size so small that the cell array would exhaust memory.
constexpr double kMaxCells = double(1 << 26);

int cells_along(double extent, double cell_size) {
  return std::max(1, static_cast<int>(std::ceil(std::max(extent, 0.0) / cell_size)));
}

// Clamps a (possibly non-finite) cell coordinate to [0, count); NaN goes to cell 0. Truncation equals floor
// on the non-negative values that reach it, and avoids a libm call on targets without a rounding instruction.
// The single definition of "surfaces at most `gap` apart", written exactly as the header states it so that
// a brute-force double loop using the same expression agrees bit for bit.
inline bool surfaces_within(double dx, double dy, double ri, double rj, double gap) {
  return std::sqrt(dx * dx + dy * dy) - ri - rj <= gap;
}

// Cheap squared-distance rejection ahead of the exact test. The margin is far larger than the rounding error
// of either form, so nothing the exact test accepts is rejected here.
inline bool maybe_within(double dx, double dy, double ri, double rj, double gap) {
  const double reach = ri + rj + gap;
  const double slack = reach + 1e-9 * (1.0 + std::abs(ri) + std::abs(rj) + std::abs(gap));
  return slack >= 0.0 && dx * dx + dy * dy <= slack * slack;
}

// The discs in cell order, one array per field, for the pair sweep. `padded` is the radius plus its share of
// the rounding margin of the squared-distance pre-test.
struct CellOrder {
  std::vector<double> x, y, r, padded;
  std::vector<std::int32_t> index;

  void reserve(std::size_t n) {
    for (auto* v : {&x, &y, &r, &padded}) v->reserve(n);
    index.reserve(n);
  }
  void push(double xi, double yi, double ri, double slack, std::int32_t i) {
    x.push_back(xi);
    y.push_back(yi);
    r.push_back(ri);
    padded.push_back(ri + slack * (1.0 + std::abs(ri)));
    index.push_back(i);
  }
};

// Below this many discs the double loop beats building a grid.
constexpr std::int64_t kBruteForceBelow = 48;

}  // namespace

NeighbourGrid::NeighbourGrid(const MapRect& map, double cell_size)
    : map_(map), cell_size_(cell_size), inverse_cell_size_(1.0 / cell_size) {
  if (!(cell_size > 0.0) || !std::isfinite(cell_size)) throw std::invalid_argument("NeighbourGrid: cell_size must be > 0");
  if (std::ceil(std::max(map.width, 0.0) / cell_size) * std::ceil(std::max(map.height, 0.0) / cell_size) > kMaxCells)
    throw std::length_error("NeighbourGrid: cell_size too small for the map");
  columns_ = cells_along(map.width, cell_size);
  rows_ = cells_along(map.height, cell_size);
  cell_start_.assign(static_cast<std::size_t>(columns_) * rows_ + 1, 0);
}

void NeighbourGrid::rebuild(const CentresRef& centres) {
  const auto n = static_cast<std::int32_t>(centres.rows());
  members_.resize(static_cast<std::size_t>(n));
  for (std::int32_t i = 0; i < n; ++i) members_[static_cast<std::size_t>(i)] = i;
  file(centres, members_);
}

void NeighbourGrid::rebuild(const CentresRef& centres, const std::vector<std::int32_t>& members) {
  file(centres, members);
}

void NeighbourGrid::file(const CentresRef& centres, const std::vector<std::int32_t>& members) {
  const auto n = static_cast<std::int32_t>(members.size());
  const std::size_t cells = static_cast<std::size_t>(columns_) * rows_;
  cell_of_.resize(n);
  sorted_.resize(n);
  std::fill(cell_start_.begin(), cell_start_.end(), 0);

  // Counting sort: histogram into cell_start_[c + 1], prefix-sum, then scatter. Scattering in member order
  // (ascending indices) keeps each cell's indices ascending, which makes every query's visiting order
  // deterministic.
  for (std::int32_t k = 0; k < n; ++k) {
    const std::int32_t i = members[static_cast<std::size_t>(k)];
    const int cell = cell_y(centres(i, 1)) * columns_ + cell_x(centres(i, 0));
    cell_of_[k] = cell;
    ++cell_start_[cell + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  // The scatter advances cell_start_[c] to the start of cell c + 1; shifting by one afterwards restores it,
  // which saves a separate cursor array.
  for (std::int32_t k = 0; k < n; ++k) sorted_[cell_start_[cell_of_[k]]++] = members[static_cast<std::size_t>(k)];
  for (std::size_t c = cells; c > 0; --c) cell_start_[c] = cell_start_[c - 1];
  cell_start_[0] = 0;
}

std::vector<std::array<std::int32_t, 2>> pairs_within(const CentresRef& centres, const RadiiRef& radii,
                                                      const MapRect& map, double gap) {
  const auto n = static_cast<std::int32_t>(centres.rows());
  if (radii.size() != n) throw std::invalid_argument("pairs_within: centres and radii differ in length");
  std::vector<std::array<std::int32_t, 2>> pairs;
  if (n < 2) return pairs;

  if (n < kBruteForceBelow) {
    for (std::int32_t i = 0; i < n; ++i)
      for (std::int32_t j = i + 1; j < n; ++j)
        if (surfaces_within(centres(i, 0) - centres(j, 0), centres(i, 1) - centres(j, 1), radii[i], radii[j], gap))
          pairs.push_back({i, j});
    return pairs;
  }

  const double max_radius = radii.maxCoeff();
  const double reach = gap + 2.0 * max_radius;  // the largest centre distance any pair can have
  if (!(reach >= 0.0)) return pairs;
  // A cell no smaller than the reach puts every pair in the same or adjacent cells; the lower bound keeps the
  // cell count at about half the disc count when the reach is tiny, so the build stays O(N). Per-cell work
  // (filing, the stencil) costs more than a branch-free candidate test, so two discs per cell measured
  // fastest at 1 000 to 100 000 discs of the reference density (against one per cell or one per two cells).
  const double area = std::max(map.width, 0.0) * std::max(map.height, 0.0);
  const double cell_size = std::max({reach, std::sqrt(area / (0.5 * n)),
                                     1e-6 * (std::abs(map.width) + std::abs(map.height)), 1e-12});
  NeighbourGrid grid(map, cell_size);
  grid.rebuild(centres);
  const int columns = grid.columns(), rows = grid.rows();

  // Copy the discs into cell order (structure of arrays) so the sweep below reads memory linearly. A zero-reach
  // query at a cell's centre visits exactly that cell, which keeps the grid the only place that decides where
  // a disc is filed.
  CellOrder order;
  order.reserve(n);
  std::vector<std::int32_t> start(static_cast<std::size_t>(columns) * rows + 1, 0);
  const double slack = 1e-9 * (1.0 + std::abs(gap));
  for (int cy = 0; cy < rows; ++cy) {
    for (int cx = 0; cx < columns; ++cx) {
      start[cy * columns + cx] = static_cast<std::int32_t>(order.index.size());
      const Vec2 middle((cx + 0.5) * cell_size, (cy + 0.5) * cell_size);
      grid.for_each_candidate(middle, 0.0, [&](std::int32_t i) { order.push(centres(i, 0), centres(i, 1), radii[i], slack, i); });
    }
  }
  start.back() = n;

  // Half-stencil sweep: each cell meets itself and its E, NW, N, NE neighbours, so each pair is tested once.
  // The first test is a squared-distance bound padded by a rounding margin; it is written without branches
  // (a candidate is always stored, the count advances only if it passes) because its outcome is unpredictable.
  // Candidates as (a << 32 | b) in cell-order positions: one buffer, grown geometrically, written without branches.
  std::vector<std::uint64_t> candidates(4 * static_cast<std::size_t>(n));
  std::size_t count = 0;
  auto test_block = [&](std::int32_t a0, std::int32_t a1, std::int32_t b0, std::int32_t b1, bool same_cell) {
    const std::size_t most = static_cast<std::size_t>(a1 - a0) * static_cast<std::size_t>(b1 - b0);
    if (count + most > candidates.size()) candidates.resize(2 * (count + most));
    const double* xs = order.x.data();
    const double* ys = order.y.data();
    const double* padded = order.padded.data();
    std::uint64_t* out = candidates.data();
    for (std::int32_t a = a0; a < a1; ++a) {
      const double xa = xs[a], ya = ys[a], reach_a = padded[a] + gap;
      for (std::int32_t b = same_cell ? a + 1 : b0; b < b1; ++b) {
        const double dx = xa - xs[b], dy = ya - ys[b];
        const double hi = reach_a + padded[b];
        const double hi2 = hi >= 0.0 ? hi * hi : -1.0;
        out[count] = static_cast<std::uint64_t>(a) << 32 | static_cast<std::uint32_t>(b);
        count += static_cast<std::size_t>(dx * dx + dy * dy <= hi2);
      }
    }
  };
  for (int cy = 0; cy < rows; ++cy) {
    for (int cx = 0; cx < columns; ++cx) {
      const int cell = cy * columns + cx;
      const std::int32_t a0 = start[cell], a1 = start[cell + 1];
      if (a0 == a1) continue;
      test_block(a0, a1, a0, a1, true);
      if (cx + 1 < columns) test_block(a0, a1, start[cell + 1], start[cell + 2], false);
      if (cy + 1 < rows) {
        const int up = cell + columns;
        const int left = cx > 0 ? up - 1 : up, right = cx + 1 < columns ? up + 1 : up;
        test_block(a0, a1, start[left], start[right + 1], false);  // NW, N, NE lie contiguously
      }
    }
  }

  // Confirm the candidates with the exact test (only the thin band near the boundary needs the square root)
  // and file each surviving pair under its lower index: a counting sort by i, then a short sort of each i's
  // partners, yields the brute-force order in O(N + pairs).
  std::vector<std::int32_t> first(count), second(count);
  std::vector<std::int32_t> offset(static_cast<std::size_t>(n) + 1, 0);
  std::size_t kept = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const auto a = static_cast<std::int32_t>(candidates[k] >> 32);
    const auto b = static_cast<std::int32_t>(candidates[k] & 0xFFFFFFFFu);
    std::int32_t i = order.index[a], j = order.index[b];
    const double sum = order.r[a] + order.r[b] + gap, lo = sum - 2.0 * slack * (1.0 + std::abs(order.r[a]) + std::abs(order.r[b]));
    const double dx = order.x[a] - order.x[b], dy = order.y[a] - order.y[b];
    bool inside = lo >= 0.0 && dx * dx + dy * dy <= lo * lo;
    if (!inside) inside = i < j ? surfaces_within(dx, dy, order.r[a], order.r[b], gap)
                                : surfaces_within(-dx, -dy, order.r[b], order.r[a], gap);
    if (!inside) continue;
    if (i > j) std::swap(i, j);
    first[kept] = i;
    second[kept] = j;
    ++kept;
    ++offset[i + 1];
  }
  for (std::int32_t i = 0; i < n; ++i) offset[i + 1] += offset[i];
  std::vector<std::int32_t> partner(kept);
  {
    std::vector<std::int32_t> cursor(offset.begin(), offset.end() - 1);
    for (std::size_t k = 0; k < kept; ++k) partner[cursor[first[k]]++] = second[k];
  }
  pairs.resize(kept);
  for (std::int32_t i = 0; i < n; ++i) {
    // Insertion sort: a disc has a handful of partners, too few for std::sort's set-up to pay.
    for (std::int32_t k = offset[i] + 1; k < offset[i + 1]; ++k) {
      const std::int32_t value = partner[k];
      std::int32_t m = k;
      for (; m > offset[i] && partner[m - 1] > value; --m) partner[m] = partner[m - 1];
      partner[m] = value;
    }
    for (std::int32_t k = offset[i]; k < offset[i + 1]; ++k) pairs[k] = {i, partner[k]};
  }
  return pairs;
}

std::vector<std::int32_t> neighbours_of(const NeighbourGrid& grid, const CentresRef& centres, const RadiiRef& radii,
                                        double max_radius, const Vec2& centre, double radius, double gap,
                                        std::int32_t exclude) {
  std::vector<std::int32_t> found;
  const double reach = radius + max_radius + gap;
  if (!(reach >= 0.0)) return found;
  grid.for_each_candidate(centre, reach, [&](std::int32_t j) {
    if (j == exclude) return;
    const double dx = centre.x() - centres(j, 0), dy = centre.y() - centres(j, 1);
    if (maybe_within(dx, dy, radius, radii[j], gap) && surfaces_within(dx, dy, radius, radii[j], gap))
      found.push_back(j);
  });
  std::sort(found.begin(), found.end());
  return found;
}

}  // namespace ei
