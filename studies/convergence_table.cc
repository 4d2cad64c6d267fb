// Integrator convergence table (the main job until the paper's studies exist).
//
// Question: how fast do g(u) and dg/du of each lookahead integrator converge to the exact LTI
// closed form? Problem: the position example with drag (paper Eq. 26, a = -1, ramp r = 2),
// horizon T = 1, x0 = (0.3, -0.7), u = 1.5; reference from the block matrix exponential.
// Run:    convergence_table [--a A] [--T T]
// Writes: a table on stdout (fixed-step schemes by step count with the observed order,
//         adaptive schemes by tolerance).
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "lookahead/analysis/lti_closed_form.h"
#include "lookahead/integrators/integrator_config.h"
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Convergence of g(u) and dg/du for every lookahead integrator against the LTI "
               "closed form (position example, paper Eq. 26)."};
  double a = -1.0;
  double T = 1.0;
  app.add_option("--a", a, "drag coefficient a of the plant (a != 0)")->capture_default_str();
  app.add_option("--T", T, "lookahead horizon T in seconds (> 0)")->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::ParseError& error) {
    std::cerr << "convergence_table: " << error.what() << "\n";
    return 2;
  }
  try {
    if (!(T > 0.0) || !std::isfinite(T)) {
      std::cerr << "convergence_table: --T = " << T << "; must be finite and > 0\n";
      return 2;
    }
    const lookahead::LtiPlant plant = lookahead::MakePositionWithDrag(a, 2.0);
    Vector x0(2);
    x0 << 0.3, -0.7;
    const Vector u = Vector::Constant(1, 1.5);
    const lookahead::LtiPrediction exact = lookahead::PredictLti(plant, x0, u, T);

    std::printf("Position example a = %g, r = 2, T = %g: g = %.15g, dg/du = %.15g (closed form)\n\n",
                a, T, exact.g(0), exact.dg_du(0, 0));
    std::printf("%-14s %10s %12s %12s %8s %8s %10s\n", "integrator", "steps", "error_g",
                "error_dgdu", "order_g", "order_dg", "rhs_evals");
    for (const std::string name : {"euler", "rk4", "odeint-rk4"}) {
      Row previous{};
      for (int steps = 10; steps <= 5120; steps *= 2) {
        IntegratorConfig config;
        config.name = name;
        config.step_count = steps;
        const Row row = Evaluate(config, plant, x0, u, T, exact);
        if (steps == 10) {
          std::printf("%-14s %10d %12.3e %12.3e %8s %8s %10lld\n", name.c_str(), steps,
                      row.error_g, row.error_dgdu, "", "", row.rhs_evaluations);
        } else {
          std::printf("%-14s %10d %12.3e %12.3e %8.3f %8.3f %10lld\n", name.c_str(), steps,
                      row.error_g, row.error_dgdu, std::log2(previous.error_g / row.error_g),
                      std::log2(previous.error_dgdu / row.error_dgdu), row.rhs_evaluations);
        }
        previous = row;
      }
    }
    std::printf("\n%-14s %10s %12s %12s %10s\n", "integrator", "rtol=atol", "error_g",
                "error_dgdu", "rhs_evals");
    for (const std::string name : {"cvodes-bdf", "cvodes-adams", "odeint-dopri5"}) {
      for (double tolerance = 1e-3; tolerance >= 1e-12; tolerance /= 100.0) {
        IntegratorConfig config;
        config.name = name;
        config.rtol = tolerance;
        config.atol = tolerance;
        const Row row = Evaluate(config, plant, x0, u, T, exact);
        std::printf("%-14s %10.0e %12.3e %12.3e %10lld\n", name.c_str(), tolerance, row.error_g,
                    row.error_dgdu, row.rhs_evaluations);
      }
    }
    std::printf("\nOrders are log2 of the error ratio between successive step halvings; rows "
                "where the error reaches round-off (~1e-15) no longer show the order.\n");
  } catch (const std::invalid_argument& error) {
    std::cerr << "convergence_table: " << error.what() << "\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "convergence_table: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
