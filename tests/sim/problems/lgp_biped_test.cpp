// lgp.biped12 (Paper II) and lgp.biped26 (Paper III): scripted programs check every fitness
// term and termination rule; bad and numerically wild genomes are handled at the boundary.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "algorithms/contracts.hpp"
#include "algorithms/representation.hpp"
#include "sim/gait_recording.hpp"
#include "sim/problems/builtin.hpp"
#include "sim/problems/detail/lgp_biped.hpp"
#include "tests/sim/problems/genome_files.hpp"
#include "tests/sim/problems/typed_spec.hpp"

namespace evo::sim {
namespace {

using algorithms::Evaluation;

// Paper III's register numbers.
constexpr std::uint32_t kIo = 0, kCalc = 26, kC001 = 52, kC01 = 53, kC1 = 54;
constexpr std::uint32_t kAdd = 1, kSub = 2, kMul = 3, kDiv = 4;

std::unique_ptr<const algorithms::Problem> make(const std::string& name,
                                                const std::string& params = "") {
  return builtin_problems().make(typed_spec(name, params));
}

struct Code {
  proto::Genome genome;
  proto::LgpProgram* program;
  Code() : program(genome.mutable_lgp()->add_programs()) {}
  Code& op(std::uint32_t src1, std::uint32_t src2, std::uint32_t op, std::uint32_t dst) {
    for (const std::uint32_t x : {src1, src2, op, dst}) program->add_code(x);
    return *this;
  }
};

// Every calculation register of the closed-loop VRM set to `value_register` + `value_register`.
Code all_motors(std::uint32_t value_register, std::uint32_t op = kAdd) {
  Code code;
  for (std::uint32_t j = 0; j < 26; ++j) code.op(value_register, value_register, op, kCalc + j);
  return code;
}

double measure(const Evaluation& e, const std::string& key) {
  const auto it = e.measures.find(key);
  EXPECT_NE(it, e.measures.end()) << key;
  return it == e.measures.end() ? std::nan("") : it->second;
}

TEST(LgpBiped26, SchemaIsPaperThreesRegisterFile) {
  const auto problem = make("lgp.biped26");
  const proto::GenomeSchema schema = problem->schema();
  ASSERT_EQ(schema.kind(), proto::GenomeSchema::LGP);
  EXPECT_EQ(schema.lgp().io_registers(), 26u);
  EXPECT_EQ(schema.lgp().calculation_registers(), 26u);
  ASSERT_EQ(schema.lgp().constants_size(), 3);
  EXPECT_DOUBLE_EQ(schema.lgp().constants(0), 0.001);
  EXPECT_DOUBLE_EQ(schema.lgp().constants(2), 0.1);
  EXPECT_EQ(schema.lgp().sensor_registers(), 12u);
  EXPECT_EQ(schema.lgp().programs(), 1u);
  EXPECT_EQ(schema.lgp().max_length(), 1024u);
  EXPECT_EQ(make("lgp.biped26", "dual: true")->schema().lgp().programs(), 2u);
}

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

TEST(LgpBiped26, DrivingEveryJointMakesItFall) {
  const auto problem = make("lgp.biped26", "stop { energy_budget: 0 } slow_progress: false");
  const Evaluation e = problem->evaluate(all_motors(kC1).genome, 1);
  EXPECT_EQ(measure(e, "end"), 2.0);
  EXPECT_EQ(measure(e, "fell"), 1.0);
  EXPECT_LT(measure(e, "time"), 36.0);
  EXPECT_TRUE(std::isfinite(e.fitness));
}

TEST(LgpBiped26, OnlyTheActiveJointsMoveSoDrivingEveryMotorWithTheNeckAloneStands) {
  proto::ProblemSpec spec =
      typed_spec("lgp.biped26", "stop { energy_budget: 0 } slow_progress: false");
  const auto drive = [&](const std::string& joints) {
    spec.mutable_lgp_biped26()->mutable_joints()->clear_driven();
    add_params(spec, "joints { driven: [" + joints + "] }");
  };
  drive("\"neck_yaw\", \"neck\"");
  const Evaluation e = builtin_problems().make(spec)->evaluate(all_motors(kC1).genome, 1);
  EXPECT_EQ(measure(e, "fell"), 0.0);
  EXPECT_EQ(measure(e, "end"), 1.0);  // the whole 36 s
  EXPECT_GT(measure(e, "energy"), 0.0);  // the neck did turn
  drive("\"left_hip\", \"right_hip\"");
  const Evaluation hips = builtin_problems().make(spec)->evaluate(all_motors(kC1).genome, 1);
  EXPECT_GT(measure(hips, "energy"), measure(e, "energy"));
  drive("\"left_hip\", \"tail\"");
  try {
    builtin_problems().make(spec);
    ADD_FAILURE() << "an unknown joint was accepted";
  } catch (const InvalidInput& error) {
    EXPECT_NE(std::string(error.what()).find("\"tail\""), std::string::npos) << error.what();
  }
}

// The upper body of biped26_adult.model: every joint above the hips.
constexpr const char* kUpperBody =
    "welded: [\"waist_yaw\", \"waist\", \"left_shoulder\", \"left_elbow\", \"left_wrist\", "
    "\"right_shoulder\", \"right_elbow\", \"right_wrist\", \"neck_yaw\", \"neck\"]";

proto::ProblemSpec hips_welded(const std::string& params = "") {
  // examples/lgp_biped26_hips_welded.textproto's problem without its rules (step_share,
  // stop.coast), which the tests add where they need them.
  proto::ProblemSpec spec = typed_spec(
      "lgp.biped26",
      "joints { driven: [\"left_hip\", \"right_hip\"] weld_held: true } "
      "stop { energy_budget: 2560 } physics { stepper: EXACT }");
  add_params(spec, params);
  return spec;
}

TEST(LgpBiped26, WeldHeldWeldsEveryDofActiveJointsLeavesOutAndExactStandsWithoutCreep) {
  proto::ProblemSpec spec = hips_welded("slow_progress: false stop { energy_budget: 0 }");
  const auto problem = builtin_problems().make(spec);
  const auto& settings = dynamic_cast<const detail::LgpBipedProblem&>(*problem).settings();
  EXPECT_EQ(settings.world.method, StepMethod::kStandard);
  ASSERT_EQ(settings.options.welded_dofs.size(), 22u);  // 26 DOFs less the hips' 4
  for (const int d : settings.options.welded_dofs) EXPECT_TRUE(d < 4 || (d > 5 && d < 10) || d > 11) << d;
  Code hold;
  hold.op(kIo, kIo, kAdd, kCalc);
  const Evaluation held = problem->evaluate(hold.genome, 1);
  EXPECT_EQ(measure(held, "end"), 1.0);  // the whole 36 s
  EXPECT_EQ(measure(held, "fell"), 0.0);
  EXPECT_LT(std::abs(measure(held, "distance")), 1e-3);  // QuickStep's feet creep about 1 cm
  // Every motor driven: only the hips move, as in the servo-held world, and it stays finite.
  const Evaluation driven = problem->evaluate(all_motors(kC1).genome, 1);
  EXPECT_GT(measure(driven, "energy"), 0.0);
  EXPECT_TRUE(std::isfinite(driven.fitness));
  EXPECT_EQ(measure(driven, "blown_up"), 0.0);
  spec.mutable_lgp_biped26()->mutable_joints()->clear_driven();
  try {
    builtin_problems().make(spec);
    ADD_FAILURE() << "weld_held without driven joints was accepted";
  } catch (const InvalidInput& error) {
    EXPECT_NE(std::string(error.what()).find("problem.lgp_biped26.joints.weld_held: needs joints.driven"),
              std::string::npos) << error.what();
  }
}

TEST(LgpBiped26, WeldJointsWeldsTheUpperBodyAndLeavesTheLegsServoHeld) {
  proto::ProblemSpec spec = hips_welded("slow_progress: false stop { energy_budget: 0 }");
  spec.mutable_lgp_biped26()->mutable_joints()->set_weld_held(false);
  add_params(spec, std::string("joints { ") + kUpperBody + " }");
  const auto problem = builtin_problems().make(spec);
  const auto& settings = dynamic_cast<const detail::LgpBipedProblem&>(*problem).settings();
  const ArticulatedModel& model = settings.model;
  // waist_yaw, waist (2), shoulders (2 x 2), elbows, wrists, neck_yaw, neck (2): 14 DOFs.
  ASSERT_EQ(settings.options.welded_dofs.size(), 14u);
  for (const int d : settings.options.welded_dofs) {
    const std::string& name = model.dof_name[static_cast<std::size_t>(d)];
    EXPECT_TRUE(name.find("waist") == 0 || name.find("neck") == 0 || name.find("shoulder") != std::string::npos ||
                name.find("elbow") != std::string::npos || name.find("wrist") != std::string::npos)
        << name;
  }
  // 19 links (the paper's 22 bodies are their capsules and boxes): the 10 welded joints put
  // the abdomen, chest, arms, neck and head into the pelvis's body, 9 bodies in all (feet,
  // toes, shanks, thighs and the pelvis with the upper body).
  const BipedData data(model, settings.world, settings.options, 1);
  EXPECT_EQ(model.num_links(), 19u);
  EXPECT_EQ(data.num_bodies(), 9u);
  // Without commands the servo-held legs and the welded upper body stand the 36 s.
  Code hold;
  hold.op(kIo, kIo, kAdd, kCalc);
  const Evaluation held = problem->evaluate(hold.genome, 1);
  EXPECT_EQ(measure(held, "end"), 1.0);
  EXPECT_EQ(measure(held, "fell"), 0.0);
  EXPECT_LT(std::abs(measure(held, "distance")), 1e-3);
  for (const auto& [joints, error] : std::vector<std::pair<std::string, std::string>>{
           {"left_hip", "left_hip.1 is driven by the controller, not held"},
           {"left_tail", "the model has no joint or DOF \"left_tail\""}}) {
    spec.mutable_lgp_biped26()->mutable_joints()->clear_welded();
    spec.mutable_lgp_biped26()->mutable_joints()->add_welded(joints);
    try {
      builtin_problems().make(spec);
      ADD_FAILURE() << "welded " << joints << " was accepted";
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("problem.lgp_biped26.joints.welded: " + error), std::string::npos) << e.what();
    }
  }
}

TEST(LgpBiped26, StepShareKeepsOnlyTheTravelMadeInSwingsSoASlideScoresNothing) {
  // examples/genomes/lgp_biped26_hips_welded_slide.textproto drags its feet 0.93 m forward
  // without lifting either of them, then stands.
  const proto::Genome slide = genome_file("genomes/lgp_biped26_hips_welded_slide.textproto");
  const Evaluation e = builtin_problems().make(hips_welded())->evaluate(slide, 1);
  EXPECT_NEAR(e.fitness, 5295.667290723477, 1e-6);
  EXPECT_EQ(measure(e, "fell"), 0.0);
  EXPECT_EQ(measure(e, "end"), 1.0);
  EXPECT_NEAR(measure(e, "distance"), 0.930, 0.001);
  EXPECT_EQ(measure(e, "steps_left") + measure(e, "steps_right"), 0.0);
  EXPECT_EQ(measure(e, "swing_travel"), 0.0);
  EXPECT_EQ(measure(e, "swing_share"), 0.0);
  EXPECT_EQ(builtin_problems().make(hips_welded("step_share: 1"))->evaluate(slide, 1).fitness, 0.0);
  EXPECT_DOUBLE_EQ(builtin_problems().make(hips_welded("step_share: 0.5"))->evaluate(slide, 1).fitness,
                   0.5 * e.fitness);
}

TEST(LgpBiped26, ARigidRobotTravellingIsMeasuredAsCoastAndCoastStopEndsTheRun) {
  // examples/genomes/lgp_biped26_hips_welded_spin.textproto stalls both hips from 8 s on and
  // spins on its feet: the contact solution's artefact, 1.6 m of coast_travel.
  const proto::Genome spin = genome_file("genomes/lgp_biped26_hips_welded_spin.textproto");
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
  const proto::Genome slide = genome_file("genomes/lgp_biped26_hips_welded_slide.textproto");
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

TEST(LgpBiped26, TheHipsWeldedBestTakesNineFootstepsUprightAndStands) {
  // examples/genomes/lgp_biped26_hips_welded_steps.textproto under its job's rules.
  const proto::Genome steps = genome_file("genomes/lgp_biped26_hips_welded_steps.textproto");
  const auto problem = builtin_problems().make(hips_welded("step_share: 1 stop { coast: true }"));
  const Evaluation e = problem->evaluate(steps, 1);
  EXPECT_NEAR(e.fitness, 1941.4400531684309, 1e-6);
  EXPECT_EQ(measure(e, "end"), 1.0);  // the whole 36 s, no fall
  EXPECT_EQ(measure(e, "steps_left"), 7.0);
  EXPECT_EQ(measure(e, "steps_right"), 2.0);
  EXPECT_NEAR(measure(e, "distance"), 0.4166, 1e-3);
  EXPECT_GT(measure(e, "swing_share"), 0.6);
  EXPECT_LT(measure(e, "coast_travel"), 0.01);
  EXPECT_GT(measure(e, "head_height"), 0.99 * measure(e, "head_height_start"));
  // Without step_share the same run pays all of eq. 2: F / q.
  const Evaluation all = builtin_problems().make(hips_welded("stop { coast: true }"))->evaluate(steps, 1);
  EXPECT_NEAR(all.fitness * measure(e, "swing_share"), e.fitness, 1e-9 * e.fitness);
  // stall_progress: it slows from 5 s and stops at 8 s; at 10.3 s its feet have advanced
  // less than 5 cm in the last 5 s and the run ends (end 7), before the standing pays.
  const Evaluation stalled = builtin_problems()
                                 .make(hips_welded("step_share: 1 stop { coast: true stall_progress: 0.05 }"))
                                 ->evaluate(steps, 1);
  EXPECT_EQ(measure(stalled, "end"), 7.0);
  EXPECT_NEAR(measure(stalled, "time"), 10.314, 1e-6);
  EXPECT_NEAR(measure(stalled, "distance"), measure(e, "distance"), 1e-3);
  EXPECT_LT(stalled.fitness, 0.25 * e.fitness);
}

TEST(LgpBiped26, ThePhaseTwoBestWalksThirtyThreeFootstepsBeforeItSinks) {
  // examples/genomes/lgp_biped26_hips_welded_phase2_walk.textproto under its job's rules.
  const proto::Genome walk = genome_file("genomes/lgp_biped26_hips_welded_phase2_walk.textproto");
  const auto rules = hips_welded("step_share: 1 stop { coast: true stall_progress: 0.05 }");
  const Evaluation e = builtin_problems().make(rules)->evaluate(walk, 1);
  EXPECT_NEAR(e.fitness, 2105.6582973314016, 1e-6);
  EXPECT_EQ(measure(e, "end"), 7.0);
  EXPECT_NEAR(measure(e, "time"), 26.154, 1e-6);
  EXPECT_EQ(measure(e, "steps_left"), 24.0);
  EXPECT_EQ(measure(e, "steps_right"), 9.0);
  EXPECT_NEAR(measure(e, "distance"), 1.027, 1e-3);
  EXPECT_GT(measure(e, "swing_share"), 0.5);
  EXPECT_LT(measure(e, "coast_travel"), 0.01);
  // Without the stall rule the same walk ends 9 ms later by a fall.
  auto no_stall = rules;
  no_stall.mutable_lgp_biped26()->mutable_stop()->clear_stall_progress();
  const Evaluation fell = builtin_problems().make(no_stall)->evaluate(walk, 1);
  EXPECT_EQ(measure(fell, "end"), 2.0);
  EXPECT_NEAR(measure(fell, "time"), 26.163, 1e-6);
}

// The 26 s walk (examples/genomes/lgp_biped26_hips_welded_phase2_walk.textproto) evaluated
// under its phase-2 rules plus `extra`.
Evaluation walk_with(const std::string& extra) {
  static const proto::Genome walk = genome_file("genomes/lgp_biped26_hips_welded_phase2_walk.textproto");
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

TEST(LgpBiped26, AMirroredControllerMovesTheLegsAsMirrorImagesOfEachOther) {
  // A program that drives the left hip alone: pitch (DOF 4) and roll (DOF 5) at +1 (0.1 + 0.1
  // is above kappa); the right hip's registers keep its angles (0), so it holds.
  Code code;
  code.op(kC1, kC1, kAdd, kCalc + 4).op(kC1, kC1, kAdd, kCalc + 5);
  const auto recorded = [&](bool mirror) {
    const auto problem = builtin_problems().make(hips_welded(
        std::string("mirror: ") + (mirror ? "true" : "false") + " stop { max_time: 1 } slow_progress: false"));
    GaitRecording recording(0.25);
    const Evaluation e = dynamic_cast<const detail::LgpBipedProblem&>(*problem).run(code.genome, 1, &recording);
    return std::pair{e, std::move(recording)};
  };
  // The largest gap between the left foot and the mirror image of the right one, and the
  // largest lateral travel of the left foot.
  const auto asymmetry = [](const GaitRecording& r) {
    double worst = 0.0;
    for (std::size_t i = 0; i < r.size(); ++i) {
      const Vec3& l = r.foot(Side::kLeft, i);
      const Vec3& rt = r.foot(Side::kRight, i);
      worst = std::max({worst, std::abs(l[0] - rt[0]), std::abs(l[1] + rt[1]), std::abs(l[2] - rt[2])});
    }
    return worst;
  };
  const auto travel = [](const GaitRecording& r) {
    return std::abs(r.foot(Side::kLeft, r.size() - 1)[1] - r.foot(Side::kLeft, 0)[1]);
  };
  const auto [plain, plain_path] = recorded(false);
  const auto [mirrored, mirrored_path] = recorded(true);
  // As it is only the left leg moves; mirrored the right hip does the same, reflected.
  EXPECT_GT(travel(plain_path), 0.01);
  EXPECT_GT(asymmetry(plain_path), 0.01);
  EXPECT_GT(travel(mirrored_path), 0.01);
  EXPECT_LT(asymmetry(mirrored_path), 1e-6);
  EXPECT_NEAR(measure(mirrored, "heading"), 0.0, 1e-4);  // a symmetric motion does not turn
  // Two program runs per control step (eta 5 steps of 9 ms) instead of one.
  const auto control_steps = [](const Evaluation& e) { return std::ceil(std::round(measure(e, "time") / 0.009) / 5.0); };
  EXPECT_EQ(measure(plain, "program_runs"), control_steps(plain));
  EXPECT_EQ(measure(mirrored, "program_runs"), 2.0 * control_steps(mirrored));
  // Paper II's open-loop controller has no mirrored form: lgp.biped12 has no such parameter.
  EXPECT_EQ(proto::LgpBiped12Params::descriptor()->FindFieldByName("mirror"), nullptr);
}

TEST(LgpBiped26, TheMirroredBestWalksTheThirtySixSecondsButCurvesBack) {
  // examples/genomes/lgp_biped26_hips_welded_mirror_walk.textproto under its job's rules
  // (examples/lgp_biped26_hips_welded_mirror.textproto).
  const proto::Genome walk = genome_file("genomes/lgp_biped26_hips_welded_mirror_walk.textproto");
  const Evaluation e =
      builtin_problems().make(hips_welded("step_share: 1 stop { coast: true } mirror: true"))->evaluate(walk, 1);
  EXPECT_NEAR(e.fitness, 7457.0356223905255, 1e-6);
  EXPECT_EQ(measure(e, "end"), 1.0);  // the time limit: no fall, budget left
  EXPECT_NEAR(measure(e, "time"), 36.0, 1e-6);
  EXPECT_EQ(measure(e, "fell"), 0.0);
  EXPECT_EQ(measure(e, "steps_left"), 25.0);
  EXPECT_EQ(measure(e, "steps_right"), 24.0);
  EXPECT_EQ(measure(e, "swing_share"), 1.0);
  EXPECT_GT(measure(e, "head_height"), 0.9 * measure(e, "head_height_start"));
  EXPECT_NEAR(measure(e, "max_speed"), 0.1153, 1e-3);  // Paper III's best: 5.37 cm/s
  // It has turned about and walked back: 0.22 m ahead at the end.
  EXPECT_GT(std::abs(measure(e, "heading")), 170.0);
  EXPECT_NEAR(measure(e, "distance"), 0.2173, 1e-3);
  // Without the mirror the same program is another, falling gait.
  const Evaluation plain =
      builtin_problems().make(hips_welded("step_share: 1 stop { coast: true }"))->evaluate(walk, 1);
  EXPECT_LT(plain.fitness, 0.5 * e.fitness);
}

TEST(LgpBiped26, TheMirroredPhaseTwoBestWalksThreePointFourMetresNearTheLine) {
  // examples/genomes/lgp_biped26_hips_welded_mirror_phase2_walk.textproto under its job's
  // rules (examples/lgp_biped26_hips_welded_mirror_phase2.textproto).
  const proto::Genome walk = genome_file("genomes/lgp_biped26_hips_welded_mirror_phase2_walk.textproto");
  proto::ProblemSpec rules =
      hips_welded("step_share: 1 stop { coast: true stall_progress: 0.05 heading: 60 } mirror: true");
  const Evaluation e = builtin_problems().make(rules)->evaluate(walk, 1);
  EXPECT_NEAR(e.fitness, 4755.0715990131994, 1e-6);
  EXPECT_EQ(measure(e, "end"), 9.0);  // it has turned 60 degrees
  EXPECT_NEAR(measure(e, "time"), 33.723, 1e-6);
  EXPECT_EQ(measure(e, "fell"), 0.0);
  EXPECT_NEAR(measure(e, "distance"), 3.385, 1e-3);  // Paper III's best: 1.93 m in 36 s
  EXPECT_LT(std::abs(measure(e, "lateral")), 0.35);
  EXPECT_EQ(measure(e, "steps_left"), 32.0);
  EXPECT_EQ(measure(e, "steps_right"), 24.0);
  EXPECT_NEAR(measure(e, "max_speed"), 0.1512, 1e-3);
  // Without stop.heading it walks on to 3.58 m and falls at 35.4 s.
  rules.mutable_lgp_biped26()->mutable_stop()->clear_heading();
  const Evaluation on = builtin_problems().make(rules)->evaluate(walk, 1);
  EXPECT_EQ(measure(on, "fell"), 1.0);
  EXPECT_NEAR(measure(on, "time"), 35.424, 1e-6);
  EXPECT_NEAR(measure(on, "distance"), 3.581, 1e-3);
}

// The mirrored jobs' problem (examples/lgp_biped26_*mirror*.textproto): the hips alone driven,
// EXACT, mirror, step_share, stop.coast, stop.stall_progress 0.05 and stop.heading `heading`; the
// other DOFs welded (kLegs, weld_held), the upper body welded and the legs servo-held
// (kUpper, joints.welded kUpperBody) or every one servo-held (kNone).
enum class Welds { kLegs, kUpper, kNone };
proto::ProblemSpec mirrored(Welds welds, double heading) {
  proto::ProblemSpec spec = hips_welded("step_share: 1 stop { coast: true stall_progress: 0.05 } mirror: true");
  spec.mutable_lgp_biped26()->mutable_stop()->set_heading(heading);
  if (welds != Welds::kLegs) spec.mutable_lgp_biped26()->mutable_joints()->set_weld_held(false);
  if (welds == Welds::kUpper) add_params(spec, std::string("joints { ") + kUpperBody + " }");
  return spec;
}

// `spec` run on for 20 minutes: no energy budget, eq. 5 or stops (the robot, welds and
// mirror kept).
proto::ProblemSpec run_on(proto::ProblemSpec spec) {
  const proto::Joints joints = spec.lgp_biped26().joints();
  spec.clear_lgp_biped26();
  *spec.mutable_lgp_biped26()->mutable_joints() = joints;
  add_params(spec, "stop { energy_budget: 0 max_time: 1200 } physics { stepper: EXACT } step_share: 1 "
                   "mirror: true slow_progress: false");
  return spec;
}

TEST(LgpBiped26, TheMirroredHeading45BestWalksTheThirtySixSecondsNearTheLine) {
  // examples/genomes/lgp_biped26_hips_welded_mirror_phase2_heading45_walk.textproto under its
  // job's rules (examples/lgp_biped26_hips_welded_mirror_phase2_heading45.textproto).
  const proto::Genome walk = genome_file("genomes/lgp_biped26_hips_welded_mirror_phase2_heading45_walk.textproto");
  const Evaluation e = builtin_problems().make(mirrored(Welds::kLegs, 45))->evaluate(walk, 1);
  EXPECT_NEAR(e.fitness, 4862.5287903567978, 1e-6);
  EXPECT_EQ(measure(e, "end"), 1.0);  // the whole 36 s
  EXPECT_EQ(measure(e, "fell"), 0.0);
  EXPECT_NEAR(measure(e, "distance"), 3.783, 1e-3);  // Paper III's best: 1.93 m in 36 s
  EXPECT_LT(std::abs(measure(e, "lateral")), 0.45);
  EXPECT_LT(std::abs(measure(e, "heading")), 45.0);
  EXPECT_EQ(measure(e, "steps_left"), 28.0);
  EXPECT_EQ(measure(e, "steps_right"), 28.0);
  EXPECT_NEAR(measure(e, "max_speed"), 0.1343, 1e-3);  // Paper III's: 5.37 cm/s
  // Run on without budget, eq. 5 or stops, it falls at 38.3 s.
  const Evaluation on = builtin_problems().make(run_on(mirrored(Welds::kLegs, 45)))->evaluate(walk, 1);
  EXPECT_EQ(measure(on, "fell"), 1.0);
  EXPECT_NEAR(measure(on, "time"), 38.322, 1e-6);
}

TEST(LgpBiped26, TheServoHeldLegsBestWalksTheThirtySixSecondsUpright) {
  // examples/genomes/lgp_biped26_legs_mirror_phase3_walk.textproto under its job's rules
  // (examples/lgp_biped26_legs_mirror_phase3.textproto): knees, ankles and toes servo-held.
  const proto::Genome walk = genome_file("genomes/lgp_biped26_legs_mirror_phase3_walk.textproto");
  const proto::ProblemSpec spec = mirrored(Welds::kUpper, 45);
  const Evaluation e = builtin_problems().make(spec)->evaluate(walk, 1);
  EXPECT_NEAR(e.fitness, 3143.9586726895177, 1e-6);
  EXPECT_EQ(measure(e, "end"), 1.0);  // the whole 36 s
  EXPECT_EQ(measure(e, "fell"), 0.0);
  EXPECT_GT(measure(e, "head_height"), 1.7);  // of 1.75 m: upright
  EXPECT_NEAR(measure(e, "distance"), 2.173, 1e-3);  // Paper III's best: 1.93 m in 36 s
  EXPECT_EQ(measure(e, "steps_left"), 21.0);
  EXPECT_EQ(measure(e, "steps_right"), 14.0);
  EXPECT_NEAR(measure(e, "max_speed"), 0.0922, 1e-3);  // Paper III's: 5.37 cm/s
  // On the welded legs it came from the same program is another walk: it turns past 45
  // degrees at 26.8 s (F 729).
  const Evaluation welded = builtin_problems().make(mirrored(Welds::kLegs, 45))->evaluate(walk, 1);
  EXPECT_EQ(measure(welded, "end"), 9.0);
  EXPECT_NEAR(measure(welded, "time"), 26.793, 1e-6);
  EXPECT_LT(welded.fitness, 0.3 * e.fitness);
  // Run on without budget, eq. 5 or stops, it falls at 53.1 s.
  const Evaluation on = builtin_problems().make(run_on(spec))->evaluate(walk, 1);
  EXPECT_EQ(measure(on, "fell"), 1.0);
  EXPECT_NEAR(measure(on, "time"), 53.064, 1e-6);
  EXPECT_NEAR(measure(on, "distance"), 3.499, 1e-3);
}

TEST(LgpBiped26, ThePaperIIIRobotsMirroredBestWalksTheThirtySixSecondsUpright) {
  // examples/genomes/lgp_biped26_hips_mirror_phase4_walk.textproto under its job's rules
  // (examples/lgp_biped26_hips_mirror_phase4.textproto): every joint but the hips servo-held.
  const proto::Genome walk = genome_file("genomes/lgp_biped26_hips_mirror_phase4_walk.textproto");
  const proto::ProblemSpec spec = mirrored(Welds::kNone, 45);
  const auto problem = builtin_problems().make(spec);
  const auto& settings = dynamic_cast<const detail::LgpBipedProblem&>(*problem).settings();
  EXPECT_TRUE(settings.options.welded_dofs.empty());
  const Evaluation e = problem->evaluate(walk, 1);
  EXPECT_NEAR(e.fitness, 1700.0241505783113, 1e-6);
  EXPECT_EQ(measure(e, "end"), 1.0);  // the whole 36 s
  EXPECT_EQ(measure(e, "fell"), 0.0);
  EXPECT_GT(measure(e, "head_height"), 1.7);  // of 1.75 m: upright
  EXPECT_NEAR(measure(e, "distance"), 1.706, 1e-3);  // Paper III's best: 1.93 m in 36 s
  EXPECT_EQ(measure(e, "steps_left"), 27.0);
  EXPECT_EQ(measure(e, "steps_right"), 29.0);
  EXPECT_NEAR(measure(e, "max_speed"), 0.0692, 1e-3);  // Paper III's: 5.37 cm/s
  // Run on without budget, eq. 5 or stops, it falls at 36.7 s.
  const Evaluation on = builtin_problems().make(run_on(spec))->evaluate(walk, 1);
  EXPECT_EQ(measure(on, "fell"), 1.0);
  EXPECT_NEAR(measure(on, "time"), 36.738, 1e-6);
}

TEST(LgpBiped26, AtHalfTheMotorSpeedEveryJointDrivenFallsLater) {
  const Evaluation full = make("lgp.biped26", "stop { energy_budget: 0 } slow_progress: false")
                              ->evaluate(all_motors(kC1).genome, 1);
  const Evaluation half =
      make("lgp.biped26", "stop { energy_budget: 0 } slow_progress: false servos { speed_scale: 0.5 }")
          ->evaluate(all_motors(kC1).genome, 1);
  EXPECT_EQ(measure(half, "fell"), 1.0);
  EXPECT_GT(measure(half, "time"), 1.3 * measure(full, "time"));
  try {
    make("lgp.biped12", "servos { speed_scale: 0 }");
    ADD_FAILURE() << "a zero speed scale was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("problem.lgp_biped12.servos.speed_scale: 0 is outside"),
              std::string::npos) << e.what();
  }
}

TEST(LgpBiped26, FrictionSetsTheFloorsMuAndChangesTheWalk) {
  const auto slippery = make("lgp.biped26", "stop { energy_budget: 0 } slow_progress: false physics { friction: 0.05 }");
  EXPECT_DOUBLE_EQ(
      dynamic_cast<const detail::LgpBipedProblem&>(*slippery).settings().world.contact.friction,
      0.05);
  const Evaluation grippy = make("lgp.biped26", "stop { energy_budget: 0 } slow_progress: false")
                                ->evaluate(all_motors(kC1).genome, 1);
  const Evaluation slid = slippery->evaluate(all_motors(kC1).genome, 1);
  EXPECT_TRUE(std::isfinite(slid.fitness));
  EXPECT_NE(measure(slid, "distance"), measure(grippy, "distance"));
  for (const char* problem : {"lgp.biped26", "lgp.biped12"}) {
    try {
      make(problem, "physics { friction: 0 }");
      ADD_FAILURE() << problem << ": a floor without friction was accepted";
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("friction"), std::string::npos) << e.what();
    }
  }
}

// B1 bends the left elbow (DOF 17) for 0.5 s, B2 leaves its register alone. With the
// paper's loading the register then holds the elbow's angle, past kappa, so the elbow
// goes on bending to its limit; started at 0 the register holds the joint still.
TEST(LgpBiped26, AnUnwrittenRegisterKeepsAJointPastKappaMovingUnlessItStartsAtZero) {
  constexpr std::uint32_t kLeftElbow = 17;
  Code code;
  code.op(kC1, kC1, kAdd, kCalc + kLeftElbow);
  auto* b2 = code.genome.mutable_lgp()->add_programs();
  for (const std::uint32_t x : {kCalc, kC001, kMul, kCalc}) b2->add_code(x);  // the toe holds
  const std::string params =
      "dual: true dual_switch_time: 0.5 stop { max_time: 2 energy_budget: 0 } slow_progress: false";
  const Evaluation loaded = make("lgp.biped26", params)->evaluate(code.genome, 1);
  const Evaluation zero =
      make("lgp.biped26", params + " calculation_angles: false")->evaluate(code.genome, 1);
  EXPECT_EQ(measure(loaded, "fell"), 0.0);
  EXPECT_EQ(measure(zero, "fell"), 0.0);
  EXPECT_GT(measure(zero, "energy"), 0.0);
  EXPECT_GT(measure(loaded, "energy"), 1.5 * measure(zero, "energy"));
}

// The fitness is eq. 2 exactly: the per-step sum of both feet's forward displacements, as
// recorded in the replay's CSV; the footstep penalty divides it by sqrt(steps).
TEST(LgpBiped26, FitnessIsTheSumOfFeetProgressAndThePenaltyDividesBySqrtSteps) {
  // A few joints in motion: the hips' pitch (DOFs 4 and 10) forward, the rest held.
  Code code;
  code.op(kC1, kC1, kAdd, kCalc + 4).op(kC1, kC1, kSub, kCalc + 10);
  const auto problem = make("lgp.biped26", "stop { energy_budget: 0 max_time: 6 } slow_progress: false");
  const Evaluation e = problem->evaluate(code.genome, 2);
  const auto dir = std::filesystem::temp_directory_path() / ("evo-lgp-test-" + std::to_string(::getpid()));
  ASSERT_TRUE(problem->write_replay(code.genome, 2, dir, "replay"));
  // The start positions: a fresh robot of the same model.
  const auto& settings = dynamic_cast<const detail::LgpBipedProblem&>(*problem).settings();
  const BipedData fresh(settings.model, settings.world, settings.options, 2);
  const double start = fresh.foot_position(Side::kLeft)[0] + fresh.foot_position(Side::kRight)[0];
  std::ifstream csv(dir / "replay.csv");
  std::string line;
  std::getline(csv, line);
  double sum = 0;
  int rows = 0;
  while (std::getline(csv, line)) {
    std::vector<double> v;
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 12u);  // ..., fitness, torso_heading
    sum += v[2] + v[5] - start;  // forward is +x in the model
    ++rows;
  }
  EXPECT_EQ(rows, static_cast<int>(std::lround(measure(e, "time") / 0.009)));
  EXPECT_GT(std::abs(e.fitness), 1.0);  // the feet did move
  EXPECT_NEAR(sum, e.fitness, 1e-3 + 1e-5 * std::abs(e.fitness));
  std::ifstream svg(dir / "replay.svg");
  std::stringstream picture;
  picture << svg.rdbuf();
  EXPECT_NE(picture.str().find("<path"), std::string::npos);
  EXPECT_NE(picture.str().find("feet heights"), std::string::npos);
  std::ifstream json(dir / "replay.json");
  std::stringstream text;
  text << json.rdbuf();
  EXPECT_NE(text.str().find("\"fitness\":"), std::string::npos);
  std::filesystem::remove_all(dir);

  const auto penalised = make("lgp.biped26", "stop { energy_budget: 0 max_time: 6 } slow_progress: false footstep_penalty: true");
  const Evaluation p = penalised->evaluate(code.genome, 2);
  const double steps = measure(e, "steps_left") + measure(e, "steps_right");
  EXPECT_DOUBLE_EQ(p.fitness, e.fitness / std::sqrt(std::max(1.0, steps)));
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

TEST(LgpBiped12, StandingStillScoresNearZeroAndFitnessFollowsEquationOne) {
  const auto problem = make("lgp.biped12", "servo_units: false");
  EXPECT_EQ(problem->schema().lgp().io_registers(), 12u);
  EXPECT_EQ(problem->schema().lgp().calculation_registers(), 12u);
  // Radian states: r12 = r0 * r0: joint 0's target stays 0 (the start pose), the others
  // keep theirs.
  Code hold;
  hold.op(0, 0, kMul, 12);
  const Evaluation e = problem->evaluate(hold.genome, 1);
  EXPECT_EQ(measure(e, "fell"), 0.0);
  EXPECT_NEAR(measure(e, "time"), 20.0, 1e-9);
  EXPECT_NEAR(e.fitness, 0.0, 0.05);
  const double w = 10.0;
  EXPECT_NEAR(e.fitness,
              w * (1.0 - measure(e, "head_height_start") / measure(e, "head_height")) +
                  2.0 * measure(e, "distance"),
              1e-9);
}

TEST(LgpBiped12, ATargetStateBeyondTheLimitsIsClampedAndTheRobotFallsOrEndsFinite) {
  const auto problem = make("lgp.biped12");
  // Every target = 0.1 / 0.0 protected = 1e8 rad: clamped to the upper limits.
  Code wild;
  for (std::uint32_t j = 0; j < 12; ++j) wild.op(0, 0, kDiv, 12 + j);
  const Evaluation e = problem->evaluate(wild.genome, 1);
  EXPECT_EQ(measure(e, "blown_up"), 0.0);
  EXPECT_TRUE(std::isfinite(e.fitness));
}

// Paper II's integer state registers: servo set values, 128 = the start pose.
TEST(LgpBiped12, ServoUnitStatesAreRoundedIntegersClampedToTheJointLimits) {
  const auto problem = make("lgp.biped12");
  const auto& settings = dynamic_cast<const detail::LgpBipedProblem&>(*problem).settings();
  ASSERT_TRUE(settings.servo_units);
  EXPECT_EQ(settings.servo_zero, 128.0);
  const double unit = std::numbers::pi / 255.0;
  EXPECT_NEAR(settings.servo_rad_per_unit, unit, 1e-15);
  // DOF 0, left ankle roll, limits +-30 degrees = +-42.5 units: set values 86 .. 170.
  auto next = detail::next_open_loop_state(settings, 0, 150.4, 128.0, 0.0);
  EXPECT_EQ(next.state, 150.0);
  EXPECT_NEAR(next.target, 22.0 * unit, 1e-12);
  next = detail::next_open_loop_state(settings, 0, 128.0 + 128.0, 128.0, 0.0);
  EXPECT_EQ(next.state, 170.0);
  EXPECT_NEAR(next.target, 42.0 * unit, 1e-12);
  next = detail::next_open_loop_state(settings, 0, 1e8, 128.0, 0.0);
  EXPECT_EQ(next.state, 170.0);
  next = detail::next_open_loop_state(settings, 0, -3.0, 128.0, 0.0);
  EXPECT_EQ(next.state, 86.0);
  EXPECT_NEAR(next.target, -42.0 * unit, 1e-12);
  // DOF 10, left shoulder, limits -90 .. 150 degrees: the servo's range [0, 255] binds.
  EXPECT_EQ(detail::next_open_loop_state(settings, 10, 1e8, 128.0, 0.0).state, 255.0);
  EXPECT_EQ(detail::next_open_loop_state(settings, 10, -1e8, 128.0, 0.0).state, 1.0);
  // A non-finite output keeps the state and the target.
  next = detail::next_open_loop_state(settings, 0, std::nan(""), 140.0, 0.2);
  EXPECT_EQ(next.state, 140.0);
  EXPECT_EQ(next.target, 0.2);
}

TEST(LgpBiped12, SignedSetValuesPutTheStraightPoseAtZero) {
  const auto problem = make("lgp.biped12", "servo_zero: 0");
  const auto& settings = dynamic_cast<const detail::LgpBipedProblem&>(*problem).settings();
  EXPECT_EQ(settings.servo_zero, 0.0);
  const double unit = std::numbers::pi / 255.0;
  // The left ankle roll's +-42.5 units: -42 .. 42; x - x = 0 is angle 0.
  EXPECT_EQ(detail::next_open_loop_state(settings, 0, 0.0, 0.0, 0.0).target, 0.0);
  EXPECT_EQ(detail::next_open_loop_state(settings, 0, 22.4, 0.0, 0.0).state, 22.0);
  EXPECT_NEAR(detail::next_open_loop_state(settings, 0, 22.4, 0.0, 0.0).target, 22.0 * unit, 1e-12);
  EXPECT_EQ(detail::next_open_loop_state(settings, 0, -1e8, 0.0, 0.0).state, -42.0);
  // The left shoulder's -90 .. 150 degrees within the servo's [-128, 127].
  EXPECT_EQ(detail::next_open_loop_state(settings, 10, 1e8, 0.0, 0.0).state, 127.0);
  EXPECT_EQ(detail::next_open_loop_state(settings, 10, -1e8, 0.0, 0.0).state, -127.0);
  // The straight start state is all 0, which r0 - r0 keeps: the robot stands still.
  Code hold;
  hold.op(0, 0, kSub, 12);
  EXPECT_NEAR(problem->evaluate(hold.genome, 1).fitness, 0.0, 1e-3);
}

TEST(LgpBiped12, RadianStatesAreClampedToTheLimitsNotRounded) {
  const auto problem = make("lgp.biped12", "servo_units: false");
  const auto& settings = dynamic_cast<const detail::LgpBipedProblem&>(*problem).settings();
  ASSERT_FALSE(settings.servo_units);
  auto next = detail::next_open_loop_state(settings, 0, 0.1234, 0.0, 0.0);
  EXPECT_EQ(next.state, 0.1234);
  EXPECT_EQ(next.target, 0.1234);
  EXPECT_NEAR(detail::next_open_loop_state(settings, 0, 1e8, 0.0, 0.0).state, 30.0 * std::numbers::pi / 180.0, 1e-9);
}

TEST(LgpBiped12, InServoUnitsTheStartStateIsTheCentreSoAHoldingProgramStandsStill) {
  const auto problem = make("lgp.biped12");
  // r12 = r0 + r0 = 256, r12 = r12 - r0 = 128: every state stays at the start pose.
  Code hold;
  hold.op(0, 0, kAdd, 12).op(12, 0, kSub, 12);
  const Evaluation e = problem->evaluate(hold.genome, 1);
  EXPECT_EQ(measure(e, "fell"), 0.0);
  EXPECT_NEAR(measure(e, "time"), 20.0, 1e-9);
  EXPECT_NEAR(e.fitness, 0.0, 0.05);
  // Every move is reached at once: one program run per step.
  EXPECT_NEAR(measure(e, "program_runs"), 2500.0, 1.0);
  // r12 = r0 - r0 = 0: the left ankle roll's target leaves the start pose (to -42 units),
  // so the robot no longer stands still, unlike the same program on radian states.
  Code drop;
  drop.op(0, 0, kSub, 12);
  const Evaluation moved = problem->evaluate(drop.genome, 1);
  const Evaluation held = make("lgp.biped12", "servo_units: false")->evaluate(drop.genome, 1);
  EXPECT_NEAR(held.fitness, 0.0, 0.05);
  EXPECT_GT(std::abs(moved.fitness - held.fitness) + measure(moved, "fell"), 0.01);
}

TEST(LgpBiped12, TheWOnePointFiveBestCreepsForwardInATwoStateCycleWithoutAFall) {
  // examples/genomes/lgp_biped12_w15_creep.textproto, from examples/lgp_biped12_w15.textproto:
  // 7 effective instructions of 41.
  const auto problem = make("lgp.biped12", "w: 1.5");
  const Evaluation e = problem->evaluate(genome_file("genomes/lgp_biped12_w15_creep.textproto"), 1);
  EXPECT_NEAR(e.fitness, 0.98533287574244377, 1e-9);
  EXPECT_EQ(measure(e, "fell"), 0.0);
  EXPECT_NEAR(measure(e, "time"), 20.0, 1e-6);
  EXPECT_EQ(measure(e, "state_period"), 2.0);
  EXPECT_EQ(measure(e, "effective_length"), 7.0);
  EXPECT_GT(measure(e, "distance"), 0.54);
  EXPECT_NEAR(e.fitness,
              1.5 * (1.0 - measure(e, "head_height_start") / measure(e, "head_height")) + 2.0 * measure(e, "distance"),
              1e-9);
  // Paper II's W = 10 ranks it lower for the 7 % it crouches: 0.36.
  const Evaluation w10 = make("lgp.biped12")->evaluate(genome_file("genomes/lgp_biped12_w15_creep.textproto"), 1);
  EXPECT_NEAR(w10.fitness,
              10.0 * (1.0 - measure(e, "head_height_start") / measure(e, "head_height")) + 2.0 * measure(e, "distance"),
              1e-9);
}

// examples/lgp_biped12_crouch.textproto's problem: knees 90 degrees, hips and ankles -45.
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
                               ->evaluate(genome_file("genomes/lgp_biped12_w15_creep.textproto"), 1);
  EXPECT_EQ(measure(creep, "end"), 1.0);
  EXPECT_NEAR(creep.fitness, 0.98533287574244377, 1e-9);
}

TEST(LgpBiped12, TheCrouchedWorldsBestStandsUpAndWalksPastSuccessfulLocomotion) {
  // examples/genomes/lgp_biped12_crouch_walk.textproto, from
  // examples/lgp_biped12_crouch.textproto (seed 2, 20 980 evaluations).
  const proto::Genome walk = genome_file("genomes/lgp_biped12_crouch_walk.textproto");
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
  rejects(plain, "key: \"tail\" value: 3", "angles[\"tail\"]: not a DOF of models/biped12.model");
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

TEST(LgpBiped12, StatePeriodIsOneForAHeldPoseAndTwoForAnAlternatingKnee) {
  const auto problem = make("lgp.biped12");
  Code hold;
  hold.op(0, 0, kAdd, 12).op(12, 0, kSub, 12);
  EXPECT_EQ(measure(problem->evaluate(hold.genome, 1), "state_period"), 1.0);
  // r22 = r10 + r10: the left shoulder goes to 255 and stays; r14 = r10 - r2: the left knee
  // becomes the shoulder's state minus its own: 128, then 0 (clamped to 121, -5 degrees),
  // 255 - 121 = 134, 121, 134, ...: a cycle of two states.
  Code swing;
  swing.op(10, 10, kAdd, 22).op(10, 2, kSub, 14);
  const Evaluation e = problem->evaluate(swing.genome, 1);
  EXPECT_EQ(measure(e, "fell"), 0.0);
  EXPECT_EQ(measure(e, "state_period"), 2.0);
  EXPECT_GT(measure(e, "program_runs"), 10.0);
  // The closed-loop controller has no state sequence.
  Code closed;
  closed.op(kIo, kIo, kMul, kCalc);
  EXPECT_EQ(make("lgp.biped26")->evaluate(closed.genome, 1).measures.count("state_period"), 0u);
}

}  // namespace
}  // namespace evo::sim
