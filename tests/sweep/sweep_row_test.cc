// Sweep rows: the one-line text form round-trips bit for bit; bad text is refused.

#include "lookahead/sweep/sweep_row.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace lookahead {
namespace {

TEST(SweepRowTest, TextRoundTripsEveryValueExactly) {
  SweepRow row;
  row.index = 17;
  row.status = kSweepDiverged;
  row.values = {0.1, 1.0 / 3.0, -2.5e-300, std::numeric_limits<double>::infinity(),
                std::nan(""), 6.02214076e23, std::numeric_limits<double>::denorm_min()};
  row.reason = "non-finite\tstate\nat t = 3";
  const std::string text = EncodeSweepRow(row);
  EXPECT_EQ(text.find('\n'), std::string::npos);
  const SweepRow back = DecodeSweepRow(text, row.values.size());
  EXPECT_EQ(back.index, 17u);
  EXPECT_EQ(back.status, kSweepDiverged);
  EXPECT_EQ(back.reason, "non-finite state at t = 3");
  for (std::size_t i = 0; i < row.values.size(); ++i) {
    if (std::isnan(row.values[i])) {
      EXPECT_TRUE(std::isnan(back.values[i]));
    } else {
      EXPECT_EQ(std::memcmp(&back.values[i], &row.values[i], sizeof(double)), 0) << i;
    }
  }
  EXPECT_EQ(EncodeSweepRow(back), text);
}

TEST(SweepRowTest, LongReasonsAreCut) {
  SweepRow row;
  row.reason = std::string(5000, 'x');
  const SweepRow back = DecodeSweepRow(EncodeSweepRow(row), 0);
  EXPECT_EQ(back.reason.size(), kMaxSweepReasonLength + 3);
}

TEST(SweepRowTest, BadTextIsRefused) {
  for (const char* text : {"", "x\tok\t1\t", "1\tmaybe\t1\t", "1\tok\t1", "1\tok\t1\t2\t",
                           "1\tok\tabc\t", "-1\tok\t1\t"}) {
    EXPECT_THROW(DecodeSweepRow(text, 1), std::invalid_argument) << text;
  }
  EXPECT_EQ(DecodeSweepRow("3\tfailed\tnan\twhy", 1).reason, "why");
}

}  // namespace
}  // namespace lookahead
