#include "lookahead/io/json_summary.h"

#include <chrono>
#include <cmath>
#include <ctime>
#include <stdexcept>

#include "lookahead/io/atomic_file.h"
#include "lookahead/version.h"

namespace lookahead {

nlohmann::json NumberOrNull(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json();
}

nlohmann::json VectorToJson(const VectorConstRef& vector) {
  nlohmann::json array = nlohmann::json::array();
  for (Eigen::Index i = 0; i < vector.size(); ++i) array.push_back(vector(i));
  return array;
}

nlohmann::json MatrixToJson(const MatrixConstRef& matrix) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < matrix.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < matrix.cols(); ++j) row.push_back(matrix(i, j));
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string CurrentUtcTimestamp() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buffer[32];
  const std::size_t length = std::strftime(buffer, sizeof(buffer), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return std::string(buffer, length);
}

JsonSummary::JsonSummary(std::string study, std::vector<std::string> command_line) {
  root_ = nlohmann::json::object();
  root_["study"] = std::move(study);
  root_["tool"] = "lookahead";
  root_["version"] = LOOKAHEAD_VERSION;
  root_["created_utc"] = CurrentUtcTimestamp();
  root_["command_line"] = std::move(command_line);
  root_["cases"] = nlohmann::json::array();
}

void JsonSummary::AddCase(nlohmann::json case_object) {
  if (!case_object.is_object()) {
    throw std::invalid_argument("Invalid JsonSummary case: type = " +
                                std::string(case_object.type_name()) + "; must be an object");
  }
  root_.at("cases").push_back(std::move(case_object));
}

std::string JsonSummary::Dump() const {
  return root_.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

void JsonSummary::Write(const std::filesystem::path& path) const {
  WriteFileAtomically(path, Dump());
}

}  // namespace lookahead
