// The settings schema's key table, for the reference docs.
//
// Question: which settings does a closed-loop case have, under which case-file key, flag,
// Python keyword and sweep key, of which type, range, unit and default? The table is
// generated from the schema (CaseSettingsMarkdownTable), never written by hand.
// Run:    settings_table                  the Markdown table on stdout
//         settings_table --check FILE     exit 1 unless FILE's table (between the lines
//                                         <!-- settings-table --> and <!-- /settings-table -->)
//                                         equals the generated one (the docs test)
//         settings_table --write FILE     replaces FILE's table by the generated one
// Writes: nothing but stdout, or FILE with --write. Exit 2 on a usage error (an unknown flag,
//         a FILE that cannot be read or has not the two marker lines) before anything is written.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

#include "lookahead/simulation/case_settings.h"

namespace {

constexpr const char* kBegin = "<!-- settings-table -->\n";
constexpr const char* kEnd = "<!-- /settings-table -->";

struct Page {
  std::string text;
  std::size_t table_begin = 0;  // after the opening marker's line
  std::size_t table_end = 0;    // at the closing marker
};

// The page and where its table is; false (with a message) when it cannot be read or has no
// markers.
bool ReadPage(const std::string& path, Page& page) {
  std::ifstream in(path);
  if (!in) {
    std::cerr << "settings_table: " << path << ": cannot be read\n";
    return false;
  }
  std::ostringstream text;
  text << in.rdbuf();
  page.text = text.str();
  const std::size_t begin = page.text.find(kBegin);
  const std::size_t end = begin == std::string::npos ? begin : page.text.find(kEnd, begin);
  if (end == std::string::npos) {
    std::cerr << "settings_table: " << path << ": has no lines " << "<!-- settings-table -->"
              << " and " << kEnd << " around the table\n";
    return false;
  }
  page.table_begin = begin + std::string(kBegin).size();
  page.table_end = end;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The settings schema's key table (Markdown), generated from the schema "
               "(CaseSettingsMarkdownTable); --check FILE compares FILE's table with it, "
               "--write FILE replaces it."};
  std::string check, write;
  auto* check_option = app.add_option("--check", check, "exit 1 unless FILE's table equals the "
                                                        "generated one");
  app.add_option("--write", write, "replace FILE's table by the generated one")
      ->excludes(check_option);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& help) {
    return app.exit(help);
  } catch (const CLI::ParseError& error) {
    app.exit(error);
    return 2;
  }
  const std::string table = lookahead::CaseSettingsMarkdownTable();
  if (check.empty() && write.empty()) {
    std::cout << table;
    return 0;
  }
  const std::string& path = check.empty() ? write : check;
  Page page;
  if (!ReadPage(path, page)) return 2;
  const std::string current = page.text.substr(page.table_begin, page.table_end - page.table_begin);
  if (!check.empty()) {
    if (current == table) return 0;
    std::cerr << "settings_table: " << path << ": the settings table differs from the schema's "
              << "(lib/src/simulation/case_settings_table.cc); regenerate it with\n"
              << "  build/studies/settings_table --write " << path << "\n";
    return 1;
  }
  std::ofstream(path) << page.text.substr(0, page.table_begin) << table
                      << page.text.substr(page.table_end);
  return 0;
}
