#include "lookahead/analysis/position_example.h"

#include <cmath>
#include <limits>

#include "lookahead/core/validation.h"

namespace lookahead {
namespace {

// Below |aT| = kSeriesCutoff, D = e^{aT} - 1 - aT comes from its Taylor series (see
// ExpRemainder).
constexpr double kSeriesCutoff = 1.0;
// D = x^2 sum_{j=0}^{kSeriesTerms-1} x^j / (j+2)!, i.e. terms up to x^19. The first term
// dropped, |x|^20 / 20!, is below 1.2e-18 relative to D for |x| < 1 (D / x^2 >= e^{-1} there),
// far under eps = 2.2e-16.
constexpr int kSeriesTerms = 18;

struct SeriesCoefficients {
  double value[kSeriesTerms];
};

// value[j] = 1 / (j + 2)!.
constexpr SeriesCoefficients MakeSeriesCoefficients() {
  SeriesCoefficients coefficients{};
  double factorial = 2.0;  // 2!
  for (int j = 0; j < kSeriesTerms; ++j) {
    coefficients.value[j] = 1.0 / factorial;
    factorial *= static_cast<double>(j + 3);
  }
  return coefficients;
}

constexpr SeriesCoefficients kSeries = MakeSeriesCoefficients();

// D(x) = e^x - 1 - x > 0 for x != 0, accurate to a few ulp for every x.
// expm1(x) - x carries the absolute rounding error ~ eps (|expm1 x| + |x|), so its relative
// error is ~ eps (|expm1 x| + |x|) / D: at most ~4.4 eps for |x| >= 1, but it grows like
// 4 eps / |x| below (expm1 x ~ x cancels against x: 400 eps at |x| = 1e-2, 4e6 eps at 1e-6).
// Below the cut-off 1 the series is used instead; its terms fall by at least 1/(j+3) each, so
// Horner's rule sums it with a few ulp of rounding (also for x < 0: the alternating sum is
// >= e^{-1} times x^2 while the terms' absolute sum is <= (e - 2) x^2, a condition number < 2).
double ExpRemainder(double x) {
  if (std::abs(x) < kSeriesCutoff) {
    double sum = kSeries.value[kSeriesTerms - 1];
    for (int j = kSeriesTerms - 2; j >= 0; --j) sum = sum * x + kSeries.value[j];
    return x * x * sum;
  }
  return std::expm1(x) - x;
}

// Checks shared by the formulas that divide by a.
void ValidateFormulaArguments(std::string_view context, double a, double T) {
  RequireFinite(context, "a", a);
  if (a == 0.0) {
    ThrowInvalidArgument(context, "a", FormatNumber(a),
                         "!= 0 (the closed forms divide by a; use the LTI block exponential)");
  }
  RequirePositive(context, "T", T);
}

}  // namespace

double PositionExamplePrediction(double a, double T, double ramp_slope, double x1, double x2,
                                 double u) {
  constexpr const char* kContext = "PositionExamplePrediction";
  ValidateFormulaArguments(kContext, a, T);
  RequireFinite(kContext, "ramp_slope", ramp_slope);
  RequireFinite(kContext, "x1", x1);
  RequireFinite(kContext, "x2", x2);
  RequireFinite(kContext, "u", u);
  const double x = a * T;
  // Eq. 28 with its u terms (e^{aT} - 1)/a^2 - T/a = D/a^2 combined, which avoids their
  // cancellation for small |aT|.
  return x1 + std::expm1(x) / a * x2 + ExpRemainder(x) / (a * a) * u - ramp_slope * T;
}

double PositionExampleInputDerivative(double a, double T) {
  ValidateFormulaArguments("PositionExampleInputDerivative", a, T);
  // Eq. 29: (e^{aT} - 1 - aT) / a^2 = D / a^2.
  return ExpRemainder(a * T) / (a * a);
}

Matrix PositionExampleClosedLoopMatrix(double a, double T, double alpha) {
  constexpr const char* kContext = "PositionExampleClosedLoopMatrix";
  ValidateFormulaArguments(kContext, a, T);
  RequirePositive(kContext, "alpha", alpha);
  const double x = a * T;
  const double remainder = ExpRemainder(x);
  // (e^{aT} - 1) / D -> 1 as aT -> +inf, where both overflow to inf.
  const double growth_ratio = std::isinf(remainder) ? 1.0 : std::expm1(x) / remainder;
  // Eq. 30 with the last row scaled by alpha: Psi_T = a^2 / D, C e^{AT} = [1, (e^{aT} - 1)/a].
  Matrix phi(3, 3);
  phi << 0.0, 1.0, 0.0,
         0.0, a, 1.0,
         -alpha * a * a / remainder, -alpha * a * growth_ratio, -alpha;
  return phi;
}

std::array<double, 4> PositionExampleCharacteristicPolynomial(double a, double T, double alpha) {
  constexpr const char* kContext = "PositionExampleCharacteristicPolynomial";
  ValidateFormulaArguments(kContext, a, T);
  RequirePositive(kContext, "alpha", alpha);
  const double remainder = ExpRemainder(a * T);
  // det(lambda I - Phi_T) by the first row: lambda ((lambda - a)(lambda + alpha) - phi32)
  // - phi31, with phi31 = -alpha a^2 / D, phi32 = -alpha a (e^{aT} - 1) / D; the lambda
  // coefficient -alpha a + alpha a (e^{aT} - 1) / D = alpha a (e^{aT} - 1 - D) / D = alpha a^2 T / D.
  const double gain = alpha * a * a / remainder;
  return {1.0, alpha - a, gain * T, gain};
}

std::array<double, 4> PositionExampleRouthColumn(double a, double T, double alpha) {
  constexpr const char* kContext = "PositionExampleRouthColumn";
  ValidateFormulaArguments(kContext, a, T);
  RequirePositive(kContext, "alpha", alpha);
  const double gain = alpha * a * a / ExpRemainder(a * T);
  const double c2 = alpha - a;
  // Routh rows [1, c1'], [c2, c0], [(c2 c1' - c0) / c2], [c0] with c1' = gain T, c0 = gain:
  // c1 = gain ((alpha - a) T - 1) / (alpha - a), written so that its sign is exact near the
  // boundary T = 1/(alpha - a). For c2 = 0 the epsilon method (c2 -> +0) gives c1 -> -inf.
  const double c1 = c2 == 0.0 ? -std::numeric_limits<double>::infinity()
                              : gain * std::fma(c2, T, -1.0) / c2;
  return {1.0, c2, c1, gain};
}

bool PositionExampleIsStable(double a, double T, double alpha) {
  constexpr const char* kContext = "PositionExampleIsStable";
  // a = 0 is allowed here: the condition has the a -> 0 limit (alpha T > 1) of the formulas.
  RequireFinite(kContext, "a", a);
  RequirePositive(kContext, "T", T);
  RequirePositive(kContext, "alpha", alpha);
  // Proposition 2: c2 = alpha - a > 0 and c1 > 0 <=> T > 1/(alpha - a); c3, c0 are always > 0.
  return a < alpha && T > 1.0 / (alpha - a);
}

double PositionExampleCriticalHorizon(double a, double alpha) {
  constexpr const char* kContext = "PositionExampleCriticalHorizon";
  RequireFinite(kContext, "a", a);
  RequirePositive(kContext, "alpha", alpha);
  if (!(a < alpha)) {
    ThrowInvalidArgument(kContext, "a", FormatNumber(a),
                         "< alpha = " + FormatNumber(alpha) + " (no horizon stabilises a >= alpha)");
  }
  return 1.0 / (alpha - a);
}

}  // namespace lookahead
