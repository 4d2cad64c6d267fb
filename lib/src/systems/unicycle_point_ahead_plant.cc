// PLACEHOLDER: not yet written.
#include "lookahead/systems/unicycle_point_ahead_plant.h"
