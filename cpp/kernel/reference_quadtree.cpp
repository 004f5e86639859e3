#include "reference_quadtree.hpp"

namespace ei {

ReferenceQuadtree::ReferenceQuadtree(const MapRect& map, Eigen::Index discs) {
  nodes_.push_back(Node{0.0, 0.0, map.width, map.height});
  leaf_of_.assign(static_cast<std::size_t>(discs), 0);
  nodes_[0].count = static_cast<int>(discs);
}

int ReferenceQuadtree::child_of(const Node& node, const Vec2& centre) const {
  return (centre.x() < node.mid_x() ? 0 : 1) + (centre.y() < node.mid_y() ? 0 : 2);
}

std::int32_t ReferenceQuadtree::file(const Vec2& centre, int step) {
  std::int32_t at = 0;
  for (;;) {
    Node& node = nodes_[static_cast<std::size_t>(at)];
    node.count += step;
    node.dirty = true;
    if (node.first_child < 0) return at;
    at = node.first_child + child_of(node, centre);
  }
}

void ReferenceQuadtree::refile(int disc, const Vec2& centre) {
  std::int32_t& leaf = leaf_of_[static_cast<std::size_t>(disc)];
  for (std::int32_t at = leaf; at >= 0; at = nodes_[static_cast<std::size_t>(at)].parent) {
    --nodes_[static_cast<std::size_t>(at)].count;
    nodes_[static_cast<std::size_t>(at)].dirty = true;
  }
  leaf = file(centre, +1);
  settled_ = false;
}

void ReferenceQuadtree::rebalance(const Centres& centres) {
  if (settled_) return;
  reoptimise(0, centres);
  settled_ = true;
}

// Splits a crowded leaf, rebalances its children, then merges children that ended up sparse leaves.
void ReferenceQuadtree::reoptimise(std::int32_t index, const Centres& centres) {
  nodes_[static_cast<std::size_t>(index)].dirty = false;
  if (nodes_[static_cast<std::size_t>(index)].first_child < 0 &&
      nodes_[static_cast<std::size_t>(index)].count >= kSplitThreshold)
    split(index, centres);
  const std::int32_t first = nodes_[static_cast<std::size_t>(index)].first_child;
  if (first < 0) return;
  for (std::int32_t k = 0; k < 4; ++k)
    if (nodes_[static_cast<std::size_t>(first + k)].dirty) reoptimise(first + k, centres);
  int total = 0;
  for (std::int32_t k = 0; k < 4; ++k) {
    const Node& child = nodes_[static_cast<std::size_t>(first + k)];
    if (child.first_child >= 0) return;
    total += child.count;
  }
  if (total < kMergeThreshold) merge(index);
}

void ReferenceQuadtree::split(std::int32_t index, const Centres& centres) {
  std::int32_t first;
  if (!free_.empty()) {
    first = free_.back();
    free_.pop_back();
  } else {
    first = static_cast<std::int32_t>(nodes_.size());
    nodes_.resize(nodes_.size() + 4);
  }
  const Node parent = nodes_[static_cast<std::size_t>(index)];
  const double mx = parent.mid_x(), my = parent.mid_y();
  nodes_[static_cast<std::size_t>(first + 0)] = Node{parent.x1, parent.y1, mx, my, index};
  nodes_[static_cast<std::size_t>(first + 1)] = Node{mx, parent.y1, parent.x2, my, index};
  nodes_[static_cast<std::size_t>(first + 2)] = Node{parent.x1, my, mx, parent.y2, index};
  nodes_[static_cast<std::size_t>(first + 3)] = Node{mx, my, parent.x2, parent.y2, index};
  nodes_[static_cast<std::size_t>(index)].first_child = first;
  // The split node's discs go to the quadrants of their centres.
  for (std::size_t disc = 0; disc < leaf_of_.size(); ++disc) {
    if (leaf_of_[disc] != index) continue;
    const std::int32_t child = first + child_of(parent, row_of(centres, static_cast<Eigen::Index>(disc)));
    leaf_of_[disc] = child;
    ++nodes_[static_cast<std::size_t>(child)].count;
  }
}

void ReferenceQuadtree::merge(std::int32_t index) {
  const std::int32_t first = nodes_[static_cast<std::size_t>(index)].first_child;
  for (std::int32_t& leaf : leaf_of_)
    if (leaf >= first && leaf < first + 4) leaf = index;
  nodes_[static_cast<std::size_t>(index)].first_child = -1;
  free_.push_back(first);
}

bool ReferenceQuadtree::reaches(const Vec2& asker, double lenience, const Vec2& centre) const {
  std::int32_t at = 0;
  for (;;) {
    const Node& node = nodes_[static_cast<std::size_t>(at)];
    if (node.first_child < 0) return true;
    const int child = child_of(node, centre);
    const bool left = (child & 1) == 0, top = (child & 2) == 0;
    const double mx = node.mid_x(), my = node.mid_y();
    const bool x_ok = left ? asker.x() - lenience <= mx : asker.x() + lenience >= mx;
    const bool y_ok = top ? asker.y() - lenience <= my : asker.y() + lenience >= my;
    if (!x_ok || !y_ok) return false;
    at = node.first_child + child;
  }
}

int ReferenceQuadtree::leaf_count() const {
  int leaves = 0;
  std::vector<std::int32_t> stack{0};
  while (!stack.empty()) {
    const Node& node = nodes_[static_cast<std::size_t>(stack.back())];
    stack.pop_back();
    if (node.first_child < 0) {
      ++leaves;
    } else {
      for (std::int32_t k = 0; k < 4; ++k) stack.push_back(node.first_child + k);
    }
  }
  return leaves;
}

}  // namespace ei
