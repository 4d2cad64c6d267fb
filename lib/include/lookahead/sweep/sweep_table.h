#pragma once
/// @file
/// The sweep's CSV: one row per grid point in grid order, so the file depends on the grid and
/// the rows only (not on how many ranks or threads computed them).

#include <filesystem>
#include <string>
#include <vector>

#include "lookahead/sweep/sweep_grid.h"
#include "lookahead/sweep/sweep_row.h"

namespace lookahead {

/// The CSV text: a header `index,<field 1>,...,<field m>,status,<column 1>,...,reason`, then
/// per row the index, the point's values (SweepValue::text), the status, the values
/// (FormatSweepNumber: nan where none) and the reason (quoted, "" doubled, when not empty).
/// @param rows one per grid point, rows[i].index == i.
/// @throws std::invalid_argument when rows do not cover the grid in order or a row has a
///   number of values other than columns.size().
/// @param grid the axes, whose fields head the point columns.
/// @param columns the names of the values, in order.
std::string SweepCsvText(const SweepGrid& grid, const std::vector<std::string>& columns,
                         const std::vector<SweepRow>& rows);

/// Writes SweepCsvText to `path` atomically (WriteFileAtomically).
void WriteSweepCsv(const std::filesystem::path& path, const SweepGrid& grid,
                   const std::vector<std::string>& columns, const std::vector<SweepRow>& rows);

}  // namespace lookahead
