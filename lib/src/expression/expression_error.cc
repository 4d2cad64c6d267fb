#include "lookahead/expression/expression_error.h"

#include <utility>

namespace lookahead {

ExpressionError::ExpressionError(const std::string& message, std::string field, int index,
                                 std::string symbol)
    : std::invalid_argument(message),
      field_(std::move(field)),
      index_(index),
      symbol_(std::move(symbol)) {}

}  // namespace lookahead
