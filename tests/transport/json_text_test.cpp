// json_text.hpp: the JSON `evo status`, `evo monitor --jsonl` and `evo run --json` print.
#include "transport/json_text.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "proto/evo.pb.h"

namespace evo::transport {
namespace {

TEST(JsonText, CountersAreNumbersEnumsAreNamesAndEveryFieldIsPrinted) {
  proto::JobStatus status;
  status.set_job("ring");
  status.set_state(proto::JobStatus::RUNNING);
  status.set_evaluations(18446744073709551615ull);
  status.set_budget(40000);
  status.set_best(-0.125);
  status.add_migrant_batches_sent(3);
  status.add_migrant_batches_sent(4);
  const std::string json = message_json(status);
  EXPECT_EQ(json.rfind("{\"job\":\"ring\",\"state\":\"RUNNING\",\"evaluations\":18446744073709551615,"
                       "\"budget\":40000,\"best\":-0.125,\"workers\":0,", 0),
            0u)
      << json;
  EXPECT_NE(json.find("\"migrant_batches_sent\":[3,4],\"shard_finished\":false,"), std::string::npos) << json;
  EXPECT_EQ(json.back(), '}');
}

TEST(JsonText, NonFiniteNumbersAreNullAndDoublesRoundTrip) {
  EXPECT_EQ(json_number(std::numeric_limits<double>::quiet_NaN()), "null");
  EXPECT_EQ(json_number(-std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(json_number(0.1), "0.1");
  EXPECT_EQ(std::stod(json_number(1.0 / 3.0)), 1.0 / 3.0);
  EXPECT_EQ(json_number(-10.537339620181152), "-10.537339620181152");
}

TEST(JsonText, StringsAreEscapedAndMapsAreObjectsAndUnsetMessagesLeftOut) {
  EXPECT_EQ(json_string("a\"b\\c\nd\te\x01"), "\"a\\\"b\\\\c\\nd\\te\\u0001\"");
  proto::EvalResult result;
  result.set_worker("w\"1");
  (*result.mutable_measures())["distance"] = 2.5;
  const std::string json = message_json(result);
  EXPECT_NE(json.find("\"worker\":\"w\\\"1\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"measures\":{\"distance\":2.5}"), std::string::npos) << json;
  proto::StatsSample stats;
  EXPECT_EQ(message_json(stats).find("\"demes\":[]"), message_json(stats).find("\"demes\""));
}

}  // namespace
}  // namespace evo::transport
