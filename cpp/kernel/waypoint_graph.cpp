#include "waypoint_graph.hpp"

#include "random.hpp"
#include "require.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace ei {
namespace {

constexpr std::int64_t kMaxIndex = std::numeric_limits<std::int32_t>::max();

bool finite_as_float(double value) { return std::isfinite(static_cast<float>(value)); }

std::string at(const char* name, std::size_t k) { return std::string(name) + "[" + std::to_string(k) + "]"; }

}  // namespace

WaypointGraph::WaypointGraph(const Centres& positions, const std::vector<std::int64_t>& out_offsets,
                             const std::vector<std::int64_t>& edge_target, const std::vector<double>& edge_weight,
                             const std::vector<std::uint8_t>& is_storage, double crowding_penalty,
                             int max_expansions, std::uint64_t seed)
    : positions_(positions),
      crowding_penalty_(crowding_penalty),
      penalty_f_(static_cast<float>(crowding_penalty)),
      max_expansions_(max_expansions),
      seed_(seed) {
  const std::int64_t n = positions.rows();
  require(n >= 1, "positions must hold at least one waypoint, got 0 rows");
  require(n < kMaxIndex, "positions has too many rows for 32-bit waypoint indices");
  for (Eigen::Index k = 0; k < positions.size(); ++k) {
    require(finite_as_float(positions.data()[k]), "positions must be finite (also in single precision)");
  }
  const auto rows = static_cast<std::size_t>(n);
  require(out_offsets.size() == rows + 1, "out_offsets must have one entry per waypoint plus one (" +
                                              std::to_string(rows + 1) + "), got " +
                                              std::to_string(out_offsets.size()));
  require(out_offsets.front() == 0, "out_offsets[0] must be 0, got " + std::to_string(out_offsets.front()));
  for (std::size_t w = 0; w < rows; ++w) {
    require(out_offsets[w + 1] >= out_offsets[w], "out_offsets must be non-decreasing, but " +
                                                      at("out_offsets", w + 1) + " < " + at("out_offsets", w));
  }
  require(edge_target.size() == edge_weight.size(),
          "edge_target and edge_weight must have the same length, got " + std::to_string(edge_target.size()) +
              " and " + std::to_string(edge_weight.size()));
  require(out_offsets.back() == static_cast<std::int64_t>(edge_target.size()),
          "out_offsets[-1] must equal the number of edges (" + std::to_string(edge_target.size()) + "), got " +
              std::to_string(out_offsets.back()));
  require(static_cast<std::int64_t>(edge_target.size()) < kMaxIndex, "too many edges for 32-bit indices");
  require(is_storage.size() == rows, "is_storage must have one entry per waypoint (" + std::to_string(rows) +
                                         "), got " + std::to_string(is_storage.size()));
  require(std::isfinite(crowding_penalty) && crowding_penalty >= 0.0 && finite_as_float(crowding_penalty),
          "crowding_penalty must be finite and >= 0, got " + std::to_string(crowding_penalty));
  require(max_expansions >= 0, "max_expansions must be >= 0, got " + std::to_string(max_expansions));

  // A repeated head would be two edges for one (from, to) pair, which the reference cannot represent (re-adding
  // an edge overwrites it); last_row marks, per head, the latest row that named it.
  std::vector<std::int64_t> last_row(rows, -1);
  for (std::size_t w = 0; w < rows; ++w) {
    for (auto e = static_cast<std::size_t>(out_offsets[w]); e < static_cast<std::size_t>(out_offsets[w + 1]); ++e) {
      const std::int64_t head = edge_target[e];
      require(head >= 0 && head < n, at("edge_target", e) + " = " + std::to_string(head) +
                                         " is not a waypoint index in [0, " + std::to_string(n) + ")");
      require(head != static_cast<std::int64_t>(w),
              at("edge_target", e) + " is a self-loop at waypoint " + std::to_string(w));
      require(last_row[static_cast<std::size_t>(head)] != static_cast<std::int64_t>(w),
              "waypoint " + std::to_string(w) + " has two edges to waypoint " + std::to_string(head));
      last_row[static_cast<std::size_t>(head)] = static_cast<std::int64_t>(w);
      const double weight = edge_weight[e];
      require(std::isfinite(weight) && weight >= 0.0 && finite_as_float(weight),
              at("edge_weight", e) + " must be finite and >= 0, got " + std::to_string(weight));
    }
  }

  offsets_.assign(out_offsets.begin(), out_offsets.end());
  targets_.assign(edge_target.begin(), edge_target.end());
  weights_.reserve(edge_weight.size());
  for (double weight : edge_weight) weights_.push_back(static_cast<float>(weight));
  storage_.reserve(rows);
  for (std::uint8_t flag : is_storage) storage_.push_back(flag != 0 ? 1 : 0);
  x_.resize(rows);
  y_.resize(rows);
  for (std::size_t w = 0; w < rows; ++w) {
    x_[w] = static_cast<float>(positions(static_cast<Eigen::Index>(w), 0));
    y_[w] = static_cast<float>(positions(static_cast<Eigen::Index>(w), 1));
  }
  robot_counts_.assign(rows, 0);

  // Fisher-Yates on the kernel's own generator, so that a seed gives the same priority everywhere.
  std::vector<std::int32_t> order(rows);
  std::iota(order.begin(), order.end(), 0);
  Random random(seed);
  for (std::size_t k = rows - 1; k > 0; --k) std::swap(order[k], order[random.index(k + 1)]);
  priority_.assign(rows, 0);
  for (std::size_t rank = 0; rank < rows; ++rank) {
    priority_[static_cast<std::size_t>(order[rank])] = static_cast<std::int32_t>(rank);
  }

  index_cells();

  g_.assign(rows, 0.0f);
  h_.assign(rows, 0.0f);
  parent_.assign(rows, kNoWaypoint);
  seen_.assign(rows, 0);
  stamp_.assign(rows, 0);
  closed_.assign(rows, 0);
  // Each expansion pushes at most one entry per out-edge, and each node is expanded once.
  heap_.reserve(targets_.size() + 1);
}

void WaypointGraph::check_waypoint(int w, const char* name) const {
  if (w < 0 || w >= waypoint_count()) {
    throw std::invalid_argument(std::string(name) + " = " + std::to_string(w) + " is not a waypoint index in [0, " +
                                std::to_string(waypoint_count()) + ")");
  }
}

bool WaypointGraph::is_storage(int w) const {
  check_waypoint(w, "waypoint");
  return storage_[static_cast<std::size_t>(w)] != 0;
}

float WaypointGraph::distance(int w, int destination) const {
  const auto a = static_cast<std::size_t>(w), b = static_cast<std::size_t>(destination);
  const float dx = x_[a] - x_[b];
  const float dy = y_[a] - y_[b];
  return std::sqrt(dx * dx + dy * dy);
}

void WaypointGraph::open(int node, float g, float h, int parent) {
  const auto k = static_cast<std::size_t>(node);
  seen_[k] = epoch_;
  closed_[k] = 0;
  g_[k] = g;
  h_[k] = h;
  parent_[k] = parent;
  stamp_[k] = ++next_stamp_;
  heap_.push_back(OpenEntry{g + h, priority_[k], node, stamp_[k]});
  std::push_heap(heap_.begin(), heap_.end(), taken_later);
}

bool WaypointGraph::taken_later(const OpenEntry& a, const OpenEntry& b) {
  return a.total > b.total || (a.total == b.total && a.priority > b.priority);
}

int WaypointGraph::first_step(int node) const {
  if (parent_[static_cast<std::size_t>(node)] == kNoWaypoint) return kNoWaypoint;  // the start itself
  int step = node;
  while (parent_[static_cast<std::size_t>(parent_[static_cast<std::size_t>(step)])] != kNoWaypoint) {
    step = parent_[static_cast<std::size_t>(step)];
  }
  return step;
}

int WaypointGraph::next_waypoint(int current, int destination, bool carrying) {
  check_waypoint(current, "current");
  check_waypoint(destination, "destination");
  if (current == destination) return current;

  if (++epoch_ == 0) {  // wrapped: forget every mark, which would otherwise look current again
    std::fill(seen_.begin(), seen_.end(), 0);
    epoch_ = 1;
  }
  heap_.clear();
  next_stamp_ = 0;
  open(current, 0.0f, distance(current, destination), kNoWaypoint);
  int expansions = 0;
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), taken_later);
    const OpenEntry top = heap_.back();
    heap_.pop_back();
    const auto n = static_cast<std::size_t>(top.node);
    if (closed_[n] || stamp_[n] != top.stamp) continue;  // expanded, or replaced since this entry was pushed
    if (top.node == destination || expansions == max_expansions_) return first_step(top.node);
    ++expansions;
    closed_[n] = 1;
    for (auto e = static_cast<std::size_t>(offsets_[n]); e < static_cast<std::size_t>(offsets_[n + 1]); ++e) {
      const int m = targets_[e];
      const auto mk = static_cast<std::size_t>(m);
      const bool seen = seen_[mk] == epoch_;
      if (seen && closed_[mk]) continue;
      if (carrying && storage_[mk] && m != destination) continue;
      const float penalty = m == destination ? 0.0f : penalty_f_ * static_cast<float>(robot_counts_[mk]);
      const float g = g_[n] + weights_[e];
      // The old total against the new cost alone: the reference's replacement test, not A*'s g' < g.
      if (!seen || g_[mk] + h_[mk] > g) open(m, g, distance(m, destination) + penalty, top.node);
    }
  }
  return kNoWaypoint;
}

// nearest() looks only at the waypoints in cells around the point, but must return what the scan returns: the
// lowest (length, index), lengths by hypot. Within kCellReach map units of the origin every rounding in the
// cell geometry is far below kCellMargin, so a waypoint outside the cells looked at is at least the
// margin-reduced gap away; beyond that reach there are no cells and nearest() scans.
namespace {
constexpr double kCellReach = 1e6, kCellMargin = 1e-6;
// A squared length this much above another's cannot belong to a length at most as long, for all the roundings
// of both: hypot need not be asked. Squares near under- or overflow are left to hypot.
constexpr double kSurelyFarther = 1.0 + 1e-12, kTinySquare = 1e-290, kHugeSquare = 1e300;
}  // namespace

void WaypointGraph::NearestSoFar::offer(int w, double dx, double dy) {
  const double s = dx * dx + dy * dy;
  if (s > squared * kSurelyFarther && s > kTinySquare && s < kHugeSquare) return;
  const double l = std::hypot(dx, dy);
  if (l < length || (l == length && w < waypoint)) {
    waypoint = w;
    length = l;
    squared = s;
  }
}

// About two waypoints per cell over the waypoints' bounding box.
void WaypointGraph::index_cells() {
  const Eigen::Index n = positions_.rows();
  const double x0 = positions_.col(0).minCoeff(), x1 = positions_.col(0).maxCoeff();
  const double y0 = positions_.col(1).minCoeff(), y1 = positions_.col(1).maxCoeff();
  if (!(std::max({std::abs(x0), std::abs(x1), std::abs(y0), std::abs(y1)}) <= kCellReach)) return;
  const double width = x1 - x0, height = y1 - y0;
  const double per_cell = 2.0 / static_cast<double>(n);
  double cell = std::max({std::sqrt(width * height * per_cell), std::max(width, height) * per_cell, kCellMargin});
  auto count_of = [&](double extent) { return static_cast<int>(std::min(extent / cell, double(n))) + 1; };
  cell_x0_ = x0;
  cell_y0_ = y0;
  cell_size_ = cell;
  inverse_cell_size_ = 1.0 / cell;
  cell_columns_ = count_of(width);
  cell_rows_ = count_of(height);
  auto cell_of = [&](Eigen::Index w) {
    const int cx = std::min(static_cast<int>((positions_(w, 0) - x0) * inverse_cell_size_), cell_columns_ - 1);
    const int cy = std::min(static_cast<int>((positions_(w, 1) - y0) * inverse_cell_size_), cell_rows_ - 1);
    return static_cast<std::size_t>(cy) * static_cast<std::size_t>(cell_columns_) + static_cast<std::size_t>(cx);
  };
  const std::size_t cells = static_cast<std::size_t>(cell_columns_) * static_cast<std::size_t>(cell_rows_);
  cell_start_.assign(cells + 1, 0);
  for (Eigen::Index w = 0; w < n; ++w) ++cell_start_[cell_of(w) + 1];
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_members_.resize(static_cast<std::size_t>(n));
  std::vector<std::int32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (Eigen::Index w = 0; w < n; ++w)
    cell_members_[static_cast<std::size_t>(fill[cell_of(w)]++)] = static_cast<std::int32_t>(w);
}

int WaypointGraph::nearest_by_scan(double x, double y) const {
  require(std::isfinite(x) && std::isfinite(y), "nearest needs a finite point");
  int best = 0;
  double best_length = std::numeric_limits<double>::infinity();
  for (Eigen::Index w = 0; w < positions_.rows(); ++w) {
    const double length = std::hypot(positions_(w, 0) - x, positions_(w, 1) - y);
    if (length < best_length) {
      best_length = length;
      best = static_cast<int>(w);
    }
  }
  return best;
}

// Rings of cells around the point's cell, until every waypoint not yet looked at lies surely farther than the
// nearest found.
int WaypointGraph::nearest(double x, double y) const {
  require(std::isfinite(x) && std::isfinite(y), "nearest needs a finite point");
  if (cell_columns_ == 0 || !(std::abs(x) <= kCellReach && std::abs(y) <= kCellReach)) return nearest_by_scan(x, y);
  auto clamped = [](double cell, int count) {
    return cell < 0.0 ? 0 : cell >= count - 1 ? count - 1 : static_cast<int>(cell);
  };
  const int cx = clamped((x - cell_x0_) * inverse_cell_size_, cell_columns_);
  const int cy = clamped((y - cell_y0_) * inverse_cell_size_, cell_rows_);
  NearestSoFar best;
  auto visit_cell = [&](int column, int row) {
    const std::size_t c =
        static_cast<std::size_t>(row) * static_cast<std::size_t>(cell_columns_) + static_cast<std::size_t>(column);
    for (std::int32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
      const std::int32_t w = cell_members_[static_cast<std::size_t>(k)];
      best.offer(w, positions_(w, 0) - x, positions_(w, 1) - y);
    }
  };
  const double infinity = std::numeric_limits<double>::infinity();
  for (int r = 0;; ++r) {
    const int c0 = std::max(cx - r, 0), c1 = std::min(cx + r, cell_columns_ - 1);
    const int r0 = std::max(cy - r, 0), r1 = std::min(cy + r, cell_rows_ - 1);
    for (int row = r0; row <= r1; ++row) {
      if (row == cy - r || row == cy + r) {
        for (int column = c0; column <= c1; ++column) visit_cell(column, row);
      } else {
        if (cx - r >= 0) visit_cell(cx - r, row);
        if (cx + r < cell_columns_) visit_cell(cx + r, row);
      }
    }
    // The gap from the point to the nearest cell not looked at yet.
    const double west = cx - r > 0 ? x - (cell_x0_ + (cx - r) * cell_size_) : infinity;
    const double east = cx + r < cell_columns_ - 1 ? cell_x0_ + (cx + r + 1) * cell_size_ - x : infinity;
    const double south = cy - r > 0 ? y - (cell_y0_ + (cy - r) * cell_size_) : infinity;
    const double north = cy + r < cell_rows_ - 1 ? cell_y0_ + (cy + r + 1) * cell_size_ - y : infinity;
    const double gap = std::min({west, east, south, north});
    if (gap == infinity) break;
    const double sure = gap - kCellMargin;
    if (sure > kCellMargin && sure * sure > best.squared * (1.0 + 1e-9)) break;
  }
  return best.waypoint;
}

void WaypointGraph::add_robot(int w) {
  check_waypoint(w, "waypoint");
  ++robot_counts_[static_cast<std::size_t>(w)];
}

void WaypointGraph::remove_robot(int w) {
  check_waypoint(w, "waypoint");
  auto& count = robot_counts_[static_cast<std::size_t>(w)];
  if (count == 0) {
    throw std::invalid_argument("waypoint " + std::to_string(w) + " has no robot to remove");
  }
  --count;
}

void WaypointGraph::set_robot_count(int w, int count) {
  check_waypoint(w, "waypoint");
  require(count >= 0, "a robot count must be >= 0, got " + std::to_string(count));
  robot_counts_[static_cast<std::size_t>(w)] = count;
}

void WaypointGraph::clear_robot_counts() { std::fill(robot_counts_.begin(), robot_counts_.end(), 0); }

}  // namespace ei
