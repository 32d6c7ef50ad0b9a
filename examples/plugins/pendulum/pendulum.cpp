// A problem plugin with a robot of its own in ODE: a torque-limited pendulum that a linear
// controller must swing up and hold upright. It uses evo's sim layer (sim/world.hpp: one ODE
// world per evaluation, fixed steps, the blow-up check), as the built-in robots do.
//
// Genome (4 genes in [-10, 10]): torque = clamp(g0 sin(theta) + g1 cos(theta) + g2 omega + g3,
// +-max_torque), theta the angle from hanging straight down. Fitness (maximised): the mean
// height of the pendulum's mass over the episode in units of its length, -1 hanging still,
// +1 held upright. The motor (max_torque 2 N m) is too weak to lift the 1 kg, 0.5 m pendulum
// (4.9 N m) directly: it has to pump energy by swinging, then catch it at the top.
#include <algorithm>
#include <cmath>

#include <evo/plugin.hpp>

#include "pendulum.pb.h"  // PendulumParams, from pendulum.proto
#include "sim/world.hpp"

namespace {

constexpr double kLength = 0.5, kMass = 1.0, kPivotHeight = 1.0, kStep = 0.01;

class Pendulum final : public evo::Problem {
 public:
  Pendulum(double seconds, double max_torque) : seconds_(seconds), max_torque_(max_torque) {}
  std::string name() const override { return "example.pendulum"; }
  bool seed_independent() const override { return true; }
  evo::GenomeSchema schema() const override { return evo::real_schema(4, -10.0, 10.0); }

  evo::Evaluation evaluate(const evo::Genome& genome, std::uint64_t /*seed*/) const override {
    const auto& g = evo::real_genes(genome, 4, name());
    evo::sim::WorldConfig config;
    config.time_step = kStep;
    evo::sim::World world(config);
    // The mass hangs kLength below the pivot, 0.1 rad off vertical so that it can swing.
    const dBodyID body = world.add_body();
    dMass mass;
    dMassSetSphereTotal(&mass, kMass, 0.05);
    dBodySetMass(body, &mass);
    dBodySetPosition(body, kLength * std::sin(0.1), 0.0, kPivotHeight - kLength * std::cos(0.1));
    const dJointID hinge = dJointCreateHinge(world.world(), nullptr);
    dJointAttach(hinge, body, nullptr);
    dJointSetHingeAnchor(hinge, 0.0, 0.0, kPivotHeight);
    dJointSetHingeAxis(hinge, 0.0, -1.0, 0.0);

    const int steps = static_cast<int>(std::lround(seconds_ / kStep));
    double height_sum = 0.0, best_height = -1.0;
    for (int i = 0; i < steps; ++i) {
      const double theta = dJointGetHingeAngle(hinge) + 0.1, omega = dJointGetHingeAngleRate(hinge);
      const double torque = std::clamp(g[0] * std::sin(theta) + g[1] * std::cos(theta) +
                                           g[2] * omega + g[3], -max_torque_, max_torque_);
      dJointAddHingeTorque(hinge, torque);
      if (evo::sim::step_world(config, world) != evo::sim::StepStatus::kOk) {
        throw evo::InvalidInput("example.pendulum: the physics blew up");
      }
      const double height = (kPivotHeight - dBodyGetPosition(body)[2]) / -kLength;
      height_sum += height;
      best_height = std::max(best_height, height);
    }
    return {.fitness = height_sum / steps, .measures = {{"best_height", best_height}}};
  }

 private:
  double seconds_, max_torque_;
};

}  // namespace

EVO_PROBLEM_PLUGIN(registry) {
  registry.add<example::PendulumParams>(
      [](const example::PendulumParams& params, const evo::ProblemSpec&) {
        return std::make_unique<const Pendulum>(params.seconds(), params.max_torque());
      });
}
