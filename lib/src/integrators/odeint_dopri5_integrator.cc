// PLACEHOLDER: not yet written.
#include "lookahead/integrators/odeint_dopri5_integrator.h"
