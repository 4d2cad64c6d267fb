// Integrator convergence table (the main job until the paper's studies exist).
//
// Question: how fast do g(u) and dg/du of each lookahead integrator converge to the exact LTI
// closed form? Problem: the position example with drag (paper Eq. 26, a = -1, ramp r = 2),
// horizon T = 1, x0 = (0.3, -0.7), u = 1.5; reference from the block matrix exponential.
// Run:    convergence_table [--a A] [--T T] [--out DIR] [--quick]
// Writes: a table on stdout (fixed-step schemes by step count with the observed order,
//         adaptive schemes by tolerance) and DIR/summary.json with every row; --quick stops
//         at 640 steps and tolerance 1e-7. Of the other shared flags none applies (refused).
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/study_options.h"
#include "lookahead/core/validation.h"
#include "lookahead/io/json_summary.h"

#include "lookahead/analysis/lti_closed_form.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/integrators/integrator_registry.h"
#include "lookahead/systems/lti_plant.h"

namespace {

using lookahead::IntegratorConfig;
using lookahead::Matrix;
using lookahead::Vector;

struct Row {
  double error_g;
  double error_dgdu;
  long long rhs_evaluations;
};

Row Evaluate(const IntegratorConfig& config, const lookahead::LtiPlant& plant, const Vector& x0,
             const Vector& u, double T, const lookahead::LtiPrediction& exact) {
  auto integrator = lookahead::MakeIntegrator(config);
  Vector x = x0;
  Matrix dx_dx0(x0.size(), x0.size()), dx_du(x0.size(), u.size());
  integrator->AdvanceWithSensitivities(plant, 0.0, T, u, x, dx_dx0, dx_du);
  const double g = (plant.C() * x)(0);
  const double dgdu = (plant.C() * dx_du)(0, 0);
  return {std::abs(g - exact.g(0)) / std::max(1.0, std::abs(exact.g(0))),
          std::abs(dgdu - exact.dg_du(0, 0)) / std::max(1.0, std::abs(exact.dg_du(0, 0))),
          static_cast<long long>(integrator->statistics().rhs_evaluations)};
}

// "n/a" where an error has reached zero (round-off): the ratio has no order.
std::string Order(double previous, double current) {
  if (!(previous > 0.0) || !(current > 0.0)) return "n/a";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f", std::log2(previous / current));
  return buffer;
}

nlohmann::json RowJson(const IntegratorConfig& config, const Row& row) {
  nlohmann::json json = {{"integrator", config.name},
                         {"error_g", row.error_g},
                         {"error_dgdu", row.error_dgdu},
                         {"rhs_evaluations", row.rhs_evaluations}};
  if (config.step_count) json["steps"] = *config.step_count;
  else json["tolerance"] = config.rtol;
  return json;
}

double g_a = -1.0;  // --a

int Run(const lookahead::StudyOptions& options) {
  const double a = g_a;
  const double T = options.Number("T").value_or(1.0);
  const int max_steps = options.quick ? 640 : 5120;
  const double min_tolerance = options.quick ? 1e-7 : 1e-12;
  const lookahead::LtiPlant plant = lookahead::MakePositionWithDrag(a, 2.0);
  Vector x0(2);
  x0 << 0.3, -0.7;
  const Vector u = Vector::Constant(1, 1.5);
  const lookahead::LtiPrediction exact = lookahead::PredictLti(plant, x0, u, T);
  nlohmann::json rows = nlohmann::json::array();

  std::printf("Position example a = %g, r = 2, T = %g: g = %.15g, dg/du = %.15g (closed form)\n\n",
              a, T, exact.g(0), exact.dg_du(0, 0));
  std::printf("%-21s %10s %12s %12s %8s %8s %10s\n", "integrator", "steps", "error_g",
              "error_dgdu", "order_g", "order_dg", "rhs_evals");
  for (const lookahead::IntegratorEntry& entry : lookahead::IntegratorRegistry()) {
    if (!entry.fixed_step) continue;  // every fixed-step scheme of the registry
    const std::string& name = entry.name;
    Row previous{};
    for (int steps = 10; steps <= max_steps; steps *= 2) {
      IntegratorConfig config;
      config.name = name;
      config.step_count = steps;
      const Row row = Evaluate(config, plant, x0, u, T, exact);
      const bool first = steps == 10;
      std::printf("%-21s %10d %12.3e %12.3e %8s %8s %10lld\n", name.c_str(), steps, row.error_g,
                  row.error_dgdu, first ? "" : Order(previous.error_g, row.error_g).c_str(),
                  first ? "" : Order(previous.error_dgdu, row.error_dgdu).c_str(),
                  row.rhs_evaluations);
      rows.push_back(RowJson(config, row));
      previous = row;
    }
  }
  std::printf("\n%-21s %10s %12s %12s %10s\n", "integrator", "rtol=atol", "error_g",
              "error_dgdu", "rhs_evals");
  for (const std::string name : {"cvodes-bdf", "cvodes-adams", "odeint-dopri5", "odeint-rk78",
                                 "odeint-bulirsch-stoer", "reference-mp"}) {
    for (double tolerance = 1e-3; tolerance >= min_tolerance; tolerance /= 100.0) {
      IntegratorConfig config;
      config.name = name;
      config.rtol = tolerance;
      config.atol = tolerance;
      const Row row = Evaluate(config, plant, x0, u, T, exact);
      std::printf("%-21s %10.0e %12.3e %12.3e %10lld\n", name.c_str(), tolerance, row.error_g,
                  row.error_dgdu, row.rhs_evaluations);
      rows.push_back(RowJson(config, row));
    }
  }
  std::printf("\nOrders are log2 of the error ratio between successive step halvings; n/a "
              "where the error reached zero (round-off).\n");
  lookahead::JsonSummary summary(options.study, options.command_line);
  summary.root()["options"] = options.ToJson();
  summary.root()["a"] = a;
  summary.root()["closed_form"] = {{"g", exact.g(0)}, {"dg_du", exact.dg_du(0, 0)}};
  summary.root()["rows"] = rows;
  summary.Write(options.out / "summary.json");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  lookahead::StudyDescription description;
  description.name = "convergence_table";
  description.summary =
      "Convergence of g(u) and dg/du for every lookahead integrator against the LTI closed form "
      "(position example, paper Eq. 26); --T sets the horizon (default 1).";
  description.add_flags = [](CLI::App& app) {
    app.add_option("--a", g_a, "drag coefficient a of the plant (finite, a != 0)")
        ->capture_default_str();
  };
  description.validate = [](const lookahead::StudyOptions&) {
    if (!std::isfinite(g_a) || g_a == 0.0) {
      lookahead::ThrowInvalidArgument("command line", "--a", lookahead::FormatNumber(g_a),
                                      "finite and != 0");
    }
  };
  // Of the settings flags only --T: every integrator runs at every setting.
  const char* const kWhy = "convergence_table takes of the shared flags only --T, --out and "
                           "--quick (it runs every integrator at every setting)";
  description.setting_groups = {lookahead::SettingGroup::kPrediction};
  description.settings_refused_why = kWhy;
  description.refused = {{"--preview", kWhy}, {"--sensitivity", kWhy}};
  return lookahead::RunStudy(argc, argv, description, Run);
}
