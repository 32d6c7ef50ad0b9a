// lgp.biped12 / lgp.biped26: stop rules, pushes, start poses and bad or wild genomes.
#include <gtest/gtest.h>

#include <numbers>

#include "algorithms/contracts.hpp"
#include "algorithms/representation.hpp"
#include "sim/gait_recording.hpp"
#include "sim/problems/detail/lgp_biped.hpp"
#include "tests/sim/problems/genome_files.hpp"
#include "tests/sim/problems/lgp_biped_support.hpp"

namespace evo::sim {
namespace {

// Holding still (every motor direction 0: the angles stay far below kappa) makes no
// progress, so the slow-progress rule (F + 1000) / t < 1.02 ends the run at t = 981 steps
// for F = 0 (a little earlier when the held feet creep back: F < 0).
TEST(LgpBiped26, StandingStillIsStoppedBySlowProgressNearStep981) {
  const auto problem = make("lgp.biped26");
  Code hold;
  hold.op(kIo, kIo, kAdd, kCalc);  // r26 = 2 * angle0: still inside the dead zone
  const Evaluation e = problem->evaluate(hold.genome, 1);
  EXPECT_EQ(measure(e, "end"), 4.0);
  const double steps = measure(e, "time") / 0.009;
  EXPECT_GE(steps, 960.0);  // F <= 0 (no progress, a slight creep back): t <= 981
  EXPECT_LE(steps, 981.0 + 1e-6);
  EXPECT_EQ(measure(e, "fell"), 0.0);
  EXPECT_NEAR(e.fitness, 0.0, 20.0);  // 980 steps of feet within 1 cm of their start
  // The rule itself: it held at the step before and fails at this one.
  EXPECT_LT((e.fitness + 1000) / std::round(steps), 1.02);
  EXPECT_NEAR(measure(e, "energy"), 0.0, 1e-9);
}

TEST(LgpBiped26, WithoutSlowProgressAHeldRobotStandsTheFull36Seconds) {
  const auto problem = make("lgp.biped26", "slow_progress: false");
  Code hold;
  hold.op(kIo, kIo, kAdd, kCalc);
  const Evaluation e = problem->evaluate(hold.genome, 1);
  EXPECT_EQ(measure(e, "end"), 1.0);
  EXPECT_NEAR(measure(e, "time"), 36.0, 1e-9);
  EXPECT_EQ(measure(e, "fell"), 0.0);
  EXPECT_LT(std::abs(measure(e, "distance")), 0.02);
  EXPECT_NEAR(e.fitness, 0.0, 160.0);  // 4000 steps x both feet within 2 cm of their start
}

TEST(LgpBiped26, TheEnergyBudgetEndsARunThatMovesEveryJoint) {
  // 0.1 + 0.1 = 0.2 > kappa in every calculation register: every motor runs at +speed.
  const auto problem = make("lgp.biped26", "stop { energy_budget: 1 } slow_progress: false");
  const Evaluation e = problem->evaluate(all_motors(kC1).genome, 1);
  EXPECT_EQ(measure(e, "end"), 3.0);
  EXPECT_GE(measure(e, "energy"), 1.0);
  EXPECT_LT(measure(e, "time"), 5.0);
}

TEST(LgpBiped26, ARigidRobotTravellingIsMeasuredAsCoastAndCoastStopEndsTheRun) {
  // examples/lgp-bipeds/genomes/hips_stage1_spin.textproto stalls both hips from 8 s on and
  // spins on its feet: the contact solution's artefact, 1.6 m of coast_travel.
  const proto::Genome spin = genome_file("lgp-bipeds/genomes/hips_stage1_spin.textproto");
  const Evaluation e = builtin_problems().make(hips_welded("step_share: 1"))->evaluate(spin, 1);
  EXPECT_NEAR(e.fitness, 2491.0240103038591, 1e-6);
  EXPECT_EQ(measure(e, "end"), 1.0);
  EXPECT_GT(measure(e, "coast_travel"), 1.5);
  const Evaluation stopped =
      builtin_problems().make(hips_welded("step_share: 1 stop { coast: true }"))->evaluate(spin, 1);
  EXPECT_EQ(measure(stopped, "end"), 6.0);
  EXPECT_NEAR(measure(stopped, "time"), 7.56, 1e-6);
  EXPECT_LT(stopped.fitness, 0.15 * e.fitness);
  EXPECT_LT(measure(stopped, "coast_travel"), 0.05);
  // The slide moves its hips all along (coast_travel under 2 mm), so stop.coast leaves it be.
  const proto::Genome slide = genome_file("lgp-bipeds/genomes/hips_stage1_slide.textproto");
  const Evaluation s = builtin_problems().make(hips_welded("stop { coast: true }"))->evaluate(slide, 1);
  EXPECT_NEAR(s.fitness, 5295.667290723477, 1e-6);
  EXPECT_LT(measure(s, "coast_travel"), 0.002);
  // A robot that stands does not coast either.
  Code hold;
  hold.op(kIo, kIo, kAdd, kCalc);
  const Evaluation held = builtin_problems().make(hips_welded("stop { coast: true }"))->evaluate(hold.genome, 1);
  EXPECT_EQ(measure(held, "end"), 4.0);  // eq. 5 stops a robot standing still
  EXPECT_LT(measure(held, "coast_travel"), 1e-3);
}

// The 26 s walk (examples/lgp-bipeds/genomes/hips_stage2_walk.textproto) evaluated
// under its phase-2 rules plus `extra`.
Evaluation walk_with(const std::string& extra) {
  static const proto::Genome walk = genome_file("lgp-bipeds/genomes/hips_stage2_walk.textproto");
  proto::ProblemSpec spec = hips_welded("step_share: 1 stop { coast: true stall_progress: 0.05 }");
  add_params(spec, extra);
  return builtin_problems().make(spec)->evaluate(walk, 1);
}

TEST(LgpBiped26, PushTrialsAverageThePlainRunWithPushedOnesThatCostTheFragileWalk) {
  const auto with = walk_with;
  const Evaluation plain = with({});
  // A push of 0 N s changes nothing: every trial is the plain run.
  const Evaluation soft = with("pushes { count: 2 impulse: 0 }");
  EXPECT_DOUBLE_EQ(soft.fitness, plain.fitness);
  EXPECT_DOUBLE_EQ(measure(soft, "plain_fitness"), plain.fitness);
  EXPECT_DOUBLE_EQ(measure(soft, "push_worst"), plain.fitness);
  EXPECT_EQ(measure(soft, "push_falls"), 0.0);
  // 10 N s (0.14 m/s for the 71 kg robot) at 7.2, 14.4, 21.6 and 28.8 s: the walk's own
  // measures stay the plain run's, the fitness is the mean of the five runs.
  const Evaluation pushed = with("pushes { count: 4 impulse: 10 }");
  EXPECT_DOUBLE_EQ(measure(pushed, "plain_fitness"), plain.fitness);
  EXPECT_DOUBLE_EQ(measure(pushed, "time"), measure(plain, "time"));
  EXPECT_NEAR(pushed.fitness, 1486.9612769589796, 1e-6);
  EXPECT_LT(measure(pushed, "push_worst"), 0.25 * plain.fitness);
  EXPECT_EQ(measure(pushed, "push_falls"), 3.0);
  // An absurd push (140 m/s) breaks nothing: every trial ends with a finite fitness.
  const Evaluation thrown = with("pushes { count: 4 impulse: 10000 }");
  EXPECT_TRUE(std::isfinite(thrown.fitness));
  EXPECT_GE(measure(thrown, "push_falls"), 3.0);
  for (const auto& [key, value] : std::vector<std::pair<std::string, std::string>>{
           {"count", "17"}, {"count", "-1"}, {"impulse", "-1"}}) {
    try {
      builtin_problems().make(hips_welded("pushes { " + key + ": " + value + " }"));
      ADD_FAILURE() << key << " = " << value << " was accepted";
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

TEST(LgpBiped26, TheWalkCurvesToTheRightAndHeadingStopEndsItOnceItHasTurnedTooFar) {
  const auto with = walk_with;
  // The 26 s walk turns right: at its end the torso faces 81 degrees off the forward axis.
  const Evaluation plain = with({});
  EXPECT_NEAR(measure(plain, "heading"), -81.297700601162873, 1e-6);
  EXPECT_NEAR(measure(plain, "lateral"), -0.19104126319611456, 1e-6);
  // stop.heading 60 ends it (end 9) at 15.0 s, as it turns past 60 degrees into a crab walk
  // (its torso swings between +21 and -48 degrees with the steps of the first 15 s).
  const Evaluation stopped = with("stop { heading: 60 }");
  EXPECT_EQ(measure(stopped, "end"), 9.0);
  EXPECT_NEAR(measure(stopped, "time"), 15.039, 1e-6);
  EXPECT_LT(measure(stopped, "heading"), -60.0);
  EXPECT_GT(measure(stopped, "heading"), -61.0);
  EXPECT_NEAR(stopped.fitness, 769.7565657762085, 1e-6);
  // At 180 degrees (a turn is at most that) it changes nothing; unset it is off.
  EXPECT_DOUBLE_EQ(with("stop { heading: 180 }").fitness, plain.fitness);
  for (const std::string bad : {"-1", "0", "181"}) {
    EXPECT_THROW(builtin_problems().make(hips_welded("stop { heading: " + bad + " }")), InvalidInput) << bad;
  }
}

TEST(LgpBiped26, ProgramsThatMakeInfAndNanDriveNoMotor) {
  // r26 = 0.001 / r0 (= 1e8, protected: r0 is 0), squared until inf; r27 = inf - inf = NaN.
  Code code;
  code.op(kC001, kIo, kDiv, kCalc);
  for (int i = 0; i < 6; ++i) code.op(kCalc, kCalc, kMul, kCalc);
  code.op(kCalc, kCalc, kSub, kCalc + 1);
  for (std::uint32_t j = 2; j < 26; ++j) code.op(kCalc + 1, kC01, kAdd, kCalc + j);
  const auto problem = make("lgp.biped26", "slow_progress: false stop { max_time: 3 }");
  const Evaluation e = problem->evaluate(code.genome, 1);
  EXPECT_EQ(measure(e, "end"), 1.0);
  EXPECT_EQ(measure(e, "blown_up"), 0.0);
  EXPECT_EQ(measure(e, "fell"), 0.0);
  EXPECT_NEAR(measure(e, "energy"), 0.0, 1e-9);
  EXPECT_TRUE(std::isfinite(e.fitness));
}

TEST(LgpBiped26, GenomesWithTheSameEffectiveProgramsHaveOneCanonicalFormAndEvaluateAlike) {
  const auto problem = make("lgp.biped26");
  // r26 = r0 * r0 (the left ankle's angle squared drives it), and the same after an intron:
  // r26 = r1 + r1, overwritten before it is read.
  Code plain, padded, other;
  plain.op(kIo, kIo, kMul, kCalc);
  padded.op(kIo + 1, kIo + 1, kAdd, kCalc).op(kIo, kIo, kMul, kCalc);
  other.op(kIo + 1, kIo + 1, kAdd, kCalc);
  proto::Genome a, b, c;
  ASSERT_TRUE(problem->canonical(plain.genome, a));
  ASSERT_TRUE(problem->canonical(padded.genome, b));
  ASSERT_TRUE(problem->canonical(other.genome, c));
  EXPECT_EQ(a.SerializeAsString(), b.SerializeAsString());
  EXPECT_NE(a.SerializeAsString(), c.SerializeAsString());
  Evaluation x = problem->evaluate(plain.genome, 1), y = problem->evaluate(padded.genome, 7);
  EXPECT_EQ(x.fitness, y.fitness);
  EXPECT_EQ(measure(x, "length"), 1.0);
  EXPECT_EQ(measure(y, "length"), 2.0);
  x.measures.erase("length");
  y.measures.erase("length");
  EXPECT_EQ(x.measures, y.measures);
  // A genome that does not decode is rejected as evaluate() rejects it.
  Code bad;
  bad.op(kIo, kIo, kMul, kIo);
  EXPECT_THROW(problem->canonical(bad.genome, a), InvalidInput);
}

TEST(LgpBiped26, GenomesWithOutOfRangeRegistersOrOpsAreRejectedNotRun) {
  const auto problem = make("lgp.biped26");
  Code bad_register;
  bad_register.op(80, kIo, kAdd, kCalc);
  try {
    problem->evaluate(bad_register.genome, 1);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& error) {
    EXPECT_NE(std::string(error.what()).find("genome.lgp.programs[0]"), std::string::npos) << error.what();
  }
  Code bad_op;
  bad_op.op(kIo, kIo, 9, kCalc);
  EXPECT_THROW(problem->evaluate(bad_op.genome, 1), InvalidInput);
  Code read_only_dst;
  read_only_dst.op(kIo, kIo, kAdd, kC1);
  EXPECT_THROW(problem->evaluate(read_only_dst.genome, 1), InvalidInput);
  proto::Genome not_lgp;
  not_lgp.mutable_real()->add_values(1.0);
  EXPECT_THROW(problem->evaluate(not_lgp, 1), InvalidInput);
}

TEST(LgpBiped26, RandomProgramsNeverCrashAndEvaluateTheSameForEverySeed) {
  const auto problem = make("lgp.biped26");
  proto::VariationSpec variation;
  variation.mutable_lgp();
  const auto representation = algorithms::make_representation(problem->schema(), variation);
  algorithms::Rng rng(5);
  for (int i = 0; i < 6; ++i) {
    const proto::Genome genome = representation->random_genome(rng);
    const Evaluation a = problem->evaluate(genome, 3);
    const Evaluation b = problem->evaluate(genome, 4 + static_cast<std::uint64_t>(i));  // any seed
    EXPECT_TRUE(std::isfinite(a.fitness));
    EXPECT_EQ(a.fitness, b.fitness);
    EXPECT_EQ(a.measures, b.measures);
    EXPECT_GE(measure(a, "effective_length"), 0.0);
    EXPECT_LE(measure(a, "effective_length"), measure(a, "length"));
  }
}

// examples/lgp-bipeds/biped12_crouch.textproto's problem: knees 90 degrees, hips and ankles -45.
proto::ProblemSpec crouched(const std::string& params = "") {
  proto::ProblemSpec spec = typed_spec(
      "lgp.biped12",
      "start_pose { angles { key: \"left_knee\" value: 90 } angles { key: \"right_knee\" value: 90 } "
      "angles { key: \"left_hip_pitch\" value: -45 } angles { key: \"right_hip_pitch\" value: -45 } "
      "angles { key: \"left_ankle_pitch\" value: -45 } angles { key: \"right_ankle_pitch\" value: -45 } }");
  add_params(spec, params);
  return spec;
}

// r(12 + d) = r10 + r10 - r10 = 128 (the left shoulder's start state) for the legs' pitch
// DOFs: the next state is the straight pose, and it stays there.
Code stand_up() {
  Code code;
  for (const std::uint32_t d : {1u, 2u, 3u, 6u, 7u, 8u}) code.op(10, 10, kAdd, 12 + d).op(12 + d, 10, kSub, 12 + d);
  return code;
}

TEST(LgpBiped12, TheEvaluationStartsFromTheStartPoseAndMeasuresFromIt) {
  const auto problem = builtin_problems().make(crouched());
  Code hold;
  hold.op(0, 0, kAdd, 12).op(12, 0, kSub, 12);  // r12 = the left ankle roll's own state
  const Evaluation e = problem->evaluate(hold.genome, 1);
  EXPECT_EQ(measure(e, "fell"), 0.0);
  EXPECT_NEAR(measure(e, "time"), 20.0, 1e-6);  // the 2 s of settling are not counted
  // The head starts at 0.85 of the straight pose's 0.300 m and stays there: eq. 1 gives 0.
  EXPECT_NEAR(measure(e, "head_height_start"), 0.2548, 0.001);
  EXPECT_NEAR(measure(e, "head_height"), measure(e, "head_height_start"), 1e-4);
  EXPECT_NEAR(e.fitness, 0.0, 1e-3);
  EXPECT_LT(measure(e, "energy"), 0.05);  // the settling's work is not counted
  // A replay's clock starts there too.
  GaitRecording recording(0.25);
  dynamic_cast<const detail::LgpBipedProblem&>(*problem).run(hold.genome, 1, &recording);
  ASSERT_GT(recording.size(), 2000u);
  EXPECT_NEAR(recording.time(0), 0.008, 1e-9);
  EXPECT_NEAR(recording.time(recording.size() - 1), 20.0, 1e-6);
  EXPECT_NEAR(recording.frame_time(0), 0.008, 1e-9);
  // The state registers start at the pose's set values: the program that holds the straight
  // pose (every state 128) stands the robot up.
  const auto& settings = dynamic_cast<const detail::LgpBipedProblem&>(*problem).settings();
  EXPECT_NEAR(settings.start_angles[2], 0.5 * std::numbers::pi, 1e-12);
  EXPECT_EQ(settings.start_angles[0], 0.0);
}

TEST(LgpBiped12, StandingUpFromTheCrouchScoresPaperTwosStandstillWhenMovesAreSynchronised) {
  // Paper II: "a value around 1.5 indicate a standstill". All joints arriving together keep
  // the torso upright on the way up: W (1 - 0.2548 / 0.300) = 1.51.
  const Evaluation synchronised =
      builtin_problems().make(crouched("synchronised_moves: true"))->evaluate(stand_up().genome, 1);
  EXPECT_EQ(measure(synchronised, "fell"), 0.0);
  EXPECT_NEAR(measure(synchronised, "head_height"), 0.300, 0.001);
  EXPECT_NEAR(synchronised.fitness, 1.51, 0.01);
  EXPECT_LT(std::abs(measure(synchronised, "distance")), 0.005);
  // Each servo at its own full speed: the hips and ankles are straight while the knees are
  // still half bent, and the robot falls over backwards.
  const Evaluation own_speed = builtin_problems().make(crouched())->evaluate(stand_up().genome, 1);
  EXPECT_EQ(measure(own_speed, "fell"), 1.0);
  EXPECT_LT(own_speed.fitness, -5.0);
  // Straight start: the same program holds the start pose, 0.
  const Evaluation straight = make("lgp.biped12", "synchronised_moves: true")->evaluate(stand_up().genome, 1);
  EXPECT_NEAR(straight.fitness, 0.0, 1e-3);
}

TEST(LgpBiped12, RestStopEndsAHeldPoseEarlyWithTheFitnessOfTheFullRun) {
  // Radian states: r(12 + d) = r0 - r0 = 0, the straight pose, for the legs' pitch DOFs; the
  // state map's fixed point from the first move on.
  Code stand;
  for (const std::uint32_t d : {1u, 2u, 3u, 6u, 7u, 8u}) stand.op(0, 0, kSub, 12 + d);
  const std::string radians = "servo_units: false synchronised_moves: true";
  const Evaluation full = builtin_problems().make(crouched(radians))->evaluate(stand.genome, 1);
  const Evaluation stopped =
      builtin_problems().make(crouched(radians + " rest_stop: true"))->evaluate(stand.genome, 1);
  EXPECT_EQ(measure(full, "end"), 1.0);
  EXPECT_NEAR(full.fitness, 1.51, 0.01);
  EXPECT_EQ(measure(stopped, "end"), 8.0);
  EXPECT_LT(measure(stopped, "time"), 2.0);  // up within 0.6 s, then 0.5 s at rest
  EXPECT_NEAR(stopped.fitness, full.fitness, 1e-6);
  // A cycle of two states never rests: the creep runs its 20 s with the same fitness.
  const Evaluation creep = make("lgp.biped12", "w: 1.5 rest_stop: true")
                               ->evaluate(genome_file("lgp-bipeds/genomes/biped12_w15_creep.textproto"), 1);
  EXPECT_EQ(measure(creep, "end"), 1.0);
  EXPECT_NEAR(creep.fitness, 0.98533287574244377, 1e-9);
}

TEST(LgpBiped12, TheCrouchedWorldsBestStandsUpAndWalksPastSuccessfulLocomotion) {
  // examples/lgp-bipeds/genomes/biped12_crouch_walk.textproto, from
  // examples/lgp-bipeds/biped12_crouch.textproto (seed 2, 20 980 evaluations).
  const proto::Genome walk = genome_file("lgp-bipeds/genomes/biped12_crouch_walk.textproto");
  const auto problem =
      builtin_problems().make(crouched("synchronised_moves: true servo_zero: 0 rest_stop: true"));
  const Evaluation e = problem->evaluate(walk, 1);
  EXPECT_NEAR(e.fitness, 3.8370555285487082, 1e-9);
  EXPECT_GT(e.fitness, 2.5);  // Paper II: "> 2.5 was successful locomotion behavior"
  EXPECT_EQ(measure(e, "fell"), 0.0);
  EXPECT_NEAR(measure(e, "time"), 20.0, 1e-6);
  EXPECT_EQ(measure(e, "state_period"), 2.0);
  // It walks: both feet step, most of their travel is made in swings, and it is upright.
  EXPECT_GE(measure(e, "steps_left"), 15.0);
  EXPECT_GE(measure(e, "steps_right"), 15.0);
  EXPECT_GT(measure(e, "swing_share"), 0.6);
  EXPECT_GT(measure(e, "distance"), 1.0);
  EXPECT_GT(measure(e, "head_height"), 0.30);
  EXPECT_EQ(measure(e, "coast_travel"), 0.0);
  // With each servo at its own full speed the same program falls within a second.
  const Evaluation own_speed =
      builtin_problems().make(crouched("servo_zero: 0 rest_stop: true"))->evaluate(walk, 1);
  EXPECT_EQ(measure(own_speed, "fell"), 1.0);
  EXPECT_LT(measure(own_speed, "time"), 1.0);
}

TEST(LgpBiped12, BadStartPosesAreRejectedNamingTheField) {
  const auto rejects = [](proto::ProblemSpec spec, const std::string& angle, const std::string& wanted) {
    if (!angle.empty()) add_params(spec, "start_pose { angles { " + angle + " } }");
    try {
      builtin_problems().make(spec);
      ADD_FAILURE() << "accepted: " << angle;
    } catch (const InvalidInput& error) {
      const std::string what = error.what();
      EXPECT_NE(what.find("problem.lgp_biped12.start_pose"), std::string::npos) << what;
      EXPECT_NE(what.find(wanted), std::string::npos) << what;
    }
  };
  const proto::ProblemSpec plain = crouched();
  rejects(plain, "key: \"tail\" value: 3", "angles[\"tail\"]: not a DOF of lgp-bipeds/models/biped12.model");
  rejects(plain, "key: \"left_knee\" value: 150", "limits");  // the knee bends -5..130 degrees
  rejects(plain, "key: \"left_knee\" value: nan", "limits");
  // A pose reached too fast to hold: the robot falls while it settles.
  rejects(crouched("start_pose { settle_time: 0.02 }"), "", "falls");
  // weld_held welds at 0, so it cannot hold a DOF of the pose elsewhere.
  proto::ProblemSpec welded =
      crouched("joints { driven: [\"left_hip_pitch\", \"right_hip_pitch\"] weld_held: true }");
  try {
    builtin_problems().make(welded);
    ADD_FAILURE() << "weld_held with a start pose on a welded DOF was accepted";
  } catch (const InvalidInput& error) {
    EXPECT_NE(std::string(error.what()).find("start_pose"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace evo::sim
