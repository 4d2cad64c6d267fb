// The sweep CSV: header, grid order, quoting of reasons, rows checked against the grid.

#include "lookahead/sweep/sweep_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace lookahead {
namespace {

TEST(SweepTableTest, RowsInGridOrderWithTheirFieldsAndQuotedReasons) {
  const SweepGrid grid({ParseSweepAxis("controller.T=0.5,1"), ParseSweepAxis("loop.name=euler")},
                       SweepCombination::kProduct);
  std::vector<SweepRow> rows(2);
  rows[0] = {0, kSweepOk, {1.5, 2.0}, ""};
  rows[1] = {1, kSweepFailed, {std::nan(""), std::nan("")}, "bad \"T\", really"};
  EXPECT_EQ(SweepCsvText(grid, {"e", "f"}, rows),
            "index,controller.T,loop.name,status,e,f,reason\n"
            "0,0.5,euler,ok,1.5,2,\n"
            "1,1,euler,failed,nan,nan,\"bad \"\"T\"\", really\"\n");
  rows[1].index = 5;
  EXPECT_THROW(SweepCsvText(grid, {"e", "f"}, rows), std::invalid_argument);
  rows.pop_back();
  EXPECT_THROW(SweepCsvText(grid, {"e", "f"}, rows), std::invalid_argument);
}

}  // namespace
}  // namespace lookahead
