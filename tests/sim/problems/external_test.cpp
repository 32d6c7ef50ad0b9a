// The `external` problem with real child processes: small Python evaluators written into a
// temporary folder by each test. A good evaluator's fitness and measures, pipelining, each
// kind of fault (the affected evaluations fail with a clear error, the next one succeeds on
// a restarted program), the factory's validation, integer genomes, the request format.
#include <gmock/gmock.h>
#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>
#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/harness.hpp"
#include "algorithms/contracts.hpp"
#include "algorithms/problem.hpp"
#include "sim/problems/builtin.hpp"

namespace evo::sim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using algorithms::BatchItem;
using algorithms::BatchOutcome;

constexpr const char* kPython = "/usr/bin/python3";

class ExternalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = evo::testing::make_temp_dir("evo-external");
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  // Writes a Python evaluator; `body` follows the common imports.
  fs::path script(const std::string& name, const std::string& body) const {
    const fs::path path = dir_ / name;
    std::ofstream(path) << "import json, os, sys, time\nfrom evo_evaluator import serve\n" << body;
    return path;
  }

  // A ProblemSpec for `python3 SCRIPT` with a 2-gene real genome in [-5, 5] and `extra`
  // fields of problem.external.
  static proto::ProblemSpec spec_for(const fs::path& path, const std::string& extra = "",
                                     const std::string& genome = "dimension: 2 lower: -5 upper: 5") {
    return parse("name: \"external\" external { command: \"" + std::string(kPython) +
                 "\" command: \"" + path.string() + "\" genome { " + genome + " } " + extra + " }");
  }
  static proto::ProblemSpec parse(const std::string& text) {
    proto::ProblemSpec spec;
    EXPECT_TRUE(google::protobuf::TextFormat::ParseFromString(text, &spec)) << text;
    return spec;
  }
  static std::unique_ptr<const algorithms::Problem> make(const proto::ProblemSpec& spec) {
    return builtin_problems().make(spec);
  }
  static proto::Genome real(std::vector<double> genes) {
    proto::Genome g;
    for (const double x : genes) g.mutable_real()->add_values(x);
    return g;
  }
  // Evaluates one genome per item through evaluate_batch.
  static std::vector<BatchOutcome> batch(const algorithms::Problem& problem,
                                         const std::vector<proto::Genome>& genomes) {
    std::vector<BatchItem> items;
    for (std::size_t i = 0; i < genomes.size(); ++i) items.push_back({&genomes[i], 100 + i});
    return problem.evaluate_batch(items);
  }
  static BatchOutcome one(const algorithms::Problem& problem, const proto::Genome& genome) {
    auto outcomes = batch(problem, {genome});
    EXPECT_EQ(outcomes.size(), 1u);
    return outcomes.empty() ? BatchOutcome{} : outcomes[0];
  }

  fs::path dir_;
};

// fitness = the first gene; pid measure tells restarts apart.
constexpr const char* kEcho =
    "def f(g, seed):\n"
    "    return g[0], {'pid': os.getpid(), 'seed': seed}\n"
    "serve(f)\n";

TEST_F(ExternalTest, AGoodEvaluatorGivesTheFitnessAndMeasures) {
  const auto problem = make(spec_for(script("sphere.py",
      "def f(g, seed):\n"
      "    print('user output goes to stderr')\n"
      "    return sum(x * x for x in g), {'norm': sum(x * x for x in g) ** 0.5, 'seed': seed}\n"
      "serve(f)\n")));
  EXPECT_EQ(problem->name(), "external");
  EXPECT_EQ(problem->preferred_batch(), 64u);
  EXPECT_FALSE(problem->seed_independent());
  const auto schema = problem->schema();
  EXPECT_EQ(schema.kind(), proto::GenomeSchema::REAL_VECTOR);
  ASSERT_EQ(schema.lower_size(), 2);
  EXPECT_EQ(schema.lower(1), -5);
  EXPECT_EQ(schema.upper(0), 5);
  const auto evaluation = problem->evaluate(real({3.0, 4.0}), 77);
  EXPECT_DOUBLE_EQ(evaluation.fitness, 25.0);
  EXPECT_DOUBLE_EQ(evaluation.measures.at("norm"), 5.0);
  EXPECT_DOUBLE_EQ(evaluation.measures.at("seed"), 77.0);
  const auto outcome = one(*problem, real({0.5, -1.25}));
  ASSERT_TRUE(outcome.evaluation) << outcome.error;
  EXPECT_DOUBLE_EQ(outcome.evaluation->fitness, 0.25 + 1.5625);
  EXPECT_GE(outcome.seconds, 0.0);
  EXPECT_LT(outcome.seconds, 5.0);
  // A genome that does not fit the schema fails alone, without reaching the program.
  EXPECT_THROW(problem->evaluate(real({1.0}), 1), InvalidInput);
  const auto mixed = batch(*problem, {real({1.0}), real({1.0, 1.0})});
  EXPECT_FALSE(mixed[0].evaluation);
  EXPECT_THAT(mixed[0].error, HasSubstr("genome.real.values"));
  ASSERT_TRUE(mixed[1].evaluation) << mixed[1].error;
  EXPECT_DOUBLE_EQ(mixed[1].evaluation->fitness, 2.0);
}

TEST_F(ExternalTest, SixtyFourRequestsArePipelinedAndAnsweredInOrder) {
  // This evaluator reads all 64 requests before it answers any: only a pipelining caller
  // that writes them all first gets answers.
  const auto problem = make(spec_for(script("burst.py",
      "requests = [json.loads(sys.stdin.readline()) for _ in range(64)]\n"
      "for r in requests:\n"
      "    print(json.dumps({'id': r['id'], 'fitness': r['genome'][0] * 2}), flush=False)\n"
      "sys.stdout.flush()\n"
      "for line in sys.stdin:\n"
      "    r = json.loads(line)\n"
      "    print(json.dumps({'id': r['id'], 'fitness': r['genome'][0] * 2}), flush=True)\n"),
      "timeout_seconds: 10"));
  std::vector<proto::Genome> genomes;
  for (int i = 0; i < 64; ++i) genomes.push_back(real({i * 0.0625, 0.0}));
  const auto outcomes = batch(*problem, genomes);
  ASSERT_EQ(outcomes.size(), 64u);
  for (int i = 0; i < 64; ++i) {
    ASSERT_TRUE(outcomes[i].evaluation) << i << ": " << outcomes[i].error;
    EXPECT_DOUBLE_EQ(outcomes[i].evaluation->fitness, i * 0.125);
  }
}

TEST_F(ExternalTest, AProgramThatExitsAtStartFailsEveryEvaluationNamingTheCommand) {
  const auto path = script("exit.py", "sys.exit(1)\n");
  const auto problem = make(spec_for(path));
  const auto started = std::chrono::steady_clock::now();
  for (int round = 0; round < 3; ++round) {
    const auto outcomes = batch(*problem, {real({1, 1}), real({2, 2})});
    ASSERT_EQ(outcomes.size(), 2u);
    EXPECT_FALSE(outcomes[0].evaluation);
    EXPECT_THAT(outcomes[0].error,
                HasSubstr("external evaluator '" + std::string(kPython) + " " + path.string() +
                          "' exited with status 1 before answering request"));
    EXPECT_FALSE(outcomes[1].evaluation);
    EXPECT_THAT(outcomes[1].error, HasSubstr("not answered"));
  }
  // The respawns are spaced out (no busy loop), but not by much.
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  EXPECT_GE(seconds, 0.19);
  EXPECT_LT(seconds, 5.0);
  try {
    problem->evaluate(real({1, 1}), 1);
    ADD_FAILURE() << "evaluate() did not throw";
  } catch (const std::runtime_error& error) {
    EXPECT_THAT(error.what(), HasSubstr("exited with status 1"));
  }
}

TEST_F(ExternalTest, AProgramThatCrashesEveryThirdCallIsRestarted) {
  const auto problem = make(spec_for(script("crash.py",
      "calls = 0\n"
      "def f(g, seed):\n"
      "    global calls\n"
      "    calls += 1\n"
      "    if calls == 3:\n"
      "        os._exit(3)\n"
      "    return g[0], {'pid': os.getpid()}\n"
      "serve(f)\n")));
  std::vector<double> pids;
  for (int call = 1; call <= 7; ++call) {
    const auto outcome = one(*problem, real({static_cast<double>(call), 0}));
    if (call % 3 == 0) {
      EXPECT_FALSE(outcome.evaluation) << call;
      EXPECT_THAT(outcome.error, HasSubstr("exited with status 3 before answering request"));
    } else {
      ASSERT_TRUE(outcome.evaluation) << call << ": " << outcome.error;
      EXPECT_EQ(outcome.evaluation->fitness, call);
      pids.push_back(outcome.evaluation->measures.at("pid"));
    }
  }
  ASSERT_EQ(pids.size(), 5u);
  EXPECT_EQ(pids[0], pids[1]);
  EXPECT_NE(pids[1], pids[2]);  // a new process after the crash
  EXPECT_EQ(pids[2], pids[3]);
  EXPECT_NE(pids[3], pids[4]);
}

TEST_F(ExternalTest, AProgramThatHangsIsKilledAfterTheTimeout) {
  const auto problem = make(spec_for(script("hang.py",
      "def f(g, seed):\n"
      "    if g[0] > 0:\n"
      "        time.sleep(100)\n"
      "    return g[0], {'pid': os.getpid()}\n"
      "serve(f)\n"),
      "timeout_seconds: 0.5"));
  const auto first = one(*problem, real({-1, 0}));
  ASSERT_TRUE(first.evaluation) << first.error;
  const auto started = std::chrono::steady_clock::now();
  const auto outcomes = batch(*problem, {real({-2, 0}), real({1, 0}), real({-3, 0})});
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  EXPECT_GE(seconds, 0.45);
  EXPECT_LT(seconds, 3.0);
  ASSERT_TRUE(outcomes[0].evaluation) << outcomes[0].error;
  EXPECT_FALSE(outcomes[1].evaluation);
  EXPECT_THAT(outcomes[1].error, HasSubstr("did not answer request"));
  EXPECT_THAT(outcomes[1].error, HasSubstr("within 0.5 s"));
  EXPECT_FALSE(outcomes[2].evaluation);
  const auto after = one(*problem, real({-4, 0}));
  ASSERT_TRUE(after.evaluation) << after.error;
  EXPECT_EQ(after.evaluation->fitness, -4);
  EXPECT_NE(after.evaluation->measures.at("pid"), first.evaluation->measures.at("pid"));
}

// Evaluators that answer a positive first gene with a bad line and others properly.
struct BadReply {
  const char* name;
  const char* line;    // Python expression of the line written for a positive gene
  const char* expect;  // in the error
  const char* extra;   // problem.external fields
};

void PrintTo(const BadReply& bad, std::ostream* out) { *out << bad.name; }

class ExternalBadReplyTest : public ExternalTest,
                             public ::testing::WithParamInterface<BadReply> {};

TEST_P(ExternalBadReplyTest, FailsTheEvaluationAndTheNextSucceedsOnARestartedProgram) {
  const BadReply& bad = GetParam();
  const auto problem = make(spec_for(script(std::string(bad.name) + ".py",
      std::string("out = sys.stdout\n"
                  "for line in sys.stdin:\n"
                  "    r = json.loads(line)\n"
                  "    i, g = r['id'], r['genome']\n"
                  "    if g[0] > 0:\n"
                  "        out.write(") + bad.line + " + '\\n')\n"
                  "    else:\n"
                  "        out.write(json.dumps({'id': i, 'fitness': g[0], 'measures': {'pid': os.getpid()}}) + '\\n')\n"
                  "    out.flush()\n"),
      bad.extra));
  const auto before = one(*problem, real({-1, 0}));
  ASSERT_TRUE(before.evaluation) << before.error;
  const auto failed = one(*problem, real({1, 0}));
  EXPECT_FALSE(failed.evaluation);
  EXPECT_THAT(failed.error, HasSubstr("external evaluator '"));
  EXPECT_THAT(failed.error, HasSubstr(bad.expect));
  const auto after = one(*problem, real({-2, 0}));
  ASSERT_TRUE(after.evaluation) << after.error;
  EXPECT_EQ(after.evaluation->fitness, -2);
  EXPECT_NE(after.evaluation->measures.at("pid"), before.evaluation->measures.at("pid"));
}

INSTANTIATE_TEST_SUITE_P(
    Faults, ExternalBadReplyTest,
    ::testing::Values(
        BadReply{"garbage", "'hello, this is not json'", "that is not JSON: 'hello", ""},
        BadReply{"wrong_id", "json.dumps({'id': i + 1, 'fitness': 1.0})", "with id", ""},
        BadReply{"no_fitness", "json.dumps({'id': i, 'measures': {}})", "without \"fitness\"", ""},
        BadReply{"text_fitness", "json.dumps({'id': i, 'fitness': 'high'})",
                 "non-numeric fitness", ""},
        BadReply{"not_object", "json.dumps([i, 1.0])", "not an object", ""},
        BadReply{"huge_line", "json.dumps({'id': i, 'fitness': 1.0, 'pad': 'x' * (2 << 20)})",
                 "max_line_bytes", "max_line_bytes: 1048576"}),
    [](const ::testing::TestParamInfo<BadReply>& param) { return std::string(param.param.name); });

TEST_F(ExternalTest, AnErrorReplyFailsOnlyItsEvaluationAndKeepsTheProgram) {
  const auto problem = make(spec_for(script("errors.py",
      "def f(g, seed):\n"
      "    if g[0] > 0:\n"
      "        raise ValueError('positive genes are not allowed')\n"
      "    return g[0], {'pid': os.getpid()}\n"
      "serve(f)\n")));
  const auto outcomes = batch(*problem, {real({-1, 0}), real({1, 0}), real({-2, 0})});
  ASSERT_TRUE(outcomes[0].evaluation) << outcomes[0].error;
  EXPECT_FALSE(outcomes[1].evaluation);
  EXPECT_THAT(outcomes[1].error, HasSubstr("ValueError: positive genes are not allowed"));
  ASSERT_TRUE(outcomes[2].evaluation) << outcomes[2].error;
  EXPECT_EQ(outcomes[0].evaluation->measures.at("pid"), outcomes[2].evaluation->measures.at("pid"));
}

TEST_F(ExternalTest, NonFiniteFitnessIsAValidEvaluation) {
  const auto problem = make(spec_for(script("nonfinite.py",
      "def f(g, seed):\n"
      "    return [float('nan'), float('inf'), -float('inf')][int(g[0])], {'m': float('inf')}\n"
      "serve(f)\n")));
  const auto outcomes = batch(*problem, {real({0, 0}), real({1, 0}), real({2, 0})});
  for (const auto& o : outcomes) ASSERT_TRUE(o.evaluation) << o.error;
  EXPECT_TRUE(std::isnan(outcomes[0].evaluation->fitness));
  EXPECT_EQ(outcomes[1].evaluation->fitness, std::numeric_limits<double>::infinity());
  EXPECT_EQ(outcomes[2].evaluation->fitness, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(outcomes[2].evaluation->measures.at("m"), std::numeric_limits<double>::infinity());
}

TEST_F(ExternalTest, AProgramThatCannotBeStartedFailsEachEvaluationNamingTheCommand) {
  const fs::path program = dir_ / "gone.sh";
  std::ofstream(program) << "#!/bin/sh\nexit 0\n";
  fs::permissions(program, fs::perms::owner_all);
  const auto problem = make(parse("name: \"external\" external { command: \"" + program.string() +
                                  "\" genome { dimension: 1 lower: 0 upper: 1 } }"));
  fs::remove(program);  // after the factory's check
  const auto outcome = one(*problem, real({0.5}));
  EXPECT_FALSE(outcome.evaluation);
  EXPECT_THAT(outcome.error, HasSubstr("external evaluator '" + program.string() +
                                       "' cannot be started"));
  EXPECT_THAT(outcome.error, HasSubstr("No such file or directory"));
}

TEST_F(ExternalTest, TheProgramStartsAtTheFirstEvaluationInItsFolderWithItsEnvironment) {
  const fs::path work = dir_ / "work";
  fs::create_directory(work);
  const auto path = script("env.py",
      "open('started', 'w').close()\n"
      "def f(g, seed):\n"
      "    ok = os.getcwd() == sys.argv[1] and os.environ.get('EVO_TEST_VAR') == 'forty two'\n"
      "    return 1.0 if ok else 0.0\n"
      "serve(f)\n");
  const auto problem = make(parse(
      "name: \"external\" external { command: \"" + std::string(kPython) + "\" command: \"" +
      path.string() + "\" command: \"" + work.string() + "\" working_directory: \"" +
      work.string() + "\" environment { key: \"EVO_TEST_VAR\" value: \"forty two\" } "
      "genome { dimension: 1 lower: 0 upper: 1 } seed_independent: true max_in_flight: 3 }"));
  EXPECT_TRUE(problem->seed_independent());
  EXPECT_EQ(problem->preferred_batch(), 3u);
  (void)problem->schema();
  EXPECT_FALSE(fs::exists(work / "started"));  // lazily started
  const auto outcome = one(*problem, real({0.5}));
  ASSERT_TRUE(outcome.evaluation) << outcome.error;
  EXPECT_EQ(outcome.evaluation->fitness, 1.0);
  EXPECT_TRUE(fs::exists(work / "started"));
}

TEST_F(ExternalTest, RequestsCarryRealGenesRoundTripAndIntegerGenesAsIntegers) {
  const auto path = script("record.py",
      "log = open(sys.argv[1], 'a')\n"
      "for line in sys.stdin:\n"
      "    log.write(line); log.flush()\n"
      "    r = json.loads(line)\n"
      "    ints = all(isinstance(x, int) for x in r['genome'])\n"
      "    print(json.dumps({'id': r['id'], 'fitness': sum(r['genome']), 'measures': {'ints': 1 if ints else 0}}), flush=True)\n");
  const fs::path log = dir_ / "requests.log";
  {
    const auto problem = make(parse(
        "name: \"external\" external { command: \"" + std::string(kPython) + "\" command: \"" +
        path.string() + "\" command: \"" + log.string() +
        "\" genome { dimension: 3 lower: -5 upper: 5 } }"));
    const auto outcome = one(*problem, real({1.0, -2.5, 0.1}));
    ASSERT_TRUE(outcome.evaluation) << outcome.error;
    EXPECT_EQ(outcome.evaluation->measures.at("ints"), 0.0);
  }
  std::ifstream in(log);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "{\"id\":1,\"genome\":[1.0,-2.5,0.1],\"seed\":100}");

  const auto problem = make(parse(
      "name: \"external\" external { command: \"" + std::string(kPython) + "\" command: \"" +
      path.string() + "\" command: \"" + log.string() +
      "\" genome { kind: INTEGER dimension: 3 lower: [-3, 0, 1] upper: 7 } }"));
  const auto schema = problem->schema();
  EXPECT_EQ(schema.kind(), proto::GenomeSchema::INT_VECTOR);
  ASSERT_EQ(schema.lower_size(), 3);
  EXPECT_EQ(schema.lower(0), -3);
  EXPECT_EQ(schema.lower(2), 1);
  EXPECT_EQ(schema.upper(1), 7);
  proto::Genome genome;
  for (const long v : {-3L, 4L, 7L}) genome.mutable_integer()->add_values(v);
  const auto outcome = one(*problem, genome);
  ASSERT_TRUE(outcome.evaluation) << outcome.error;
  EXPECT_EQ(outcome.evaluation->fitness, 8.0);
  EXPECT_EQ(outcome.evaluation->measures.at("ints"), 1.0);
  EXPECT_THROW(problem->evaluate(real({1, 2, 3}), 0), InvalidInput);
}

TEST_F(ExternalTest, StderrIsForwardedToTheLogAndRateLimited) {
  auto sink = std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(200);
  auto logger = std::make_shared<spdlog::logger>("external-test", sink);
  const auto previous = spdlog::default_logger();
  spdlog::set_default_logger(logger);
  {
    const auto problem = make(spec_for(script("noisy.py",
        "def f(g, seed):\n"
        "    for k in range(50):\n"
        "        print('noise', k, file=sys.stderr)\n"
        "    return 1.0\n"
        "serve(f)\n")));
    const auto outcome = one(*problem, real({0, 0}));
    ASSERT_TRUE(outcome.evaluation) << outcome.error;
  }  // the destructor kills the program and says what it suppressed
  spdlog::set_default_logger(previous);
  std::string all;
  for (const auto& line : sink->last_formatted()) all += line;
  EXPECT_THAT(all, HasSubstr("external ("));
  EXPECT_THAT(all, HasSubstr("noise 0"));
  EXPECT_THAT(all, HasSubstr("noise 19"));
  EXPECT_THAT(all, ::testing::Not(HasSubstr("noise 20\n")));
  EXPECT_THAT(all, HasSubstr("30 lines of evaluator stderr suppressed"));
}

TEST_F(ExternalTest, TheFactoryNamesTheBadField) {
  const std::string py = "command: \"" + std::string(kPython) + "\" ";
  const std::string g = "genome { dimension: 2 lower: 0 upper: 1 } ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {g, "problem.external.command: missing"},
      {"command: \"\" " + g, "problem.external.command[0]: empty"},
      {"command: \"no-such-evaluator-program\" " + g,
       "problem.external.command[0]: 'no-such-evaluator-program' is not found on PATH"},
      {"command: \"./nothing.sh\" " + g, "problem.external.command[0]: './nothing.sh' is not an executable file"},
      {"command: \"a\" command: \"b\" shell: true " + g, "problem.external.shell: "},
      {py + "working_directory: \"/no/such/folder\" " + g, "problem.external.working_directory: "},
      {py, "problem.external.genome.dimension: 0 is outside [1, 1000000]"},
      {py + "genome { dimension: 2000000 lower: 0 upper: 1 }", "problem.external.genome.dimension"},
      {py + "genome { dimension: 3 lower: [0, 0] upper: 1 }", "problem.external.genome.lower: give 1 value or 3"},
      {py + "genome { dimension: 2 lower: 0 }", "problem.external.genome.upper: give 1 value or 2"},
      {py + "genome { dimension: 2 lower: 1 upper: [2, 1] }", "problem.external.genome.upper[1]: 1 is not above lower 1"},
      {py + "genome { dimension: 1 lower: -inf upper: 1 }", "problem.external.genome.lower[0]: -inf is not finite"},
      {py + "genome { kind: INTEGER dimension: 1 lower: 0.5 upper: 3 }",
       "problem.external.genome.lower[0]: 0.5 is not a whole number"},
      {py + g + "timeout_seconds: 0", "problem.external.timeout_seconds: 0 is outside (0, 86400]"},
      {py + g + "timeout_seconds: 1e6", "problem.external.timeout_seconds"},
      {py + g + "max_in_flight: 0", "problem.external.max_in_flight: 0 is outside [1, 4096]"},
      {py + g + "max_in_flight: 5000", "problem.external.max_in_flight"},
      {py + g + "max_line_bytes: 10", "problem.external.max_line_bytes: 10 is outside [64, 1073741824]"},
  };
  for (const auto& [fields, expected] : cases) {
    const auto spec = parse("name: \"external\" external { " + fields + " }");
    try {
      make(spec);
      ADD_FAILURE() << "accepted: " << fields;
    } catch (const InvalidInput& error) {
      EXPECT_THAT(error.what(), HasSubstr(expected)) << fields;
    }
  }
  auto with_params = spec_for(dir_ / "x.py");
  (*with_params.mutable_params())["dim"] = 3;
  EXPECT_THROW(make(with_params), InvalidInput);
  auto with_options = spec_for(dir_ / "x.py");
  (*with_options.mutable_options())["mode"] = "fast";
  EXPECT_THROW(make(with_options), InvalidInput);
  // A shell command is one string; /bin/sh runs it.
  const auto shell = make(parse("name: \"external\" external { command: \"" + std::string(kPython) +
                                " " + script("s.py", kEcho).string() + "\" shell: true " + g + "}"));
  const auto outcome = one(*shell, real({0.75, 0}));
  ASSERT_TRUE(outcome.evaluation) << outcome.error;
  EXPECT_EQ(outcome.evaluation->fitness, 0.75);
}

TEST_F(ExternalTest, TheHelpTextCoversTheJobFileFields) {
  const std::string help = builtin_problems().help("external");
  for (const char* field : {"command", "shell", "working_directory", "environment", "genome.kind",
                            "genome.dimension", "timeout_seconds", "max_in_flight",
                            "max_line_bytes", "seed_independent", "\"id\"", "Example"}) {
    EXPECT_THAT(help, HasSubstr(field));
  }
}

}  // namespace
}  // namespace evo::sim
