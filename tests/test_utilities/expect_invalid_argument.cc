#include "test_utilities/expect_invalid_argument.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace lookahead::test {

void ExpectInvalidArgument(const std::function<void()>& call, const std::string& fragment) {
  try {
    call();
    ADD_FAILURE() << "no std::invalid_argument thrown; expected one naming '" << fragment << "'";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find(fragment), std::string::npos)
        << "what() = '" << error.what() << "' does not name '" << fragment << "'";
  }
}

}  // namespace lookahead::test
