// A program of one's own that reads a case file through the installed lookahead::cases: a
// first-order plant x' = -x + u, y = x written in the file as an LTI plant, tracking r = 1 with
// the feed-forward law and the input kept in [0, 1.2] by the barrier; then the same file over a
// two-point grid of the horizon through lookahead::sweep_cases. Exit status 0 when every result
// is sane, 1 otherwise.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "lookahead/cases/case_file.h"
#include "lookahead/sweep/case_sweep.h"

namespace {

const char* const kCase = R"(label = "first order, feed-forward, 0 <= u <= 1.2"
[plant]
type = "lti"
A = [[-1.0]]
B = [[1.0]]
C = [[1.0]]

[reference]
type = "constant"
value = [1.0]

[controller]
T = 0.5
alpha = 4.0
law = "feedforward"

[controller.input_limits]
lower = 0.0
upper = 1.2

[simulation]
t_final = 10.0
)";

}  // namespace

int main() {
  using namespace lookahead;
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "lookahead_consumer_first_order.toml";
  std::ofstream(path) << kCase;
  const CaseFile file = LoadCaseFile(path);
  std::filesystem::remove(path);
  const ClosedLoopCaseRun run = RunClosedLoopCase(file.closed_loop);
  // At rest y = x = u: the target r = 1 needs u* = 1, inside the box; from x0 = 0 the law
  // without limits rises to u = 1.49 first, which the barrier holds below 1.2 (forward Euler,
  // gamma dt = 0.2 <= 1: never beyond the bound but for the rounding of u + dt u'), approaching
  // it.
  const double final_error = std::abs(run.metrics.final_output(0) - 1.0);
  const double peak = run.metrics.peak_abs_input;
  std::cout << file.closed_loop.label << ": final |r - y| " << final_error << ", peak u "
            << peak << ", controller " << CaseFileToJson(file).at("controller").dump() << "\n";
  bool sane = !run.metrics.diverged && final_error < 1e-6 && peak <= 1.2 + 1e-15 && peak > 1.1;

  const CaseSweep sweep(file, CaseSweepWhat::kMetrics);
  const SweepGrid grid({ParseSweepAxis("controller.T=0.25,1")}, SweepCombination::kProduct);
  sweep.CheckGrid(grid);
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const SweepRow row = sweep.Evaluate(grid.Point(i));
    std::cout << "T = " << grid.Point(i).values[0].second.text << ": " << row.status << ", "
              << sweep.columns()[0] << " " << row.values[0] << "\n";
    sane = sane && row.status == kSweepOk && std::isfinite(row.values[0]);
  }
  return sane ? 0 : 1;
}
