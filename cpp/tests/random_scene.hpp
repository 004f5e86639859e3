// Seeded random disc scenes for the kernel tests: mixed radii, discs resting on walls, on the border and
// outside the map, and a few coincident centres, so that every edge of the cell list is exercised.
#pragma once

#include "geometry.hpp"
#include "random.hpp"

namespace ei::test {

struct DiscScene {
  Centres centres;
  Radii radii;
};

inline DiscScene random_discs(std::uint64_t seed, int n, const MapRect& map, double min_radius = 0.5,
                              double max_radius = 6.0) {
  Random rng(seed);
  DiscScene scene{Centres(n, 2), Radii(n)};
  for (int i = 0; i < n; ++i) {
    const double r = rng.uniform(min_radius, max_radius);
    double x = rng.uniform(0.0, map.width), y = rng.uniform(0.0, map.height);
    const double kind = rng.uniform();
    if (kind < 0.10) {
      x = rng.bernoulli(0.5) ? r : map.width - r;  // resting on the west or east wall
    } else if (kind < 0.15) {
      y = rng.bernoulli(0.5) ? r : map.height - r;  // resting on the south or north wall
    } else if (kind < 0.20) {
      x = rng.bernoulli(0.5) ? 0.0 : map.width;  // centre exactly on the border
    } else if (kind < 0.25) {
      x = rng.uniform(-30.0, 0.0);  // outside, west
      y = rng.uniform(-30.0, map.height + 30.0);
    } else if (kind < 0.28) {
      y = map.height + rng.uniform(0.0, 30.0);  // outside, north
    } else if (kind < 0.30 && i > 0) {
      x = scene.centres(i - 1, 0);  // coincident with the previous disc
      y = scene.centres(i - 1, 1);
    }
    scene.centres(i, 0) = x;
    scene.centres(i, 1) = y;
    scene.radii[i] = r;
  }
  return scene;
}

}  // namespace ei::test
