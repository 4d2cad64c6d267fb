#include "tools/common/pendulum_sine_benchmark_case.h"

#include <cmath>

#include "lookahead/control/gain_schedule.h"
#include "lookahead/control/newton_flow_controller.h"
#include "lookahead/control/sinusoid_reference.h"
#include "lookahead/core/validation.h"
#include "lookahead/prediction/predictor.h"
#include "lookahead/simulation/closed_loop_simulator.h"
#include "lookahead/simulation/simulation_config.h"
#include "lookahead/systems/inverted_pendulum_plant.h"

namespace lookahead {
namespace {

// One lookahead over [t, t + T] from (x1, x2) with u held: returns g = xi1(t + T) in g and the
// exact derivative of the discrete map, dg/du = s1, where s = dxi/du follows s' = J s + B,
// J = [[0, 1], [a cos xi1, -b]], B = [0; 1], stepped by the same scheme as xi.
template <bool kRk4>
inline void FusedLookahead(double a, double b, double h, int steps, double x1, double x2,
                           double u, double& g, double& dg_du) {
  double p1 = x1, p2 = x2, s1 = 0.0, s2 = 0.0;
  if constexpr (!kRk4) {
    for (int j = 0; j < steps; ++j) {
      const double sine = std::sin(p1);
      const double cosine = std::cos(p1);
      const double f1 = p2;
      const double f2 = a * sine - b * p2 + u;
      const double d1 = s2;
      const double d2 = a * cosine * s1 - b * s2 + 1.0;
      p1 += h * f1;
      p2 += h * f2;
      s1 += h * d1;
      s2 += h * d2;
    }
  } else {
    const double half = 0.5 * h;
    const double sixth = h / 6.0;
    for (int j = 0; j < steps; ++j) {
      // Stage: k = f(q), K = J(q) w + B at the stage state q and stage sensitivity w.
      double sine = std::sin(p1), cosine = std::cos(p1);
      const double k11 = p2, k12 = a * sine - b * p2 + u;
      const double K11 = s2, K12 = a * cosine * s1 - b * s2 + 1.0;
      double q1 = p1 + half * k11, q2 = p2 + half * k12;
      double w1 = s1 + half * K11, w2 = s2 + half * K12;
      sine = std::sin(q1);
      cosine = std::cos(q1);
      const double k21 = q2, k22 = a * sine - b * q2 + u;
      const double K21 = w2, K22 = a * cosine * w1 - b * w2 + 1.0;
      q1 = p1 + half * k21;
      q2 = p2 + half * k22;
      w1 = s1 + half * K21;
      w2 = s2 + half * K22;
      sine = std::sin(q1);
      cosine = std::cos(q1);
      const double k31 = q2, k32 = a * sine - b * q2 + u;
      const double K31 = w2, K32 = a * cosine * w1 - b * w2 + 1.0;
      q1 = p1 + h * k31;
      q2 = p2 + h * k32;
      w1 = s1 + h * K31;
      w2 = s2 + h * K32;
      sine = std::sin(q1);
      cosine = std::cos(q1);
      const double k41 = q2, k42 = a * sine - b * q2 + u;
      const double K41 = w2, K42 = a * cosine * w1 - b * w2 + 1.0;
      p1 += sixth * (k11 + 2.0 * k21 + 2.0 * k31 + k41);
      p2 += sixth * (k12 + 2.0 * k22 + 2.0 * k32 + k42);
      s1 += sixth * (K11 + 2.0 * K21 + 2.0 * K31 + K41);
      s2 += sixth * (K12 + 2.0 * K22 + 2.0 * K32 + K42);
    }
  }
  g = p1;
  dg_du = s1;
}

template <bool kRk4, bool kRecord>
std::array<double, 3> Fused(const PendulumSineBenchmarkCase& c, std::vector<double>* trajectory) {
  const double a = c.a, b = c.b, T = c.T, alpha = c.alpha, dt = c.dt;
  const int loop_steps = c.LoopSteps();
  const int lookahead_steps = c.lookahead_steps;
  const double h = T / lookahead_steps;
  double x1 = 0.0, x2 = 0.0, u = 0.0;
  if constexpr (kRecord) trajectory->assign(3 * static_cast<std::size_t>(loop_steps + 1), 0.0);
  for (int i = 0; i < loop_steps; ++i) {
    const double t = i * dt;
    double g = 0.0, dg_du = 0.0;
    FusedLookahead<kRk4>(a, b, h, lookahead_steps, x1, x2, u, g, dg_du);
    // u' = alpha (r(t + T) - g) / (dg/du), the Newton flow of Eq. 15.
    const double r = c.r_offset + std::sin(c.omega * (t + T)) * c.r_amplitude;
    const double u_rate = (r - g) / dg_du * alpha;
    const double f1 = x2;
    const double f2 = a * std::sin(x1) - b * x2 + u;
    x1 += dt * f1;
    x2 += dt * f2;
    u += dt * u_rate;
    if constexpr (kRecord) {
      const auto row = 3 * static_cast<std::size_t>(i + 1);
      (*trajectory)[row] = x1;
      (*trajectory)[row + 1] = x2;
      (*trajectory)[row + 2] = u;
    }
  }
  return {x1, x2, u};
}

}  // namespace

int PendulumSineBenchmarkCase::LoopSteps() const {
  return static_cast<int>(std::lround(t_final / dt));
}

std::array<double, 3> RunFusedPendulumSine(const PendulumSineBenchmarkCase& c,
                                           std::vector<double>* trajectory) {
  if (c.lookahead != "euler" && c.lookahead != "rk4") {
    ThrowInvalidArgument("PendulumSineBenchmarkCase", "lookahead", c.lookahead, "euler or rk4");
  }
  const bool rk4 = c.lookahead == "rk4";
  if (trajectory != nullptr) {
    return rk4 ? Fused<true, true>(c, trajectory) : Fused<false, true>(c, trajectory);
  }
  return rk4 ? Fused<true, false>(c, nullptr) : Fused<false, false>(c, nullptr);
}

SimulationResult RunToolkitPendulumSine(const PendulumSineBenchmarkCase& c, double output_step) {
  const InvertedPendulumPlant plant(c.a, c.b);
  const SinusoidReference reference(Vector::Constant(1, c.r_offset),
                                    Vector::Constant(1, c.r_amplitude), c.omega);
  PredictorConfig predictor_config;
  predictor_config.horizon = c.T;
  predictor_config.lookahead.name = c.lookahead;
  predictor_config.lookahead.step_count = c.lookahead_steps;
  predictor_config.derivative_method = "integrator";
  Predictor predictor(plant, predictor_config);
  ControllerConfig controller_config;
  controller_config.gain = GainSchedule(c.alpha);
  NewtonFlowController controller(predictor, reference, controller_config);
  SimulationConfig simulation;
  simulation.t_final = c.t_final;
  simulation.output_step = output_step;
  simulation.loop = PaperLoopIntegratorConfig();
  simulation.loop.step_size = c.dt;
  return Simulate(plant, controller, reference, Vector::Zero(2), Vector::Zero(1), simulation);
}

}  // namespace lookahead
