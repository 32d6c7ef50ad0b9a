#include "algorithms/contracts.hpp"

#include <cstdio>
#include <cstdlib>

namespace evo::detail {

// Deliberately not spdlog: this must work before logging is set up and cannot fail.
void demand_failed(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "evo: internal error: EVO_DEMAND(%s) failed at %s:%d\n", condition, file,
               line);
  std::abort();
}

}  // namespace evo::detail
