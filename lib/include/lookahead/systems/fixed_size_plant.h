#pragma once
/// @file
/// A plant with compile-time sizes whose dynamics are inline templates: the forward Euler and
/// RK4 lookaheads (and loops) then run on it with no virtual call per stage, as fast as a loop
/// written by hand for that plant (the performance study measures it).

#include <Eigen/Core>

#include "lookahead/kernels/fixed_step_kernels.h"
#include "lookahead/systems/plant.h"

namespace lookahead {

/// Base of a plant `class P final : public FixedSizePlant<P, kN, kK>` with kN states and kK
/// inputs. P writes its dynamics once, as two public const templates over Eigen arguments:
///
///   template <class X, class U, class Xdot>
///   void EvaluateDynamics(double t, const X& x, const U& u, Xdot& xdot) const;
///   template <class X, class U, class Xdot, class DfDx, class DfDu>
///   void EvaluateDynamicsAndJacobians(double t, const X& x, const U& u, Xdot& xdot,
///                                     DfDx& dfdx, DfDu& dfdu) const;
///
/// which must write every entry of xdot (kN), dfdx (kN x kN) and dfdu (kN x kK). This base
/// derives the OdeSystem functions from them (so every integrator sees the same f) and compiles
/// the fixed-step loops of fixed_step_kernels.h against them (RunFixedStepKernel). P still
/// provides name(), Output() and, if it has one, an analytic OutputJacobian().
///
/// Generic in the scalar type: the templates are called with double arguments by the
/// integrators and with extended-precision ones (cpp_bin_float_50, ExtendedReal) by the
/// reference-mp integrator, so they use the arguments' scalar type throughout (`using
/// std::sin; sin(x[0])`, `auto` or `typename X::Scalar` locals, no `double` locals). A plant
/// that also writes its output as templates,
///
///   template <class X, class Y> void EvaluateOutput(const X& x, Y& y) const;
///   template <class X, class DhDx> void EvaluateOutputJacobian(const X& x, DhDx& dhdx) const;
///
/// gets its extended-precision model from MakeFixedSizeExtendedPrecisionModel(*this)
/// (systems/extended_precision_model.h) in an override of extended_precision_model() defined in
/// a .cc file (InvertedPendulumPlant does).
template <class Derived, int kN, int kK>
class FixedSizePlant : public Plant {
  static_assert(kN >= 1 && kK >= 1, "FixedSizePlant needs at least one state and one input");

 public:
  /// n, the number of states, known at compile time.
  static constexpr int kStateDimension = kN;
  /// k, the number of inputs, known at compile time.
  static constexpr int kInputDimension = kK;

  /// n = kN.
  int state_dimension() const final { return kN; }
  /// k = kK.
  int input_dimension() const final { return kK; }

  /// f(t, x, u) by Derived::EvaluateDynamics.
  void Dynamics(double t, const VectorConstRef& x, const VectorConstRef& u,
                VectorRef xdot) const final {
    derived().EvaluateDynamics(t, x, u, xdot);
  }
  /// True: the Jacobians come from Derived::EvaluateDynamicsAndJacobians.
  bool has_analytic_jacobians() const final { return true; }
  /// df/dx and df/du by Derived::EvaluateDynamicsAndJacobians (f computed and dropped).
  void DynamicsJacobians(double t, const VectorConstRef& x, const VectorConstRef& u,
                         MatrixRef dfdx, MatrixRef dfdu) const final {
    Eigen::Matrix<double, kN, 1> xdot;
    derived().EvaluateDynamicsAndJacobians(t, x, u, xdot, dfdx, dfdu);
  }
  /// f, df/dx and df/du in one call of Derived::EvaluateDynamicsAndJacobians.
  void DynamicsAndJacobians(double t, const VectorConstRef& x, const VectorConstRef& u,
                            VectorRef xdot, MatrixRef dfdx, MatrixRef dfdu) const final {
    derived().EvaluateDynamicsAndJacobians(t, x, u, xdot, dfdx, dfdu);
  }

  /// Runs the Euler or RK4 loop of run on Derived's inline templates, with kN x kK storage on the
  /// stack; always true.
  bool RunFixedStepKernel(const FixedStepRun& run) const final {
    const Eigen::Matrix<double, kK, 1> u = *run.u;  // held input, a local the loop can keep
    fixed_step::RunFixedSize<kN, kK>(fixed_step::InlineEvaluator<Derived>(derived()), run, u);
    return true;
  }

 private:
  const Derived& derived() const { return static_cast<const Derived&>(*this); }
};

}  // namespace lookahead
