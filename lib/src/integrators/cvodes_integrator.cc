// PLACEHOLDER: not yet written.
#include "lookahead/integrators/cvodes_integrator.h"
