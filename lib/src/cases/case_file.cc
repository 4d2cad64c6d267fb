#include "lookahead/cases/case_file.h"

#include <array>

#include "lookahead/analysis/equilibrium.h"
#include "lookahead/analysis/stability_map.h"
#include "lookahead/core/validation.h"
#include "lookahead/reporting/closed_loop_case_report.h"
#include "lookahead/reporting/nmpc_options_report.h"
#include "case_file_text.h"
#include "controller_variants_section.h"
#include "nmpc_section.h"
#include "plant_section.h"
#include "reference_section.h"
#include "section_reader.h"
#include "toml_document.h"

namespace lookahead {

using cases_internal::SectionReader;

namespace {

constexpr const char* kMemoryless = "a memoryless plant y = g(u) has no state and no lookahead";

// [controller]: T, alpha or alpha_schedule, preview, derivative_method and the controller
// variants (controller_variants_section.h) for a plant with k inputs.
void ReadController(SectionReader controller, ClosedLoopCase& c, int k, bool memoryless) {
  if (memoryless) {
    for (const char* key : {"T", "preview", "derivative_method"}) controller.Refuse(key, kMemoryless);
    cases_internal::RefuseControllerVariants(controller, kMemoryless);
  } else {
    cases_internal::ReadControllerVariants(controller, c, k);
    c.T = controller.Number("T");
    if (!(c.T > 0.0)) controller.FailAt("T", FormatNumber(c.T) + "; the horizon must be > 0");
    c.preview = ParseReferencePreview(
        controller.OptionalChoice("preview", ReferencePreviewNames()).value_or("t+T"));
    c.sensitivity =
        controller.OptionalChoice("derivative_method", DerivativeMethodNames()).value_or("integrator");
  }
  if (controller.Has("alpha") && controller.Has("alpha_schedule")) {
    controller.FailAt("alpha_schedule", "give alpha or alpha_schedule, not both");
  }
  const std::optional<double> alpha = controller.OptionalNumber("alpha");
  std::optional<SectionReader> schedule = controller.OptionalTable("alpha_schedule");
  std::optional<std::array<double, 3>> ramp;  // initial, final, ramp_time
  if (schedule) {
    ramp = std::array<double, 3>{schedule->Number("initial"), schedule->Number("final"),
                                 schedule->Number("ramp_time")};
    schedule->Finish({"initial", "final", "ramp_time"});
  }
  try {
    if (alpha) c.gain = GainSchedule(*alpha);
    if (ramp) c.gain = GainSchedule::Ramp((*ramp)[0], (*ramp)[1], (*ramp)[2]);
  } catch (const std::invalid_argument& error) {
    controller.FailAt(alpha ? "alpha" : "alpha_schedule", error.what());
  }
  controller.OptionalChoice("kind", cases_internal::ControllerKindNames());
  std::vector<std::string> known = {"kind", "T", "alpha", "alpha_schedule", "preview",
                                    "derivative_method"};
  for (const std::string& key : cases_internal::ControllerVariantKeys()) known.push_back(key);
  controller.Finish(known);
}

// [loop] / [lookahead]: the IntegratorConfig fields over the paper's settings `config`.
void ReadIntegrator(std::optional<SectionReader> table, IntegratorConfig& config) {
  if (!table) return;
  if (std::optional<std::string> name = table->OptionalChoice("name", IntegratorNames())) {
    config.name = *name;
    if (!IsFixedStepIntegratorName(config.name)) {  // the paper's step settings go with it
      config.step_size.reset();
      config.step_count.reset();
    }
  }
  const std::optional<double> step_size = table->OptionalNumber("step_size");
  const std::optional<int> step_count = table->OptionalInteger("step_count", 1, 100000000);
  if (step_size || step_count) {
    config.step_size = step_size;
    config.step_count = step_count;
  }
  for (const char* key : {"rtol", "atol"}) {
    const std::optional<double> tolerance = table->OptionalNumber(key);
    if (!tolerance) continue;
    if (!IntegratorReadsTolerances(config.name)) {  // read by the adaptive schemes only
      table->FailAt(key, FormatNumber(*tolerance) + ": the fixed-step integrator " + config.name +
                             " reads no tolerance (it reads step_size or step_count); give an "
                             "adaptive name with it, or drop it");
    }
    (std::string(key) == "rtol" ? config.rtol : config.atol) = *tolerance;
  }
  // max_steps and sensitivity_error_control: read by the adaptive schemes only, likewise.
  const auto refuse_on_fixed_step = [&](const char* key, const std::string& value) {
    if (IntegratorReadsTolerances(config.name)) return;
    table->FailAt(key, value + ": the fixed-step integrator " + config.name + " reads no " +
                           key + " (it reads step_size or step_count); give an adaptive name "
                           "with it, or drop it");
  };
  if (std::optional<long> steps = table->OptionalLong("max_steps", 1, 1000000000L)) {
    refuse_on_fixed_step("max_steps", std::to_string(*steps));
    config.max_steps = *steps;
  }
  if (std::optional<bool> control = table->OptionalBoolean("sensitivity_error_control")) {
    refuse_on_fixed_step("sensitivity_error_control", *control ? "true" : "false");
    config.sensitivity_error_control = *control;
  }
  table->Finish({"name", "step_size", "step_count", "rtol", "atol", "max_steps",
                 "sensitivity_error_control"});
}

// [simulation]: t_final, x0, u0, output_step, sample_period.
void ReadSimulation(SectionReader simulation, ClosedLoopCase& c, int n, int k, bool memoryless) {
  c.t_final = simulation.Number("t_final");
  if (!(c.t_final > 0.0)) simulation.FailAt("t_final", "must be > 0 (the run is [0, t_final])");
  if (memoryless) {
    simulation.Refuse("x0", kMemoryless);
    simulation.Refuse("sample_period", kMemoryless);
  } else {
    c.x0 = simulation.OptionalVector("x0", n).value_or(Vector());
  }
  c.u0 = simulation.OptionalVector("u0", k).value_or(Vector());
  c.output_step = simulation.Number("output_step", c.output_step);
  c.sample_period = simulation.OptionalNumber("sample_period");
  simulation.Finish({"t_final", "x0", "u0", "output_step", "sample_period"});
}

BoundaryRange ReadRange(std::optional<SectionReader> range, BoundaryRange value) {
  if (!range) return value;
  value.min = range->Number("min", value.min);
  value.max = range->Number("max", value.max);
  value.points =
      range->OptionalInteger("points", 2, kMaxBoundaryRangePoints).value_or(value.points);
  value.logarithmic = range->OptionalBoolean("logarithmic").value_or(value.logarithmic);
  if (!(value.min > 0.0)) range->FailAt("min", "must be > 0");
  if (!(value.max > value.min)) range->FailAt("max", "must be > min = " + FormatNumber(value.min));
  range->Finish({"min", "max", "points", "logarithmic"});
  return value;
}

// [analysis]: error_window, target, T_range, alpha_range, map_T, map_alpha,
// confirmation_t_final, lyapunov_window, floquet.
void ReadAnalysis(std::optional<SectionReader> analysis, CaseFile& file, int k, bool memoryless) {
  ClosedLoopCase& c = file.closed_loop;
  c.error_window = {0.0, c.t_final};
  if (!analysis) return;
  if (std::optional<Vector> window = analysis->OptionalVector("error_window", 2)) {
    c.error_window = {(*window)(0), (*window)(1)};
  }
  if (memoryless) {
    for (const char* key : {"target", "T_range", "alpha_range", "map_T", "map_alpha",
                            "confirmation_t_final", "lyapunov_window", "floquet"}) {
      analysis->Refuse(key, kMemoryless);
    }
  }
  CaseAnalysis& a = file.analysis;
  a.target = analysis->OptionalVector("target", k);
  a.T_range = ReadRange(analysis->OptionalTable("T_range"), a.T_range);
  a.alpha_range = ReadRange(analysis->OptionalTable("alpha_range"), a.alpha_range);
  a.map_T = ReadRange(analysis->OptionalTable("map_T"), a.map_T);
  a.map_alpha = ReadRange(analysis->OptionalTable("map_alpha"), a.map_alpha);
  if (static_cast<long long>(a.map_T.points) * a.map_alpha.points > kMaxGridPoints) {
    analysis->FailAt(analysis->Has("map_alpha") ? "map_alpha" : "map_T",
                     "the (T, alpha) map would have " + std::to_string(a.map_T.points) + " x " +
                         std::to_string(a.map_alpha.points) + " points; the limit is " +
                         std::to_string(kMaxGridPoints) + " (map_T.points x map_alpha.points)");
  }
  a.confirmation_t_final = analysis->Number("confirmation_t_final", a.confirmation_t_final);
  if (!(a.confirmation_t_final > 0.0)) analysis->FailAt("confirmation_t_final", "must be > 0");
  if (std::optional<Vector> window = analysis->OptionalVector("lyapunov_window", 2)) {
    a.lyapunov_window = std::array<double, 2>{(*window)(0), (*window)(1)};
    if (!(0.0 <= (*window)(0) && (*window)(0) < (*window)(1) && (*window)(1) <= c.t_final)) {
      analysis->FailAt("lyapunov_window", "must be inside [0, t_final = " +
                                              FormatNumber(c.t_final) + "], a < b");
    }
  }
  a.floquet = analysis->OptionalString("floquet");
  if (a.floquet && *a.floquet != "loop" && *a.floquet != "continuous") {
    analysis->FailAt("floquet", "is \"" + *a.floquet + "\"; must be \"loop\" or \"continuous\"");
  }
  analysis->Finish({"error_window", "target", "T_range", "alpha_range", "map_T", "map_alpha",
                    "confirmation_t_final", "lyapunov_window", "floquet"});
}

// "step_size" of "loop: Invalid IntegratorConfig: step_size = 0; must be > 0".
std::string FieldOfMessage(const std::string& message) {
  const std::size_t invalid = message.find("Invalid ");
  if (invalid == std::string::npos) return "";
  const std::size_t colon = message.find(": ", invalid);
  if (colon == std::string::npos) return "";
  const std::size_t equals = message.find(" = ", colon + 2);
  if (equals == std::string::npos) return "";
  return message.substr(colon + 2, equals - colon - 2);
}

// The key of the file that a ValidateClosedLoopCase failure is about.
std::string KeyOfValidationError(ClosedLoopCasePart part, const std::string& field) {
  switch (part) {
    case ClosedLoopCasePart::kCase:
      return field == "error_window" ? "analysis.error_window" : field;
    case ClosedLoopCasePart::kLoop: return "loop." + field;
    case ClosedLoopCasePart::kLookahead: return "lookahead." + field;
    case ClosedLoopCasePart::kPredictor:
      if (field == "horizon") return "controller.T";
      if (field.rfind("lookahead.", 0) == 0) return field;
      if (field.rfind("plant", 0) == 0) return "plant";
      return "controller.derivative_method";
    case ClosedLoopCasePart::kSimulation:
      if (field.rfind("loop.", 0) == 0) return field;
      return field.empty() ? "simulation" : "simulation." + field;
    case ClosedLoopCasePart::kController:
      if (field.rfind("u0", 0) == 0) return "simulation.u0";
      if (field == "damping") return "controller.newton_damping";
      if (field == "singular_value_cutoff") return "controller.newton_cutoff";
      if (field == "gamma" || field == "lower" || field == "upper") {
        return "controller.input_limits." + field;
      }
      return field.rfind("[lower, upper]", 0) == 0 ? "controller.input_limits" : "controller";
  }
  return "";
}

// What an NMPC case needs beyond its [nmpc] keys: a sample period (the shooting interval), a
// fixed-step lookahead (exact discrete sensitivities), valid integrators and loop settings,
// the error window inside the run.
}  // namespace

void ValidateNmpcCase(const CaseFile& file) {
  const ClosedLoopCase& c = file.closed_loop;
  if (!c.sample_period) {
    file.Fail("simulation.sample_period",
              "missing required key: controller.kind = \"nmpc\" solves once per sample period, "
              "its shooting interval");
  }
  if (!IsFixedStepIntegratorName(c.lookahead.name)) {
    file.Fail("lookahead.name", "\"" + c.lookahead.name +
                                    "\": the NMPC's shooting intervals need a fixed-step scheme "
                                    "(euler, rk4, odeint-rk4), whose discrete sensitivities are "
                                    "exact");
  }
  const auto check = [&](const std::string& prefix, const auto& body) {
    try {
      body();
    } catch (const std::invalid_argument& error) {
      const std::string field = FieldOfMessage(error.what());
      file.Fail(field.empty() ? prefix : prefix + "." + field, error.what());
    }
  };
  check("loop", [&] { ValidateIntegratorConfig(c.loop); });
  check("lookahead", [&] { ValidateIntegratorConfig(c.lookahead); });
  check("simulation", [&] { ResolveSimulationConfig(SimulationConfigOf(c)); });
  const auto& [a, b] = c.error_window;
  if (!(0.0 <= a && a < b && b <= c.t_final)) {
    file.Fail("analysis.error_window", "must be inside [0, t_final = " +
                                           FormatNumber(c.t_final) + "], a < b");
  }
  check("nmpc", [&] {
    ValidateNmpcOptions(file.nmpc, c.plant->input_dimension(), c.plant->output_dimension());
  });
  if (file.nmpc.hessian == "exact") {
    if (!c.plant->has_second_derivatives()) {
      file.Fail("nmpc.hessian", "\"exact\": the Lagrangian's Hessian needs the plant's second "
                                "derivatives; plant \"" + c.plant->name() +
                                    "\" has none (expression plants, inverted-pendulum and lti "
                                    "have them)");
    }
    if (c.lookahead.name != "euler" && c.lookahead.name != "rk4") {
      file.Fail("lookahead.name", "\"" + c.lookahead.name +
                                      "\": nmpc.hessian = \"exact\" needs euler or rk4 (the "
                                      "schemes with second-order sensitivities)");
    }
  }
}

namespace {

void ValidateAtKeys(const CaseFile& file) {
  try {
    ValidateClosedLoopCase(file.closed_loop);
  } catch (const InvalidClosedLoopCase& error) {
    file.Fail(KeyOfValidationError(error.part(), FieldOfMessage(error.what())), error.what());
  }
}

std::string StemOf(const std::string& source_name) {
  const std::string stem = std::filesystem::path(source_name).stem().string();
  return stem.empty() ? "case" : stem;
}

}  // namespace

SourcePosition CaseFile::PositionOf(const std::string& key) const {
  std::string prefix = key;
  while (!prefix.empty()) {
    const auto found = positions.find(prefix);
    if (found != positions.end()) return found->second;
    const std::size_t cut = prefix.find_last_of(".[");
    prefix = cut == std::string::npos ? "" : prefix.substr(0, cut);
  }
  return {};
}

void CaseFile::Fail(const std::string& key, const std::string& message) const {
  throw CaseFileError(source, PositionOf(key), key, message);
}

CaseFile ParseCaseText(const std::string& text, const std::string& source_name) {
  cases_internal::CheckCaseTextSize(text.size(), source_name);
  const cases_internal::TomlNode document = cases_internal::ParseTomlDocument(text, source_name);
  CaseFile file;
  file.source = source_name;
  file.text = text;
  SectionReader root(document, "", source_name, &file.positions);
  ClosedLoopCase& c = file.closed_loop;
  c.label = root.OptionalString("label").value_or(StemOf(source_name));
  const cases_internal::PlantSection plant = cases_internal::ReadPlantSection(root.Table("plant"));
  const bool memoryless = plant.memoryless != nullptr;
  c.plant = plant.plant;
  file.memoryless_plant = plant.memoryless;
  const int k = memoryless ? plant.memoryless->dimension() : plant.plant->input_dimension();
  const int n = memoryless ? 0 : plant.plant->state_dimension();
  cases_internal::ReferenceSection reference =
      cases_internal::ReadReferenceSection(root.Table("reference"), k);
  c.reference = reference.reference;
  file.constant_reference = reference.constant_value;
  const SectionReader controller = root.Table("controller");
  file.controller_kind = SectionReader(controller)
                             .OptionalChoice("kind", cases_internal::ControllerKindNames())
                             .value_or("newton-flow");
  if (file.is_nmpc()) {
    if (memoryless) controller.FailAt("kind", kMemoryless);
    cases_internal::ReadNmpcController(controller, file.nmpc, k);
    cases_internal::ReadNmpcSection(root.OptionalTable("nmpc"), file.nmpc, k,
                                    plant.plant->output_dimension());
  } else {
    root.Refuse("nmpc", "controller.kind = \"newton-flow\" (set kind = \"nmpc\" to run the "
                        "NMPC)");
    ReadController(controller, c, k, memoryless);
  }
  if (memoryless) root.Refuse("lookahead", kMemoryless);
  ReadIntegrator(root.OptionalTable("loop"), c.loop);
  ReadIntegrator(root.OptionalTable("lookahead"), c.lookahead);
  ReadSimulation(root.Table("simulation"), c, n, k, memoryless);
  ReadAnalysis(root.OptionalTable("analysis"), file, k, memoryless);
  root.Finish({"label", "plant", "reference", "controller", "loop", "lookahead", "simulation",
               "analysis", "nmpc"});
  if (file.is_nmpc()) {
    ValidateNmpcCase(file);
  } else if (!memoryless) {
    ValidateAtKeys(file);
  }
  return file;
}

CaseFile LoadCaseFile(const std::filesystem::path& path) {
  return ParseCaseText(cases_internal::ReadCaseFileText(path), path.string());
}

Vector CaseEquilibriumTarget(const CaseFile& file) {
  if (file.analysis.target) return *file.analysis.target;
  if (file.constant_reference) return *file.constant_reference;
  file.Fail("reference", "the equilibrium analysis needs a constant target: a reference of type "
                         "\"constant\", or [analysis] target = [...]");
}

CaseBoundarySpec CaseBoundarySpecAtEquilibrium(const CaseFile& file) {
  const ClosedLoopCase& c = file.closed_loop;
  CaseBoundarySpec spec;
  spec.plant = c.plant;
  spec.target = CaseEquilibriumTarget(file);
  EquilibriumOptions start;
  start.initial_x = c.x0;
  start.initial_u = c.u0;
  spec.equilibrium = FindEquilibrium(*c.plant, spec.target, start);
  spec.alpha = c.gain.final_alpha();
  spec.T = c.T;
  return spec;
}

MemorylessFlowSettings CaseMemorylessFlowSettings(const CaseFile& file) {
  if (!file.memoryless_plant) file.Fail("plant.type", "not a memoryless plant");
  const ClosedLoopCase& c = file.closed_loop;
  if (c.error_window[1] != c.t_final) {
    file.Fail("analysis.error_window", "a memoryless flow's window must end at t_final = " +
                                           FormatNumber(c.t_final));
  }
  MemorylessFlowSettings settings;
  settings.gain = c.gain;
  settings.loop = c.loop;
  settings.t_final = c.t_final;
  settings.output_step = c.output_step;
  settings.window_start = c.error_window[0];
  settings.u0 = c.u0;
  try {
    ValidateMemorylessFlowSettings(settings);
  } catch (const std::invalid_argument& error) {
    const std::string field = FieldOfMessage(error.what());
    const bool simulation_field = field == "t_final" || field == "output_step" || field == "u0";
    const std::string key = field == "window_start" ? "analysis.error_window"
                            : simulation_field      ? "simulation." + field
                            : field.rfind("loop.", 0) == 0 ? field
                                                           : "loop." + field;
    file.Fail(key, error.what());
  }
  return settings;
}

CaseFile ApplyCaseOverrides(CaseFile file, const CaseOverrides& overrides) {
  file.closed_loop = ApplyCaseOverrides(std::move(file.closed_loop), overrides);
  file.closed_loop.label = MarkOverriddenLabel(file.closed_loop.label, CaseOverridesToJson(overrides));
  return file;
}

nlohmann::json CaseFileToJson(const CaseFile& file) {
  nlohmann::json json = {{"path", file.source}, {"text", file.text}};
  if (file.is_nmpc()) {
    json["controller"] = {{"kind", "nmpc"}};
    json["nmpc"] = NmpcOptionsToJson(file.nmpc);
  } else if (!file.memoryless_plant) {
    json["controller"] = cases_internal::ControllerVariantsToJson(file.closed_loop);
  }
  return json;
}

}  // namespace lookahead
