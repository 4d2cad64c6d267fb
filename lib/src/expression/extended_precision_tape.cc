// The tape in extended precision: the one file of lookahead_expression that instantiates
// Execute (tape.h) for ExtendedReal and includes Boost.Multiprecision.
#include "extended_precision_tape.h"

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "evaluator_pool.h"
#include "lookahead/systems/extended_precision_model.h"
#include "plant_programs.h"

namespace lookahead::expression_internal {
namespace {

// The constant's value in extended precision: its exact text ("P/Q" or a decimal), or its
// double when that is exact.
ExtendedReal ExtendedConstant(const TapeConstant& constant) {
  if (constant.exact.empty()) return ExtendedReal(constant.value);
  const std::size_t slash = constant.exact.find('/');
  if (slash == std::string::npos) return ExtendedReal(constant.exact);
  return ExtendedReal(constant.exact.substr(0, slash)) /
         ExtendedReal(constant.exact.substr(slash + 1));
}

// The register file of one caller, in extended precision.
class ExtendedTapeEvaluator {
 public:
  // @param tape must outlive the evaluator
  explicit ExtendedTapeEvaluator(const Tape& tape)
      : tape_(tape), registers_(static_cast<std::size_t>(tape.registers), ExtendedReal(0)) {
    for (const TapeConstant& constant : tape.constants) {
      registers_[static_cast<std::size_t>(constant.index)] = ExtendedConstant(constant);
    }
    for (const TapeOperation& operation : tape.folded) Execute(operation, registers_.data());
  }

  template <class X>
  void SetStates(const X& x) {
    for (Eigen::Index i = 0; i < x.size(); ++i) registers_[static_cast<std::size_t>(i)] = x[i];
  }
  void SetInputs(Eigen::Index n, const ExtendedVector& u) {
    for (Eigen::Index j = 0; j < u.size(); ++j) {
      registers_[static_cast<std::size_t>(n + j)] = u[j];
    }
  }

  // Runs program p; its result i is then result(p, i).
  void Run(int p) {
    ExtendedReal* r = registers_.data();
    for (const TapeOperation& operation : tape_.programs[static_cast<std::size_t>(p)]) {
      Execute(operation, r);
    }
  }
  const ExtendedReal& result(int p, int i) const {
    const std::vector<int>& outputs = tape_.outputs[static_cast<std::size_t>(p)];
    return registers_[static_cast<std::size_t>(outputs[static_cast<std::size_t>(i)])];
  }

  // Results first, first + 1, ... of program p into m, column-major.
  void CopyMatrix(int p, int first, ExtendedMatrix& m) const {
    const auto rows = static_cast<int>(m.rows());
    for (int j = 0; j < static_cast<int>(m.cols()); ++j) {
      for (int i = 0; i < rows; ++i) m(i, j) = result(p, first + i + j * rows);
    }
  }
  void CopyVector(int p, ExtendedVector& v) const {
    for (int i = 0; i < static_cast<int>(v.size()); ++i) v[i] = result(p, i);
  }

 private:
  const Tape& tape_;
  std::vector<ExtendedReal> registers_;
};

class ExtendedPrecisionTapeModel final : public ExtendedPrecisionModel {
 public:
  ExtendedPrecisionTapeModel(std::shared_ptr<const Tape> tape, int n, int k, int p)
      : tape_(std::move(tape)),
        n_(n),
        k_(k),
        p_(p),
        pool_([tape = tape_.get()] { return std::make_unique<ExtendedTapeEvaluator>(*tape); }) {}

  int state_dimension() const override { return n_; }
  int input_dimension() const override { return k_; }
  int output_dimension() const override { return p_; }

  // Expression plants are autonomous: t is not used.
  void Dynamics(const ExtendedReal& /*t*/, const ExtendedVector& x, const ExtendedVector& u,
                ExtendedVector& xdot) const override {
    const auto evaluator = pool_.Acquire();
    evaluator->SetStates(x);
    evaluator->SetInputs(n_, u);
    evaluator->Run(kDynamics);
    evaluator->CopyVector(kDynamics, xdot);
  }
  void DynamicsAndJacobians(const ExtendedReal& /*t*/, const ExtendedVector& x,
                            const ExtendedVector& u, ExtendedVector& xdot, ExtendedMatrix& dfdx,
                            ExtendedMatrix& dfdu) const override {
    const auto evaluator = pool_.Acquire();
    evaluator->SetStates(x);
    evaluator->SetInputs(n_, u);
    evaluator->Run(kDynamicsAndJacobians);
    evaluator->CopyVector(kDynamicsAndJacobians, xdot);
    evaluator->CopyMatrix(kDynamicsAndJacobians, n_, dfdx);
    evaluator->CopyMatrix(kDynamicsAndJacobians, n_ + n_ * n_, dfdu);
  }
  void Output(const ExtendedVector& x, ExtendedVector& y) const override {
    const auto evaluator = pool_.Acquire();
    evaluator->SetStates(x);
    evaluator->Run(kOutput);
    evaluator->CopyVector(kOutput, y);
  }
  void OutputJacobian(const ExtendedVector& x, ExtendedMatrix& dhdx) const override {
    const auto evaluator = pool_.Acquire();
    evaluator->SetStates(x);
    evaluator->Run(kOutputJacobian);
    evaluator->CopyMatrix(kOutputJacobian, 0, dhdx);
  }

 private:
  std::shared_ptr<const Tape> tape_;  // first: the pool's evaluators refer to it
  int n_;
  int k_;
  int p_;
  EvaluatorPool<ExtendedTapeEvaluator> pool_;
};

}  // namespace

std::shared_ptr<const ExtendedPrecisionModel> MakeExtendedPrecisionTapeModel(
    std::shared_ptr<const Tape> tape, int n, int k, int p) {
  return std::make_shared<const ExtendedPrecisionTapeModel>(std::move(tape), n, k, p);
}

}  // namespace lookahead::expression_internal
