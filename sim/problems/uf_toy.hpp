#pragma once
// Paper V's toy problem (§VI, Fig. 4, eqs. (10)-(13), Table II): a robot with one binary
// proximity sensor s in {0, 1} and two behaviours, straight-line navigation B1 and turning
// B2, in a circularly symmetric arena. With U1 = 0 and U2 = a0 + a1 s + ... + ad s^d, a
// solution is correct iff U1 > U2 at s = 0 and U2 > U1 at s = 1, i.e. a0 < 0 and
// sum_i a_i > 0 (eqs. (11), (12)). I_D is the fraction of the cube [-L, L]^D, D = d + 1,
// of correct coefficient vectors (eq. (13)); it does not depend on L.

#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>

namespace evo::sim {

/// Paper V Table II: (D, I_D), estimated there from about 1e9 Monte Carlo samples each.
inline constexpr std::array<std::pair<std::uint32_t, double>, 12> kPaper5TableII = {{
    {2, 0.1250}, {3, 0.1458}, {4, 0.1615}, {5, 0.1711}, {6, 0.1783}, {7, 0.1837},
    {8, 0.1881}, {9, 0.1918}, {10, 0.1948}, {11, 0.1974}, {100, 0.2327}, {214, 0.2382}}};
/// The samples behind each Table II value ("a total of around 10^9 sampled points").
inline constexpr double kPaper5TableIISamples = 1e9;

/// True iff the coefficients a_0..a_{count-1} of U2 solve the toy problem (eqs. (11), (12)).
bool toy_correct(const double* coefficients, std::size_t count);

/// A Monte Carlo estimate of I_D: `correct` of `samples` uniform points of [-1, 1]^D.
struct ToyEstimate {
  std::uint64_t samples{0};
  std::uint64_t correct{0};
  double fraction() const {
    return samples == 0 ? 0.0 : static_cast<double>(correct) / static_cast<double>(samples);
  }
};

/// Estimates I_D from `samples` points drawn with Rng(seed). @pre dimension >= 1.
ToyEstimate estimate_toy_fraction(std::uint32_t dimension, std::uint64_t samples,
                                  std::uint64_t seed);

}  // namespace evo::sim
