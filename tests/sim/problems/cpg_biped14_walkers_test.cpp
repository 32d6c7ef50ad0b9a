// cpg.biped14 (Paper VI): the pinned walkers of examples/cpg/genomes/ and their replays.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/data_files.hpp"
#include "tests/sim/problems/cpg_biped14_support.hpp"
#include "tests/sim/problems/genome_files.hpp"

namespace evo::sim {
namespace {

TEST(CpgBiped14, ReferencePhysicsReproducesTheMethod1WalkersRecordedFitness) {
  // The walker's file records F = 1.4672689650595951 m, from the run that evolved it in the
  // reference world (20 solver iterations, ODE's joint CFM, no stop margin).
  auto s = method1(7.0);
  set_param(s, "physics.iterations", 20); set_param(s, "physics.joint_cfm", 1e-10); set_param(s, "servos.stop_margin", 0.0);
  const auto e = builtin_problems().make(s)->evaluate(genome_of(kMethod1Walker), 1);
  EXPECT_NEAR(e.fitness, 1.4672689650595951, 1e-9);
  EXPECT_EQ(e.measures.at("fell"), 0.0);
}

TEST(CpgBiped14, TheMethod3Phase2WalkerWalksTheFortySecondsAtAQuarterOfItsFrontalOutput) {
  // examples/cpg/genomes/method3_phase2_best.textproto, evolved in the fast physics with
  // set points on the stops.
  const auto g = genome_file("cpg/genomes/method3_phase2_best.textproto");
  const auto e = builtin_problems().make(method3_phase2())->evaluate(g, 1);
  EXPECT_EQ(e.measures.at("fell"), 0.0);
  EXPECT_NEAR(e.fitness, 14.342268221407394, 1e-6);
  EXPECT_NEAR(e.measures.at("support_dropped_at"), 1.0, 1e-9);
  // It rides the knee stops' chatter (Biped14Servos): with set points 2 degrees inside the
  // stops, the default, it falls as the support drops.
  auto margin = method3_phase2();
  clear_param(margin, "servos.stop_margin");
  const auto without = builtin_problems().make(margin)->evaluate(g, 1);
  EXPECT_EQ(without.measures.at("fell"), 1.0);
  EXPECT_LT(without.measures.at("time"), 2.0);
  // Its phase 1 seed, cloned with hip2 and the ankles unlocked at full output, falls soon
  // after the support drops (the manual (docs/), "Where it stands").
  auto full = method3_phase2();
  clear_param(full, "joint_gains");
  const auto clone = builtin_problems().make(full)->evaluate(genome_file("cpg/genomes/method3_phase1_best.textproto"), 1);
  EXPECT_EQ(clone.measures.at("fell"), 1.0);
  EXPECT_LT(clone.measures.at("time"), 3.0);
}

TEST(CpgBiped14, TheExactWorldsBestStepsWithAlternatingFeetAndLastsWithoutTheSolversNoise) {
  auto s = exact_job(20);
  const auto g = genome_file("cpg/genomes/pd_exact_best.textproto");
  const auto e = builtin_problems().make(s)->evaluate(g, 1);
  EXPECT_NEAR(e.fitness, 2.737785419986444, 1e-6);
  EXPECT_EQ(e.measures.at("fell"), 0.0);
  EXPECT_GE(e.measures.at("swings"), 50.0);          // footsteps, not a slide
  EXPECT_GT(e.measures.at("single_support"), 0.5);   // one foot down more than half the time
  EXPECT_LT(e.measures.at("airborne"), 0.01);        // a walk, not a run or hops
  EXPECT_LT(e.measures.at("jitter"), 1e-3);
  EXPECT_GT(e.measures.at("distance"), 5.0);
  // Its phase 2 (hip2 and the ankles unlocked at a quarter of their CPGs' output) steps too.
  set_param(s, "joints.held", "[\"left_hip3\", \"right_hip3\"]");
  set_param(s, "joint_gains", "[{ key: \"hip2\" value: 0.25 }, { key: \"ankle\" value: 0.25 }, { key: \"foot\" value: 0.25 }]");
  const auto p2 = builtin_problems().make(s)->evaluate(genome_file("cpg/genomes/pd_exact_phase2_best.textproto"), 1);
  EXPECT_NEAR(p2.fitness, 3.3032278382327878, 1e-6);
  EXPECT_EQ(p2.measures.at("fell"), 0.0);
  EXPECT_GE(p2.measures.at("swings"), 55.0);
  EXPECT_GT(p2.measures.at("single_support"), 0.6);
  // The same job with seed 2 found a faster one.
  clear_param(s, "joint_gains");
  set_param(s, "joints.held", "[\"left_hip.2\", \"right_hip.2\", \"left_hip3\", \"right_hip3\", \"left_ankle.1\", \"left_ankle.2\", \"right_ankle.1\", \"right_ankle.2\"]");
  const auto s2 = builtin_problems().make(s)->evaluate(genome_file("cpg/genomes/pd_exact_seed2_best.textproto"), 1);
  EXPECT_NEAR(s2.fitness, 4.0370622075764091, 1e-6);
  EXPECT_EQ(s2.measures.at("fell"), 0.0);
  EXPECT_GE(s2.measures.at("swings"), 60.0);
  EXPECT_GT(s2.measures.at("distance"), 8.0);
}

// The replay of `walker` in the 24 s schedule "8 stop; 12 go": walking over 3-8 s at more
// than 0.3 m/s, standing still over 9.5-12 s, walking on from 14 s at 90 % of that speed.
void expect_stop_and_go(const algorithms::Problem& problem, const proto::Genome& walker, const std::string& name) {
  const auto dir = replay_dir(name);
  ASSERT_TRUE(problem.write_replay(walker, 1, dir, "best"));
  const auto rows = read_rows(dir / "best_speed.csv");
  ASSERT_EQ(rows.size(), 4800u);
  const double walking = mean_speed(rows, 3.0, 8.0);
  EXPECT_GT(walking, 0.3);
  EXPECT_LT(std::abs(mean_speed(rows, 9.5, 12.0)), 0.01);  // stands still
  EXPECT_GT(mean_speed(rows, 14.0, 24.0), 0.9 * walking);  // walks on
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
}

TEST(CpgBiped14, TheStopAndGoWalkerStandsStillAndWalksOnWhereItsSeedFalls) {
  // examples/cpg/genomes/pd_exact_stop_go.textproto's job: the exact job, 24 s, a stop.
  auto s = exact_job(24);
  set_param(s, "fitness.single_support_target", "0.4");
  set_param(s, "modulation.schedules", "[\"8 stop; 12 go\"]");
  const auto problem = builtin_problems().make(s);
  const auto walker = genome_file("cpg/genomes/pd_exact_stop_go.textproto");
  const auto e = problem->evaluate(walker, 1);
  EXPECT_NEAR(e.fitness, 3.0606861798514049, 1e-6);
  EXPECT_EQ(e.measures.at("fell"), 0.0);
  EXPECT_GT(e.measures.at("single_support"), 0.4);  // a walk
  EXPECT_GE(e.measures.at("swings"), 55.0);
  const auto seed = problem->evaluate(genome_file("cpg/genomes/pd_exact_seed2_best.textproto"), 1);
  EXPECT_EQ(seed.measures.at("fell"), 1.0);
  EXPECT_LT(seed.measures.at("time"), 12.0);  // falls in the stop
  expect_stop_and_go(*problem, walker, "stop_go_walker");
}

TEST(CpgBiped14, TheFastWalkersMakeTwentyTwoMetresInFortyAndThirtyFourInSixtySeconds) {
  // examples/cpg/genomes/pd_exact_fast.textproto: the exact job on 40 s, scored on the mean
  // of a plain walk and one with a stop.
  auto s = walker_job(40);
  set_param(s, "modulation.schedules", "[\"0 bias=1\", \"15 stop; 19 go\"]");
  const auto fast = genome_file("cpg/genomes/pd_exact_fast.textproto");
  const auto e = builtin_problems().make(s)->evaluate(fast, 1);
  EXPECT_NEAR(e.fitness, 6.0115371277069709, 1e-6);
  EXPECT_EQ(e.measures.at("fell"), 0.0);  // the plain walk's measures
  EXPECT_GT(e.measures.at("distance"), 22.0);
  EXPECT_GT(e.measures.at("single_support"), 0.5);
  EXPECT_LT(e.measures.at("airborne"), 0.05);
  EXPECT_GE(e.measures.at("swings"), 120.0);
  EXPECT_EQ(e.measures.at("schedule_falls"), 1.0);  // the stop-and-go run falls
  // Evolved on from it on 60 s: the longest-lasting walk (467 s of a 20-minute replay).
  auto sixty = walker_job(60);
  const auto longer = builtin_problems().make(sixty)->evaluate(genome_file("cpg/genomes/pd_exact_60s.textproto"), 1);
  EXPECT_NEAR(longer.fitness, 17.378224214322735, 1e-6);
  EXPECT_EQ(longer.measures.at("fell"), 0.0);
  EXPECT_GT(longer.measures.at("distance"), 34.0);
  EXPECT_GT(longer.measures.at("single_support"), 0.6);
}

TEST(CpgBiped14, TheEnduranceWalkerWalksTwentyMinutesWithoutAFall) {
  // examples/cpg/genomes/pd_exact_20min.textproto, from
  // examples/cpg/pd_exact_endurance.textproto (every evaluation 1 200 s): where its seed,
  // the 60 s walker, falls at 467 s, it walks the 20 minutes (about 12 s of CPU).
  auto s = walker_job(1200);
  const auto e = builtin_problems().make(s)->evaluate(genome_file("cpg/genomes/pd_exact_20min.textproto"), 1);
  EXPECT_NEAR(e.fitness, 359.23011882674632, 1e-6);
  EXPECT_EQ(e.measures.at("fell"), 0.0);
  EXPECT_NEAR(e.measures.at("time"), 1200.0, 1e-6);
  EXPECT_GT(e.measures.at("distance"), 700.0);
  EXPECT_LT(std::abs(e.measures.at("deviation")), 10.0);
  EXPECT_LT(e.measures.at("heading_mean_abs"), 0.1);
  EXPECT_GT(e.measures.at("swings"), 4000.0);
  // It walks: in no 0.5 s window are its joints still while its feet travel.
  EXPECT_EQ(e.measures.at("coast_travel"), 0.0);
}

TEST(CpgBiped14, TheWeldedWorldsWalkerWalksTwentyMinutesWithoutAFall) {
  // examples/cpg/genomes/pd_welded_20min.textproto: evolved afresh with the locks welded
  // (examples/cpg/pd_welded.textproto, 20 s; then 40 s and 1 200 s evaluations with a
  // Gaussian creep, examples/cpg/pd_welded_endurance.textproto), where the exact world's
  // 20-minute walker falls at 7.9 s.
  auto s = walker_job(1200);
  set_param(s, "joints.weld_held", "true");
  const auto e = builtin_problems().make(s)->evaluate(genome_file("cpg/genomes/pd_welded_20min.textproto"), 1);
  EXPECT_NEAR(e.fitness, 171.21467272090285, 1e-6);
  EXPECT_EQ(e.measures.at("fell"), 0.0);
  EXPECT_NEAR(e.measures.at("time"), 1200.0, 1e-6);
  EXPECT_GT(e.measures.at("distance"), 400.0);
  EXPECT_LT(std::abs(e.measures.at("deviation")), 12.0);
  EXPECT_GT(e.measures.at("single_support"), 0.5);
  const auto old = builtin_problems().make(s)->evaluate(genome_file("cpg/genomes/pd_exact_20min.textproto"), 1);
  EXPECT_EQ(old.measures.at("fell"), 1.0);
  EXPECT_LT(old.measures.at("time"), 10.0);
}

TEST(CpgBiped14, TheWeldedWorldsStopAndGoWalkerStandsStillAndWalksOn) {
  // examples/cpg/genomes/pd_welded_stop_go.textproto: the welded 20-minute walker evolved
  // on with the stop in every evaluation (examples/cpg/pd_welded_endurance.textproto, 24 s,
  // schedule "8 stop; 12 go"), where its seed falls 2.5 s after the go.
  auto s = walker_job(24);
  set_param(s, "joints.weld_held", "true");
  set_param(s, "modulation.schedules", "[\"8 stop; 12 go\"]");
  const auto problem = builtin_problems().make(s);
  const auto walker = genome_file("cpg/genomes/pd_welded_stop_go.textproto");
  const auto e = problem->evaluate(walker, 1);
  EXPECT_NEAR(e.fitness, 2.4279331951462733, 1e-6);
  EXPECT_EQ(e.measures.at("fell"), 0.0);
  EXPECT_GT(e.measures.at("single_support"), 0.4);  // a walk
  const auto seed = problem->evaluate(genome_file("cpg/genomes/pd_welded_20min.textproto"), 1);
  EXPECT_EQ(seed.measures.at("fell"), 1.0);
  EXPECT_LT(seed.measures.at("time"), 16.0);
  expect_stop_and_go(*problem, walker, "welded_stop_go_walker");
}

TEST(CpgBiped14, TheWeldedWorldsSlowWalkerSwitchesToTheTwentyMinuteWalker) {
  // examples/cpg/genomes/pd_welded_switch_slow.textproto: seed 3's welded 20-minute walker
  // (0.09 m/s) evolved on with a switch at 10 s to seed 2's (the bias lowered to 0.8 and
  // ramped back over 2 s) in every evaluation (examples/cpg/pd_welded_endurance.textproto, 24 s).
  auto s = walker_job(24);
  set_param(s, "joints.weld_held", "true");
  set_param(s, "modulation.schedules", "[\"10 switch\"]");
  set_param(s, "modulation.switch_genome", "\"" + std::string(find_data_file("cpg/genomes/pd_welded_20min.textproto", "genome file")) + "\"");
  set_param(s, "modulation.switch_bias", "0.8");
  const auto slow = genome_file("cpg/genomes/pd_welded_switch_slow.textproto");
  EXPECT_NEAR(builtin_problems().make(s)->evaluate(slow, 1).fitness, 2.7355842411181466, 1e-6);
  set_param(s, "max_time", "40");
  const auto dir = replay_dir("welded_switch_walker");
  ASSERT_TRUE(builtin_problems().make(s)->write_replay(slow, 1, dir, "best"));
  const auto rows = read_rows(dir / "best_speed.csv");
  ASSERT_EQ(rows.size(), 8000u);
  const double before = mean_speed(rows, 3.0, 10.0);
  const double after = mean_speed(rows, 13.0, 40.0);
  EXPECT_LT(before, 0.15);
  EXPECT_GT(after, 0.3);
  EXPECT_EQ(rows[2010][5], 1.0);           // the network column, just after 10 s
  EXPECT_NEAR(rows.back()[0], 40.0, 0.01);  // no fall
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
}

TEST(CpgBiped14, TheBiasSetsTheWalkersSpeedAtRunTime) {
  // examples/cpg/genomes/pd_exact_bias_speed.textproto: evolved on the mean of four walks.
  auto s = walker_job(40);
  set_param(s, "modulation.schedules", "[\"0 bias=1\", \"0 bias=0.9\", \"0 bias=1.1\", \"0 time=1.1\"]");
  const auto walker = genome_file("cpg/genomes/pd_exact_bias_speed.textproto");
  const auto e = builtin_problems().make(s)->evaluate(walker, 1);
  EXPECT_NEAR(e.fitness, 5.9509741488053143, 1e-6);
  EXPECT_EQ(e.measures.at("schedule_falls"), 1.0);  // the time-constant walk falls
  // Slowed at 15 s and brought back at 30 s, then sped up from 15 s, without a fall.
  clear_param(s, "modulation.schedules");
  set_param(s, "max_time", "45");
  const auto dir = replay_dir("bias_speed");
  set_param(s, "modulation.schedules", "[\"15 bias=0.8; 30 bias=1\"]");
  ASSERT_TRUE(builtin_problems().make(s)->write_replay(walker, 1, dir, "slow"));
  set_param(s, "modulation.schedules", "[\"15 bias=1.1\"]");
  ASSERT_TRUE(builtin_problems().make(s)->write_replay(walker, 1, dir, "fast"));
  const auto slow = read_rows(dir / "slow_speed.csv");
  const auto fast = read_rows(dir / "fast_speed.csv");
  ASSERT_EQ(slow.size(), 9000u);  // no fall
  ASSERT_EQ(fast.size(), 9000u);
  const double normal = mean_speed(slow, 5.0, 15.0);
  EXPECT_GT(normal, 0.4);
  EXPECT_LT(mean_speed(slow, 20.0, 30.0), 0.7 * normal);
  EXPECT_GT(mean_speed(slow, 35.0, 45.0), 0.9 * normal);
  EXPECT_GT(mean_speed(fast, 20.0, 45.0), 1.3 * normal);
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
}

TEST(CpgBiped14, ASlowWalkerSwitchesToAFastNetworkAndWalksOnWithoutAFall) {
  // examples/cpg/genomes/pd_exact_switch_slow.textproto's job: the exact job, 24 s, a switch
  // at 10 s to the stop-and-go walker with the bias lowered to 0.8 and ramped back over 2 s.
  auto s = exact_job(24);
  set_param(s, "fitness.single_support_target", "0.4");
  set_param(s, "modulation.schedules", "[\"10 switch\"]");
  set_param(s, "modulation.switch_genome", "\"" + std::string(find_data_file("cpg/genomes/pd_exact_stop_go.textproto", "genome file")) + "\"");
  const auto slow = genome_file("cpg/genomes/pd_exact_switch_slow.textproto");
  const auto e = builtin_problems().make(s)->evaluate(slow, 1);
  EXPECT_NEAR(e.fitness, 2.9356130101616071, 1e-6);
  EXPECT_EQ(e.measures.at("fell"), 0.0);
  EXPECT_GT(e.measures.at("single_support"), 0.4);
  // Switched at other times it walks 40 s too, three times as fast after the switch.
  set_param(s, "max_time", "40");
  for (const double at : {8.0, 15.0}) {
    set_param(s, "modulation.schedules", "[\"" + std::to_string(at) + " switch" + "\"]");
    const auto dir = replay_dir("switch_walker");
    ASSERT_TRUE(builtin_problems().make(s)->write_replay(slow, 1, dir, "best"));
    const auto rows = read_rows(dir / "best_speed.csv");
    ASSERT_EQ(rows.size(), 8000u);
    const double before = mean_speed(rows, 3.0, at);
    const double after = mean_speed(rows, at + 3.0, 40.0);
    EXPECT_LT(before, 0.15) << at;
    EXPECT_GT(after, 0.2) << at;
    EXPECT_GT(after, 1.8 * before) << at;
    EXPECT_EQ(rows[static_cast<std::size_t>(at / 0.005) + 10][5], 1.0) << at;  // the network column
    EXPECT_NEAR(rows.back()[0], 40.0, 0.01) << at;                               // no fall
    if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
  }
}

}  // namespace
}  // namespace evo::sim
