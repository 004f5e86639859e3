// The kernel's one precondition check: a failed check throws std::invalid_argument with the message, which the
// bindings turn into a Python ValueError.
#pragma once

#include <stdexcept>
#include <string>

namespace ei {

/// @brief Throws std::invalid_argument(message) unless ok.
/// A literal message builds nothing unless the check fails: these checks sit on per-conflict paths, where a
/// std::string per call would be a heap allocation.
inline void require(bool ok, const char* message) {
  if (!ok) throw std::invalid_argument(message);
}

/// @brief Throws std::invalid_argument(message) unless ok; for messages that name a value.
inline void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}

}  // namespace ei
