// The settings schema's entries: one per setting of a closed-loop case, each with the one
// function that applies a value to the case.

#include <algorithm>
#include <array>
#include <cstdlib>
#include <utility>
#include <string>
#include <vector>

#include "lookahead/control/control_law.h"
#include "lookahead/control/newton_step.h"
#include "lookahead/core/validation.h"
#include "lookahead/integrators/integrator_config.h"
#include "lookahead/prediction/derivative_method.h"
#include "lookahead/simulation/case_settings.h"
#include "lookahead/simulation/closed_loop_case.h"
#include "lookahead/simulation/input_limits_text.h"

// Each entry names the columns it has; the others keep CaseSetting's defaults (empty), which
// is what designated initializers are for here.
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

namespace lookahead {
namespace {

constexpr const char* kPaper = "the paper (Section III)";
constexpr const char* kLibrary = "the library";
constexpr const char* kNewtonFlow = "Newton-flow cases";
constexpr const char* kAnyCase = "every case";
constexpr const char* kSampled = "sampled-data cases";

// ---- conditions ------------------------------------------------------------------------------

bool SampledData(const ClosedLoopCase& c) { return c.simulation.sample_period.has_value(); }
std::string SampleMode(const ClosedLoopCase& c) {
  return SampledData(c) ? "a sample period" : "no simulation.sample_period";
}

bool LoopReadsTolerances(const ClosedLoopCase& c) {
  return IntegratorReadsTolerances(c.simulation.loop.name);
}
bool LoopIsFixedStep(const ClosedLoopCase& c) { return !LoopReadsTolerances(c); }
std::string LoopName(const ClosedLoopCase& c) { return "\"" + c.simulation.loop.name + "\""; }

bool LookaheadRuns(const ClosedLoopCase& c) { return c.predictor.derivative_method != "analytic"; }
bool LookaheadReadsTolerances(const ClosedLoopCase& c) {
  return LookaheadRuns(c) && IntegratorReadsTolerances(c.predictor.lookahead.name);
}
bool LookaheadIsFixedStep(const ClosedLoopCase& c) {
  return LookaheadRuns(c) && !IntegratorReadsTolerances(c.predictor.lookahead.name);
}
std::string LookaheadName(const ClosedLoopCase& c) {
  return LookaheadRuns(c) ? "\"" + c.predictor.lookahead.name + "\""
                          : "derivative_method \"analytic\", which integrates nothing";
}
bool SomeIntegratorReadsTolerances(const ClosedLoopCase& c) {
  return LoopReadsTolerances(c) || LookaheadReadsTolerances(c);
}
std::string BothIntegrators(const ClosedLoopCase& c) {
  return "loop " + LoopName(c) + " and lookahead " + LookaheadName(c);
}
bool FixedStepLoopOrSampled(const ClosedLoopCase& c) { return SampledData(c) || LoopIsFixedStep(c); }
std::string LoopOrSampled(const ClosedLoopCase& c) {
  return "loop " + LoopName(c) + " without a sample period";
}

bool NewtonDamped(const ClosedLoopCase& c) {
  return c.controller.newton.method == NewtonStepConfig::Method::kDamped;
}
bool NewtonPinv(const ClosedLoopCase& c) {
  return c.controller.newton.method == NewtonStepConfig::Method::kPseudoInverse;
}
std::string NewtonName(const ClosedLoopCase& c) {
  return "\"" + NewtonStepMethodName(c.controller.newton.method) + "\"";
}
bool HasInputLimits(const ClosedLoopCase& c) { return c.controller.input_limits.active(); }
std::string InputLimitsState(const ClosedLoopCase&) { return "no input limits"; }
bool NoiseOn(const ClosedLoopCase& c) { return c.simulation.measurement_noise.enabled(); }
std::string NoiseState(const ClosedLoopCase&) { return "no noise (standard_deviation 0)"; }

const SettingCondition kSampledData{"simulation.sample_period is set", {"sample_period", "dt"},
                                    SampledData, SampleMode};
const SettingCondition kLoopAdaptive{"the loop integrator is adaptive", {"loop_integrator"},
                                     LoopReadsTolerances, LoopName};
const SettingCondition kLoopFixedStep{"the loop integrator is fixed-step", {"loop_integrator"},
                                      LoopIsFixedStep, LoopName};
const SettingCondition kLookaheadAdaptive{"the lookahead integrator is adaptive (and runs)",
                                          {"lookahead_integrator", "derivative_method"},
                                          LookaheadReadsTolerances, LookaheadName};
const SettingCondition kLookaheadFixedStep{"the lookahead integrator is fixed-step (and runs)",
                                           {"lookahead_integrator", "derivative_method"},
                                           LookaheadIsFixedStep, LookaheadName};
const SettingCondition kSomeAdaptive{
    "the loop or the lookahead integrator is adaptive",
    {"loop_integrator", "lookahead_integrator", "derivative_method"},
    SomeIntegratorReadsTolerances, BothIntegrators};
const SettingCondition kDtRead{"the loop is fixed-step or sampled-data",
                               {"loop_integrator", "sample_period"}, FixedStepLoopOrSampled,
                               LoopOrSampled};
const SettingCondition kDamped{"controller.newton = \"damped\"", {"newton"}, NewtonDamped,
                               NewtonName};
const SettingCondition kPinv{"controller.newton = \"pinv\"", {"newton"}, NewtonPinv, NewtonName};
const SettingCondition kLimits{"the case has input limits", {"input_limits", "input_lower"},
                               HasInputLimits, InputLimitsState};
const SettingCondition kNoise{"noise.standard_deviation > 0", {"noise_standard_deviation"},
                              NoiseOn, NoiseState};

// ---- apply functions -------------------------------------------------------------------------

// An adaptive scheme reads no step setting, a fixed-step one no tolerance, max_steps or
// sensitivity_error_control: the settings the new name does not read go with the old name.
void SetIntegratorName(IntegratorConfig& config, const std::string& name) {
  config.name = name;
  if (IntegratorReadsTolerances(config.name)) {
    config.step_size.reset();
    config.step_count.reset();
  } else {
    const IntegratorConfig defaults;
    config.rtol = defaults.rtol;
    config.atol = defaults.atol;
    config.max_steps = defaults.max_steps;
    config.sensitivity_error_control = defaults.sensitivity_error_control;
  }
}

Vector ToVector(const std::vector<double>& values) {
  return Eigen::Map<const Vector>(values.data(), static_cast<Eigen::Index>(values.size()));
}

// A bound of the input box: one number for every input of the plant, else one per input.
Vector InputBound(const ClosedLoopCase& c, const std::vector<double>& values) {
  if (values.size() == 1 && c.plant) return Vector::Constant(c.plant->input_dimension(), values[0]);
  return ToVector(values);
}

void ApplyT(ClosedLoopCase& c, const SettingValue& v) { c.predictor.horizon = v.number; }
void ApplyAlpha(ClosedLoopCase& c, const SettingValue& v) {
  c.controller.gain = GainSchedule(v.number);
}
void ApplyAlphaSchedule(ClosedLoopCase& c, const SettingValue& v) {
  c.controller.gain = GainSchedule::Ramp(v.numbers.at(0), v.numbers.at(1), v.numbers.at(2));
}
void ApplyPreview(ClosedLoopCase& c, const SettingValue& v) {
  c.controller.preview = ParseReferencePreview(v.text);
}
void ApplyDerivativeMethod(ClosedLoopCase& c, const SettingValue& v) {
  c.predictor.derivative_method = v.text;
}
void ApplyLaw(ClosedLoopCase& c, const SettingValue& v) {
  c.controller.law = ParseControlLaw(v.text);
}
void ApplyNewton(ClosedLoopCase& c, const SettingValue& v) {
  c.controller.newton.method = ParseNewtonStepMethod(v.text);
}
void ApplyNewtonDamping(ClosedLoopCase& c, const SettingValue& v) {
  c.controller.newton.damping = v.number;
}
void ApplyNewtonCutoff(ClosedLoopCase& c, const SettingValue& v) {
  c.controller.newton.singular_value_cutoff = v.number;
}
void ApplyInputLimitsText(ClosedLoopCase& c, const SettingValue& v) {
  const std::vector<InputInterval> intervals = ParseInputLimitsText(v.text);
  const auto k = static_cast<Eigen::Index>(
      intervals.size() == 1 && c.plant ? c.plant->input_dimension() : intervals.size());
  c.controller.input_limits.lower.resize(k);
  c.controller.input_limits.upper.resize(k);
  for (Eigen::Index i = 0; i < k; ++i) {
    const InputInterval& interval = intervals[intervals.size() == 1 ? 0 : i];
    c.controller.input_limits.lower(i) = interval.lower;
    c.controller.input_limits.upper(i) = interval.upper;
  }
}
void ApplyInputLower(ClosedLoopCase& c, const SettingValue& v) {
  c.controller.input_limits.lower = InputBound(c, v.numbers);
}
void ApplyInputUpper(ClosedLoopCase& c, const SettingValue& v) {
  c.controller.input_limits.upper = InputBound(c, v.numbers);
}
void ApplyBarrierGamma(ClosedLoopCase& c, const SettingValue& v) {
  c.controller.input_limits.gamma = v.number;
}

void ApplyLoopIntegrator(ClosedLoopCase& c, const SettingValue& v) {
  SetIntegratorName(c.simulation.loop, v.text);
}
// A step size replaces a step count and the reverse (they exclude each other; one given over
// a file's other replaces it).
void ApplyLoopStepSize(ClosedLoopCase& c, const SettingValue& v) {
  c.simulation.loop.step_size = v.number;
  c.simulation.loop.step_count.reset();
}
void ApplyLoopStepCount(ClosedLoopCase& c, const SettingValue& v) {
  c.simulation.loop.step_count = static_cast<int>(v.number);
  c.simulation.loop.step_size.reset();
}
void ApplyDt(ClosedLoopCase& c, const SettingValue& v) {
  if (c.simulation.sample_period) {
    c.simulation.sample_period = v.number;
  } else {
    c.simulation.loop.step_size = v.number;
    c.simulation.loop.step_count.reset();
  }
}
void ApplyLoopRtol(ClosedLoopCase& c, const SettingValue& v) { c.simulation.loop.rtol = v.number; }
void ApplyLoopAtol(ClosedLoopCase& c, const SettingValue& v) { c.simulation.loop.atol = v.number; }
void ApplyLoopMaxSteps(ClosedLoopCase& c, const SettingValue& v) {
  c.simulation.loop.max_steps = static_cast<long>(v.number);
}
void ApplyLoopSensitivityControl(ClosedLoopCase& c, const SettingValue& v) {
  c.simulation.loop.sensitivity_error_control = v.number != 0.0;
}

void ApplyLookaheadIntegrator(ClosedLoopCase& c, const SettingValue& v) {
  SetIntegratorName(c.predictor.lookahead, v.text);
}
void ApplyLookaheadStepSize(ClosedLoopCase& c, const SettingValue& v) {
  c.predictor.lookahead.step_size = v.number;
  c.predictor.lookahead.step_count.reset();
}
void ApplyLookaheadSteps(ClosedLoopCase& c, const SettingValue& v) {
  c.predictor.lookahead.step_count = static_cast<int>(v.number);
  c.predictor.lookahead.step_size.reset();
}
void ApplyLookaheadRtol(ClosedLoopCase& c, const SettingValue& v) {
  c.predictor.lookahead.rtol = v.number;
}
void ApplyLookaheadAtol(ClosedLoopCase& c, const SettingValue& v) {
  c.predictor.lookahead.atol = v.number;
}
void ApplyLookaheadMaxSteps(ClosedLoopCase& c, const SettingValue& v) {
  c.predictor.lookahead.max_steps = static_cast<long>(v.number);
}
void ApplyLookaheadSensitivityControl(ClosedLoopCase& c, const SettingValue& v) {
  c.predictor.lookahead.sensitivity_error_control = v.number != 0.0;
}
// --rtol / --atol: onto each integrator of the case that reads tolerances.
void ApplyRtol(ClosedLoopCase& c, const SettingValue& v) {
  if (LoopReadsTolerances(c)) c.simulation.loop.rtol = v.number;
  if (IntegratorReadsTolerances(c.predictor.lookahead.name)) c.predictor.lookahead.rtol = v.number;
}
void ApplyAtol(ClosedLoopCase& c, const SettingValue& v) {
  if (LoopReadsTolerances(c)) c.simulation.loop.atol = v.number;
  if (IntegratorReadsTolerances(c.predictor.lookahead.name)) c.predictor.lookahead.atol = v.number;
}

void ApplyTFinal(ClosedLoopCase& c, const SettingValue& v) { c.simulation.t_final = v.number; }
void ApplyOutputStep(ClosedLoopCase& c, const SettingValue& v) {
  c.simulation.output_step = v.number;
}
void ApplySamplePeriod(ClosedLoopCase& c, const SettingValue& v) {
  c.simulation.sample_period = v.number;
}
void ApplyX0(ClosedLoopCase& c, const SettingValue& v) { c.x0 = ToVector(v.numbers); }
void ApplyU0(ClosedLoopCase& c, const SettingValue& v) { c.u0 = ToVector(v.numbers); }
void ApplyErrorWindow(ClosedLoopCase& c, const SettingValue& v) {
  c.error_window = std::array<double, 2>{v.numbers.at(0), v.numbers.at(1)};
}
void ApplyNoiseDeviation(ClosedLoopCase& c, const SettingValue& v) {
  c.simulation.measurement_noise.standard_deviation = v.number;
}
void ApplyNoiseSeed(ClosedLoopCase& c, const SettingValue& v) {
  c.simulation.measurement_noise.seed = std::strtoull(v.text.c_str(), nullptr, 10);
}
void ApplyDelay(ClosedLoopCase& c, const SettingValue& v) {
  c.simulation.input_delay_samples = static_cast<int>(v.number);
}

// ---- the table -------------------------------------------------------------------------------

// A positive real.
CaseSetting Positive(CaseSetting s) {
  s.type = SettingType::kReal;
  s.minimum = 0.0;
  s.minimum_excluded = true;
  return s;
}

CaseSetting IntegerIn(CaseSetting s, double low, double high) {
  s.type = SettingType::kInteger;
  s.minimum = low;
  s.maximum = high;
  return s;
}

CaseSetting NamedChoice(CaseSetting s, const std::vector<std::string>& (*choices)()) {
  s.type = SettingType::kName;
  s.choices = choices;
  return s;
}

CaseSetting VectorOf(CaseSetting s, SettingSize size) {
  s.type = SettingType::kVector;
  s.size = size;
  return s;
}

// The settings of an integrator's scheme in `section` ("loop" or "lookahead"): its steps and
// tolerances, which a new scheme's name replaces.
std::vector<std::string> SchemeSettings(const std::string& section) {
  const std::string steps = section == "loop" ? "loop_step_count" : "lookahead_steps";
  return {section + "_step_size", steps, section + "_rtol", section + "_atol",
          section + "_max_steps", section + "_sensitivity_error_control"};
}

// The integrator settings of the table `section` ("loop" or "lookahead").
void AddIntegratorTolerances(std::vector<CaseSetting>& table, const std::string& section,
                             const SettingCondition& adaptive,
                             void (*rtol)(ClosedLoopCase&, const SettingValue&),
                             void (*atol)(ClosedLoopCase&, const SettingValue&),
                             void (*max_steps)(ClosedLoopCase&, const SettingValue&),
                             void (*control)(ClosedLoopCase&, const SettingValue&)) {
  const std::string key = section + ".";
  const std::string name = section + "_";
  table.push_back(Positive({.name = name + "rtol", .file_key = key + "rtol",
                            .python = name + "rtol", .sweep_key = key + "rtol",
                            .default_value = "1e-8", .default_source = kLibrary,
                            .applies_to = kAnyCase, .read_when = {adaptive},
                            .help = "relative tolerance of the " + section + " integrator",
                            .apply = rtol}));
  table.push_back(Positive({.name = name + "atol", .file_key = key + "atol",
                            .python = name + "atol", .sweep_key = key + "atol",
                            .default_value = "1e-10", .default_source = kLibrary,
                            .applies_to = kAnyCase, .read_when = {adaptive},
                            .help = "absolute tolerance of the " + section + " integrator",
                            .apply = atol}));
  table.push_back(IntegerIn({.name = name + "max_steps", .file_key = key + "max_steps",
                             .python = name + "max_steps", .sweep_key = key + "max_steps",
                             .default_value = "100000", .default_source = kLibrary,
                             .applies_to = kAnyCase, .read_when = {adaptive},
                             .help = "internal step limit per interval of the " + section +
                                     " integrator",
                             .apply = max_steps},
                            1, 1e9));
  table.push_back({.name = name + "sensitivity_error_control",
                   .file_key = key + "sensitivity_error_control",
                   .python = name + "sensitivity_error_control",
                   .sweep_key = key + "sensitivity_error_control", .type = SettingType::kBoolean,
                   .default_value = "true", .default_source = kLibrary, .applies_to = kAnyCase,
                   .read_when = {adaptive},
                   .help = "CVODES: include the sensitivities in the error test (" + section +
                           ")",
                   .apply = control});
}

// The group of each entry (SettingGroup), by name; an entry not listed is of the run itself.
void AssignGroups(std::vector<CaseSetting>& table) {
  using G = SettingGroup;
  const std::vector<std::pair<std::vector<std::string>, SettingGroup>> groups = {
      {{"loop_integrator", "loop_step_size", "loop_step_count", "loop_rtol", "loop_atol",
        "loop_max_steps", "loop_sensitivity_error_control", "rtol", "atol", "dt"},
       G::kLoop},
      {{"lookahead_integrator", "lookahead_step_size", "lookahead_steps", "lookahead_rtol",
        "lookahead_atol", "lookahead_max_steps", "lookahead_sensitivity_error_control"},
       G::kLookahead},
      {{"T", "preview", "derivative_method"}, G::kPrediction},
      {{"alpha", "alpha_schedule"}, G::kGain},
      {{"law", "newton", "newton_damping", "newton_cutoff", "input_limits", "input_lower",
        "input_upper", "barrier_gamma"},
       G::kControllerVariant},
      {{"sample_period", "noise_standard_deviation", "noise_seed", "input_delay_samples"},
       G::kSampledData}};
  for (CaseSetting& setting : table) {
    for (const auto& [names, group] : groups) {
      if (std::find(names.begin(), names.end(), setting.name) != names.end()) setting.group = group;
    }
  }
}

// [controller]: the horizon, the gain, the preview, the derivative method and the variants.
void AddControllerSettings(std::vector<CaseSetting>& t) {
  t.push_back(Positive({.name = "T", .file_key = "controller.T", .flag = "--T", .python = "T",
                        .sweep_key = "controller.T", .unit = "s", .default_value = "required",
                        .default_source = "the case", .applies_to = kNewtonFlow,
                        .help = "lookahead horizon T", .apply = ApplyT}));
  t.push_back(Positive({.name = "alpha", .file_key = "controller.alpha", .flag = "--alpha",
                        .python = "alpha", .sweep_key = "controller.alpha", .unit = "1/s",
                        .default_value = "1", .default_source = kPaper,
                        .applies_to = kNewtonFlow, .excludes = {"alpha_schedule"},
                        .help = "controller gain alpha (a constant; replaces a schedule)",
                        .apply = ApplyAlpha}));
  {
    CaseSetting s = Positive({.name = "alpha_schedule", .file_key = "controller.alpha_schedule",
                              .python = "alpha_schedule", .unit = "1/s, 1/s, s",
                              .default_value = "none", .default_source = kPaper,
                              .applies_to = kNewtonFlow, .excludes = {"alpha"},
                              .help = "alpha ramped from initial to final over ramp_time",
                              .apply = ApplyAlphaSchedule});
    s.type = SettingType::kTable;
    s.fields = {"initial", "final", "ramp_time"};
    s.minimum_excluded = false;  // >= 0 here; GainSchedule refuses what it cannot run (ramp_time 0)
    t.push_back(s);
  }
  t.push_back(NamedChoice({.name = "preview", .file_key = "controller.preview", .flag = "--preview",
                      .python = "preview", .sweep_key = "controller.preview",
                      .default_value = "t+T", .default_source = kPaper,
                      .applies_to = kNewtonFlow,
                      .help = "reference the controller matches: t+T (previewed) or t",
                      .apply = ApplyPreview},
                     ReferencePreviewNames));
  t.push_back(NamedChoice({.name = "derivative_method", .file_key = "controller.derivative_method",
                      .flag = "--sensitivity", .python = "sensitivity",
                      .sweep_key = "controller.derivative_method",
                      .default_value = "integrator", .default_source = kLibrary,
                      .applies_to = kNewtonFlow, .help = "how dg/du is computed",
                      .apply = ApplyDerivativeMethod},
                     DerivativeMethodNames));
  t.push_back(NamedChoice({.name = "law", .file_key = "controller.law", .flag = "--law",
                      .python = "law", .sweep_key = "controller.law", .default_value = "paper",
                      .default_source = kPaper, .applies_to = kNewtonFlow,
                      .help = "flow law: paper (Eq. 15) or feedforward (adds r'(t+T) - dg/dx f)",
                      .apply = ApplyLaw},
                     ControlLawNames));
  t.push_back(NamedChoice({.name = "newton", .file_key = "controller.newton", .flag = "--newton",
                      .python = "newton", .sweep_key = "controller.newton",
                      .default_value = "lu", .default_source = kPaper, .applies_to = kNewtonFlow,
                      .help = "Newton direction: lu (paper), damped (least squares) or pinv",
                      .apply = ApplyNewton},
                     NewtonStepMethodNames));
  t.push_back(Positive({.name = "newton_damping", .file_key = "controller.newton_damping",
                        .flag = "--newton-damping", .python = "newton_damping",
                        .sweep_key = "controller.newton_damping", .default_value = "1e-3",
                        .default_source = kLibrary, .applies_to = kNewtonFlow,
                        .read_when = {kDamped}, .help = "lambda of the damped Newton step",
                        .apply = ApplyNewtonDamping}));
  {
    CaseSetting s = Positive({.name = "newton_cutoff", .file_key = "controller.newton_cutoff",
                              .flag = "--newton-cutoff", .python = "newton_cutoff",
                              .sweep_key = "controller.newton_cutoff", .default_value = "1e-8",
                              .default_source = kLibrary, .applies_to = kNewtonFlow,
                              .read_when = {kPinv},
                              .help = "relative singular-value cut-off of the pinv Newton step",
                              .apply = ApplyNewtonCutoff});
    s.maximum = 1.0;
    s.maximum_excluded = true;
    t.push_back(s);
  }
  t.push_back({.name = "input_limits", .flag = "--input-limits", .python = "input_limits",
               .type = SettingType::kText, .default_value = "none", .default_source = kPaper,
               .applies_to = kNewtonFlow,
               .excludes = {"input_lower", "input_upper"},
               .help = "input box kept by an integral control barrier function: U (|u_i| <= "
                       "U), LO:HI, or one entry per input, comma-separated",
               .apply = ApplyInputLimitsText});
  for (const bool upper : {false, true}) {
    CaseSetting s = VectorOf(
        {.name = upper ? "input_upper" : "input_lower",
         .file_key = upper ? "controller.input_limits.upper" : "controller.input_limits.lower",
         .python = upper ? "input_upper" : "input_lower",
         .sweep_key = upper ? "controller.input_limits.upper" : "controller.input_limits.lower",
         .default_value = "none", .default_source = kPaper, .applies_to = kNewtonFlow,
         .excludes = {"input_limits"},
         .help = std::string(upper ? "upper" : "lower") +
                 " bounds of the input box (a number for every input)",
         .apply = upper ? ApplyInputUpper : ApplyInputLower},
        SettingSize::kInputDimension);
    s.number_fills_vector = true;
    t.push_back(s);
  }
  t.push_back(Positive({.name = "barrier_gamma", .file_key = "controller.input_limits.gamma",
                        .flag = "--barrier-gamma", .python = "barrier_gamma",
                        .sweep_key = "controller.input_limits.gamma", .unit = "1/s",
                        .default_value = "20", .default_source = kLibrary,
                        .applies_to = kNewtonFlow, .read_when = {kLimits},
                        .help = "gamma of the barrier: forward Euler with gamma dt <= 1 never "
                                "leaves the box",
                        .apply = ApplyBarrierGamma}));
}

// [loop]: the closed loop's integrator.
void AddLoopSettings(std::vector<CaseSetting>& t) {
  t.push_back(NamedChoice({.name = "loop_integrator", .file_key = "loop.name",
                      .flag = "--loop-integrator", .python = "loop_integrator",
                      .sweep_key = "loop.name", .default_value = "euler",
                      .default_source = kPaper, .applies_to = kAnyCase,
                      .replaces = SchemeSettings("loop"),
                      .help = "integrator of the closed loop (over a case file, it replaces "
                              "the file's settings of the old scheme)",
                      .apply = ApplyLoopIntegrator},
                     IntegratorNames));
  t.push_back(Positive({.name = "loop_step_size", .file_key = "loop.step_size",
                        .python = "loop_step_size", .sweep_key = "loop.step_size", .unit = "s",
                        .default_value = "0.01", .default_source = kPaper,
                        .applies_to = kAnyCase, .read_when = {kLoopFixedStep},
                        .excludes = {"loop_step_count"},
                        .help = "fixed step of the loop integrator", .apply = ApplyLoopStepSize}));
  t.push_back(IntegerIn({.name = "loop_step_count", .file_key = "loop.step_count",
                         .python = "loop_step_count", .sweep_key = "loop.step_count",
                         .default_value = "none", .default_source = kPaper,
                         .applies_to = kAnyCase, .read_when = {kLoopFixedStep},
                         .excludes = {"loop_step_size"},
                         .help = "fixed steps per recording (or sample) interval of the loop",
                         .apply = ApplyLoopStepCount},
                        1, 1e8));
  AddIntegratorTolerances(t, "loop", kLoopAdaptive, ApplyLoopRtol, ApplyLoopAtol,
                          ApplyLoopMaxSteps, ApplyLoopSensitivityControl);
}

// [lookahead]: the lookahead's integrator, and the tolerances of both integrators.
void AddLookaheadSettings(std::vector<CaseSetting>& t) {
  t.push_back(NamedChoice({.name = "lookahead_integrator", .file_key = "lookahead.name",
                      .flag = "--lookahead-integrator", .python = "lookahead_integrator",
                      .sweep_key = "lookahead.name", .default_value = "euler",
                      .default_source = kPaper, .applies_to = kNewtonFlow,
                      .replaces = SchemeSettings("lookahead"),
                      .help = "integrator of the lookahead simulation (over a case file, it "
                              "replaces the file's settings of the old scheme)",
                      .apply = ApplyLookaheadIntegrator},
                     IntegratorNames));
  t.push_back(Positive({.name = "lookahead_step_size", .file_key = "lookahead.step_size",
                        .python = "lookahead_step_size", .sweep_key = "lookahead.step_size",
                        .unit = "s", .default_value = "none", .default_source = kPaper,
                        .applies_to = kNewtonFlow, .read_when = {kLookaheadFixedStep},
                        .excludes = {"lookahead_steps"},
                        .help = "fixed step of the lookahead integrator",
                        .apply = ApplyLookaheadStepSize}));
  t.push_back(IntegerIn({.name = "lookahead_steps", .file_key = "lookahead.step_count",
                         .flag = "--lookahead-steps", .python = "lookahead_steps",
                         .sweep_key = "lookahead.step_count", .default_value = "100",
                         .default_source = kPaper, .applies_to = kNewtonFlow,
                         .read_when = {kLookaheadFixedStep},
                         .excludes = {"lookahead_step_size"},
                         .help = "fixed steps per lookahead simulation",
                         .apply = ApplyLookaheadSteps},
                        1, kMaxLookaheadSteps));
  AddIntegratorTolerances(t, "lookahead", kLookaheadAdaptive, ApplyLookaheadRtol,
                          ApplyLookaheadAtol, ApplyLookaheadMaxSteps,
                          ApplyLookaheadSensitivityControl);
  t.push_back(Positive({.name = "rtol", .flag = "--rtol", .python = "rtol",
                        .default_value = "1e-8", .default_source = kLibrary,
                        .applies_to = kAnyCase, .read_when = {kSomeAdaptive},
                        .excludes = {"loop_rtol", "lookahead_rtol"},
                        .help = "relative tolerance of the adaptive integrators (loop and "
                                "lookahead)",
                        .apply = ApplyRtol}));
  t.push_back(Positive({.name = "atol", .flag = "--atol", .python = "atol",
                        .default_value = "1e-10", .default_source = kLibrary,
                        .applies_to = kAnyCase, .read_when = {kSomeAdaptive},
                        .excludes = {"loop_atol", "lookahead_atol"},
                        .help = "absolute tolerance of the adaptive integrators (loop and "
                                "lookahead)",
                        .apply = ApplyAtol}));
}

// [simulation] and [analysis]: the run, its start, its sampled-data imperfections, the error window.
void AddSimulationSettings(std::vector<CaseSetting>& t) {
  t.push_back(Positive({.name = "t_final", .file_key = "simulation.t_final",
                        .python = "t_final", .sweep_key = "simulation.t_final", .unit = "s",
                        .default_value = "required", .default_source = "the case",
                        .applies_to = kAnyCase, .help = "end of the run [0, t_final]",
                        .apply = ApplyTFinal}));
  t.push_back(Positive({.name = "output_step", .file_key = "simulation.output_step",
                        .python = "output_step", .sweep_key = "simulation.output_step",
                        .unit = "s", .default_value = "0.01", .default_source = kPaper,
                        .applies_to = kAnyCase, .help = "recording step",
                        .apply = ApplyOutputStep}));
  t.push_back(Positive({.name = "sample_period", .file_key = "simulation.sample_period",
                        .python = "sample_period", .sweep_key = "simulation.sample_period",
                        .unit = "s", .default_value = "none (continuous)",
                        .default_source = kPaper, .applies_to = kNewtonFlow,
                        .help = "sampled-data mode: the controller runs every sample period",
                        .apply = ApplySamplePeriod}));
  t.push_back(Positive({.name = "dt", .flag = "--dt", .python = "dt", .unit = "s",
                        .default_value = "0.01", .default_source = kPaper,
                        .applies_to = kAnyCase, .read_when = {kDtRead},
                        .excludes = {"loop_step_size", "loop_step_count", "sample_period"},
                        .help = "time step of the closed loop (the sample period of a "
                                "sampled-data case)",
                        .apply = ApplyDt}));
  t.push_back(VectorOf({.name = "x0", .file_key = "simulation.x0", .python = "x0",
                        .sweep_key = "simulation.x0", .default_value = "0",
                        .default_source = kPaper, .applies_to = kNewtonFlow,
                        .help = "initial state (n entries)", .apply = ApplyX0},
                       SettingSize::kStateDimension));
  t.push_back(VectorOf({.name = "u0", .file_key = "simulation.u0", .python = "u0",
                        .sweep_key = "simulation.u0", .default_value = "0",
                        .default_source = kPaper, .applies_to = kAnyCase,
                        .help = "initial input (k entries)", .apply = ApplyU0},
                       SettingSize::kInputDimension));
  {
    CaseSetting s = VectorOf({.name = "noise_standard_deviation",
                              .python = "noise_standard_deviation",
                              .sweep_key = "noise.standard_deviation",
                              .default_value = "0", .default_source = kLibrary,
                              .applies_to = kSampled, .read_when = {kSampledData},
                              .help = "standard deviation of the noise on the sampled state",
                              .apply = ApplyNoiseDeviation},
                             SettingSize::kAny);
    s.type = SettingType::kReal;
    s.minimum = 0.0;
    t.push_back(s);
  }
  t.push_back(IntegerIn({.name = "noise_seed", .python = "noise_seed", .sweep_key = "noise.seed",
                         .default_value = "0", .default_source = kLibrary,
                         .applies_to = kSampled, .read_when = {kSampledData, kNoise},
                         .help = "seed of the measurement noise", .apply = ApplyNoiseSeed},
                        0, 1.8446744073709552e19));
  t.push_back(IntegerIn({.name = "input_delay_samples", .python = "input_delay_samples",
                         .sweep_key = "delay.samples", .default_value = "0",
                         .default_source = kLibrary, .applies_to = kSampled,
                         .read_when = {kSampledData},
                         .help = "input delay in sample periods", .apply = ApplyDelay},
                        0, 1e6));
  // [analysis]
  t.push_back(VectorOf({.name = "error_window", .file_key = "analysis.error_window",
                        .python = "error_window", .sweep_key = "analysis.error_window",
                        .unit = "s", .default_value = "[0, t_final]",
                        .default_source = kPaper, .applies_to = kAnyCase,
                        .help = "window [a, b] of the error integral E",
                        .apply = ApplyErrorWindow},
                       SettingSize::kTwo));
}

std::vector<CaseSetting> BuildTable() {
  std::vector<CaseSetting> t;
  AddControllerSettings(t);
  AddLoopSettings(t);
  AddLookaheadSettings(t);
  AddSimulationSettings(t);
  AssignGroups(t);
  return t;
}

}  // namespace

const std::vector<CaseSetting>& CaseSettings() {
  static const std::vector<CaseSetting> kTable = BuildTable();
  return kTable;
}

}  // namespace lookahead
