#include "lookahead/expression/expression_plant.h"

#include <Eigen/Core>

#include "../integrators/fixed_size_dispatch.h"
#include "evaluator_pool.h"
#include "expression_names.h"
#include "lookahead/integrators/fixed_step_kernels.h"
#include "model_evaluator.h"
#include "symbolic_expression.h"

namespace lookahead {
namespace {

using expression_internal::ModelEvaluator;
using expression_internal::ThrowExpressionError;

constexpr const char* kContext = "expression plant";

// The programs of a plant; entries of a matrix are column-major.
enum Program : int {
  kDynamics = 0,              // f (n)
  kDynamicsAndJacobians = 1,  // f (n), df/dx (n x n), df/du (n x k)
  kOutput = 2,                // h (p)
  kOutputJacobian = 3,        // dh/dx (p x n)
};

void CheckCounts(const ExpressionPlantSpec& spec) {
  if (spec.states.empty()) {
    ThrowExpressionError(kContext, "states", -1, "", "no states; must name at least one", "");
  }
  if (spec.inputs.empty()) {
    ThrowExpressionError(kContext, "inputs", -1, "", "no inputs; must name at least one", "");
  }
  if (spec.f.size() != spec.states.size()) {
    ThrowExpressionError(kContext, "f", -1, "",
                         "has " + std::to_string(spec.f.size()) + " entries; must have " +
                             std::to_string(spec.states.size()) + " (one per state)",
                         "");
  }
  if (spec.h.empty()) {
    ThrowExpressionError(kContext, "h", -1, "", "no entries; must have at least one", "");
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

// Copies column-major results into m.
template <class M>
void CopyMatrix(const double* results, M& m) {
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) m.coeffRef(i, j) = results[i + j * m.rows()];
  }
}

template <class Xdot>
void CopyVector(const double* results, Xdot& xdot) {
  for (Eigen::Index i = 0; i < xdot.size(); ++i) xdot.coeffRef(i) = results[i];
}

// The fixed-step kernels' evaluator over one leased bytecode evaluator (fixed_step_kernels.h):
// the kernel's own storage is passed straight through, no virtual call per stage.
class KernelEvaluator {
 public:
  explicit KernelEvaluator(ModelEvaluator& evaluator) : evaluator_(evaluator) {}

  template <class V>
  const V& ReadView(const V& v) const { return v; }
  template <class V>
  V& WriteView(V& v) const { return v; }
  template <class M>
  M& WriteMatrixView(M& m) const { return m; }

  template <class X, class U, class Xdot>
  void Dynamics(double /*t*/, const X& x, const U& u, Xdot& xdot) const {
    SetVariables(evaluator_, x, u);
    CopyVector(evaluator_.Run(kDynamics), xdot);
  }
  template <class X, class U, class Xdot, class DfDx, class DfDu>
  void DynamicsAndJacobians(double /*t*/, const X& x, const U& u, Xdot& xdot, DfDx& dfdx,
                            DfDu& dfdu) const {
    SetVariables(evaluator_, x, u);
    const double* results = evaluator_.Run(kDynamicsAndJacobians);
    CopyVector(results, xdot);
    CopyMatrix(results + xdot.size(), dfdx);
    CopyMatrix(results + xdot.size() + dfdx.size(), dfdu);
  }

 private:
  ModelEvaluator& evaluator_;
};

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

}  // namespace

struct ExpressionPlant::Model {
  ExpressionPlantSpec spec;
  ExpressionPlantDerivatives derivatives;
  int n = 0;
  int k = 0;
  int p = 0;
  expression_internal::Evaluation evaluation;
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
  if (!expression_internal::IsEvaluatorName(spec.evaluator)) {
    ThrowExpressionError(kContext, "evaluator", -1, "",
                         "unknown evaluator '" + spec.evaluator + "'; must be tape or muparser",
                         spec.evaluator);
  }
  {
    expression_internal::SymbolicModel symbols(
        kContext, {{"states", spec.states}, {"inputs", spec.inputs}}, spec.parameters);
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
    std::vector<std::string> variables = spec.states;
    variables.insert(variables.end(), spec.inputs.begin(), spec.inputs.end());
    model.evaluation = expression_internal::MakeEvaluation(
        symbols, programs, std::move(variables), spec.parameters, spec.evaluator);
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

void ExpressionPlant::Dynamics(double /*t*/, const VectorConstRef& x, const VectorConstRef& u,
                               VectorRef xdot) const {
  const auto evaluator = model_->pool->Acquire();
  SetVariables(*evaluator, x, u);
  CopyVector(evaluator->Run(kDynamics), xdot);
}

void ExpressionPlant::DynamicsJacobians(double /*t*/, const VectorConstRef& x,
                                        const VectorConstRef& u, MatrixRef dfdx,
                                        MatrixRef dfdu) const {
  const auto evaluator = model_->pool->Acquire();
  SetVariables(*evaluator, x, u);
  const double* results = evaluator->Run(kDynamicsAndJacobians);
  CopyMatrix(results + model_->n, dfdx);
  CopyMatrix(results + model_->n + dfdx.size(), dfdu);
}

void ExpressionPlant::DynamicsAndJacobians(double t, const VectorConstRef& x,
                                           const VectorConstRef& u, VectorRef xdot,
                                           MatrixRef dfdx, MatrixRef dfdu) const {
  const auto evaluator = model_->pool->Acquire();
  KernelEvaluator(*evaluator).DynamicsAndJacobians(t, x, u, xdot, dfdx, dfdu);
}

// One evaluator for the whole run, the kernels compiled against it with the sizes the
// integrators use (n <= 4, k <= 2); other sizes take the integrators' virtual route.
bool ExpressionPlant::RunFixedStepKernel(const FixedStepRun& run) const {
  const auto evaluator = model_->pool->Acquire();
  const KernelEvaluator f(*evaluator);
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

void ExpressionPlant::Output(const VectorConstRef& x, VectorRef y) const {
  const auto evaluator = model_->pool->Acquire();
  SetStates(*evaluator, x);
  CopyVector(evaluator->Run(kOutput), y);
}

void ExpressionPlant::OutputJacobian(const VectorConstRef& x, MatrixRef dhdx) const {
  const auto evaluator = model_->pool->Acquire();
  SetStates(*evaluator, x);
  CopyMatrix(evaluator->Run(kOutputJacobian), dhdx);
}

const ExpressionPlantSpec& ExpressionPlant::spec() const { return model_->spec; }

const ExpressionPlantDerivatives& ExpressionPlant::derivatives() const {
  return model_->derivatives;
}

std::unique_ptr<Plant> MakeExpressionPlant(const ExpressionPlantSpec& spec) {
  return std::make_unique<ExpressionPlant>(spec);
}

}  // namespace lookahead
