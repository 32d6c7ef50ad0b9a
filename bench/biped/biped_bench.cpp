// biped_bench: the cost of an ODE step of the articulated bipeds (sim/robots/biped.hpp),
// measured in one run on one core.
//
// For biped26 (adult, child) and biped12 under random direction commands (a new random
// -1/0/+1 per DOF every 3 steps, Paper III's motor update interval; the robot usually falls
// and is then stepped lying on the floor, the worst case for contacts) and standing still
// (every joint held): CPU microseconds per step and steps/s, for dWorldStep (kStandard) and
// dWorldStep with BipedOptions::lazy_motor_bounds (a motor's torque limit left out of the LCP
// while it is not needed), dWorldQuickStep (kQuick, the paper configs' iterations, with and
// without the warm start), and for biped26 dWorldStep with the upper body welded and with
// every joint but the hips welded (lgp.biped26's weld_joints and weld_held),
// plus the share of a step spent in collision detection, timed by a second, separate
// dSpaceCollide pass over the same geoms after each step (contacts generated into a scratch
// buffer, no joints made).
// Issue target: <= 70 us per biped26 step on one core. Ratios only, no assertions; exit 0.
//
// Usage: biped_bench [SECONDS_PER_ROW | --quick] (default 2 s of CPU per row, --quick 0.3 s).

#include <ode/ode.h>
#include <time.h>

#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "sim/robots/biped.hpp"

namespace {

using evo::sim::ArticulatedModel;
using evo::sim::BipedData;
using evo::sim::BipedOptions;
using evo::sim::StepMethod;
using evo::sim::StepStatus;
using evo::sim::WorldConfig;

double thread_cpu_seconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

// The collision pass of the timing: what World's near callback does, minus the joints.
struct CollisionPass {
  std::vector<dContactGeom> contacts = std::vector<dContactGeom>(8);
  int found{0};
};

void collide_only(void* data, dGeomID first, dGeomID second) {
  auto& pass = *static_cast<CollisionPass*>(data);
  if (dGeomIsSpace(first) || dGeomIsSpace(second)) {
    dSpaceCollide2(first, second, data, &collide_only);
    return;
  }
  const dBodyID a = dGeomGetBody(first);
  const dBodyID b = dGeomGetBody(second);
  if (a == nullptr && b == nullptr) return;
  if (a != nullptr && b != nullptr && dAreConnectedExcluding(a, b, dJointTypeContact)) return;
  pass.found += dCollide(first, second, 4, pass.contacts.data(), sizeof(dContactGeom));
}

struct Row {
  double us_per_step{0.0};
  double collision_share{0.0};
  double contacts_per_step{0.0};
  double fallen_share{0.0};
  long steps{0};
};

// Runs evaluations of `steps` steps (reset between them) for about `budget` s of CPU.
Row measure(const ArticulatedModel& model, const WorldConfig& config, const BipedOptions& options,
            int steps, bool random_commands, double budget) {
  BipedData data(model, config, options, 1);
  std::mt19937 random(20240611);
  std::uniform_int_distribution<int> direction(-1, 1);
  std::vector<int> directions(model.num_dofs(), 0);
  CollisionPass pass;
  Row row;
  double step_cpu = 0.0;
  double collide_cpu = 0.0;
  long fallen_steps = 0;
  long contacts = 0;
  std::uint64_t seed = 1;
  while (step_cpu < budget) {
    evo::sim::reset_biped(model, data, seed++);
    for (int t = 0; t < steps; ++t) {
      if (random_commands && t % 3 == 0) {
        for (int& d : directions) d = direction(random);
        evo::sim::set_direction_commands(model, data, directions);
      }
      const double start = thread_cpu_seconds();
      const StepStatus status = evo::sim::step_biped(model, data);
      const double middle = thread_cpu_seconds();
      pass.found = 0;
      dSpaceCollide(data.world().space(), &pass, &collide_only);
      const double end = thread_cpu_seconds();
      step_cpu += middle - start;
      collide_cpu += end - middle;
      contacts += pass.found;
      ++row.steps;
      if (data.fallen()) ++fallen_steps;
      if (status == StepStatus::kBlownUp) break;
    }
  }
  row.us_per_step = 1e6 * step_cpu / static_cast<double>(row.steps);
  row.collision_share = collide_cpu / step_cpu;
  row.contacts_per_step = static_cast<double>(contacts) / static_cast<double>(row.steps);
  row.fallen_share = static_cast<double>(fallen_steps) / static_cast<double>(row.steps);
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  // biped_bench [SECONDS | --quick]: CPU seconds per row (default 2; --quick 0.3).
  double budget = 2.0;
  if (argc > 1) budget = std::strcmp(argv[1], "--quick") == 0 ? 0.3 : std::atof(argv[1]);
  if (!(budget > 0.0)) {
    std::fprintf(stderr, "usage: biped_bench [SECONDS per row | --quick]\n");
    return 2;
  }
  const std::string models = std::string(EVO_SOURCE_DIR_DEFAULT) + "/examples/lgp-bipeds/models/";
  struct Robot {
    const char* file;
    WorldConfig quick;
    int steps;  // one evaluation
  };
  const Robot robots[] = {
      {"biped26_adult.model", evo::sim::paper3_world_config(), 4000},
      {"biped26_child.model", evo::sim::paper3_world_config(), 4000},
      {"biped12.model",
       evo::sim::biped_world_config(evo::sim::kPaper2TimeStep, StepMethod::kQuick, 40), 2500},
  };
  std::printf("biped_bench: CPU per ODE step on one core, %.1f s of CPU per row\n\n", budget);
  std::printf("| %-20s | %-28s | %-8s | %8s | %9s | %9s | %8s | %6s |\n", "model", "stepper",
              "commands", "us/step", "steps/s", "collision", "contacts", "fallen");
  std::printf(
      "|%s|%s|%s|%s|%s|%s|%s|%s|\n", std::string(22, '-').c_str(), std::string(30, '-').c_str(),
      std::string(10, '-').c_str(), std::string(10, '-').c_str(), std::string(11, '-').c_str(),
      std::string(11, '-').c_str(), std::string(10, '-').c_str(), std::string(8, '-').c_str());
  for (const Robot& robot : robots) {
    const ArticulatedModel model = evo::sim::load_articulated_model(models + robot.file);
    WorldConfig standard = robot.quick;
    standard.method = StepMethod::kStandard;
    BipedOptions warm;
    BipedOptions cold;
    cold.warm_start = false;
    const std::string quick_label =
        "QuickStep " + std::to_string(robot.quick.quick_step_iterations) + " it";
    struct Variant {
      std::string label;
      WorldConfig config;
      BipedOptions options;
    };
    BipedOptions lazy;
    lazy.lazy_motor_bounds = true;
    std::vector<Variant> variants = {{"dWorldStep", standard, warm},
                                     {"dWorldStep, lazy motor bounds", standard, lazy},
                                     {quick_label + ", warm start", robot.quick, warm},
                                     {quick_label + ", cold", robot.quick, cold}};
    if (model.find_joint("waist") >= 0) {
      // biped26: the welds of lgp.biped26's weld_joints (the upper body) and weld_held (all
      // but the hips), dWorldStep.
      BipedOptions upper;
      BipedOptions legs;
      for (std::size_t j = 0; j < model.num_joints(); ++j) {
        const std::string& name = model.joint_name[j];
        const bool leg = name.find("hip") != std::string::npos || name.find("knee") != std::string::npos ||
                         name.find("ankle") != std::string::npos || name.find("toe") != std::string::npos;
        const bool hip = name.find("hip") != std::string::npos;
        const int count = model.joint_dof_count(j);
        for (int d = model.joint_first_dof[j]; d < model.joint_first_dof[j] + count; ++d) {
          if (!leg) upper.welded_dofs.push_back(d);
          if (!hip) legs.welded_dofs.push_back(d);
        }
      }
      variants.push_back({"dWorldStep, upper body welded", standard, upper});
      variants.push_back({"dWorldStep, all but hips welded", standard, legs});
    }
    for (const Variant& variant : variants) {
      for (const bool random_commands : {true, false}) {
        const Row row =
            measure(model, variant.config, variant.options, robot.steps, random_commands, budget);
        std::printf("| %-20s | %-28s | %-8s | %8.1f | %9.0f | %8.0f %% | %8.1f | %4.0f %% |\n",
                    robot.file, variant.label.c_str(), random_commands ? "random" : "hold",
                    row.us_per_step, 1e6 / row.us_per_step, 100.0 * row.collision_share,
                    row.contacts_per_step, 100.0 * row.fallen_share);
        std::fflush(stdout);
      }
    }
  }
  std::printf(
      "\ncollision: a separate dSpaceCollide pass after each step, as a share of the step's "
      "CPU;\ncontacts: contact points found per step; fallen: share of steps after a fall.\n"
      "Issue target: <= 70 us per biped26 step.\n");
  return 0;
}
