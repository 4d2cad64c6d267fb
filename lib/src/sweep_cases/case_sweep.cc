#include "lookahead/sweep/case_sweep.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <toml++/toml.h>

#include "lookahead/analysis/case_boundary.h"
#include "lookahead/analysis/equilibrium.h"
#include "lookahead/simulation/case_settings.h"
#include "lookahead/simulation/closed_loop_case.h"
#include "lookahead/simulation/metrics.h"
#include "lookahead/simulation/simulation_config.h"

namespace lookahead {
namespace {

constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();
constexpr std::size_t kMaxValuesCheckedPerAxis = 1000;

[[noreturn]] void ThrowFieldError(const std::string& field, const std::string& message) {
  throw std::invalid_argument("Invalid grid field " + field + ": " + message);
}

bool StartsWith(const std::string& text, const std::string& prefix) {
  return text.compare(0, prefix.size(), prefix) == 0;
}

// Keys whose values are TOML integers when the file does not set them.
bool IsIntegerKey(const std::string& key) {
  for (const char* suffix : {"step_count", "max_steps", "points", "seed"}) {
    const std::string s = suffix;
    if (key.size() >= s.size() && key.compare(key.size() - s.size(), s.size(), s) == 0) {
      return true;
    }
  }
  return false;
}

// Writes a grid value as table[name], typed like the value it replaces (existing; nullptr for a
// key the file does not set): text, an integer or a floating-point number.
void PutValue(const std::string& field, const std::string& key, const SweepValue& value,
              const toml::node* existing, toml::table& table, const std::string& name) {
  if (!value.is_number()) {
    if (existing && !existing->is_string()) {
      ThrowFieldError(field, "\"" + value.text + "\" is a name; the file's value is not text");
    }
    table.insert_or_assign(name, value.text);
    return;
  }
  const double number = *value.number;
  const bool integral = std::floor(number) == number && std::abs(number) < 9.007199254740992e15;
  // An integer where the file has one (or the key counts something); otherwise, and for a
  // fraction, a floating-point number: the loader refuses it by name where it needs an integer.
  const bool wants_integer = existing ? existing->is_integer() : IsIntegerKey(key);
  if (wants_integer && integral) {
    table.insert_or_assign(name, static_cast<std::int64_t>(number));
  } else {
    table.insert_or_assign(name, number);
  }
}

// Writes value at the dotted key (segments, an optional [i] on the last) of the table.
void SetKey(toml::table& root, const std::string& field, const std::string& key,
            const SweepValue& value) {
  toml::table* table = &root;
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = key.find('.', start);
    std::string segment = key.substr(start, dot == std::string::npos ? std::string::npos
                                                                     : dot - start);
    if (dot == std::string::npos) {
      const std::size_t bracket = segment.find('[');
      if (bracket == std::string::npos) {
        PutValue(field, key, value, table->get(segment), *table, segment);
        return;
      }
      const std::size_t index = std::stoul(segment.substr(bracket + 1));
      const std::string name = segment.substr(0, bracket);
      toml::array* array = table->get_as<toml::array>(name);
      if (!array) ThrowFieldError(field, name + " is not an array in the case file");
      if (index >= array->size()) {
        ThrowFieldError(field, "index " + std::to_string(index) + " beyond " + name + "'s " +
                                   std::to_string(array->size()) + " entries (indices from 0)");
      }
      if (!value.is_number()) ThrowFieldError(field, "\"" + value.text + "\" is not a number");
      const bool integer = array->get(index)->is_integer();
      array->erase(array->cbegin() + static_cast<std::ptrdiff_t>(index));
      if (integer && std::floor(*value.number) == *value.number) {
        array->insert(array->cbegin() + static_cast<std::ptrdiff_t>(index),
                      static_cast<std::int64_t>(*value.number));
      } else {
        array->insert(array->cbegin() + static_cast<std::ptrdiff_t>(index), *value.number);
      }
      return;
    }
    toml::node* next = table->get(segment);
    if (!next) {
      table->insert(segment, toml::table{});
      next = table->get(segment);
    }
    if (!next->is_table()) ThrowFieldError(field, segment + " is not a table in the case file");
    table = next->as_table();
    start = dot + 1;
  }
}

// The case file's key a field stands for ("lookahead.integrator" is lookahead.name): the two
// kept aliases of the schema's sweep keys loop.name and lookahead.name.
std::string FileKey(const std::string& field) {
  if (field == "loop.integrator") return "loop.name";
  if (field == "lookahead.integrator") return "lookahead.name";
  return field;
}

// The schema's entry a field sets by its sweep key (or a kept alias); nullptr for the keys of
// the file that are not settings (plant.*, reference.*, model.*, an entry simulation.x0[1],
// the fields of controller.alpha_schedule, the analyses' keys), written into the file.
// @throws std::invalid_argument for a noise.* or delay.* field that is no sweep key.
const CaseSetting* SettingOfField(const std::string& field) {
  const CaseSetting* setting = FindCaseSettingBySweepKey(FileKey(field));
  if (setting == nullptr && (StartsWith(field, "noise.") || StartsWith(field, "delay."))) {
    std::string keys;
    for (const CaseSetting& s : CaseSettings()) {
      if (StartsWith(s.sweep_key, "noise.") || StartsWith(s.sweep_key, "delay.")) {
        keys += (keys.empty() ? "" : ", ") + s.sweep_key;
      }
    }
    ThrowFieldError(field, "unknown setting (" + keys + ")");
  }
  return setting;
}

// The setting whose case-file key a field written into the file lies in (controller.alpha_schedule
// for controller.alpha_schedule.final, simulation.x0 for simulation.x0[1]); nullptr for none.
const CaseSetting* SettingContaining(const std::string& field) {
  for (const CaseSetting& s : CaseSettings()) {
    if (s.file_key.empty() || !StartsWith(field, s.file_key)) continue;
    const char next = field.size() > s.file_key.size() ? field[s.file_key.size()] : '\0';
    if (next == '\0' || next == '.' || next == '[') return &s;
  }
  return nullptr;
}

bool Excludes(const CaseSetting& a, const CaseSetting& b) {
  const auto names = [](const CaseSetting& x, const CaseSetting& y) {
    return std::find(x.excludes.begin(), x.excludes.end(), y.name) != x.excludes.end();
  };
  return &a == &b || names(a, b) || names(b, a);
}

std::string Serialise(const toml::table& table) {
  std::ostringstream text;
  text << table;
  return text.str();
}

// "controller.alpha=2 loop.name=rk4": the point's values.
std::string PointText(const SweepPoint& point) {
  std::string text;
  for (const auto& [field, value] : point.values) {
    text += (text.empty() ? "" : " ") + field + "=" + value.text;
  }
  return text;
}

// The point's settings over the file, as overrides with the flags' (a grid field never sets
// what a flag sets: CheckGrid). @throws std::invalid_argument "Invalid grid point
// controller.alpha=-1: controller.alpha = -1: must be a number > 0".
CaseOverrides PointOverrides(const CaseOverrides& overrides, const SweepPoint& point) {
  CaseOverrides given = overrides;
  for (const auto& [field, value] : point.values) {
    const CaseSetting* setting = SettingOfField(field);
    if (setting == nullptr) continue;
    const std::string origin = "grid point " + field + "=" + value.text;
    try {
      given.Set(setting->name, ParseSettingText(*setting, value.text), origin);
    } catch (const InvalidSettingValue& error) {
      throw std::invalid_argument("Invalid " + origin + ": " + error.what());
    }
  }
  return given;
}

// The point's case: the file with the point's keys that are not settings written into it and
// its settings over it (ApplyCaseOverrides: a key of the file the point leaves unread is
// refused); under mismatch its model is the same file with the model.* keys as plant
// parameters.
ClosedLoopCase BuildCase(const CaseFile& file, const CaseOverrides& overrides,
                         const SweepPoint& point) {
  const CaseOverrides given = PointOverrides(overrides, point);
  toml::table plant_table = toml::parse(file.text, file.source);
  bool mismatched = false;
  bool rewritten = false;
  for (const auto& [field, value] : point.values) {
    if (SettingOfField(field)) continue;
    if (StartsWith(field, "model.")) {
      mismatched = true;
      continue;
    }
    SetKey(plant_table, field, FileKey(field), value);
    rewritten = true;
  }
  // Positions in messages are those of the file rewritten with the point's values.
  const std::string source = file.source + " with " + PointText(point);
  ClosedLoopCase spec;
  try {
    const CaseFile loaded = rewritten ? ParseCaseText(Serialise(plant_table), source) : file;
    spec = ApplyCaseOverrides(loaded, given).closed_loop;
    spec.label = loaded.closed_loop.label;
    if (mismatched) {
      toml::table model_table = plant_table;
      for (const auto& [field, value] : point.values) {
        if (StartsWith(field, "model.")) {
          SetKey(model_table, field, "plant." + field.substr(6), value);
        }
      }
      spec.model = ParseCaseText(Serialise(model_table), source + " (model)").closed_loop.plant;
    }
  } catch (const InvalidSettingValue& error) {
    const std::string message = error.what();
    if (StartsWith(message, "grid point ")) throw std::invalid_argument("Invalid " + message);
    throw std::invalid_argument("Invalid grid point " + PointText(point) + ": " + message);
  } catch (const std::invalid_argument& error) {
    const std::string message = error.what();
    if (StartsWith(message, "Invalid grid field ")) throw;
    throw std::invalid_argument("the case file refuses this point: " + message);
  }
  return spec;
}

// A grid field that sets what a flag sets (the same setting, or one it excludes: --alpha and
// controller.alpha_schedule.final, --dt and loop.step_size): refused, naming both.
void RefuseFieldsSetByOverrides(const SweepGrid& grid, const CaseOverrides& overrides) {
  for (const SweepAxis& axis : grid.axes()) {
    const CaseSetting* setting = SettingOfField(axis.field);
    if (setting == nullptr) setting = SettingContaining(axis.field);
    if (setting == nullptr) continue;
    for (const GivenSetting& g : overrides.given()) {
      if (!Excludes(*g.setting, *setting)) continue;
      throw std::invalid_argument("Invalid command line: " +
                                  (g.origin.empty() ? g.setting->name : g.origin) +
                                  " and --grid " + axis.field + " set the same setting; give one");
    }
  }
}

// The fields whose values choose the integrators a point runs (IntegratorsRunBy), and so
// whether it reads the --rtol and --atol overrides.
bool ChoosesIntegrators(const std::string& field) {
  for (const char* chooser : {"loop.name", "loop.integrator", "lookahead.name",
                              "lookahead.integrator", "controller.derivative_method"}) {
    if (field == chooser) return true;
  }
  return false;
}

// The values of the axes `chosen` at combination `c` of them (the others at their first value):
// row-major over the chosen axes for a product grid, index c of each for a zip.
SweepPoint ChoiceAt(const SweepGrid& grid, const std::vector<std::size_t>& chosen, std::size_t c) {
  const std::vector<SweepAxis>& axes = grid.axes();
  std::vector<std::size_t> index(axes.size(), 0);
  for (std::size_t i = chosen.size(); i-- > 0;) {
    const std::size_t count = axes[chosen[i]].values.size();
    index[chosen[i]] = grid.combination() == SweepCombination::kZip ? c : c % count;
    c /= count;
  }
  SweepPoint point;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    point.values.emplace_back(axes[a].field, axes[a].values[index[a]]);
  }
  return point;
}

// The overrides at every distinct choice of the grid's integrators: a point that would not read
// one (RequireSettingsRead: --rtol where every integrator is fixed-step) is refused up front,
// named.
void RequireOverridesReadAtEveryChoice(const CaseFile& file,
                                                const CaseOverrides& overrides,
                                                const SweepGrid& grid) {
  if (overrides.empty()) return;
  std::vector<std::size_t> chosen;
  std::size_t choices = 1;
  for (std::size_t a = 0; a < grid.axes().size(); ++a) {
    if (!ChoosesIntegrators(grid.axes()[a].field)) continue;
    chosen.push_back(a);
    if (grid.combination() == SweepCombination::kProduct) choices *= grid.axes()[a].values.size();
  }
  if (grid.combination() == SweepCombination::kZip && !chosen.empty()) choices = grid.size();
  std::set<std::vector<std::string>> seen;
  for (std::size_t c = 0; c < choices; ++c) {
    const SweepPoint point = ChoiceAt(grid, chosen, c);
    std::vector<std::string> key;
    std::string where;
    for (std::size_t a : chosen) {
      key.push_back(point.values[a].second.text);
      where += (where.empty() ? "" : " ") + point.values[a].first + "=" +
               point.values[a].second.text;
    }
    if (!seen.insert(key).second) continue;
    try {
      RequireSettingsRead(BuildCase(file, overrides, point), overrides.given());
    } catch (const std::invalid_argument& error) {
      const std::string message = error.what();
      if (StartsWith(message, "Invalid grid ")) throw;
      throw std::invalid_argument(
          "Invalid grid point " + (where.empty() ? std::string("(every point)") : where) + ": " +
          message);
    }
  }
}

std::vector<std::string> ColumnsOf(CaseSweepWhat what) {
  if (what == CaseSweepWhat::kMetrics) {
    return {"error_integral", "mean_abs_error", "final_abs_error", "max_abs_output",
            "peak_abs_input", "peak_abs_input_rate", "divergence_time", "lookahead_steps"};
  }
  std::vector<std::string> columns;
  for (const char* loop : {"continuous", "loop"}) {
    columns.push_back(std::string(loop) + "_crossings");
    for (int i = 1; i <= kCaseSweepCrossings; ++i) {
      columns.push_back(std::string(loop) + "_tstar_" + std::to_string(i));
    }
  }
  return columns;
}

SweepRow MetricsRow(const ClosedLoopCase& spec) {
  const ClosedLoopCaseRun run = RunClosedLoopCase(spec);
  // A diverged row gets the metrics up to its divergence (the window cut at the last sample).
  const TrackingMetrics m = ComputeMetricsUpToDivergence(run.result, ErrorWindowOf(spec));
  const SimulationResult& r = run.result;
  double final_error = kNoValue;
  if (r.sample_count() > 0) {
    const auto last = static_cast<Eigen::Index>(r.sample_count() - 1);
    final_error = (r.references.row(last) - r.outputs.row(last)).norm();
  }
  SweepRow row;
  row.values = {m.error_integral,     m.mean_abs_error, final_error,
                m.max_abs_output,     m.peak_abs_input, m.peak_abs_input_rate,
                m.divergence_time,    static_cast<double>(r.lookahead.steps)};
  if (m.diverged) {  // diverged, solver_failure or singular_jacobian: the run's status
    row.status = RunStatusName(r.status);
    row.reason = r.divergence_reason;
  }
  return row;
}

SweepRow BoundaryRow(const CaseFile& file, const ClosedLoopCase& c) {
  CaseFile loaded = file;
  loaded.closed_loop = c;
  CaseBoundarySpec spec = CaseBoundarySpecAtEquilibrium(loaded);
  const SimulationConfig resolved = ResolveSimulationConfig(c.simulation);
  const double dt = resolved.loop.step_size ? *resolved.loop.step_size
                                            : resolved.output_step /
                                                  resolved.loop.step_count.value_or(1);
  spec.loops = {{"continuous", 0.0},
                {c.simulation.loop.name, c.simulation.sample_period.value_or(dt)}};
  spec.lookahead = {c.predictor.lookahead, c.predictor.derivative_method};
  spec.T_range = file.analysis.T_range;
  SweepRow row;
  for (const CaseBoundaryRow& boundary : FindCaseBoundaries(spec)) {
    row.values.push_back(static_cast<double>(boundary.crossings.size()));
    for (int i = 0; i < kCaseSweepCrossings; ++i) {
      const auto n = static_cast<std::size_t>(i);
      row.values.push_back(n < boundary.crossings.size() ? boundary.crossings[n].location
                                                         : kNoValue);
    }
  }
  return row;
}

}  // namespace

CaseSweepWhat ParseCaseSweepWhat(const std::string& name) {
  if (name == "metrics") return CaseSweepWhat::kMetrics;
  if (name == "boundary") return CaseSweepWhat::kBoundary;
  throw std::invalid_argument("Invalid --what: \"" + name + "\"; must be one of metrics, boundary");
}

std::string CaseSweepWhatName(CaseSweepWhat what) {
  return what == CaseSweepWhat::kMetrics ? "metrics" : "boundary";
}

CaseSweep::CaseSweep(CaseFile file, CaseSweepWhat what, CaseOverrides overrides)
    : file_(std::move(file)), what_(what), overrides_(std::move(overrides)),
      columns_(ColumnsOf(what)) {
  if (!file_.closed_loop.plant) {
    file_.Fail("plant.type", "sweep runs the closed loop of a plant with state; a memoryless "
                             "plant has none");
  }
  // A boundary row analyses the equilibrium of the case's constant target: refused up front,
  // as the boundary program refuses it, rather than as a failed row at every point.
  if (what_ == CaseSweepWhat::kBoundary) CaseEquilibriumTarget(file_);
}

ClosedLoopCase CaseSweep::CaseAt(const SweepPoint& point) const {
  return BuildCase(file_, overrides_, point);
}

void CaseSweep::CheckGrid(const SweepGrid& grid) const {
  RefuseFieldsSetByOverrides(grid, overrides_);
  const std::vector<SweepAxis>& axes = grid.axes();
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const std::size_t count = axes[a].values.size();
    std::vector<std::size_t> checked;
    for (std::size_t v = 0; v < count; ++v) {
      if (count <= kMaxValuesCheckedPerAxis || v == 0 || v + 1 == count) checked.push_back(v);
    }
    for (std::size_t v : checked) {
      SweepPoint point;
      for (std::size_t b = 0; b < axes.size(); ++b) {
        point.values.emplace_back(axes[b].field, axes[b].values[b == a ? v : 0]);
      }
      try {
        ValidateClosedLoopCase(BuildCase(file_, overrides_, point));
      } catch (const std::invalid_argument& error) {
        const std::string message = error.what();
        if (StartsWith(message, "Invalid grid ")) throw;
        ThrowFieldError(axes[a].field, axes[a].values[v].text + ": " + message);
      }
    }
  }
  RequireOverridesReadAtEveryChoice(file_, overrides_, grid);
}

SweepRow CaseSweep::Evaluate(const SweepPoint& point) const {
  const ClosedLoopCase spec = BuildCase(file_, overrides_, point);
  return what_ == CaseSweepWhat::kMetrics ? MetricsRow(spec) : BoundaryRow(file_, spec);
}

}  // namespace lookahead
