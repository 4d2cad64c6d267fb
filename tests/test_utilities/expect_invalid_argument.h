#pragma once
/// @file
/// Expects a call to throw std::invalid_argument whose message names a fragment.

#include <functional>
#include <string>

namespace lookahead::test {

/// A GoogleTest failure unless call() throws std::invalid_argument with `fragment` in what().
void ExpectInvalidArgument(const std::function<void()>& call, const std::string& fragment);

}  // namespace lookahead::test
