#include "common/study_options.h"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/test_directory.h"
#include "lookahead/core/errors.h"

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

StudyRun RunWith(std::vector<std::string> args, const std::function<int(const StudyOptions&)>& body,
            const StudyDescription& description = {"demo", "A demo study.", {}, {}}) {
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
  EXPECT_EQ(run.options.out, std::filesystem::path("results/demo"));
  EXPECT_TRUE(std::filesystem::is_directory(dir.path() / "results" / "demo"));
  EXPECT_FALSE(run.options.loop_integrator || run.options.lookahead_integrator ||
               run.options.dt || run.options.lookahead_steps || run.options.rtol ||
               run.options.atol || run.options.sensitivity || run.options.preview ||
               run.options.T || run.options.alpha || run.options.seed);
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
  EXPECT_EQ(o.out, out);
  EXPECT_TRUE(std::filesystem::is_directory(out));
  EXPECT_EQ(o.loop_integrator, "cvodes-bdf");
  EXPECT_EQ(o.lookahead_integrator, "euler");
  EXPECT_EQ(o.dt, 0.001);
  EXPECT_EQ(o.lookahead_steps, 20);
  EXPECT_EQ(o.rtol, 1e-6);
  EXPECT_EQ(o.atol, 1e-9);
  EXPECT_EQ(o.sensitivity, "finite-difference");
  EXPECT_EQ(o.preview, "t");
  EXPECT_EQ(o.T, 0.25);
  EXPECT_EQ(o.alpha, 12.5);
  EXPECT_TRUE(o.quick);
  EXPECT_EQ(o.seed, 42u);
  ASSERT_EQ(o.command_line.size(), 25u);  // argv[0] + 11 flag-value pairs + 2 single words
  EXPECT_EQ(o.command_line.front(), "demo");
  EXPECT_EQ(o.command_line[5], "--lookahead-integrator=euler");
  EXPECT_EQ(o.command_line.back(), "42");

  const nlohmann::json json = o.ToJson();
  EXPECT_EQ(json.at("T"), 0.25);
  EXPECT_EQ(json.at("preview"), "t");
  EXPECT_EQ(json.at("seed"), 42);

  IntegratorConfig paper;
  paper.name = "rk4";
  paper.step_size = 0.01;
  const IntegratorConfig lookahead = o.LookaheadIntegratorConfig(paper);
  EXPECT_EQ(lookahead.name, "euler");
  EXPECT_EQ(lookahead.step_count, 20);
  EXPECT_FALSE(lookahead.step_size.has_value());
  EXPECT_EQ(lookahead.rtol, 1e-6);
  EXPECT_EQ(o.LoopIntegratorConfig(paper).name, "cvodes-bdf");
}

TEST(StudyOptionsTest, PreviewAcceptsTPlusT) {
  ScratchDirectory dir;
  const StudyRun run = RunWith({"--out", dir.path().string(), "--preview", "t+T"}, Succeed);
  ASSERT_EQ(run.status, 0) << run.stderr_text;
  EXPECT_EQ(run.options.preview, "t+T");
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
      {{"--T", "-1"}, "--T = -1; must be finite and > 0"},
      {{"--T", "nan"}, "--T = nan"},
      {{"--dt", "0"}, "--dt = 0; must be finite and > 0"},
      {{"--dt", "abc"}, "abc"},
      {{"--dt"}, "--dt"},
      {{"--alpha", "-2"}, "--alpha = -2"},
      {{"--rtol", "0"}, "--rtol = 0"},
      {{"--atol", "-1e-9"}, "--atol = -1e-09"},
      {{"--lookahead-steps", "0"}, "--lookahead-steps = 0; must be >= 1"},
      {{"--lookahead-steps", "2.5"}, "2.5"},
      {{"--lookahead-integrator", "foo"}, "--lookahead-integrator = \"foo\"; must be one of euler"},
      {{"--loop-integrator", "rk5"}, "cvodes-bdf, cvodes-adams, odeint-rk4, odeint-dopri5"},
      {{"--sensitivity", "adjoint"}, "integrator, finite-difference, analytic"},
      {{"--preview", "x"}, "--preview = \"x\"; must be one of t+T, t"},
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
    EXPECT_NE(run.stderr_text.find("Invalid output directory: out = " + out.string()),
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

}  // namespace
}  // namespace lookahead
