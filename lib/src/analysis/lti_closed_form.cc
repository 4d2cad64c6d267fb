// PLACEHOLDER: not yet written.
#include "lookahead/analysis/lti_closed_form.h"
