#pragma once
// Private to lookahead_expression and lookahead_codegen: the fixed-step lookahead with its exact
// discrete sensitivities as C text, written once. The generated controller (codegen) puts it
// into its lookahead; the evaluator "compiled" (compiled_plant.h) puts it into the plant's
// shared object as one function per run, so a whole lookahead is one call with the plant's
// functions inlined (no call through a pointer per stage).
//
// The arithmetic is the one of lookahead/kernels/fixed_step_kernels.h, operation for operation
// in the same order (the slope's sums, x + a z, the RK4 combination, the grid's times), so with
// -ffp-contract=off the C writes what the library's loop writes.
//
// Tokens (replaced by the caller): $P the prefix of the names, $R the real type, LIT(v) a
// literal of that type, $STEPS the step count (a literal or a variable). Names the text expects:
// $P_N, $P_K, $P_M (states, inputs, columns of W), a $P_workspace* ws with the arrays xi, stage,
// k1..k4 (n), W, stage_W, K1..K4 (n x M row-major), dfdx (n x n), dfdu (n x k) (row-major), and
// $P_plant_f_and_jacobians(t, x, u, xdot, dfdx, dfdu) with row-major Jacobians.

#include <string>

namespace lookahead::expression_internal {

/// static $P_slope(K, dfdx, W, dfdu): K = df/dx W + [0 | df/du].
extern const char* const kFixedStepCSlope;
/// static $P_set_sum_scaled and $P_add_rk4 (needed by the RK4 step).
extern const char* const kFixedStepCRk4Helpers;
/// One Euler step of xi and W (t, h, u, ws and int a in scope).
extern const char* const kFixedStepCEulerStep;
/// One RK4 step of xi and W (t, h, u and ws in scope).
extern const char* const kFixedStepCRk4Step;

/// The loop over the grid t_i = t0 + i step (the last time t1 exactly), W_0 = [I |] 0, with
/// step_body (kFixedStepCEulerStep or kFixedStepCRk4Step) as its body. Expects in scope: ws,
/// $R t0, t1, step, const $R* x (the initial state), const $R* u, long i and int a.
std::string FixedStepCLoop(const std::string& step_body);

/// The C of the whole-run kernels for the evaluator "compiled", double precision: for M = k
/// (dx/du alone) and M = n + k (with dx/dx0),
///   void PREFIX_run_u(int rk4, long steps, double t0, double t1, double step,
///                     const double* u, double* x, double* dx_du, long ld_du)
///   void PREFIX_run_xu(int rk4, long steps, double t0, double t1, double step,
///                      const double* u, double* x, double* dx_dx0, long ld_x0,
///                      double* dx_du, long ld_du)
/// (x in and out; the sensitivities written column-major with leading dimensions ld_*),
/// calling plant_prefix_f_and_jacobians, a static row-major function of the same source.
std::string FixedStepKernelC(const std::string& prefix, const std::string& plant_prefix, int n,
                             int k);

}  // namespace lookahead::expression_internal
