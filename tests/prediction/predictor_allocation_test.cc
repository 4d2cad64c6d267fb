// The integrator derivative method allocates nothing per call beyond what the lookahead
// integrator's own AdvanceWithSensitivities allocates (its argument validation builds a context
// string per call, outside this module): all the predictor's scratch is sized in its
// constructor. Global operator new is replaced in this executable to count.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "lookahead/control/constant_reference.h"
#include "lookahead/control/newton_flow_controller.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/prediction/predictor.h"
#include "lookahead/simulation/closed_loop_system.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"

namespace {
std::atomic<long> allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  ++allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace lookahead {
namespace {

// Allocations of one bare AdvanceWithSensitivities of the integrator on the plant (after a
// first call that sizes the integrator's scratch).
long BaselineAllocations(const Plant& plant, const IntegratorConfig& config) {
  auto integrator = MakeIntegrator(config);
  Vector x = Vector::Constant(plant.state_dimension(), 0.1);
  const Vector u = Vector::Constant(plant.input_dimension(), 0.2);
  Matrix dx_dx0(plant.state_dimension(), plant.state_dimension());
  Matrix dx_du(plant.state_dimension(), plant.input_dimension());
  integrator->AdvanceWithSensitivities(plant, 0.0, 0.8, u, x, dx_dx0, dx_du);
  const long before = allocations.load();
  integrator->AdvanceWithSensitivities(plant, 0.0, 0.8, u, x, dx_dx0, dx_du);
  return allocations.load() - before;
}

PredictorConfig Config(const std::string& integrator) {
  PredictorConfig config;
  config.horizon = 0.8;
  config.lookahead.name = integrator;
  config.lookahead.step_count = 40;
  return config;
}

TEST(PredictorAllocationTest, IntegratorMethodDoesNotAllocatePerCall) {
  const InvertedPendulumPlant pendulum;
  const LtiPlant lti = MakeRandomStableLti(4, 2, 9u);
  for (const char* integrator : {"euler", "rk4"}) {
    Predictor pendulum_predictor(pendulum, Config(integrator));
    Predictor lti_predictor(lti, Config(integrator));
    const Vector x2 = Vector::Constant(2, 0.1), u1 = Vector::Constant(1, 0.2);
    const Vector x4 = Vector::Constant(4, 0.1), u2 = Vector::Constant(2, 0.2);
    // First calls may size the integrators' own scratch (sized on first use).
    pendulum_predictor.Predict(0.0, x2, u1);
    lti_predictor.Predict(0.0, x4, u2);
    const long baseline = BaselineAllocations(pendulum, Config(integrator).lookahead) +
                          BaselineAllocations(lti, Config(integrator).lookahead);
    const long before = allocations.load();
    for (int i = 0; i < 10; ++i) {
      pendulum_predictor.Predict(0.1 * i, x2, u1);
      lti_predictor.Predict(0.1 * i, x4, u2);
    }
    EXPECT_EQ(allocations.load() - before, 10 * baseline) << integrator;
  }
}

TEST(PredictorAllocationTest, ClosedLoopDynamicsDoesNotAllocatePerCall) {
  const InvertedPendulumPlant plant;
  Predictor predictor(plant, Config("rk4"));
  const ConstantReference reference(Vector::Constant(1, 0.5));
  NewtonFlowController controller(predictor, reference);
  const ClosedLoopSystem system(controller);
  const Vector z = (Vector(3) << 0.1, 0.0, 0.2).finished();
  const Vector none(0);
  Vector zdot(3);
  system.Dynamics(0.0, z, none, zdot);
  const long baseline = BaselineAllocations(plant, Config("rk4").lookahead);
  const long before = allocations.load();
  for (int i = 0; i < 10; ++i) system.Dynamics(0.01 * i, z, none, zdot);
  // One lookahead per evaluation; the plant, the reference, the LU solve add nothing.
  EXPECT_EQ(allocations.load() - before, 10 * baseline);
}

// k = 2: the partial-pivot LU, its condition estimate and the solve reuse preallocated storage.
TEST(PredictorAllocationTest, ClosedLoopDynamicsWithTwoInputsDoesNotAllocatePerCall) {
  const LtiPlant plant = MakeRandomStableLti(4, 2, 9u);
  Predictor predictor(plant, Config("rk4"));
  const ConstantReference reference(Vector::Constant(2, 0.5));
  NewtonFlowController controller(predictor, reference);
  const ClosedLoopSystem system(controller);
  const Vector z = Vector::Constant(6, 0.1);
  const Vector none(0);
  Vector zdot(6);
  system.Dynamics(0.0, z, none, zdot);
  const long baseline = BaselineAllocations(plant, Config("rk4").lookahead);
  const long before = allocations.load();
  for (int i = 0; i < 10; ++i) system.Dynamics(0.01 * i, z, none, zdot);
  EXPECT_EQ(allocations.load() - before, 10 * baseline);
}

}  // namespace
}  // namespace lookahead
