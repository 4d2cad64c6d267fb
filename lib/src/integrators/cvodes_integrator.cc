#include "lookahead/integrators/cvodes_integrator.h"

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cstdint>
#include <cstdlib>
#include <exception>
#include <string>
#include <type_traits>
#include <utility>

#include "lookahead/core/errors.h"
#include "lookahead/core/validation.h"
#include "sundials_compat.h"

namespace lookahead {
namespace {

using sundials_compat::Real;
using VectorMap = Eigen::Map<Vector>;
using ConstVectorMap = Eigen::Map<const Vector>;
using MatrixMap = Eigen::Map<Matrix>;

constexpr const char* kOptionsContext = "CvodesIntegrator::Options";
// Sensitivities are corrected after the state has converged at each step (staggered corrector),
// so the state's error test and Newton iteration are those of the plain solve.
constexpr int kSensitivityMethod = CV_STAGGERED;
// Plain fixed-point iteration for Adams (no Anderson acceleration).
constexpr int kFixedPointAcceleration = 0;
// Callback return value that makes CVODES stop at once (a positive value would retry).
constexpr int kUnrecoverable = -1;

std::string TakeFlagName(char* name) {
  // CVodeGet*ReturnFlagName allocate the name with malloc; the caller frees it.
  std::string result = name != nullptr ? name : "UNKNOWN_FLAG";
  std::free(name);
  return result;
}
std::string CvodeFlagName(int flag) { return TakeFlagName(CVodeGetReturnFlagName(flag)); }
std::string LinearSolverFlagName(int flag) {
  return TakeFlagName(CVodeGetLinReturnFlagName(flag));
}

// Owning handles: each frees its SUNDIALS object, so members die in reverse declaration order
// and a constructor that throws half-way still frees what it made.
struct ContextDeleter {
  void operator()(SUNContext context) const noexcept { SUNContext_Free(&context); }
};
struct VectorDeleter {
  void operator()(N_Vector vector) const noexcept { N_VDestroy(vector); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix matrix) const noexcept { SUNMatDestroy(matrix); }
};
struct LinearSolverDeleter {
  void operator()(SUNLinearSolver solver) const noexcept { SUNLinSolFree(solver); }
};
struct NonlinearSolverDeleter {
  void operator()(SUNNonlinearSolver solver) const noexcept { SUNNonlinSolFree(solver); }
};
struct CvodeMemoryDeleter {
  void operator()(void* memory) const noexcept { CVodeFree(&memory); }
};
template <class Handle, class Deleter>
using Owned = std::unique_ptr<std::remove_pointer_t<Handle>, Deleter>;

// An array of count serial vectors cloned from a template (N_VCloneVectorArray).
class VectorArray {
 public:
  VectorArray() = default;
  ~VectorArray() { Reset(); }
  VectorArray(const VectorArray&) = delete;
  VectorArray& operator=(const VectorArray&) = delete;
  // Frees the current array, then clones count vectors from prototype (none when null).
  void Reset(int count = 0, N_Vector prototype = nullptr) {
    if (vectors_ != nullptr) N_VDestroyVectorArray(vectors_, count_);
    vectors_ = nullptr;
    count_ = 0;
    if (prototype == nullptr) return;
    vectors_ = N_VCloneVectorArray(count, prototype);
    if (vectors_ != nullptr) count_ = count;
  }
  N_Vector* get() const { return vectors_; }
  N_Vector operator[](int i) const { return vectors_[i]; }

 private:
  N_Vector* vectors_ = nullptr;
  int count_ = 0;
};

VectorMap Map(N_Vector vector, Eigen::Index size) {
  return VectorMap(N_VGetArrayPointer(vector), size);
}
ConstVectorMap ConstMap(N_Vector vector, Eigen::Index size) {
  return ConstVectorMap(N_VGetArrayPointer(vector), size);
}

// What the C callbacks see through CVODES's user data: the system, the held input, the
// Jacobians at the last point they were evaluated, and the first exception a callback caught.
struct CallbackData {
  const OdeSystem* system = nullptr;
  Eigen::Index state_dimension = 0;
  int first_input_sensitivity = 0;  // n with dx/dx0 carried, 0 for dx/du alone
  Vector u;     // k, the held input
  Matrix dfdx;  // n x n at (jacobian_time, jacobian_state)
  Matrix dfdu;  // n x k
  Vector jacobian_state;
  double jacobian_time = 0.0;
  bool jacobian_valid = false;
  std::int64_t jacobian_evaluations = 0;
  std::exception_ptr error;
};

// Once a callback has thrown, every later callback fails at once without calling the system.
// Needed because SUNDIALS 6.4's fixed-point solver (Adams) turns an unrecoverable failure of
// its system function into a recoverable convergence failure: CVODES would cut the step and
// creep towards the failing time until max_steps. Failing every retry ends the solve after at
// most a few convergence failures (CV_CONV_FAILURE), and the stored exception is rethrown.
bool Failed(const CallbackData& data) { return static_cast<bool>(data.error); }

// df/dx and df/du at (t, x), evaluated only when (t, x) differs from the last evaluation: the
// staggered corrector calls the sensitivity RHS several times at one converged state.
void EvaluateJacobians(CallbackData& data, double t, const ConstVectorMap& x) {
  if (data.jacobian_valid && t == data.jacobian_time && x == data.jacobian_state) return;
  data.jacobian_valid = false;  // stays false if the system throws
  data.system->DynamicsJacobians(t, x, data.u, data.dfdx, data.dfdu);
  ++data.jacobian_evaluations;
  data.jacobian_time = t;
  data.jacobian_state = x;
  data.jacobian_valid = true;
}

// x' = f(t, x, u).
int RightHandSide(Real t, N_Vector y, N_Vector ydot, void* user_data) noexcept {
  auto& data = *static_cast<CallbackData*>(user_data);
  if (Failed(data)) return kUnrecoverable;
  try {
    const ConstVectorMap x = ConstMap(y, data.state_dimension);
    VectorMap xdot = Map(ydot, data.state_dimension);
    data.system->Dynamics(t, x, data.u, xdot);
    return 0;
  } catch (...) {
    data.error = std::current_exception();
    return kUnrecoverable;
  }
}

// The Newton matrix's Jacobian, df/dx, into the dense (column-major) SUNMatrix.
int DenseJacobian(Real t, N_Vector y, N_Vector /*fy*/, SUNMatrix jacobian, void* user_data,
                  N_Vector /*tmp1*/, N_Vector /*tmp2*/, N_Vector /*tmp3*/) noexcept {
  auto& data = *static_cast<CallbackData*>(user_data);
  if (Failed(data)) return kUnrecoverable;
  try {
    EvaluateJacobians(data, t, ConstMap(y, data.state_dimension));
    MatrixMap(SUNDenseMatrix_Data(jacobian), data.state_dimension, data.state_dimension) =
        data.dfdx;
    return 0;
  } catch (...) {
    data.error = std::current_exception();
    return kUnrecoverable;
  }
}

// All sensitivities at once, with one Jacobian evaluation: s_i' = df/dx s_i for i < m (w.r.t.
// x0_i) and s_{m+j}' = df/dx s_{m+j} + df/du e_j (w.r.t. u_j), m = first_input_sensitivity.
int SensitivityRightHandSide(int sensitivity_count, Real t, N_Vector y, N_Vector /*ydot*/,
                             N_Vector* yS, N_Vector* ySdot, void* user_data, N_Vector /*tmp1*/,
                             N_Vector /*tmp2*/) noexcept {
  auto& data = *static_cast<CallbackData*>(user_data);
  if (Failed(data)) return kUnrecoverable;
  try {
    const Eigen::Index n = data.state_dimension;
    const int m = data.first_input_sensitivity;
    EvaluateJacobians(data, t, ConstMap(y, n));
    for (int i = 0; i < sensitivity_count; ++i) {
      VectorMap derivative = Map(ySdot[i], n);
      derivative.noalias() = data.dfdx * ConstMap(yS[i], n);
      if (i >= m) derivative += data.dfdu.col(i - m);
    }
    return 0;
  } catch (...) {
    data.error = std::current_exception();
    return kUnrecoverable;
  }
}

const CvodesIntegrator::Options& Validated(const CvodesIntegrator::Options& options) {
  if (options.method != CvodesIntegrator::Method::kBdf &&
      options.method != CvodesIntegrator::Method::kAdams) {
    ThrowInvalidArgument(kOptionsContext, "method",
                         std::to_string(static_cast<int>(options.method)), "kBdf or kAdams");
  }
  RequirePositive(kOptionsContext, "rtol", options.rtol);
  RequirePositive(kOptionsContext, "atol", options.atol);
  if (options.max_steps < 1) {
    ThrowInvalidArgument(kOptionsContext, "max_steps", std::to_string(options.max_steps), ">= 1");
  }
  if (options.max_error_test_failures < 1) {
    ThrowInvalidArgument(kOptionsContext, "max_error_test_failures",
                         std::to_string(options.max_error_test_failures), ">= 1");
  }
  if (options.max_convergence_failures < 1) {
    ThrowInvalidArgument(kOptionsContext, "max_convergence_failures",
                         std::to_string(options.max_convergence_failures), ">= 1");
  }
  RequireNonNegative(kOptionsContext, "initial_step", options.initial_step);
  return options;
}

const char* SchemeName(CvodesIntegrator::Method method) {
  return method == CvodesIntegrator::Method::kBdf ? "cvodes-bdf" : "cvodes-adams";
}

}  // namespace

// Which sensitivities a workspace carries: [dx/dx0 | dx/du] (n + k of them) or dx/du alone (k).
enum class SensitivitySet { kStateAndInput, kInputOnly };

// The solver for one (n, k) and sensitivity set: created once, re-initialised on every call.
struct CvodesIntegrator::Workspace {
  Workspace(const Options& options, std::string scheme_name, int n, int k, SensitivitySet set);

  // The workspace for system, (re)created when there is none or the dimensions changed.
  static Workspace& For(std::unique_ptr<Workspace>& workspace, const Options& options,
                        const std::string& scheme_name, const OdeSystem& system,
                        SensitivitySet set);

  // Re-initialises at (t0, x) with u held and the stop time t1; with_sensitivities starts the
  // sensitivities at [I | 0] (or 0 for dx/du alone), otherwise switches them off.
  void Prepare(const OdeSystem& system, double t0, double t1, const VectorConstRef& u,
               const VectorConstRef& x, bool with_sensitivities);
  // Integrates to t1, adds this call's counters to statistics, and rethrows a callback's
  // exception or throws SolverError on failure.
  void Solve(double t0, double t1, IntegratorStatistics& statistics);
  // Writes dx/du, and dx/dx0 when the workspace carries it and dx_dx0 is not null.
  void CopySensitivities(MatrixRef* dx_dx0, MatrixRef dx_du);

  // @throws SolverError naming call and flag when flag < 0.
  void Check(int flag, const char* call, double time) const;
  void CheckLinearSolver(int flag, const char* call) const;
  void CheckCreated(const void* handle, const char* call) const;

  Options options;
  std::string scheme;
  int state_dimension;
  int input_dimension;
  int first_input_sensitivity;  // n for kStateAndInput, 0 for kInputOnly
  int sensitivity_count;        // first_input_sensitivity + k
  std::string error_message;  // the last error CVODES reported, set by the error handler
  CallbackData callback_data;
  bool sensitivities_initialized = false;  // CVodeSensInit done
  bool sensitivities_active = false;       // not toggled off
  // SUNDIALS objects, in creation order; they are freed in reverse.
  Owned<SUNContext, ContextDeleter> context;
  Owned<N_Vector, VectorDeleter> state;
  VectorArray sensitivities;
  Owned<SUNMatrix, MatrixDeleter> jacobian_matrix;                 // BDF only
  Owned<SUNLinearSolver, LinearSolverDeleter> linear_solver;       // BDF only
  Owned<SUNNonlinearSolver, NonlinearSolverDeleter> nonlinear_solver;              // Adams only
  Owned<SUNNonlinearSolver, NonlinearSolverDeleter> sensitivity_nonlinear_solver;  // Adams only
  Owned<void*, CvodeMemoryDeleter> cvode_memory;
};

CvodesIntegrator::Workspace::Workspace(const Options& options_in, std::string scheme_name, int n,
                                       int k, SensitivitySet set)
    : options(options_in),
      scheme(std::move(scheme_name)),
      state_dimension(n),
      input_dimension(k),
      first_input_sensitivity(set == SensitivitySet::kStateAndInput ? n : 0),
      sensitivity_count(first_input_sensitivity + k) {
  callback_data.state_dimension = n;
  callback_data.first_input_sensitivity = first_input_sensitivity;
  callback_data.u.resize(k);
  callback_data.dfdx.resize(n, n);
  callback_data.dfdu.resize(n, k);
  callback_data.jacobian_state.resize(n);

  SUNContext raw_context = nullptr;
  const int context_flag = sundials_compat::CreateContext(&raw_context);
  if (context_flag != 0) {
    throw SolverError(scheme, "SUNContext_Create", context_flag, 0.0, 0.0,
                      "SUNContext_Create failed");
  }
  context.reset(raw_context);

  state.reset(N_VNew_Serial(n, context.get()));
  CheckCreated(state.get(), "N_VNew_Serial");
  N_VConst(0.0, state.get());
  sensitivities.Reset(sensitivity_count, state.get());
  CheckCreated(sensitivities.get(), "N_VCloneVectorArray");

  const bool bdf = options.method == Method::kBdf;
  if (bdf) {
    jacobian_matrix.reset(SUNDenseMatrix(n, n, context.get()));
    CheckCreated(jacobian_matrix.get(), "SUNDenseMatrix");
    linear_solver.reset(SUNLinSol_Dense(state.get(), jacobian_matrix.get(), context.get()));
    CheckCreated(linear_solver.get(), "SUNLinSol_Dense");
  } else {
    nonlinear_solver.reset(
        SUNNonlinSol_FixedPoint(state.get(), kFixedPointAcceleration, context.get()));
    CheckCreated(nonlinear_solver.get(), "SUNNonlinSol_FixedPoint");
    sensitivity_nonlinear_solver.reset(SUNNonlinSol_FixedPointSens(
        sensitivity_count, state.get(), kFixedPointAcceleration, context.get()));
    CheckCreated(sensitivity_nonlinear_solver.get(), "SUNNonlinSol_FixedPointSens");
  }

  cvode_memory.reset(CVodeCreate(bdf ? CV_BDF : CV_ADAMS, context.get()));
  CheckCreated(cvode_memory.get(), "CVodeCreate");
  void* memory = cvode_memory.get();
  Check(sundials_compat::InstallErrorHandler(memory, context.get(), &error_message),
        "CVodeSetErrHandlerFn", 0.0);
  // Initialised once at a placeholder point; every call re-initialises (CVodeReInit).
  Check(CVodeInit(memory, RightHandSide, 0.0, state.get()), "CVodeInit", 0.0);
  Check(CVodeSetUserData(memory, &callback_data), "CVodeSetUserData", 0.0);
  Check(CVodeSStolerances(memory, options.rtol, options.atol), "CVodeSStolerances", 0.0);
  Check(CVodeSetMaxNumSteps(memory, options.max_steps), "CVodeSetMaxNumSteps", 0.0);
  Check(CVodeSetMaxErrTestFails(memory, options.max_error_test_failures),
        "CVodeSetMaxErrTestFails", 0.0);
  Check(CVodeSetMaxConvFails(memory, options.max_convergence_failures), "CVodeSetMaxConvFails",
        0.0);
  Check(CVodeSetInitStep(memory, options.initial_step), "CVodeSetInitStep", 0.0);
  if (bdf) {
    CheckLinearSolver(CVodeSetLinearSolver(memory, linear_solver.get(), jacobian_matrix.get()),
                      "CVodeSetLinearSolver");
    CheckLinearSolver(CVodeSetJacFn(memory, DenseJacobian), "CVodeSetJacFn");
  } else {
    Check(CVodeSetNonlinearSolver(memory, nonlinear_solver.get()), "CVodeSetNonlinearSolver",
          0.0);
  }
}

CvodesIntegrator::Workspace& CvodesIntegrator::Workspace::For(
    std::unique_ptr<Workspace>& workspace, const Options& options,
    const std::string& scheme_name, const OdeSystem& system, SensitivitySet set) {
  const int n = system.state_dimension();
  const int k = system.input_dimension();
  if (!workspace || workspace->state_dimension != n || workspace->input_dimension != k) {
    workspace.reset();  // free the old solver before making the new one
    workspace = std::make_unique<Workspace>(options, scheme_name, n, k, set);
  }
  return *workspace;
}

void CvodesIntegrator::Workspace::Check(int flag, const char* call, double time) const {
  if (flag >= 0) return;
  std::string detail = std::string(call) + " failed";
  if (!error_message.empty()) detail += ": " + error_message;
  throw SolverError(scheme, CvodeFlagName(flag), flag, time, 0.0, detail);
}

void CvodesIntegrator::Workspace::CheckLinearSolver(int flag, const char* call) const {
  if (flag >= 0) return;
  std::string detail = std::string(call) + " failed";
  if (!error_message.empty()) detail += ": " + error_message;
  throw SolverError(scheme, LinearSolverFlagName(flag), flag, 0.0, 0.0, detail);
}

void CvodesIntegrator::Workspace::CheckCreated(const void* handle, const char* call) const {
  if (handle != nullptr) return;
  throw SolverError(scheme, "CV_MEM_FAIL", CV_MEM_FAIL, 0.0, 0.0,
                    std::string(call) + " returned null");
}

void CvodesIntegrator::Workspace::Prepare(const OdeSystem& system, double t0, double t1,
                                          const VectorConstRef& u, const VectorConstRef& x,
                                          bool with_sensitivities) {
  void* memory = cvode_memory.get();
  error_message.clear();
  callback_data.system = &system;
  callback_data.u = u;  // same size: no allocation
  callback_data.jacobian_valid = false;  // the system or u may have changed since the last call
  callback_data.jacobian_evaluations = 0;
  callback_data.error = nullptr;

  Map(state.get(), state_dimension) = x;
  Check(CVodeReInit(memory, t0, state.get()), "CVodeReInit", t0);
  if (with_sensitivities) {
    // S(t0) = [dx0/dx0 | dx0/du] = [I | 0], or dx0/du = 0 alone.
    for (int i = 0; i < sensitivity_count; ++i) {
      VectorMap initial = Map(sensitivities[i], state_dimension);
      initial.setZero();
      if (i < first_input_sensitivity) initial[i] = 1.0;
    }
    if (!sensitivities_initialized) {
      Check(CVodeSensInit(memory, sensitivity_count, kSensitivityMethod, SensitivityRightHandSide,
                          sensitivities.get()),
            "CVodeSensInit", t0);
      Check(CVodeSensEEtolerances(memory), "CVodeSensEEtolerances", t0);
      Check(CVodeSetSensErrCon(memory, options.sensitivity_error_control ? 1 : 0),
            "CVodeSetSensErrCon", t0);
      if (sensitivity_nonlinear_solver) {
        Check(CVodeSetNonlinearSolverSensStg(memory, sensitivity_nonlinear_solver.get()),
              "CVodeSetNonlinearSolverSensStg", t0);
      }
      sensitivities_initialized = true;
    } else {
      Check(CVodeSensReInit(memory, kSensitivityMethod, sensitivities.get()), "CVodeSensReInit",
            t0);
    }
    sensitivities_active = true;
  } else if (sensitivities_active) {
    // Keeps the sensitivity memory for the next AdvanceWithSensitivities (CVodeSensReInit
    // switches it back on).
    Check(CVodeSensToggleOff(memory), "CVodeSensToggleOff", t0);
    sensitivities_active = false;
  }
  Check(CVodeSetStopTime(memory, t1), "CVodeSetStopTime", t0);
}

void CvodesIntegrator::Workspace::Solve(double t0, double t1, IntegratorStatistics& statistics) {
  void* memory = cvode_memory.get();
  Real reached = t0;
  const int flag = CVode(memory, t1, state.get(), &reached, CV_NORMAL);
  callback_data.system = nullptr;

  // CVodeReInit and CVodeSensReInit reset CVODES's counters, so these are this call's.
  long steps = 0;
  long rhs_evaluations = 0;
  long error_test_failures = 0;
  long sensitivity_rhs_evaluations = 0;
  Check(CVodeGetNumSteps(memory, &steps), "CVodeGetNumSteps", reached);
  Check(CVodeGetNumRhsEvals(memory, &rhs_evaluations), "CVodeGetNumRhsEvals", reached);
  Check(CVodeGetNumErrTestFails(memory, &error_test_failures), "CVodeGetNumErrTestFails",
        reached);
  if (sensitivities_active) {
    Check(CVodeGetSensNumRhsEvals(memory, &sensitivity_rhs_evaluations),
          "CVodeGetSensNumRhsEvals", reached);
  }
  statistics.steps += steps;
  statistics.rhs_evaluations += rhs_evaluations;
  statistics.sensitivity_rhs_evaluations += sensitivity_rhs_evaluations;
  // Every evaluation of df/dx, df/du: the Newton matrix's (BDF) and the sensitivity RHS's.
  statistics.jacobian_evaluations += callback_data.jacobian_evaluations;
  statistics.rejected_steps += error_test_failures;

  if (callback_data.error) std::rethrow_exception(std::exchange(callback_data.error, nullptr));
  if (flag < 0) {
    // Best effort: these only read the memory CVode just used; their own failure would leave
    // the defaults, and must not replace the error being reported.
    Real current_time = reached;
    Real last_step = 0.0;
    CVodeGetCurrentTime(memory, &current_time);
    CVodeGetLastStep(memory, &last_step);
    std::string detail = "CVode from t0 = " + FormatNumber(t0) + " to t1 = " + FormatNumber(t1);
    if (!error_message.empty()) detail += ": " + error_message;
    throw SolverError(scheme, CvodeFlagName(flag), flag, current_time, last_step, detail);
  }
  if (reached != t1) {
    // The stop time makes CVODES return exactly t1; anything else is a solver bug.
    throw SolverError(scheme, CvodeFlagName(flag), flag, reached, 0.0,
                      "CVode returned at t = " + FormatNumber(reached) +
                          " instead of the stop time t1 = " + FormatNumber(t1));
  }
}

void CvodesIntegrator::Workspace::CopySensitivities(MatrixRef* dx_dx0, MatrixRef dx_du) {
  void* memory = cvode_memory.get();
  Real time = 0.0;
  Check(CVodeGetSens(memory, &time, sensitivities.get()), "CVodeGetSens", time);
  if (dx_dx0 != nullptr) {
    for (int i = 0; i < first_input_sensitivity; ++i) {
      dx_dx0->col(i) = ConstMap(sensitivities[i], state_dimension);
    }
  }
  for (int j = 0; j < input_dimension; ++j) {
    dx_du.col(j) = ConstMap(sensitivities[first_input_sensitivity + j], state_dimension);
  }
}

CvodesIntegrator::CvodesIntegrator(const Options& options)
    : Integrator(SchemeName(Validated(options).method)), options_(options) {}

CvodesIntegrator::~CvodesIntegrator() = default;
CvodesIntegrator::CvodesIntegrator(CvodesIntegrator&&) noexcept = default;
CvodesIntegrator& CvodesIntegrator::operator=(CvodesIntegrator&&) noexcept = default;

std::unique_ptr<Integrator> CvodesIntegrator::Clone() const {
  return std::make_unique<CvodesIntegrator>(options_);
}

void CvodesIntegrator::DoAdvance(const OdeSystem& system, double t0, double t1,
                                 const VectorConstRef& u, VectorRef x) {
  Workspace& workspace =
      Workspace::For(workspace_, options_, name(), system, SensitivitySet::kStateAndInput);
  workspace.Prepare(system, t0, t1, u, x, /*with_sensitivities=*/false);
  workspace.Solve(t0, t1, mutable_statistics());
  x = ConstMap(workspace.state.get(), workspace.state_dimension);
}

void CvodesIntegrator::DoAdvanceWithSensitivities(const OdeSystem& system, double t0, double t1,
                                                  const VectorConstRef& u, VectorRef x,
                                                  MatrixRef dx_dx0, MatrixRef dx_du) {
  Workspace& workspace =
      Workspace::For(workspace_, options_, name(), system, SensitivitySet::kStateAndInput);
  workspace.Prepare(system, t0, t1, u, x, /*with_sensitivities=*/true);
  workspace.Solve(t0, t1, mutable_statistics());
  x = ConstMap(workspace.state.get(), workspace.state_dimension);
  workspace.CopySensitivities(&dx_dx0, dx_du);
}

void CvodesIntegrator::DoAdvanceWithInputSensitivity(const OdeSystem& system, double t0,
                                                     double t1, const VectorConstRef& u,
                                                     VectorRef x, MatrixRef dx_du) {
  if (system.input_dimension() == 0) {  // no dx/du to integrate (CVODES needs Ns >= 1)
    DoAdvance(system, t0, t1, u, x);
    return;
  }
  // A solver of its own with k sensitivities (n + k in the other): switching between the two
  // uses re-initialises, never re-allocates.
  Workspace& workspace = Workspace::For(input_workspace_, options_, name(), system,
                                        SensitivitySet::kInputOnly);
  workspace.Prepare(system, t0, t1, u, x, /*with_sensitivities=*/true);
  workspace.Solve(t0, t1, mutable_statistics());
  x = ConstMap(workspace.state.get(), workspace.state_dimension);
  workspace.CopySensitivities(nullptr, dx_du);
}

}  // namespace lookahead
