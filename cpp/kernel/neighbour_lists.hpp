// Neighbour lists: which robots and stored buckets each robot's per-step queries must look at.
//
// Every robot keeps a list of the robots that were within core_reach() + skin of it when the lists were
// built (every few steps, or after a pickup moved a robot): two robots close in by at most the skin in that
// time, so every robot within core_reach() now is on the list. A robot's own queries (the cone test, gap
// seeking, move validation, the look-ahead) stay within core_reach() and scan only its list. Carried buckets
// ride with their robots and are found through the same lists. Stored buckets do not move: they sit in a grid
// rebuilt with the lists when any was set down meanwhile; queries skip the ones picked up since and scan the
// few set down since. Carriers also keep a list of the stored buckets around them, remade once they have
// moved a little away. The robot grid serves queries at other places and far looks, its reach widened by
// pad().
#pragma once

#include "geometry.hpp"
#include "neighbour_grid.hpp"

#include <cstdint>
#include <vector>

namespace ei {

using IndexVector = Eigen::Matrix<std::int32_t, Eigen::Dynamic, 1>;

/// The discs the lists are built from, read-only, as the fleet holds them at the moment of a call.
struct FleetDiscs {
  const Centres& robots;
  const Eigen::VectorXd& robot_radii;
  const Centres& buckets;
  const Eigen::VectorXd& bucket_radii;
  const IndexVector& carrying;        ///< per robot: the bucket it carries, or -1
  const IndexVector& bucket_carrier;  ///< per bucket: the robot carrying it, or -1
};

/// How far the fleet's queries reach: fixed for the life of a fleet.
struct QueryReach {
  double lookahead = 0.0;          ///< the cone test's look-ahead, map units
  double evade_radius = 0.0;       ///< the gap-seeking circle, map units
  double max_speed = 0.0;          ///< map units per second
  double max_robot_radius = 0.0;
  double max_bucket_radius = 0.0;
};

class NeighbourLists {
 public:
  /// Bands of a robot's list, by the distance at the build: within touching reach (what move validation
  /// needs), within the cone's look-ahead, and the rest. Each band keeps the order of the pairs, so the
  /// first overlap a move finds is the same as in one list.
  static constexpr int kTouchBand = 1, kConeBand = 2, kAllBands = 3;

  /// nominal_step: the step length the rebuild budget counts in (dt, or the reference's min_step), s.
  NeighbourLists(const MapRect& map, const QueryReach& reach, int robots, double nominal_step);

  /// Called when a step of `step` seconds opens: the lists go stale after their budget of steps or time.
  void open_step(double step);
  /// Whether a query must first rebuild; nearly always false. The caller builds the FleetDiscs only then:
  /// making them at every query cost 4 % of a 20-robot run.
  bool stale() const { return !robots_valid_ || !buckets_valid_; }
  /// Rebuilds whatever is stale; `step` is the open step's length.
  void rebuild(const FleetDiscs& discs, double step);
  void robot_jumped() { robots_valid_ = false; }  ///< a robot moved other than by a step (a pickup snap)
  void bucket_placed() { buckets_valid_ = false; }  ///< a stored bucket was teleported
  void bucket_set_down(std::int32_t bucket) { loose_buckets_.push_back(bucket); }

  /// Calls visit(j) for every robot j on robot's list, in the bands up to `bands`; stops early when visit
  /// returns true, and returns whether it did.
  template <class Visit>
  bool any_near(int robot, Visit&& visit, int bands = kAllBands) const {
    const auto first = static_cast<std::size_t>(kAllBands) * static_cast<std::size_t>(robot);
    const std::int32_t* k = near_.data() + near_start_[first];
    const std::int32_t* end = near_.data() + near_start_[first + static_cast<std::size_t>(bands)];
    for (; k != end; ++k)
      if (visit(*k)) return true;
    return false;
  }

  /// Makes sure a carrier's stored-bucket list is current for where it stands now. Inline: every carrier asks
  /// twice per step, and its list nearly always still serves; only remaking it is out of line.
  const std::vector<std::int32_t>& bucket_list_of(int robot, const FleetDiscs& discs) {
    if (!bucket_list_serves(robot, row_of(discs.robots, robot))) return remake_bucket_list(robot, discs);
    return bucket_lists_[static_cast<std::size_t>(robot)].buckets;
  }
  /// Whether a carrier's stored-bucket list is current for a carrier standing at `at`: what bucket_list_of
  /// tests first, for a caller that would otherwise make a FleetDiscs only to learn that nothing is to do.
  bool bucket_list_serves(int robot, const Vec2& at) const {
    const BucketList& list = bucket_lists_[static_cast<std::size_t>(robot)];
    const double slack = kBucketListSlack * pad_;
    return list.generation == bucket_generation_ && (at - list.origin).squaredNorm() <= slack * slack;
  }
  /// The carrier's own queries: the stored buckets on its list as bucket_list_of last made it (skipping those
  /// picked up since) and those set down since the grid was filed, while pred is false. The caller makes
  /// sure the list is current for where the robot stands; then it covers every stored bucket within
  /// bucket_reach().
  template <class Predicate>
  bool any_listed_bucket(int robot, const IndexVector& bucket_carrier, Predicate&& pred) const {
    for (const std::int32_t k : bucket_lists_[static_cast<std::size_t>(robot)].buckets)
      if (bucket_carrier[k] < 0 && pred(k)) return true;
    for (const std::int32_t b : loose_buckets_)
      if (bucket_carrier[b] < 0 && pred(b)) return true;
    return false;
  }
  /// Stored buckets near any place `p` for which pred is true: the grid's (skipping those picked up since it
  /// was built), then those set down since.
  template <class Predicate>
  bool any_stored_bucket(const Vec2& p, double reach, const IndexVector& bucket_carrier, Predicate&& pred) const {
    auto stored = [&](std::int32_t k) { return bucket_carrier[k] < 0 && pred(k); };
    for (const std::int32_t b : loose_buckets_)
      if (stored(b)) return true;
    return bucket_grid_.any_candidate(p, reach, stored);
  }

  /// Robots filed at the last build, for queries at other places; widen their reach by pad().
  const NeighbourGrid& robot_grid() const { return robot_grid_; }
  double pad() const { return pad_; }  ///< map units a disc may have moved since the build
  double core_reach() const { return core_reach_; }  ///< every robot within this of a robot is on its list
  double bucket_reach() const { return bucket_core_reach_; }  ///< same for a carrier's stored buckets

 private:
  /// A carrier's list is remade once it has moved this many pads from where the list was made.
  static constexpr double kBucketListSlack = 2.0;
  const std::vector<std::int32_t>& remake_bucket_list(int robot, const FleetDiscs& discs);
  void set_budget(double step);
  double robot_reach() const;
  double touch_reach() const;
  double carrier_bucket_reach() const;
  double step_travel() const;

  MapRect map_;
  QueryReach reach_;
  double nominal_step_;
  int rebuild_steps_ = 1;   // steps between rebuilds
  bool all_pairs_ = false;  // lists are built by testing every pair of robots, not by a grid sweep
  NeighbourGrid robot_grid_, bucket_grid_;
  bool robots_valid_ = false, buckets_valid_ = false;

  // The budget: the lists cover steps up to list_step_ long, for list_time_ simulated seconds.
  double list_step_ = 0.0, list_time_ = 0.0, since_rebuild_ = 0.0;
  int steps_since_rebuild_ = 0;
  double pad_ = 0.0, skin_ = 0.0, core_reach_ = 0.0;

  struct NearPair {
    std::int32_t i, j;
    double squared;              // centre distance at the build, squared
    std::int32_t slot_i, slot_j;  // the segments (robot, band) it goes to, set once the pair is kept
    // A candidate sets only what the distance test needs: most candidates are dropped.
    void set(std::int32_t first, std::int32_t second, double distance_squared) {
      i = first;
      j = second;
      squared = distance_squared;
    }
  };
  std::vector<NearPair> pairs_;
  std::vector<double> swept_x_, swept_y_;  // the robots' centres in the grid's cell order, for the sweep
  std::vector<std::int32_t> near_start_, near_, cursor_near_, stored_buckets_;
  std::vector<std::int32_t> loose_buckets_;  // set down since the bucket grid was built
  struct BucketList {
    std::vector<std::int32_t> buckets;
    Vec2 origin = Vec2::Zero();
    std::uint64_t generation = 0;  // bucket_generation_ starts at 1: a new list is stale
  };
  std::vector<BucketList> bucket_lists_;  // per robot; used while it carries
  std::uint64_t bucket_generation_ = 1;
  double bucket_core_reach_ = 0.0;
};

}  // namespace ei
