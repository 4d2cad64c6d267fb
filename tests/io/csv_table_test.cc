#include "lookahead/io/csv_table.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "io/test_directory.h"

namespace lookahead {
namespace {

std::uint64_t Bits(double value) {
  std::uint64_t bits;
  std::memcpy(&bits, &value, sizeof(bits));
  return bits;
}

double Parse(const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  EXPECT_EQ(*end, '\0') << "not fully parsed: " << text;
  return value;
}

TEST(FormatCsvNumberTest, RandomBitPatternsRoundTripExactly) {
  std::mt19937_64 generator(20240501);  // fixed seed: reproducible failures
  int checked = 0;
  while (checked < 100000) {
    const std::uint64_t bits = generator();
    double value;
    std::memcpy(&value, &bits, sizeof(value));
    if (!std::isfinite(value)) continue;
    ASSERT_EQ(Bits(Parse(FormatCsvNumber(value))), bits) << FormatCsvNumber(value);
    ++checked;
  }
}

TEST(FormatCsvNumberTest, EdgeValuesRoundTripExactly) {
  const double values[] = {0.0,
                           -0.0,
                           1.0 / 3.0,
                           std::numeric_limits<double>::max(),
                           std::numeric_limits<double>::lowest(),
                           std::numeric_limits<double>::min(),
                           std::numeric_limits<double>::denorm_min(),
                           std::numeric_limits<double>::epsilon(),
                           1.0 + std::numeric_limits<double>::epsilon()};
  for (const double value : values) {
    EXPECT_EQ(Bits(Parse(FormatCsvNumber(value))), Bits(value)) << FormatCsvNumber(value);
  }
}

TEST(FormatCsvNumberTest, ShortestFormsAndNonFiniteSpellings) {
  EXPECT_EQ(FormatCsvNumber(0.1), "0.1");
  EXPECT_EQ(FormatCsvNumber(100.0), "100");
  EXPECT_EQ(FormatCsvNumber(-2.5), "-2.5");
  EXPECT_EQ(FormatCsvNumber(1e-300), "1e-300");
  EXPECT_EQ(FormatCsvNumber(-0.0), "-0");
  EXPECT_EQ(FormatCsvNumber(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(FormatCsvNumber(-std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(FormatCsvNumber(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(FormatCsvNumber(-std::numeric_limits<double>::infinity()), "-inf");
}

TEST(CsvTableTest, ToCsvWritesHeaderAndRows) {
  CsvTable table({"t", "y", "u"});
  table.AddRow({0.0, 0.1, -1.0});
  table.AddRow({0.5, std::numeric_limits<double>::quiet_NaN(),
                std::numeric_limits<double>::infinity()});
  EXPECT_EQ(table.rows(), 2u);
  EXPECT_EQ(table.columns(), 3u);
  EXPECT_EQ(table.ToCsv(), "t,y,u\n0,0.1,-1\n0.5,nan,inf\n");
}

TEST(CsvTableTest, MixedRowsQuoteTextsThatNeedIt) {
  CsvTable table({"integrator", "note", "error"});
  table.AddMixedRow({std::string("rk4"), std::string("plain"), 1e-9});
  table.AddMixedRow({std::string("cvodes-bdf"), std::string("a, \"quoted\" note"), 2.0});
  table.AddMixedRow({std::string("euler"), std::string("two\nlines"), -0.5});
  EXPECT_EQ(table.ToCsv(),
            "integrator,note,error\n"
            "rk4,plain,1e-09\n"
            "cvodes-bdf,\"a, \"\"quoted\"\" note\",2\n"
            "euler,\"two\nlines\",-0.5\n");
  EXPECT_EQ(std::get<std::string>(table.cell(1, 0)), "cvodes-bdf");
  EXPECT_THROW(table.cell(3, 0), std::out_of_range);
}

TEST(CsvTableTest, HeaderNamesAreQuotedWhenNeeded) {
  CsvTable table({"x", "g(u), exact"});
  EXPECT_EQ(table.ToCsv(), "x,\"g(u), exact\"\n");
}

TEST(CsvTableTest, FromColumnsTransposes) {
  const CsvTable table = CsvTable::FromColumns({"t", "y"}, {{0.0, 1.0, 2.0}, {5.0, 6.0, 7.0}});
  EXPECT_EQ(table.ToCsv(), "t,y\n0,5\n1,6\n2,7\n");
}

TEST(CsvTableTest, SizeMismatchesAreInvalidArguments) {
  CsvTable table({"a", "b"});
  EXPECT_THROW(table.AddRow({1.0}), std::invalid_argument);
  EXPECT_THROW(table.AddRow({1.0, 2.0, 3.0}), std::invalid_argument);
  EXPECT_THROW(table.AddMixedRow({std::string("x")}), std::invalid_argument);
  EXPECT_EQ(table.rows(), 0u);
  EXPECT_THROW(CsvTable::FromColumns({"a", "b"}, {{1.0, 2.0}, {1.0}}), std::invalid_argument);
  EXPECT_THROW(CsvTable::FromColumns({"a", "b"}, {{1.0, 2.0}}), std::invalid_argument);
  try {
    table.AddRow({1.0});
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "Invalid CsvTable: row size = 1; must be 2");
  }
}

TEST(CsvTableTest, BadHeadersAreInvalidArguments) {
  EXPECT_THROW(CsvTable(std::vector<std::string>{}), std::invalid_argument);
  EXPECT_THROW(CsvTable({"a", ""}), std::invalid_argument);
  EXPECT_THROW(CsvTable({"a", "b", "a"}), std::invalid_argument);
}

TEST(CsvTableTest, WriteCsvWritesExactlyToCsvAtomically) {
  lookahead::testing::ScratchDirectory dir;
  CsvTable table({"t", "y"});
  for (int i = 0; i < 50; ++i) table.AddRow({0.1 * i, std::sin(0.1 * i)});
  const auto path = dir.path() / "series.csv";
  table.WriteCsv(path);
  std::ifstream in(path, std::ios::binary);
  const std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(content, table.ToCsv());
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"series.csv"});
  EXPECT_THROW(table.WriteCsv(dir.path() / "series.csv" / "x.csv"), std::runtime_error);
}

}  // namespace
}  // namespace lookahead
