#include "reference_quadtree.hpp"

namespace ei {

ReferenceQuadtree::ReferenceQuadtree(const MapRect& map) { nodes_.push_back(Node{0.0, 0.0, map.width, map.height}); }

int ReferenceQuadtree::child_of(const Node& node, const Vec2& centre) const {
  return (centre.x() < node.mid_x() ? 0 : 1) + (centre.y() < node.mid_y() ? 0 : 2);
}

void ReferenceQuadtree::count_discs(const Centres& centres) {
  for (Node& node : nodes_) node.count = 0;
  for (Eigen::Index i = 0; i < centres.rows(); ++i) {
    const Vec2 c = row_of(centres, i);
    std::int32_t at = 0;
    for (;;) {
      ++nodes_[static_cast<std::size_t>(at)].count;
      const Node& node = nodes_[static_cast<std::size_t>(at)];
      if (node.first_child < 0) break;
      at = node.first_child + child_of(node, c);
    }
  }
}

void ReferenceQuadtree::rebalance(const Centres& centres) {
  centres_ = &centres;
  count_discs(centres);
  reoptimise(0);
  centres_ = nullptr;
}

// Splits a crowded leaf, rebalances its children, then merges children that ended up sparse leaves.
void ReferenceQuadtree::reoptimise(std::int32_t index) {
  if (nodes_[static_cast<std::size_t>(index)].first_child < 0 &&
      nodes_[static_cast<std::size_t>(index)].count >= kSplitThreshold)
    split(index);
  const std::int32_t first = nodes_[static_cast<std::size_t>(index)].first_child;
  if (first < 0) return;
  for (std::int32_t k = 0; k < 4; ++k) reoptimise(first + k);
  int total = 0;
  for (std::int32_t k = 0; k < 4; ++k) {
    const Node& child = nodes_[static_cast<std::size_t>(first + k)];
    if (child.first_child >= 0) return;
    total += child.count;
  }
  if (total < kMergeThreshold) {
    nodes_[static_cast<std::size_t>(index)].first_child = -1;
    free_.push_back(first);
  }
}

void ReferenceQuadtree::split(std::int32_t index) {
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
  nodes_[static_cast<std::size_t>(first + 0)] = Node{parent.x1, parent.y1, mx, my};
  nodes_[static_cast<std::size_t>(first + 1)] = Node{mx, parent.y1, parent.x2, my};
  nodes_[static_cast<std::size_t>(first + 2)] = Node{parent.x1, my, mx, parent.y2};
  nodes_[static_cast<std::size_t>(first + 3)] = Node{mx, my, parent.x2, parent.y2};
  nodes_[static_cast<std::size_t>(index)].first_child = first;
  file_into_children(index);
}

// The discs under a freshly split node, counted into its children (they are leaves).
void ReferenceQuadtree::file_into_children(std::int32_t index) {
  const Node& node = nodes_[static_cast<std::size_t>(index)];
  const std::int32_t first = node.first_child;
  for (Eigen::Index i = 0; i < centres_->rows(); ++i) {
    const Vec2 c = row_of(*centres_, i);
    // Only discs filed under this node: descend from the root along the disc's path.
    std::int32_t at = 0;
    while (at != index) {
      const Node& on_path = nodes_[static_cast<std::size_t>(at)];
      if (on_path.first_child < 0) break;
      at = on_path.first_child + child_of(on_path, c);
    }
    if (at == index) ++nodes_[static_cast<std::size_t>(first + child_of(node, c))].count;
  }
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
