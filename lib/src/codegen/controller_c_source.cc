#include "lookahead/codegen/controller_c_source.h"

#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <regex>

#include "../expression/plant_tape.h"
#include "../expression/tape_c_source.h"
#include "codegen_parts.h"
#include "lookahead/expression/builtin_expression_forms.h"
#include "lookahead/kernels/fixed_step_grid.h"
#include "lookahead/io/atomic_file.h"

namespace lookahead {

CodegenUnsupported::CodegenUnsupported(std::string key, const std::string& message)
    : std::invalid_argument(key + ": " + message), key_(std::move(key)) {}

std::string CScalarTypeName(CScalarType scalar) {
  return scalar == CScalarType::kFloat ? "float" : "double";
}

CScalarType ParseCScalarType(const std::string& name) {
  if (name == "double") return CScalarType::kDouble;
  if (name == "float") return CScalarType::kFloat;
  throw std::invalid_argument("precision: \"" + name + "\"; must be one of double, float");
}

namespace {

using codegen_internal::ControllerLayout;

// Steps of a fixed-step scheme over `length` given a step size: the nearest integer when the
// quotient is one to 64 eps, else its ceiling (as the predictor and the loop count them).
long StepsIn(double length, double step) {
  const double quotient = length / step;
  const double nearest = std::round(quotient);
  const double slack = 64.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, quotient);
  const double count = std::abs(quotient - nearest) <= slack ? nearest : std::ceil(quotient);
  return static_cast<long>(std::max(1.0, count));
}

long StepsOf(const IntegratorConfig& config, double length) {
  if (config.step_count) return *config.step_count;
  if (config.step_size) return StepsIn(length, *config.step_size);
  return 100;  // FixedStepGrid's default
}

void RequireFixedStep(const IntegratorConfig& config, const std::string& key) {
  if (config.name != "euler" && config.name != "rk4") {
    throw CodegenUnsupported(key, "\"" + config.name +
                                      "\": the generator implements the fixed-step euler and "
                                      "rk4 (adaptive and CVODES integrators are not generated)");
  }
}

// The plant as an expression plant: the case's own, or the expression form of a built-in
// plant (BuiltinExpressionForm: the same model, its C printed from the same tape).
std::shared_ptr<const ExpressionPlant> RequireExpressionPlant(const ClosedLoopCase& spec) {
  if (!spec.plant) {
    throw CodegenUnsupported("plant.type", "a memoryless plant: the generator needs a plant "
                                           "with state (x' = f(x, u), y = h(x))");
  }
  if (spec.model && spec.model != spec.plant) {
    throw CodegenUnsupported("model", "a model other than the plant is not generated");
  }
  if (auto plant = std::dynamic_pointer_cast<const ExpressionPlant>(spec.plant)) return plant;
  std::optional<ExpressionPlantSpec> form;
  try {
    form = BuiltinExpressionForm(*spec.plant);
  } catch (const std::invalid_argument& error) {
    throw CodegenUnsupported("plant.speed_limit", error.what());
  }
  if (!form) {
    throw CodegenUnsupported("plant.type", "\"" + spec.plant->name() +
                                               "\": the generator needs an expression plant or "
                                               "a built-in plant with an expression form");
  }
  return std::make_shared<const ExpressionPlant>(*form);
}

void CheckNewton(const ClosedLoopCase& spec, int k) {
  const std::string method = NewtonStepMethodName(spec.controller.newton.method);
  if (method == "pinv" && k > 1) {
    throw CodegenUnsupported("controller.newton", "\"pinv\" is generated for one input only "
                                                  "(its closed form; this plant has " +
                                                      std::to_string(k) + ")");
  }
}

double SamplePeriod(const ClosedLoopCase& spec, std::string& source) {
  if (spec.simulation.sample_period) {
    source = "simulation.sample_period";
    return *spec.simulation.sample_period;
  }
  if (!spec.simulation.loop.step_size) {
    throw CodegenUnsupported("simulation.sample_period",
                             "unset, and the loop has no step_size to take as the controller's "
                             "sample period: set one of the two");
  }
  source = "loop.step_size";
  return *spec.simulation.loop.step_size;
}

ControllerLayout Layout(const ClosedLoopCase& spec, const ControllerCodeOptions& options,
                        double h) {
  const std::shared_ptr<const ExpressionPlant> expression = RequireExpressionPlant(spec);
  const ExpressionPlant& plant = *expression;
  ControllerLayout l;
  l.prefix = options.prefix;
  l.precision = options.precision;
  l.label = std::regex_replace(spec.label, std::regex(R"(\*/|[^ -~])"), "?");
  l.n = plant.state_dimension();
  l.k = plant.input_dimension();
  l.feedforward = spec.controller.law == ControlLaw::kFeedforward;
  l.rk4_lookahead = spec.predictor.lookahead.name == "rk4";
  l.horizon = spec.predictor.horizon;
  l.lookahead_steps = StepsOf(spec.predictor.lookahead, spec.predictor.horizon);
  l.preview_ahead = spec.controller.preview == ControllerConfig::ReferencePreview::kAhead;
  l.alpha0 = spec.controller.gain.initial_alpha();
  l.alpha = spec.controller.gain.final_alpha();
  l.ramp_time = spec.controller.gain.ramp_time();
  l.newton = NewtonStepMethodName(spec.controller.newton.method);
  l.damping = spec.controller.newton.damping_or_default();
  l.cutoff = spec.controller.newton.cutoff_or_default();
  l.min_reciprocal_condition = spec.controller.min_reciprocal_condition;
  l.box = spec.controller.input_limits.has_box();
  l.lower = spec.controller.input_limits.lower;
  l.upper = spec.controller.input_limits.upper;
  l.gamma = spec.controller.input_limits.gamma;
  l.sample_period = h;
  l.rk4_loop = spec.simulation.loop.name == "rk4";
  const FixedStepGrid grid(0.0, spec.simulation.t_final, FixedStepSettings{h, std::nullopt});
  l.samples = static_cast<long>(grid.step_count());
  l.loop_steps = StepsOf(spec.simulation.loop, h);
  const double last = grid.time(grid.step_count()) - grid.time(grid.step_count() - 1);
  l.loop_steps_last =
      std::abs(last - h) > 64.0 * std::numeric_limits<double>::epsilon() * spec.simulation.t_final
          ? StepsOf(spec.simulation.loop, last)
          : l.loop_steps;
  l.stride = std::max<long>(1, std::lround(spec.simulation.output_step / h));
  l.t_final = spec.simulation.t_final;
  l.error_window = ErrorWindowOf(spec);
  l.x0 = spec.x0.size() ? spec.x0 : Vector(Vector::Zero(l.n));
  l.u0 = spec.u0.size() ? spec.u0 : Vector(Vector::Zero(l.k));
  return l;
}

// The lookahead's f and Jacobians without the constant entries, and the slope unrolled over
// the entries that are not constant zeros (the quadrotor's df/dx has 24 of 81): the dense
// n x n times n x M product was most of the generated quadrotor step. Up to kMaxSlopeTerms
// terms; a larger plant keeps the dense loops.
std::string SlopeFunctions(const ExpressionPlant& plant, const ControllerLayout& l) {
  constexpr long kMaxSlopeTerms = 20000;
  const int m = l.feedforward ? l.n + l.k : l.k;
  if (static_cast<long>(l.n) * (l.n + l.k) * m > kMaxSlopeTerms) return "";
  const expression_internal::Tape& tape = expression_internal::PlantTape(plant);
  const bool single = l.precision == CScalarType::kFloat;
  return "\n" +
         expression_internal::EmitVaryingJacobiansC(tape, l.n, l.k,
                                                    "$P_lookahead_f_and_jacobians", single) +
         "\n" + expression_internal::EmitSparseSlopeC(tape, l.n, l.k, m, "$P_slope", single);
}

}  // namespace

void CheckControllerGeneratable(const ClosedLoopCase& spec) {
  const ExpressionPlant& plant = *RequireExpressionPlant(spec);
  RequireFixedStep(spec.predictor.lookahead, "lookahead.name");
  if (spec.predictor.derivative_method != "integrator") {
    throw CodegenUnsupported("controller.derivative_method",
                             "\"" + spec.predictor.derivative_method +
                                 "\": the generator implements the exact discrete sensitivities "
                                 "(\"integrator\"), not finite differences or analytic ones");
  }
  RequireFixedStep(spec.simulation.loop, "loop.name");
  CheckNewton(spec, plant.input_dimension());
  if (!spec.controller.input_limits.constraints.empty()) {
    throw CodegenUnsupported("controller.input_limits",
                             "constraints other than the box are not generated");
  }
  if (spec.simulation.measurement_noise.enabled() || spec.simulation.input_delay_samples != 0) {
    throw CodegenUnsupported("simulation", "measurement noise and input delay are not generated");
  }
  std::string source;
  SamplePeriod(spec, source);
}

GeneratedController GenerateController(const ClosedLoopCase& spec,
                                       const ControllerCodeOptions& options) {
  if (!std::regex_match(options.prefix, std::regex("[A-Za-z_][A-Za-z0-9_]{0,57}"))) {
    throw std::invalid_argument("prefix: \"" + options.prefix +
                                "\"; must be a C identifier of at most 58 characters");
  }
  CheckControllerGeneratable(spec);
  GeneratedController out;
  out.sample_period = SamplePeriod(spec, out.sample_period_source);
  const ControllerLayout layout = Layout(spec, options, out.sample_period);
  PlantCOptions plant_options;
  plant_options.prefix = options.prefix + "_plant";
  plant_options.scalar = options.precision;
  plant_options.layout = CMatrixLayout::kRowMajor;
  const std::shared_ptr<const ExpressionPlant> expression_plant = RequireExpressionPlant(spec);
  const PlantCSource plant_source = EmitPlantC(*expression_plant, plant_options);
  const std::string plant = "/* The plant: f, its Jacobians (row-major), h and dh/dx. */\n" +
                            plant_source.declarations + "\n" + plant_source.definitions + "\n";
  const std::string reference = codegen_internal::ReferenceFunctions(*spec.reference, layout);
  const std::string slope = SlopeFunctions(*expression_plant, layout);
  const std::string& p = options.prefix;
  out.files.push_back({p + ".h", codegen_internal::ControllerHeader(layout)});
  out.files.push_back({p + ".c", codegen_internal::ControllerSource(layout, plant, reference, slope)});
  out.files.push_back({p + "_demo.c", codegen_internal::DemoSource(layout)});
  out.files.push_back({"CMakeLists.txt", codegen_internal::DemoCMakeLists(layout)});
  return out;
}

std::vector<std::filesystem::path> WriteGeneratedController(
    const GeneratedController& controller, const std::filesystem::path& directory) {
  std::filesystem::create_directories(directory);
  std::vector<std::filesystem::path> paths;
  for (const GeneratedFile& file : controller.files) {
    paths.push_back(directory / file.name);
    WriteFileAtomically(paths.back(), file.text);
  }
  return paths;
}

}  // namespace lookahead
