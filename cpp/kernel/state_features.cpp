#include "state_features.hpp"

#include "require.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace ei {
namespace {

// Python's float %: the result takes the divisor's sign (std::fmod keeps the dividend's); heading.py uses it.
double python_mod(double x, double m) {
  double r = std::fmod(x, m);
  if (r != 0.0) {
    if ((m < 0.0) != (r < 0.0)) r += m;
  } else {
    r = std::copysign(0.0, m);
  }
  return r;
}

// int(v) of Python truncates towards zero, as the cast does; values are clamped right after.
int clamp_cell(double scaled, int cells) {
  const double clamped = std::min(std::max(scaled, -1.0), static_cast<double>(cells));
  return std::min(std::max(static_cast<int>(clamped), 0), cells - 1);
}

}  // namespace

StateFeature StateFeature::position(int x_cells, int y_cells, double width, double height) {
  require(x_cells >= 1 && y_cells >= 1, "position feature needs x_cells >= 1 and y_cells >= 1");
  require(std::isfinite(width) && width > 0.0 && std::isfinite(height) && height > 0.0,
          "position feature needs a finite map width and height > 0");
  require(static_cast<long long>(x_cells) * y_cells <= std::numeric_limits<int>::max(),
          "position feature has too many cells");
  StateFeature f;
  f.kind = FeatureKind::kPosition;
  f.x_cells = x_cells;
  f.y_cells = y_cells;
  f.width = width;
  f.height = height;
  return f;
}

StateFeature StateFeature::heading(int bins) {
  require(bins >= 1, "heading feature needs bins >= 1");
  StateFeature f;
  f.kind = FeatureKind::kHeading;
  f.bins = bins;
  return f;
}

StateFeature StateFeature::task(int values) {
  require(values >= 1, "task feature needs at least one value");
  StateFeature f;
  f.kind = FeatureKind::kTask;
  f.bins = values;
  return f;
}

int StateFeature::size() const { return kind == FeatureKind::kPosition ? x_cells * y_cells : bins; }

int StateFeature::value(const Vec2& centre, double heading_rad, int task) const {
  switch (kind) {
    case FeatureKind::kPosition: {
      require(std::isfinite(centre.x()) && std::isfinite(centre.y()), "position feature needs a finite centre");
      // position.py: int(x / width * nx), in this order of operations.
      const int column = clamp_cell(centre.x() / width * x_cells, x_cells);
      const int row = clamp_cell(centre.y() / height * y_cells, y_cells);
      return row * x_cells + column;
    }
    case FeatureKind::kHeading: {
      require(std::isfinite(heading_rad), "heading feature needs a finite heading");
      const double fraction = python_mod(heading_rad + M_PI, 2.0 * M_PI) / (2.0 * M_PI);
      return std::min(static_cast<int>(fraction * bins), bins - 1);
    }
    case FeatureKind::kTask:
      require(task >= 0 && task < bins, "task feature needs a task state in [0, values)");
      return task;
  }
  return 0;
}

int combined_state(const std::vector<StateFeature>& features, const Vec2& centre, double heading, int task) {
  int state = 0;
  for (const auto& f : features) state = state * f.size() + f.value(centre, heading, task);
  return state;
}

int state_count(const std::vector<StateFeature>& features) {
  long long n = 1;
  for (const auto& f : features) {
    n *= f.size();
    if (n > std::numeric_limits<int>::max()) throw std::invalid_argument("the state space is too large (> 2^31 states)");
  }
  return static_cast<int>(n);
}

}  // namespace ei
