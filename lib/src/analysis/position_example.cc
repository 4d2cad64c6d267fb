// PLACEHOLDER: not yet written.
#include "lookahead/analysis/position_example.h"
