// The four CPG models (thesis §4.2.4): derivatives against hand-computed values, one RK4 step
// against an independent hand-written RK4, Matsuoka's half-centre properties (period with
// Paper VI's parameters, amplitude ∝ u0, frequency set by τ_u and τ_v, entrainment) and
// divergence detection.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <vector>

#include "algorithms/cpg/analysis.hpp"
#include "algorithms/cpg/models.hpp"

namespace evo::algorithms::cpg {
namespace {

std::vector<CpgUnit> two_units(double bias0, double bias1) {
  std::vector<CpgUnit> units(2);
  units[0].bias = bias0;
  units[1].bias = bias1;
  units[0].output = true;
  units[1].output = true;
  units[1].sign = -1.0;
  return units;
}

// Paper VI's half-centre: two Matsuoka neurons in mutual inhibition (w12 = w21 = -2),
// output ψ = y1 - y2; the first neuron starts slightly excited to break the symmetry.
CpgNetwork half_centre(double u0 = kPaper6U0, double time_scale = 1.0) {
  auto units = two_units(u0, u0);
  units[0].initial = 0.1;
  for (auto& u : units) u.time_scale = time_scale;
  return CpgNetwork(Model::kMatsuoka, {}, units,
                    {0.0, kPaper6MutualInhibition, kPaper6MutualInhibition, 0.0});
}

// A classical RK4 step written out independently of Rk4Integrator.
std::vector<double> hand_rk4(const std::function<std::vector<double>(const std::vector<double>&)>& f,
                             const std::vector<double>& x, double h) {
  auto add = [](const std::vector<double>& a, const std::vector<double>& b, double c) {
    std::vector<double> r(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) r[i] = a[i] + c * b[i];
    return r;
  };
  const auto k1 = f(x);
  const auto k2 = f(add(x, k1, h / 2));
  const auto k3 = f(add(x, k2, h / 2));
  const auto k4 = f(add(x, k3, h));
  std::vector<double> r(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) r[i] = x[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  return r;
}

std::vector<double> derivative_of(const CpgNetwork& net, const std::vector<double>& x) {
  std::vector<double> dx(x.size());
  net.derivative(x.data(), nullptr, dx.data());
  return dx;
}

void expect_rk4_step_matches(const CpgNetwork& net, const std::vector<double>& x0, double h) {
  Rk4Integrator rk4(net, h);
  rk4.set_state(x0);
  ASSERT_TRUE(rk4.step());
  const auto expected = hand_rk4([&](const std::vector<double>& x) { return derivative_of(net, x); }, x0, h);
  for (std::size_t i = 0; i < x0.size(); ++i) EXPECT_NEAR(rk4.state()[i], expected[i], 1e-12) << i;
  EXPECT_DOUBLE_EQ(rk4.time(), h);
}

TEST(MatsuokaModel, DerivativeMatchesTheEquationsByHand) {
  const CpgNetwork net = half_centre();
  // u = (0.5, -0.2), v = (0.1, 0.3): y = (0.5, 0).
  const std::vector<double> x{0.5, 0.1, -0.2, 0.3};
  const auto dx = derivative_of(net, x);
  EXPECT_NEAR(dx[0], (-0.5 - 2.5 * 0.1 + (-2.0) * 0.0 + 1.0) / 0.025, 1e-12);  // 10
  EXPECT_NEAR(dx[0], 10.0, 1e-12);
  EXPECT_NEAR(dx[1], (-0.1 + 0.5) / 0.3, 1e-12);
  EXPECT_NEAR(dx[2], -22.0, 1e-12);  // (0.2 - 0.75 - 2*0.5 + 1) / 0.025
  EXPECT_NEAR(dx[3], -1.0, 1e-12);   // (-0.3 + 0) / 0.3
  EXPECT_DOUBLE_EQ(net.output(x.data()), 0.5);  // y1 - y2
  expect_rk4_step_matches(net, x, 0.002);
}

TEST(CtrnnModel, DerivativeMatchesTheEquationsByHand) {
  auto units = two_units(0.5, -1.0);
  units[1].time_scale = 2.0;
  const CpgNetwork net(Model::kCtrnn, {}, units, {1.0, -2.0, 3.0, 0.0});
  const std::vector<double> y{0.2, 0.7};
  const auto dy = derivative_of(net, y);
  const auto sigma = [](double a) { return 1.0 / (1.0 + std::exp(-a)); };
  EXPECT_NEAR(dy[0], (-0.2 + sigma(1.0 * 0.2 - 2.0 * 0.7 + 0.5)) / 0.1, 1e-12);
  EXPECT_NEAR(dy[1], (-0.7 + sigma(3.0 * 0.2 - 1.0)) / 0.2, 1e-12);
  EXPECT_NEAR(dy[0], (-0.2 + 0.3318122278318339) / 0.1, 1e-12);  // σ(-0.7)
  EXPECT_NEAR(net.output(y.data()), 0.2 - 0.7, 1e-15);
  expect_rk4_step_matches(net, y, 0.002);
}

TEST(EkebergModel, DerivativeMatchesTheEquationsByHand) {
  // Unit 0 excitatory (sign +1), unit 1 inhibitory (sign -1); w01 = 0.8 (inhibitory synapse
  // onto 0 from 1), w10 = 1.5 (excitatory onto 1 from 0); tonic drive 0.4 into unit 0.
  auto units = two_units(0.4, 0.0);
  const CpgNetwork net(Model::kEkeberg, {}, units, {0.0, 0.8, 1.5, 0.0});
  // state per unit: ξ+, ξ-, ϑ
  const std::vector<double> s{0.6, 0.1, 0.2, 0.3, 0.05, 0.1};
  const double u0 = 1.0 - std::exp((-0.2 - 0.6) * 1.8) - 0.1 - 0.3 * 0.2;
  const double u1 = 1.0 - std::exp((-0.2 - 0.3) * 1.8) - 0.05 - 0.3 * 0.1;
  EXPECT_NEAR(u0, 0.60307, 1e-5);  // 1 - e^-1.44 - 0.16 = 1 - 0.23693 - 0.16
  const auto ds = derivative_of(net, s);
  EXPECT_NEAR(ds[0], (0.4 - 0.6) / 0.03, 1e-12);             // no excitatory synapse onto 0
  EXPECT_NEAR(ds[1], (0.8 * u1 - 0.1) / 0.03, 1e-12);         // inhibition from unit 1
  EXPECT_NEAR(ds[2], (u0 - 0.2) / 0.4, 1e-12);
  EXPECT_NEAR(ds[3], (1.5 * u0 - 0.3) / 0.03, 1e-12);         // excitation from unit 0
  EXPECT_NEAR(ds[4], (0.0 - 0.05) / 0.03, 1e-12);
  EXPECT_NEAR(ds[5], (u1 - 0.1) / 0.4, 1e-12);
  EXPECT_NEAR(net.output(s.data()), u0 - u1, 1e-12);
  expect_rk4_step_matches(net, s, 0.002);
}

TEST(EkebergModel, OutputIsZeroWhenTheActivationIsNegative) {
  const CpgNetwork net(Model::kEkeberg, {}, two_units(0.0, 0.0), {0.0, 0.0, 0.0, 0.0});
  const std::vector<double> s{0.0, 2.0, 0.0, 0.0, 0.0, 0.0};  // ξ- = 2 inhibits unit 0 fully
  EXPECT_EQ(net.unit_output(s.data(), 0), 0.0);
}

TEST(OscillatorModel, DerivativeMatchesTheEquationsByHand) {
  auto units = two_units(0.5, 0.25);
  const CpgNetwork net(Model::kOscillator, {}, units, {0.0, 0.3, -0.2, 0.0}, {0.0, 0.1, 0.4, 0.0});
  const std::vector<double> s{0.6, -0.3, 0.2, 0.5};  // x0, v0, x1, v1
  const double tau = kOscillatorTau;
  const auto ds = derivative_of(net, s);
  EXPECT_NEAR(ds[0], -0.3 / tau, 1e-12);
  EXPECT_NEAR(ds[1], (-(0.36 + 0.09 - 0.5) / 0.5 * -0.3 - 0.6 + 0.3 * 0.2 + 0.1 * 0.5) / tau, 1e-12);
  EXPECT_NEAR(ds[2], 0.5 / tau, 1e-12);
  EXPECT_NEAR(ds[3], (-(0.04 + 0.25 - 0.25) / 0.25 * 0.5 - 0.2 - 0.2 * 0.6 + 0.4 * -0.3) / tau, 1e-12);
  expect_rk4_step_matches(net, s, 0.002);
}

TEST(OscillatorModel, WithoutTheEnergyTermOneRk4StepIsTheFourthOrderTaylorRotation) {
  // α = 0 leaves the harmonic oscillator τ v̇ = -x, τ ẋ = v, whose RK4 step is exactly the
  // rotation by θ = h/τ truncated after θ^4.
  ModelConstants c;
  c.oscillator_alpha = 0.0;
  std::vector<CpgUnit> one(1);
  one[0].bias = 1.0;
  one[0].output = true;
  one[0].initial = 0.8;
  const CpgNetwork net(Model::kOscillator, c, one, {0.0}, {0.0});
  const double h = 0.01;
  Rk4Integrator rk4(net, h);
  ASSERT_TRUE(rk4.step());
  const double th = h / kOscillatorTau;
  const double cos4 = 1 - th * th / 2 + th * th * th * th / 24;
  const double sin4 = th - th * th * th / 6;
  EXPECT_NEAR(rk4.state()[0], 0.8 * cos4, 1e-14);
  EXPECT_NEAR(rk4.state()[1], -0.8 * sin4, 1e-14);
}

TEST(MatsuokaHalfCentre, WithPaper6ParametersOscillatesNearWalkingFrequency) {
  const auto trace = simulate_output(half_centre(), 0.001, 20.0, 0.001);
  ASSERT_FALSE(trace.diverged);
  const double period = mean_period(trace.samples, trace.sample_every, 10000);
  // ≈ 0.56 s, i.e. 1.8 Hz: the step frequency of a walking child-sized robot.
  EXPECT_NEAR(period, 0.563, 0.01);
  EXPECT_GT(peak_to_peak(trace.samples, 10000), 1.0);
}

TEST(MatsuokaHalfCentre, AmplitudeDoublesWithTheTonicInput) {
  const auto base = simulate_output(half_centre(1.0), 0.001, 20.0, 0.001);
  const auto doubled = simulate_output(half_centre(2.0), 0.001, 20.0, 0.001);
  const auto halved = simulate_output(half_centre(0.5), 0.001, 20.0, 0.001);
  const double a = peak_to_peak(base.samples, 10000);
  EXPECT_NEAR(peak_to_peak(doubled.samples, 10000) / a, 2.0, 1e-3);
  EXPECT_NEAR(peak_to_peak(halved.samples, 10000) / a, 0.5, 1e-3);
  // The frequency does not depend on u0.
  EXPECT_NEAR(mean_period(doubled.samples, 0.001, 10000), mean_period(base.samples, 0.001, 10000), 2e-3);
}

TEST(MatsuokaHalfCentre, TimeConstantsSetTheFrequency) {
  const double base = mean_period(simulate_output(half_centre(1.0, 1.0), 0.0005, 20.0, 0.0005).samples, 0.0005, 20000);
  const double slow = mean_period(simulate_output(half_centre(1.0, 2.0), 0.0005, 20.0, 0.0005).samples, 0.0005, 20000);
  const double fast = mean_period(simulate_output(half_centre(1.0, 0.5), 0.0005, 20.0, 0.0005).samples, 0.0005, 20000);
  EXPECT_NEAR(slow / base, 2.0, 0.01);
  EXPECT_NEAR(fast / base, 0.5, 0.01);
}

// Drives the half-centre with e(t) = ±A sin(2π t / T) (flexor +, extensor -) for `driven`
// seconds, then lets it run free; returns the output sampled every millisecond.
std::vector<double> entrain(double amplitude, double drive_period, double driven, double total) {
  const CpgNetwork net = half_centre();
  const double h = 0.001;
  Rk4Integrator rk4(net, h);
  std::vector<double> out;
  double e[2];
  while (rk4.time() < total - 1e-9) {
    const double t = rk4.time() + h / 2;  // the input held over a step is its midpoint value
    const double s = t < driven ? amplitude * std::sin(2 * std::numbers::pi * t / drive_period) : 0.0;
    e[0] = s;
    e[1] = -s;
    EXPECT_TRUE(rk4.step(e));
    out.push_back(rk4.output());
  }
  return out;
}

TEST(MatsuokaHalfCentre, EntrainsToAnExternalRhythmAndReturnsToItsOwnFrequencyAfterwards) {
  const double own = 0.563;
  for (const double drive_period : {0.5, 0.65}) {
    const auto out = entrain(1.0, drive_period, 20.0, 40.0);
    // Locked during the second half of the drive: the period is the drive's.
    const std::vector<double> driven(out.begin() + 10000, out.begin() + 20000);
    EXPECT_NEAR(mean_period(driven, 0.001), drive_period, 0.005) << drive_period;
    // Free again: back to its own period.
    const std::vector<double> free(out.begin() + 30000, out.end());
    EXPECT_NEAR(mean_period(free, 0.001), own, 0.01) << drive_period;
  }
}

TEST(Rk4Integrator, StopsAtDivergenceAndReportsIt) {
  // Self-excitation w00 = 10 beats β: u grows exponentially past the bound.
  std::vector<CpgUnit> one(1);
  one[0].bias = 1.0;
  one[0].output = true;
  const CpgNetwork net(Model::kMatsuoka, {}, one, {10.0});
  const auto trace = simulate_output(net, 0.002, 60.0, 0.01);
  EXPECT_TRUE(trace.diverged);
  EXPECT_GT(trace.diverged_at, 0.0);
  EXPECT_LT(trace.diverged_at, 60.0);
  for (const double y : trace.samples) EXPECT_TRUE(std::isfinite(y));
}

TEST(Rk4Integrator, ANanStateIsDivergence) {
  const CpgNetwork net = half_centre();
  Rk4Integrator rk4(net, 0.002);
  rk4.set_state({std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0, 0.0});
  EXPECT_FALSE(rk4.step());
  EXPECT_TRUE(rk4.diverged());
  EXPECT_FALSE(rk4.step());
}

}  // namespace
}  // namespace evo::algorithms::cpg
