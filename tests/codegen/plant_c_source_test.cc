// EmitPlantC: the emitted C99 compiled with the strict flags generated code must pass, run at
// random points, against the plant's own evaluation (the tape), for the two tanks, the
// expression pendulum and a plant the toolkit does not ship; float mode, the row-major
// layout, a nesting at the limit and a bad prefix.
#include "lookahead/codegen/plant_c_source.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_utilities/c_program.h"
#include "test_utilities/expression_pendulum_spec.h"

namespace lookahead {
namespace {

// The two tanks of data/cases/two_tanks.toml.
ExpressionPlantSpec TwoTanksCSpec() {
  ExpressionPlantSpec spec;
  spec.name = "two-tanks";
  spec.states = {"x1", "x2"};
  spec.inputs = {"u1"};
  spec.parameters = {{"c1", 0.5}, {"c2", 0.4}};
  spec.f = {"u1 - c1*sqrt(x1)", "c1*sqrt(x1) - c2*sqrt(x2)"};
  spec.h = {"x2"};
  return spec;
}

// A plant the toolkit does not ship: a damped arm on a cart with a saturating actuator, using
// every kind of tape operation the emitter prints (sums, products, quotients, integer and real
// powers, sqrt, exp, log, the trigonometric and hyperbolic functions, abs, rational and
// irrational constants, a folded constant subexpression).
ExpressionPlantSpec CartArmCSpec() {
  ExpressionPlantSpec spec;
  spec.name = "cart-arm";
  spec.states = {"p", "v", "th", "w"};
  spec.inputs = {"F", "tau"};
  spec.parameters = {{"m", 1.3}, {"l", 0.7}, {"d", 0.05}};
  spec.f = {"v",
            "(tanh(F) - d*v*abs(v) + m*l*w^2*sin(th)) / (1 + m*sin(th)^2)",
            "w",
            "(-9.81*sin(th) - cos(th)*atan(F)/l + tau/(m*l^2)) / (1 + 1/3) - d*w^3 "
            "+ exp(-p^2)*sqrt(2)/Pi + log(1 + v^2)/7 + (1+v^2)^(3/2)/100 + cosh(th)/1000"};
  spec.h = {"p + l*sin(th)", "l*cos(th)*sinh(w/10)", "asinh(v) + atan(w)"};
  return spec;
}

// A C main that reads x and u ("%la") per line and prints, in hexadecimal ("%a"), f, the three
// outputs of f_and_jacobians, the two of jacobians, h and dhdx.
std::string Harness(const std::string& prefix, int n, int k, int p, const char* scalar) {
  std::ostringstream c;
  c << "#include <stdio.h>\n"
    << "static void print(const " << scalar << " *v, int size) {\n"
    << "  int i;\n  for (i = 0; i < size; ++i) printf(\"%a \", (double)v[i]);\n}\n"
    << "int main(void) {\n"
    << "  " << scalar << " x[" << n << "] = {0}, u[" << k << "] = {0}, xdot[" << n
    << "], xdot2[" << n << "], dfdx[" << n * n << "], dfdu[" << n * k << "], dfdx2[" << n * n
    << "], dfdu2[" << n * k << "], y[" << p << "], dhdx[" << p * n << "];\n"
    << "  double value;\n  int i;\n"
    << "  for (;;) {\n"
    << "    for (i = 0; i < " << n + k << "; ++i) {\n"
    << "      if (scanf(\"%la\", &value) != 1) return 0;\n"
    << "      if (i < " << n << ") x[i] = (" << scalar << ")value; else u[i - " << n
    << "] = (" << scalar << ")value;\n    }\n"
    << "    " << prefix << "_f(0, x, u, xdot);\n"
    << "    " << prefix << "_f_and_jacobians(0, x, u, xdot2, dfdx, dfdu);\n"
    << "    " << prefix << "_jacobians(0, x, u, dfdx2, dfdu2);\n"
    << "    " << prefix << "_h(x, y);\n"
    << "    " << prefix << "_dhdx(x, dhdx);\n"
    << "    print(xdot, " << n << "); print(xdot2, " << n << "); print(dfdx, " << n * n
    << "); print(dfdu, " << n * k << ");\n"
    << "    print(dfdx2, " << n * n << "); print(dfdu2, " << n * k << "); print(y, " << p
    << "); print(dhdx, " << p * n << ");\n"
    << "    printf(\"\\n\");\n  }\n}\n";
  return c.str();
}

// The plant's values at (x, u) in the harness's order (matrices column-major, or row-major).
std::vector<double> TapeValues(const ExpressionPlant& plant, const Vector& x, const Vector& u,
                               bool row_major) {
  const int n = plant.state_dimension();
  const int k = plant.input_dimension();
  const int p = plant.output_dimension();
  Vector xdot(n), y(p);
  Matrix dfdx(n, n), dfdu(n, k), dhdx(p, n);
  plant.Dynamics(0.0, x, u, xdot);
  plant.DynamicsJacobians(0.0, x, u, dfdx, dfdu);
  plant.Output(x, y);
  plant.OutputJacobian(x, dhdx);
  std::vector<double> values;
  const auto append = [&](const Matrix& m) {
    const Matrix ordered = row_major ? Matrix(m.transpose()) : m;
    for (Eigen::Index i = 0; i < ordered.size(); ++i) values.push_back(ordered.data()[i]);
  };
  append(xdot);
  append(xdot);
  append(dfdx);
  append(dfdu);
  append(dfdx);
  append(dfdu);
  append(y);
  append(dhdx);
  return values;
}

struct RandomPoints {
  std::vector<Vector> x;
  std::vector<Vector> u;
  std::string text;  // "%a" per value, a line per point
};

// count points with x in (0.1, 2) (the tanks' levels must be positive) and u in (-2, 2).
RandomPoints MakePoints(int n, int k, int count) {
  std::mt19937 random(20261222);
  std::uniform_real_distribution<double> state(0.1, 2.0);
  std::uniform_real_distribution<double> input(-2.0, 2.0);
  RandomPoints points;
  std::ostringstream text;
  char word[64];
  for (int s = 0; s < count; ++s) {
    Vector x(n), u(k);
    for (int i = 0; i < n; ++i) x(i) = state(random);
    for (int j = 0; j < k; ++j) u(j) = input(random);
    for (int i = 0; i < n + k; ++i) {
      std::snprintf(word, sizeof word, "%a ", i < n ? x(i) : u(i - n));
      text << word;
    }
    text << "\n";
    points.x.push_back(x);
    points.u.push_back(u);
  }
  points.text = text.str();
  return points;
}

std::vector<std::vector<double>> ParseRows(const std::string& output) {
  std::vector<std::vector<double>> rows;
  std::istringstream lines(output);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::vector<double>& row = rows.emplace_back();
    std::string word;
    while (words >> word) row.push_back(std::strtod(word.c_str(), nullptr));
  }
  return rows;
}

// The emitted C of spec run at 200 random points; the largest difference from the tape in
// units of the tape value's last place (ulp), and the largest relative difference.
struct Agreement {
  double max_ulps = 0.0;
  double max_relative = 0.0;
};

Agreement CompareWithTape(const ExpressionPlantSpec& spec, const PlantCOptions& options,
                          const std::string& directory_name) {
  const ExpressionPlant plant(spec);
  const PlantCSource source = EmitPlantC(plant, options);
  const int n = plant.state_dimension();
  const int k = plant.input_dimension();
  const int p = plant.output_dimension();
  const bool single = options.scalar == CScalarType::kFloat;
  const std::string program_text =
      source.declarations + source.definitions +
      Harness(options.prefix, n, k, p, single ? "float" : "double");
  const auto program =
      test::CompileCProgram(test::FreshDirectory(directory_name), "plant", program_text);
  const RandomPoints points = MakePoints(n, k, 200);
  const auto rows = ParseRows(test::RunProgram(program, points.text));
  EXPECT_EQ(rows.size(), points.x.size());
  Agreement agreement;
  const bool row_major = options.layout == CMatrixLayout::kRowMajor;
  for (std::size_t s = 0; s < rows.size() && s < points.x.size(); ++s) {
    const std::vector<double> expected = TapeValues(plant, points.x[s], points.u[s], row_major);
    EXPECT_EQ(rows[s].size(), expected.size());
    for (std::size_t i = 0; i < expected.size() && i < rows[s].size(); ++i) {
      const double difference = std::abs(rows[s][i] - expected[i]);
      const double ulp = std::nextafter(std::abs(expected[i]), INFINITY) - std::abs(expected[i]);
      agreement.max_ulps = std::max(agreement.max_ulps, difference / ulp);
      agreement.max_relative =
          std::max(agreement.max_relative, difference / std::max(std::abs(expected[i]), 1e-300));
    }
  }
  std::printf("%s: largest difference from the tape %g ulp, %g relative\n",
              directory_name.c_str(), agreement.max_ulps, agreement.max_relative);
  return agreement;
}

// In double the C is the tape printed operation for operation (same IEEE operations in the
// same order, the same libm calls: sin and cos side by side become the one sincos the tape's
// evaluator also makes), so every value is bit for bit the tape's on this machine. The bound
// is kept at 4 ulp rather than 0 for a C compiler or a library build that contracts a*b + c
// into a fused multiply-add (one rounding fewer per contracted pair, a few ulp after the
// short chains of these models).
constexpr double kDoubleUlps = 4.0;

TEST(PlantCSourceTest, TwoTanksEqualTheTape) {
  const Agreement agreement = CompareWithTape(TwoTanksCSpec(), {"tanks"}, "c_two_tanks");
  EXPECT_LE(agreement.max_ulps, kDoubleUlps);
}

TEST(PlantCSourceTest, PendulumEqualsTheTape) {
  const Agreement agreement = CompareWithTape(test::PendulumSpec(1.0, 0.2), {}, "c_pendulum");
  EXPECT_LE(agreement.max_ulps, kDoubleUlps);
}

TEST(PlantCSourceTest, UnshippedPlantWithEveryOperationEqualsTheTape) {
  const Agreement agreement = CompareWithTape(CartArmCSpec(), {"cart_arm"}, "c_cart_arm");
  EXPECT_LE(agreement.max_ulps, kDoubleUlps);
}

TEST(PlantCSourceTest, RowMajorLayoutEqualsTheTransposedTape) {
  PlantCOptions options{"cart_arm_rows"};
  options.layout = CMatrixLayout::kRowMajor;
  const Agreement agreement = CompareWithTape(CartArmCSpec(), options, "c_cart_arm_rows");
  EXPECT_LE(agreement.max_ulps, kDoubleUlps);
}

TEST(PlantCSourceTest, FloatModeIsFloatAndCloseToTheTape) {
  PlantCOptions options{"cart_arm_float"};
  options.scalar = CScalarType::kFloat;
  const ExpressionPlant plant(CartArmCSpec());
  const PlantCSource source = EmitPlantC(plant, options);
  EXPECT_NE(source.definitions.find("sinf("), std::string::npos);
  EXPECT_EQ(source.definitions.find("double"), std::string::npos);
  EXPECT_EQ(source.definitions.find(" sin("), std::string::npos);
  // float carries 24 bits (6e-8 relative); the inputs are rounded to float first and the
  // longest chain (f_4 and its Jacobian) has about 40 operations with cancellation in the sums
  // of its terms of opposite signs: 1e-4 relative is well above what rounding explains and far
  // below what a wrong function or constant would give.
  const Agreement agreement = CompareWithTape(CartArmCSpec(), options, "c_cart_arm_float");
  EXPECT_LE(agreement.max_relative, 1e-4);
  EXPECT_GT(agreement.max_relative, 0.0);  // it is float arithmetic, not double
}

TEST(PlantCSourceTest, DeclarationsHaveTheDimensionMacrosAndPrototypes) {
  const ExpressionPlant plant(CartArmCSpec());
  const PlantCSource source = EmitPlantC(plant, {"arm"});
  for (const char* line :
       {"#define ARM_STATE_DIMENSION 4", "#define ARM_INPUT_DIMENSION 2",
        "#define ARM_OUTPUT_DIMENSION 3",
        "void arm_f(double t, const double *x, const double *u, double *xdot);",
        "void arm_dhdx(const double *x, double *dhdx);"}) {
    EXPECT_NE(source.declarations.find(line), std::string::npos) << line;
  }
  // One sin and one cos of th in f and its Jacobians (shared subexpressions).
  const std::string both =
      source.definitions.substr(source.definitions.find("void arm_f_and_jacobians"));
  const std::string body = both.substr(0, both.find("\n}\n"));
  std::size_t count = 0;
  for (std::size_t at = body.find("sin(x[2])"); at != std::string::npos;
       at = body.find("sin(x[2])", at + 1)) {
    ++count;
  }
  EXPECT_EQ(count, 1u) << body;
}

TEST(PlantCSourceTest, NestingAtTheLimitEmitsAndCompiles) {
  // 100 levels of parentheses (kMaxExpressionNesting): the emitter makes one pass over the tape,
  // no recursion over the expression.
  ExpressionPlantSpec spec;
  spec.states = {"x1"};
  spec.inputs = {"u1"};
  std::string f = "x1";
  for (int level = 0; level < kMaxExpressionNesting - 1; ++level) f = "(" + f + "+u1)";
  spec.f = {"sin" + f};
  spec.h = {"x1"};
  const ExpressionPlant plant(spec);
  const Agreement agreement = CompareWithTape(spec, {"deep"}, "c_deep");
  EXPECT_LE(agreement.max_ulps, kDoubleUlps);
}

TEST(PlantCSourceTest, BadPrefixIsRefusedByName) {
  const ExpressionPlant plant(TwoTanksCSpec());
  for (const char* prefix : {"", "1tank", "my-plant", "a b"}) {
    try {
      EmitPlantC(plant, {prefix});
      ADD_FAILURE() << "accepted prefix '" << prefix << "'";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(std::string("prefix '") + prefix + "'"),
                std::string::npos)
          << error.what();
    }
  }
}

}  // namespace
}  // namespace lookahead
