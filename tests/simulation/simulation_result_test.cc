// A run's end as a value (RunStatus): the names, the status of each error a run can stop on,
// and that a failed CVODES solve and an unstable loop end with different statuses, in the
// simulation result and in the case's JSON, on a plant the toolkit does not ship.

#include "lookahead/simulation/simulation_result.h"

#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>

#include "lookahead/control/constant_reference.h"
#include "lookahead/core/errors.h"
#include "lookahead/core/interruption.h"
#include "lookahead/simulation/closed_loop_case.h"
#include "test_utilities/duffing_plant.h"
#include "test_utilities/vector_literal.h"

namespace lookahead {
namespace {

TEST(RunStatusTest, NamesAndTheStatusOfEachError) {
  EXPECT_EQ(RunStatusName(RunStatus::kCompleted), "completed");
  EXPECT_EQ(RunStatusName(RunStatus::kDiverged), "diverged");
  EXPECT_EQ(RunStatusName(RunStatus::kSolverFailure), "solver_failure");
  EXPECT_EQ(RunStatusName(RunStatus::kSingularJacobian), "singular_jacobian");
  EXPECT_EQ(RunStatusName(RunStatus::kInterrupted), "interrupted");
  EXPECT_EQ(RunStatusOfError(SolverError("cvodes-bdf", "CV_TOO_MUCH_WORK", -1, 0.5, 1e-3, "x")),
            RunStatus::kSolverFailure);
  EXPECT_EQ(RunStatusOfError(SolverError("euler", "NON_FINITE_STATE", 0, 0.5, 1e-3, "x")),
            RunStatus::kDiverged);  // the state left the floating-point range: divergence
  EXPECT_EQ(RunStatusOfError(SingularJacobianError(0.5, 1e-18, 1e-14)),
            RunStatus::kSingularJacobian);
  EXPECT_EQ(RunStatusOfError(InterruptedError("stop")), RunStatus::kInterrupted);
  EXPECT_EQ(RunStatusOfError(std::runtime_error("other")), RunStatus::kDiverged);
}

ClosedLoopCase DuffingStatusCase() {
  ClosedLoopCase c;
  c.label = "duffing";
  c.plant = std::make_shared<test::DuffingPlant>();
  c.reference = std::make_shared<ConstantReference>(test::V({0.3}));
  c.predictor.horizon = 0.5;
  c.simulation.t_final = 2.0;
  c.error_window = {0.0, 2.0};
  return c;
}

TEST(RunStatusTest, ACompletedRunSaysSo) {
  const ClosedLoopCaseRun run = RunClosedLoopCase(DuffingStatusCase());
  EXPECT_FALSE(run.result.diverged);
  EXPECT_EQ(run.result.status, RunStatus::kCompleted);
  EXPECT_EQ(ClosedLoopCaseToJson(run)["metrics"]["status"], "completed");
}

// An unstable loop (forward Euler at alpha dt = 100: u multiplied by about -99 per step) and a
// CVODES loop that may take one internal step per call (CV_TOO_MUCH_WORK) both stop early;
// their statuses tell them apart without reading the reason's text.
TEST(RunStatusTest, AnUnstableLoopAndASolverFailureEndDifferently) {
  ClosedLoopCase unstable = DuffingStatusCase();
  unstable.controller.gain = GainSchedule(1e4);
  const ClosedLoopCaseRun diverged = RunClosedLoopCase(unstable);
  EXPECT_TRUE(diverged.result.diverged);
  EXPECT_EQ(diverged.result.status, RunStatus::kDiverged);
  EXPECT_EQ(ClosedLoopCaseToJson(diverged)["metrics"]["status"], "diverged");

  ClosedLoopCase failing = DuffingStatusCase();
  failing.simulation.loop.name = "cvodes-bdf";
  failing.simulation.loop.step_size.reset();
  failing.simulation.loop.max_steps = 1;
  const ClosedLoopCaseRun failed = RunClosedLoopCase(failing);
  EXPECT_TRUE(failed.result.diverged);
  EXPECT_EQ(failed.result.status, RunStatus::kSolverFailure) << failed.result.divergence_reason;
  EXPECT_NE(failed.result.divergence_reason.find("CV_TOO_MUCH_WORK"), std::string::npos)
      << failed.result.divergence_reason;
  EXPECT_EQ(ClosedLoopCaseToJson(failed)["metrics"]["status"], "solver_failure");
}

}  // namespace
}  // namespace lookahead
