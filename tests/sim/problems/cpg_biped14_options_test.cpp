// cpg.biped14 (Paper VI): its parameters, their validation, and bad genomes and options.
#include <gtest/gtest.h>

#include <cmath>

#include "algorithms/rng.hpp"
#include "tests/sim/problems/cpg_biped14_support.hpp"

namespace evo::sim {
namespace {

std::vector<double> random_genes(std::uint64_t seed) {
  algorithms::Rng rng(seed);
  const auto lo = cpg::Paper6Network::lower();
  const auto hi = cpg::Paper6Network::upper();
  std::vector<double> g(lo.size());
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = rng.uniform(lo[i], hi[i]);
  return g;
}

TEST(CpgBiped14, EvaluationsAreDeterministicAndFitnessIsDistanceMinusDeviation) {
  const auto problem = builtin_problems().make(spec(5.0));
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const auto g = genome_of(random_genes(seed));
    const auto a = problem->evaluate(g, 11);
    const auto b = problem->evaluate(g, 11);
    EXPECT_EQ(a.fitness, b.fitness);
    EXPECT_TRUE(std::isfinite(a.fitness));
    EXPECT_NEAR(a.fitness, a.measures.at("distance") - std::abs(a.measures.at("deviation")), 1e-12);
    EXPECT_LE(a.measures.at("time"), 5.0 + 1e-9);
    if (a.measures.at("fell") == 0.0) {
      EXPECT_NEAR(a.measures.at("time"), 5.0, 1e-6);
    }
  }
}

TEST(CpgBiped14, WithoutSupportAnOscillatingNetworkTopplesAndTheHipContactEndsTheRun) {
  const auto problem = builtin_problems().make(spec(20.0));
  // No inter-CPG connections, no feedback: every joint swings with its own half-centre.
  std::vector<double> g = cpg::Paper6Network::lower();
  for (int c = 0; c < cpg::kPaper6Connections; ++c) g[static_cast<std::size_t>(c)] = 0.0;
  const auto e = problem->evaluate(genome_of(g), 1);
  EXPECT_EQ(e.measures.at("fell"), 1.0);
  EXPECT_LT(e.measures.at("time"), 20.0);

  // A four-point support at (0.02 m, 2 m) (Method 1) holds the same robot up for the whole run.
  auto supported = spec(5.0);
  set_param(supported, "support.kind", "FOUR_POINT");
  set_param(supported, "support.height", "0.02");
  set_param(supported, "support.distance", "2");
  const auto held = builtin_problems().make(supported)->evaluate(genome_of(g), 1);
  EXPECT_EQ(held.measures.at("fell"), 0.0);
  EXPECT_NEAR(held.measures.at("time"), 5.0, 1e-6);
}

TEST(CpgBiped14, ADivergingNetworkEndsWithFitnessZero) {
  const auto problem = builtin_problems().make(spec(5.0));
  std::vector<double> g = cpg::Paper6Network::lower();
  for (int c = 0; c < cpg::kPaper6Connections; ++c) g[static_cast<std::size_t>(c)] = 0.0;
  // The contralateral hip connections (group 5) all present and excitatory at the bound:
  // each hip neuron gets 2 x 2 from the other hip, more than 1 + β can hold.
  for (int c = 20; c < 24; ++c) {
    g[static_cast<std::size_t>(c)] = 1.0;
    g[static_cast<std::size_t>(cpg::kPaper6Connections + c)] = cpg::kPaper6WeightBound;
  }
  const auto e = problem->evaluate(genome_of(g), 1);
  EXPECT_EQ(e.measures.at("diverged"), 1.0);
  EXPECT_EQ(e.fitness, 0.0);
  EXPECT_EQ(e.measures.at("jitter"), 0.0);  // the gait measures are there, as 0
  EXPECT_EQ(e.measures.at("swings"), 0.0);
}

TEST(CpgBiped14, AJointGainOfZeroHoldsTheJointsAsALockDoes) {
  auto locked = method1(3.0);
  auto zero_gain = method1(3.0);
  set_param(zero_gain, "joints.held", "[\"left_hip3\", \"right_hip3\"]");
  set_param(zero_gain, "joint_gains", "[{ key: \"hip2\" value: 0 }, { key: \"ankle\" value: 0 }, { key: \"foot\" value: 0 }]");
  const auto g = genome_of(kMethod1Walker);
  const double f = builtin_problems().make(locked)->evaluate(g, 1).fitness;
  EXPECT_EQ(builtin_problems().make(zero_gain)->evaluate(g, 1).fitness, f);
  // Unlocked at full gain the same genome moves otherwise.
  clear_param(zero_gain, "joint_gains");
  EXPECT_NE(builtin_problems().make(zero_gain)->evaluate(g, 1).fitness, f);
}

// The left knee's mean angle over [1, 2) s of a replay of `s` (genome `g`).
double mean_knee_angle(const proto::ProblemSpec& s, const std::vector<double>& g, const std::string& tag) {
  const auto dir = std::filesystem::temp_directory_path() / ("cpg_biped14_knee_" + tag + std::to_string(::getpid()));
  EXPECT_TRUE(builtin_problems().make(s)->write_replay(genome_of(g), 1, dir, "best"));
  double sum = 0.0;
  int n = 0;
  for (const auto& row : read_rows(dir / "best_joints.csv")) {
    if (row[0] >= 1.0 && row[0] < 2.0) {
      sum += row[2];
      ++n;
    }
  }
  std::filesystem::remove_all(dir);
  return n > 0 ? sum / n : std::nan("");
}

TEST(CpgBiped14, AJointOffsetBendsTheJointsRestAngleInAngleMode) {
  // On the four-point support, the knee's CPG output at gain 0: its servo holds the offset.
  auto s = method1(2.0);
  set_param(s, "joint_gains", "[{ key: \"knee\" value: 0 }]");
  EXPECT_NEAR(mean_knee_angle(s, kMethod1Walker, "straight"), 0.0, 0.03);
  set_param(s, "joint_offsets", "[{ key: \"knee\" value: 0.4 }]");
  EXPECT_NEAR(mean_knee_angle(s, kMethod1Walker, "bent"), 0.4, 0.05);
  // At full gain the CPG's swing sits on the offset: the mean knee angle is more bent.
  clear_param(s, "joint_gains");
  const double bent_swing = mean_knee_angle(s, kMethod1Walker, "swing");
  clear_param(s, "joint_offsets");
  const double straight_swing = mean_knee_angle(s, kMethod1Walker, "straight_swing");
  EXPECT_GT(bent_swing, straight_swing + 0.1) << straight_swing;
}

TEST(CpgBiped14, PhysicsAndJointGainOptionsOutsideTheirRangesAreInvalidInput) {
  const auto bad = [](const std::string& path, const std::string& value) {
    auto s = method1(1.0);
    set_param(s, path, value);
    EXPECT_THROW(builtin_problems().make(s), InvalidInput) << path << "=" << value;
  };
  bad("joint_gains", "[{ key: \"elbow\" value: 1 }]");
  bad("joint_gains", "[{ key: \"hip2\" value: -1 }]");
  bad("joint_offsets", "[{ key: \"knee\" value: 2 }]");
  bad("physics.time_step", "0.5");
  bad("physics.time_step", "0.03");  // within the shared range, beyond biped14's
  bad("physics.iterations", "0");
  bad("physics.friction", "0.001");
  bad("physics.sor_w", "2.5");
  bad("physics.contacts", "0");
  bad("servos.stop_margin", "0.6");
}

// biped14 takes the robots' shared physics and servos groups as every robot does: the floor's
// friction and the servos' gain change the Method 1 walk.
TEST(CpgBiped14, TheSharedFrictionAndServoGainChangeTheWalk) {
  const auto walk = [](const std::string& path, const std::string& value) {
    auto s = method1(3.0);
    if (!path.empty()) set_param(s, path, value);
    return builtin_problems().make(s)->evaluate(genome_of(kMethod1Walker), 1).fitness;
  };
  const double plain = walk("", "");
  EXPECT_NE(walk("physics.friction", "0.3"), plain);
  EXPECT_NE(walk("servos.gain", "20"), plain);
  EXPECT_EQ(walk("physics.friction", "1"), plain);
}

TEST(CpgBiped14, PdServosHoldTheStartPoseAtTheirDefaultStiffnessAndNotAtAQuarterOfIt) {
  // Every CPG output times 0: every target is the start pose, unsupported, for 6 s.
  auto s = spec(6.0);
  set_param(s, "joint_gains", "[{ key: \"hip1\" value: 0 }, { key: \"hip2\" value: 0 }, { key: \"hip3\" value: 0 }, { key: \"knee\" value: 0 }, { key: \"ankle\" value: 0 }, { key: \"foot\" value: 0 }, { key: \"waist1\" value: 0 }, { key: \"waist2\" value: 0 }]");
  const auto g = genome_of(random_genes(3));
  const auto velocity = builtin_problems().make(s)->evaluate(g, 1);
  set_param(s, "servo", "PD");
  const auto pd = builtin_problems().make(s)->evaluate(g, 1);
  for (const auto& e : {velocity, pd}) {
    EXPECT_EQ(e.measures.at("fell"), 0.0);
    EXPECT_NEAR(e.measures.at("time"), 6.0, 1e-9);
    EXPECT_LT(std::abs(e.measures.at("distance")), 0.03);
  }
  for (const auto& e : {velocity, pd}) {  // standing: both feet down, none lifted
    EXPECT_EQ(e.measures.at("single_support"), 0.0);
    EXPECT_EQ(e.measures.at("airborne"), 0.0);
    EXPECT_LT(e.measures.at("foot_lift"), 0.002);
  }
  // 1.25 per rad: 25 N m/rad per ankle against the 7 kg robot's 24 N m/rad of toppling
  // moment (its centre of mass 0.35 m above the ankles), less the give of knees and hips.
  set_param(s, "pd.stiffness", "1.25");
  const auto soft = builtin_problems().make(s)->evaluate(g, 1);
  EXPECT_EQ(soft.measures.at("fell"), 1.0);
  EXPECT_LT(soft.measures.at("time"), 4.0);
}

TEST(CpgBiped14, PdServosNeedAngleModeAndTheirGainsNeedThem) {
  auto s = spec(1.0);
  set_param(s, "servo", "PD");
  set_param(s, "mode", "TORQUE");
  expect_refused(s, "problem.cpg_biped14.servo: PD servos follow target angles; they need mode ANGLE");
  s = spec(1.0);
  set_param(s, "servo", "PD");
  set_param(s, "pd.stiffness", "0");
  expect_refused(s, "problem.cpg_biped14.pd.stiffness: 0 is outside [0.01, 1000]");
  // 40 x 0.005 s / 0.1: the explicit spring would outrun its damping in a step.
  set_param(s, "pd.stiffness", "40");
  expect_refused(s, "outruns its damping");
  set_param(s, "pd.damping", "0.2");  // 1.0
  EXPECT_NO_THROW(builtin_problems().make(s));
  // With the spring solved implicitly any ratio is stable and accepted.
  set_param(s, "pd.damping", "0.05");  // 4
  set_param(s, "pd.implicit", "true");
  EXPECT_NO_THROW(builtin_problems().make(s));
}

TEST(CpgBiped14, WeightAndFeedbackBoundsSetTheGenesRangesAndGenomesOutsideThemAreInvalid) {
  auto s = spec(0.5);
  set_param(s, "weight_bound", "0.5");
  set_param(s, "feedback_bound", "0.25");
  const auto problem = builtin_problems().make(s);
  const auto schema = problem->schema();
  ASSERT_EQ(schema.lower_size(), cpg::kPaper6Genes);
  EXPECT_EQ(schema.lower(0), 0.0);  // presence
  EXPECT_EQ(schema.upper(0), 1.0);
  EXPECT_EQ(schema.lower(cpg::kPaper6Connections), -0.5);  // a connection weight
  EXPECT_EQ(schema.upper(2 * cpg::kPaper6Connections - 1), 0.5);
  EXPECT_EQ(schema.lower(2 * cpg::kPaper6Connections), -0.25);  // feedback
  EXPECT_EQ(schema.upper(cpg::kPaper6Genes - 1), 0.25);
  std::vector<double> g(cpg::kPaper6Genes, 0.0);
  EXPECT_NO_THROW(problem->evaluate(genome_of(g), 1));
  g[cpg::kPaper6Connections] = 0.75;  // within the default 2, outside 0.5
  EXPECT_THAT([&] { problem->evaluate(genome_of(g), 1); },
              ::testing::ThrowsMessage<InvalidInput>(::testing::HasSubstr("outside its bounds")));
  EXPECT_NO_THROW(builtin_problems().make(spec(0.5))->evaluate(genome_of(g), 1));
}

// examples/cpg/pd_welded.textproto's problem: the exact job with its locked DOFs welded.
proto::ProblemSpec welded_job(double seconds) {
  auto s = exact_job(seconds);
  set_param(s, "joints.weld_held", "true");
  return s;
}

TEST(CpgBiped14, WeldsMustBeLockedDofsAndTheWeldedWorldIsAnotherDeterministicWorld) {
  auto s = exact_job(1.0);
  set_param(s, "joints.welded", "[\"left_knee\"]");
  expect_refused(s, "problem.cpg_biped14.joints.welded: left_knee is driven by the controller, not held");
  set_param(s, "joints.welded", "[\"left_hip.2\", \"left_elbow\"]");
  expect_refused(s, "problem.cpg_biped14.joints.welded: the model has no joint or DOF \"left_elbow\"");
  const auto welded = builtin_problems().make(welded_job(10.0));
  const auto servoed = builtin_problems().make(exact_job(10.0));
  const auto g = genome_of(random_genes(4));
  const auto a = welded->evaluate(g, 1);
  EXPECT_EQ(a.fitness, welded->evaluate(g, 1).fitness);
  EXPECT_TRUE(std::isfinite(a.fitness));
  // Rigid locks are not the servos' (which give a little under load): another trajectory.
  EXPECT_NE(a.measures.at("distance"), servoed->evaluate(g, 1).measures.at("distance"));
}

// A genome found by a run of cpg_biped14_angle_pd (with fall_lookback 1 and fall_scaling 1):
// at 1.16 s it spins the pelvis until a support end 2 m out is driven deep into the floor
// within a step, and the contact's correction launched the robot at 23 m/s, 27 m up.
const std::vector<double> kLauncher = {
    0.1145707470024292, 0.34395155456459625, 0.98436053998637674, 0.90181272824011849,
    0.48122082531264176, 0.5212421001557751, 0.079368220910906451, 0.17901178575310495,
    0.90633503897130463, 0.51755552489111611, 0.84856750929086078, 0.2926230005633641,
    0.86574783976645753, 0.28716262585889207, 0.71050309911486709, 0.29839131388736206,
    0.89893554712867429, 0.33822817334560307, 0.089248581415462325, 0.48360680810252221,
    0.79348173577725623, 0.51490551644806182, 0.56980410505329959, 0.90906550241768891,
    0.61404819200596794, 0.75573371282119073, 0.24113665140294771, 0.7283643800112003,
    0.32925486341785359, 0.657173915107691, 0.974590841355081, 0.90862586312561056,
    -1.3458670533525754, -0.39377426955294537, 0.2985265538830264, -1.5717224983648745,
    0.68259253023065147, -0.90763753672091552, 0.95724299686013126, 1.6736523867788877,
    0.6127182707112433, 1.2546185654765121, -1.5928147853664463, 1.330790016828054,
    -1.7816602058023525, 0.58067197975158669, -1.694235993865846, 1.507227517761923,
    1.4312062902657909, 1.8395450620928435, -1.3307361790978467, 0.43993716988078324,
    -0.53519366872415075, -1.9864664628460051, -1.9908411504548753, 0.51905188005790315,
    -1.5349384722421275, 0.66489250985901727, -0.48124409413495473, -1.7269992426263641,
    1.1787061396563363, 1.2407784889875182, 0.004613014031932039, 1.1652561129726515,
    0.99816797161058046, 0.42468589058163753, -0.65758245162424744, -0.59300160143443792,
    -0.50122018114107769, 0.65878797313135884, -1.8528369971184127, 0.65570828575969564,
    0.84089762651120958, -0.1349090010644014, -1.0174096426678982, -0.60313712504287365,
    -0.7201485732361439, -0.18023748092207237, 0.7174923694305857, 1.5253552709385017,
    0.34468403660130242, 1.8265266630620842, -1.3036276031519085, -0.31684037900787043,
};

TEST(CpgBiped14, AGenomeThatLaunchesTheRobotOffItsSupportIsABlowUpWithFitnessZero) {
  auto s = spec(20.0);
  set_param(s, "servo", "PD");
  set_param(s, "support.kind", "TWO_POINT");
  set_param(s, "support.duration", "FIRST_SECONDS");
  set_param(s, "joints.held", "[\"left_hip3\", \"right_hip3\"]");
  set_param(s, "support.seconds", "2");
  set_param(s, "angle_gain", "0.5");
  const auto e = builtin_problems().make(s)->evaluate(genome_of(kLauncher), 1);
  EXPECT_EQ(e.measures.at("blown_up"), 1.0);
  EXPECT_EQ(e.fitness, 0.0);
  EXPECT_NEAR(e.measures.at("time"), 1.17, 0.02);
}

TEST(CpgBiped14, JointOffsetsNeedAngleMode) {
  auto s = spec(1.0);
  set_param(s, "mode", "TORQUE");
  set_param(s, "joint_offsets", "[{ key: \"knee\" value: 0.3 }]");
  expect_refused(s, "problem.cpg_biped14.joint_offsets: target-angle offsets need mode ANGLE");
}

TEST(CpgBiped14, TorqueModeMovesTheJointsOtherwiseThanTheServos) {
  auto s = supported(6.0);
  set_param(s, "mode", "TORQUE");
  set_param(s, "joints.held", "[\"left_hip.2\", \"right_hip.2\"]");
  const auto problem = builtin_problems().make(s);
  const auto a = problem->evaluate(genome_of(unconnected()), 1);
  const auto b = problem->evaluate(genome_of(unconnected()), 1);
  EXPECT_EQ(a.fitness, b.fitness);
  EXPECT_EQ(a.measures.at("blown_up"), 0.0);
  const auto dir = replay_dir("torque");
  ASSERT_TRUE(problem->write_replay(genome_of(unconnected()), 1, dir, "torque"));
  auto angle = supported(6.0);
  set_param(angle, "joints.held", "[\"left_hip.2\", \"right_hip.2\"]");
  ASSERT_TRUE(builtin_problems().make(angle)->write_replay(genome_of(unconnected()), 1, dir, "angle"));
  const auto torque_rows = read_rows(dir / "torque_joints.csv");
  const auto angle_rows = read_rows(dir / "angle_joints.csv");
  EXPECT_GT(knee_swing(torque_rows, 3.0, 6.0), 0.1);  // the torques move the knee
  double difference = 0.0;
  for (std::size_t i = 0; i < torque_rows.size(); ++i) {
    difference = std::max(difference, std::abs(torque_rows[i][2] - angle_rows[i][2]));
  }
  EXPECT_GT(difference, 0.05);  // not the servo's trajectory
  // The old form is refused, naming the typed field.
  proto::ProblemSpec old_form;
  old_form.set_name("cpg.biped14");
  (*old_form.mutable_options())["mode"] = "torque";
  EXPECT_THAT([&] { builtin_problems().make(old_form); },
              ::testing::ThrowsMessage<InvalidInput>(
                  ::testing::HasSubstr("this one is now problem.cpg_biped14.mode")));
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
}

TEST(CpgBiped14, RandomInitialCpgStatesFollowTheTaskSeed) {
  auto s = method1(4.0);
  set_param(s, "initial_state_noise", "0.3");
  const auto noisy = builtin_problems().make(s);
  const auto fixed = builtin_problems().make(method1(4.0));
  const auto g = genome_of(kMethod1Walker);
  EXPECT_EQ(fixed->evaluate(g, 1).fitness, fixed->evaluate(g, 2).fitness);  // seed unused
  const double a = noisy->evaluate(g, 1).fitness;
  EXPECT_EQ(noisy->evaluate(g, 1).fitness, a);  // same seed, same start
  EXPECT_NE(noisy->evaluate(g, 2).fitness, a);
  EXPECT_NE(fixed->evaluate(g, 1).fitness, a);
}

TEST(CpgBiped14, BadGenomesAndOptionsAreInvalidInput) {
  const auto problem = builtin_problems().make(spec(1.0));
  auto g = random_genes(1);
  g.pop_back();
  EXPECT_THROW(problem->evaluate(genome_of(g), 1), InvalidInput);
  g = random_genes(1);
  g[40] = 7.0;  // a weight beyond ±2
  EXPECT_THROW(problem->evaluate(genome_of(g), 1), InvalidInput);
  auto s = spec(1.0);
  set_param(s, "joints.held", "[\"left_hip.2\", \"left_elbow\"]");
  EXPECT_THROW(builtin_problems().make(s), InvalidInput);
  expect_refused(s, "problem.cpg_biped14.joints.held: the model has no joint or DOF \"left_elbow\"");
}

}  // namespace
}  // namespace evo::sim
