#include "section_reader.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lookahead/core/validation.h"

namespace lookahead::cases_internal {
namespace {

std::string Join(const std::vector<std::string>& names) {
  std::string joined;
  for (const std::string& name : names) {
    if (!joined.empty()) joined += ", ";
    joined += name;
  }
  return joined;
}

std::string Indexed(const std::string& key, std::size_t index) {
  return key + "[" + std::to_string(index) + "]";
}

bool IsNumber(const TomlNode& node) {
  return node.kind == TomlNode::Kind::kInteger || node.kind == TomlNode::Kind::kFloat;
}

}  // namespace

SectionReader::SectionReader(const TomlNode& table, std::string path, std::string source,
                             PositionLog* log)
    : table_(&table), path_(std::move(path)), source_(std::move(source)), log_(log) {
  if (log_ && !path_.empty()) (*log_)[path_] = table.position;
}

std::string SectionReader::KeyPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

const TomlNode::Member* SectionReader::Member(const std::string& key) const {
  for (const TomlNode::Member& member : table_->members) {
    if (member.key == key) return &member;
  }
  return nullptr;
}

bool SectionReader::Has(const std::string& key) const { return Member(key) != nullptr; }

void SectionReader::Log(const std::string& key, const TomlNode& node) {
  if (std::find(read_.begin(), read_.end(), key) == read_.end()) read_.push_back(key);
  if (log_) (*log_)[KeyPath(key)] = node.position;
}

const TomlNode* SectionReader::Find(const std::string& key) {
  const TomlNode::Member* member = Member(key);
  if (!member) return nullptr;
  Log(key, member->value);
  return &member->value;
}

const TomlNode& SectionReader::Require(const std::string& key) {
  const TomlNode* node = Find(key);
  if (!node) {
    const std::string where = path_.empty() ? "the file" : "[" + path_ + "]";
    throw CaseFileError(source_, table_->position, KeyPath(key),
                        "missing required key in " + where);
  }
  return *node;
}

void SectionReader::Fail(const TomlNode& node, const std::string& key,
                         const std::string& message) const {
  throw CaseFileError(source_, node.position, KeyPath(key), message);
}

void SectionReader::FailAt(const std::string& key, const std::string& message) const {
  const TomlNode::Member* member = Member(key);
  throw CaseFileError(source_, member ? member->value.position : table_->position, KeyPath(key),
                      message);
}

void SectionReader::Refuse(const std::string& key, const std::string& why) const {
  if (Has(key)) FailAt(key, "not a setting of this case: " + why);
}

double SectionReader::NumberAt(const TomlNode& node, const std::string& key) const {
  if (!IsNumber(node)) {
    Fail(node, key, std::string("wrong type: ") + KindName(node.kind) + "; must be a number");
  }
  const double value =
      node.kind == TomlNode::Kind::kInteger ? static_cast<double>(node.integer) : node.number;
  if (!std::isfinite(value)) Fail(node, key, FormatNumber(value) + " is not a finite number");
  return value;
}

double SectionReader::Number(const std::string& key) { return NumberAt(Require(key), key); }

double SectionReader::Number(const std::string& key, double fallback) {
  return OptionalNumber(key).value_or(fallback);
}

std::optional<double> SectionReader::OptionalNumber(const std::string& key) {
  const TomlNode* node = Find(key);
  if (!node) return std::nullopt;
  return NumberAt(*node, key);
}

std::optional<long> SectionReader::OptionalLong(const std::string& key, long min, long max) {
  const TomlNode* node = Find(key);
  if (!node) return std::nullopt;
  if (node->kind != TomlNode::Kind::kInteger) {
    Fail(*node, key, std::string("wrong type: ") + KindName(node->kind) + "; must be an integer");
  }
  if (node->integer < min || node->integer > max) {
    Fail(*node, key, std::to_string(node->integer) + " is out of range; must be >= " +
                         std::to_string(min) + " and <= " + std::to_string(max));
  }
  return static_cast<long>(node->integer);
}

std::optional<int> SectionReader::OptionalInteger(const std::string& key, int min, int max) {
  const std::optional<long> value = OptionalLong(key, min, max);
  if (!value) return std::nullopt;
  return static_cast<int>(*value);
}

std::optional<std::string> SectionReader::OptionalString(const std::string& key) {
  const TomlNode* node = Find(key);
  if (!node) return std::nullopt;
  if (node->kind != TomlNode::Kind::kString) {
    Fail(*node, key, std::string("wrong type: ") + KindName(node->kind) + "; must be a string");
  }
  return node->text;
}

std::string SectionReader::String(const std::string& key) {
  Require(key);
  return *OptionalString(key);
}

std::optional<std::string> SectionReader::OptionalChoice(const std::string& key,
                                                         const std::vector<std::string>& valid) {
  const std::optional<std::string> value = OptionalString(key);
  if (value && std::find(valid.begin(), valid.end(), *value) == valid.end()) {
    FailAt(key, "\"" + *value + "\" is not one of " + Join(valid));
  }
  return value;
}

std::string SectionReader::Choice(const std::string& key, const std::vector<std::string>& valid) {
  Require(key);
  return *OptionalChoice(key, valid);
}

std::optional<bool> SectionReader::OptionalBoolean(const std::string& key) {
  const TomlNode* node = Find(key);
  if (!node) return std::nullopt;
  if (node->kind != TomlNode::Kind::kBoolean) {
    Fail(*node, key, std::string("wrong type: ") + KindName(node->kind) + "; must be a boolean");
  }
  return node->boolean;
}

Vector SectionReader::VectorAt(const TomlNode& node, const std::string& key, int size) const {
  if (node.kind != TomlNode::Kind::kArray) {
    Fail(node, key, std::string("wrong type: ") + KindName(node.kind) +
                        "; must be an array of numbers");
  }
  if (size >= 0 && static_cast<int>(node.items.size()) != size) {
    Fail(node, key, "wrong dimension: " + std::to_string(node.items.size()) +
                        " entries; must be " + std::to_string(size));
  }
  if (node.items.empty()) Fail(node, key, "empty array; must have at least one number");
  Vector value(static_cast<Eigen::Index>(node.items.size()));
  for (std::size_t i = 0; i < node.items.size(); ++i) {
    value(static_cast<Eigen::Index>(i)) = NumberAt(node.items[i], Indexed(key, i));
  }
  return value;
}

Vector SectionReader::VectorOf(const std::string& key, int size) {
  return VectorAt(Require(key), key, size);
}

std::optional<Vector> SectionReader::OptionalVector(const std::string& key, int size) {
  const TomlNode* node = Find(key);
  if (!node) return std::nullopt;
  return VectorAt(*node, key, size);
}

Vector SectionReader::NumberOrVector(const std::string& key, int size) {
  const TomlNode& node = Require(key);
  if (IsNumber(node)) return Vector::Constant(size, NumberAt(node, key));
  return VectorAt(node, key, size);
}

std::optional<Matrix> SectionReader::OptionalMatrix(const std::string& key, int rows, int cols) {
  const TomlNode* node = Find(key);
  if (!node) return std::nullopt;
  if (node->kind != TomlNode::Kind::kArray || node->items.empty()) {
    Fail(*node, key, "must be a non-empty array of rows, e.g. [[0, 1], [-1, 0]]");
  }
  if (rows >= 0 && static_cast<int>(node->items.size()) != rows) {
    Fail(*node, key, "wrong dimension: " + std::to_string(node->items.size()) +
                         " rows; must be " + std::to_string(rows));
  }
  const TomlNode& first = node->items.front();
  const int width = first.kind == TomlNode::Kind::kArray ? static_cast<int>(first.items.size())
                                                         : -1;
  if (cols >= 0 && width >= 0 && width != cols) {
    Fail(first, Indexed(key, 0), "wrong dimension: " + std::to_string(width) +
                                     " columns; must be " + std::to_string(cols));
  }
  Matrix value(static_cast<Eigen::Index>(node->items.size()), std::max(width, 1));
  for (std::size_t i = 0; i < node->items.size(); ++i) {
    const TomlNode& row = node->items[i];
    if (row.kind != TomlNode::Kind::kArray) {
      Fail(row, Indexed(key, i), std::string("wrong type: ") + KindName(row.kind) +
                                     "; a matrix row must be an array of numbers");
    }
    value.row(static_cast<Eigen::Index>(i)) = VectorAt(row, Indexed(key, i), width).transpose();
  }
  return value;
}

Matrix SectionReader::MatrixOf(const std::string& key, int rows, int cols) {
  Require(key);
  return *OptionalMatrix(key, rows, cols);
}

std::vector<std::string> SectionReader::Strings(const std::string& key) {
  const TomlNode& node = Require(key);
  if (node.kind != TomlNode::Kind::kArray || node.items.empty()) {
    Fail(node, key, "must be a non-empty array of strings");
  }
  std::vector<std::string> values;
  for (std::size_t i = 0; i < node.items.size(); ++i) {
    const TomlNode& item = node.items[i];
    if (item.kind != TomlNode::Kind::kString) {
      Fail(item, Indexed(key, i),
           std::string("wrong type: ") + KindName(item.kind) + "; must be a string");
    }
    values.push_back(item.text);
  }
  return values;
}

std::optional<SectionReader> SectionReader::OptionalTable(const std::string& key) {
  const TomlNode* node = Find(key);
  if (!node) return std::nullopt;
  if (node->kind != TomlNode::Kind::kTable) {
    Fail(*node, key, std::string("wrong type: ") + KindName(node->kind) + "; must be a table");
  }
  return SectionReader(*node, KeyPath(key), source_, log_);
}

SectionReader SectionReader::Table(const std::string& key) {
  Require(key);
  return *OptionalTable(key);
}

std::vector<SectionReader> SectionReader::Tables(const std::string& key) {
  const TomlNode& node = Require(key);
  if (node.kind != TomlNode::Kind::kArray || node.items.empty()) {
    Fail(node, key, "must be a non-empty array of tables ([[" + KeyPath(key) + "]])");
  }
  std::vector<SectionReader> tables;
  for (std::size_t i = 0; i < node.items.size(); ++i) {
    const TomlNode& item = node.items[i];
    if (item.kind != TomlNode::Kind::kTable) {
      Fail(item, Indexed(key, i), std::string("wrong type: ") + KindName(item.kind) +
                                      "; must be a table");
    }
    tables.emplace_back(item, KeyPath(Indexed(key, i)), source_, log_);
  }
  return tables;
}

void SectionReader::Finish(const std::vector<std::string>& known) const {
  for (const TomlNode::Member& member : table_->members) {
    if (std::find(read_.begin(), read_.end(), member.key) != read_.end()) continue;
    const bool is_known = std::find(known.begin(), known.end(), member.key) != known.end();
    const std::string where = path_.empty() ? "at the top level" : "in [" + path_ + "]";
    throw CaseFileError(source_, member.key_position, KeyPath(member.key),
                        is_known ? "not a setting of this case (" + where + ")"
                                 : "unknown key " + where + "; the keys are: " + Join(known));
  }
}

}  // namespace lookahead::cases_internal
