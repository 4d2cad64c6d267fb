// The generated controllers (codegen/controller_c_source.h) from C++: the quadrotor flights of
// the `variants` study (QuadrotorPathCase: a built-in plant through its expression form, four
// inputs, 4 x 4 LU steps, RK4 lookahead and loop at 100 Hz) generated, compiled with the strict
// flags, run, and every sample of x and u compared with RunClosedLoopCase (sampled-data mode);
// and the refusals, each by its case-file key.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include "lookahead/codegen/controller_c_source.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/simulation/quadrotor_path_case.h"
#include "test_utilities/c_program.h"

namespace lookahead {
namespace {

// The demo's "sample t x.. u.." rows.
std::vector<std::vector<double>> DemoSamples(const std::string& output) {
  std::vector<std::vector<double>> rows;
  std::istringstream lines(output);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("sample ", 0) != 0) continue;
    std::istringstream values(line.substr(7));
    std::vector<double> row;
    for (double v; values >> v;) row.push_back(v);
    rows.push_back(row);
  }
  return rows;
}

// Generates spec's controller and demo, compiles them as one C file and returns its samples.
std::vector<std::vector<double>> RunGeneratedDemo(const ClosedLoopCase& spec,
                                                  const std::string& name) {
  const std::filesystem::path dir = test::FreshDirectory(name);
  ControllerCodeOptions options;
  options.prefix = name;
  const GeneratedController generated = GenerateController(spec, options);
  WriteGeneratedController(generated, dir);
  const std::string source = generated.files[1].text + "\n" + generated.files[2].text;
  const auto program = test::CompileCProgram(dir, name + "_all", source, "-I" + dir.string());
  return DemoSamples(test::RunProgram(program, ""));
}

// max over samples and columns of |c - lib| / max(|lib|, max |lib| of the column).
double LargestRelativeDifference(const std::vector<std::vector<double>>& generated,
                                 const SimulationResult& library) {
  const Eigen::Index n = library.states.cols();
  const Eigen::Index k = library.inputs.cols();
  double worst = 0.0;
  for (Eigen::Index c = 0; c < n + k; ++c) {
    const Matrix& m = c < n ? library.states : library.inputs;
    const Eigen::Index col = c < n ? c : c - n;
    const double scale = m.col(col).cwiseAbs().maxCoeff();
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      const double lib = m(i, col);
      const double gen = generated[static_cast<std::size_t>(i)][static_cast<std::size_t>(1 + c)];
      worst = std::max(worst, std::abs(gen - lib) / std::max({std::abs(lib), scale, 1e-300}));
    }
  }
  return worst;
}

// The quadrotor's f, Jacobians and h are its expression form's tape, which equals the compiled
// QuadrotorPlant to rounding (1e-15), not bit for bit; LU, rcond and dh/dx W are written
// in C where the library calls Eigen. Over 2 s of a stable flight that stays at 1e-12.
constexpr double kAgreement = 1e-12;

void ExpectFlightAgrees(QuadrotorPath path, const std::string& name,
                        std::optional<NewtonStepConfig> newton = std::nullopt) {
  QuadrotorPathSettings settings;
  settings.path = path;
  settings.t_final = 2.0;
  settings.window_start = 0.5;
  ClosedLoopCase spec = QuadrotorPathCase(settings);
  if (newton) spec.controller.newton = *newton;
  const ClosedLoopCaseRun run = RunClosedLoopCase(spec);
  ASSERT_FALSE(run.metrics.diverged);
  const auto generated = RunGeneratedDemo(spec, name);
  ASSERT_EQ(generated.size(), run.result.time.size());
  for (std::size_t i = 0; i < generated.size(); ++i) {
    ASSERT_NEAR(generated[i][0], run.result.time[i], 1e-12);
  }
  EXPECT_LE(LargestRelativeDifference(generated, run.result), kAgreement);
}

TEST(GeneratedControllerTest, TheQuadrotorCircleAgreesWithTheLibrary) {
  ExpectFlightAgrees(QuadrotorPath::kHorizontalCircle, "quad_circle");
}

TEST(GeneratedControllerTest, TheQuadrotorFigureEightAgreesWithTheLibrary) {
  ExpectFlightAgrees(QuadrotorPath::kFigureEight, "quad_eight");
}

// Damped least squares with k = 4: the generated one-sided Jacobi SVD against Eigen's
// two-sided JacobiSVD in the library, the same formula d = V diag(s / (s^2 + lambda^2)) U^T b.
TEST(GeneratedControllerTest, TheQuadrotorWithDampedStepsAgreesWithTheLibrary) {
  NewtonStepConfig damped;
  damped.method = NewtonStepConfig::Method::kDamped;
  damped.damping = 0.05;
  ExpectFlightAgrees(QuadrotorPath::kFigureEight, "quad_damped", damped);
}

std::string RefusedKey(const ClosedLoopCase& spec) {
  try {
    CheckControllerGeneratable(spec);
  } catch (const CodegenUnsupported& error) {
    return error.key();
  }
  return "";
}

TEST(GeneratedControllerTest, WhatItDoesNotGenerateIsRefusedByKey) {
  const ClosedLoopCase quadrotor = QuadrotorPathCase({});
  EXPECT_EQ(RefusedKey(quadrotor), "");
  ClosedLoopCase c = quadrotor;
  c.predictor.lookahead = IntegratorConfig{};
  c.predictor.lookahead.name = "cvodes-bdf";
  EXPECT_EQ(RefusedKey(c), "lookahead.name");
  c = quadrotor;
  c.predictor.derivative_method = "finite-difference";
  EXPECT_EQ(RefusedKey(c), "controller.derivative_method");
  c = quadrotor;
  c.simulation.loop.name = "odeint-rk4";
  EXPECT_EQ(RefusedKey(c), "loop.name");
  c = quadrotor;
  c.controller.newton.method = NewtonStepConfig::Method::kDamped;
  EXPECT_EQ(RefusedKey(c), "");  // any k
  c = quadrotor;
  c.controller.newton.method = NewtonStepConfig::Method::kPseudoInverse;
  EXPECT_EQ(RefusedKey(c), "controller.newton");  // k = 4 > 1
  c = quadrotor;
  c.plant = nullptr;
  EXPECT_EQ(RefusedKey(c), "plant.type");
  c = quadrotor;
  c.simulation.sample_period.reset();
  c.simulation.loop.step_size.reset();
  c.simulation.loop.step_count = 4;
  EXPECT_EQ(RefusedKey(c), "simulation.sample_period");
  ControllerCodeOptions bad;
  bad.prefix = "9lives";
  EXPECT_THROW(GenerateController(quadrotor, bad), std::invalid_argument);
}

}  // namespace
}  // namespace lookahead
