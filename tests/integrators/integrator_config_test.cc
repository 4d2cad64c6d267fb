#include "lookahead/integrators/integrator_config.h"
#include "lookahead/integrators/integrator_registry.h"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace lookahead {
namespace {

std::string MessageOf(const IntegratorConfig& config) {
  try {
    MakeIntegrator(config);
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "<no exception>";
}

TEST(IntegratorConfigTest, EveryNameMakesThatIntegrator) {
  for (const std::string& name : IntegratorNames()) {
    IntegratorConfig config;
    config.name = name;
    const auto integrator = MakeIntegrator(config);
    EXPECT_EQ(integrator->name(), name);
    EXPECT_EQ(integrator->is_fixed_step(), IsFixedStepIntegratorName(name));
    EXPECT_EQ(integrator->Clone()->name(), name);
  }
  EXPECT_EQ(IntegratorNames().size(), 9u);
}

TEST(IntegratorConfigTest, UnknownNameListsTheValidOnes) {
  IntegratorConfig config;
  config.name = "rk45";
  const std::string message = MessageOf(config);
  EXPECT_NE(message.find("name = \"rk45\""), std::string::npos) << message;
  for (const std::string& name : IntegratorNames()) {
    EXPECT_NE(message.find(name), std::string::npos) << message;
  }
}

TEST(IntegratorConfigTest, BadSettingsNameTheField) {
  IntegratorConfig fixed;
  fixed.name = "euler";
  fixed.step_size = 0.0;
  EXPECT_NE(MessageOf(fixed).find("step_size = 0"), std::string::npos);
  fixed.step_size.reset();
  fixed.step_count = 0;
  EXPECT_NE(MessageOf(fixed).find("step_count = 0"), std::string::npos);

  IntegratorConfig adaptive;
  adaptive.name = "cvodes-bdf";
  adaptive.rtol = 0.0;
  EXPECT_NE(MessageOf(adaptive).find("rtol = 0"), std::string::npos);
  adaptive.rtol = 1e-6;
  adaptive.atol = -1.0;
  EXPECT_NE(MessageOf(adaptive).find("atol = -1"), std::string::npos);
  adaptive.atol = 1e-8;
  adaptive.max_steps = 0;
  EXPECT_NE(MessageOf(adaptive).find("max_steps = 0"), std::string::npos);
}

// A setting the scheme does not read is refused, not ignored: an adaptive
// scheme chooses its own steps.
TEST(IntegratorConfigTest, StepSettingsOfAnAdaptiveSchemeAreRefused) {
  for (const char* name : {"cvodes-bdf", "cvodes-adams", "odeint-dopri5", "odeint-rk78",
                           "odeint-bulirsch-stoer", "reference-mp"}) {
    IntegratorConfig config;
    config.name = name;
    config.step_size = 0.01;
    EXPECT_NE(MessageOf(config).find("step_size = 0.01; must be unset for the adaptive "
                                     "integrator " + std::string(name)),
              std::string::npos)
        << MessageOf(config);
    config.step_size.reset();
    config.step_count = 20;
    EXPECT_NE(MessageOf(config).find("step_count = 20; must be unset"), std::string::npos)
        << MessageOf(config);
    config.step_count.reset();
    EXPECT_NO_THROW(ValidateIntegratorConfig(config));
  }
}

// And a fixed-step scheme reads no tolerance: rtol or atol other than the defaults is refused
// (IntegratorReadsTolerances decides it for every front-end).
TEST(IntegratorConfigTest, TolerancesOfAFixedStepSchemeAreRefused) {
  for (const std::string& name : IntegratorNames()) {
    IntegratorConfig config;
    config.name = name;
    config.rtol = 1e-6;
    if (IntegratorReadsTolerances(name)) {
      EXPECT_FALSE(IsFixedStepIntegratorName(name)) << name;
      EXPECT_NO_THROW(ValidateIntegratorConfig(config)) << name;
      continue;
    }
    EXPECT_NE(MessageOf(config).find("rtol = 1e-06; must be unset for the fixed-step integrator " +
                                     name),
              std::string::npos)
        << MessageOf(config);
    config.rtol = IntegratorConfig{}.rtol;
    config.atol = 1e-3;
    EXPECT_NE(MessageOf(config).find("atol = 0.001; must be unset"), std::string::npos)
        << MessageOf(config);
    config.atol = IntegratorConfig{}.atol;
    EXPECT_NO_THROW(ValidateIntegratorConfig(config));
  }
}

// Nor max_steps or sensitivity_error_control: other than the defaults they are refused on every
// scheme the registry says steps fixed, and read by every adaptive one.
TEST(IntegratorConfigTest, AdaptiveSettingsOfAFixedStepSchemeAreRefused) {
  for (const IntegratorEntry& entry : IntegratorRegistry()) {
    IntegratorConfig config;
    config.name = entry.name;
    config.max_steps = 50;
    if (!entry.fixed_step) {
      EXPECT_NO_THROW(ValidateIntegratorConfig(config)) << entry.name;
      continue;
    }
    EXPECT_NE(MessageOf(config).find("max_steps = 50; must be unset for the fixed-step "
                                     "integrator " + entry.name),
              std::string::npos)
        << MessageOf(config);
    config.max_steps = IntegratorConfig{}.max_steps;
    config.sensitivity_error_control = false;
    EXPECT_NE(MessageOf(config).find("sensitivity_error_control = false; must be unset for the "
                                     "fixed-step integrator " + entry.name),
              std::string::npos)
        << MessageOf(config);
    config.sensitivity_error_control = true;
    EXPECT_NO_THROW(ValidateIntegratorConfig(config)) << entry.name;
  }
}

// odeint's bulirsch_stoer keeps its own error checker over the whole augmented state: turning
// the sensitivities out of the norm is refused, not ignored.
TEST(IntegratorConfigTest, BulirschStoerRefusesStateOnlyErrorControl) {
  IntegratorConfig config;
  config.name = "odeint-bulirsch-stoer";
  config.sensitivity_error_control = false;
  EXPECT_NE(MessageOf(config).find("sensitivity_error_control = false; must be true"),
            std::string::npos)
      << MessageOf(config);
  for (const char* name : {"cvodes-bdf", "odeint-dopri5", "odeint-rk78", "reference-mp"}) {
    config.name = name;
    EXPECT_NO_THROW(ValidateIntegratorConfig(config)) << name;
  }
}

}  // namespace
}  // namespace lookahead
