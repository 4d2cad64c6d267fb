#include "lookahead/analysis/stability_map.h"

#include <atomic>
#include <stdexcept>

#include <gtest/gtest.h>

#include "lookahead/analysis/closed_loop_stability.h"
#include "lookahead/analysis/parameter_grid.h"
#include "lookahead/systems/lti_plant.h"

namespace lookahead {
namespace {

TEST(StabilityMapTest, ReproducesPointwiseEvaluation) {
  const LtiPlant plant = MakePositionWithDrag(-1.0, 2.0);
  LookaheadSettings lookahead;
  lookahead.integrator.name = "euler";
  lookahead.integrator.step_count = 100;
  const ClosedLoopStabilityAnalyzer prototype(plant, FindEquilibrium(plant, Vector::Zero(1)),
                                              lookahead);
  const LoopDiscretization loop{LoopScheme::kEuler, 0.01};
  const std::vector<double> T = LinearGrid(0.2, 1.5, 13);
  const std::vector<double> alpha = LinearGrid(0.5, 6.0, 11);
  auto factory = [&]() -> GridFunction {
    std::shared_ptr<ClosedLoopStabilityAnalyzer> analyzer = prototype.Clone();
    return [analyzer, loop](double t, double a) { return analyzer->SpectralRadius(loop, t, a); };
  };
  long long last_done = -1, last_total = -1;
  StabilityMapOptions options;
  options.threads = 2;
  options.progress = [&](long long done, long long total) {
    last_done = done;
    last_total = total;
  };
  StabilityMapStatistics statistics;
  const Matrix map = EvaluateOnGrid(T, alpha, factory, options, &statistics);
  EXPECT_EQ(last_done, 13);
  EXPECT_EQ(last_total, 13);
  EXPECT_EQ(statistics.threads, 2);
  EXPECT_EQ(statistics.points, 13 * 11);
  auto pointwise = prototype.Clone();
  for (std::size_t i = 0; i < T.size(); ++i) {
    for (std::size_t j = 0; j < alpha.size(); ++j) {
      // Same arithmetic in the same order per point: bitwise equal.
      EXPECT_EQ(map(i, j), pointwise->SpectralRadius(loop, T[i], alpha[j]));
    }
  }
  // One lookahead per T row, not per point.
  options.threads = 1;
  std::shared_ptr<ClosedLoopStabilityAnalyzer> single = prototype.Clone();
  EvaluateOnGrid(T, alpha, [&]() -> GridFunction {
    return [single, loop](double t, double a) { return single->SpectralRadius(loop, t, a); };
  }, options);
  EXPECT_EQ(single->linearizations(), 13);
}

TEST(StabilityMapTest, RethrowsTheWorkersError) {
  auto factory = []() -> GridFunction {
    return [](double x, double) -> double {
      if (x > 0.5) throw std::runtime_error("boom");
      return x;
    };
  };
  StabilityMapOptions options;
  options.threads = 2;
  EXPECT_THROW(EvaluateOnGrid(LinearGrid(0.0, 1.0, 20), {1.0, 2.0}, factory, options),
               std::runtime_error);
}

TEST(StabilityMapTest, RejectsBadInput) {
  auto factory = []() -> GridFunction { return [](double x, double y) { return x + y; }; };
  EXPECT_THROW(EvaluateOnGrid({}, {1.0}, factory), std::invalid_argument);
  EXPECT_THROW(EvaluateOnGrid({1.0}, {}, factory), std::invalid_argument);
  // More than kMaxGridPoints points: refused before the matrix is allocated or f called.
  const std::vector<double> wide(1000, 1.0);
  const std::vector<double> tall(static_cast<std::size_t>(kMaxGridPoints / 1000 + 1), 1.0);
  bool called = false;
  try {
    EvaluateOnGrid(wide, tall, [&called]() -> GridFunction {
      called = true;
      return [](double, double) { return 0.0; };
    });
    ADD_FAILURE() << "a grid beyond kMaxGridPoints was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("x size * y size"), std::string::npos) << error.what();
  }
  EXPECT_FALSE(called);
  StabilityMapOptions options;
  options.threads = -1;
  EXPECT_THROW(EvaluateOnGrid({1.0}, {1.0}, factory, options), std::invalid_argument);
}

}  // namespace
}  // namespace lookahead
