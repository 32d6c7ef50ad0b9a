// lgp.biped26 (Paper III): the closed-loop controller, welds, mirroring, walkers and fitness.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "algorithms/contracts.hpp"
#include "sim/gait_recording.hpp"
#include "sim/problems/detail/lgp_biped.hpp"
#include "tests/sim/problems/genome_files.hpp"
#include "tests/sim/problems/lgp_biped_support.hpp"

namespace evo::sim {
namespace {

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
  // examples/lgp-bipeds/genomes/hips_stage1_slide.textproto drags its feet 0.93 m forward
  // without lifting either of them, then stands.
  const proto::Genome slide = genome_file("lgp-bipeds/genomes/hips_stage1_slide.textproto");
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

TEST(LgpBiped26, TheHipsWeldedBestTakesNineFootstepsUprightAndStands) {
  // examples/lgp-bipeds/genomes/hips_stage1_steps.textproto under its job's rules.
  const proto::Genome steps = genome_file("lgp-bipeds/genomes/hips_stage1_steps.textproto");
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
  // examples/lgp-bipeds/genomes/hips_stage2_walk.textproto under its job's rules.
  const proto::Genome walk = genome_file("lgp-bipeds/genomes/hips_stage2_walk.textproto");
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
  // examples/lgp-bipeds/genomes/mirror_stage1_walk.textproto under its job's rules
  // (examples/lgp-bipeds/mirror_stage1_welded.textproto).
  const proto::Genome walk = genome_file("lgp-bipeds/genomes/mirror_stage1_walk.textproto");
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
  // examples/lgp-bipeds/genomes/mirror_stage2_stall_walk.textproto under its job's
  // rules (examples/lgp-bipeds/mirror_stage2_stall.textproto).
  const proto::Genome walk = genome_file("lgp-bipeds/genomes/mirror_stage2_stall_walk.textproto");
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

// The mirrored jobs' problem (examples/lgp-bipeds/mirror_stage*.textproto): the hips alone driven,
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
  // examples/lgp-bipeds/genomes/mirror_stage2_heading45_walk.textproto under its
  // job's rules (examples/lgp-bipeds/mirror_stage2_heading45.textproto).
  const proto::Genome walk = genome_file("lgp-bipeds/genomes/mirror_stage2_heading45_walk.textproto");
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
  // examples/lgp-bipeds/genomes/mirror_stage3_walk.textproto under its job's rules
  // (examples/lgp-bipeds/mirror_stage3_legs_held.textproto): knees, ankles and toes servo-held.
  const proto::Genome walk = genome_file("lgp-bipeds/genomes/mirror_stage3_walk.textproto");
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
  // examples/lgp-bipeds/genomes/mirror_stage4_walk.textproto under its job's rules
  // (examples/lgp-bipeds/mirror_stage4_robot.textproto): every joint but the hips servo-held.
  const proto::Genome walk = genome_file("lgp-bipeds/genomes/mirror_stage4_walk.textproto");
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

}  // namespace
}  // namespace evo::sim
