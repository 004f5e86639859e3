#include "neighbour_lists.hpp"

#include <algorithm>
#include <cmath>

namespace ei {
namespace {

// Rebuilding costs about as much as all queries of a step for small fleets; every few steps is enough, paid
// for by a slightly wider reach. A fleet small enough that a rebuild tests every pair of robots pays n^2 / 2
// tests per rebuild however short its lists are, so it rebuilds half as often; a grid sweep's cost follows
// the lists, and 4 steps cost the fewest instructions at 100 robots (docs/performance.md).
constexpr int kGridRebuildSteps = 4;
constexpr int kAllPairsRebuildSteps = 8;

// Unordered pairs of n robots.
std::size_t pair_count(std::size_t n) { return n * (n - std::min<std::size_t>(n, 1)) / 2; }

// A cell at least `wanted` wide, widened on huge maps so that the grid stays within NeighbourGrid's cell
// limit: wider cells only make a query visit more candidates, never miss one.
double grid_cell(const MapRect& map, double wanted) {
  const double width = std::max(map.width, 0.0), height = std::max(map.height, 0.0);
  constexpr double kCellsPerSide = double(1 << 20), kCellsPerArea = double(1 << 12);
  return std::max({wanted, width / kCellsPerSide, height / kCellsPerSide, std::sqrt(width * height) / kCellsPerArea});
}

}  // namespace

NeighbourLists::NeighbourLists(const MapRect& map, const QueryReach& reach, int robots, double nominal_step)
    : map_(map),
      reach_(reach),
      nominal_step_(nominal_step),
      // One-cell grids until the reach is known (below).
      robot_grid_(map, grid_cell(map, std::max({map.width, map.height, 1e-6}))),
      bucket_grid_(robot_grid_) {
  auto rebuild_every = [&](int steps) {
    rebuild_steps_ = steps;
    set_budget(nominal_step_);
    // Cells as wide as a list's reach keep each list build to a 3 x 3 block.
    robot_grid_ = NeighbourGrid(map_, grid_cell(map_, robot_reach() + skin_));
  };
  rebuild_every(kGridRebuildSteps);
  // A small fleet on a big map: testing every pair is cheaper than sweeping mostly empty cells.
  all_pairs_ = pair_count(static_cast<std::size_t>(robots)) <=
               4 * static_cast<std::size_t>(robot_grid_.columns()) * static_cast<std::size_t>(robot_grid_.rows());
  if (all_pairs_) rebuild_every(kAllPairsRebuildSteps);
  // Stored buckets do not move, so their cells need only cover the widest bucket query, without padding.
  bucket_grid_ = NeighbourGrid(map_, grid_cell(map_, std::max({reach_.lookahead,
                                                               reach_.evade_radius + reach_.max_bucket_radius,
                                                               2.0 * reach_.max_bucket_radius, 1e-6})));
  bucket_lists_.resize(static_cast<std::size_t>(robots));
}

// The centre distance within which a robot's own per-step queries look for other robots, directly or for
// the buckets they carry: the cone's look-ahead, the gap-seeking circle plus a radius, and the touching
// distance from where the robot moves to this step.
double NeighbourLists::robot_reach() const {
  const double lookahead = reach_.lookahead, circle = reach_.evade_radius;
  return std::max({lookahead, circle + reach_.max_robot_radius, circle + reach_.max_bucket_radius, touch_reach()});
}

// The centre distance within which another robot, or the bucket it carries, can touch a robot or its bucket
// after this step's move.
double NeighbourLists::touch_reach() const {
  const double step = step_travel();
  return std::max(2.0 * reach_.max_robot_radius + step, 2.0 * reach_.max_bucket_radius + step);
}

// The centre distance within which a carrier's own queries look for stored buckets: the same three queries,
// measured from the carrier to bucket centres.
double NeighbourLists::carrier_bucket_reach() const {
  return std::max({reach_.lookahead, reach_.evade_radius + reach_.max_bucket_radius,
                   2.0 * reach_.max_bucket_radius + step_travel()});
}

// How far a robot can move in one step the lists cover, with a margin over rounding.
double NeighbourLists::step_travel() const { return reach_.max_speed * list_step_ * (1.0 + 1e-9) + 1e-9; }

// The lists are rebuilt every rebuild_steps_ nominal steps (or after a pickup); in between a robot moves at
// most that long at full speed (pad_), and two robots close in by twice that (skin_). A step longer than that
// budget gets lists of its own, covering its whole travel.
void NeighbourLists::set_budget(double step) {
  list_step_ = std::max(nominal_step_, step);
  list_time_ = std::max(rebuild_steps_ * nominal_step_, step);
  pad_ = list_time_ * reach_.max_speed * 1.001 + 1e-9;
  skin_ = 2.0 * pad_;
}

void NeighbourLists::open_step(double step) {
  // The margins absorb rounding: a step's length comes out of clock subtractions.
  const bool stale = ++steps_since_rebuild_ >= rebuild_steps_ || step > list_step_ * (1.0 + 1e-9) ||
                     since_rebuild_ + step > list_time_ * (1.0 + 1e-9);
  if (stale) {
    robots_valid_ = false;
  } else {
    since_rebuild_ += step;
  }
}

void NeighbourLists::rebuild(const FleetDiscs& discs, double step) {
  // Buckets set down since the last build are filed with the robots' periodic rebuild.
  if (!robots_valid_ && !loose_buckets_.empty()) buckets_valid_ = false;
  if (!buckets_valid_) {
    loose_buckets_.clear();
    stored_buckets_.clear();
    for (std::int32_t b = 0; b < static_cast<std::int32_t>(discs.bucket_carrier.size()); ++b)
      if (discs.bucket_carrier[b] < 0) stored_buckets_.push_back(b);
    bucket_grid_.rebuild(discs.buckets, stored_buckets_);
    buckets_valid_ = true;
    ++bucket_generation_;  // every carrier's bucket list was built from the old grid and loose list
  }
  if (robots_valid_) return;
  steps_since_rebuild_ = 0;
  // The open step counts whole: robots after the cursor have all of it still to travel.
  since_rebuild_ = step;
  const double old_pad = pad_;
  set_budget(step);
  if (pad_ != old_pad) ++bucket_generation_;  // carriers' bucket lists were made with the old slack
  core_reach_ = robot_reach();
  const double reach = core_reach_ + skin_, reach_squared = reach * reach;
  // The bands' outer reaches: touching after this step's move, and the cone's look-ahead.
  const double touch_core = touch_reach();
  const double touch = touch_core + skin_;
  const double cone = std::max(touch_core, reach_.lookahead) + skin_;
  const double touch_squared = touch * touch, cone_squared = cone * cone;
  auto band = [&](double squared) {
    return static_cast<std::int32_t>(squared > touch_squared) + static_cast<std::int32_t>(squared > cone_squared);
  };
  if (robot_grid_.cell_size() < reach) robot_grid_ = NeighbourGrid(map_, grid_cell(map_, reach));
  const Centres& at = discs.robots;
  robot_grid_.rebuild(at);
  // Every pair within the reach lies in adjacent cells: count each robot's partners, then fill the lists
  // (a counting sort, no per-robot allocation). The test's outcome is unpredictable, so a candidate is always
  // written and only counted if it passes; pairs_ keeps its size between builds and holds `count` pairs.
  // A candidate keeps its squared distance; its band, and so its two segments, are found once it is kept (a
  // quarter of the candidates at 100 robots). The grid sweep reads centres copied in cell order, and its
  // candidates name their robots by place in that order until they are kept.
  const auto n = static_cast<std::size_t>(at.rows());
  std::size_t count = 0;
  if (all_pairs_) {
    if (pair_count(n) > pairs_.size()) pairs_.resize(pair_count(n));
    for (std::size_t i = 0; i < n; ++i) {
      const auto ii = static_cast<Eigen::Index>(i);
      const double xi = at(ii, 0), yi = at(ii, 1);
      for (std::size_t j = i + 1; j < n; ++j) {
        const auto jj = static_cast<Eigen::Index>(j);
        const double dx = xi - at(jj, 0), dy = yi - at(jj, 1);
        const double squared = dx * dx + dy * dy;
        pairs_[count].set(static_cast<std::int32_t>(i), static_cast<std::int32_t>(j), squared);
        count += static_cast<std::size_t>(squared <= reach_squared);
      }
    }
  } else {
    const std::vector<std::int32_t>& order = robot_grid_.filed_in_cell_order();
    swept_x_.resize(order.size());
    swept_y_.resize(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
      swept_x_[k] = at(order[k], 0);
      swept_y_[k] = at(order[k], 1);
    }
    const double* xs = swept_x_.data();
    const double* ys = swept_y_.data();
    robot_grid_.for_each_adjacent_block([&](const std::int32_t*, std::int32_t a0, std::int32_t a1, std::int32_t b0,
                                            std::int32_t b1, bool same_cell) {
      const auto most = static_cast<std::size_t>(a1 - a0) * static_cast<std::size_t>(b1 - b0);
      if (count + most > pairs_.size()) pairs_.resize(2 * (count + most));
      NearPair* out = pairs_.data();
      for (std::int32_t a = a0; a < a1; ++a) {
        const double xi = xs[a], yi = ys[a];
        for (std::int32_t b = same_cell ? a + 1 : b0; b < b1; ++b) {
          const double dx = xi - xs[b], dy = yi - ys[b];
          const double squared = dx * dx + dy * dy;
          out[count].set(a, b, squared);
          count += static_cast<std::size_t>(squared <= reach_squared);
        }
      }
    });
    for (std::size_t k = 0; k < count; ++k) {
      pairs_[k].i = order[static_cast<std::size_t>(pairs_[k].i)];
      pairs_[k].j = order[static_cast<std::size_t>(pairs_[k].j)];
    }
  }
  // Segment (robot, band) is slot kAllBands * robot + band.
  const std::size_t slots = static_cast<std::size_t>(kAllBands) * n;
  near_start_.assign(slots + 1, 0);
  for (std::size_t k = 0; k < count; ++k) {
    NearPair& pair = pairs_[k];
    const std::int32_t b = band(pair.squared);
    pair.slot_i = kAllBands * pair.i + b;
    pair.slot_j = kAllBands * pair.j + b;
    ++near_start_[static_cast<std::size_t>(pair.slot_i) + 1];
    ++near_start_[static_cast<std::size_t>(pair.slot_j) + 1];
  }
  for (std::size_t c = 0; c < slots; ++c) near_start_[c + 1] += near_start_[c];
  near_.resize(static_cast<std::size_t>(near_start_[slots]));
  cursor_near_.assign(near_start_.begin(), near_start_.end() - 1);
  for (std::size_t k = 0; k < count; ++k) {
    const NearPair& pair = pairs_[k];
    near_[static_cast<std::size_t>(cursor_near_[static_cast<std::size_t>(pair.slot_i)]++)] = pair.j;
    near_[static_cast<std::size_t>(cursor_near_[static_cast<std::size_t>(pair.slot_j)]++)] = pair.i;
  }
  const double bucket_core = carrier_bucket_reach();
  if (bucket_core != bucket_core_reach_) {
    bucket_core_reach_ = bucket_core;
    ++bucket_generation_;
  }
  robots_valid_ = true;
}

// The stored buckets within bucket_reach() + kBucketListSlack pads of where the carrier stood when its list
// was made. Stored buckets stay put, so the list serves until the carrier has moved the slack away (robots
// waiting in a queue keep theirs for long), or until the grid is refiled or the reach grows (a new
// generation). Buckets are sparse, so a longer list costs less than remaking it every few steps.
const std::vector<std::int32_t>& NeighbourLists::remake_bucket_list(int robot, const FleetDiscs& discs) {
  BucketList& list = bucket_lists_[static_cast<std::size_t>(robot)];
  const Vec2 p = row_of(discs.robots, robot);
  const double slack = kBucketListSlack * pad_;
  const double reach = bucket_core_reach_ + slack, reach_squared = reach * reach;
  list.buckets.clear();
  bucket_grid_.for_each_candidate(p, reach, [&](std::int32_t k) {
    if ((row_of(discs.buckets, k) - p).squaredNorm() <= reach_squared) list.buckets.push_back(k);
  });
  list.origin = p;
  list.generation = bucket_generation_;
  return list.buckets;
}

}  // namespace ei
