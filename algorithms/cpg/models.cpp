#include "algorithms/cpg/models.hpp"

#include <array>
#include <cmath>
#include <utility>

#include "algorithms/contracts.hpp"

namespace evo::algorithms::cpg {

std::string model_name(Model model) {
  switch (model) {
    case Model::kEkeberg: return "ekeberg";
    case Model::kCtrnn: return "ctrnn";
    case Model::kMatsuoka: return "matsuoka";
    case Model::kOscillator: return "oscillator";
  }
  EVO_DEMAND(false);
}

Model parse_model(const std::string& name, const std::string& parameter) {
  for (const Model m : {Model::kEkeberg, Model::kCtrnn, Model::kMatsuoka, Model::kOscillator}) {
    if (model_name(m) == name) return m;
  }
  throw InvalidInput(parameter + ": unknown CPG model '" + name +
                     "' (ekeberg, ctrnn, matsuoka or oscillator)");
}

int state_per_unit(Model model) {
  switch (model) {
    case Model::kEkeberg: return 3;
    case Model::kCtrnn: return 1;
    case Model::kMatsuoka: return 2;
    case Model::kOscillator: return 2;
  }
  EVO_DEMAND(false);
}

CpgNetwork::CpgNetwork(Model model, ModelConstants constants, std::vector<CpgUnit> units,
                       std::vector<double> weights, std::vector<double> velocity_weights)
    : model_(model),
      constants_(constants),
      units_(std::move(units)),
      weights_(std::move(weights)),
      velocity_weights_(std::move(velocity_weights)),
      per_unit_(state_per_unit(model)) {
  const std::size_t n = units_.size();
  EVO_DEMAND(n <= static_cast<std::size_t>(kMaxUnits));
  EVO_DEMAND(weights_.size() == n * n);
  EVO_DEMAND(model_ == Model::kOscillator ? velocity_weights_.size() == n * n
                                          : velocity_weights_.empty());
  row_start_.reserve(n + 1);
  for (std::size_t i = 0; i < n; ++i) {
    row_start_.push_back(sparse_.size());
    for (std::size_t j = 0; j < n; ++j) {
      const double w = weights_[i * n + j];
      if (w != 0.0) sparse_.emplace_back(static_cast<int>(j), w);
    }
  }
  row_start_.push_back(sparse_.size());
  for (const CpgUnit& u : units_) {
    EVO_DEMAND(u.time_scale > 0.0);
    EVO_DEMAND(u.sign == 1.0 || u.sign == -1.0);
    if (model_ == Model::kOscillator) EVO_DEMAND(u.bias > 0.0);
  }
}

void CpgNetwork::initial_state(double* state) const {
  for (int i = 0; i < state_size(); ++i) state[i] = 0.0;
  for (int i = 0; i < units(); ++i) state[i * per_unit_] = units_[static_cast<std::size_t>(i)].initial;
}

double CpgNetwork::ekeberg_u(const double* s, int i) const {
  const double xi_plus = s[3 * i];
  const double xi_minus = s[3 * i + 1];
  const double theta = s[3 * i + 2];
  const double u = 1.0 - std::exp((constants_.ekeberg_theta - xi_plus) * constants_.ekeberg_gamma) -
                   xi_minus - constants_.ekeberg_mu * theta;
  return u > 0.0 ? u : 0.0;
}

double CpgNetwork::unit_output(const double* state, int i) const {
  switch (model_) {
    case Model::kEkeberg: return ekeberg_u(state, i);
    case Model::kCtrnn: return state[i];
    case Model::kMatsuoka: return std::max(0.0, state[2 * i]);
    case Model::kOscillator: return state[2 * i];
  }
  EVO_DEMAND(false);
}

double CpgNetwork::output(const double* state) const {
  double sum = 0.0;
  for (int i = 0; i < units(); ++i) {
    const CpgUnit& u = units_[static_cast<std::size_t>(i)];
    if (u.output) sum += u.sign * unit_output(state, i);
  }
  return sum;
}

void CpgNetwork::derivative(const double* s, const double* external, double* ds) const {
  const int n = units();
  switch (model_) {
    case Model::kEkeberg: {
      // Each unit's output once per derivative (n exp calls, not n²), on the stack.
      std::array<double, kMaxUnits> out{};
      for (int j = 0; j < n; ++j) out[static_cast<std::size_t>(j)] = ekeberg_u(s, j);
      for (int i = 0; i < n; ++i) {
        const CpgUnit& ui = units_[static_cast<std::size_t>(i)];
        double excitatory = ui.bias + (external != nullptr ? external[i] : 0.0);
        double inhibitory = 0.0;
        for (int j = 0; j < n; ++j) {
          const double w = weights_[index(i, j)];
          if (w == 0.0) continue;
          const double input = std::abs(w) * out[static_cast<std::size_t>(j)];
          if (units_[static_cast<std::size_t>(j)].sign > 0.0) {
            excitatory += input;
          } else {
            inhibitory += input;
          }
        }
        const double tau_d = constants_.ekeberg_tau_d * ui.time_scale;
        const double tau_a = constants_.ekeberg_tau_a * ui.time_scale;
        ds[3 * i] = (excitatory - s[3 * i]) / tau_d;
        ds[3 * i + 1] = (inhibitory - s[3 * i + 1]) / tau_d;
        ds[3 * i + 2] = (out[static_cast<std::size_t>(i)] - s[3 * i + 2]) / tau_a;
      }
      return;
    }
    case Model::kCtrnn: {
      for (int i = 0; i < n; ++i) {
        const CpgUnit& ui = units_[static_cast<std::size_t>(i)];
        double a = ui.bias + (external != nullptr ? external[i] : 0.0);
        for (int j = 0; j < n; ++j) a += weights_[index(i, j)] * s[j];
        const double sigma = 1.0 / (1.0 + std::exp(-a));
        ds[i] = (-s[i] + sigma) / (constants_.ctrnn_tau * ui.time_scale);
      }
      return;
    }
    case Model::kMatsuoka: {
      // Each unit's output y_j = max(0, u_j) once, then the non-zero weights only: the same
      // terms in the same order as the dense sum over j.
      std::array<double, kMaxUnits> out{};
      for (int j = 0; j < n; ++j) out[static_cast<std::size_t>(j)] = std::max(0.0, s[2 * j]);
      for (int i = 0; i < n; ++i) {
        const CpgUnit& ui = units_[static_cast<std::size_t>(i)];
        double drive = ui.bias + (external != nullptr ? external[i] : 0.0);
        const std::size_t end = row_start_[static_cast<std::size_t>(i) + 1];
        for (std::size_t k = row_start_[static_cast<std::size_t>(i)]; k < end; ++k) {
          drive += sparse_[k].second * out[static_cast<std::size_t>(sparse_[k].first)];
        }
        const double u = s[2 * i];
        const double v = s[2 * i + 1];
        const double y = std::max(0.0, u);
        ds[2 * i] = (-u - constants_.matsuoka_beta * v + drive) / (constants_.matsuoka_tau_u * ui.time_scale);
        ds[2 * i + 1] = (-v + y) / (constants_.matsuoka_tau_v * ui.time_scale);
      }
      return;
    }
    case Model::kOscillator: {
      for (int i = 0; i < n; ++i) {
        const CpgUnit& ui = units_[static_cast<std::size_t>(i)];
        const double x = s[2 * i];
        const double v = s[2 * i + 1];
        double coupling = external != nullptr ? external[i] : 0.0;
        for (int j = 0; j < n; ++j) {
          coupling += weights_[index(i, j)] * s[2 * j] + velocity_weights_[index(i, j)] * s[2 * j + 1];
        }
        const double tau = constants_.oscillator_tau * ui.time_scale;
        const double e = ui.bias;
        ds[2 * i] = v / tau;
        ds[2 * i + 1] = (-constants_.oscillator_alpha * (x * x + v * v - e) / e * v - x + coupling) / tau;
      }
      return;
    }
  }
}

Rk4Integrator::Rk4Integrator(const CpgNetwork& network, double step)
    : network_(&network), h_(step) {
  EVO_DEMAND(step > 0.0);
  const auto n = static_cast<std::size_t>(network.state_size());
  state_.assign(n, 0.0);
  k1_.assign(n, 0.0);
  k2_.assign(n, 0.0);
  k3_.assign(n, 0.0);
  k4_.assign(n, 0.0);
  scratch_.assign(n, 0.0);
  network.initial_state(state_.data());
}

void Rk4Integrator::set_state(const std::vector<double>& state) {
  EVO_DEMAND(state.size() == state_.size());
  state_ = state;
  diverged_ = false;
}

void Rk4Integrator::set_network(const CpgNetwork& network) {
  EVO_DEMAND(static_cast<std::size_t>(network.state_size()) == state_.size());
  network_ = &network;
}

bool Rk4Integrator::step(const double* external) {
  if (diverged_) return false;
  const std::size_t n = state_.size();
  const double h = h_;
  network_->derivative(state_.data(), external, k1_.data());
  for (std::size_t i = 0; i < n; ++i) scratch_[i] = state_[i] + 0.5 * h * k1_[i];
  network_->derivative(scratch_.data(), external, k2_.data());
  for (std::size_t i = 0; i < n; ++i) scratch_[i] = state_[i] + 0.5 * h * k2_[i];
  network_->derivative(scratch_.data(), external, k3_.data());
  for (std::size_t i = 0; i < n; ++i) scratch_[i] = state_[i] + h * k3_[i];
  network_->derivative(scratch_.data(), external, k4_.data());
  for (std::size_t i = 0; i < n; ++i) {
    const double next = state_[i] + h / 6.0 * (k1_[i] + 2.0 * k2_[i] + 2.0 * k3_[i] + k4_[i]);
    // NaN fails both comparisons, so !(|x| <= bound) catches NaN and inf alike.
    if (!(std::abs(next) <= kDivergenceBound)) {
      diverged_ = true;
      return false;
    }
    scratch_[i] = next;
  }
  state_.swap(scratch_);
  time_ += h;
  return true;
}

}  // namespace evo::algorithms::cpg
