#include "case_file_text.h"

#include <fstream>
#include <system_error>

#include "lookahead/cases/case_file.h"

namespace lookahead::cases_internal {
namespace {

[[noreturn]] void Refuse(const std::filesystem::path& path, const std::string& message) {
  throw CaseFileError(path.string(), {}, "", message);
}

}  // namespace

void CheckCaseTextSize(std::size_t bytes, const std::string& source_name) {
  if (bytes > kMaxCaseFileBytes) {
    throw CaseFileError(source_name, {}, "",
                        "the case file is larger than the limit of " +
                            std::to_string(kMaxCaseFileBytes) + " bytes (" +
                            std::to_string(bytes) + " bytes)");
  }
}

std::string ReadCaseFileText(const std::filesystem::path& path) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status)) {
    Refuse(path, "cannot read the case file (missing or not readable)");
  }
  if (std::filesystem::is_directory(status)) {
    Refuse(path, "a directory, not a case file (give the path of a .toml file)");
  }
  if (!std::filesystem::is_regular_file(status)) {
    Refuse(path, "not a regular file (a device, FIFO or socket); a case file is read from a "
                 "regular file only");
  }
  CheckCaseTextSize(static_cast<std::size_t>(std::filesystem::file_size(path, error)),
                    path.string());
  std::ifstream in(path, std::ios::binary);
  if (!in) Refuse(path, "cannot read the case file (missing or not readable)");
  // At most one byte beyond the limit, whatever the size said (the file may grow meanwhile).
  std::string text(kMaxCaseFileBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (in.bad()) Refuse(path, "cannot read the case file (a read error)");
  CheckCaseTextSize(text.size(), path.string());
  return text;
}

}  // namespace lookahead::cases_internal
