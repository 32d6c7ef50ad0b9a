// cpg.biped14 (Paper VI): run-time modulation, pushes, trials and the fitness terms.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/problems/detail/gait_walk.hpp"
#include "tests/sim/problems/cpg_biped14_support.hpp"
#include "tests/sim/problems/genome_files.hpp"

namespace evo::sim {
namespace {

TEST(CpgBiped14, StopAndGoHaltsTheJointsAndStartsThemAgainInTheReplayPlots) {
  auto s = spec(8.0);
  set_param(s, "support.kind", "FOUR_POINT");
  set_param(s, "support.height", "0.02");
  set_param(s, "modulation.schedules", "[\"2 stop; 5 go\"]");
  set_param(s, "modulation.ramp", "0.5");
  set_param(s, "feedback", "false");
  // 20 solver iterations: in the fast world's 16, the lifted knee of this halted robot
  // jitters for 30 ms at 4.2 s (±0.03 rad, step to step), which is not what is tested here.
  set_param(s, "physics.iterations", "20");
  const auto problem = builtin_problems().make(s);
  std::vector<double> g = cpg::Paper6Network::lower();
  for (int c = 0; c < cpg::kPaper6Connections; ++c) g[static_cast<std::size_t>(c)] = 0.0;
  const auto dir = std::filesystem::temp_directory_path() / ("cpg_biped14_replay_" + std::to_string(::getpid()));
  ASSERT_TRUE(problem->write_replay(genome_of(g), 1, dir, "best"));
  std::ifstream in(dir / "best_joints.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line,
            "t,left_hip1,left_knee,left_knee_rate,left_ankle,bias_scale,left_contact,right_contact,"
            "left_hip1_command,left_knee_command");
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) row.push_back(std::stod(f));
    rows.push_back(row);
  }
  ASSERT_EQ(rows.size(), 1600u);  // 8 s of 5 ms steps
  const double walking = knee_swing(rows, 1.0, 2.0);
  EXPECT_GT(walking, 0.3);
  // Stopped: the knee's command is still and, once the robot has settled, so is the knee.
  double command_lo = 1e9, command_hi = -1e9;
  for (const auto& r : rows) {
    if (r[0] < 4.0 || r[0] >= 5.0) continue;
    command_lo = std::min(command_lo, r[9]);
    command_hi = std::max(command_hi, r[9]);
  }
  EXPECT_LT(command_hi - command_lo, 0.01 * walking);
  EXPECT_LT(knee_swing(rows, 4.0, 5.0), 0.1 * walking);
  EXPECT_GT(knee_swing(rows, 7.0, 8.0), 0.8 * walking);  // going again
  EXPECT_EQ(rows[1000][5], 0.0);                         // bias 0 at t = 5.0 s
  std::ifstream svg(dir / "best_joints.svg");
  std::stringstream text;
  text << svg.rdbuf();
  EXPECT_NE(text.str().find("phase portrait"), std::string::npos);
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
}

// The mean period of column `column` over [from, to) s from its upward crossings of the mean.
double mean_period(const std::vector<std::vector<double>>& rows, std::size_t column, double from, double to) {
  double sum = 0.0;
  int count = 0;
  for (const auto& r : rows) {
    if (r[0] >= from && r[0] < to) sum += r[column], ++count;
  }
  const double mean = sum / count;
  double lo = 1e9, hi = -1e9;
  for (const auto& r : rows) {
    if (r[0] >= from && r[0] < to) lo = std::min(lo, r[column]), hi = std::max(hi, r[column]);
  }
  // Crossings with hysteresis (a quarter of the swing), so joint jitter does not count.
  const double band = 0.25 * (hi - lo);
  std::vector<double> ups;
  bool below = false;
  for (const auto& r : rows) {
    if (r[0] < from || r[0] >= to) continue;
    if (r[column] < mean - band) below = true;
    if (below && r[column] > mean + band) {
      ups.push_back(r[0]);
      below = false;
    }
  }
  if (ups.size() < 2) return 0.0;
  return (ups.back() - ups.front()) / static_cast<double>(ups.size() - 1);
}

TEST(CpgBiped14, FallScalingKeepsTheShareOfFOfTheTimeARunLasted) {
  // The shipped phase 2 walker in the default world falls soon after its support drops.
  auto s = method3_phase2();
  clear_param(s, "servos.stop_margin");
  const auto g = genome_file("cpg/genomes/method3_phase2_best.textproto");
  const auto plain = builtin_problems().make(s)->evaluate(g, 1);
  set_param(s, "fitness.fall_scaling", "true");
  const auto scaled = builtin_problems().make(s)->evaluate(g, 1);
  ASSERT_EQ(plain.measures.at("fell"), 1.0);
  ASSERT_GT(plain.fitness, 0.0);
  EXPECT_EQ(scaled.measures.at("time"), plain.measures.at("time"));
  EXPECT_NEAR(scaled.fitness, plain.fitness * plain.measures.at("time") / 40.0, 1e-12);
  // A run that lasts is not scaled.
  set_param(s, "servos.stop_margin", "0");
  const auto walker = builtin_problems().make(s)->evaluate(g, 1);
  EXPECT_EQ(walker.measures.at("fell"), 0.0);
  EXPECT_NEAR(walker.fitness, 14.342268221407394, 1e-6);
}

TEST(CpgBiped14, SupportPenaltyKeepsTheShareOfFOfTheStepsOffTheSupport) {
  // The Method 1 walker leans on its four-point support part of the time.
  auto s = method1(7.0);
  const auto g = genome_of(kMethod1Walker);
  const auto plain = builtin_problems().make(s)->evaluate(g, 1);
  const double share = plain.measures.at("on_support");
  EXPECT_GT(share, 0.05);
  EXPECT_LT(share, 0.95);
  // It shuffles on the support, one foot off the ground at times, lifting it about 2 cm.
  EXPECT_GT(plain.measures.at("single_support"), 0.05);
  EXPECT_NEAR(plain.measures.at("foot_lift"), 0.0226, 0.001);
  set_param(s, "fitness.support_penalty", "true");
  const auto punished = builtin_problems().make(s)->evaluate(g, 1);
  EXPECT_EQ(punished.measures.at("on_support"), share);
  EXPECT_NEAR(punished.fitness, plain.fitness * (1.0 - share), 1e-12);
  // Without a support nothing is on it.
  auto none = spec(1.0);
  EXPECT_EQ(builtin_problems().make(none)->evaluate(g, 1).measures.at("on_support"), 0.0);
}

TEST(CpgBiped14, FallLookbackKeepsTheFitnessOfThatLongBeforeTheFall) {
  // The shipped phase 2 walker in the default world falls soon after its support drops.
  auto s = method3_phase2();
  clear_param(s, "servos.stop_margin");
  const auto g = genome_file("cpg/genomes/method3_phase2_best.textproto");
  const auto plain = builtin_problems().make(s)->evaluate(g, 1);
  ASSERT_EQ(plain.measures.at("fell"), 1.0);
  const double fell_at = plain.measures.at("time");
  // Its F step by step, from a replay.
  const auto dir = replay_dir("lookback");
  ASSERT_TRUE(builtin_problems().make(s)->write_replay(g, 1, dir, "best"));
  const auto rows = read_rows(dir / "best.csv");
  std::filesystem::remove_all(dir);
  ASSERT_FALSE(rows.empty());
  EXPECT_NEAR(rows.back()[0], fell_at, 1e-9);
  EXPECT_NEAR(rows.back()[10], plain.fitness, 1e-5);  // the CSV has 6 digits
  set_param(s, "fitness.fall_lookback", "0.5");
  const auto looked_back = builtin_problems().make(s)->evaluate(g, 1);
  const auto before = std::find_if(rows.begin(), rows.end(), [&](const auto& r) { return r[0] > fell_at - 0.5 - 1e-6; });
  ASSERT_NE(before, rows.end());
  EXPECT_NEAR((*before)[0], fell_at - 0.5, 1e-6);
  EXPECT_NEAR(looked_back.fitness, (*before)[10], 1e-5);
  EXPECT_NE(looked_back.fitness, plain.fitness);
  EXPECT_EQ(looked_back.measures.at("distance"), plain.measures.at("distance"));  // the measures stay
  // Looking back past the start gives 0.
  set_param(s, "fitness.fall_lookback", fell_at + 1.0);
  EXPECT_EQ(builtin_problems().make(s)->evaluate(g, 1).fitness, 0.0);
}

TEST(CpgBiped14, StepFitnessGivesTheShuffleNothingAndCountsOnlyTheSwingsTravelAtWeightOne) {
  // examples/cpg/genomes/angle_pd_shuffle.textproto slides 6.1 m in 40 s without a footstep.
  const auto g = genome_file("cpg/genomes/angle_pd_shuffle.textproto");
  auto s = method3_phase1_pd();
  const auto plain = builtin_problems().make(s)->evaluate(g, 1);
  EXPECT_NEAR(plain.fitness, 6.024791750004912, 1e-6);
  EXPECT_EQ(plain.measures.at("fell"), 0.0);
  EXPECT_EQ(plain.measures.at("swings"), 0.0);
  EXPECT_EQ(plain.measures.at("swing_travel"), 0.0);
  set_param(s, "fitness.step_fitness", "1");
  const auto stepped = builtin_problems().make(s)->evaluate(g, 1);
  EXPECT_EQ(stepped.measures.at("distance"), plain.measures.at("distance"));
  EXPECT_NEAR(stepped.fitness, -std::abs(plain.measures.at("deviation")), 1e-12);
  // examples/cpg/genomes/angle_pd_hop.textproto hops on 1.8 m in footsteps and falls:
  // F = min(x, half the swings' travel) - |y|, then fall_lookback and fall_scaling.
  const auto hop = genome_file("cpg/genomes/angle_pd_hop.textproto");
  s = method3_phase1_pd();
  clear_param(s, "fitness.fall_lookback");
  clear_param(s, "fitness.fall_scaling");
  set_param(s, "fitness.step_fitness", "1");
  const auto hopper = builtin_problems().make(s)->evaluate(hop, 1);
  EXPECT_EQ(hopper.measures.at("fell"), 1.0);
  EXPECT_GE(hopper.measures.at("swings"), 4.0);
  EXPECT_GT(hopper.measures.at("swing_travel"), 1.0);
  EXPECT_NEAR(hopper.fitness,
              std::min(hopper.measures.at("distance"), 0.5 * hopper.measures.at("swing_travel")) -
                  std::abs(hopper.measures.at("deviation")),
              1e-12);
  EXPECT_LT(hopper.fitness, hopper.measures.at("distance") - std::abs(hopper.measures.at("deviation")));
  // A weight between blends: F = (1 - s) x + s min(x, half the travel) - |y|.
  set_param(s, "fitness.step_fitness", "0.25");
  const auto blended = builtin_problems().make(s)->evaluate(hop, 1);
  EXPECT_NEAR(blended.fitness,
              0.75 * hopper.measures.at("distance") +
                  0.25 * std::min(hopper.measures.at("distance"), 0.5 * hopper.measures.at("swing_travel")) -
                  std::abs(hopper.measures.at("deviation")),
              1e-12);
  // Lower thresholds count more swings.
  set_param(s, "fitness.swing_time", "0.02");
  set_param(s, "fitness.swing_height", "0");
  EXPECT_GT(builtin_problems().make(s)->evaluate(hop, 1).measures.at("swings"), hopper.measures.at("swings"));
}

TEST(CpgBiped14, TheShuffleVibratesItsJointsAndJitterScaleKeepsLittleOfItsDistance) {
  const auto g = genome_file("cpg/genomes/angle_pd_shuffle.textproto");
  auto s = method3_phase1_pd();
  const auto shuffle = builtin_problems().make(s)->evaluate(g, 1);
  // Its hips jitter with a steady command (docs/papers/cpg.md): the mean |second difference| of
  // the joint angles is several times a held pose's.
  auto held = s;
  set_param(held, "joint_gains", "[{ key: \"hip1\" value: 0 }, { key: \"hip2\" value: 0 }, { key: \"hip3\" value: 0 }, { key: \"knee\" value: 0 }, { key: \"ankle\" value: 0 }, { key: \"foot\" value: 0 }, { key: \"waist1\" value: 0 }, { key: \"waist2\" value: 0 }]");
  const auto still = builtin_problems().make(held)->evaluate(g, 1);
  EXPECT_EQ(still.measures.at("fell"), 0.0);
  EXPECT_GT(shuffle.measures.at("jitter"), 0.02);
  EXPECT_GT(shuffle.measures.at("jitter"), 5.0 * still.measures.at("jitter"));
  // A held pose jitters too, from QuickStep's unconverged solution: less with more iterations.
  set_param(held, "physics.iterations", "64");
  const auto converged = builtin_problems().make(held)->evaluate(g, 1);
  EXPECT_EQ(converged.measures.at("fell"), 0.0);
  EXPECT_LT(converged.measures.at("jitter"), 0.25 * still.measures.at("jitter"));
  // dWorldStep's exact LCP has none, and there the shuffle falls as its support drops.
  set_param(held, "physics.stepper", "EXACT");
  const auto exact = builtin_problems().make(held)->evaluate(g, 1);
  EXPECT_EQ(exact.measures.at("fell"), 0.0);
  EXPECT_LT(exact.measures.at("jitter"), 1e-5);
  auto exact_shuffle = s;
  set_param(exact_shuffle, "physics.stepper", "EXACT");
  const auto fell = builtin_problems().make(exact_shuffle)->evaluate(g, 1);
  EXPECT_EQ(fell.measures.at("fell"), 1.0);
  EXPECT_LT(fell.measures.at("time"), 2.0);
  set_param(s, "fitness.jitter_scale", "0.003");
  const auto scaled = builtin_problems().make(s)->evaluate(g, 1);
  EXPECT_EQ(scaled.measures.at("jitter"), shuffle.measures.at("jitter"));
  EXPECT_NEAR(scaled.fitness, shuffle.fitness * 0.003 / (0.003 + shuffle.measures.at("jitter")), 1e-12);
  EXPECT_LT(scaled.fitness, 0.15 * shuffle.fitness);
}

TEST(CpgBiped14, AliveBonusAddsItsShareOfTheTimeTheRobotStayedUp) {
  auto s = method3_phase1_pd();
  const auto hop = genome_file("cpg/genomes/angle_pd_hop.textproto");
  const auto shuffle = genome_file("cpg/genomes/angle_pd_shuffle.textproto");
  const auto problem = builtin_problems().make(s);
  const auto hop_plain = problem->evaluate(hop, 1);
  const auto shuffle_plain = problem->evaluate(shuffle, 1);
  set_param(s, "fitness.alive_bonus", "0.5");
  const auto with_bonus = builtin_problems().make(s);
  ASSERT_EQ(hop_plain.measures.at("fell"), 1.0);
  EXPECT_NEAR(with_bonus->evaluate(hop, 1).fitness, hop_plain.fitness + 0.5 * hop_plain.measures.at("time") / 40.0, 1e-12);
  ASSERT_EQ(shuffle_plain.measures.at("fell"), 0.0);
  EXPECT_NEAR(with_bonus->evaluate(shuffle, 1).fitness, shuffle_plain.fitness + 0.5, 1e-12);
}

TEST(CpgBiped14, SingleSupportTargetCutsAHopOnBothFeetButNotAWalk) {
  // Seed 2's phase 2 hops on both feet (one foot down 3 % of the time); seed 2's phase 1 walks.
  auto s = exact_job(20);
  const auto walker = genome_file("cpg/genomes/pd_exact_seed2_best.textproto");
  const auto walk = builtin_problems().make(s)->evaluate(walker, 1);
  auto phase2 = s;
  set_param(phase2, "joints.held", "[\"left_hip3\", \"right_hip3\"]");
  set_param(phase2, "joint_gains", "[{ key: \"hip2\" value: 0.25 }, { key: \"ankle\" value: 0.25 }, { key: \"foot\" value: 0.25 }]");
  const auto hopper = genome_file("cpg/genomes/pd_exact_phase2_seed2_hop.textproto");
  const auto hop = builtin_problems().make(phase2)->evaluate(hopper, 1);
  EXPECT_NEAR(hop.fitness, 6.9129624622965054, 1e-6);
  EXPECT_EQ(hop.measures.at("fell"), 0.0);
  EXPECT_LT(hop.measures.at("single_support"), 0.05);
  EXPECT_GT(hop.measures.at("airborne"), 0.15);
  ASSERT_GT(walk.measures.at("single_support"), 0.4);
  set_param(s, "fitness.single_support_target", "0.4");
  set_param(phase2, "fitness.single_support_target", "0.4");
  const auto walk_cut = builtin_problems().make(s)->evaluate(walker, 1);
  const auto hop_cut = builtin_problems().make(phase2)->evaluate(hopper, 1);
  EXPECT_EQ(walk_cut.fitness, walk.fitness);
  EXPECT_NEAR(hop_cut.fitness, hop.fitness * hop.measures.at("single_support") / 0.4, 1e-12);
  EXPECT_LT(hop_cut.fitness, walk_cut.fitness);
  EXPECT_EQ(hop_cut.measures.at("distance"), hop.measures.at("distance"));
}

TEST(CpgBiped14, StoppingBringsTheForwardSpeedToZeroAndGoingResumesIt) {
  auto s = method1(20.0);
  set_param(s, "modulation.schedules", "[\"6 stop; 12 go\"]");
  const auto dir = replay_dir("stop_go");
  ASSERT_TRUE(builtin_problems().make(s)->write_replay(genome_of(kMethod1Walker), 1, dir, "best"));
  const auto rows = read_rows(dir / "best_speed.csv");
  ASSERT_EQ(rows.size(), 4000u);
  const double walking = mean_speed(rows, 3.0, 6.0);
  EXPECT_GT(walking, 0.15);
  EXPECT_LT(std::abs(mean_speed(rows, 9.0, 12.0)), 0.02);  // stopped (2.5 s after the ramp)
  EXPECT_GT(mean_speed(rows, 14.0, 17.0), 0.6 * walking);  // going again
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
}

TEST(CpgBiped14, SchedulesKeepTheMeanFitnessOverEverySchedule) {
  const auto g = genome_of(kMethod1Walker);
  auto stop_go = method1(14.0);
  set_param(stop_go, "modulation.schedules", "[\"4 stop; 8 go\"]");
  auto plain = method1(14.0);
  set_param(plain, "modulation.schedules", "[\"0 bias=1\"]");
  const auto a = builtin_problems().make(stop_go)->evaluate(g, 1);
  const auto b = builtin_problems().make(plain)->evaluate(g, 1);
  ASSERT_LT(a.measures.at("distance"), b.measures.at("distance") - 0.3);  // the stop cost distance
  auto both = method1(14.0);
  set_param(both, "modulation.schedules", "[\"4 stop; 8 go\", \"0 bias=1\"]");
  const auto e = builtin_problems().make(both)->evaluate(g, 1);
  EXPECT_DOUBLE_EQ(e.fitness, 0.5 * (a.fitness + b.fitness));
  EXPECT_EQ(e.measures.at("distance"), a.measures.at("distance"));  // the first schedule's measures
  EXPECT_EQ(e.measures.at("schedule_worst"), std::min(a.fitness, b.fitness));
  EXPECT_EQ(e.measures.at("schedule_falls"), a.measures.at("fell") + b.measures.at("fell"));
  EXPECT_EQ(a.measures.count("schedule_worst"), 0u);  // one schedule: no extra measures
  set_param(both, "modulation.schedules", "[\"4 stop\", \"1 sprint\"]");
  expect_refused(both, "problem.cpg_biped14.modulation.schedules: event 1 ('1 sprint'): unknown action 'sprint'");
}

TEST(CpgBiped14, HeadingIsTheTurnOfThePelvisAboutTheVertical) {
  // Without its CPGs' output (bias 0) the walker stands and keeps facing forward.
  const auto walker = genome_file("cpg/genomes/pd_exact_stop_go.textproto");
  auto s = exact_job(4);
  set_param(s, "modulation.bias_scale", "0");
  const auto held = builtin_problems().make(s)->evaluate(walker, 1);
  ASSERT_EQ(held.measures.at("fell"), 0.0);
  EXPECT_LT(std::abs(held.measures.at("distance")), 0.05);
  EXPECT_LT(std::abs(held.measures.at("heading")), 0.01);
  // Walking, it wanders: by 140 s it has turned round and walks back (docs/papers/cpg.md).
  s = exact_job(140);
  const auto long_walk = builtin_problems().make(s)->evaluate(walker, 1);
  EXPECT_GT(std::abs(long_walk.measures.at("heading")), 2.5);
  EXPECT_EQ(long_walk.measures.at("fell"), 0.0);
  set_param(s, "max_time", "24");
  const auto walk = builtin_problems().make(s)->evaluate(walker, 1);
  EXPECT_LT(std::abs(walk.measures.at("heading")), 0.6);
  EXPECT_GT(walk.measures.at("heading_mean_abs"), 0.05);
  // heading_penalty k takes k times the mean |heading| off F.
  set_param(s, "fitness.heading_penalty", "2");
  const auto penalised = builtin_problems().make(s)->evaluate(walker, 1);
  EXPECT_NEAR(penalised.fitness, walk.fitness - 2 * walk.measures.at("heading_mean_abs"), 1e-9);
  EXPECT_EQ(penalised.measures.at("distance"), walk.measures.at("distance"));
}

TEST(CpgBiped14, ASmallPushSwaysTheStandingRobotAndAHardOneThrowsItOverTheWayItWasPushed) {
  // The stop-and-go walker without its CPGs' output (bias 0) stands; pushes on the torso.
  const auto walker = genome_file("cpg/genomes/pd_exact_stop_go.textproto");
  auto s = exact_job(4);
  set_param(s, "modulation.bias_scale", "0");
  auto with = [&](const std::string& schedule) {
    auto pushed = s;
    set_param(pushed, "modulation.schedules", "[\"" + schedule + "\"]");
    return builtin_problems().make(pushed)->evaluate(walker, 1);
  };
  const auto still = builtin_problems().make(s)->evaluate(walker, 1);
  const auto nothing = with("2 push=0,0,0.5");
  EXPECT_EQ(nothing.fitness, still.fitness);
  EXPECT_EQ(nothing.measures.at("distance"), still.measures.at("distance"));
  // 5 N for 0.2 s (1 N s on 7 kg) either way: it sways and comes back to within 1 cm.
  for (const char* schedule : {"2 push=5,0,0.2", "2 push=-5,0,0.2", "2 push=0,5,0.2", "2 push=0,-5,0.2"}) {
    const auto e = with(schedule);
    EXPECT_EQ(e.measures.at("fell"), 0.0) << schedule;
    EXPECT_NE(e.measures.at("distance"), still.measures.at("distance")) << schedule;
    EXPECT_LT(std::abs(e.measures.at("distance")) + std::abs(e.measures.at("deviation")), 0.01) << schedule;
  }
  // 30 N sideways or 100 N ahead throws it over, the way it was pushed.
  const auto left = with("2 push=0,30,0.2");
  const auto right = with("2 push=0,-30,0.2");
  const auto ahead = with("2 push=100,0,0.3");
  for (const auto& e : {left, right, ahead}) EXPECT_EQ(e.measures.at("fell"), 1.0);
  EXPECT_GT(left.measures.at("deviation"), 0.3);
  EXPECT_LT(right.measures.at("deviation"), -0.3);
  EXPECT_GT(ahead.measures.at("distance"), 0.3);
}

TEST(CpgBiped14, RandomPushesFollowTheTaskSeedAndComeAfterTheSupport) {
  // The stand of the test above, 8 s, three 30 N pushes of 0.2 s (each enough to throw it).
  const auto walker = genome_file("cpg/genomes/pd_exact_stop_go.textproto");
  auto s = exact_job(8);
  set_param(s, "modulation.bias_scale", "0");
  set_param(s, "random_pushes.count", "3");
  set_param(s, "random_pushes.force", "30");
  set_param(s, "random_pushes.seconds", "0.2");
  const auto problem = builtin_problems().make(s);
  EXPECT_FALSE(problem->seed_independent());
  std::vector<double> fall_times;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const auto e = problem->evaluate(walker, seed);
    EXPECT_EQ(e.measures.at("fell"), 1.0) << seed;
    // Not before 2 s (the support's first second and one more) and a push's fall takes time.
    EXPECT_GT(e.measures.at("time"), 2.2) << seed;
    EXPECT_EQ(problem->evaluate(walker, seed).fitness, e.fitness);
    fall_times.push_back(e.measures.at("time"));
  }
  std::sort(fall_times.begin(), fall_times.end());
  EXPECT_GT(fall_times.back() - fall_times.front(), 0.5);  // the pushes came at other times
  // Pushes of 0 N change nothing.
  set_param(s, "random_pushes.force", "0");
  clear_param(s, "modulation.bias_scale");
  auto plain = s;
  clear_param(plain, "random_pushes.count");
  EXPECT_EQ(builtin_problems().make(s)->evaluate(walker, 3).fitness,
            builtin_problems().make(plain)->evaluate(walker, 3).fitness);
}

TEST(CpgBiped14, TrialsKeepTheMeanOfWalksWithTheirOwnSeeds) {
  // The 60 s walker on 25 s with two random 5 N pushes: F of trials 3 is the mean of the three
  // walks of seeds trial_seed(seed, k).
  auto s = exact_job(25);
  set_param(s, "random_pushes.count", "2");
  set_param(s, "random_pushes.force", "5");
  const auto walker = genome_file("cpg/genomes/pd_exact_60s.textproto");
  const auto single = builtin_problems().make(s);
  double sum = 0.0, lo = 1e9, hi = -1e9;
  for (int k = 0; k < 3; ++k) {
    const double f = single->evaluate(walker, detail::trial_seed(11, k)).fitness;
    sum += f;
    lo = std::min(lo, f);
    hi = std::max(hi, f);
  }
  EXPECT_GT(hi - lo, 1e-6);  // the walks differ
  set_param(s, "trials", "3");
  const auto e = builtin_problems().make(s)->evaluate(walker, 11);
  EXPECT_NEAR(e.fitness, sum / 3, 1e-12);
  EXPECT_EQ(e.measures.at("walks"), 3.0);
  EXPECT_NEAR(e.measures.at("schedule_worst"), lo, 1e-12);
  // push_seed: every genome and task seed meets the same pushes (trial k's drawn from
  // trial_seed(push_seed, k)), and the problem is seed-independent again.
  set_param(s, "random_pushes.seed", "5");
  const auto common = builtin_problems().make(s);
  EXPECT_TRUE(common->seed_independent());
  const auto c1 = common->evaluate(walker, 1);
  EXPECT_EQ(common->evaluate(walker, 2).fitness, c1.fitness);
  set_param(s, "trials", "1");
  const auto first_trial = builtin_problems().make(s)->evaluate(walker, 9);
  EXPECT_EQ(first_trial.measures.at("distance"), c1.measures.at("distance"));  // trial 0's walk
  EXPECT_NE(first_trial.fitness, c1.fitness);  // the other trials met other pushes
  set_param(s, "trials", "3");
  clear_param(s, "random_pushes.seed");
  // With two schedules each trial walks both: 4 walks.
  set_param(s, "trials", "2");
  set_param(s, "modulation.schedules", "[\"0 bias=1\", \"10 push=0,3\"]");
  EXPECT_EQ(builtin_problems().make(s)->evaluate(walker, 11).measures.at("walks"), 4.0);
}

TEST(CpgBiped14, TheSixtySecondWalkerFallsFromASmallSidewaysPush) {
  // docs/papers/cpg.md: the walkers evolved without pushes are fragile; 5 N for 0.1 s to the
  // right at 20 s (0.5 N s, 7 cm/s on 7 kg) fells the 60 s walker within 2 s.
  auto s = walker_job(40);
  const auto walker = genome_file("cpg/genomes/pd_exact_60s.textproto");
  const auto undisturbed = builtin_problems().make(s)->evaluate(walker, 1);
  EXPECT_EQ(undisturbed.measures.at("fell"), 0.0);
  set_param(s, "modulation.schedules", "[\"20 push=0,-5\"]");
  const auto pushed = builtin_problems().make(s)->evaluate(walker, 1);
  EXPECT_EQ(pushed.measures.at("fell"), 1.0);
  EXPECT_LT(pushed.measures.at("time"), 22.0);
}

TEST(CpgBiped14, TheSteeringReflexTurnsTheRobotBackAndNeedsTheHipsYawFree) {
  const auto walker = genome_file("cpg/genomes/pd_exact_fast.textproto");
  auto s = exact_job(12);
  set_param(s, "joints.held", "[\"left_hip.2\", \"right_hip.2\", \"left_ankle.1\", \"left_ankle.2\", \"right_ankle.1\", \"right_ankle.2\"]");
  set_param(s, "joint_gains", "[{ key: \"hip3\" value: 0 }]");
  auto steered = s;
  set_param(steered, "steer_gain", "1");
  // Standing (bias 0) the robot faces forward within 2e-4 rad: the reflex changes next to
  // nothing, and turns the robot back, not further.
  auto stand = s, stand_steered = steered;
  set_param(stand, "modulation.bias_scale", "0");
  set_param(stand_steered, "modulation.bias_scale", "0");
  const auto a = builtin_problems().make(stand)->evaluate(walker, 1);
  const auto b = builtin_problems().make(stand_steered)->evaluate(walker, 1);
  ASSERT_LT(std::abs(a.measures.at("heading")), 1e-3);
  EXPECT_NEAR(b.fitness, a.fitness, 1e-3);
  EXPECT_LT(std::abs(b.measures.at("heading")), 0.75 * std::abs(a.measures.at("heading")));
  // Walking, the pelvis's heading wanders and the reflex changes the walk.
  const auto free_walk = builtin_problems().make(s)->evaluate(walker, 1);
  const auto steered_walk = builtin_problems().make(steered)->evaluate(walker, 1);
  ASSERT_GT(free_walk.measures.at("heading_mean_abs"), 0.05);
  EXPECT_NE(steered_walk.measures.at("distance"), free_walk.measures.at("distance"));
  // It needs angle mode and both hips' yaw free.
  set_param(steered, "joints.held", "[\"left_hip3\"]");
  expect_refused(steered, "problem.cpg_biped14.steer_gain: the steering reflex moves left_hip3, which joints.held holds");
  auto torque = spec(1.0);
  set_param(torque, "mode", "TORQUE");
  set_param(torque, "steer_gain", "1");
  expect_refused(torque, "steering reflex needs mode ANGLE");
}

TEST(CpgBiped14, TimeConstantScalingAtRunTimeSlowsTheJointOscillation) {
  auto s = supported(12.0);
  set_param(s, "modulation.schedules", "[\"6 time=1.5\"]");
  const auto dir = replay_dir("time");
  ASSERT_TRUE(builtin_problems().make(s)->write_replay(genome_of(unconnected()), 1, dir, "best"));
  const auto rows = read_rows(dir / "best_joints.csv");
  ASSERT_EQ(rows.size(), 2400u);
  const double before = mean_period(rows, 4, 2.0, 6.0);  // left ankle (the hip touches down noisily)
  const double after = mean_period(rows, 4, 7.5, 12.0);
  EXPECT_NEAR(before, 0.563, 0.05);  // the paper's half-centre period
  EXPECT_NEAR(after / before, 1.5, 0.1);
  const auto speed = read_rows(dir / "best_speed.csv");
  EXPECT_EQ(speed[1000][4], 1.0);  // time_scale column, t = 5 s
  EXPECT_EQ(speed[1300][4], 1.5);  // t = 6.5 s
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
}

TEST(CpgBiped14, SwitchingNetworksLowersTheBiasAndRampsItBackWhileTheJointsChangeTheirRhythm) {
  const auto dir = replay_dir("switch");
  std::filesystem::create_directories(dir);
  // The network switched to: the same unconnected CPGs, but every hip1 output fed to the
  // knee with weight 2 (connection group 2), which changes the knee's rhythm.
  std::vector<double> other = unconnected();
  for (int c = 8; c < 12; ++c) {
    other[static_cast<std::size_t>(c)] = 1.0;
    other[static_cast<std::size_t>(cpg::kPaper6Connections + c)] = (c % 2 == 0) ? 1.0 : -1.0;
  }
  {
    std::ofstream out(dir / "other.textproto");
    out << "real { values: [";
    for (std::size_t i = 0; i < other.size(); ++i) out << (i ? ", " : "") << other[i];
    out << "] }\n";
  }
  auto s = supported(10.0);
  set_param(s, "modulation.schedules", "[\"4 switch\"]");
  set_param(s, "modulation.switch_genome", "\"" + std::string((dir / "other.textproto").string()) + "\"");
  set_param(s, "modulation.switch_bias", "0.5");
  set_param(s, "modulation.switch_ramp", "2");
  ASSERT_TRUE(builtin_problems().make(s)->write_replay(genome_of(unconnected()), 1, dir, "switched"));
  auto plain = supported(10.0);
  ASSERT_TRUE(builtin_problems().make(plain)->write_replay(genome_of(unconnected()), 1, dir, "plain"));
  const auto switched = read_rows(dir / "switched_speed.csv");
  const auto joints = read_rows(dir / "switched_joints.csv");
  const auto unswitched = read_rows(dir / "plain_joints.csv");
  ASSERT_EQ(switched.size(), 2000u);
  ASSERT_EQ(joints.size(), 2000u);
  ASSERT_EQ(unswitched.size(), 2000u);
  EXPECT_EQ(switched[799][5], 0.0);          // network column: before t = 4 s
  EXPECT_EQ(switched[800][5], 1.0);          // after
  EXPECT_DOUBLE_EQ(switched[800][3], 0.5);   // bias lowered at the switch
  EXPECT_NEAR(switched[1000][3], 0.75, 1e-9);  // half-way back at 5 s
  EXPECT_DOUBLE_EQ(switched[1400][3], 1.0);  // back at 7 s
  // Identical before the switch, a different knee rhythm after it.
  EXPECT_EQ(joints[700][2], unswitched[700][2]);
  double difference = 0.0;
  for (std::size_t i = 1600; i < 2000; ++i) difference = std::max(difference, std::abs(joints[i][2] - unswitched[i][2]));
  EXPECT_GT(difference, 0.1);
  std::ifstream svg(dir / "switched_speed.svg");
  std::stringstream text;
  text << svg.rdbuf();
  EXPECT_NE(text.str().find(">switch</text>"), std::string::npos);
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
}

TEST(CpgBiped14, ScheduleErrorsNameTheOption) {
  auto s = spec(1.0);
  set_param(s, "modulation.schedules", "[\"2 switch\"]");
  expect_refused(s, "problem.cpg_biped14.modulation.schedules: 'switch' needs modulation.switch_genome");
  set_param(s, "modulation.switch_genome", "\"/nonexistent/genome.textproto\"");
  expect_refused(s, "problem.cpg_biped14.modulation.switch_genome: cannot read '/nonexistent/genome.textproto'");
  auto t = spec(1.0);
  set_param(t, "modulation.schedules", "[\"1 sprint\"]");
  expect_refused(t, "problem.cpg_biped14.modulation.schedules: event 1 ('1 sprint'): unknown action 'sprint'");
}

}  // namespace
}  // namespace evo::sim
