#include "sim/world.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace evo::sim {
namespace {

TEST(World, FreeFallFollowsGravity) {
  WorldConfig config;
  config.time_step = 0.01;
  World world(config);
  const dBodyID body = world.add_body();
  dMass mass;
  dMassSetSphereTotal(&mass, 1.0, 0.1);
  dBodySetMass(body, &mass);
  dBodySetPosition(body, 0.0, 0.0, 10.0);
  for (int i = 0; i < 100; ++i) ASSERT_EQ(step_world(config, world), StepStatus::kOk);
  // Semi-implicit Euler: v_n = n g dt, z_n = z_0 + g dt^2 n (n + 1) / 2.
  EXPECT_NEAR(dBodyGetLinearVel(body)[2], -9.81, 1e-9);
  EXPECT_NEAR(dBodyGetPosition(body)[2], 10.0 - 9.81 * 1e-4 * 100 * 101 / 2, 1e-9);
  EXPECT_NEAR(world.time(), 1.0, 1e-12);
  EXPECT_EQ(world.steps(), 100u);
}

TEST(World, ABoxRestsOnTheGroundThroughContacts) {
  WorldConfig config;
  World world(config);
  const dGeomID ground = dCreatePlane(world.static_space(), 0.0, 0.0, 1.0, 0.0);
  (void)ground;
  const dBodyID body = world.add_body();
  dMass mass;
  dMassSetBoxTotal(&mass, 1.0, 0.2, 0.2, 0.2);
  dBodySetMass(body, &mass);
  dBodySetPosition(body, 0.0, 0.0, 0.5);
  const dGeomID box = dCreateBox(world.space(), 0.2, 0.2, 0.2);
  dGeomSetBody(box, body);
  for (int i = 0; i < 200; ++i) ASSERT_EQ(step_world(config, world), StepStatus::kOk);
  EXPECT_NEAR(dBodyGetPosition(body)[2], 0.1, 0.01);
}

TEST(World, ARestoredWorldTakesTheSameStepAgain) {
  // A tumbling box landing on the ground with a force applied ahead of the step: restoring
  // the snapshot brings back pose, velocities, the applied force and the clock, and the
  // step taken again lands where the first one did.
  WorldConfig config;
  World world(config);
  dCreatePlane(world.static_space(), 0.0, 0.0, 1.0, 0.0);
  const dBodyID body = world.add_body();
  dMass mass;
  dMassSetBoxTotal(&mass, 1.0, 0.2, 0.1, 0.05);
  dBodySetMass(body, &mass);
  dBodySetPosition(body, 0.0, 0.0, 0.12);
  dBodySetAngularVel(body, 2.0, -1.0, 0.5);
  const dGeomID box = dCreateBox(world.space(), 0.2, 0.1, 0.05);
  dGeomSetBody(box, body);
  for (int i = 0; i < 8; ++i) ASSERT_EQ(step_world(config, world), StepStatus::kOk);
  dBodyAddForce(body, 3.0, 0.0, 0.0);
  WorldSnapshot snapshot;
  save_world(world, snapshot);
  ASSERT_EQ(step_world(config, world), StepStatus::kOk);
  const dReal* p = dBodyGetPosition(body);
  const dReal* w = dBodyGetAngularVel(body);
  const double first[6] = {p[0], p[1], p[2], w[0], w[1], w[2]};
  const double first_time = world.time();
  restore_world(world, snapshot);
  EXPECT_EQ(world.steps(), 8u);
  EXPECT_EQ(dBodyGetForce(body)[0], 3.0);
  ASSERT_EQ(step_world(config, world), StepStatus::kOk);
  const double again[6] = {p[0], p[1], p[2], w[0], w[1], w[2]};
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(again[k], first[k], 1e-12) << k;
  EXPECT_NE(first[0], 0.0);  // the force moved it
  EXPECT_EQ(world.time(), first_time);
  EXPECT_EQ(world.steps(), 9u);
}

TEST(World, DetectOnlyGeomsAreCountedNotResolved) {
  WorldConfig config;
  World world(config);
  dCreatePlane(world.static_space(), 0.0, 0.0, 1.0, 0.0);
  const dBodyID body = world.add_body();
  dMass mass;
  dMassSetSphereTotal(&mass, 1.0, 0.1);
  dBodySetMass(body, &mass);
  dBodySetPosition(body, 0.0, 0.0, 0.05);
  const dGeomID sphere = dCreateSphere(world.space(), 0.1);
  dGeomSetBody(sphere, body);
  world.set_detect_only(sphere);
  ASSERT_EQ(step_world(config, world), StepStatus::kOk);
  EXPECT_EQ(world.touches(), 1);
  for (int i = 0; i < 50; ++i) step_world(config, world);
  EXPECT_LT(dBodyGetPosition(body)[2], -0.1);  // fell through: no contact joint
}

TEST(World, NanIsABlowUpNotACrash) {
  WorldConfig config;
  World world(config);
  const dBodyID body = world.add_body();
  dBodySetPosition(body, 0.0, 0.0, 0.0);
  dBodySetLinearVel(body, std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0);
  EXPECT_EQ(step_world(config, world), StepStatus::kBlownUp);
}

TEST(World, AnOdeInternalErrorIsABlowUpNotAnAbort) {
  // A NaN angular velocity makes ODE's quaternion normalisation fail inside dWorldStep
  // ("assertion !bSafeNormalize4Fault"), which calls abort() after its debug handler unless
  // the handler throws. Both steppers must come back with kBlownUp, and the process must be
  // able to step a fresh world afterwards.
  for (const StepMethod method : {StepMethod::kStandard, StepMethod::kQuick}) {
    WorldConfig config;
    config.method = method;
    {
      World world(config);
      const dBodyID body = world.add_body();
      dBodySetPosition(body, 0.0, 0.0, 1.0);
      dBodySetAngularVel(body, std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0);
      EXPECT_EQ(step_world(config, world), StepStatus::kBlownUp);
    }
    World fresh(config);
    const dBodyID body = fresh.add_body();
    dBodySetPosition(body, 0.0, 0.0, 1.0);
    EXPECT_EQ(step_world(config, fresh), StepStatus::kOk);
  }
}

TEST(World, ABodyBeyondTheBoundIsABlowUp) {
  WorldConfig config;
  config.position_bound = 5.0;
  config.gravity = 0.0;
  World world(config);
  const dBodyID body = world.add_body();
  dBodySetPosition(body, 4.99, 0.0, 0.0);
  dBodySetLinearVel(body, 10.0, 0.0, 0.0);
  EXPECT_EQ(step_world(config, world), StepStatus::kBlownUp);
}

TEST(World, ABodyFasterThanTheSpeedBoundIsABlowUp) {
  WorldConfig config;
  config.gravity = 0.0;
  World world(config);
  const dBodyID body = world.add_body();
  dBodySetLinearVel(body, 12.0, 0.0, 16.0);  // 20 m/s
  EXPECT_EQ(step_world(config, world), StepStatus::kOk);  // no bound by default
  config.speed_bound = 19.9;
  EXPECT_EQ(step_world(config, world), StepStatus::kBlownUp);
  World slower(config);
  dBodySetLinearVel(slower.add_body(), 0.0, 19.8, 0.0);
  EXPECT_EQ(step_world(config, slower), StepStatus::kOk);
}

TEST(World, QuickStepRepeatsAfterReseeding) {
  const auto run = [] {
    WorldConfig config;
    config.method = StepMethod::kQuick;
    World world(config, 7);
    dCreatePlane(world.static_space(), 0.0, 0.0, 1.0, 0.0);
    double z = 0.0;
    for (int b = 0; b < 3; ++b) {
      const dBodyID body = world.add_body();
      dMass mass;
      dMassSetBoxTotal(&mass, 1.0, 0.2, 0.2, 0.2);
      dBodySetMass(body, &mass);
      dBodySetPosition(body, 0.05 * b, 0.0, 0.15 + 0.21 * b);
      const dGeomID box = dCreateBox(world.space(), 0.2, 0.2, 0.2);
      dGeomSetBody(box, body);
    }
    for (int i = 0; i < 100; ++i) step_world(config, world);
    z = dBodyGetPosition(dGeomGetBody(dSpaceGetGeom(world.space(), 1)))[0];
    return z;
  };
  const double first = run();
  EXPECT_EQ(first, run());
}

}  // namespace
}  // namespace evo::sim
