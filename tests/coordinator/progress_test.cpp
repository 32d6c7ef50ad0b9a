// progress.hpp: the evaluation rate, the progress.jsonl lines and the progress log line.
#include "coordinator/progress.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace evo::coordinator {
namespace {

TEST(RunProgress, TheRateIsMeasuredOverAtLeastHalfASecond) {
  RateMeter meter;
  EXPECT_EQ(meter.rate(), 0.0);
  EXPECT_EQ(meter.eta(1000, 0), -1.0);  // no rate yet
  meter.update(1.0, 100);               // starts the measurement
  EXPECT_EQ(meter.rate(), 0.0);
  meter.update(1.4, 300);  // too soon: unchanged
  EXPECT_EQ(meter.rate(), 0.0);
  meter.update(2.0, 300);
  EXPECT_DOUBLE_EQ(meter.rate(), 200.0);
  EXPECT_DOUBLE_EQ(meter.eta(1000, 300), 3.5);
  EXPECT_EQ(meter.eta(0, 300), -1.0);   // no budget
  EXPECT_EQ(meter.eta(200, 300), 0.0);  // past the budget
  meter.update(4.0, 300);
  EXPECT_EQ(meter.rate(), 0.0);
  EXPECT_EQ(meter.eta(1000, 300), -1.0);
}

TEST(RunProgress, ARateStartedAtTimeZeroStartsAgainAtTheNextUpdate) {
  RateMeter meter;
  meter.update(0.0, 0);
  meter.update(0.1, 50);  // the clock still reads as unstarted: starts here
  EXPECT_EQ(meter.rate(), 0.0);
  meter.update(1.1, 150);
  EXPECT_DOUBLE_EQ(meter.rate(), 100.0);
}

TEST(RunProgress, TheProgressJsonLinesArePinned) {
  const Progress progress{12.5, 3000, 250.25, 4.0, 2, 7, -0.125};
  EXPECT_EQ(progress_json(progress),
            "{\"wall_seconds\":12.5,\"evaluations\":3000,\"evals_per_second\":250.25,"
            "\"eta_seconds\":4,\"workers\":2,\"outstanding\":7,\"best\":-0.125}");
  const Progress start{0.25, 0, 0.0, -1.0, 0, 0, std::nan("")};
  EXPECT_EQ(progress_json(start),
            "{\"wall_seconds\":0.25,\"evaluations\":0,\"evals_per_second\":0,"
            "\"eta_seconds\":-1,\"workers\":0,\"outstanding\":0,\"best\":null}");
  EXPECT_EQ(checkpoint_progress_json(420), "{\"checkpoint\":true,\"evaluations\":420}");
}

TEST(RunProgress, TheProgressLogLineIsPinned) {
  google::protobuf::RepeatedPtrField<proto::DemeStats> demes;
  proto::DemeStats& d0 = *demes.Add();
  d0.set_deme(0);
  d0.set_best(-1.5);
  d0.set_mean(-3.25);
  proto::DemeStats& d3 = *demes.Add();
  d3.set_deme(3);
  d3.set_best(123456.789);
  d3.set_mean(-std::numeric_limits<double>::infinity());
  const Progress progress{12.5, 120, 40.4, 22.4, 2, 7, -1.5};
  EXPECT_EQ(progress_text("walk", progress, 1000, demes),
            "walk: 120/1000 (12%) 40 ev/s ETA 22 s | workers 2 | d0 -1.5/-3.25 d3 1.235e+05/-inf");
  const Progress unknown{1.0, 333, 0.0, -1.0, 1, 0, -1.5};
  EXPECT_EQ(progress_text("walk", unknown, 0, {}), "walk: 333 0 ev/s | workers 1 |");
  EXPECT_EQ(progress_text("walk", unknown, 1000, {}),
            "walk: 333/1000 (33.3%) 0 ev/s | workers 1 |");
}

}  // namespace
}  // namespace evo::coordinator
