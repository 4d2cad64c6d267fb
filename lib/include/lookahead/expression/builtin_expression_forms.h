#pragma once
/// @file
/// The built-in plants written as expression plants: the same model with the same parameters
/// as an ExpressionPlantSpec, so that a built-in plant gets what expression plants have
/// (GiNaC's symbolic derivatives, code generation from the text). Made into an ExpressionPlant,
/// each equals the compiled plant in f, df/dx, df/du, h and dh/dx to rounding.

#include <optional>

#include "lookahead/expression/expression_plant.h"
#include "lookahead/systems/inverted_pendulum_plant.h"
#include "lookahead/systems/lti_plant.h"
#include "lookahead/systems/quadrotor_plant.h"
#include "lookahead/systems/unicycle_point_ahead_plant.h"

namespace lookahead {

/// x' = A x + B u + d, y = C x of an LtiPlant (the case-file types `lti`, `position` and
/// `single-integrator` are LtiPlants): states x1..xn, inputs u1..uk, a parameter A_i_j, B_i_j,
/// C_i_j or d_i (1-based) for each non-zero entry; zero entries give no term. The spec's name
/// is the plant's. An ExpressionPlant refuses it beyond kMaxExpressionDimension states, inputs
/// or outputs.
ExpressionPlantSpec LtiExpressionForm(const LtiPlant& plant);

/// x1' = x2, x2' = a sin(x1) - b x2 + u, y = x1 (states x1, x2; input u; parameters a, b).
ExpressionPlantSpec InvertedPendulumExpressionForm(const InvertedPendulumPlant& plant);

/// The QuadrotorPlant's model (see there): states px, py, pz, vx, vy, vz, roll, pitch, yaw;
/// inputs F, p, q, r; parameters m, g, d (mass, gravity, drag); y = (px, py, pz, yaw).
ExpressionPlantSpec QuadrotorExpressionForm(const QuadrotorPlant& plant);

/// The point-ahead unicycle without a speed limit: states px, py, theta; inputs ux, uy;
/// parameter l; v = cos(theta) ux + sin(theta) uy, px' = v cos(theta), py' = v sin(theta),
/// theta' = (-sin(theta) ux + cos(theta) uy) / l, y = (px + l cos(theta), py + l sin(theta)).
/// @throws std::invalid_argument naming speed_limit when it is finite (the clipped speed is not
///   smooth and has no exact expression form).
ExpressionPlantSpec UnicyclePointAheadExpressionForm(const UnicyclePointAheadPlant& plant);

/// The expression form of a built-in plant of one of the classes above (by its dynamic type);
/// nullopt for any other plant (expression plants, memoryless plants, a user's own Plant).
/// @throws std::invalid_argument as UnicyclePointAheadExpressionForm.
std::optional<ExpressionPlantSpec> BuiltinExpressionForm(const Plant& plant);

}  // namespace lookahead
