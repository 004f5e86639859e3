// Shared pieces of the waypoint-graph tests: hand-written edge lists laid out as the compressed rows the
// graph takes, in the given order within each row (the order decides ties in some expectations).
#pragma once

#include "waypoint_graph.hpp"

#include <cstdint>
#include <vector>

namespace ei::test {

struct WeightedEdge {
  int from, to;
  double weight;
};

/// The constructor arguments of a WaypointGraph, so tests can build one or spoil one field of it.
struct GraphSpec {
  Centres positions;
  std::vector<std::int64_t> offsets, targets;
  std::vector<double> weights;
  std::vector<std::uint8_t> storage;
};

inline GraphSpec compressed_rows(const Centres& positions, const std::vector<WeightedEdge>& edges,
                                 const std::vector<int>& storage = {}) {
  const auto n = static_cast<std::size_t>(positions.rows());
  GraphSpec s;
  s.positions = positions;
  s.offsets.assign(n + 1, 0);
  for (std::size_t w = 0; w < n; ++w) {
    for (const WeightedEdge& e : edges) {
      if (static_cast<std::size_t>(e.from) != w) continue;
      s.targets.push_back(e.to);
      s.weights.push_back(e.weight);
    }
    s.offsets[w + 1] = static_cast<std::int64_t>(s.targets.size());
  }
  s.storage.assign(n, 0);
  for (int w : storage) s.storage[static_cast<std::size_t>(w)] = 1;
  return s;
}

}  // namespace ei::test
