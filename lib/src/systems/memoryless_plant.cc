// PLACEHOLDER: not yet written.
#include "lookahead/systems/memoryless_plant.h"
