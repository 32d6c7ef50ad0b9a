// Plugins that fail at registration, one per EVO_TEST_MODE: 1 throws, 2 takes the name of a
// built-in problem, 3 registers nothing. Each must be refused with a message, never a crash.
#include <evo/plugin.hpp>

EVO_PROBLEM_PLUGIN(registry) {
#if EVO_TEST_MODE == 1
  (void)registry;
  throw evo::InvalidInput("cannot find my robot's model file");
#elif EVO_TEST_MODE == 2
  registry.add("bench.rastrigin", "a second rastrigin", [](const evo::ProblemSpec&) {
    return std::unique_ptr<const evo::Problem>();
  });
#else
  (void)registry;
#endif
}
