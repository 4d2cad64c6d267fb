// The extended-precision models of the built-in plants (one of the two files of the library
// that instantiate Boost.Multiprecision; the other is integrators/reference_mp_integrator.cc).
#include "lookahead/systems/extended_precision_model.h"

#include <memory>

#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"

namespace lookahead {
namespace {

// x' = A x + B u + d, y = C x with the plant's matrices converted exactly to ExtendedReal
// (held by value: the model does not refer to the plant).
class LtiExtendedPrecisionModel final : public ExtendedPrecisionModel {
 public:
  explicit LtiExtendedPrecisionModel(const LtiPlant& plant)
      : A_(ToExtendedMatrix(plant.A())),
        B_(ToExtendedMatrix(plant.B())),
        C_(ToExtendedMatrix(plant.C())),
        d_(ToExtendedVector(plant.d())) {}

  int state_dimension() const override { return static_cast<int>(A_.rows()); }
  int input_dimension() const override { return static_cast<int>(B_.cols()); }
  int output_dimension() const override { return static_cast<int>(C_.rows()); }

  void Dynamics(const ExtendedReal& /*t*/, const ExtendedVector& x, const ExtendedVector& u,
                ExtendedVector& xdot) const override {
    xdot = A_ * x + d_;
    if (B_.cols() > 0) xdot += B_ * u;
  }
  void DynamicsAndJacobians(const ExtendedReal& t, const ExtendedVector& x,
                            const ExtendedVector& u, ExtendedVector& xdot, ExtendedMatrix& dfdx,
                            ExtendedMatrix& dfdu) const override {
    Dynamics(t, x, u, xdot);
    dfdx = A_;
    dfdu = B_;
  }
  void Output(const ExtendedVector& x, ExtendedVector& y) const override { y = C_ * x; }
  void OutputJacobian(const ExtendedVector& /*x*/, ExtendedMatrix& dhdx) const override {
    dhdx = C_;
  }

 private:
  ExtendedMatrix A_;
  ExtendedMatrix B_;
  ExtendedMatrix C_;
  ExtendedVector d_;
};

}  // namespace

std::shared_ptr<const ExtendedPrecisionModel> InvertedPendulumPlant::extended_precision_model()
    const {
  return MakeFixedSizeExtendedPrecisionModel(*this);
}

std::shared_ptr<const ExtendedPrecisionModel> LtiPlant::extended_precision_model() const {
  return std::make_shared<const LtiExtendedPrecisionModel>(*this);
}

}  // namespace lookahead
