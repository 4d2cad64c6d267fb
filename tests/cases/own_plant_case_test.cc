// A plant the toolkit does not ship, from a case file: the two tanks of
// data/cases/two_tanks.toml, an expression plant, run through the programs track, boundary and
// compare as a user would, and their numbers checked against an independent computation: the
// same model written as a compiled Plant with hand-derived Jacobians, run through the library
// (RunClosedLoopCase, FindCaseBoundaries, PredictOnce), the equilibrium's closed form and the
// eigenvalues of the closed-loop Jacobian on both sides of each continuous T*.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "lookahead/analysis/case_boundary.h"
#include "lookahead/analysis/closed_loop_stability.h"
#include "lookahead/analysis/lookahead_comparison.h"
#include "lookahead/cases/case_file.h"

namespace lookahead {
namespace {

// x1' = u1 - c1 sqrt(x1), x2' = c1 sqrt(x1) - c2 sqrt(x2), y = x2, derived by hand.
class TwoTanksPlant final : public Plant {
 public:
  std::string name() const override { return "two-tanks-compiled"; }
  int state_dimension() const override { return 2; }
  int input_dimension() const override { return 1; }
  void Dynamics(double, const VectorConstRef& x, const VectorConstRef& u,
                VectorRef xdot) const override {
    xdot << u(0) - c1_ * std::sqrt(x(0)), c1_ * std::sqrt(x(0)) - c2_ * std::sqrt(x(1));
  }
  bool has_analytic_jacobians() const override { return true; }
  void DynamicsJacobians(double, const VectorConstRef& x, const VectorConstRef&, MatrixRef dfdx,
                         MatrixRef dfdu) const override {
    const double d1 = c1_ / (2.0 * std::sqrt(x(0))), d2 = c2_ / (2.0 * std::sqrt(x(1)));
    dfdx << -d1, 0.0, d1, -d2;
    dfdu << 1.0, 0.0;
  }
  void Output(const VectorConstRef& x, VectorRef y) const override { y(0) = x(1); }
  bool has_analytic_output_jacobian() const override { return true; }
  void OutputJacobian(const VectorConstRef&, MatrixRef dhdx) const override { dhdx << 0.0, 1.0; }

 private:
  double c1_ = 0.5, c2_ = 0.4;  // as [plant.parameters] of the file
};

const std::string kCase = std::string(LOOKAHEAD_CASES_DIR) + "/two_tanks.toml";
const std::string kScratch = LOOKAHEAD_SCRATCH_DIR;

// The same tanks with the reference lookahead (reference-mp on the expression plant's
// extended-precision model), sampled every 0.1 s.
const std::string kReferenceMpCase =
    std::string(LOOKAHEAD_CASES_DIR) + "/two_tanks_reference_mp.toml";

// Runs `program CASE --out DIR [flags]` and reads DIR/summary.json.
nlohmann::json RunProgram(const std::string& program, const std::string& flags = "",
                          const std::string& case_file = kCase) {
  const std::string out = kScratch + "/" + program + (case_file == kCase ? "" : "_other");
  const std::string command = std::string(LOOKAHEAD_PROGRAM_DIR) + "/" + program + " '" +
                              case_file + "' --out '" + out + "' " + flags + " > '" + out +
                              ".stdout' 2> '" + out + ".stderr'";
  std::filesystem::create_directories(kScratch);
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  nlohmann::json summary;
  std::ifstream(out + "/summary.json") >> summary;
  return summary;
}

// Relative agreement of a JSON number with a double.
void ExpectClose(const nlohmann::json& value, double expected, double tolerance,
                 const std::string& what) {
  ASSERT_TRUE(value.is_number()) << what << ": " << value.dump();
  const double v = value.get<double>();
  EXPECT_LE(std::abs(v - expected), tolerance * std::max(std::abs(expected), 1e-300))
      << what << ": program " << v << ", compiled plant " << expected;
}

// The case as the file gives it, on the compiled plant.
ClosedLoopCase CompiledCase() {
  ClosedLoopCase c = LoadCaseFile(kCase).closed_loop;
  c.plant = std::make_shared<TwoTanksPlant>();
  return c;
}

// Expression and compiled plants round differently in the last bits of each evaluation; over
// a stable closed loop of 4000 steps such differences stay far below 1e-9 relative.
constexpr double kLoopTolerance = 1e-9;

TEST(OwnPlantCaseTest, TrackAgreesWithTheCompiledPlant) {
  const ClosedLoopCase c = CompiledCase();
  // The file's settings as written (the parse itself is case_file_test's).
  EXPECT_EQ(c.predictor.horizon, 1.5);
  EXPECT_EQ(c.predictor.lookahead.name, "rk4");
  EXPECT_EQ(c.predictor.lookahead.step_count, 50);
  EXPECT_EQ(c.simulation.t_final, 40.0);
  const nlohmann::json summary = RunProgram("track");
  const nlohmann::json& metrics = summary.at("cases").at(0).at("metrics");
  const ClosedLoopCaseRun run = RunClosedLoopCase(c);
  ASSERT_FALSE(run.metrics.diverged);
  EXPECT_EQ(metrics.at("diverged"), false);
  ExpectClose(metrics.at("error_integral"), run.metrics.error_integral, kLoopTolerance, "E");
  ExpectClose(metrics.at("mean_abs_error"), run.metrics.mean_abs_error, kLoopTolerance, "mean");
  ExpectClose(metrics.at("max_abs_output"), run.metrics.max_abs_output, kLoopTolerance, "max y");
  ExpectClose(metrics.at("final_output").at(0), run.metrics.final_output(0), kLoopTolerance,
              "final y");
  ExpectClose(metrics.at("peak_abs_input"), run.metrics.peak_abs_input, kLoopTolerance, "|u|");
  ExpectClose(metrics.at("peak_abs_input_rate"), run.metrics.peak_abs_input_rate,
              kLoopTolerance, "|u'|");
  EXPECT_LT(std::abs(run.metrics.final_output(0) - 1.0), 1e-3);  // it does track the level
}

TEST(OwnPlantCaseTest, TrackWithTheReferenceMpLookaheadAgreesWithTheCompiledPlant) {
  // The compiled plant is written for double only (reference-mp refuses it), so its loop
  // takes CVODES at rtol 1e-12 as the lookahead: g and dg/du within ~1e-11 of reference-mp's
  // (which is exact to its 1e-20), and the stable sampled loop of 200 samples keeps the
  // metrics' difference near that: 1e-9 relative leaves a factor ~100.
  ClosedLoopCase c = LoadCaseFile(kReferenceMpCase).closed_loop;
  EXPECT_EQ(c.predictor.lookahead.name, "reference-mp");
  EXPECT_EQ(c.predictor.lookahead.rtol, 1e-20);
  ASSERT_TRUE(c.simulation.sample_period.has_value());
  ASSERT_NE(c.plant->extended_precision_model(), nullptr);
  const nlohmann::json summary = RunProgram("track", "", kReferenceMpCase);
  const nlohmann::json& json = summary.at("cases").at(0);
  EXPECT_EQ(json.at("params").at("lookahead").at("name"), "reference-mp") << json.dump();
  c.plant = std::make_shared<TwoTanksPlant>();
  c.predictor.lookahead = ToleranceSetting("cvodes-bdf", 1e-12, 1e-14).config;
  const ClosedLoopCaseRun run = RunClosedLoopCase(c);
  ASSERT_FALSE(run.metrics.diverged);
  const nlohmann::json& metrics = json.at("metrics");
  EXPECT_EQ(metrics.at("diverged"), false);
  ExpectClose(metrics.at("error_integral"), run.metrics.error_integral, 1e-9, "E");
  ExpectClose(metrics.at("final_output").at(0), run.metrics.final_output(0), 1e-9, "final y");
  ExpectClose(metrics.at("peak_abs_input"), run.metrics.peak_abs_input, 1e-9, "|u|");
}

TEST(OwnPlantCaseTest, BoundaryAgreesWithTheCompiledPlantAndTheEigenvalues) {
  const nlohmann::json summary = RunProgram("boundary", "--quick");
  // Equilibrium in closed form: x2* = r = 1, x1* = (c2 / c1)^2 r = 0.64, u1* = c2 sqrt(r).
  const nlohmann::json& equilibrium = summary.at("equilibrium");
  ExpectClose(equilibrium.at("x").at(0), 0.64, 1e-12, "x1*");
  ExpectClose(equilibrium.at("x").at(1), 1.0, 1e-12, "x2*");
  ExpectClose(equilibrium.at("u").at(0), 0.4, 1e-12, "u1*");

  const ClosedLoopCase c = CompiledCase();
  CaseBoundarySpec spec;
  spec.plant = c.plant;
  spec.target = Vector::Constant(1, 1.0);
  spec.equilibrium = Equilibrium{(Vector(2) << 0.64, 1.0).finished(), Vector::Constant(1, 0.4)};
  spec.alpha = 1.0;
  spec.loops = {{"continuous", 0.0}, {"euler", 0.01}};
  spec.lookahead = {c.predictor.lookahead, c.predictor.derivative_method};
  spec.T_range = {0.05, 10.0, 60, true};  // boundary --quick: 60 points
  const std::vector<CaseBoundaryRow> rows = FindCaseBoundaries(spec);
  ClosedLoopStabilityAnalyzer analyzer(*spec.plant, *spec.equilibrium, spec.lookahead);
  int rows_checked = 0;
  for (const nlohmann::json& row : summary.at("boundaries")) {
    if (!row.contains("T_star")) continue;  // the alpha rows
    const std::size_t index = row.at("loop_integrator") == "continuous" ? 0 : 1;
    const std::vector<Crossing>& expected = rows[index].crossings;
    ASSERT_EQ(row.at("T_star").size(), expected.size()) << row.dump();
    ASSERT_FALSE(expected.empty()) << "no T* in [0.05, 10]";
    for (std::size_t i = 0; i < expected.size(); ++i) {
      const double T_star = row.at("T_star").at(i).get<double>();
      ExpectClose(row.at("T_star").at(i), expected[i].location, 1e-9, "T*");
      EXPECT_EQ(row.at("simulation_checks").at(i).at("confirmed"), true) << row.dump();
      if (index == 0) {  // max Re lambda(J) changes sign across a continuous T*
        EXPECT_LT(analyzer.SpectralAbscissa(T_star * 0.999, 1.0) *
                      analyzer.SpectralAbscissa(T_star * 1.001, 1.0),
                  0.0);
      }
    }
    ++rows_checked;
  }
  EXPECT_EQ(rows_checked, 2);
}

TEST(OwnPlantCaseTest, CompareAgreesWithTheCompiledPlant) {
  const nlohmann::json summary = RunProgram("compare", "--quick");
  const ClosedLoopCase c = CompiledCase();
  const Prediction reference = PredictOnce(*c.plant, 0.0, c.x0, c.u0, c.predictor.horizon,
                                           ToleranceSetting("cvodes-bdf", 1e-12, 1e-14).config);
  // compare's reference is reference-mp (the expression plant has an extended-precision
  // model), recorded as such; CVODES at rtol 1e-12 on the compiled plant agrees with it to
  // about that tolerance: 1e-9 leaves a factor 1000.
  EXPECT_NE(summary.at("reference").at("description").get<std::string>().find("reference-mp"),
            std::string::npos);
  ExpectClose(summary.at("reference").at("g").at(0), reference.g(0), 1e-9, "g");
  ExpectClose(summary.at("reference").at("dg_du").at(0).at(0), reference.dg_du(0, 0), 1e-9,
              "dg/du");
  for (const nlohmann::json& row : summary.at("orders")) {
    if (row.at("quantity") != "g" || row.at("order").is_null()) continue;
    const double expected = row.at("expected_order").get<double>();
    EXPECT_NEAR(row.at("order").get<double>(), expected, 0.3) << row.dump();
  }
  // The closed-loop effect: each lookahead integrator's E against the compiled plant's run.
  ASSERT_GE(summary.at("cases").size(), 4u);
  for (const nlohmann::json& json : summary.at("cases")) {
    ClosedLoopCase compiled = c;
    const nlohmann::json& lookahead = json.at("params").at("lookahead");
    compiled.predictor.lookahead.name = lookahead.at("name").get<std::string>();
    compiled.predictor.lookahead.step_size.reset();
    compiled.predictor.lookahead.step_count.reset();
    if (lookahead.contains("step_count") && !lookahead.at("step_count").is_null()) {
      compiled.predictor.lookahead.step_count = lookahead.at("step_count").get<int>();
    }
    if (lookahead.contains("rtol")) {
      compiled.predictor.lookahead.rtol = lookahead.at("rtol").get<double>();
      compiled.predictor.lookahead.atol = lookahead.at("atol").get<double>();
    }
    // An adaptive lookahead's step sequence may differ by rounding between the two plants:
    // its closed loops then differ at the level of its tolerance (1e-8), not of rounding.
    const double tolerance =
        IsFixedStepIntegratorName(compiled.predictor.lookahead.name) ? kLoopTolerance : 1e-6;
    ExpectClose(json.at("metrics").at("error_integral"),
                RunClosedLoopCase(compiled).metrics.error_integral, tolerance,
                json.at("label").get<std::string>());
  }
}

}  // namespace
}  // namespace lookahead
