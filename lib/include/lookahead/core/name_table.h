#pragma once
/// @file
/// One table of names per enum: the enum's Parse*, *Name and *Names functions are derived from
/// it, so that a value's name, the list in every message and every front-end's choices (flags,
/// case-file keys, Python keywords) cannot drift apart.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace lookahead {

/// One entry of an enum's name table.
template <typename Enum>
struct NamedValue {
  const char* name;  ///< the name every front-end spells
  Enum value;        ///< the enum value it stands for
};

/// The names of a table, in its order.
template <typename Enum, std::size_t N>
std::vector<std::string> NamesOf(const NamedValue<Enum> (&table)[N]) {
  std::vector<std::string> names;
  for (const NamedValue<Enum>& entry : table) names.emplace_back(entry.name);
  return names;
}

/// The value named `name`.
/// @throws std::invalid_argument `Invalid CONTEXT: FIELD = "name"; must be one of a, b`.
template <typename Enum, std::size_t N>
Enum ParseNamed(const NamedValue<Enum> (&table)[N], const std::string& name,
                const std::string& context, const std::string& field) {
  for (const NamedValue<Enum>& entry : table) {
    if (name == entry.name) return entry.value;
  }
  std::string names;
  for (const NamedValue<Enum>& entry : table) names += (names.empty() ? "" : ", ") + std::string(entry.name);
  throw std::invalid_argument("Invalid " + context + ": " + field + " = \"" + name +
                              "\"; must be one of " + names);
}

/// The name of `value` ("unknown" for a value the table does not hold).
template <typename Enum, std::size_t N>
std::string NameOf(const NamedValue<Enum> (&table)[N], Enum value) {
  for (const NamedValue<Enum>& entry : table) {
    if (entry.value == value) return entry.name;
  }
  return "unknown";
}

}  // namespace lookahead
