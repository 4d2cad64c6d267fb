#include "common/study_options.h"

#include <algorithm>
#include <exception>
#include <iostream>
#include <stdexcept>

#include "lookahead/core/validation.h"
#include "lookahead/io/atomic_file.h"

namespace lookahead {
namespace {

constexpr const char* kContext = "command line";

std::string Join(const std::vector<std::string>& names) {
  std::string joined;
  for (const std::string& name : names) {
    if (!joined.empty()) joined += ", ";
    joined += name;
  }
  return joined;
}

void RequireName(const char* flag, const std::optional<std::string>& value,
                 const std::vector<std::string>& valid) {
  if (!value) return;
  if (std::find(valid.begin(), valid.end(), *value) == valid.end()) {
    ThrowInvalidArgument(kContext, flag, "\"" + *value + "\"", "one of " + Join(valid));
  }
}

void RequirePositiveOption(const char* flag, const std::optional<double>& value) {
  if (value) RequirePositive(kContext, flag, *value);
}

void CheckOptions(const StudyOptions& options) {
  RequireName("--loop-integrator", options.loop_integrator, IntegratorNames());
  RequireName("--lookahead-integrator", options.lookahead_integrator, IntegratorNames());
  RequireName("--sensitivity", options.sensitivity, SensitivityMethodNames());
  RequireName("--preview", options.preview, PreviewModeNames());
  RequirePositiveOption("--dt", options.dt);
  RequirePositiveOption("--rtol", options.rtol);
  RequirePositiveOption("--atol", options.atol);
  RequirePositiveOption("--T", options.T);
  RequirePositiveOption("--alpha", options.alpha);
  if (options.lookahead_steps && *options.lookahead_steps < 1) {
    ThrowInvalidArgument(kContext, "--lookahead-steps", std::to_string(*options.lookahead_steps),
                         ">= 1");
  }
}

// Messages are reported on one line.
std::string OneLine(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

std::string EndWithNewline(std::string text) {
  if (text.empty() || text.back() != '\n') text += '\n';
  return text;
}

template <typename T>
void Bind(CLI::App& app, const char* flag, std::optional<T>& target, const std::string& help) {
  // CLI11 2.1 fills std::optional only with CLI11_STD_OPTIONAL; a callback works everywhere.
  app.add_option_function<T>(flag, [&target](const T& value) { target = value; }, help);
}

template <typename T>
nlohmann::json OrNull(const std::optional<T>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

}  // namespace

const std::vector<std::string>& SensitivityMethodNames() {
  static const std::vector<std::string> kNames = {"integrator", "finite-difference", "analytic"};
  return kNames;
}

const std::vector<std::string>& PreviewModeNames() {
  static const std::vector<std::string> kNames = {"t+T", "t"};
  return kNames;
}

IntegratorConfig StudyOptions::LookaheadIntegratorConfig(IntegratorConfig paper) const {
  if (lookahead_integrator) paper.name = *lookahead_integrator;
  if (lookahead_steps) {
    paper.step_count = *lookahead_steps;
    paper.step_size.reset();
  }
  if (rtol) paper.rtol = *rtol;
  if (atol) paper.atol = *atol;
  return paper;
}

IntegratorConfig StudyOptions::LoopIntegratorConfig(IntegratorConfig paper) const {
  if (loop_integrator) paper.name = *loop_integrator;
  if (rtol) paper.rtol = *rtol;
  if (atol) paper.atol = *atol;
  return paper;
}

nlohmann::json StudyOptions::ToJson() const {
  return {{"out", out.string()},
          {"loop_integrator", OrNull(loop_integrator)},
          {"lookahead_integrator", OrNull(lookahead_integrator)},
          {"dt", OrNull(dt)},
          {"lookahead_steps", OrNull(lookahead_steps)},
          {"rtol", OrNull(rtol)},
          {"atol", OrNull(atol)},
          {"sensitivity", OrNull(sensitivity)},
          {"preview", OrNull(preview)},
          {"T", OrNull(T)},
          {"alpha", OrNull(alpha)},
          {"quick", quick},
          {"seed", OrNull(seed)}};
}

int RunStudy(int argc, char** argv, const StudyDescription& description,
             const std::function<int(const StudyOptions&)>& body) {
  const std::string& name = description.name;
  StudyOptions options;
  options.study = name;
  for (int i = 0; i < argc; ++i) options.command_line.emplace_back(argv[i]);

  CLI::App app{description.summary, name};
  std::string out = "results/" + name;
  try {
    app.add_option("--out", out, "output directory (created if missing)")->capture_default_str();
    Bind(app, "--loop-integrator", options.loop_integrator,
         "integrator of the closed loop: one of " + Join(IntegratorNames()));
    Bind(app, "--lookahead-integrator", options.lookahead_integrator,
         "integrator of the lookahead simulation: one of " + Join(IntegratorNames()));
    Bind(app, "--dt", options.dt, "time step of the closed loop in seconds (> 0)");
    Bind(app, "--lookahead-steps", options.lookahead_steps,
         "fixed steps per lookahead simulation (>= 1)");
    Bind(app, "--rtol", options.rtol, "relative tolerance of adaptive integrators (> 0)");
    Bind(app, "--atol", options.atol, "absolute tolerance of adaptive integrators (> 0)");
    Bind(app, "--sensitivity", options.sensitivity,
         "how dg/du is computed: one of " + Join(SensitivityMethodNames()));
    Bind(app, "--preview", options.preview,
         "reference used by the controller: t+T (previewed) or t (current)");
    Bind(app, "--T", options.T, "lookahead horizon T in seconds (> 0); runs this one case");
    Bind(app, "--alpha", options.alpha, "controller gain alpha (> 0); runs this one case");
    app.add_flag("--quick", options.quick, "a reduced set of cases (smoke test)");
    Bind(app, "--seed", options.seed, "seed of the random number generator");
    if (description.add_flags) description.add_flags(app);
  } catch (const std::exception& error) {
    std::cerr << name << ": " << OneLine(error.what()) << "\n";
    return 1;
  }
  app.footer("Exit status: 0 success, 2 usage error (nothing written), 1 failure.");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << EndWithNewline(app.help());
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    std::cout << EndWithNewline(app.help("", CLI::AppFormatMode::All));
    return 0;
  } catch (const CLI::ParseError& error) {
    std::cerr << name << ": " << OneLine(error.what()) << " (see --help)\n";
    return 2;
  }

  try {
    options.out = out;
    CheckOptions(options);
    if (description.validate) description.validate(options);
    EnsureWritableDirectory(options.out);
  } catch (const std::invalid_argument& error) {
    std::cerr << name << ": " << OneLine(error.what()) << "\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << name << ": " << OneLine(error.what()) << "\n";
    return 1;
  }

  try {
    return body(options);
  } catch (const std::invalid_argument& error) {
    std::cerr << name << ": " << OneLine(error.what()) << "\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << name << ": " << OneLine(error.what()) << "\n";
    return 1;
  } catch (...) {
    std::cerr << name << ": unknown exception\n";
    return 1;
  }
}

}  // namespace lookahead
