// PLACEHOLDER: not yet written.
#include "lookahead/integrators/euler_integrator.h"
