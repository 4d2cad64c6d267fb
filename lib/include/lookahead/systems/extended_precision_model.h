#pragma once
/// @file
/// A plant's model in extended precision (cpp_bin_float_50): f, df/dx, df/du, h and dh/dx, what
/// the reference-mp integrator and the extended-precision prediction need. Obtained from
/// OdeSystem::extended_precision_model(); a FixedSizePlant gets one from its own templates with
/// MakeFixedSizeExtendedPrecisionModel.
///
/// A heavy header (Boost.Multiprecision, core/extended_precision.h): include it only in .cc
/// files that compute in extended precision.

#include <memory>

#include "lookahead/core/extended_precision.h"

namespace lookahead {

/// x' = f(t, x, u), y = h(x) in extended precision. The arguments are sized by the caller:
/// x (n), u (k), xdot (n), dfdx (n x n), dfdu (n x k), y (p), dhdx (p x n); every entry of an
/// output argument is written. Implementations are const and safe to call concurrently.
class ExtendedPrecisionModel {
 public:
  virtual ~ExtendedPrecisionModel() = default;
  /// n, the state dimension.
  virtual int state_dimension() const = 0;
  /// k, the input dimension.
  virtual int input_dimension() const = 0;
  /// p, the output dimension.
  virtual int output_dimension() const = 0;

  /// Writes f(t, x, u).
  virtual void Dynamics(const ExtendedReal& t, const ExtendedVector& x, const ExtendedVector& u,
                        ExtendedVector& xdot) const = 0;
  /// Writes f(t, x, u), df/dx and df/du.
  virtual void DynamicsAndJacobians(const ExtendedReal& t, const ExtendedVector& x,
                                    const ExtendedVector& u, ExtendedVector& xdot,
                                    ExtendedMatrix& dfdx, ExtendedMatrix& dfdu) const = 0;
  /// Writes h(x).
  virtual void Output(const ExtendedVector& x, ExtendedVector& y) const = 0;
  /// Writes dh/dx.
  virtual void OutputJacobian(const ExtendedVector& x, ExtendedMatrix& dhdx) const = 0;
};

/// The model of a FixedSizePlant P from its templates EvaluateDynamics,
/// EvaluateDynamicsAndJacobians, EvaluateOutput and EvaluateOutputJacobian instantiated on
/// ExtendedReal (they must be written generic in the scalar type: `using std::sin; sin(x[0])`,
/// no `double` locals). The time is passed to P rounded to double (the templates take a double
/// t; the built-in plants are autonomous). Refers to the plant: valid while it lives.
template <class P>
class FixedSizeExtendedPrecisionModel final : public ExtendedPrecisionModel {
 public:
  /// The model of plant, which must outlive it.
  explicit FixedSizeExtendedPrecisionModel(const P& plant) : plant_(plant) {}

  /// P's compile-time state count kN.
  int state_dimension() const override { return P::kStateDimension; }
  /// P's compile-time input count kK.
  int input_dimension() const override { return P::kInputDimension; }
  /// The plant's output dimension p.
  int output_dimension() const override { return plant_.output_dimension(); }

  void Dynamics(const ExtendedReal& t, const ExtendedVector& x, const ExtendedVector& u,
                ExtendedVector& xdot) const override {
    plant_.EvaluateDynamics(static_cast<double>(t), x, u, xdot);
  }
  void DynamicsAndJacobians(const ExtendedReal& t, const ExtendedVector& x,
                            const ExtendedVector& u, ExtendedVector& xdot, ExtendedMatrix& dfdx,
                            ExtendedMatrix& dfdu) const override {
    plant_.EvaluateDynamicsAndJacobians(static_cast<double>(t), x, u, xdot, dfdx, dfdu);
  }
  void Output(const ExtendedVector& x, ExtendedVector& y) const override {
    plant_.EvaluateOutput(x, y);
  }
  void OutputJacobian(const ExtendedVector& x, ExtendedMatrix& dhdx) const override {
    plant_.EvaluateOutputJacobian(x, dhdx);
  }

 private:
  const P& plant_;
};

/// FixedSizeExtendedPrecisionModel<P> of plant (referenced: must outlive the model). What a
/// FixedSizePlant returns from extended_precision_model().
template <class P>
std::shared_ptr<const ExtendedPrecisionModel> MakeFixedSizeExtendedPrecisionModel(const P& plant) {
  return std::make_shared<const FixedSizeExtendedPrecisionModel<P>>(plant);
}

}  // namespace lookahead
