// The greedy world's waypoint graph and its route search (docs/greedy-world.md sections 3 and 4).
//
// Robots of that world drive from waypoint to waypoint along directed edges. A robot at waypoint C heading for
// D asks for the next waypoint only: a best-first search on g + h from C, where g is the path length so far and
// h = |M - D| plus a crowding penalty for each robot whose current waypoint M is. The search is re-run at every
// waypoint with the crowding of that moment, so only its first step is returned.
//
// The rules are the reference's, including the ones that make it no textbook A*:
//   * the penalty sits in the estimate, not the cost: it delays M's expansion without adding up along a path;
//   * an open node is replaced whenever its old total g + h exceeds the new cost g' alone, so a longer path
//     can replace a shorter one, and on equal costs the later parent wins;
//   * a robot carrying a bucket never enters a storage waypoint other than its destination;
//   * an expanded node is never opened again, and after `max_expansions` expansions the search stops and
//     steps towards the node it has just taken.
// g, h and their sums are single-precision floats, as the reference keeps them, so that near-ties round the
// same way (waypoint positions and edge weights are rounded to float once, at construction).
//
// Ties between open nodes of equal g + h go, in the reference, to the first in the iteration order of a hash
// map keyed by object identity: arbitrary, fixed within one JVM run, different between runs, and not
// reproducible. Breaking them by waypoint index instead would favour low indices (the south-west of the grid)
// every time, a bias the reference does not have; so ties go to the lower of a random priority over waypoints,
// drawn once per graph from the seed it is built with.
//
// The reference scans its open set in full at every expansion (quadratic). Here the open set is a binary heap
// ordered by (g + h, priority) with lazy deletion: a replaced or expanded node's old entries stay in the heap
// and are skipped when they surface, so the expansion order is the scan's exactly. All scratch storage lives in
// the object and is sized at construction: a search allocates nothing, and a graph serves one search at a time.
#pragma once

#include "geometry.hpp"

#include <cstdint>
#include <limits>
#include <vector>

namespace ei {

class WaypointGraph {
 public:
  /// "No waypoint": the search found no route, or the step cap was met at the start.
  static constexpr int kNoWaypoint = -1;
  /// 5 robot diameters per robot at the default robot radius 4, map units.
  static constexpr double kDefaultCrowdingPenalty = 40.0;
  static constexpr int kDefaultMaxExpansions = 1000;

  /// @brief Builds the graph once from compressed rows; throws std::invalid_argument naming the bad argument.
  /// @param positions  waypoint positions, map units, N x 2 (N >= 1), finite
  /// @param out_offsets  N + 1 non-decreasing offsets from 0 to the edge count: waypoint w's out-edges are
  ///   entries out_offsets[w] .. out_offsets[w + 1] - 1 of the edge arrays
  /// @param edge_target  head of each edge, in [0, N); no self-loop, no repeated head within a row
  /// @param edge_weight  length of each edge, map units, finite and >= 0
  /// @param is_storage  N flags: storage spots, which a loaded robot enters only as its destination
  /// @param crowding_penalty  estimate added per robot on a waypoint (not the destination), map units, >= 0
  /// @param max_expansions  expansions after which the search gives up and steps towards its latest node, >= 0
  /// @param seed  seed of the tie priority
  WaypointGraph(const Centres& positions, const std::vector<std::int64_t>& out_offsets,
                const std::vector<std::int64_t>& edge_target, const std::vector<double>& edge_weight,
                const std::vector<std::uint8_t>& is_storage, double crowding_penalty = kDefaultCrowdingPenalty,
                int max_expansions = kDefaultMaxExpansions, std::uint64_t seed = 0);

  /// @brief The first waypoint after `current` on the route the search finds to `destination`.
  /// @param carrying  whether the robot carries a bucket (then storage spots but the destination are skipped)
  /// @return the next waypoint, an out-neighbour of `current`; `current` itself when it is `destination` (already
  ///   there; the reference returns nothing, but its driver never asks); kNoWaypoint when `destination` cannot
  ///   be reached, or when max_expansions is 0 (the cap is met at the start itself)
  int next_waypoint(int current, int destination, bool carrying);

  /// @brief The waypoint nearest to (x, y): the first strictly nearer in waypoint order, lengths compared in
  /// double precision (as WaypointLayout.nearest_waypoint does).
  int nearest(double x, double y) const;
  /// @brief The same by looking at every waypoint, as nearest() did before its cell index (tests compare them).
  int nearest_by_scan(double x, double y) const;

  /// @brief Robots whose current waypoint w is: one more, one fewer (throws if none), or exactly `count`.
  void add_robot(int w);
  void remove_robot(int w);
  void set_robot_count(int w, int count);
  /// @brief Every waypoint's count back to 0.
  void clear_robot_counts();
  const std::vector<std::int32_t>& robot_counts() const { return robot_counts_; }

  /// @brief Rank of each waypoint among tied open nodes (lower is taken first): a permutation of 0 .. N-1.
  const std::vector<std::int32_t>& tie_priority() const { return priority_; }

  int waypoint_count() const { return static_cast<int>(priority_.size()); }
  int edge_count() const { return static_cast<int>(targets_.size()); }
  bool is_storage(int w) const;
  double crowding_penalty() const { return crowding_penalty_; }
  int max_expansions() const { return max_expansions_; }
  std::uint64_t seed() const { return seed_; }

 private:
  struct OpenEntry {
    float total;  // g + h when pushed
    std::int32_t priority;
    std::int32_t node;
    std::uint32_t stamp;  // the node's stamp when pushed: a later open or its expansion makes this stale
  };

  /// The heap is a max-heap of this order, so its top is the entry taken first: least total, then priority.
  static bool taken_later(const OpenEntry& a, const OpenEntry& b);
  void check_waypoint(int w, const char* name) const;
  /// |w - destination| in single precision, as the reference computes it.
  float distance(int w, int destination) const;
  void open(int node, float g, float h, int parent);
  int first_step(int node) const;
  void index_cells();

  /// The nearest-waypoint search so far: the lowest (hypot length, index), and that waypoint's squared length.
  struct NearestSoFar {
    int waypoint = -1;
    double length = std::numeric_limits<double>::infinity();
    double squared = std::numeric_limits<double>::infinity();
    void offer(int w, double dx, double dy);
  };

  Centres positions_;
  // Waypoints filed by cell for nearest(): cell (column, row) holds cell_members_[cell_start_[c] ..
  // cell_start_[c + 1]), c = row * cell_columns_ + column. No cells (cell_columns_ 0) on a map too large for
  // nearest()'s rounding margin, which then scans.
  double cell_x0_ = 0.0, cell_y0_ = 0.0, cell_size_ = 1.0, inverse_cell_size_ = 1.0;
  int cell_columns_ = 0, cell_rows_ = 0;
  std::vector<std::int32_t> cell_start_, cell_members_;
  std::vector<float> x_, y_;  // positions rounded to float, for the estimate
  std::vector<std::int32_t> offsets_, targets_;
  std::vector<float> weights_;
  std::vector<std::uint8_t> storage_;
  std::vector<std::int32_t> robot_counts_;
  std::vector<std::int32_t> priority_;
  double crowding_penalty_;
  float penalty_f_;
  int max_expansions_;
  std::uint64_t seed_;

  // Search scratch. A node is touched in the current search when seen_[node] == epoch_, so nothing is cleared
  // between searches.
  std::vector<float> g_, h_;
  std::vector<std::int32_t> parent_;
  std::vector<std::uint32_t> seen_, stamp_;
  std::vector<std::uint8_t> closed_;
  std::vector<OpenEntry> heap_;
  std::uint32_t epoch_ = 0, next_stamp_ = 0;
};

}  // namespace ei
