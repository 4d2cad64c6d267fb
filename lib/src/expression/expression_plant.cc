#include "lookahead/expression/expression_plant.h"

#include <cstdint>

#include <Eigen/Core>

#include "../integrators/fixed_size_dispatch.h"
#include "compiled_plant.h"
#include "evaluator_pool.h"
#include "expression_names.h"
#include "extended_precision_tape.h"
#include "lookahead/kernels/fixed_step_kernels.h"
#include "model_evaluator.h"
#include "plant_programs.h"
#include "symbolic_expression.h"

namespace lookahead {
namespace {

using expression_internal::ModelEvaluator;
using expression_internal::ThrowExpressionError;

constexpr const char* kPlantContext = "expression plant";

using expression_internal::kDynamics;
using expression_internal::kDynamicsAndJacobians;
using expression_internal::kOutput;
using expression_internal::kOutputJacobian;
using expression_internal::kOutputSecondDerivatives;
using expression_internal::kDynamicsSecondDerivatives;

// At most kMaxExpressionDimension entries of field (checked before any is parsed).
void CheckDimension(const char* field, std::size_t size) {
  if (size > static_cast<std::size_t>(kMaxExpressionDimension)) {
    ThrowExpressionError(kPlantContext, field, -1, "",
                         "has " + std::to_string(size) + " entries; the limit is " +
                             std::to_string(kMaxExpressionDimension),
                         "");
  }
}

void CheckCounts(const ExpressionPlantSpec& spec) {
  if (spec.states.empty()) {
    ThrowExpressionError(kPlantContext, "states", -1, "", "no states; must name at least one", "");
  }
  if (spec.inputs.empty()) {
    ThrowExpressionError(kPlantContext, "inputs", -1, "", "no inputs; must name at least one", "");
  }
  CheckDimension("h", spec.h.size());
  if (spec.f.size() != spec.states.size()) {
    ThrowExpressionError(kPlantContext, "f", -1, "",
                         "has " + std::to_string(spec.f.size()) + " entries; must have " +
                             std::to_string(spec.states.size()) + " (one per state)",
                         "");
  }
  if (spec.h.empty()) {
    ThrowExpressionError(kPlantContext, "h", -1, "", "no entries; must have at least one", "");
  }
}

template <class X, class U>
void SetVariables(ModelEvaluator& evaluator, const X& x, const U& u) {
  double* variables = evaluator.variables();
  const Eigen::Index n = x.size();
  for (Eigen::Index i = 0; i < n; ++i) variables[i] = x.coeff(i);
  for (Eigen::Index j = 0; j < u.size(); ++j) variables[n + j] = u.coeff(j);
}

template <class X>
void SetStates(ModelEvaluator& evaluator, const X& x) {
  double* variables = evaluator.variables();
  for (Eigen::Index i = 0; i < x.size(); ++i) variables[i] = x.coeff(i);
}

using expression_internal::ProgramResults;

// Copies results first, first + 1, ... into m, column-major.
template <class M>
void CopyMatrix(const ProgramResults& results, int first, M& m) {
  const auto rows = static_cast<int>(m.rows());
  for (int j = 0; j < static_cast<int>(m.cols()); ++j) {
    for (int i = 0; i < rows; ++i) m.coeffRef(i, j) = results[first + i + j * rows];
  }
}

template <class Xdot>
void CopyVector(const ProgramResults& results, Xdot& xdot) {
  for (int i = 0; i < static_cast<int>(xdot.size()); ++i) xdot.coeffRef(i) = results[i];
}

// The fixed-step kernels' evaluator over one leased bytecode evaluator (fixed_step_kernels.h):
// the kernel's own storage is passed straight through, no virtual call per stage.
class KernelEvaluator {
 public:
  KernelEvaluator(ModelEvaluator& evaluator, int state_count)
      : evaluator_(evaluator), state_count_(state_count) {}

  template <class V>
  const V& ReadView(const V& v) const { return v; }
  template <class V>
  V& WriteView(V& v) const { return v; }
  template <class M>
  M& WriteMatrixView(M& m) const { return m; }

  template <class X, class U, class Xdot>
  void Dynamics(double /*t*/, const X& x, const U& u, Xdot& xdot) const {
    SetStates(evaluator_, x);
    SetHeldInput(u);
    CopyVector(evaluator_.Run(kDynamics), xdot);
  }
  // The Jacobians' constant entries are written once per storage: the kernels pass the same
  // dfdx and dfdu at every stage and only read them.
  template <class X, class U, class Xdot, class DfDx, class DfDu>
  void DynamicsAndJacobians(double /*t*/, const X& x, const U& u, Xdot& xdot, DfDx& dfdx,
                            DfDu& dfdu) const {
    SetStates(evaluator_, x);
    SetHeldInput(u);
    const ProgramResults results = evaluator_.Run(kDynamicsAndJacobians);
    const auto n = static_cast<int>(xdot.size());
    CopyVector(results, xdot);
    const auto storage = reinterpret_cast<std::uintptr_t>(&dfdx);
    if (jacobian_storage_ != storage) {
      CopyMatrix(results, n, dfdx);
      CopyMatrix(results, n + n * n, dfdu);
      jacobian_storage_ = storage;
      return;
    }
    for (int v = 0; v < results.varying_count; ++v) {
      const int slot = results.varying[v] - n;
      if (slot < 0) continue;  // an entry of f, written above
      if (slot < n * n) {
        dfdx.coeffRef(slot % n, slot / n) = results[slot + n];
      } else {
        dfdu.coeffRef((slot - n * n) % n, (slot - n * n) / n) = results[slot + n];
      }
    }
  }

 private:
  // The input is held over the run: its registers are written once per input storage.
  template <class U>
  void SetHeldInput(const U& u) const {
    const auto storage = reinterpret_cast<std::uintptr_t>(&u);
    if (input_storage_ == storage) return;
    double* variables = evaluator_.variables() + state_count_;
    for (Eigen::Index j = 0; j < u.size(); ++j) variables[j] = u.coeff(j);
    input_storage_ = storage;
  }

  ModelEvaluator& evaluator_;
  int state_count_;
  mutable std::uintptr_t jacobian_storage_ = 0;  // the dfdx whose constants are written
  mutable std::uintptr_t input_storage_ = 0;     // the u whose values are written
};

// The fixed-step kernels' evaluator over the compiled functions (evaluator "compiled"): the
// kernels' fixed-size storage is contiguous and column-major, as the functions write.
class CompiledKernelEvaluator {
 public:
  explicit CompiledKernelEvaluator(const expression_internal::CompiledPlantFunctions& functions)
      : functions_(functions) {}

  template <class V>
  const V& ReadView(const V& v) const { return v; }
  template <class V>
  V& WriteView(V& v) const { return v; }
  template <class M>
  M& WriteMatrixView(M& m) const { return m; }

  template <class X, class U, class Xdot>
  void Dynamics(double t, const X& x, const U& u, Xdot& xdot) const {
    functions_.f(t, x.data(), u.data(), xdot.data());
  }
  template <class X, class U, class Xdot, class DfDx, class DfDu>
  void DynamicsAndJacobians(double t, const X& x, const U& u, Xdot& xdot, DfDx& dfdx,
                            DfDu& dfdu) const {
    functions_.f_and_jacobians(t, x.data(), u.data(), xdot.data(), dfdx.data(), dfdu.data());
  }

 private:
  const expression_internal::CompiledPlantFunctions& functions_;
};

// m's storage when it is contiguous column-major, else scratch sized for it (a matrix block
// of a larger matrix; the scratch of the calling thread, which grows once).
double* ContiguousStorage(MatrixRef& m, std::vector<double>& scratch) {
  if (m.cols() <= 1 || m.outerStride() == m.rows()) return m.data();
  scratch.resize(static_cast<std::size_t>(m.size()));
  return scratch.data();
}

void CopyBack(const double* storage, MatrixRef& m) {
  if (storage != m.data()) m = Eigen::Map<const Matrix>(storage, m.rows(), m.cols());
}

// The ids of d(entries[i])/d(variable first_variable + j), i < rows, j < cols, column-major;
// their printed forms row-major into printed.
std::vector<int> Jacobian(expression_internal::SymbolicModel& symbols,
                          const std::vector<int>& entries, int first_variable, int cols,
                          std::vector<std::vector<std::string>>& printed) {
  const int rows = static_cast<int>(entries.size());
  printed.assign(static_cast<std::size_t>(rows), std::vector<std::string>(cols));
  std::vector<int> ids;
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < rows; ++i) {
      ids.push_back(symbols.Differentiate(entries[i], first_variable + j));
      printed[i][j] = symbols.Printed(ids.back());
    }
  }
  return ids;
}

// The ids of the Hessians of entries[i] in the first `variables` variables, laid out as the
// columns of a variables x (rows variables) matrix, column-major (Plant's d2f and d2h layout):
// entry (a, i variables + b) is d^2 entries[i] / (dv_a dv_b), each pair differentiated once.
std::vector<int> Hessians(expression_internal::SymbolicModel& symbols,
                          const std::vector<int>& entries, int variables) {
  const auto m = static_cast<std::size_t>(variables);
  std::vector<int> ids(entries.size() * m * m);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    for (int b = 0; b < variables; ++b) {
      const int first = symbols.Differentiate(entries[i], b);
      for (int a = b; a < variables; ++a) {
        const int id = symbols.Differentiate(first, a);
        ids[a + m * (i * m + b)] = id;
        ids[b + m * (i * m + a)] = id;
      }
    }
  }
  return ids;
}

// True when f's and h's second derivatives fit kMaxExpressionSecondDerivatives.
bool SecondDerivativesFit(int n, int k, int p) {
  const long long m = n + k;
  return static_cast<long long>(n) * m * m + static_cast<long long>(p) * n * n <=
         kMaxExpressionSecondDerivatives;
}

}  // namespace

struct ExpressionPlant::Model {
  ExpressionPlantSpec spec;
  ExpressionPlantDerivatives derivatives;
  int n = 0;
  int k = 0;
  int p = 0;
  bool second_derivatives = false;  // programs kDynamicsSecondDerivatives and kOutput... exist
  expression_internal::Evaluation evaluation;
  std::shared_ptr<const ExtendedPrecisionModel> extended;  // holds the tape itself
  // The evaluator "compiled": the loaded object and its functions (else null).
  std::shared_ptr<const expression_internal::CompiledPlantLibrary> compiled;
  // Last: its evaluators refer to evaluation.
  std::unique_ptr<expression_internal::EvaluatorPool<ModelEvaluator>> pool;
};

ExpressionPlant::ExpressionPlant(const ExpressionPlantSpec& spec)
    : model_(std::make_unique<Model>()) {
  Model& model = *model_;
  model.spec = spec;
  model.n = static_cast<int>(spec.states.size());
  model.k = static_cast<int>(spec.inputs.size());
  model.p = static_cast<int>(spec.h.size());
  if (!expression_internal::IsEvaluatorName(spec.evaluator) && spec.evaluator != "compiled") {
    ThrowExpressionError(kPlantContext, "evaluator", -1, "",
                         "unknown evaluator '" + spec.evaluator +
                             "'; must be tape, muparser or compiled",
                         spec.evaluator);
  }
  CheckDimension("states", spec.states.size());  // before the names are checked
  CheckDimension("inputs", spec.inputs.size());
  {
    expression_internal::SymbolicModel symbols(
        kPlantContext, {{"states", spec.states}, {"inputs", spec.inputs}}, spec.parameters);
    CheckCounts(spec);
    std::vector<int> f;
    std::vector<int> h;
    for (int i = 0; i < model.n; ++i) {
      f.push_back(symbols.Parse("f", i, spec.f[i], model.n + model.k, ""));
    }
    for (int i = 0; i < model.p; ++i) {
      h.push_back(symbols.Parse("h", i, spec.h[i], model.n,
                                "an input; h may use only states and parameters (y = h(x))"));
    }
    std::vector<std::vector<int>> programs(4);
    programs[kDynamics] = f;
    programs[kOutput] = h;
    std::vector<int>& with_jacobians = programs[kDynamicsAndJacobians];
    with_jacobians = f;
    for (const int id : Jacobian(symbols, f, 0, model.n, model.derivatives.dfdx)) {
      with_jacobians.push_back(id);
    }
    for (const int id : Jacobian(symbols, f, model.n, model.k, model.derivatives.dfdu)) {
      with_jacobians.push_back(id);
    }
    programs[kOutputJacobian] = Jacobian(symbols, h, 0, model.n, model.derivatives.dhdx);
    model.second_derivatives = SecondDerivativesFit(model.n, model.k, model.p);
    if (model.second_derivatives) {
      programs.push_back(Hessians(symbols, f, model.n + model.k));
      programs.push_back(Hessians(symbols, h, model.n));
    }
    std::vector<std::string> variables = spec.states;
    variables.insert(variables.end(), spec.inputs.begin(), spec.inputs.end());
    model.evaluation = expression_internal::MakeEvaluation(
        symbols, programs, std::move(variables), spec.parameters, spec.evaluator);
  }
  model.extended = expression_internal::MakeExtendedPrecisionTapeModel(
      model.evaluation.tape, model.n, model.k, model.p);
  if (spec.evaluator == "compiled") {
    model.compiled = expression_internal::CompiledPlantLibrary::Load(*model.evaluation.tape,
                                                                     model.n, model.k, model.p);
  }
  const expression_internal::Evaluation* evaluation = &model.evaluation;
  model.pool = std::make_unique<expression_internal::EvaluatorPool<ModelEvaluator>>(
      [evaluation] { return std::make_unique<ModelEvaluator>(*evaluation); });
}

ExpressionPlant::~ExpressionPlant() = default;

std::string ExpressionPlant::name() const { return model_->spec.name; }
int ExpressionPlant::state_dimension() const { return model_->n; }
int ExpressionPlant::input_dimension() const { return model_->k; }
int ExpressionPlant::output_dimension() const { return model_->p; }

void ExpressionPlant::Dynamics(double t, const VectorConstRef& x, const VectorConstRef& u,
                               VectorRef xdot) const {
  if (model_->compiled) {
    model_->compiled->functions().f(t, x.data(), u.data(), xdot.data());
    return;
  }
  const auto evaluator = model_->pool->Acquire();
  SetVariables(*evaluator, x, u);
  CopyVector(evaluator->Run(kDynamics), xdot);
}

void ExpressionPlant::DynamicsJacobians(double t, const VectorConstRef& x,
                                        const VectorConstRef& u, MatrixRef dfdx,
                                        MatrixRef dfdu) const {
  if (model_->compiled) {
    thread_local std::vector<double> dfdx_scratch, dfdu_scratch;
    double* dfdx_storage = ContiguousStorage(dfdx, dfdx_scratch);
    double* dfdu_storage = ContiguousStorage(dfdu, dfdu_scratch);
    model_->compiled->functions().jacobians(t, x.data(), u.data(), dfdx_storage, dfdu_storage);
    CopyBack(dfdx_storage, dfdx);
    CopyBack(dfdu_storage, dfdu);
    return;
  }
  const auto evaluator = model_->pool->Acquire();
  SetVariables(*evaluator, x, u);
  const ProgramResults results = evaluator->Run(kDynamicsAndJacobians);
  const int n = model_->n;
  CopyMatrix(results, n, dfdx);
  CopyMatrix(results, n + n * n, dfdu);
}

void ExpressionPlant::DynamicsAndJacobians(double t, const VectorConstRef& x,
                                           const VectorConstRef& u, VectorRef xdot,
                                           MatrixRef dfdx, MatrixRef dfdu) const {
  if (model_->compiled) {
    thread_local std::vector<double> dfdx_scratch, dfdu_scratch;
    double* dfdx_storage = ContiguousStorage(dfdx, dfdx_scratch);
    double* dfdu_storage = ContiguousStorage(dfdu, dfdu_scratch);
    model_->compiled->functions().f_and_jacobians(t, x.data(), u.data(), xdot.data(),
                                                  dfdx_storage, dfdu_storage);
    CopyBack(dfdx_storage, dfdx);
    CopyBack(dfdu_storage, dfdu);
    return;
  }
  const auto evaluator = model_->pool->Acquire();
  KernelEvaluator(*evaluator, model_->n).DynamicsAndJacobians(t, x, u, xdot, dfdx, dfdu);
}

namespace {

// The fixed-step kernels compiled against f with the sizes the integrators use (n <= 4,
// k <= 2); false for other sizes, which take the integrators' virtual route.
template <class F>
bool RunKernel(const F& f, const FixedStepRun& run) {
  const VectorConstRef& u = *run.u;
  if (run.dx_du == nullptr) {
    return internal::DispatchStateSize(run.x->size(), [&](auto state_size) {
      fixed_step::RunStateFixedSize<decltype(state_size)::value>(f, run, u);
    });
  }
  return internal::DispatchStateAndInputSize(
      run.x->size(), u.size(), [&](auto state_size, auto input_size) {
        constexpr int kK = decltype(input_size)::value;
        const Eigen::Matrix<double, kK, 1> held = u;  // a local the loop can keep
        fixed_step::RunFixedSize<decltype(state_size)::value, kK>(f, run, held);
      });
}

}  // namespace

namespace {

// A run with sensitivities by the compiled object's whole-run kernel (one call, the plant
// inlined into the loop; fixed_step_c_template.h): it writes what the loops of
// fixed_step_kernels.h write.
void RunCompiledKernel(const expression_internal::CompiledPlantFunctions& functions,
                       const FixedStepRun& run) {
  const FixedStepGrid& grid = *run.grid;
  const std::int64_t steps = grid.step_count();
  const int rk4 = run.scheme == FixedStepScheme::kRungeKutta4 ? 1 : 0;
  MatrixRef& dx_du = *run.dx_du;
  if (run.dx_dx0 == nullptr) {
    functions.run_u(rk4, static_cast<long>(steps), grid.time(0), grid.time(steps),
                    grid.step_size(), run.u->data(), run.x->data(), dx_du.data(),
                    static_cast<long>(dx_du.outerStride()));
    return;
  }
  MatrixRef& dx_dx0 = *run.dx_dx0;
  functions.run_xu(rk4, static_cast<long>(steps), grid.time(0), grid.time(steps),
                   grid.step_size(), run.u->data(), run.x->data(), dx_dx0.data(),
                   static_cast<long>(dx_dx0.outerStride()), dx_du.data(),
                   static_cast<long>(dx_du.outerStride()));
}

}  // namespace

// One evaluator (or the compiled functions) for the whole run; with the evaluator compiled, a
// run with sensitivities is one call of the compiled whole-run kernel (any n and k).
bool ExpressionPlant::RunFixedStepKernel(const FixedStepRun& run) const {
  if (model_->compiled) {
    if (run.dx_du != nullptr) {
      RunCompiledKernel(model_->compiled->functions(), run);
      return true;
    }
    return RunKernel(CompiledKernelEvaluator(model_->compiled->functions()), run);
  }
  const auto evaluator = model_->pool->Acquire();
  return RunKernel(KernelEvaluator(*evaluator, model_->n), run);
}

void ExpressionPlant::Output(const VectorConstRef& x, VectorRef y) const {
  if (model_->compiled) {
    model_->compiled->functions().h(x.data(), y.data());
    return;
  }
  const auto evaluator = model_->pool->Acquire();
  SetStates(*evaluator, x);
  CopyVector(evaluator->Run(kOutput), y);
}

void ExpressionPlant::OutputJacobian(const VectorConstRef& x, MatrixRef dhdx) const {
  if (model_->compiled) {
    thread_local std::vector<double> scratch;
    double* storage = ContiguousStorage(dhdx, scratch);
    model_->compiled->functions().dhdx(x.data(), storage);
    CopyBack(storage, dhdx);
    return;
  }
  const auto evaluator = model_->pool->Acquire();
  SetStates(*evaluator, x);
  CopyMatrix(evaluator->Run(kOutputJacobian), 0, dhdx);
}

bool ExpressionPlant::has_second_derivatives() const { return model_->second_derivatives; }

void ExpressionPlant::DynamicsSecondDerivatives(double t, const VectorConstRef& x,
                                                const VectorConstRef& u, MatrixRef d2f) const {
  if (!model_->second_derivatives) {
    Plant::DynamicsSecondDerivatives(t, x, u, d2f);  // refuses by name
    return;
  }
  const auto evaluator = model_->pool->Acquire();
  SetVariables(*evaluator, x, u);
  CopyMatrix(evaluator->Run(kDynamicsSecondDerivatives), 0, d2f);
}

void ExpressionPlant::OutputSecondDerivatives(const VectorConstRef& x, MatrixRef d2h) const {
  if (!model_->second_derivatives) {
    Plant::OutputSecondDerivatives(x, d2h);
    return;
  }
  const auto evaluator = model_->pool->Acquire();
  SetStates(*evaluator, x);
  CopyMatrix(evaluator->Run(kOutputSecondDerivatives), 0, d2h);
}

std::shared_ptr<const ExtendedPrecisionModel> ExpressionPlant::extended_precision_model() const {
  return model_->extended;
}

const ExpressionPlantSpec& ExpressionPlant::spec() const { return model_->spec; }

const ExpressionPlantDerivatives& ExpressionPlant::derivatives() const {
  return model_->derivatives;
}

const expression_internal::Tape& expression_internal::PlantTape(const ExpressionPlant& plant) {
  return *plant.model_->evaluation.tape;
}

std::unique_ptr<Plant> MakeExpressionPlant(const ExpressionPlantSpec& spec) {
  return std::make_unique<ExpressionPlant>(spec);
}

}  // namespace lookahead
