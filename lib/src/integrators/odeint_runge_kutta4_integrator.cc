// PLACEHOLDER: not yet written.
#include "lookahead/integrators/odeint_runge_kutta4_integrator.h"
