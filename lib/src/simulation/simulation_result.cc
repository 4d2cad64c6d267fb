#include "lookahead/simulation/simulation_result.h"

#include "lookahead/core/errors.h"
#include "lookahead/core/interruption.h"

namespace lookahead {

std::string RunStatusName(RunStatus status) {
  switch (status) {
    case RunStatus::kCompleted: return "completed";
    case RunStatus::kDiverged: return "diverged";
    case RunStatus::kSolverFailure: return "solver_failure";
    case RunStatus::kSingularJacobian: return "singular_jacobian";
    case RunStatus::kInterrupted: return "interrupted";
  }
  return "unknown";
}

RunStatus RunStatusOfError(const std::exception& error) {
  if (dynamic_cast<const SingularJacobianError*>(&error)) return RunStatus::kSingularJacobian;
  if (const auto* solver = dynamic_cast<const SolverError*>(&error)) {
    // A state that left the floating-point range is the loop's divergence, not the solver's.
    return solver->flag_name() == "NON_FINITE_STATE" ? RunStatus::kDiverged
                                                     : RunStatus::kSolverFailure;
  }
  if (dynamic_cast<const InterruptedError*>(&error)) return RunStatus::kInterrupted;
  return RunStatus::kDiverged;
}

}  // namespace lookahead
