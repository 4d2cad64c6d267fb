// PLACEHOLDER: not yet written.
#include "lookahead/integrators/runge_kutta4_integrator.h"
