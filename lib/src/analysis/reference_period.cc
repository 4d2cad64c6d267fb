#include "lookahead/analysis/reference_period.h"

#include <cmath>
#include <numeric>
#include <vector>

#include "lookahead/control/constant_reference.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/control/sum_reference.h"

namespace lookahead {
namespace {

// Collects |omega_i| of the varying components; false for a reference that is not a sinusoid,
// a constant or a sum of them.
bool CollectFrequencies(const Reference& reference, std::vector<double>& omegas) {
  if (dynamic_cast<const ConstantReference*>(&reference) != nullptr) return true;
  if (const auto* sine = dynamic_cast<const SinusoidReference*>(&reference)) {
    for (Eigen::Index i = 0; i < sine->omega().size(); ++i) {
      if (sine->amplitude()[i] != 0.0 && sine->omega()[i] != 0.0) {
        omegas.push_back(std::abs(sine->omega()[i]));
      }
    }
    return true;
  }
  if (const auto* sum = dynamic_cast<const SumReference*>(&reference)) {
    for (const auto& term : sum->terms()) {
      if (!CollectFrequencies(*term, omegas)) return false;
    }
    return true;
  }
  return false;
}

// x ~ a / b with b <= kMaxPeriodDenominator to 1e-9 relative (continued fractions), or false.
bool RationalApproximation(double x, long long& a, long long& b) {
  long long p0 = 0, q0 = 1, p1 = 1, q1 = 0;
  double rest = x;
  for (int depth = 0; depth < 40; ++depth) {
    const double whole = std::floor(rest);
    const long long term = static_cast<long long>(whole);
    const long long p2 = term * p1 + p0;
    const long long q2 = term * q1 + q0;
    if (q2 > kMaxPeriodDenominator) return false;
    p0 = p1, q0 = q1, p1 = p2, q1 = q2;
    if (std::abs(static_cast<double>(p1) / static_cast<double>(q1) - x) <= 1e-9 * x) {
      a = p1;
      b = q1;
      return true;
    }
    const double fraction = rest - whole;
    if (fraction <= 0.0) return false;
    rest = 1.0 / fraction;
  }
  return false;
}

}  // namespace

std::optional<double> FindReferencePeriod(const Reference& reference) {
  std::vector<double> omegas;
  if (!CollectFrequencies(reference, omegas) || omegas.empty()) return std::nullopt;
  // omega_i = omega_1 a_i / b_i; with L = lcm(b_i), omega_i = omega_1 c_i / L (c_i integers)
  // and omega_0 = omega_1 gcd(c_i) / L.
  const double base = omegas.front();
  std::vector<long long> numerators, denominators;
  long long lcm = 1;
  for (const double omega : omegas) {
    long long a = 0, b = 1;
    if (!RationalApproximation(omega / base, a, b)) return std::nullopt;
    numerators.push_back(a);
    denominators.push_back(b);
    lcm = std::lcm(lcm, b);
    if (lcm > kMaxPeriodDenominator * kMaxPeriodDenominator) return std::nullopt;
  }
  long long divisor = 0;
  for (std::size_t i = 0; i < numerators.size(); ++i) {
    divisor = std::gcd(divisor, numerators[i] * (lcm / denominators[i]));
  }
  const double fundamental = base * static_cast<double>(divisor) / static_cast<double>(lcm);
  return 2.0 * M_PI / fundamental;
}

}  // namespace lookahead
