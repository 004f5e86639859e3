// The fleet's events: what it logs, and what stops its stepper for the caller.
#pragma once

#include "geometry.hpp"

#include <cstdint>

namespace ei {

/// Event kinds; the numeric values are part of the Python API.
enum class EventKind : std::int8_t {
  kArrived = 0,        ///< a move_to reached its goal, or a route_to its destination, at rest (now idle)
  kCommandDone = 1,    ///< a drive or hold task command ran its duration out (the task command is now idle)
  kConflict = 2,       ///< a move_to's forward-cone test found an obstacle closer than the look-ahead
  kBlocked = 3,        ///< a move_to stood still for longer than the stuck time (reference section 7 step 4)
  kManoeuvreDone = 4,  ///< a manoeuvre ended and the task command resumed (end of an active interval)
  kCollided = 5,       ///< a move was rejected; other_kind says by what
};
constexpr int kEventKinds = 6;

struct Event {
  double time;           ///< seconds; the end of the step in which it happened (when its robot acted)
  std::int32_t robot;
  EventKind kind;
  ObjectKind other_kind;  ///< for conflicts and collisions: what the robot met
  std::int32_t other;     ///< its index (robot, bucket or Wall value), or -1
  std::int16_t action = -1;  ///< for conflicts the kernel learner decided: the action it chose; else -1
};

}  // namespace ei
