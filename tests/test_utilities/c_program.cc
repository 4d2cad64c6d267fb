#include "test_utilities/c_program.h"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>

namespace lookahead::test {
namespace {

std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void WriteAll(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

}  // namespace

std::filesystem::path FreshDirectory(const std::string& name) {
  const std::filesystem::path directory = std::filesystem::path(::testing::TempDir()) / name;
  std::filesystem::remove_all(directory);
  std::filesystem::create_directories(directory);
  return directory;
}

std::filesystem::path CompileCProgram(const std::filesystem::path& directory,
                                      const std::string& stem, const std::string& source,
                                      const std::string& extra_flags) {
  const std::filesystem::path c_file = directory / (stem + ".c");
  const std::filesystem::path program = directory / stem;
  const std::filesystem::path log = directory / (stem + ".log");
  WriteAll(c_file, source);
  const std::string command = std::string(LOOKAHEAD_TEST_C_COMPILER) + " " + kStrictCFlags +
                              " " + extra_flags + " -o '" + program.string() + "' '" +
                              c_file.string() + "' -lm > '" + log.string() + "' 2>&1";
  if (std::system(command.c_str()) != 0) {
    throw std::runtime_error("compiling " + c_file.string() + " failed:\n" + ReadAll(log));
  }
  return program;
}

std::string RunProgram(const std::filesystem::path& program, const std::string& input) {
  const std::filesystem::path in = program.string() + ".in";
  const std::filesystem::path out = program.string() + ".out";
  WriteAll(in, input);
  const std::string command =
      "'" + program.string() + "' < '" + in.string() + "' > '" + out.string() + "'";
  if (std::system(command.c_str()) != 0) {
    throw std::runtime_error(program.string() + " failed");
  }
  return ReadAll(out);
}

}  // namespace lookahead::test
