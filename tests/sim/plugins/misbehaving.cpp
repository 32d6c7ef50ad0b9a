// Misbehaving plugins, one per EVO_TEST_MODE. Refused at loading, with a message, never a
// crash: 1 throws, 2 takes the name of a built-in problem, 3 registers nothing. Loaded, and
// failing every evaluation without taking the worker down: 4 registers test.throws_int,
// whose evaluate() throws an int (not a std::exception).
#include <evo/plugin.hpp>

#if EVO_TEST_MODE == 4
class ThrowsInt final : public evo::Problem {
 public:
  std::string name() const override { return "test.throws_int"; }
  evo::GenomeSchema schema() const override { return evo::real_schema(2, -1.0, 1.0); }
  evo::Evaluation evaluate(const evo::Genome&, std::uint64_t) const override { throw 42; }
};
#endif

EVO_PROBLEM_PLUGIN(registry) {
#if EVO_TEST_MODE == 1
  (void)registry;
  throw evo::InvalidInput("cannot find my robot's model file");
#elif EVO_TEST_MODE == 2
  registry.add("bench.rastrigin", "a second rastrigin", [](const evo::ProblemSpec&) {
    return std::unique_ptr<const evo::Problem>();
  });
#elif EVO_TEST_MODE == 4
  registry.add("test.throws_int", "every evaluation throws an int",
               [](const evo::ProblemSpec&) -> std::unique_ptr<const evo::Problem> {
                 return std::make_unique<ThrowsInt>();
               });
#else
  (void)registry;
#endif
}
