#include "common/study_options.h"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <thread>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <CLI/CLI.hpp>

#include "io/test_directory.h"
#include "lookahead/core/errors.h"
#include "lookahead/reporting/closed_loop_case_report.h"
#include "lookahead/simulation/closed_loop_case.h"

namespace lookahead {
namespace {

using ::lookahead::testing::ScratchDirectory;

// Runs RunStudy on {"demo", args...} and records whether the body ran and what stderr said.
struct StudyRun {
  int status = -1;
  bool body_ran = false;
  StudyOptions options;
  std::string stderr_text;
  std::string stdout_text;
};

// The demo study draws random numbers (takes --seed), as integrator_comparison and platoon do.
StudyDescription DemoStudy() {
  StudyDescription description{"demo", "A demo study.", {}, {}};
  description.takes_seed = true;
  return description;
}

StudyRun RunWith(std::vector<std::string> args, const std::function<int(const StudyOptions&)>& body,
            const StudyDescription& description = DemoStudy()) {
  args.insert(args.begin(), "demo");
  std::vector<char*> argv;
  for (std::string& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);
  StudyRun run;
  std::ostringstream captured_err;
  std::ostringstream captured_out;
  std::streambuf* old_err = std::cerr.rdbuf(captured_err.rdbuf());
  std::streambuf* old_out = std::cout.rdbuf(captured_out.rdbuf());
  run.status = RunStudy(static_cast<int>(args.size()), argv.data(), description,
                        [&](const StudyOptions& options) {
                          run.body_ran = true;
                          run.options = options;
                          return body(options);
                        });
  std::cerr.rdbuf(old_err);
  std::cout.rdbuf(old_out);
  run.stderr_text = captured_err.str();
  run.stdout_text = captured_out.str();
  return run;
}

int Succeed(const StudyOptions&) { return 0; }

TEST(StudyOptionsTest, NoFlagsMeansPaperSettingsAndDefaultOut) {
  ScratchDirectory dir;
  const auto previous = std::filesystem::current_path();
  std::filesystem::current_path(dir.path());
  const StudyRun run = RunWith({}, Succeed);
  std::filesystem::current_path(previous);
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  EXPECT_EQ(run.options.study, "demo");
  EXPECT_EQ(run.options.out_requested, std::filesystem::path("results/demo"));
  EXPECT_TRUE(std::filesystem::is_directory(dir.path() / "results" / "demo"));
  EXPECT_TRUE(run.options.settings.empty());
  EXPECT_FALSE(run.options.seed);
  EXPECT_FALSE(run.options.quick);
  EXPECT_EQ(run.options.command_line, std::vector<std::string>{"demo"});
}

TEST(StudyOptionsTest, EveryFlagIsParsed) {
  ScratchDirectory dir;
  const auto out = dir.path() / "out";
  const StudyRun run = RunWith({"--out", out.string(), "--loop-integrator", "cvodes-bdf",
                           "--lookahead-integrator=euler", "--dt", "0.001", "--lookahead-steps",
                           "20", "--rtol", "1e-6", "--atol", "1e-9", "--sensitivity",
                           "finite-difference", "--preview", "t", "--T", "0.25", "--alpha", "12.5",
                           "--quick", "--seed", "42"},
                          Succeed);
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  const StudyOptions& o = run.options;
  EXPECT_EQ(o.out_requested, out);
  EXPECT_TRUE(std::filesystem::is_directory(out));
  EXPECT_EQ(o.Text("loop_integrator"), "cvodes-bdf");
  EXPECT_EQ(o.Text("lookahead_integrator"), "euler");
  EXPECT_EQ(o.Number("dt"), 0.001);
  EXPECT_EQ(o.Number("lookahead_steps"), 20);
  EXPECT_EQ(o.Number("rtol"), 1e-6);
  EXPECT_EQ(o.Number("atol"), 1e-9);
  EXPECT_EQ(o.Text("derivative_method"), "finite-difference");
  EXPECT_EQ(o.Text("preview"), "t");
  EXPECT_EQ(o.Number("T"), 0.25);
  EXPECT_EQ(o.Number("alpha"), 12.5);
  // Each setting's origin is its flag.
  for (const GivenSetting& g : o.settings.given()) EXPECT_EQ(g.origin, g.setting->flag);
  EXPECT_TRUE(o.quick);
  EXPECT_EQ(o.seed, 42u);
  ASSERT_EQ(o.command_line.size(), 25u);  // argv[0] + 11 flag-value pairs + 2 single words
  EXPECT_EQ(o.command_line.front(), "demo");
  EXPECT_EQ(o.command_line[5], "--lookahead-integrator=euler");
  EXPECT_EQ(o.command_line.back(), "42");

  const nlohmann::json json = o.ToJson();
  EXPECT_EQ(json.at("T"), 0.25);
  EXPECT_EQ(json.at("preview"), "t");
  EXPECT_EQ(json.at("sensitivity"), "finite-difference");
  EXPECT_EQ(json.at("lookahead_steps"), 20);
  // A large integer keeps its digits (the summary records 1000000, not 1).
  const StudyRun steps = RunWith({"--out", (dir.path() / "steps").string(), "--lookahead-steps",
                                  "1000000"},
                                 Succeed);
  ASSERT_EQ(steps.status, 0) << steps.stderr_text;
  EXPECT_EQ(steps.options.ToJson().at("lookahead_steps"), 1000000);
  EXPECT_EQ(CaseOverridesToJson(steps.options.settings).at("lookahead_steps"), 1000000);
  EXPECT_TRUE(json.at("newton_damping").is_null()) << "every shared flag, null when not given";
  EXPECT_EQ(json.at("seed"), 42);

  IntegratorConfig paper;
  paper.name = "rk4";
  paper.step_size = 0.01;
  const IntegratorConfig lookahead = o.LookaheadIntegratorConfig(paper);
  EXPECT_EQ(lookahead.name, "euler");
  EXPECT_EQ(lookahead.step_count, 20);
  EXPECT_FALSE(lookahead.step_size.has_value());
  // --rtol reaches the adaptive loop only: euler reads no tolerance.
  EXPECT_EQ(lookahead.rtol, IntegratorConfig{}.rtol);
  EXPECT_EQ(o.LoopIntegratorConfig(paper).name, "cvodes-bdf");
  EXPECT_EQ(o.LoopIntegratorConfig(paper).rtol, 1e-6);
}

TEST(StudyOptionsTest, PreviewAcceptsTPlusT) {
  ScratchDirectory dir;
  const StudyRun run = RunWith({"--out", dir.path().string(), "--preview", "t+T"}, Succeed);
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  EXPECT_EQ(run.options.Text("preview"), "t+T");
  EXPECT_TRUE(run.options.ToJson().at("dt").is_null());
}

TEST(StudyOptionsTest, HelpPrintsUsageExitsZeroAndRunsNothing) {
  const StudyRun run = RunWith({"--help"}, Succeed);
  EXPECT_EQ(run.status, 0);
  EXPECT_FALSE(run.body_ran);
  EXPECT_NE(run.stdout_text.find("A demo study."), std::string::npos);
  EXPECT_NE(run.stdout_text.find("--lookahead-integrator"), std::string::npos);
  EXPECT_NE(run.stdout_text.find("cvodes-bdf"), std::string::npos) << "lists valid names";
}

// Each bad command line: exit status 2, the body does not run, one line naming the problem,
// and nothing is written into the output directory (it is not even created).
struct BadCase {
  std::vector<std::string> args;
  std::string expected_in_message;
};

TEST(StudyOptionsTest, UsageErrorsExitTwoWithoutRunningOrWriting) {
  ScratchDirectory dir;
  std::ofstream(dir.path() / "regular_file") << "x";
  const std::string out = (dir.path() / "out").string();
  const std::vector<BadCase> cases = {
      {{"--no-such-flag"}, "--no-such-flag"},
      {{"--T", "-1"}, "Invalid command line: --T: controller.T = -1: must be a number > 0"},
      {{"--T", "nan"}, "--T: controller.T = nan: must be a number > 0"},
      {{"--dt", "0"}, "--dt: dt = 0: must be a number > 0"},
      {{"--dt", "abc"}, "abc"},
      {{"--dt"}, "--dt"},
      {{"--alpha", "-2"}, "--alpha: controller.alpha = -2"},
      {{"--rtol", "0"}, "--rtol: rtol = 0"},
      {{"--atol", "-1e-9"}, "--atol: atol = -1e-9"},
      {{"--lookahead-steps", "0"}, "--lookahead-steps: lookahead.step_count = 0: must be an integer >= 1"},
      {{"--lookahead-steps", "2.5"}, "2.5"},
      {{"--lookahead-integrator", "foo"}, "--lookahead-integrator: lookahead.name = \"foo\": must be one of euler"},
      {{"--loop-integrator", "rk5"}, "cvodes-bdf, cvodes-adams, odeint-rk4, odeint-dopri5"},
      {{"--sensitivity", "adjoint"}, "integrator, finite-difference, analytic"},
      {{"--preview", "x"}, "--preview: controller.preview = \"x\": must be one of t+T, t"},
      {{"--seed", "minus"}, "minus"},
  };
  for (const BadCase& bad : cases) {
    std::vector<std::string> args = {"--out", out};
    args.insert(args.end(), bad.args.begin(), bad.args.end());
    const StudyRun run = RunWith(args, Succeed);
    EXPECT_EQ(run.status, 2) << bad.args.front();
    EXPECT_FALSE(run.body_ran) << bad.args.front();
    EXPECT_EQ(run.stderr_text.rfind("demo: ", 0), 0u) << run.stderr_text;
    EXPECT_NE(run.stderr_text.find(bad.expected_in_message), std::string::npos)
        << "message: " << run.stderr_text;
    EXPECT_EQ(std::count(run.stderr_text.begin(), run.stderr_text.end(), '\n'), 1)
        << "one line: " << run.stderr_text;
    EXPECT_FALSE(std::filesystem::exists(out)) << "nothing written for " << bad.args.front();
  }
}

TEST(StudyOptionsTest, OutUnderARegularFileExitsTwo) {
  ScratchDirectory dir;
  std::ofstream(dir.path() / "regular_file") << "x";
  for (const auto& out : {dir.path() / "regular_file", dir.path() / "regular_file" / "sub"}) {
    const StudyRun run = RunWith({"--out", out.string()}, Succeed);
    EXPECT_EQ(run.status, 2);
    EXPECT_FALSE(run.body_ran);
    EXPECT_NE(run.stderr_text.find("Invalid output directory: --out = " + out.string()),
              std::string::npos)
        << run.stderr_text;
  }
}

TEST(StudyOptionsTest, BodyExceptionsMapToExitStatuses) {
  ScratchDirectory dir;
  const std::vector<std::string> args = {"--out", dir.path().string()};
  StudyRun run = RunWith(args, [](const StudyOptions&) -> int {
    throw std::invalid_argument("Invalid LookaheadConfig: horizon = -1; must be > 0");
  });
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.stderr_text, "demo: Invalid LookaheadConfig: horizon = -1; must be > 0\n");

  run = RunWith(args, [](const StudyOptions&) -> int {
    throw SolverError("cvodes-bdf", "CV_TOO_MUCH_WORK", -1, 0.5, 1e-3, "CVode");
  });
  EXPECT_EQ(run.status, 1);
  EXPECT_EQ(run.stderr_text.rfind("demo: ", 0), 0u) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("CV_TOO_MUCH_WORK"), std::string::npos) << run.stderr_text;
  EXPECT_EQ(std::count(run.stderr_text.begin(), run.stderr_text.end(), '\n'), 1);

  run = RunWith(args, [](const StudyOptions&) -> int { throw 7; });
  EXPECT_EQ(run.status, 1);

  run = RunWith(args, [](const StudyOptions&) { return 3; });
  EXPECT_EQ(run.status, 3) << "the body's status is returned";
}

TEST(StudyOptionsTest, StudySpecificFlagsAndValidation) {
  ScratchDirectory dir;
  const auto out = dir.path() / "out";
  int cars = 4;
  StudyDescription description{"platoon", "Platoon study.", {}, {}};
  description.add_flags = [&cars](CLI::App& app) {
    app.add_option("--cars", cars, "number of cars")->check(CLI::Range(1, 100));
  };
  description.validate = [&cars](const StudyOptions& options) {
    if (options.quick && cars > 10) {
      throw std::invalid_argument("Invalid command line: --cars = " + std::to_string(cars) +
                                  "; must be <= 10 with --quick");
    }
  };
  StudyRun run = RunWith({"--out", out.string(), "--cars", "7"}, Succeed, description);
  EXPECT_EQ(run.status, 0) << run.stderr_text;
  EXPECT_EQ(cars, 7);

  std::filesystem::remove_all(out);
  run = RunWith({"--out", out.string(), "--cars", "0"}, Succeed, description);
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.stderr_text.rfind("platoon: ", 0), 0u) << run.stderr_text;
  EXPECT_FALSE(std::filesystem::exists(out));

  run = RunWith({"--out", out.string(), "--cars", "20", "--quick"}, Succeed, description);
  EXPECT_EQ(run.status, 2);
  EXPECT_FALSE(run.body_ran);
  EXPECT_NE(run.stderr_text.find("--cars = 20"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(out));
}

// One parser for every numeric flag, shared or the study's own.
TEST(StudyOptionsTest, CheckNumberTextAcceptsDecimalsOnly) {
  for (const char* good : {"1", "-2.5e-3", ".5", "5.", "+3", "1E6", "0"}) {
    EXPECT_EQ(CheckNumberText(good, NumberKind::kReal), "") << good;
  }
  for (const char* bad : {"", " 1", "1 ", "1x", "0x10", "nan", "NaN", "inf", "-inf",
                          "infinity", "1e999", "1e-999", "1e", ".", "-", "1,5"}) {
    EXPECT_NE(CheckNumberText(bad, NumberKind::kReal), "") << '"' << bad << '"';
  }
  EXPECT_EQ(CheckNumberText("-3", NumberKind::kInteger), "");
  EXPECT_NE(CheckNumberText("2.5", NumberKind::kInteger), "");
  EXPECT_NE(CheckNumberText("1e3", NumberKind::kInteger), "");
  EXPECT_NE(CheckNumberText("99999999999999999999", NumberKind::kInteger), "");
  EXPECT_EQ(CheckNumberText("18446744073709551615", NumberKind::kUnsigned), "");
  EXPECT_NE(CheckNumberText("18446744073709551616", NumberKind::kUnsigned), "");
  EXPECT_NE(CheckNumberText("-1", NumberKind::kUnsigned), "");
  // A long value is shown shortened, not as a 300-digit number.
  const std::string long_text(400, '9');
  EXPECT_LT(CheckNumberText(long_text + "x", NumberKind::kReal).size(), 200u);
}

TEST(StudyOptionsTest, EveryNumericFlagRefusesNanInfEmptyJunkHexAndOutOfRange) {
  ScratchDirectory dir;
  const std::string out = (dir.path() / "out").string();
  double min_time = 0.5;
  int repetitions = 3;
  StudyDescription description{"demo", "A demo study.", {}, {}};
  description.add_flags = [&](CLI::App& app) {
    app.add_option("--min-time", min_time, "seconds")->check(CLI::PositiveNumber);
    app.add_option("--repetitions", repetitions, "count");
  };
  const std::vector<std::string> real_flags = {"--dt", "--rtol", "--atol", "--T", "--alpha",
                                               "--min-time"};
  const std::vector<std::string> bad_reals = {"nan", "inf", "-inf", "", " 0.1", "0.1 ",
                                              "0.1x", "0x10", "1e999"};
  for (const std::string& flag : real_flags) {
    for (const std::string& value : bad_reals) {
      const StudyRun run = RunWith({"--out", out, flag, value}, Succeed, description);
      EXPECT_EQ(run.status, 2) << flag << " '" << value << "'";
      EXPECT_FALSE(run.body_ran) << flag << " '" << value << "'";
      const std::string named = flag == "--min-time" ? "demo: " + flag
                                                     : "demo: Invalid command line: " + flag + ": ";
      EXPECT_EQ(run.stderr_text.rfind(named, 0), 0u) << run.stderr_text;
      EXPECT_FALSE(std::filesystem::exists(out));
    }
  }
  for (const std::string flag : {"--lookahead-steps", "--repetitions", "--seed"}) {
    for (const std::string value : {"", "1.5", " 3", "0x10", "3x", "99999999999999999999"}) {
      const StudyRun run = RunWith({"--out", out, flag, value}, Succeed, description);
      EXPECT_EQ(run.status, 2) << flag << " '" << value << "'";
      EXPECT_NE(run.stderr_text.find(flag), std::string::npos) << run.stderr_text;
    }
  }
  // --seed -1 was 18446744073709551615, --seed "" was 0.
  for (const std::string value : {"-1", ""}) {
    const StudyRun run = RunWith({"--out", out, "--seed", value}, Succeed, description);
    EXPECT_EQ(run.status, 2) << value;
  }
  EXPECT_FALSE(std::filesystem::exists(out));
}

// A study that draws no random numbers refuses --seed, which would change nothing.
TEST(StudyOptionsTest, SeedIsRefusedByAStudyThatDrawsNoRandomNumbers) {
  ScratchDirectory dir;
  const std::string out = (dir.path() / "out").string();
  const StudyRun run = RunWith({"--out", out, "--seed", "0"}, Succeed,
                               StudyDescription{"demo", "A demo study.", {}, {}});
  EXPECT_EQ(run.status, 2);
  EXPECT_FALSE(run.body_ran);
  EXPECT_NE(run.stderr_text.find("--seed 0: demo draws no random numbers"), std::string::npos)
      << run.stderr_text;
  EXPECT_FALSE(std::filesystem::exists(out));
}

// Sizes are range-checked before use.
TEST(StudyOptionsTest, LookaheadStepsAreRangeChecked) {
  ScratchDirectory dir;
  const std::string out = (dir.path() / "out").string();
  const StudyRun run = RunWith({"--out", out, "--lookahead-steps", "2000000000"}, Succeed);
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.stderr_text.find("--lookahead-steps: lookahead.step_count = 2000000000: must be "
                                 "an integer >= 1 and <= 1000000"),
            std::string::npos)
      << run.stderr_text;
  EXPECT_FALSE(std::filesystem::exists(out));
}

// Writes the named files (and summary.json) into the run's directory.
std::function<int(const StudyOptions&)> Writes(std::vector<std::string> files) {
  return [files](const StudyOptions& options) {
    for (const std::string& file : files) std::ofstream(options.out / file) << file;
    std::ofstream(options.out / "summary.json") << "{\"tool\": \"lookahead\", \"study\": \"demo\"}";
    return 0;
  };
}

std::vector<std::string> EntriesOf(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

nlohmann::json ReadSummary(const std::filesystem::path& dir) {
  nlohmann::json json;
  std::ifstream(dir / "summary.json") >> json;
  return json;
}

// A run's outputs appear together or not at all, the directory holds
// exactly that run's outputs, each listed in summary.json's "outputs".
TEST(StudyOptionsTest, OutputsAppearTogetherWithoutStaleFilesAndAreListed) {
  ScratchDirectory dir;
  const std::filesystem::path out = dir.path() / "out";
  ASSERT_EQ(RunWith({"--out", out.string()}, Writes({"a.csv", "b.csv", "f.png", "f.svg"})).status,
            0);
  EXPECT_EQ(EntriesOf(out),
            (std::vector<std::string>{"a.csv", "b.csv", "f.png", "f.svg", "summary.json"}));
  const nlohmann::json first = ReadSummary(out);
  EXPECT_EQ(first.at("outputs").at("files"),
            nlohmann::json({"a.csv", "b.csv", "f.png", "f.svg", "summary.json"}));
  EXPECT_EQ(first.at("outputs").at("figures"),
            nlohmann::json::parse(R"([{"png": "f.png", "svg": "f.svg"}])"));

  ASSERT_EQ(RunWith({"--out", out.string()}, Writes({"c.csv"})).status, 0);
  EXPECT_EQ(EntriesOf(out), (std::vector<std::string>{"c.csv", "summary.json"}))
      << "the earlier run's files are gone";

  // A run that fails part-way leaves the previous outputs whole and nothing beside them.
  const StudyRun failed = RunWith({"--out", out.string()}, [](const StudyOptions& options) -> int {
    std::ofstream(options.out / "d.csv") << "partial";
    throw std::runtime_error("disk full");
  });
  EXPECT_EQ(failed.status, 1);
  EXPECT_EQ(EntriesOf(out), (std::vector<std::string>{"c.csv", "summary.json"}));
  EXPECT_EQ(EntriesOf(dir.path()), std::vector<std::string>{"out"}) << "no staging left";
}

// A second run into a directory that a live run is writing is refused.
TEST(StudyOptionsTest, ConcurrentRunIntoTheSameOutIsRefused) {
  ScratchDirectory dir;
  const std::filesystem::path out = dir.path() / "out";
  StudyRun inner;
  const StudyRun outer = RunWith({"--out", out.string()}, [&](const StudyOptions& options) {
    inner = RunWith({"--out", out.string()}, Writes({"other.csv"}));
    return Writes({"mine.csv"})(options);
  });
  EXPECT_EQ(outer.status, 0);
  EXPECT_EQ(inner.status, 2);
  EXPECT_FALSE(inner.body_ran);
  EXPECT_NE(inner.stderr_text.find("another run (pid"), std::string::npos) << inner.stderr_text;
  EXPECT_EQ(EntriesOf(out), (std::vector<std::string>{"mine.csv", "summary.json"}));
  EXPECT_EQ(EntriesOf(dir.path()), std::vector<std::string>{"out"}) << "lock released";
}

// The run replaces --out whole, so a directory of someone's other files is refused, not wiped,
// also beside a summary.json that is not one of this program's ("{}", not JSON).
TEST(StudyOptionsTest, OutHoldingOtherFilesIsRefusedAndKept) {
  for (const char* summary : {"", "{}", "not json"}) {
    ScratchDirectory dir;
    std::ofstream(dir.path() / "notes.txt") << "mine";
    if (*summary != '\0') std::ofstream(dir.path() / "summary.json") << summary;
    const StudyRun run = RunWith({"--out", dir.path().string()}, Succeed);
    EXPECT_EQ(run.status, 2) << summary;
    EXPECT_FALSE(run.body_ran) << summary;
    EXPECT_NE(run.stderr_text.find("demo: Invalid output directory: --out = " + dir.path().string() +
                                   "; must be new, empty or the output of an earlier run of demo"),
              std::string::npos)
        << run.stderr_text;
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "notes.txt")) << summary;
    EXPECT_EQ(EntriesOf(dir.path()).size(), *summary != '\0' ? 2u : 1u) << summary;
  }
}

// An empty value is refused naming the flag, as "--flag ''" and as "--flag=" (which CLI11 alone
// takes as the flag without its value, then takes the next argument).
TEST(StudyOptionsTest, EmptyValuesAreRefusedNamingTheFlag) {
  ScratchDirectory dir;
  const std::string out = (dir.path() / "out").string();
  const std::vector<BadCase> cases = {
      {{"--out", ""}, "--out: empty value; expected output directory"},
      {{"--loop-integrator=", "--out", out}, "--loop-integrator: loop.name = \"\": must be one of"},
      {{"--out", out, "--loop-integrator", ""}, "--loop-integrator: loop.name = \"\": must be one of"},
      {{"--out", out, "--preview="}, "--preview: controller.preview = \"\": must be one of t+T, t"},
      {{"--out", out, "--input-limits", ""}, "--input-limits: input_limits = \"\": must be text (input box"},
      {{"--dt=", "--out", out}, "--dt: dt = \"\": must be a number > 0"},
      {{"--out=", "--T", "1"}, "--out: empty value"},
  };
  for (const BadCase& bad : cases) {
    const StudyRun run = RunWith(bad.args, Succeed);
    EXPECT_EQ(run.status, 2) << bad.expected_in_message;
    EXPECT_FALSE(run.body_ran) << bad.expected_in_message;
    EXPECT_NE(run.stderr_text.find(bad.expected_in_message), std::string::npos)
        << "message: " << run.stderr_text;
    EXPECT_FALSE(std::filesystem::exists(out)) << bad.expected_in_message;
  }
}

// SIGINT / SIGTERM remove the run's temporaries and exit 130 / 143.
void WriteThenRaise(const std::filesystem::path& out, int signal_number) {
  RunWith({"--out", out.string()}, [signal_number](const StudyOptions& options) -> int {
    std::ofstream(options.out / ".figure.gp.tmp.1.1") << "partial";
    std::ofstream(options.out / "a.csv") << "partial";
    std::raise(signal_number);
    for (;;) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  });
}

TEST(StudyOptionsDeathTest, SignalsRemoveTheStagedOutputsAndExit128PlusSignal) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  ScratchDirectory dir;
  const std::filesystem::path out = dir.path() / "out";
  EXPECT_EXIT(WriteThenRaise(out, SIGTERM), ::testing::ExitedWithCode(143), "interrupted by SIGTERM");
  EXPECT_EXIT(WriteThenRaise(out, SIGINT), ::testing::ExitedWithCode(130), "interrupted by SIGINT");
  EXPECT_TRUE(EntriesOf(dir.path()).empty()) << "no staging directory, lock or --out left";
}

TEST(StudyOptionsTest, InputLimitsTextIsSymmetricOrIntervalsPerInput) {
  const std::vector<InputInterval> one = ParseInputLimitsText("2.5");
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].lower, -2.5);
  EXPECT_EQ(one[0].upper, 2.5);
  const std::vector<InputInterval> three = ParseInputLimitsText("5:13,1.5,-0.5:1e-1");
  ASSERT_EQ(three.size(), 3u);
  EXPECT_EQ(three[0].lower, 5.0);
  EXPECT_EQ(three[0].upper, 13.0);
  EXPECT_EQ(three[1].lower, -1.5);
  EXPECT_EQ(three[2].lower, -0.5);
  EXPECT_EQ(three[2].upper, 0.1);
  for (const char* bad : {"", "0", "-1", "2:1", "1:1", "nan", "1,", "a:b", "1:2:3", "0x1"}) {
    EXPECT_THROW(ParseInputLimitsText(bad), std::invalid_argument) << bad;
  }
}

TEST(StudyOptionsTest, ControllerFlagsAreTakenByStudiesThatSayTheyAre) {
  ScratchDirectory dir;
  StudyDescription takes{"demo", "A demo study.", {}, {}};
  takes.setting_groups = StudySettingGroupsWithControllerVariants();
  const StudyRun run =
      RunWith({"--out", (dir.path() / "a").string(), "--law", "feedforward", "--newton",
               "damped", "--newton-damping", "0.01", "--input-limits", "1:3", "--barrier-gamma",
               "40"},
              Succeed, takes);
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  EXPECT_EQ(run.options.Text("law"), "feedforward");
  EXPECT_EQ(run.options.Text("newton"), "damped");
  EXPECT_EQ(run.options.Number("newton_damping"), 0.01);
  EXPECT_EQ(run.options.Text("input_limits"), "1:3");
  EXPECT_EQ(run.options.Number("barrier_gamma"), 40.0);
  EXPECT_EQ(run.options.ToJson().at("law"), "feedforward");
  EXPECT_EQ(GivenSettingsFlags(run.options.settings),
            "--law feedforward --newton damped --newton-damping 0.01 --input-limits 1:3 "
            "--barrier-gamma 40");
  // The default description takes none of them: exit 2 before the body, naming the flag.
  const StudyRun refused = RunWith({"--out", (dir.path() / "b").string(), "--law", "paper"},
                                   Succeed);
  EXPECT_EQ(refused.status, 2);
  EXPECT_FALSE(refused.body_ran);
  EXPECT_NE(refused.stderr_text.find("Invalid command line: --law: controller.law = \"paper\": "
                                     "demo runs no case that reads it (the controller variants"),
            std::string::npos)
      << refused.stderr_text;
}

TEST(StudyOptionsTest, NewtonSettingsOfAnotherMethodAreUsageErrors) {
  ScratchDirectory dir;
  // The study's one case: a Newton step's setting that it does not read is refused by the
  // schema's rule, as a study's ValidateStudyCases does.
  StudyDescription takes{"demo", "A demo study.", {}, [](const StudyOptions& options) {
                           const ClosedLoopCase c = ApplyCaseOverrides(ClosedLoopCase{}, options.settings);
                           RequireSettingsRead(c, options.settings.given());
                         }};
  takes.setting_groups = StudySettingGroupsWithControllerVariants();
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--newton-damping", "0.1"},
        std::vector<std::string>{"--newton", "pinv", "--newton-damping", "0.1"},
        std::vector<std::string>{"--newton", "damped", "--newton-cutoff", "0.1"},
        std::vector<std::string>{"--newton", "pinv", "--newton-cutoff", "1"},
        std::vector<std::string>{"--newton", "qr"}, std::vector<std::string>{"--law", "x"},
        std::vector<std::string>{"--barrier-gamma", "0"},
        std::vector<std::string>{"--input-limits", "3:2"}}) {
    std::vector<std::string> full{"--out", (dir.path() / "c").string()};
    full.insert(full.end(), args.begin(), args.end());
    const StudyRun run = RunWith(full, Succeed, takes);
    EXPECT_EQ(run.status, 2) << args.front() << " " << args.back();
    EXPECT_FALSE(run.body_ran);
  }
}

// The help of every settings flag is its schema entry's (SettingHelpText), in every study that
// takes it.
TEST(StudyOptionsTest, HelpOfEverySettingsFlagIsTheSchemas) {
  StudyDescription all = DemoStudy();
  all.setting_groups = StudySettingGroupsWithControllerVariants();
  const StudyRun run = RunWith({"--help"}, Succeed, all);
  ASSERT_EQ(run.status, 0);
  // CLI11 may wrap a long description: compare with runs of spaces and newlines as one space.
  const auto squeeze = [](const std::string& text) {
    std::string out;
    for (char ch : text) {
      const char c = ch == '\n' ? ' ' : ch;
      if (c == ' ' && !out.empty() && out.back() == ' ') continue;
      out += c;
    }
    return out;
  };
  const std::string help = squeeze(run.stdout_text);
  int flags = 0;
  for (const CaseSetting& setting : CaseSettings()) {
    if (setting.flag.empty()) continue;
    ++flags;
    EXPECT_NE(help.find(setting.flag), std::string::npos) << setting.flag;
    EXPECT_NE(help.find(squeeze(SettingHelpText(setting))), std::string::npos)
        << setting.flag << ": " << SettingHelpText(setting) << "\n" << run.stdout_text;
  }
  EXPECT_GE(flags, 16) << "the 16 settings flags of the studies";
  EXPECT_NE(help.find("lookahead horizon T (> 0; unit s; default required, from the case)"),
            std::string::npos)
      << run.stdout_text;
}

// --help lists the flags the study refuses apart, after those it takes: a settings flag of a
// group it does not take, a flag it refuses and --seed in a study that draws no random numbers;
// each is still refused by name with the reason when given (exit 2, nothing run).
TEST(StudyOptionsTest, HelpListsTheFlagsTheStudyRefusesApart) {
  StudyDescription narrow{"demo", "A demo study.", {}, {}};
  narrow.refused = {{"--preview", "the target of this demo is constant"}};
  const StudyRun help = RunWith({"--help"}, Succeed, narrow);
  ASSERT_EQ(help.status, 0);
  const std::string& text = help.stdout_text;
  const std::size_t heading = text.find("Refused by demo (exit 2 when given):");
  ASSERT_NE(heading, std::string::npos) << text;
  for (const char* refused : {"--law", "--newton", "--input-limits", "--preview", "--seed"}) {
    EXPECT_GT(text.find(std::string("  ") + refused + " "), heading) << refused << "\n" << text;
  }
  for (const char* taken : {"--alpha", "--lookahead-integrator", "--quick", "--out"}) {
    EXPECT_LT(text.find(std::string("  ") + taken + " "), heading) << taken << "\n" << text;
  }
  StudyDescription all = DemoStudy();
  all.setting_groups = StudySettingGroupsWithControllerVariants();
  EXPECT_EQ(RunWith({"--help"}, Succeed, all).stdout_text.find("Refused by"), std::string::npos)
      << "a study taking --seed and every settings group refuses none of the shared flags";
  ScratchDirectory dir;
  const std::string out = (dir.path() / "out").string();
  const std::vector<BadCase> refused = {
      {{"--law", "paper"}, "--law"},
      {{"--preview", "t"}, "the target of this demo is constant"},
      {{"--seed", "3"}, "demo draws no random numbers"}};
  for (const BadCase& bad : refused) {
    std::vector<std::string> args = {"--out", out};
    args.insert(args.end(), bad.args.begin(), bad.args.end());
    const StudyRun run = RunWith(args, Succeed, narrow);
    EXPECT_EQ(run.status, 2) << bad.args.front();
    EXPECT_FALSE(run.body_ran);
    EXPECT_NE(run.stderr_text.find(bad.expected_in_message), std::string::npos) << run.stderr_text;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
}

// A bad value of a settings flag says the schema's one message (CheckSettingValue), after
// "Invalid command line: FLAG: ".
TEST(StudyOptionsTest, BadValueOfASettingsFlagSaysCheckSettingValuesText) {
  ScratchDirectory dir;
  const std::string out = (dir.path() / "out").string();
  StudyDescription all{"demo", "A demo study.", {}, {}};
  all.setting_groups = StudySettingGroupsWithControllerVariants();
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"--alpha", "-1"},          {"--T", "0x10"},         {"--lookahead-steps", "0"},
      {"--newton", "qr"},         {"--newton-cutoff", "1"}, {"--input-limits", "3:2"},
      {"--loop-integrator", "x"}, {"--barrier-gamma", "inf"}};
  for (const auto& [flag, value] : bad) {
    const CaseSetting& setting = *FindCaseSettingByFlag(flag);
    std::string expected;
    try {
      CheckSettingValue(setting, ParseSettingText(setting, value));
    } catch (const InvalidSettingValue& error) {
      expected = error.what();
    }
    ASSERT_FALSE(expected.empty()) << flag << " " << value << " is refused by the schema";
    const StudyRun run = RunWith({"--out", out, flag, value}, Succeed, all);
    EXPECT_EQ(run.status, 2) << flag;
    EXPECT_FALSE(run.body_ran) << flag;
    EXPECT_EQ(run.stderr_text, "demo: Invalid command line: " + flag + ": " + expected + "\n");
    EXPECT_FALSE(std::filesystem::exists(out));
  }
}

}  // namespace
}  // namespace lookahead
