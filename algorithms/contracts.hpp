#pragma once
// Contracts (after Drake's drake_assert.h): EVO_DEMAND for programmer errors, always armed;
// InvalidInput for anything that came from outside (job files, DDS samples, user flags),
// thrown at the boundary with a message that names the field and the value.

#include <stdexcept>
#include <string>

namespace evo {

/// Thrown when user or network input is invalid; the message says which field and why.
class InvalidInput : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {
[[noreturn]] void demand_failed(const char* condition, const char* file, int line);
}  // namespace detail

}  // namespace evo

/// Aborts with file and line if `condition` is false. For bugs only, never for input.
#define EVO_DEMAND(condition)                                           \
  do {                                                                  \
    if (!(condition)) ::evo::detail::demand_failed(#condition, __FILE__, __LINE__); \
  } while (false)
