// A reflex: a manoeuvre the kernel installs by itself when a conflict or blocked event happens, without asking
// Python. Fixed coordination methods use reflexes so that a run without learning never leaves the kernel on
// conflicts, and a method's default answer in Python is its reflex applied now (Fleet::apply_reflex_now).
#pragma once

#include "require.hpp"

#include <cmath>
#include <cstdint>
#include <string>

namespace ei {

/// The numeric values are part of the Python API (REFLEX_*).
enum class ReflexKind : std::int8_t {
  kAsk = 0,           ///< no reflex: the event stops the stepper and the caller decides
  kEvade = 1,         ///< reference evade with commitment `duration`
  kDriveRelative = 2, ///< drive at `speed` along heading + `angle` (+ uniform noise in +-`spread`) for `duration`
  kDriveAbsolute = 3, ///< drive at `speed` along absolute heading `angle` for `duration`
  kDriveBestEvade = 4,///< drive at `speed` along the best-evade heading for `duration`
  kHold = 5,          ///< stand still for `duration`
  kProceed = 6,       ///< keep doing the task, conflict test suppressed (stuck rule kept), for `duration`
  /// Random aggression (Vaughan et al.): against a robot, draw this robot's aggression afresh (the other's
  /// is its latest draw, drawn now if it has none); the more aggressive proceeds for `duration`, ties to
  /// the lower index; the other, and any robot facing a bucket, a wall or the stuck rule, backs away along
  /// heading + pi at `speed` for `duration`.
  kAggression = 7,
};
constexpr int kReflexKinds = 8;

struct Reflex {
  ReflexKind kind = ReflexKind::kAsk;
  double duration = 0.0;  ///< seconds
  double speed = 0.0;     ///< map units per second
  double angle = 0.0;     ///< radians
  double spread = 0.0;    ///< radians
};

/// @brief The names of the Python constants, indexed by kind (REFLEX_ASK .. REFLEX_AGGRESSION).
inline const char* reflex_kind_name(ReflexKind kind) {
  static const char* const names[kReflexKinds] = {
      "REFLEX_ASK",   "REFLEX_EVADE", "REFLEX_DRIVE_RELATIVE", "REFLEX_DRIVE_ABSOLUTE", "REFLEX_DRIVE_BEST_EVADE",
      "REFLEX_HOLD", "REFLEX_PROCEED", "REFLEX_AGGRESSION"};
  return names[static_cast<int>(kind)];
}

/// @brief The kind numbered `value`; throws std::invalid_argument naming the allowed values otherwise.
inline ReflexKind reflex_kind(int value) {
  if (value < 0 || value >= kReflexKinds) {
    std::string allowed;
    for (int k = 0; k < kReflexKinds; ++k) {
      allowed += (k ? ", " : "") + std::string(reflex_kind_name(static_cast<ReflexKind>(k))) + " (" +
                 std::to_string(k) + ")";
    }
    throw std::invalid_argument("reflex kind must be one of " + allowed + ", got " + std::to_string(value));
  }
  return static_cast<ReflexKind>(value);
}

/// @brief One check for every way a reflex reaches the kernel (built in Python, installed, applied now).
inline void validate_reflex(const Reflex& reflex) {
  require(std::isfinite(reflex.duration) && reflex.duration >= 0.0, "reflex duration must be finite and >= 0");
  require(std::isfinite(reflex.speed) && reflex.speed >= 0.0, "reflex speed must be finite and >= 0");
  require(std::isfinite(reflex.angle), "reflex angle must be finite");
  require(std::isfinite(reflex.spread) && reflex.spread >= 0.0, "reflex spread must be finite and >= 0");
}

}  // namespace ei
