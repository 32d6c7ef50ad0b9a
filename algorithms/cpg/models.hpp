#pragma once
// The four CPG unit models of the thesis's pilot study (§4.2.4, eqs. 4.1-4.11) as ODE
// systems over a network of n units:
//   Ekeberg:   ξ̇+ = (Σ_{Ψ+} w u − ξ+)/τ_D, ξ̇− = (Σ_{Ψ−} w u − ξ−)/τ_D, ϑ̇ = (u − ϑ)/τ_A,
//              u = max(0, 1 − exp((Θ − ξ+)Γ) − ξ− − μϑ)          (state ξ+, ξ−, ϑ per unit)
//   CTRNN:     τ ẏ_i = −y_i + σ(Σ_j w_ij y_j + θ_i)                (state y per unit)
//   Matsuoka:  τ_u u̇_i = −u_i − β v_i + Σ_j w_ij y_j + u0_i,  τ_v v̇_i = −v_i + y_i,
//              y_i = max(0, u_i)                                    (state u, v per unit)
//   Nonlinear oscillator (Ijspeert / Crespi):
//              τ v̇_i = −α (x_i² + v_i² − E_i)/E_i · v_i − x_i + Σ_j (a_ij x_j + b_ij v_j),
//              τ ẋ_i = v_i                                          (state x, v per unit)
//
// A CpgNetwork is the immutable description (model, per-unit constants, weights); its state
// lives in a separate std::vector<double> (CpgState / Rk4Integrator), so one network can be
// integrated from many states. Every unit has an output sign s_i = ±1, the sign of its
// contribution to the network output Σ_{i output} s_i · out_i (out = u for Ekeberg, y for the
// CTRNN and Matsuoka, x for the oscillator; a Matsuoka half-centre's ψ = y1 − y2 has s = +1,
// −1). Between units the signed weights carry the sign, except in Ekeberg's model, where the
// sign is Dale's rule: a unit with s_j = +1 makes excitatory synapses (Ψ+) of strength |w|,
// one with −1 inhibitory ones (Ψ−). An optional external input e_i is added to each unit's
// drive (Matsuoka: to the τ_u u̇ equation, as the feedback f of Paper VI eq. 4; CTRNN: inside
// σ; Ekeberg: to the excitatory input; oscillator: to τ v̇).
//
// The network output is Σ_{i output} s_i · out_i.

#include <string>
#include <utility>
#include <vector>

namespace evo::algorithms::cpg {

/// The four unit models of the pilot study.
enum class Model { kEkeberg, kCtrnn, kMatsuoka, kOscillator };

/// "ekeberg", "ctrnn", "matsuoka", "oscillator".
std::string model_name(Model model);
/// The model called `name`. @throws InvalidInput naming `parameter` for an unknown name.
Model parse_model(const std::string& name, const std::string& parameter);
/// State variables per unit: Ekeberg 3, CTRNN 1, Matsuoka 2, oscillator 2.
int state_per_unit(Model model);

// Paper VI's fixed Matsuoka half-centre parameters (Paper VI §3).
inline constexpr double kPaper6TauU = 0.025;
inline constexpr double kPaper6TauV = 0.3;
inline constexpr double kPaper6Beta = 2.5;
inline constexpr double kPaper6U0 = 1.0;
inline constexpr double kPaper6MutualInhibition = -2.0;  // w12 = w21

// Ekeberg's model: the thesis gives no values. Ours, after the excitatory interneurons of
// Ekeberg (1993, Biol. Cybern. 69): threshold Θ, gain Γ, dendritic delay τ_D, adaptation
// time constant τ_A and strength μ.
inline constexpr double kEkebergTheta = -0.2;
inline constexpr double kEkebergGamma = 1.8;
inline constexpr double kEkebergTauD = 0.03;
inline constexpr double kEkebergTauA = 0.4;
inline constexpr double kEkebergMu = 0.3;

// CTRNN: the thesis gives no time constant. Ours: 0.1 s, a tenth of a walking cycle.
inline constexpr double kCtrnnTau = 0.1;

// Nonlinear oscillator: the thesis gives no values. Ours: τ = 1/(2π) s makes an uncoupled
// unit oscillate at 1 Hz (a walking cycle), α = 1 reaches the limit cycle in about a cycle.
inline constexpr double kOscillatorTau = 0.15915494309189535;
inline constexpr double kOscillatorAlpha = 1.0;

/// The most units a CpgNetwork may have (derivative() keeps per-unit scratch on the stack).
inline constexpr int kMaxUnits = 32;

/// One unit of a network: its constants. `bias` is u0 (Matsuoka), θ (CTRNN), E (oscillator,
/// > 0) or a tonic excitatory drive added to ξ+'s input (Ekeberg). `time_scale` multiplies
/// all of the unit's time constants.
struct CpgUnit {
  double bias{0.0};
  double time_scale{1.0};
  double sign{1.0};  // +1 or -1
  bool output{false};
  double initial{0.0};  // initial value of the first state variable (u, y, x, ξ+)
};

/// Model constants shared by all units of a network (the defaults above).
struct ModelConstants {
  double ekeberg_theta{kEkebergTheta}, ekeberg_gamma{kEkebergGamma},
      ekeberg_tau_d{kEkebergTauD}, ekeberg_tau_a{kEkebergTauA}, ekeberg_mu{kEkebergMu};
  double ctrnn_tau{kCtrnnTau};
  double matsuoka_tau_u{kPaper6TauU}, matsuoka_tau_v{kPaper6TauV}, matsuoka_beta{kPaper6Beta};
  double oscillator_tau{kOscillatorTau}, oscillator_alpha{kOscillatorAlpha};
};

/// An immutable CPG network: model, constants, units and the weights w_ij (from unit j to
/// unit i, row-major n×n; zero = no connection) plus, for the oscillator, b_ij. See the file
/// comment for the equations. derivative() and output() do not allocate.
class CpgNetwork {
 public:
  /// @pre n = units.size() <= kMaxUnits, weights.size() == n*n (and velocity_weights likewise for the oscillator, empty
  /// otherwise); time scales > 0; oscillator energies > 0.
  CpgNetwork(Model model, ModelConstants constants, std::vector<CpgUnit> units,
             std::vector<double> weights, std::vector<double> velocity_weights = {});

  Model model() const { return model_; }
  const ModelConstants& constants() const { return constants_; }
  int units() const { return static_cast<int>(units_.size()); }
  const CpgUnit& unit(int i) const { return units_[static_cast<std::size_t>(i)]; }
  double weight(int i, int j) const { return weights_[index(i, j)]; }
  /// Size of a state vector: units() * state_per_unit(model()).
  int state_size() const { return units() * per_unit_; }

  /// Writes the initial state (each unit's `initial` into its first variable, zeros
  /// elsewhere) into `state` (state_size() values).
  void initial_state(double* state) const;
  /// dstate/dt at `state`; `external` holds one input per unit or is null (no input).
  void derivative(const double* state, const double* external, double* dstate) const;
  /// out_i (before the sign) of unit i at `state`.
  double unit_output(const double* state, int i) const;
  /// The network output Σ_{i output} s_i · out_i.
  double output(const double* state) const;

 private:
  std::size_t index(int i, int j) const {
    return static_cast<std::size_t>(i) * units_.size() + static_cast<std::size_t>(j);
  }
  double ekeberg_u(const double* s, int i) const;

  Model model_;
  ModelConstants constants_;
  std::vector<CpgUnit> units_;
  std::vector<double> weights_;
  std::vector<double> velocity_weights_;
  // The non-zero w_ij by row (j ascending): unit i's inputs are sparse_[row_start_[i] ..
  // row_start_[i + 1]) (Matsuoka's derivative: the same sums as the dense loop, fewer steps).
  std::vector<std::pair<int, double>> sparse_;
  std::vector<std::size_t> row_start_;
  int per_unit_;
};

/// A fixed-step classical Runge-Kutta (RK4) integrator of one CpgNetwork from its own state;
/// the scratch vectors are allocated once, so step() does not allocate.
class Rk4Integrator {
 public:
  /// Starts at network.initial_state(). @pre step > 0. The network must outlive this object.
  Rk4Integrator(const CpgNetwork& network, double step);

  /// Advances by one step with the external input `external` (one per unit, or null) held
  /// constant over the step. Returns false (and leaves the state as it is) once any state
  /// variable is NaN, infinite or beyond ±kDivergenceBound: the network diverged.
  bool step(const double* external = nullptr);
  double output() const { return network_->output(state_.data()); }
  double unit_output(int i) const { return network_->unit_output(state_.data(), i); }
  const std::vector<double>& state() const { return state_; }
  /// Replaces the state. @pre state.size() == network.state_size().
  void set_state(const std::vector<double>& state);
  /// Continues from the current state with another network of the same size (a gait
  /// switch, or the same network with other time constants). It must outlive this object.
  /// @pre network.state_size() == state().size().
  void set_network(const CpgNetwork& network);
  const CpgNetwork& network() const { return *network_; }
  double time() const { return time_; }
  double step_size() const { return h_; }
  bool diverged() const { return diverged_; }

  /// A state variable beyond this bound counts as divergence (ours: far beyond any
  /// oscillation of these models, whose states stay within ±100 for sane parameters).
  static constexpr double kDivergenceBound = 1e6;

 private:
  const CpgNetwork* network_;
  double h_;
  double time_{0.0};
  bool diverged_{false};
  std::vector<double> state_, k1_, k2_, k3_, k4_, scratch_;
};

}  // namespace evo::algorithms::cpg
