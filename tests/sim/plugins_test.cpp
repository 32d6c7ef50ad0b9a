// Problem plugins: loading the example plugin, and refusing every plugin that cannot work in
// this evo with a message naming the file (sim/plugins.hpp).
#include "sim/plugins.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <google/protobuf/text_format.h>

#include "algorithms/contracts.hpp"
#include "evo/version.hpp"
#include "sim/problems/builtin.hpp"

namespace evo::sim {
namespace {

using ::testing::HasSubstr;

std::string load_error(const std::string& path, algorithms::ProblemRegistry& registry) {
  try {
    load_plugin(path, registry);
  } catch (const InvalidInput& error) {
    return error.what();
  }
  return "";
}

proto::Genome real_genome(std::initializer_list<double> genes) {
  proto::Genome genome;
  for (const double g : genes) genome.mutable_real()->add_values(g);
  return genome;
}

TEST(Plugins, TheExamplePluginAddsItsProblemWhichEvaluatesRosenbrock) {
  algorithms::ProblemRegistry registry;
  register_builtin_problems(registry);
  const std::size_t builtin = registry.list().size();
  load_plugin(EVO_TEST_ROSENBROCK, registry);
  EXPECT_EQ(registry.list().size(), builtin + 1);
  ASSERT_TRUE(registry.contains("example.rosenbrock"));
  EXPECT_EQ(registry.origin("example.rosenbrock"),
            std::string("librosenbrock.so (rosenbrock, evo ") + EVO_VERSION + ")");
  EXPECT_EQ(registry.origin("bench.rastrigin"), "");

  // Its parameter message comes with the plugin: written as a job file writes it.
  const auto spec = [](const std::string& dimension) {
    proto::ProblemSpec out;
    EXPECT_TRUE(google::protobuf::TextFormat::ParseFromString(
        "name: \"example.rosenbrock\" config { [type.googleapis.com/example.RosenbrockParams] "
        "{ dimension: " + dimension + " } }", &out));
    return out;
  };
  const auto problem = registry.make(spec("3"));
  EXPECT_EQ(problem->schema().lower_size(), 3);
  EXPECT_EQ(problem->evaluate(real_genome({1, 1, 1}), 0).fitness, 0.0);
  // 100 (x1 - x0^2)^2 + (1 - x0)^2 summed: (0,0,0) -> 1 + 1; (2,1,1) -> 100*9 + 1 + 0 + 0.
  EXPECT_EQ(problem->evaluate(real_genome({0, 0, 0}), 0).fitness, 2.0);
  EXPECT_EQ(problem->evaluate(real_genome({2, 1, 1}), 0).fitness, 901.0);
  // Its errors are evo's: a bad genome or parameter is an InvalidInput naming the field.
  EXPECT_THROW(problem->evaluate(real_genome({1, 1}), 0), InvalidInput);
  EXPECT_THAT([&] { registry.make(spec("1")); },
              ::testing::ThrowsMessage<InvalidInput>(
                  HasSubstr("problem.config.dimension: 1 is outside [2, 1000]")));
  // Its defaults are its declaration's, and the help comes from it.
  proto::ProblemSpec plain;
  plain.set_name("example.rosenbrock");
  EXPECT_EQ(registry.make(plain)->schema().lower_size(), 10);
  EXPECT_THAT(registry.help("example.rosenbrock"),
              HasSubstr("config { [type.googleapis.com/example.RosenbrockParams] { ... } }"));
  EXPECT_THAT(registry.help("example.rosenbrock"),
              HasSubstr("dimension (int32, default 10, [2, 1000])"));
  (*plain.mutable_params())["dim"] = 3;
  EXPECT_THAT([&] { registry.make(plain); },
              ::testing::ThrowsMessage<InvalidInput>(HasSubstr(
                  "problem.params[\"dim\"]: problem example.rosenbrock takes typed parameters: "
                  "write them in problem.config { ... }")));
}

TEST(Plugins, ThePendulumPluginSimulatesItsOwnRobotInOde) {
  algorithms::ProblemRegistry registry;
  load_plugin(EVO_TEST_PENDULUM, registry);
  proto::ProblemSpec spec;
  spec.set_name("example.pendulum");
  const auto problem = registry.make(spec);
  // No torque: it swings 0.1 rad about the bottom for 10 s, its mass near -1 (in lengths).
  const auto still = problem->evaluate(real_genome({0, 0, 0, 0}), 0);
  EXPECT_GT(still.fitness, -1.0);
  EXPECT_LT(still.fitness, -0.99);
  EXPECT_LT(still.measures.at("best_height"), -0.99);
  // Pumping (torque along the swing) lifts it over the top; deterministic, bit for bit.
  const auto pumped = problem->evaluate(real_genome({0, 0, 10, 0}), 0);
  EXPECT_GT(pumped.measures.at("best_height"), 0.99);
  EXPECT_GT(pumped.fitness, still.fitness);
  EXPECT_EQ(problem->evaluate(real_genome({0, 0, 10, 0}), 7).fitness, pumped.fitness);
  proto::ProblemSpec weak;
  ASSERT_TRUE(google::protobuf::TextFormat::ParseFromString(
      "name: \"example.pendulum\" config { [type.googleapis.com/example.PendulumParams] "
      "{ max_torque: -1 } }", &weak));
  EXPECT_THAT([&] { registry.make(weak); },
              ::testing::ThrowsMessage<InvalidInput>(
                  HasSubstr("problem.config.max_torque: -1 is outside [0, 100]")));
}

TEST(Plugins, TheSameFileLoadedTwiceAddsItsProblemsOnce) {
  algorithms::ProblemRegistry registry;
  load_plugin(EVO_TEST_ROSENBROCK, registry);
  load_plugin(EVO_TEST_ROSENBROCK, registry);
  EXPECT_EQ(registry.list().size(), 1u);
}

TEST(Plugins, APluginBuiltAgainstAnotherEvoIsRefusedNamingBothVersions) {
  algorithms::ProblemRegistry registry;
  const std::string error = load_error(EVO_TEST_OTHER_VERSION, registry);
  EXPECT_THAT(error, HasSubstr("libtest_plugin_other_version.so (other_version) was built "
                               "against evo 0.0.1 (plugin ABI 999"));
  EXPECT_THAT(error, HasSubstr(std::string("this is evo ") + EVO_VERSION + " (plugin ABI " +
                               std::to_string(EVO_PLUGIN_ABI)));
  EXPECT_THAT(error, HasSubstr("rebuild the plugin against this evo"));
  EXPECT_TRUE(registry.list().empty());
}

TEST(Plugins, ALibraryWithoutTheEntryPointIsNotAnEvoPlugin) {
  algorithms::ProblemRegistry registry;
  EXPECT_THAT(load_error(EVO_TEST_NOT_A_PLUGIN, registry),
              HasSubstr("not an evo plugin (it exports no evo_plugin_info/evo_plugin_register"));
}

TEST(Plugins, AFileThatIsNotALibraryOrDoesNotExistIsRefused) {
  algorithms::ProblemRegistry registry;
  EXPECT_THAT(load_error("/nonexistent/libmine.so", registry),
              HasSubstr("plugin /nonexistent/libmine.so: no such file"));
  const auto text = std::filesystem::temp_directory_path() / "evo_plugins_test_not_elf.so";
  std::ofstream(text) << "not a shared library\n";
  EXPECT_THAT(load_error(text.string(), registry), HasSubstr(": cannot load it: "));
  std::filesystem::remove(text);
}

TEST(Plugins, ARegistrationThatThrowsTakesATakenNameOrAddsNothingIsRefused) {
  const std::string base = EVO_TEST_MISBEHAVING;
  algorithms::ProblemRegistry registry;
  register_builtin_problems(registry);
  const std::size_t builtin = registry.list().size();
  EXPECT_THAT(load_error(base + "1.so", registry),
              HasSubstr("its registration failed: cannot find my robot's model file"));
  EXPECT_THAT(load_error(base + "2.so", registry),
              HasSubstr("problem bench.rastrigin of libtest_plugin_misbehaving2.so "
                        "(test_plugin_misbehaving2, evo "));
  EXPECT_THAT(load_error(base + "2.so", registry), HasSubstr("is already registered (built in)"));
  EXPECT_THAT(load_error(base + "3.so", registry), HasSubstr("it registers no problem"));
  EXPECT_EQ(registry.list().size(), builtin);
}

TEST(Plugins, AProblemThatThrowsSomethingElseFailsEachItemOfABatch) {
  algorithms::ProblemRegistry registry;
  load_plugin(std::string(EVO_TEST_MISBEHAVING) + "4.so", registry);
  proto::ProblemSpec spec;
  spec.set_name("test.throws_int");
  const auto problem = registry.make(spec);
  const proto::Genome genome = real_genome({0.5, 0.5});
  const std::vector<algorithms::BatchItem> items = {{&genome, 1}, {&genome, 2}};
  const auto outcomes = problem->evaluate_batch(items);
  ASSERT_EQ(outcomes.size(), 2u);
  for (const auto& outcome : outcomes) {
    EXPECT_FALSE(outcome.evaluation.has_value());
    EXPECT_EQ(outcome.error, "the problem threw something that is not a std::exception");
  }
}

TEST(Plugins, ThePluginPathNamesFilesAndFoldersOfSharedLibraries) {
  const auto dir = std::filesystem::temp_directory_path() / "evo_plugins_test_path";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "b.so") << "";
  std::ofstream(dir / "a.so") << "";
  std::ofstream(dir / "notes.txt") << "";
  const auto entries = plugin_path_entries(":" + dir.string() + "::" + EVO_TEST_ROSENBROCK);
  ASSERT_EQ(entries.size(), 3u);
  EXPECT_EQ(entries[0], (dir / "a.so").string());
  EXPECT_EQ(entries[1], (dir / "b.so").string());
  EXPECT_EQ(entries[2], EVO_TEST_ROSENBROCK);
  EXPECT_THAT([&] { plugin_path_entries(dir.string() + "/missing.so"); },
              ::testing::ThrowsMessage<InvalidInput>(
                  HasSubstr("missing.so: no such file or folder (EVO_PLUGIN_PATH or --plugin)")));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace evo::sim
