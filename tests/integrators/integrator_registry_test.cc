// The integrator registry: every property the front-ends and analyses read (the names, fixed
// step or adaptive, the fitted-order expectation, the loop step's scheme, the stages) comes
// from its one entry per scheme, and each entry's factory makes what the entry declares. The
// contract suite (integrator_contract_test) and the order fit (convergence_order_test) run
// over the registry's entries.

#include "lookahead/integrators/integrator_registry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <memory>
#include <set>
#include <string>

#include "lookahead/analysis/discrete_step_jacobian.h"
#include "lookahead/analysis/lookahead_comparison.h"
#include "lookahead/integrators/integrator.h"
#include "lookahead/integrators/integrator_config.h"
#include "test_utilities/expect_invalid_argument.h"

namespace lookahead {
namespace {

TEST(IntegratorRegistryTest, NamesAndKindsAreTheEntries) {
  const std::vector<IntegratorEntry>& registry = IntegratorRegistry();
  ASSERT_EQ(IntegratorNames().size(), registry.size());
  std::set<std::string> unique;
  for (std::size_t i = 0; i < registry.size(); ++i) {
    const IntegratorEntry& entry = registry[i];
    EXPECT_EQ(IntegratorNames()[i], entry.name);
    EXPECT_TRUE(unique.insert(entry.name).second) << entry.name << " twice";
    EXPECT_EQ(FindIntegratorEntry(entry.name), &entry);
    EXPECT_EQ(IsFixedStepIntegratorName(entry.name), entry.fixed_step) << entry.name;
    EXPECT_EQ(IntegratorReadsTolerances(entry.name), !entry.fixed_step) << entry.name;
    EXPECT_EQ(LoopSchemeForIntegrator(entry.name), entry.loop_scheme) << entry.name;
    ASSERT_NE(entry.make, nullptr) << entry.name;
  }
  EXPECT_EQ(FindIntegratorEntry("leapfrog"), nullptr);
  test::ExpectInvalidArgument([] { IntegratorEntryOf("leapfrog"); },
                              "name = \"leapfrog\"; must be one of euler, rk4");
}

// What an entry declares is what its factory makes, and what the analyses expect of it.
TEST(IntegratorRegistryTest, EachEntryDeclaresWhatItsFactoryMakes) {
  for (const IntegratorEntry& entry : IntegratorRegistry()) {
    IntegratorConfig config;
    config.name = entry.name;
    const std::unique_ptr<Integrator> integrator = MakeIntegrator(config);
    EXPECT_EQ(integrator->is_fixed_step(), entry.fixed_step) << entry.name;
    if (entry.fixed_step) {
      EXPECT_EQ(NominalOrder(entry.name), entry.order) << entry.name;
      EXPECT_GE(entry.order, 1) << entry.name;
      EXPECT_GE(entry.stages_per_step, entry.order >= 4 ? 4 : 1) << entry.name;
      EXPECT_NE(entry.loop_scheme, LoopScheme::kContinuous) << entry.name;
    } else {
      EXPECT_THROW(NominalOrder(entry.name), std::invalid_argument) << entry.name;
      EXPECT_EQ(entry.stages_per_step, 0) << entry.name;
      EXPECT_EQ(entry.loop_scheme, LoopScheme::kContinuous) << entry.name;
    }
  }
}

// The loop scheme's one-step map R(z) agrees with the declared order: R(z) - exp(z) =
// O(z^(p+1)) as z -> 0, so halving z divides the difference by about 2^(p+1).
TEST(IntegratorRegistryTest, TheLoopSchemeOfAFixedStepEntryHasItsOrder) {
  for (const IntegratorEntry& entry : IntegratorRegistry()) {
    if (!entry.fixed_step) continue;
    const std::complex<double> z(0.05, 0.0);
    const double coarse = std::abs(StabilityFunction(entry.loop_scheme, z) - std::exp(z));
    const double fine = std::abs(StabilityFunction(entry.loop_scheme, 0.5 * z) - std::exp(0.5 * z));
    EXPECT_NEAR(std::log2(coarse / fine), entry.order + 1, 0.1) << entry.name;
  }
}

}  // namespace
}  // namespace lookahead
