#pragma once
// Private to the library: the evaluation tape of an ExpressionPlant (declared a friend in
// expression_plant.h), for the C emitter of lookahead::codegen and the evaluator "compiled".

#include "lookahead/expression/expression_plant.h"
#include "tape.h"
