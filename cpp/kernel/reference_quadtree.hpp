// The shape of the reference's quadtree, kept only for the one question whose answer depends on it: which
// robots or buckets its lenient legality test can see from where a robot stands.
//
// The reference tests "is this point legal for me" by descending its quadtree from the root into every
// child whose half-plane admits the asking disc's *current* centre widened by two diameters, then testing
// the discs filed in the leaves it reaches against the point. For a point near the asker that is exact; for
// a far point (the evade wait test asks about the interrupted move's goal) it sees only the discs filed in
// leaves near the asker. The leaves follow the reference's rebalancing: a leaf holding at least
// kSplitThreshold discs splits into quadrants, and four leaf children holding fewer than kMergeThreshold
// discs in all merge, once per step after every robot has moved.
#pragma once

#include "geometry.hpp"

#include <cstdint>
#include <vector>

namespace ei {

class ReferenceQuadtree {
 public:
  static constexpr int kSplitThreshold = 12;
  static constexpr int kMergeThreshold = 8;

  /// A root leaf over the map holding `discs` discs (numbered 0 .. discs - 1).
  ReferenceQuadtree(const MapRect& map, Eigen::Index discs);

  /// Disc `disc` is now at `centre`: it is refiled if it left its leaf. Inline: every move of a robot or a
  /// carried bucket tells its tree, and discs move a little per step, so this is usually one containment test.
  void moved(int disc, const Vec2& centre) {
    const std::int32_t leaf = leaf_of_[static_cast<std::size_t>(disc)];
    const Node& current = nodes_[static_cast<std::size_t>(leaf)];
    // The reference files a disc left of a midline when x < mid, else right (and likewise top when y < mid),
    // so a leaf holds the half-open box [x1, x2) x [y1, y2); the root holds everything.
    if (current.parent < 0 || (centre.x() >= current.x1 && centre.x() < current.x2 && centre.y() >= current.y1 &&
                               centre.y() < current.y2))
      return;
    refile(disc, centre);
  }

  /// Rebalances the shape once, as the reference does at the end of a step; `centres` are every disc's.
  /// A no-op (and skipped) when no disc has changed leaves since the last rebalance; otherwise only the nodes
  /// whose counts changed, and the quadrants of the leaves it splits, are visited.
  void rebalance(const Centres& centres);

  /// Whether the leaf that files a disc centred at `centre` is among the leaves the lenient descent from a
  /// disc at `asker` reaches (`lenience` = two diameters of the asking disc, in map units).
  bool reaches(const Vec2& asker, double lenience, const Vec2& centre) const;

  /// Leaves of the current shape (a root that never split is one leaf).
  int leaf_count() const;

 private:
  struct Node {
    double x1, y1, x2, y2;
    std::int32_t parent = -1;
    std::int32_t first_child = -1;  // children are four consecutive nodes: (left, top), (right, top),
                                    // (left, bottom), (right, bottom), "top" being the smaller y
    int count = 0;                  // discs filed under this node
    // Its count changed, or it is new, since the last rebalance. A rebalance leaves every other node as the
    // full walk would (settled_), and dirty nodes' ancestors are dirty, so it descends into dirty nodes only.
    bool dirty = true;
    double mid_x() const { return x1 + (x2 - x1) / 2; }
    double mid_y() const { return y1 + (y2 - y1) / 2; }
  };
  int child_of(const Node& node, const Vec2& centre) const;
  std::int32_t file(const Vec2& centre, int step);  // adds `step` to the counts on the path; returns the leaf
  void refile(int disc, const Vec2& centre);  // moves a disc that left its leaf to the leaf of `centre`
  void reoptimise(std::int32_t node, const Centres& centres);
  void split(std::int32_t node, const Centres& centres);
  void merge(std::int32_t node);

  std::vector<Node> nodes_;
  std::vector<std::int32_t> free_;     // first indices of released child quadruples, for reuse
  std::vector<std::int32_t> leaf_of_;  // per disc
  // One rebalance leaves a shape that a second would not change (every leaf it leaves holds fewer than
  // kSplitThreshold discs, and every node it leaves split fails the merge test), so only a refiling, which
  // changes counts, can give the next rebalance work. Most steps refile nobody, least of all a bucket.
  bool settled_ = false;
};

}  // namespace ei
