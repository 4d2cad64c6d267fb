#pragma once
/// @file
/// The bytes of a file as a string (empty if it cannot be read), for checking what was written.

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace lookahead::test {

inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace lookahead::test
