#include "sim/problems/detail/cpg_biped14_controller.hpp"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "algorithms/contracts.hpp"
#include "algorithms/rng.hpp"
#include "proto/evo.pb.h"

namespace evo::sim::detail {
namespace {

namespace cpg = algorithms::cpg;

// The networks' time constants start unscaled; a schedule's `time=` events scale them.
constexpr double kInitialTimeScale = 1.0;

// The DOF each joint CPG drives, and whether its output is mirrored on the right side.
struct JointDof {
  const char* dof;
  double mirror;
};
const JointDof kJointDofs[cpg::kPaper6Joints] = {
    {"left_hip.1", 1},   {"left_hip.2", 1},   {"left_hip3", 1},     {"left_knee", 1},
    {"left_ankle.1", 1}, {"left_ankle.2", 1}, {"right_hip.1", 1},   {"right_hip.2", -1},
    {"right_hip3", -1},  {"right_knee", 1},   {"right_ankle.1", 1}, {"right_ankle.2", -1},
    {"waist.1", 1},      {"waist.2", 1}};

// The first network of a walk: the genome's at the initial time scale.
std::vector<std::unique_ptr<const cpg::Paper6Network>> first_network(
    const std::vector<double>& genes, bool feedback) {
  std::vector<std::unique_ptr<const cpg::Paper6Network>> networks;
  networks.push_back(
      std::make_unique<const cpg::Paper6Network>(genes, feedback, kInitialTimeScale));
  return networks;
}

}  // namespace

CpgJointDofs cpg_joint_dofs(const ArticulatedModel& model) {
  CpgJointDofs dofs;
  for (int j = 0; j < cpg::kPaper6Joints; ++j) {
    const int dof = model.find_dof(kJointDofs[j].dof);
    if (dof < 0)
      throw InvalidInput("problem.options.model: " + model.source + " has no DOF " +
                         kJointDofs[j].dof);
    dofs.dof[static_cast<std::size_t>(j)] = dof;
  }
  dofs.hip3[0] = model.find_dof("left_hip3");
  dofs.hip3[1] = model.find_dof("right_hip3");
  return dofs;
}

CpgBiped14Controller::CpgBiped14Controller(const CpgControlSettings& settings,
                                           const ArticulatedModel& model, const CpgJointDofs& dofs,
                                           std::vector<double> genes,
                                           const cpg::GaitSchedule& schedule, double time_step,
                                           std::uint64_t seed)
    : settings_(settings),
      model_(model),
      dofs_(dofs),
      genes_(std::move(genes)),
      schedule_(schedule),
      networks_(first_network(genes_, settings.feedback)),
      net_(networks_.back().get()),
      substeps_(std::max(1, static_cast<int>(std::lround(time_step / kCpgTimeStep)))),
      rk4_(net_->network(), time_step / substeps_),
      time_scale_(kInitialTimeScale),
      external_(2 * cpg::kPaper6Joints, 0.0),
      targets_(model.num_dofs(), 0.0) {
  if (settings_.initial_state_noise > 0.0) {
    // Thesis §5.5.2: the best walkers tested from random initial CPG states (evolution
    // starts them from fixed ones): every state variable moved by U(-noise, noise).
    algorithms::Rng rng(seed);
    std::vector<double> state = rk4_.state();
    for (double& v : state)
      v += rng.uniform(-settings_.initial_state_noise, settings_.initial_state_noise);
    rk4_.set_state(state);
  }
}

bool CpgBiped14Controller::step(Biped14& robot, double now, double heading) {
  cpg::Paper6Sensors& s = sensors_;
  s.torso = robot.torso_angle();
  s.thigh = {robot.thigh_angle(Side::kLeft), robot.thigh_angle(Side::kRight)};
  s.shank = {robot.shank_angle(Side::kLeft), robot.shank_angle(Side::kRight)};
  s.hip3 = {robot.data().joint_angle()[static_cast<std::size_t>(dofs_.hip3[0])],
            -robot.data().joint_angle()[static_cast<std::size_t>(dofs_.hip3[1])]};
  s.contact = {robot.foot_contact(Side::kLeft), robot.foot_contact(Side::kRight)};
  const auto& events = schedule_.events();
  while (next_event_ < events.size() && events[next_event_].time <= now) {
    const cpg::GaitEvent& event = events[next_event_++];
    if (event.kind == cpg::GaitEvent::Kind::kTimeScale) {
      time_scale_ = event.value;
    } else if (event.kind == cpg::GaitEvent::Kind::kSwitch) {
      network_index_ = 1;
    } else {
      continue;
    }
    networks_.push_back(std::make_unique<const cpg::Paper6Network>(
        network_index_ == 1 ? settings_.switch_genes : genes_, settings_.feedback, time_scale_));
    net_ = networks_.back().get();
    rk4_.set_network(net_->network());
  }
  net_->feedback(s, external_.data());
  bias_ = schedule_.bias(now);
  if (bias_ != 1.0) cpg::Paper6Network::add_bias_scale(bias_, external_.data());
  bool finite = true;
  for (int k = 0; k < substeps_ && finite; ++k) finite = rk4_.step(external_.data());
  if (!finite) return false;
  for (int j = 0; j < cpg::kPaper6Joints; ++j) {
    const auto dof = static_cast<std::size_t>(dofs_.dof[static_cast<std::size_t>(j)]);
    const double psi = kJointDofs[j].mirror * settings_.joint_gain[static_cast<std::size_t>(j)] *
                       cpg::Paper6Network::joint_output(rk4_, j);
    targets_[dof] =
        settings_.torque_mode
            ? settings_.torque_gain * model_.dof_max_torque[dof] * psi
            : settings_.angle_gain * psi +
                  kJointDofs[j].mirror * settings_.joint_offset[static_cast<std::size_t>(j)];
  }
  if (settings_.steer_gain != 0.0) {
    // Both hips' yaw set points (same axis, same sense) g times the heading; with a foot on
    // the floor that yaws the pelvis back by about as much.
    const double steer = settings_.steer_gain * heading;
    targets_[static_cast<std::size_t>(dofs_.hip3[0])] += steer;
    targets_[static_cast<std::size_t>(dofs_.hip3[1])] += steer;
  }
  if (settings_.torque_mode) {
    robot.set_torques(targets_);
  } else {
    robot.set_targets(targets_);
  }
  return true;
}

std::vector<double> read_switch_genes(const std::string& path, const std::string& field,
                                      const std::vector<double>& lo,
                                      const std::vector<double>& hi) {
  // A genome file is small text; never read a device or a huge file (fuzzed job files).
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error) ||
      std::filesystem::file_size(path, error) > (1u << 24) || error) {
    throw InvalidInput(field + ": cannot read '" + path +
                       "' (not a regular file of at most 16 MiB)");
  }
  std::ifstream in(path);
  if (!in) throw InvalidInput(field + ": cannot read '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  // Quiet: a Genome file is expected to fail as a BestIndividual.
  class Quiet final : public google::protobuf::io::ErrorCollector {
   public:
    void AddError(int, google::protobuf::io::ColumnNumber, const std::string&) override {}
  } quiet;
  google::protobuf::TextFormat::Parser parser;
  parser.RecordErrorsTo(&quiet);
  proto::BestIndividual best;
  proto::Genome genome;
  if (parser.ParseFromString(text.str(), &best) && best.has_genome()) {
    genome = best.genome();
  } else if (!parser.ParseFromString(text.str(), &genome)) {
    throw InvalidInput(field + ": '" + path +
                       "' is neither a BestIndividual nor a Genome in text format");
  }
  if (!genome.has_real() || genome.real().values_size() != cpg::kPaper6Genes) {
    throw InvalidInput(field + ": '" + path + "' does not hold a genome of " +
                       std::to_string(cpg::kPaper6Genes) + " real genes");
  }
  std::vector<double> genes(genome.real().values().begin(), genome.real().values().end());
  for (std::size_t i = 0; i < genes.size(); ++i) {
    if (!(genes[i] >= lo[i] && genes[i] <= hi[i])) {
      throw InvalidInput(field + ": gene " + std::to_string(i) + " of '" + path +
                         "' is outside its bounds");
    }
  }
  return genes;
}

std::array<double, cpg::kPaper6Joints> joint_values(
    const google::protobuf::Map<std::string, double>& given, const std::string& field,
    double fallback, double lo, double hi) {
  std::array<double, cpg::kPaper6Joints> values;
  values.fill(fallback);
  const std::map<std::string, std::vector<int>> names = {
      {"hip1", {cpg::kLeftHip1, cpg::kLeftHip1 + 6}},
      {"hip2", {cpg::kLeftHip2, cpg::kLeftHip2 + 6}},
      {"hip3", {cpg::kLeftHip3, cpg::kLeftHip3 + 6}},
      {"knee", {cpg::kLeftKnee, cpg::kLeftKnee + 6}},
      {"ankle", {cpg::kLeftAnkle, cpg::kLeftAnkle + 6}},
      {"foot", {cpg::kLeftFoot, cpg::kLeftFoot + 6}},
      {"waist1", {12}},
      {"waist2", {13}}};
  for (const auto& [name, value] : given) {
    const auto it = names.find(name);
    if (it == names.end() || !(value >= lo && value <= hi)) {
      std::ostringstream why;
      why << field << "[\"" << name << "\"]: " << value
          << " is not a joint CPG (hip1, hip2, hip3, knee, ankle, foot, waist1, waist2) with a "
             "value in ["
          << lo << ", " << hi << "]";
      throw InvalidInput(why.str());
    }
    for (const int j : it->second) values[static_cast<std::size_t>(j)] = value;
  }
  return values;
}

}  // namespace evo::sim::detail
