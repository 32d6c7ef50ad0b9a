// summary.json (run_summary.hpp): its keys, their JSON types, and what its text readers see
// (the report's summary_fields, the tests' json_number, "key": value substrings).
#include "coordinator/run_summary.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "coordinator/report.hpp"
#include "tests/support/harness.hpp"

namespace evo::coordinator {
namespace {

using ::testing::ElementsAreArray;
using ::testing::HasSubstr;
using ::testing::Not;

// The top-level keys whose values are not objects or arrays, in file order.
const std::vector<std::string> kFlatKeys = {"job",
                                            "problem",
                                            "state",
                                            "stop_reason",
                                            "evaluations",
                                            "budget",
                                            "best",
                                            "best_deme",
                                            "wall_seconds",
                                            "migrations",
                                            "reissued",
                                            "duplicates_dropped",
                                            "late_results",
                                            "rejected_garbage",
                                            "rejected_foreign",
                                            "rejected_stale",
                                            "rejected_bad_worker",
                                            "invalid_fitness",
                                            "failed_attempts",
                                            "failed_evaluations",
                                            "minimize",
                                            "reused",
                                            "resumes",
                                            "resumed_from",
                                            "redone",
                                            "redone_total",
                                            "shard",
                                            "shards",
                                            "migrant_batches_sent",
                                            "migrant_batches_received",
                                            "migrant_batches_duplicate",
                                            "migrant_batches_lost",
                                            "migrant_batches_rejected",
                                            "remote_migrants_in"};

// A summary with every field set, as a coordinator sets them.
proto::RunSummary full_summary(double value) {
  proto::RunSummary summary;
  summary.set_job("job-a");
  summary.set_problem("bench.sphere");
  summary.set_state(proto::JobStatus::DONE);
  summary.set_stop_reason("budget");
  summary.set_evaluations(value);
  summary.set_budget(value);
  set_number_or_null(summary.mutable_best(), value);
  summary.set_best_deme(-1);
  summary.set_wall_seconds(value);
  summary.set_migrations(value);
  summary.set_reissued(value);
  summary.set_duplicates_dropped(value);
  summary.set_late_results(value);
  summary.set_rejected_garbage(value);
  summary.set_rejected_foreign(value);
  summary.set_rejected_stale(value);
  summary.set_rejected_bad_worker(value);
  summary.set_invalid_fitness(value);
  summary.set_failed_attempts(value);
  summary.set_failed_evaluations(value);
  summary.set_minimize(false);
  summary.set_reused(value);
  summary.set_resumes(0);
  summary.set_resumed_from(value);
  summary.set_redone(value);
  summary.set_redone_total(value);
  summary.set_shard(0);
  summary.set_shards(1);
  summary.set_migrant_batches_sent(value);
  summary.set_migrant_batches_received(value);
  summary.set_migrant_batches_duplicate(value);
  summary.set_migrant_batches_lost(value);
  summary.set_migrant_batches_rejected(value);
  summary.set_remote_migrants_in(value);
  summary.mutable_applied_by_worker();
  proto::DemeStats deme;
  deme.set_deme(0);
  deme.set_evaluations(7);
  deme.set_best(-2.5);
  deme.set_mean(-3.5);
  add_deme(summary, deme);
  return summary;
}

std::vector<std::string> keys_of(const std::string& json) {
  std::vector<std::string> keys;
  for (const auto& [key, value] : summary_fields(json)) keys.push_back(key);
  return keys;
}

TEST(SummaryJson, HasEveryKeyInOrderWithZerosPrinted) {
  const std::string json = summary_json(full_summary(0.0));
  EXPECT_THAT(keys_of(json), ElementsAreArray(kFlatKeys));
  EXPECT_THAT(json, HasSubstr("\"evaluations\": 0,"));
  EXPECT_THAT(json, HasSubstr("\"resumes\": 0,"));
  EXPECT_THAT(json, HasSubstr("\"minimize\": false,"));
  EXPECT_THAT(json, HasSubstr("\"applied_by_worker\": {}"));
  EXPECT_THAT(json, HasSubstr("\"demes\": ["));
  EXPECT_LT(json.find("\"applied_by_worker\""), json.find("\"demes\""));
  EXPECT_EQ(json.front(), '{');
  EXPECT_EQ(json.substr(json.size() - 2), "}\n");
}

TEST(SummaryJson, CountsAreNumbersNotStrings) {
  // Past 2^32, where an int64 field would be printed as a quoted string.
  const std::string json = summary_json(full_summary(5000000000.0));
  EXPECT_THAT(json, HasSubstr("\"evaluations\": 5000000000,"));
  EXPECT_THAT(json, HasSubstr("\"redone_total\": 5000000000,"));
  EXPECT_THAT(json, Not(HasSubstr("\"5000000000\"")));
  EXPECT_EQ(evo::testing::json_number(json, "budget"), 5000000000.0);
}

TEST(SummaryJson, StringsAndTheStateAreQuotedAndSnakeCase) {
  proto::RunSummary summary = full_summary(1.0);
  summary.set_state(proto::JobStatus::INTERRUPTED);
  summary.set_stop_reason("wall_time");
  summary.set_minimize(true);
  const std::string json = summary_json(summary);
  EXPECT_THAT(json, HasSubstr("\"state\": \"INTERRUPTED\""));
  EXPECT_THAT(json, HasSubstr("\"stop_reason\": \"wall_time\""));
  EXPECT_THAT(json, HasSubstr("\"minimize\": true"));
  EXPECT_THAT(json, HasSubstr("\"job\": \"job-a\""));
  EXPECT_THAT(json, HasSubstr("\"best_deme\": -1"));
}

TEST(SummaryJson, NonFiniteNumbersAreNull) {
  proto::RunSummary summary = full_summary(1.0);
  set_number_or_null(summary.mutable_best(), -std::numeric_limits<double>::infinity());
  proto::DemeStats deme;
  deme.set_deme(1);
  deme.set_best(std::numeric_limits<double>::infinity());
  deme.set_mean(std::nan(""));
  add_deme(summary, deme);
  const std::string json = summary_json(summary);
  EXPECT_THAT(json, HasSubstr("\"best\": null,"));
  EXPECT_THAT(json, HasSubstr("\"mean\": null"));
  EXPECT_THAT(json, Not(HasSubstr("Infinity")));
  EXPECT_THAT(json, Not(HasSubstr("NaN")));
  EXPECT_FALSE(evo::testing::json_number(json, "best"));
}

TEST(SummaryJson, TheJobsBestIsTheFirstBestInTheText) {
  // Readers take the first "best": and "evaluations": (json_number, evo experiment).
  proto::RunSummary summary = full_summary(12.0);
  set_number_or_null(summary.mutable_best(), 0.1);
  const std::string json = summary_json(summary);
  EXPECT_EQ(evo::testing::json_number(json, "best"), 0.1);
  EXPECT_EQ(evo::testing::json_number(json, "evaluations"), 12.0);
  EXPECT_LT(json.find("\"best\":"), json.find("\"demes\""));
}

TEST(SummaryJson, DemesKeepTheirFields) {
  const std::string json = summary_json(full_summary(1.0));
  const std::string demes = json.substr(json.find("\"demes\""));
  for (const char* key : {"\"deme\": 0", "\"evaluations\": 7", "\"best\": -2.5", "\"mean\": -3.5",
                          "\"barrier_waits\": 0", "\"migrations_in\": 0"}) {
    EXPECT_THAT(demes, HasSubstr(key)) << key;
  }
}

TEST(SummaryJson, WorkerNamesAreSanitisedAndSorted) {
  proto::RunSummary summary = full_summary(1.0);
  add_applied_by_worker(summary, "zeta", 3);
  add_applied_by_worker(summary, "alpha", 5);
  add_applied_by_worker(summary, "robot-1", 300);
  add_applied_by_worker(summary, "bad\"name\n", 2);
  add_applied_by_worker(summary, "bad_name:", 1);  // reads the same: one count
  const std::string json = summary_json(summary);
  EXPECT_EQ(evo::testing::json_number(json, "robot-1"), 300);
  EXPECT_EQ(evo::testing::json_number(json, "bad_name_"), 3);
  EXPECT_THAT(json, Not(HasSubstr("bad\\\"")));
  EXPECT_LT(json.find("\"alpha\""), json.find("\"bad_name_\""));
  EXPECT_LT(json.find("\"bad_name_\""), json.find("\"robot-1\""));
  EXPECT_LT(json.find("\"robot-1\""), json.find("\"zeta\""));
  EXPECT_EQ(summary_worker_name("w-1.a_B"), "w-1.a_B");
  EXPECT_EQ(summary_worker_name("a b/c"), "a_b_c");
}

TEST(SummaryJson, TheReportReadsOnlyTheTopLevelFields) {
  proto::RunSummary summary = full_summary(3000.0);
  add_applied_by_worker(summary, "w1", 3000);
  const auto fields = summary_fields(summary_json(summary));
  EXPECT_THAT(keys_of(summary_json(summary)), ElementsAreArray(kFlatKeys));
  EXPECT_EQ(fields[0].second, "job-a");
  EXPECT_EQ(fields[4].second, "3000");
  // The same fields from the one-line layout of nested values.
  const std::string one_line =
      "{\n  \"job\": \"j\",\n  \"evaluations\": 3,\n  \"applied_by_worker\": {\"w1\": 3},\n"
      "  \"demes\": [{\"deme\": 0, \"best\": 1}]\n}\n";
  const std::vector<std::pair<std::string, std::string>> expected = {{"job", "j"},
                                                                     {"evaluations", "3"}};
  EXPECT_EQ(summary_fields(one_line), expected);
}

}  // namespace
}  // namespace evo::coordinator
