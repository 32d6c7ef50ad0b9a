#pragma once
// The message of the InvalidInput an action throws, for tests that check what a user is told.

#include <functional>
#include <string>

#include "algorithms/contracts.hpp"

namespace evo::test_support {

/// What `action` throws as InvalidInput, or "(no InvalidInput)" when it throws nothing.
inline std::string message_of(const std::function<void()>& action) {
  try {
    action();
  } catch (const InvalidInput& error) {
    return error.what();
  }
  return "(no InvalidInput)";
}

}  // namespace evo::test_support
