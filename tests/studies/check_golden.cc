// check_golden SUMMARY.json GOLDEN.json
//
// Compares a study's summary.json with golden values kept in data/golden/. The golden file is
//   {"study": "<name>", "values": [{"case": "<label>", "key": "metrics.error_integral",
//     "value": 1.056, "rel_tol": 1e-6, "abs_tol": 0, "why": "<where the value comes from>"}]}
// "key" is a dotted path inside the case object (a case is looked up by its "label"; a "case"
// of "" means the summary's root). Booleans and strings compare exactly, numbers within
// max(abs_tol, rel_tol * |value|). Prints one line per value and exits 1 on any mismatch,
// 2 on unreadable input.
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace {

const nlohmann::json* Find(const nlohmann::json& root, const std::string& dotted) {
  const nlohmann::json* node = &root;
  std::stringstream path(dotted);
  std::string part;
  while (std::getline(path, part, '.')) {
    if (node->is_array()) {
      const std::size_t index = std::stoul(part);
      if (index >= node->size()) return nullptr;
      node = &(*node)[index];
    } else if (node->is_object() && node->contains(part)) {
      node = &(*node)[part];
    } else {
      return nullptr;
    }
  }
  return node;
}

const nlohmann::json* FindCase(const nlohmann::json& summary, const std::string& label) {
  if (label.empty()) return &summary;
  if (!summary.contains("cases")) return nullptr;
  for (const auto& c : summary["cases"]) {
    if (c.value("label", "") == label) return &c;
  }
  return nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: check_golden SUMMARY.json GOLDEN.json\n";
    return 2;
  }
  nlohmann::json summary, golden;
  try {
    std::ifstream(argv[1]) >> summary;
    std::ifstream(argv[2]) >> golden;
  } catch (const std::exception& error) {
    std::cerr << "check_golden: cannot read input: " << error.what() << "\n";
    return 2;
  }
  int failures = 0;
  int checked = 0;
  for (const auto& expected : golden.at("values")) {
    const std::string label = expected.value("case", "");
    const std::string key = expected.at("key");
    const nlohmann::json* c = FindCase(summary, label);
    const nlohmann::json* actual = c ? Find(*c, key) : nullptr;
    ++checked;
    if (!actual) {
      std::cout << "MISSING  [" << label << "] " << key << "\n";
      ++failures;
      continue;
    }
    const nlohmann::json& value = expected.at("value");
    bool ok;
    if (value.is_number() && actual->is_number()) {
      const double want = value.get<double>();
      const double got = actual->get<double>();
      const double tolerance =
          std::max(expected.value("abs_tol", 0.0), expected.value("rel_tol", 0.0) * std::abs(want));
      ok = std::abs(got - want) <= tolerance;
      std::cout << (ok ? "ok       [" : "MISMATCH [") << label << "] " << key << " = " << got
                << " (golden " << want << " +- " << tolerance << ")\n";
    } else {
      ok = *actual == value;
      std::cout << (ok ? "ok       [" : "MISMATCH [") << label << "] " << key << " = "
                << actual->dump() << " (golden " << value.dump() << ")\n";
    }
    if (!ok) ++failures;
  }
  std::cout << checked - failures << " passed, " << failures << " failed\n";
  return failures == 0 && checked > 0 ? 0 : 1;
}
