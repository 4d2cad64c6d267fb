#include "toml_document.h"

#include <algorithm>

#include <toml++/toml.h>

namespace lookahead::cases_internal {
namespace {

SourcePosition PositionOf(const toml::source_region& region) {
  return {static_cast<int>(region.begin.line), static_cast<int>(region.begin.column)};
}

bool Before(const SourcePosition& a, const SourcePosition& b) {
  return a.line != b.line ? a.line < b.line : a.column < b.column;
}

TomlNode Convert(const toml::node& node);

TomlNode ConvertTable(const toml::table& table) {
  TomlNode result;
  result.kind = TomlNode::Kind::kTable;
  result.position = PositionOf(table.source());
  for (auto&& [key, value] : table) {
    result.members.push_back({std::string(key.str()), PositionOf(key.source()), Convert(value)});
  }
  // toml++ keeps keys sorted; the file's order is the order people wrote them in.
  std::stable_sort(result.members.begin(), result.members.end(),
                   [](const TomlNode::Member& a, const TomlNode::Member& b) {
                     return Before(a.key_position, b.key_position);
                   });
  return result;
}

TomlNode Convert(const toml::node& node) {
  if (const toml::table* table = node.as_table()) return ConvertTable(*table);
  TomlNode result;
  result.position = PositionOf(node.source());
  if (const toml::array* array = node.as_array()) {
    result.kind = TomlNode::Kind::kArray;
    for (const toml::node& item : *array) result.items.push_back(Convert(item));
  } else if (const auto* text = node.as_string()) {
    result.kind = TomlNode::Kind::kString;
    result.text = text->get();
  } else if (const auto* integer = node.as_integer()) {
    result.kind = TomlNode::Kind::kInteger;
    result.integer = integer->get();
  } else if (const auto* number = node.as_floating_point()) {
    result.kind = TomlNode::Kind::kFloat;
    result.number = number->get();
  } else if (const auto* boolean = node.as_boolean()) {
    result.kind = TomlNode::Kind::kBoolean;
    result.boolean = boolean->get();
  } else {
    result.kind = TomlNode::Kind::kDateTime;
  }
  return result;
}

}  // namespace

const char* KindName(TomlNode::Kind kind) {
  switch (kind) {
    case TomlNode::Kind::kTable: return "table";
    case TomlNode::Kind::kArray: return "array";
    case TomlNode::Kind::kString: return "string";
    case TomlNode::Kind::kInteger: return "integer";
    case TomlNode::Kind::kFloat: return "float";
    case TomlNode::Kind::kBoolean: return "boolean";
    case TomlNode::Kind::kDateTime: return "date/time";
  }
  return "value";
}

TomlNode ParseTomlDocument(std::string_view text, const std::string& source_name) {
  try {
    const toml::table root = toml::parse(text, source_name);
    TomlNode document = ConvertTable(root);
    document.position = {1, 1};
    return document;
  } catch (const toml::parse_error& error) {
    throw CaseFileError(source_name, PositionOf(error.source()), "",
                        "TOML syntax error: " + std::string(error.description()));
  }
}

}  // namespace lookahead::cases_internal
