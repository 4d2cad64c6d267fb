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
#include "settings_section.h"
#include "toml_document.h"

namespace lookahead {

using cases_internal::KeysOfTable;
using cases_internal::ReadSettingsOfTable;
using cases_internal::SectionReader;
using cases_internal::SettingSizes;

namespace {

constexpr const char* kMemoryless = "a memoryless plant y = g(u) has no state and no lookahead";

// [controller]: the settings of the schema (T, alpha or alpha_schedule, preview,
// derivative_method, the controller variants and [controller.input_limits]) and kind.
void ReadController(SectionReader controller, CaseFile& file, const SettingSizes& sizes,
                    bool memoryless) {
  if (memoryless) {
    for (const char* key : {"T", "preview", "derivative_method"}) controller.Refuse(key, kMemoryless);
    cases_internal::RefuseControllerVariants(controller, kMemoryless);
  }
  ReadSettingsOfTable(controller, sizes, file.settings,
                      memoryless ? std::vector<std::string>{"T"} : std::vector<std::string>{});
  if (std::optional<SectionReader> limits = controller.OptionalTable("input_limits")) {
    if (limits->Has("lower") || limits->Has("upper")) {  // a box has both bounds
      limits->Require("lower");
      limits->Require("upper");
    }  // a gamma alone is refused by the schema's rule: no box reads it
    ReadSettingsOfTable(*limits, sizes, file.settings);
    limits->Finish(KeysOfTable("controller.input_limits"));
  }
  controller.OptionalChoice("kind", cases_internal::ControllerKindNames());
  controller.Finish(KeysOfTable("controller", {"kind", "input_limits"}));
}

// [loop] / [lookahead]: the integrator settings of the schema.
void ReadIntegrator(std::optional<SectionReader> table, CaseFile& file, const SettingSizes& sizes) {
  if (!table) return;
  ReadSettingsOfTable(*table, sizes, file.settings);
  table->Finish(KeysOfTable(table->path()));
}

// [simulation]: t_final, x0, u0, output_step, sample_period (the schema's).
void ReadSimulation(SectionReader simulation, CaseFile& file, const SettingSizes& sizes,
                    bool memoryless) {
  if (memoryless) {
    simulation.Refuse("x0", kMemoryless);
    simulation.Refuse("sample_period", kMemoryless);
  }
  ReadSettingsOfTable(simulation, sizes, file.settings);
  simulation.Finish(KeysOfTable("simulation"));
}

// Applies the file's settings from `first` on to its tracking case, each at its key when its
// apply function refuses it (an alpha schedule GainSchedule refuses).
void ApplyFileSettings(CaseFile& file, std::size_t first) {
  for (std::size_t i = first; i < file.settings.size(); ++i) {
    const GivenSetting& g = file.settings[i];
    try {
      file.closed_loop = ApplyGivenSettings(file.closed_loop, {g});
    } catch (const std::invalid_argument& error) {
      file.Fail(g.setting->file_key, error.what());
    }
  }
}

// The box of [controller.input_limits] has lower < upper in every input.
void RequireInputBoxOrdered(const CaseFile& file) {
  const InputLimits& box = file.closed_loop.controller.input_limits;
  for (Eigen::Index i = 0; i < box.lower.size() && i < box.upper.size(); ++i) {
    if (box.lower(i) < box.upper(i)) continue;
    const std::string index = "[" + std::to_string(i) + "]";
    file.Fail("controller.input_limits.upper", "upper" + index + " = " + FormatNumber(box.upper(i)) +
                                                   " must be > lower" + index + " = " +
                                                   FormatNumber(box.lower(i)));
  }
}

// The rule "a setting the case would not read is refused" over the file's own settings, at the
// key of the setting refused (the schema's message, e.g. a newton_damping without newton =
// "damped", a tolerance of a fixed-step integrator).
void RequireFileSettingsRead(const CaseFile& file) {
  try {
    RequireSettingsRead(file.closed_loop, file.settings);
  } catch (const InvalidSettingValue& error) {
    for (const GivenSetting& g : file.settings) {
      if (g.setting->name != error.setting()) continue;
      std::string message = error.what();
      const std::string prefix = g.origin + ": ";
      if (message.rfind(prefix, 0) == 0) message = message.substr(prefix.size());
      file.Fail(g.setting->file_key, message);
    }
    throw;
  }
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
  if (!analysis) return;
  const std::size_t first = file.settings.size();
  ReadSettingsOfTable(*analysis, SettingSizes{}, file.settings);  // error_window
  ApplyFileSettings(file, first);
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
    if (!(0.0 <= (*window)(0) && (*window)(0) < (*window)(1) &&
          (*window)(1) <= c.simulation.t_final)) {
      analysis->FailAt("lyapunov_window", "must be inside [0, t_final = " +
                                              FormatNumber(c.simulation.t_final) + "], a < b");
    }
  }
  a.floquet = analysis->OptionalString("floquet");
  if (a.floquet && *a.floquet != "loop" && *a.floquet != "continuous") {
    analysis->FailAt("floquet", "is \"" + *a.floquet + "\"; must be \"loop\" or \"continuous\"");
  }
  // The analyses' own keys (not settings of the closed-loop case) beside the schema's.
  analysis->Finish(KeysOfTable("analysis", {"target", "T_range", "alpha_range", "map_T",
                                            "map_alpha", "confirmation_t_final",
                                            "lyapunov_window", "floquet"}));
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
  if (!c.simulation.sample_period) {
    file.Fail("simulation.sample_period",
              "missing required key: controller.kind = \"nmpc\" solves once per sample period, "
              "its shooting interval");
  }
  if (!IsFixedStepIntegratorName(c.predictor.lookahead.name)) {
    file.Fail("lookahead.name", "\"" + c.predictor.lookahead.name +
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
  check("loop", [&] { ValidateIntegratorConfig(c.simulation.loop); });
  check("lookahead", [&] { ValidateIntegratorConfig(c.predictor.lookahead); });
  check("simulation", [&] { ResolveSimulationConfig(SimulationConfigOf(c)); });
  const auto [a, b] = ErrorWindowOf(c);
  if (!(0.0 <= a && a < b && b <= c.simulation.t_final)) {
    file.Fail("analysis.error_window", "must be inside [0, t_final = " +
                                           FormatNumber(c.simulation.t_final) + "], a < b");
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
    if (c.predictor.lookahead.name != "euler" && c.predictor.lookahead.name != "rk4") {
      file.Fail("lookahead.name", "\"" + c.predictor.lookahead.name +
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
  const SettingSizes sizes{n, k};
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
    ReadController(controller, file, sizes, memoryless);
  }
  if (memoryless) root.Refuse("lookahead", kMemoryless);
  ReadIntegrator(root.OptionalTable("loop"), file, sizes);
  ReadIntegrator(root.OptionalTable("lookahead"), file, sizes);
  ReadSimulation(root.Table("simulation"), file, sizes, memoryless);
  ApplyFileSettings(file, 0);
  if (!file.is_nmpc()) RequireInputBoxOrdered(file);
  ReadAnalysis(root.OptionalTable("analysis"), file, k, memoryless);
  root.Finish({"label", "plant", "reference", "controller", "loop", "lookahead", "simulation",
               "analysis", "nmpc"});
  RequireFileSettingsRead(file);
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
  spec.alpha = c.controller.gain.final_alpha();
  spec.T = c.predictor.horizon;
  return spec;
}

MemorylessFlowSettings CaseMemorylessFlowSettings(const CaseFile& file) {
  if (!file.memoryless_plant) file.Fail("plant.type", "not a memoryless plant");
  const ClosedLoopCase& c = file.closed_loop;
  if (ErrorWindowOf(c)[1] != c.simulation.t_final) {
    file.Fail("analysis.error_window", "a memoryless flow's window must end at t_final = " +
                                           FormatNumber(c.simulation.t_final));
  }
  MemorylessFlowSettings settings;
  settings.gain = c.controller.gain;
  settings.loop = c.simulation.loop;
  settings.t_final = c.simulation.t_final;
  settings.output_step = c.simulation.output_step;
  settings.window_start = ErrorWindowOf(c)[0];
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
  std::vector<GivenSetting> given = file.settings;  // layer 0 under the overrides' layer 1
  given.insert(given.end(), overrides.given().begin(), overrides.given().end());
  RequireSettingsRead(file.closed_loop, given);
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
