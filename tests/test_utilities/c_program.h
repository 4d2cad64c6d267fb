#pragma once
/// @file
/// C source compiled and run by a test: the system's C compiler (the one CMake found,
/// LOOKAHEAD_TEST_C_COMPILER) with the flags generated code must pass, and a program's
/// standard output.

#include <filesystem>
#include <string>

namespace lookahead::test {

/// The flags every generated C file must compile under without a warning.
inline constexpr const char* kStrictCFlags = "-std=c99 -O2 -Wall -Wextra -Wpedantic -Werror";

/// A fresh directory under the test's temporary directory (removed first if present).
std::filesystem::path FreshDirectory(const std::string& name);

/// Writes source to directory/stem.c and compiles it with kStrictCFlags (and extra_flags)
/// into the executable directory/stem, linked with libm; returns its path.
/// @throws std::runtime_error with the compiler's output when it fails
std::filesystem::path CompileCProgram(const std::filesystem::path& directory,
                                      const std::string& stem, const std::string& source,
                                      const std::string& extra_flags = "");

/// Runs program with input on its standard input and returns its standard output.
/// @throws std::runtime_error when it exits with a non-zero status
std::string RunProgram(const std::filesystem::path& program, const std::string& input);

}  // namespace lookahead::test
