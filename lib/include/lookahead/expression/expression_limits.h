#pragma once
/// @file
/// The limits every expression plant and expression reference is checked against before GiNaC
/// sees its text (ExpressionError naming the field, the entry and the limit).

namespace lookahead {

/// The deepest nesting an expression may have: open parentheses (a call's too) plus the unary
/// signs inside them, e.g. "-(x1*(1 + sin(x2)))" is 4 deep. GiNaC's parser, and its
/// differentiation, expansion and printing after it, recurse once per level (about 1 KiB of
/// stack each: 6,000 levels overflow the default 8 MiB stack and crash the process); the
/// derivative of a nested product grows with the square of its depth, so 100 levels already
/// take a second to differentiate and compile. Models nest a dozen deep.
inline constexpr int kMaxExpressionNesting = 100;

/// The most states, inputs, outputs (entries of h) or reference entries (r): a plant's
/// Jacobians have n (n + k) + p n entries, each differentiated and compiled when the plant is
/// made (1,000 states take 5 s and 0.3 GB; 10,000 would take hours and 30 GB).
inline constexpr int kMaxExpressionDimension = 1000;

/// The most second derivatives an expression plant computes when it is made: n (n + k)^2 of f
/// plus p n^2 of h (each Hessian entry once and mirrored, differentiated and compiled). A
/// larger plant (e.g. 20 states and 5 inputs have 12,500 + p 400) is made without them:
/// has_second_derivatives() is false and the second-order sensitivities refuse it by name.
inline constexpr int kMaxExpressionSecondDerivatives = 20000;

}  // namespace lookahead
