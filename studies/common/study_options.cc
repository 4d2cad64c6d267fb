#include "common/study_options.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <mutex>
#include <thread>
#include <limits>
#include <iostream>
#include <stdexcept>

#include <CLI/CLI.hpp>

#include "lookahead/control/control_law.h"
#include "lookahead/control/newton_flow_controller.h"
#include "lookahead/control/newton_step.h"
#include "lookahead/core/validation.h"
#include "lookahead/io/atomic_file.h"
#include "lookahead/io/output_listing.h"
#include "lookahead/io/staged_directory.h"
#include "lookahead/prediction/derivative_method.h"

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

// `newton_with_case`: the case file's Newton step decides whether --newton-damping and
// --newton-cutoff apply (StudyDescription::controller_flags_over_case_file), not --newton alone.
void CheckOptions(const StudyOptions& options, bool newton_with_case) {
  RequireName("--loop-integrator", options.loop_integrator, IntegratorNames());
  RequireName("--lookahead-integrator", options.lookahead_integrator, IntegratorNames());
  RequireName("--sensitivity", options.sensitivity, DerivativeMethodNames());
  RequireName("--preview", options.preview, ReferencePreviewNames());
  RequirePositiveOption("--dt", options.dt);
  RequirePositiveOption("--rtol", options.rtol);
  RequirePositiveOption("--atol", options.atol);
  RequirePositiveOption("--T", options.T);
  RequirePositiveOption("--alpha", options.alpha);
  RequireName("--law", options.law, ControlLawNames());
  RequireName("--newton", options.newton, NewtonStepMethodNames());
  RequirePositiveOption("--newton-damping", options.newton_damping);
  RequirePositiveOption("--barrier-gamma", options.barrier_gamma);
  if (options.newton_damping && !newton_with_case && options.newton.value_or("lu") != "damped") {
    ThrowInvalidArgument(kContext, "--newton-damping", FormatNumber(*options.newton_damping),
                         "given with --newton damped only (--newton " +
                             options.newton.value_or("lu") + " has no damping)");
  }
  if (options.newton_cutoff) {
    if (!newton_with_case && options.newton.value_or("lu") != "pinv") {
      ThrowInvalidArgument(kContext, "--newton-cutoff", FormatNumber(*options.newton_cutoff),
                           "given with --newton pinv only (--newton " +
                               options.newton.value_or("lu") + " has no cut-off)");
    }
    if (!(*options.newton_cutoff > 0.0 && *options.newton_cutoff < 1.0)) {
      ThrowInvalidArgument(kContext, "--newton-cutoff", FormatNumber(*options.newton_cutoff),
                           "in (0, 1)");
    }
  }
  if (options.input_limits) ParseInputLimitsText(*options.input_limits);
  if (options.lookahead_steps &&
      (*options.lookahead_steps < 1 || *options.lookahead_steps > kMaxLookaheadSteps)) {
    ThrowInvalidArgument(kContext, "--lookahead-steps", std::to_string(*options.lookahead_steps),
                         ">= 1 and <= " + std::to_string(kMaxLookaheadSteps));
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

bool IsDigit(char ch) { return ch >= '0' && ch <= '9'; }

std::string Shown(const std::string& text) {
  constexpr std::size_t kShownLength = 40;
  if (text.size() <= kShownLength) return "\"" + text + "\"";
  return "\"" + text.substr(0, kShownLength) + "...\" (" + std::to_string(text.size()) +
         " characters)";
}

// Digits from position i on; returns the position after them.
std::size_t SkipDigits(const std::string& text, std::size_t i) {
  while (i < text.size() && IsDigit(text[i])) ++i;
  return i;
}

// The decimal grammar: [sign] digits [. digits] [(e|E) [sign] digits], the parts allowed by
// kind; at least one digit in the mantissa.
bool IsDecimal(const std::string& text, NumberKind kind) {
  std::size_t i = 0;
  if (i < text.size() && (text[i] == '-' || text[i] == '+')) {
    if (kind == NumberKind::kUnsigned) return false;
    ++i;
  }
  const std::size_t integer_end = SkipDigits(text, i);
  std::size_t digits = integer_end - i;
  i = integer_end;
  if (kind == NumberKind::kReal && i < text.size() && text[i] == '.') {
    const std::size_t fraction_end = SkipDigits(text, i + 1);
    digits += fraction_end - i - 1;
    i = fraction_end;
  }
  if (digits == 0) return false;
  if (kind == NumberKind::kReal && i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < text.size() && (text[i] == '-' || text[i] == '+')) ++i;
    const std::size_t exponent_end = SkipDigits(text, i);
    if (exponent_end == i) return false;
    i = exponent_end;
  }
  return i == text.size();
}

const char* KindName(NumberKind kind) {
  switch (kind) {
    case NumberKind::kReal: return "a finite decimal number";
    case NumberKind::kInteger: return "a decimal integer";
    case NumberKind::kUnsigned: return "a decimal integer >= 0 without a sign";
  }
  return "a number";
}

std::optional<NumberKind> KindOfOption(const CLI::Option& option) {
  const std::string type = option.get_type_name();
  if (type.rfind("FLOAT", 0) == 0) return NumberKind::kReal;
  if (type.rfind("UINT", 0) == 0) return NumberKind::kUnsigned;
  if (type.rfind("INT", 0) == 0) return NumberKind::kInteger;
  return std::nullopt;
}

// Every numeric option, shared or the study's own, goes through CheckNumberText.
void CheckEveryNumericOption(CLI::App& app) {
  for (CLI::Option* option : app.get_options()) {
    const std::optional<NumberKind> kind = KindOfOption(*option);
    if (!kind) continue;
    option->check(CLI::Validator(
        [kind](std::string& text) { return CheckNumberText(text, *kind); }, ""));
  }
}

// What is wrong with an empty value of `option`: numbers by CheckNumberText, else the option's
// help text says what it takes.
std::string EmptyValueProblem(const CLI::Option& option) {
  if (const std::optional<NumberKind> kind = KindOfOption(option)) return CheckNumberText("", *kind);
  return "empty value; expected " + option.get_description();
}

bool TakesValue(const CLI::Option& option) { return option.get_items_expected_max() > 0; }

// "" as the value of any option that takes one (numbers have CheckNumberText already).
void CheckEveryValueIsNotEmpty(CLI::App& app) {
  for (CLI::Option* option : app.get_options()) {
    if (!TakesValue(*option) || KindOfOption(*option)) continue;
    const std::string problem = EmptyValueProblem(*option);
    option->check(CLI::Validator(
        [problem](std::string& text) { return text.empty() ? problem : std::string(); }, ""));
  }
}

// "--name=" with nothing after "=": CLI11 takes it as "--name" without its value and then takes
// the next argument as the value ("--loop-integrator= --out D" ends in "argument not expected:
// D"), so it is refused here, naming the option.
void RefuseEmptyValuesAfterEquals(const CLI::App& app, int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") return;
    if (arg.size() < 4 || arg.rfind("--", 0) != 0 || arg.back() != '=') continue;
    const CLI::Option* option = app.get_option_no_throw(arg.substr(0, arg.size() - 1));
    if (option != nullptr && TakesValue(*option)) {
      throw CLI::ValidationError(option->get_name(), EmptyValueProblem(*option));
    }
  }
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

std::string CheckNumberText(const std::string& text, NumberKind kind) {
  if (text.empty()) return std::string("empty value; must be ") + KindName(kind);
  if (!IsDecimal(text, kind)) {
    return Shown(text) + " is not " + KindName(kind) +
           " (no spaces, hexadecimal, nan or inf)";
  }
  errno = 0;
  char* end = nullptr;
  if (kind == NumberKind::kReal) {
    const double value = std::strtod(text.c_str(), &end);
    if (errno == ERANGE || !std::isfinite(value)) {
      return Shown(text) + " is out of the range of a double (magnitude between " +
             FormatNumber(std::numeric_limits<double>::min()) + " and " +
             FormatNumber(std::numeric_limits<double>::max()) + ", or 0)";
    }
  } else if (kind == NumberKind::kInteger) {
    std::strtoll(text.c_str(), &end, 10);
  } else {
    std::strtoull(text.c_str(), &end, 10);
  }
  if (errno == ERANGE) {
    return Shown(text) + " is out of the range of a " +
           (kind == NumberKind::kInteger ? "64-bit integer" : "64-bit unsigned integer");
  }
  return "";
}

void ParseRefusingEmptyValues(CLI::App& app, int argc, char** argv) {
  CheckEveryValueIsNotEmpty(app);
  RefuseEmptyValuesAfterEquals(app, argc, argv);
  app.parse(argc, argv);
}

namespace {

// One number of an --input-limits entry, by the one parser's rules.
double InputLimitNumber(const std::string& text, const std::string& entry) {
  const std::string problem = CheckNumberText(text, NumberKind::kReal);
  if (!problem.empty()) {
    ThrowInvalidArgument(kContext, "--input-limits entry", "\"" + entry + "\"",
                         "U or LO:HI with decimal numbers (" + problem + ")");
  }
  return std::strtod(text.c_str(), nullptr);
}

}  // namespace

std::vector<InputInterval> ParseInputLimitsText(const std::string& text) {
  std::vector<InputInterval> intervals;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string entry = text.substr(start, comma == std::string::npos ? std::string::npos
                                                                           : comma - start);
    const std::size_t colon = entry.find(':');
    InputInterval interval{};
    if (colon == std::string::npos) {
      const double bound = InputLimitNumber(entry, entry);
      interval = {-bound, bound};
    } else {
      interval = {InputLimitNumber(entry.substr(0, colon), entry),
                  InputLimitNumber(entry.substr(colon + 1), entry)};
    }
    if (!(interval.lower < interval.upper)) {
      ThrowInvalidArgument(kContext, "--input-limits entry", "\"" + entry + "\"",
                           "U > 0 or LO:HI with LO < HI");
    }
    intervals.push_back(interval);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return intervals;
}

std::string GivenControllerFlags(const StudyOptions& options) {
  std::string text;
  auto add = [&text](const char* flag, const std::string& value) {
    if (!text.empty()) text += " ";
    text += std::string(flag) + " " + value;
  };
  if (options.law) add("--law", *options.law);
  if (options.newton) add("--newton", *options.newton);
  if (options.newton_damping) add("--newton-damping", FormatNumber(*options.newton_damping));
  if (options.newton_cutoff) add("--newton-cutoff", FormatNumber(*options.newton_cutoff));
  if (options.input_limits) add("--input-limits", *options.input_limits);
  if (options.barrier_gamma) add("--barrier-gamma", FormatNumber(*options.barrier_gamma));
  return text;
}

bool HasControllerFlags(const StudyOptions& options) {
  return options.law || options.newton || options.newton_damping || options.newton_cutoff ||
         options.input_limits || options.barrier_gamma;
}

IntegratorConfig StudyOptions::LookaheadIntegratorConfig(IntegratorConfig paper) const {
  return ApplyLookaheadOverrides(std::move(paper), Overrides());
}

IntegratorConfig StudyOptions::LoopIntegratorConfig(IntegratorConfig paper) const {
  return ApplyLoopOverrides(std::move(paper), Overrides());
}

CaseOverrides StudyOptions::Overrides() const {
  CaseOverrides overrides;
  overrides.loop_integrator = loop_integrator;
  overrides.lookahead_integrator = lookahead_integrator;
  overrides.dt = dt;
  overrides.lookahead_steps = lookahead_steps;
  overrides.rtol = rtol;
  overrides.atol = atol;
  overrides.sensitivity = sensitivity;
  overrides.preview = preview;
  overrides.T = T;
  overrides.alpha = alpha;
  return overrides;
}

nlohmann::json StudyOptions::ToJson() const {
  return {{"out", out_requested.string()},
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
          {"law", OrNull(law)},
          {"newton", OrNull(newton)},
          {"newton_damping", OrNull(newton_damping)},
          {"newton_cutoff", OrNull(newton_cutoff)},
          {"input_limits", OrNull(input_limits)},
          {"barrier_gamma", OrNull(barrier_gamma)},
          {"quick", quick},
          {"seed", OrNull(seed)}};
}

namespace {

// ---- SIGINT / SIGTERM: remove the staged outputs, exit 128 + signal -----------------------

int g_signal_pipe[2] = {-1, -1};

void OnSignal(int signal_number) {
  const auto byte = static_cast<unsigned char>(signal_number);
  const int saved = errno;
  (void)!write(g_signal_pipe[1], &byte, 1);  // async-signal-safe; the thread does the rest
  errno = saved;
}

// A thread waits for the signal handler's byte, removes every staged directory and its lock,
// and exits with 130 (SIGINT) or 143 (SIGTERM). Installed once per process.
void InstallInterruptCleanup(const std::string& study) {
  static std::once_flag once;
  std::call_once(once, [&study] {
    if (pipe2(g_signal_pipe, O_CLOEXEC) != 0) return;
    std::thread([name = study] {
      unsigned char byte = 0;
      while (read(g_signal_pipe[0], &byte, 1) != 1) {
        if (errno != EINTR) return;
      }
      RemoveAllStagedDirectories();
      const std::string message = name + ": interrupted by " +
                                  (byte == SIGINT ? "SIGINT" : "SIGTERM") +
                                  "; the outputs of this run were removed\n";
      (void)!write(STDERR_FILENO, message.data(), message.size());
      _exit(128 + byte);
    }).detach();
    struct sigaction action = {};
    action.sa_handler = OnSignal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
  });
}

// ---- the outputs list ----------------------------------------------------------------------

// Completes summary.json's "outputs" with "files" (every file the run wrote, itself included)
// and, when the study gave none, "figures" (every PNG with its SVG), so a reader such as
// run_all never has to look at the directory.
void ListOutputs(const std::filesystem::path& dir) {
  const std::filesystem::path path = dir / "summary.json";
  if (!std::filesystem::exists(path)) return;
  nlohmann::json summary;
  std::ifstream(path) >> summary;
  nlohmann::json& outputs = summary["outputs"];
  if (!outputs.is_object()) outputs = nlohmann::json::object();
  const std::vector<std::string> files = FilesUnder(dir);
  outputs["files"] = files;
  if (!outputs.contains("figures")) {
    nlohmann::json figures = nlohmann::json::array();
    for (const std::string& file : files) {
      const std::filesystem::path png(file);
      if (png.extension() != ".png") continue;
      nlohmann::json figure = {{"png", file}};
      const std::string svg = std::filesystem::path(png).replace_extension(".svg").generic_string();
      if (std::binary_search(files.begin(), files.end(), svg)) figure["svg"] = svg;
      figures.push_back(figure);
    }
    outputs["figures"] = figures;
  }
  WriteFileAtomically(path, summary.dump(2, ' ', false,
                                         nlohmann::json::error_handler_t::replace) + "\n");
}

// ---- the steps of RunStudy -----------------------------------------------------------------

void AddSharedFlags(CLI::App& app, StudyOptions& options, std::string& out) {
  app.add_option("--out", out, "output directory (created if missing; an earlier output of this "
                               "program is replaced whole, so it holds exactly that run's "
                               "outputs; a directory holding other files is refused; a "
                               "symbolic link is followed)")
      ->capture_default_str();
  Bind(app, "--loop-integrator", options.loop_integrator,
       "integrator of the closed loop: one of " + Join(IntegratorNames()));
  Bind(app, "--lookahead-integrator", options.lookahead_integrator,
       "integrator of the lookahead simulation: one of " + Join(IntegratorNames()));
  Bind(app, "--dt", options.dt, "time step of the closed loop in seconds (> 0)");
  Bind(app, "--lookahead-steps", options.lookahead_steps,
       "fixed steps per lookahead simulation (>= 1, <= " + std::to_string(kMaxLookaheadSteps) +
           ")");
  Bind(app, "--rtol", options.rtol, "relative tolerance of adaptive integrators (> 0)");
  Bind(app, "--atol", options.atol, "absolute tolerance of adaptive integrators (> 0)");
  Bind(app, "--sensitivity", options.sensitivity,
       "how dg/du is computed: one of " + Join(DerivativeMethodNames()));
  Bind(app, "--preview", options.preview,
       "reference used by the controller: t+T (previewed) or t (current)");
  Bind(app, "--T", options.T, "lookahead horizon T in seconds (> 0); runs this one case");
  Bind(app, "--alpha", options.alpha, "controller gain alpha (> 0); runs this one case");
  Bind(app, "--law", options.law,
       "flow law of the controller: paper (Eq. 15) or feedforward (adds r'(t+T) - dg/dx f)");
  Bind(app, "--newton", options.newton,
       "Newton direction: lu (paper), damped (damped least squares) or pinv (pseudo-inverse)");
  Bind(app, "--newton-damping", options.newton_damping,
       "lambda of --newton damped (> 0, default 1e-3)");
  Bind(app, "--newton-cutoff", options.newton_cutoff,
       "relative singular-value cut-off of --newton pinv (in (0, 1), default 1e-8)");
  Bind(app, "--input-limits", options.input_limits,
       "input box kept by an integral control barrier function: U (|u_i| <= U), LO:HI, or one "
       "entry per input, comma-separated (write --input-limits=-1:2 for a negative LO)");
  Bind(app, "--barrier-gamma", options.barrier_gamma,
       "gamma of the barrier (> 0, 1/s; default 20): forward Euler with gamma dt <= 1 never "
       "leaves the box");
  app.add_flag("--quick", options.quick, "a reduced set of cases (smoke test)");
  Bind(app, "--seed", options.seed, "seed of the random number generator (0 to 2^64 - 1)");
}

// Parses and checks; returns the exit status when the run stops here (help or usage error).
std::optional<int> ParseAndCheck(int argc, char** argv, const StudyDescription& description,
                                 StudyOptions& options) {
  const std::string& name = description.name;
  CLI::App app{description.summary, name};
  std::string out = "results/" + name;
  try {
    AddSharedFlags(app, options, out);
    if (description.add_flags) description.add_flags(app);
    CheckEveryNumericOption(app);
  } catch (const std::exception& error) {
    std::cerr << name << ": " << OneLine(error.what()) << "\n";
    return 1;
  }
  app.footer("Exit status: 0 success, 2 usage error (nothing written), 1 failure, 130 / 143 "
             "interrupted by SIGINT / SIGTERM (nothing written).");
  try {
    ParseRefusingEmptyValues(app, argc, argv);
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
    options.out_requested = out;
    CheckOptions(options, description.controller_flags_over_case_file);
    if (!description.takes_controller_flags && HasControllerFlags(options)) {
      throw std::invalid_argument("Invalid command line: " + GivenControllerFlags(options) +
                                  ": " + name + " runs no tracking case that the controller "
                                  "variants apply to; drop the flag");
    }
    if (description.validate) description.validate(options);
    if (!description.takes_seed && options.seed) {
      throw std::invalid_argument("Invalid command line: --seed " + std::to_string(*options.seed) +
                                  ": " + name + " draws no random numbers; drop it");
    }
  } catch (const std::invalid_argument& error) {
    std::cerr << name << ": " << OneLine(error.what()) << "\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << name << ": " << OneLine(error.what()) << "\n";
    return 1;
  }
  return std::nullopt;
}

// The body of a process that writes nothing, with RunStudy's mapping of exceptions.
int RunWithoutOutput(const std::string& name, const StudyOptions& options,
                     const std::function<int(const StudyOptions&)>& body) {
  try {
    return body(options);
  } catch (const std::invalid_argument& error) {
    std::cerr << name << ": " << OneLine(error.what()) << "\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << name << ": " << OneLine(error.what()) << "\n";
    return 1;
  }
}

}  // namespace

int RunStudy(int argc, char** argv, const StudyDescription& description,
             const std::function<int(const StudyOptions&)>& body) {
  const std::string& name = description.name;
  StudyOptions options;
  options.study = name;
  for (int i = 0; i < argc; ++i) options.command_line.emplace_back(argv[i]);
  if (const std::optional<int> status = ParseAndCheck(argc, argv, description, options)) {
    return *status;
  }
  if (!description.writes_output) return RunWithoutOutput(name, options, body);
  InstallInterruptCleanup(name);
  try {
    std::optional<StagedDirectory> stage;
    try {
      stage.emplace(options.out_requested, name, "--out");
      options.out = stage->path();
    } catch (const std::invalid_argument& error) {
      std::cerr << name << ": " << OneLine(error.what()) << "\n";
      return 2;
    }
    // A body that returns (even with a failure status, e.g. a check that failed but whose
    // summary says so) has written its outputs: they go in place together.
    const int status = body(options);
    ListOutputs(stage->path());
    stage->Commit();
    return status;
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
