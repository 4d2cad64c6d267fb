#pragma once
/// @file
/// The loops of forward Euler and classical RK4 with the exact sensitivities of their discrete
/// maps, written once as templates over an evaluator, the way f and its Jacobians are called:
///   - EulerIntegrator and RungeKutta4Integrator run them through an OdeSystem's virtual
///     functions, with compile-time sizes for n <= 4 states and k <= 2 inputs;
///   - a FixedSizePlant runs them on its own inline functions (InlineEvaluator), so there is no
///     virtual call per stage and the state and sensitivities stay in registers.
///
/// An evaluator F provides
///   F::ReadView(v), F::WriteView(v), F::WriteMatrixView(m): the argument types its functions
///     take for the kernel's storage (built once per run, outside the loop);
///   F::Dynamics(t, x, u, xdot) and F::DynamicsAndJacobians(t, x, u, xdot, dfdx, dfdu).
///
/// Sensitivities: W has M columns, either W = [dx/dx0 | dx/du] (M = n + k, W_0 = [I | 0]) or
/// W = dx/du alone (M = k, W_0 = 0); each stage adds df/dx W + [0 | df/du].

#include <Eigen/Core>

#include "lookahead/kernels/fixed_step_grid.h"
#include "lookahead/kernels/fixed_step_run.h"

// The kernels are inlined into the function that owns their storage (RunFixedSize), so that
// fixed-size storage is local there. Measured on the pendulum: the compiled route is as fast
// either way (GCC inlines it anyway), the virtual route's RK4 step takes 113 ns instead of about
// 140 ns.
#if defined(__GNUC__)
/// Forces a kernel inline into its caller (GCC, Clang); undefined at the end of this header.
#define LOOKAHEAD_KERNEL_INLINE __attribute__((always_inline)) inline
#else
/// A kernel declared inline (other compilers than GCC and Clang); undefined at the end of this
/// header.
#define LOOKAHEAD_KERNEL_INLINE inline
#endif

/// The loops of forward Euler and classical RK4 with their sensitivities, templates over an
/// evaluator (see the file's description).
namespace lookahead::fixed_step {

/// a + b, or Eigen::Dynamic when either is.
constexpr int SumOfSizes(int a, int b) {
  return a == Eigen::Dynamic || b == Eigen::Dynamic ? Eigen::Dynamic : a + b;
}

/// State storage of both schemes (Euler uses x and k1): fixed-size for kN > 0, dynamic for
/// Eigen::Dynamic (resized once, then reused).
template <int kN>
struct StateStages {
  /// A state-sized vector: kN entries, or dynamic.
  using StateVector = Eigen::Matrix<double, kN, 1>;
  /// The state x, the stage argument (x + a h k_j) and the four stage slopes k1..k4 of f.
  ///@{
  StateVector x, stage, k1, k2, k3, k4;
  ///@}

  /// Sizes every vector to n entries (for kN = Eigen::Dynamic).
  void Resize(Eigen::Index n) {
    for (StateVector* v : {&x, &stage, &k1, &k2, &k3, &k4}) v->resize(n);
  }
};

/// Sensitivity storage with kM columns (kK for dx/du alone, kN + kK with dx/dx0).
template <int kN, int kK, int kM>
struct SensitivityStages {
  /// An n x M sensitivity matrix, M = kM columns.
  using SensitivityMatrix = Eigen::Matrix<double, kN, kM>;
  /// df/dx at the current stage, n x n.
  Eigen::Matrix<double, kN, kN> dfdx;
  /// df/du at the current stage, n x k.
  Eigen::Matrix<double, kN, kK> dfdu;
  /// The sensitivity W, the stage argument (W + a h K_j) and the four stage slopes K1..K4 of the
  /// variational equation.
  ///@{
  SensitivityMatrix W, stage_W, K1, K2, K3, K4;
  ///@}

  /// Sizes the Jacobians to n x n and n x k and every sensitivity matrix to n x m.
  void Resize(Eigen::Index n, Eigen::Index k, Eigen::Index m) {
    dfdx.resize(n, n);
    dfdu.resize(n, k);
    for (SensitivityMatrix* w : {&W, &stage_W, &K1, &K2, &K3, &K4}) w->resize(n, m);
  }
};

/// Calls a model's inline template functions EvaluateDynamics(t, x, u, xdot) and
/// EvaluateDynamicsAndJacobians(t, x, u, xdot, dfdx, dfdu) on the kernel's own storage.
template <class Model>
class InlineEvaluator {
 public:
  /// Evaluates model, which must outlive the evaluator.
  explicit InlineEvaluator(const Model& model) : model_(model) {}

  /// The vector itself: the model's functions take the kernel's storage as it is.
  template <class V>
  const V& ReadView(const V& v) const { return v; }
  /// The vector itself, to be written.
  template <class V>
  V& WriteView(V& v) const { return v; }
  /// The matrix itself, to be written.
  template <class M>
  M& WriteMatrixView(M& m) const { return m; }

  /// xdot = f(t, x, u) by the model's EvaluateDynamics.
  template <class X, class U, class Xdot>
  void Dynamics(double t, const X& x, const U& u, Xdot& xdot) const {
    model_.EvaluateDynamics(t, x, u, xdot);
  }
  /// xdot = f(t, x, u), dfdx = df/dx and dfdu = df/du by the model's EvaluateDynamicsAndJacobians.
  template <class X, class U, class Xdot, class DfDx, class DfDu>
  void DynamicsAndJacobians(double t, const X& x, const U& u, Xdot& xdot, DfDx& dfdx,
                            DfDu& dfdu) const {
    model_.EvaluateDynamicsAndJacobians(t, x, u, xdot, dfdx, dfdu);
  }

 private:
  const Model& model_;
};

// The arithmetic inside the loops is written coefficient by coefficient, not as Eigen
// expressions: on the small fixed sizes of the fast path the compiler then unrolls it and keeps
// the state in registers. Eigen's 2-wide packets would read back, as one packet, values the
// model has just written entry by entry (a store-forwarding stall per stage) and shuffle scalars
// in and out; measured on the pendulum lookahead, that alone made it 1.9 times slower.

/// y = x + a z.
template <class Y, class X, class Z>
LOOKAHEAD_KERNEL_INLINE void SetSumScaled(Y& y, const X& x, double a, const Z& z) {
  for (Eigen::Index i = 0; i < y.size(); ++i) y.coeffRef(i) = x.coeff(i) + a * z.coeff(i);
}

/// y += a z.
template <class Y, class Z>
LOOKAHEAD_KERNEL_INLINE void AddScaled(Y& y, double a, const Z& z) {
  for (Eigen::Index i = 0; i < y.size(); ++i) y.coeffRef(i) += a * z.coeff(i);
}

/// y += a (z1 + 2 z2 + 2 z3 + z4), the RK4 combination of the stage slopes.
template <class Y, class Z>
LOOKAHEAD_KERNEL_INLINE void AddRk4Combination(Y& y, double a, const Z& z1, const Z& z2,
                                               const Z& z3, const Z& z4) {
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    y.coeffRef(i) += a * (z1.coeff(i) + 2.0 * z2.coeff(i) + 2.0 * z3.coeff(i) + z4.coeff(i));
  }
}

/// K = df/dx W + [0 | df/du]: coefficient by coefficient for compile-time sizes, Eigen's product
/// for dynamic sizes (large n, where blocking pays).
template <class Slope, class JacobianX, class Sensitivity, class JacobianU>
LOOKAHEAD_KERNEL_INLINE void SetSensitivitySlope(Slope& K, const JacobianX& dfdx,
                                                 const Sensitivity& W, const JacobianU& dfdu) {
  const Eigen::Index m = W.cols();
  const Eigen::Index k = dfdu.cols();
  if constexpr (Sensitivity::SizeAtCompileTime == Eigen::Dynamic ||
                JacobianU::SizeAtCompileTime == Eigen::Dynamic) {
    K.noalias() = dfdx * W;
    K.rightCols(k) += dfdu;
  } else {
    const Eigen::Index n = W.rows();
    for (Eigen::Index j = 0; j < m; ++j) {
      for (Eigen::Index r = 0; r < n; ++r) {
        double sum = dfdx.coeff(r, 0) * W.coeff(0, j);
        for (Eigen::Index l = 1; l < n; ++l) sum += dfdx.coeff(r, l) * W.coeff(l, j);
        if (j >= m - k) sum += dfdu.coeff(r, j - (m - k));
        K.coeffRef(r, j) = sum;
      }
    }
  }
}

/// x_{i+1} = x_i + h f(t_i, x_i, u) over the grid, x in s.x.
template <class F, class Input, int kN>
LOOKAHEAD_KERNEL_INLINE void EulerSteps(const F& f, const FixedStepGrid& grid, const Input& u,
                                        StateStages<kN>& s) {
  auto&& x = f.ReadView(s.x);
  auto&& rate = f.WriteView(s.k1);
  const std::int64_t steps = grid.step_count();
  for (std::int64_t i = 0; i < steps; ++i) {
    const double t = grid.time(i);
    f.Dynamics(t, x, u, rate);
    AddScaled(s.x, grid.time(i + 1) - t, s.k1);
  }
}

/// RK4 over the grid, x in s.x.
template <class F, class Input, int kN>
LOOKAHEAD_KERNEL_INLINE void Rk4Steps(const F& f, const FixedStepGrid& grid, const Input& u,
                                      StateStages<kN>& s) {
  auto&& x = f.ReadView(s.x);
  auto&& stage = f.ReadView(s.stage);
  auto&& k1 = f.WriteView(s.k1);
  auto&& k2 = f.WriteView(s.k2);
  auto&& k3 = f.WriteView(s.k3);
  auto&& k4 = f.WriteView(s.k4);
  const std::int64_t steps = grid.step_count();
  for (std::int64_t i = 0; i < steps; ++i) {
    const double t = grid.time(i);
    const double h = grid.time(i + 1) - t;
    const double half = 0.5 * h;
    f.Dynamics(t, x, u, k1);
    SetSumScaled(s.stage, s.x, half, s.k1);
    f.Dynamics(t + half, stage, u, k2);
    SetSumScaled(s.stage, s.x, half, s.k2);
    f.Dynamics(t + half, stage, u, k3);
    SetSumScaled(s.stage, s.x, h, s.k3);
    f.Dynamics(t + h, stage, u, k4);
    AddRk4Combination(s.x, h / 6.0, s.k1, s.k2, s.k3, s.k4);
  }
}

/// W_0: [I | 0] when W carries dx/dx0 (more than k columns), else 0.
template <int kN, int kK, int kM>
LOOKAHEAD_KERNEL_INLINE void SetInitialSensitivity(SensitivityStages<kN, kK, kM>& w) {
  w.W.setZero();
  if (w.W.cols() > w.dfdu.cols()) w.W.leftCols(w.W.rows()).setIdentity();
}

/// Euler with W_{i+1} = W_i + h (df/dx W_i + [0 | df/du]), the state and both Jacobians from
/// one DynamicsAndJacobians per step.
template <class F, class Input, int kN, int kK, int kM>
LOOKAHEAD_KERNEL_INLINE void EulerSensitivitySteps(const F& f, const FixedStepGrid& grid,
                                                   const Input& u, StateStages<kN>& s,
                                                   SensitivityStages<kN, kK, kM>& w) {
  SetInitialSensitivity(w);
  auto&& x = f.ReadView(s.x);
  auto&& rate = f.WriteView(s.k1);
  auto&& dfdx = f.WriteMatrixView(w.dfdx);
  auto&& dfdu = f.WriteMatrixView(w.dfdu);
  const std::int64_t steps = grid.step_count();
  for (std::int64_t i = 0; i < steps; ++i) {
    const double t = grid.time(i);
    const double h = grid.time(i + 1) - t;
    f.DynamicsAndJacobians(t, x, u, rate, dfdx, dfdu);
    SetSensitivitySlope(w.K1, w.dfdx, w.W, w.dfdu);
    AddScaled(s.x, h, s.k1);
    AddScaled(w.W, h, w.K1);
  }
}

/// RK4 with the variational equation stepped by the same tableau: stage j has
/// K_j = df/dx(X_j) W_j + [0 | df/du(X_j)], X_j and W_j built like the state's stages.
template <class F, class Input, int kN, int kK, int kM>
LOOKAHEAD_KERNEL_INLINE void Rk4SensitivitySteps(const F& f, const FixedStepGrid& grid,
                                                 const Input& u, StateStages<kN>& s,
                                                 SensitivityStages<kN, kK, kM>& w) {
  SetInitialSensitivity(w);
  auto&& x = f.ReadView(s.x);
  auto&& stage = f.ReadView(s.stage);
  auto&& k1 = f.WriteView(s.k1);
  auto&& k2 = f.WriteView(s.k2);
  auto&& k3 = f.WriteView(s.k3);
  auto&& k4 = f.WriteView(s.k4);
  auto&& dfdx = f.WriteMatrixView(w.dfdx);
  auto&& dfdu = f.WriteMatrixView(w.dfdu);
  const std::int64_t steps = grid.step_count();
  for (std::int64_t i = 0; i < steps; ++i) {
    const double t = grid.time(i);
    const double h = grid.time(i + 1) - t;
    const double half = 0.5 * h;
    f.DynamicsAndJacobians(t, x, u, k1, dfdx, dfdu);
    SetSensitivitySlope(w.K1, w.dfdx, w.W, w.dfdu);
    SetSumScaled(s.stage, s.x, half, s.k1);
    SetSumScaled(w.stage_W, w.W, half, w.K1);
    f.DynamicsAndJacobians(t + half, stage, u, k2, dfdx, dfdu);
    SetSensitivitySlope(w.K2, w.dfdx, w.stage_W, w.dfdu);
    SetSumScaled(s.stage, s.x, half, s.k2);
    SetSumScaled(w.stage_W, w.W, half, w.K2);
    f.DynamicsAndJacobians(t + half, stage, u, k3, dfdx, dfdu);
    SetSensitivitySlope(w.K3, w.dfdx, w.stage_W, w.dfdu);
    SetSumScaled(s.stage, s.x, h, s.k3);
    SetSumScaled(w.stage_W, w.W, h, w.K3);
    f.DynamicsAndJacobians(t + h, stage, u, k4, dfdx, dfdu);
    SetSensitivitySlope(w.K4, w.dfdx, w.stage_W, w.dfdu);
    AddRk4Combination(s.x, h / 6.0, s.k1, s.k2, s.k3, s.k4);
    AddRk4Combination(w.W, h / 6.0, w.K1, w.K2, w.K3, w.K4);
  }
}

/// Runs run.scheme without sensitivities on the storage s.
template <class F, class Input, int kN>
LOOKAHEAD_KERNEL_INLINE void RunState(const F& f, const FixedStepRun& run, const Input& u,
                                      StateStages<kN>& s) {
  s.x = *run.x;
  if (run.scheme == FixedStepScheme::kEuler) {
    EulerSteps(f, *run.grid, u, s);
  } else {
    Rk4Steps(f, *run.grid, u, s);
  }
  *run.x = s.x;
}

/// Runs run.scheme with the sensitivities on the storage s, w (w has k columns when dx_dx0 is
/// not asked for, n + k when it is) and writes those asked for.
template <class F, class Input, int kN, int kK, int kM>
LOOKAHEAD_KERNEL_INLINE void RunWithSensitivities(const F& f, const FixedStepRun& run,
                                                  const Input& u, StateStages<kN>& s,
                                                  SensitivityStages<kN, kK, kM>& w) {
  s.x = *run.x;
  if (run.scheme == FixedStepScheme::kEuler) {
    EulerSensitivitySteps(f, *run.grid, u, s, w);
  } else {
    Rk4SensitivitySteps(f, *run.grid, u, s, w);
  }
  *run.x = s.x;
  if (run.dx_dx0 != nullptr) *run.dx_dx0 = w.W.leftCols(s.x.size());
  *run.dx_du = w.W.template rightCols<kK>(w.dfdu.cols());
}

/// Runs run with storage of compile-time size on the stack: kN states (sensitivities not asked
/// for, so the input size does not matter).
template <int kN, class F, class Input>
void RunStateFixedSize(const F& f, const FixedStepRun& run, const Input& u) {
  StateStages<kN> s;
  RunState(f, run, u, s);
}

/// Runs run with storage of compile-time size on the stack: kN states, kK inputs.
template <int kN, int kK, class F, class Input>
void RunFixedSize(const F& f, const FixedStepRun& run, const Input& u) {
  StateStages<kN> s;
  if (run.dx_du == nullptr) {
    RunState(f, run, u, s);
  } else if (run.dx_dx0 == nullptr) {
    SensitivityStages<kN, kK, kK> w;
    RunWithSensitivities(f, run, u, s, w);
  } else {
    SensitivityStages<kN, kK, SumOfSizes(kN, kK)> w;
    RunWithSensitivities(f, run, u, s, w);
  }
}

}  // namespace lookahead::fixed_step

#undef LOOKAHEAD_KERNEL_INLINE
