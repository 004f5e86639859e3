// Fleet, part 3: moving a robot (reference section 4): the velocity follows its target within the
// limits, and an illegal move is rejected and counted by cause.
#include "fleet.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>

namespace ei {

ObjectKind Fleet::move_blocker(int robot, const Vec2& centre, std::int32_t* other) const {
  const double radius = robot_radii_[robot];
  const int bucket = carrying_[robot];
  const Vec2& bucket_centre = centre;  // a carried bucket sits on its robot's centre
  auto wall_hit = [&](const Vec2& c, double r) -> std::int32_t {
    if (c.x() - r < 0.0) return static_cast<std::int32_t>(Wall::kWest);
    if (c.x() + r > params_.map.width) return static_cast<std::int32_t>(Wall::kEast);
    if (c.y() - r < 0.0) return static_cast<std::int32_t>(Wall::kSouth);
    if (c.y() + r > params_.map.height) return static_cast<std::int32_t>(Wall::kNorth);
    return -1;
  };
  std::int32_t wall = wall_hit(centre, radius);
  // A carried bucket sits on its robot's centre, so one no wider than the robot (as in both worlds) lies
  // within the robot's disc and passes wherever it passes (rounding is monotonic): only a wider one is tested.
  if (wall < 0 && bucket >= 0 && bucket_radii_[bucket] > radius) wall = wall_hit(bucket_centre, bucket_radii_[bucket]);
  if (wall >= 0) {
    *other = wall;
    return ObjectKind::kWall;
  }
  // The first overlap found ends the test; lists and cells are visited in a fixed order, so which disc is
  // reported is deterministic. Robots count before buckets, as in the reference.
  std::int32_t hit = -1;
  if (params_.robot_interaction && any_near(
                                       robot,
                                       [&](std::int32_t j) {
                                         if (!discs_overlap(centre, radius, row_of(positions_, j), robot_radii_[j]))
                                           return false;
                                         hit = j;
                                         return true;
                                       },
                                       NeighbourLists::kTouchBand)) {
    *other = hit;
    return ObjectKind::kRobot;
  }
  if (bucket >= 0 && params_.bucket_interaction) {
    const double br = bucket_radii_[bucket];
    auto touches = [&](std::int32_t k) {
      if (!discs_overlap(bucket_centre, br, row_of(bucket_positions_, k), bucket_radii_[k])) return false;
      hit = k;
      return true;
    };
    // Under GoThru a carried bucket rides with its robot through the others, and through their buckets.
    if ((params_.robot_interaction &&
         any_near(robot, [&](std::int32_t j) { return carrying_[j] >= 0 && touches(carrying_[j]); }, NeighbourLists::kTouchBand)) ||
        any_listed_bucket(robot, touches)) {
      *other = hit;
      return ObjectKind::kBucket;
    }
  }
  *other = -1;
  return ObjectKind::kNone;
}

namespace {

// Bit equality: a memo keyed by doubles must tell -0.0 from 0.0, which make targets of different signs.
bool same_bits(double a, double b) {
  std::uint64_t x = 0, y = 0;
  std::memcpy(&x, &a, sizeof x);
  std::memcpy(&y, &b, sizeof y);
  return x == y;
}

}  // namespace

Vec2 Fleet::single_limited_target(int robot) const {
  const double speed = target_speed_[robot];
  const double dx = single_dir_(robot, 0), dy = single_dir_(robot, 1);
  auto memo = single_target_memo_.row(robot);
  if (same_bits(memo[0], speed) && same_bits(memo[1], dx) && same_bits(memo[2], dy)) return Vec2(memo[3], memo[4]);
  const Vec2 limited =
      single_precision::speed_limited(single_precision::target(speed, Vec2(dx, dy)), params_.max_speed);
  memo << speed, dx, dy, limited.x(), limited.y();
  return limited;
}

Vec2 Fleet::limited_target(int robot) const {
  if (single_precision_) return single_limited_target(robot);
  Vec2 target = target_speed_[robot] * row_of(heading_dir_, robot);
  const double target_squared = target.squaredNorm();
  if (target_squared > params_.max_speed * params_.max_speed) target *= params_.max_speed / std::sqrt(target_squared);
  return target;
}

namespace {

// The double-precision velocity step: the target within the speed limit, the change within the acceleration
// limit.
Vec2 accelerated_in_double(const Vec2& velocity, Vec2 target, double dt, double max_speed, double max_accel) {
  // Both limits below are tested on squared norms first, with a margin far above rounding: a square root
  // is taken only near or over a limit, where the exact test decides as before.
  constexpr double kSafelyBelow = 1.0 - 1e-12;
  const double speed_floor = max_speed * kSafelyBelow;
  if (target.squaredNorm() >= speed_floor * speed_floor) {
    const double target_norm = target.norm();
    if (target_norm > max_speed) target *= max_speed / target_norm;
  }
  const Vec2 change = target - velocity;
  const double change_limit = max_accel * dt;
  // A change over the limit by rounding alone reaches the target exactly: braking must end at speed 0
  // exactly, because arrival and pickup test for it.
  const double change_cap = change_limit * (1.0 + 1e-9);
  const double change_floor = change_cap * kSafelyBelow;
  const double change_squared = change.squaredNorm();
  const double change_norm = change_squared >= change_floor * change_floor ? std::sqrt(change_squared) : 0.0;
  if (change_norm > change_cap) return velocity + change * (change_limit / change_norm);
  return target;
}

}  // namespace

// Reference section 4: the velocity follows the target within the limits; an illegal move is rejected.
template <bool kSinglePrecision>
Fleet::Outcome Fleet::integrate(int robot, bool& rejected) {
  // A robot at rest that is told to stay at rest: the common case of waiting robots, and a no-op below.
  if (target_speed_[robot] == 0.0 && velocities_(robot, 0) == 0.0 && velocities_(robot, 1) == 0.0) {
    set_row(velocities_, robot, Vec2::Zero());  // -0.0 becomes +0.0, as the full path does
    return stand(robot, rejected);
  }
  const double dt = step_;
  Vec2 velocity = row_of(velocities_, robot);
  if constexpr (kSinglePrecision) {
    velocity = single_precision::accelerated(velocity, single_limited_target(robot), dt, params_.max_accel);
  } else {
    velocity = accelerated_in_double(velocity, target_speed_[robot] * row_of(heading_dir_, robot), dt,
                                     params_.max_speed, params_.max_accel);
  }
  if (velocity.isZero(0.0)) {
    set_row(velocities_, robot, Vec2::Zero());
    return stand(robot, rejected);
  }
  const Vec2 from = row_of(positions_, robot);
  Vec2 to;
  if constexpr (kSinglePrecision) {
    to = single_precision::moved(from, velocity, dt);
  } else {
    to = from + velocity * dt;
  }
  std::int32_t other = -1;
  const ObjectKind blocker = move_blocker(robot, to, &other);
  if (blocker != ObjectKind::kNone) {
    // The reference set that moment at the robot's last act, at the start of this step (in single precision
    // acceleration_until_ keeps it as it is).
    if constexpr (!kSinglePrecision) {
      interrupted_acceleration_end_[robot] =
          time_ - step_ + std::sqrt(acceleration_gap_squared(robot)) / params_.max_accel;
    }
    return reject_move(robot, blocker, other, rejected);
  }
  revalidate_[static_cast<std::size_t>(robot)] = 0;  // it stands where a move was just validated
  set_row(velocities_, robot, velocity);
  set_row(positions_, robot, to);
  if (params_.quadtree_wait_quirk) robot_tree_.moved(robot, to);
  distance_[robot] += (to - from).norm();
  const int bucket = carrying_[robot];
  if (bucket >= 0) {
    set_row(bucket_positions_, bucket, to);
    if (params_.quadtree_wait_quirk) bucket_tree_.moved(bucket, row_of(bucket_positions_, bucket));
  }
  return Outcome::kContinue;
}

Fleet::Outcome Fleet::reject_move(int robot, ObjectKind blocker, std::int32_t other, bool& rejected) {
  rejected = true;
  set_row(velocities_, robot, Vec2::Zero());
  target_speed_[robot] = 0.0;
  frozen_until_[robot] = time_ + params_.collision_penalty;
  // The reference's minimum pending time, refreshed at every step start while the robot is blocked, is then
  // at most the end of the block: in the past when the robot acts again.
  if (params_.move_rules.stale_horizon_quirk) last_min_until_[robot] = frozen_until_[robot];
  const int cause = blocker == ObjectKind::kRobot ? 0 : blocker == ObjectKind::kBucket ? 1 : 2;
  ++collisions_(robot, cause);
  const Outcome outcome = raise(robot, EventKind::kCollided, blocker, other);
  // Motion is this robot's last act of the step, so a stop here resumes with the next robot.
  if (outcome == Outcome::kStop) suspended_ = -1;
  return outcome;
}

// The reference moves a robot at rest by nothing and validates that too: standing where a bucket was set
// down onto its carried one is a collision at every step, and the robot never acts until the spot is free.
Fleet::Outcome Fleet::stand(int robot, bool& rejected) {
  std::uint8_t& mark = revalidate_[static_cast<std::size_t>(robot)];
  if (!mark) return Outcome::kContinue;
  std::int32_t other = -1;
  const ObjectKind blocker = move_blocker(robot, row_of(positions_, robot), &other);
  if (blocker == ObjectKind::kNone) {
    mark = 0;
    return Outcome::kContinue;
  }
  return reject_move(robot, blocker, other, rejected);
}

template Fleet::Outcome Fleet::integrate<false>(int, bool&);
template Fleet::Outcome Fleet::integrate<true>(int, bool&);

}  // namespace ei
