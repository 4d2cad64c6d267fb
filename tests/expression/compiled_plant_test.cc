// The evaluator "compiled" of expression plants: bit for bit the tape (f, Jacobians, h, dh/dx,
// a matrix block, and a lookahead through the fixed-step kernels and through CVODES; the
// object's whole-run Euler and RK4 kernel against the library's loops) on the
// two tanks and a plant the toolkit does not ship; the shared object reused from the cache;
// a bad LOOKAHEAD_CC, a failing compiler and an unwritable cache refused by name; two threads
// and two processes making the same plant at once. Every test points XDG_CACHE_HOME at a
// fresh directory of its own (never the real home).
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "lookahead/expression/expression_plant.h"
#include "lookahead/prediction/predictor.h"
#include "test_utilities/c_program.h"

namespace lookahead {
namespace {

ExpressionPlantSpec CompiledTanksSpec(const std::string& evaluator) {
  ExpressionPlantSpec spec;
  spec.name = "two-tanks";
  spec.states = {"x1", "x2"};
  spec.inputs = {"u1"};
  spec.parameters = {{"c1", 0.5}, {"c2", 0.4}};
  spec.f = {"u1 - c1*sqrt(x1)", "c1*sqrt(x1) - c2*sqrt(x2)"};
  spec.h = {"x2"};
  spec.evaluator = evaluator;
  return spec;
}

// Not shipped: a pendulum on a cart with friction, a saturating actuator and a second input,
// with powers, quotients, exp, tanh, atan and rational constants.
ExpressionPlantSpec CompiledCartSpec(const std::string& evaluator) {
  ExpressionPlantSpec spec;
  spec.name = "cart-pendulum";
  spec.states = {"p", "v", "th", "w"};
  spec.inputs = {"F", "tau"};
  spec.parameters = {{"m", 1.3}, {"l", 0.7}, {"d", 0.05}};
  spec.f = {"v", "(tanh(F) - d*v*abs(v) + m*l*w^2*sin(th)) / (1 + m*sin(th)^2)", "w",
            "(-9.81*sin(th) - cos(th)*atan(F)/l + tau/(m*l^2)) / (4/3) - d*w^3 + exp(-p^2)/7"};
  spec.h = {"p + l*sin(th)", "l*cos(th)"};
  spec.evaluator = evaluator;
  return spec;
}

// XDG_CACHE_HOME (and LOOKAHEAD_CC, when a test sets it) for one test, restored after it.
class CompiledPlantTest : public ::testing::Test {
 protected:
  void SetUp() override {
    Save("XDG_CACHE_HOME", saved_cache_);
    Save("LOOKAHEAD_CC", saved_cc_);
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    cache_home_ = test::FreshDirectory(std::string("compiled_") + info->name());
    ::setenv("XDG_CACHE_HOME", cache_home_.c_str(), 1);
    ::unsetenv("LOOKAHEAD_CC");
  }
  void TearDown() override {
    Restore("XDG_CACHE_HOME", saved_cache_);
    Restore("LOOKAHEAD_CC", saved_cc_);
  }

  // The files of the cache directory.
  std::vector<std::filesystem::path> CacheFiles() const {
    std::vector<std::filesystem::path> files;
    const std::filesystem::path directory = cache_home_ / "lookahead";
    if (!std::filesystem::exists(directory)) return files;
    for (const auto& entry : std::filesystem::directory_iterator(directory)) {
      files.push_back(entry.path());
    }
    return files;
  }

  std::filesystem::path cache_home_;

 private:
  static void Save(const char* name, std::optional<std::string>& saved) {
    const char* value = std::getenv(name);
    if (value != nullptr) saved = value;
  }
  static void Restore(const char* name, const std::optional<std::string>& saved) {
    if (saved) {
      ::setenv(name, saved->c_str(), 1);
    } else {
      ::unsetenv(name);
    }
  }
  std::optional<std::string> saved_cache_;
  std::optional<std::string> saved_cc_;
};

// The compiled C is the tape printed operation for operation and compiled without
// contraction or reordering (-ffp-contract=off, no fast-math), calling the same libm: the
// values are the tape's exactly, so the test asks for equality.
void ExpectSameFunctions(const ExpressionPlantSpec& tape_spec,
                         const ExpressionPlantSpec& compiled_spec) {
  const ExpressionPlant tape(tape_spec);
  const ExpressionPlant compiled(compiled_spec);
  const int n = tape.state_dimension();
  const int k = tape.input_dimension();
  const int p = tape.output_dimension();
  std::mt19937 random(7);
  std::uniform_real_distribution<double> value(0.1, 2.0);
  for (int s = 0; s < 50; ++s) {
    Vector x(n), u(k);
    for (int i = 0; i < n; ++i) x(i) = value(random);
    for (int j = 0; j < k; ++j) u(j) = value(random) - 1.0;
    Vector f1(n), f2(n), f3(n), y1(p), y2(p);
    Matrix a1(n, n), a2(n, n), a3(n, n), b1(n, k), b2(n, k), b3(n, k), c1(p, n), c2(p, n);
    tape.DynamicsAndJacobians(0.0, x, u, f1, a1, b1);
    compiled.Dynamics(0.0, x, u, f2);
    compiled.DynamicsAndJacobians(0.0, x, u, f3, a3, b3);
    compiled.DynamicsJacobians(0.0, x, u, a2, b2);
    tape.Output(x, y1);
    compiled.Output(x, y2);
    tape.OutputJacobian(x, c1);
    compiled.OutputJacobian(x, c2);
    EXPECT_EQ(f2, f1);
    EXPECT_EQ(f3, f1);
    EXPECT_EQ(a2, a1);
    EXPECT_EQ(a3, a1);
    EXPECT_EQ(b2, b1);
    EXPECT_EQ(b3, b1);
    EXPECT_EQ(y2, y1);
    EXPECT_EQ(c2, c1);
    // Into a block of a larger matrix (not contiguous): the same entries, the rest untouched.
    Matrix big = Matrix::Constant(n + 2, n + 3, -7.0);
    compiled.DynamicsJacobians(0.0, x, u, big.block(1, 2, n, n), b2);
    EXPECT_EQ(Matrix(big.block(1, 2, n, n)), a1);
    EXPECT_EQ(big(0, 0), -7.0);
    EXPECT_EQ(big(n + 1, n + 2), -7.0);
  }
}

TEST_F(CompiledPlantTest, TwoTanksEqualTheTapeBitForBit) {
  ExpectSameFunctions(CompiledTanksSpec("tape"), CompiledTanksSpec("compiled"));
}

TEST_F(CompiledPlantTest, UnshippedPlantEqualsTheTapeBitForBit) {
  ExpectSameFunctions(CompiledCartSpec("tape"), CompiledCartSpec("compiled"));
}

TEST_F(CompiledPlantTest, LookaheadEqualsTheTapeThroughKernelsAndCvodes) {
  // rk4 and euler (the fixed-step kernels, n = 4, k = 2) and cvodes-bdf (the plant's virtual
  // calls): the same f and Jacobians at the same points give the same steps; CVODES takes the
  // same decisions on the same numbers, so it is exact too.
  for (const char* integrator : {"rk4", "euler", "cvodes-bdf"}) {
    const ExpressionPlant tape(CompiledCartSpec("tape"));
    const ExpressionPlant compiled(CompiledCartSpec("compiled"));
    PredictorConfig config;
    config.horizon = 0.4;
    config.lookahead.name = integrator;
    if (std::string(integrator) != "cvodes-bdf") config.lookahead.step_count = 40;
    Predictor on_tape(tape, config);
    Predictor on_compiled(compiled, config);
    const Vector x{{0.2, -0.3, 0.5, 0.1}};
    const Vector u{{0.4, -0.2}};
    const Prediction expected = on_tape.Predict(0.0, x, u, true);
    const Prediction& actual = on_compiled.Predict(0.0, x, u, true);
    EXPECT_EQ(actual.g, expected.g) << integrator;
    EXPECT_EQ(actual.dg_du, expected.dg_du) << integrator;
    EXPECT_EQ(actual.dg_dx, expected.dg_dx) << integrator;
  }
}

// Not shipped, wider than the library's fixed-size kernels (n = 5, k = 3): a chain of three
// coupled rotors with two thrusters.
ExpressionPlantSpec CompiledRotorChainSpec(const std::string& evaluator) {
  ExpressionPlantSpec spec;
  spec.name = "rotor-chain";
  spec.states = {"a", "b", "c", "wa", "wb"};
  spec.inputs = {"p", "q", "s"};
  spec.parameters = {{"k", 0.8}};
  spec.f = {"wa + s", "wb", "-c + sin(a - b)", "-k*sin(a - b) + p - 0.1*wa*abs(wa)",
            "k*sin(a - b) - sin(b - c) + q*cos(c)"};
  spec.h = {"a", "b + c", "wa*wb"};
  spec.evaluator = evaluator;
  return spec;
}

// The lookahead with dg/du and dg/dx by the compiled object's whole-run kernel against the tape
// through the library's loops (fixed_step_kernels.h), Euler and RK4, a step count and a step
// size whose last step is a sliver. For n <= 4, k <= 2 the library runs its fixed-size loops,
// coefficient by coefficient in the order the generated C uses, with the same f and
// Jacobians (the tape printed op for op, -ffp-contract=off): equal bit for bit. Wider plants
// take the library's dynamic-size route, whose dfdx * W is Eigen's product (its own order of
// the sums), so there the two agree to rounding: 64 eps relative to the largest entry, far
// below any wrong coefficient or stage (which moves the result by O(h)).
void ExpectKernelEqualsTape(const ExpressionPlantSpec& tape_spec,
                            const ExpressionPlantSpec& compiled_spec, const Vector& x,
                            const Vector& u, bool exact) {
  const ExpressionPlant tape(tape_spec);
  const ExpressionPlant compiled(compiled_spec);
  for (const char* integrator : {"euler", "rk4"}) {
    for (const bool by_size : {false, true}) {
      PredictorConfig config;
      config.horizon = 0.4;
      config.lookahead.name = integrator;
      if (by_size) {
        config.lookahead.step_size = 0.013;  // 30 steps and a sliver
      } else {
        config.lookahead.step_count = 37;
      }
      Predictor on_tape(tape, config);
      Predictor on_compiled(compiled, config);
      for (const bool with_dg_dx : {false, true}) {
        const Prediction expected = on_tape.Predict(0.1, x, u, with_dg_dx);
        const Prediction& actual = on_compiled.Predict(0.1, x, u, with_dg_dx);
        const std::string where = std::string(integrator) + (by_size ? " step_size" : " step_count") +
                                  (with_dg_dx ? " with dg/dx" : "");
        if (exact) {
          EXPECT_EQ(actual.g, expected.g) << where;
          EXPECT_EQ(actual.dg_du, expected.dg_du) << where;
          if (with_dg_dx) {
            EXPECT_EQ(actual.dg_dx, expected.dg_dx) << where;
          }
        } else {
          const double eps = std::numeric_limits<double>::epsilon();
          EXPECT_LE((actual.g - expected.g).lpNorm<Eigen::Infinity>(),
                    64 * eps * expected.g.lpNorm<Eigen::Infinity>()) << where;
          EXPECT_LE((actual.dg_du - expected.dg_du).lpNorm<Eigen::Infinity>(),
                    64 * eps * expected.dg_du.lpNorm<Eigen::Infinity>()) << where;
          if (with_dg_dx) {
            EXPECT_LE((actual.dg_dx - expected.dg_dx).lpNorm<Eigen::Infinity>(),
                      64 * eps * expected.dg_dx.lpNorm<Eigen::Infinity>()) << where;
          }
        }
      }
    }
  }
}

TEST_F(CompiledPlantTest, WholeRunKernelEqualsTheTapeOnTheTwoTanks) {
  ExpectKernelEqualsTape(CompiledTanksSpec("tape"), CompiledTanksSpec("compiled"),
                         Vector{{0.9, 0.4}}, Vector{{0.3}}, true);
}

TEST_F(CompiledPlantTest, WholeRunKernelEqualsTheTapeOnAnUnshippedPlant) {
  ExpectKernelEqualsTape(CompiledCartSpec("tape"), CompiledCartSpec("compiled"),
                         Vector{{0.2, -0.3, 0.5, 0.1}}, Vector{{0.4, -0.2}}, true);
}

TEST_F(CompiledPlantTest, WholeRunKernelAgreesWithTheTapeBeyondTheFixedSizes) {
  ExpectKernelEqualsTape(CompiledRotorChainSpec("tape"), CompiledRotorChainSpec("compiled"),
                         Vector{{0.3, -0.2, 0.4, 0.5, -0.6}}, Vector{{0.2, -0.1, 0.3}}, false);
}

TEST_F(CompiledPlantTest, SecondLoadReusesTheCachedObject) {
  { const ExpressionPlant first(CompiledTanksSpec("compiled")); }
  const std::vector<std::filesystem::path> files = CacheFiles();
  ASSERT_EQ(files.size(), 1u);  // the object only: no temporary source, log or object left
  EXPECT_EQ(files[0].extension(), ".so");
  const auto written = std::filesystem::last_write_time(files[0]);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const ExpressionPlant second(CompiledTanksSpec("compiled"));
  EXPECT_EQ(std::filesystem::last_write_time(files[0]), written);
  EXPECT_EQ(CacheFiles().size(), 1u);
  // Another plant is another object.
  const ExpressionPlant other(CompiledCartSpec("compiled"));
  EXPECT_EQ(CacheFiles().size(), 2u);
}

// The message of the ExpressionError spec gives, or "" when it is accepted.
std::string ErrorOf(const ExpressionPlantSpec& spec) {
  try {
    const ExpressionPlant plant(spec);
  } catch (const ExpressionError& error) {
    EXPECT_EQ(error.field(), "evaluator");
    return error.what();
  }
  return "";
}

TEST_F(CompiledPlantTest, MissingCompilerIsRefusedNamingLookaheadCc) {
  ::setenv("LOOKAHEAD_CC", "/nonexistent/lookahead-cc", 1);
  const std::string message = ErrorOf(CompiledTanksSpec("compiled"));
  EXPECT_NE(message.find("LOOKAHEAD_CC='/nonexistent/lookahead-cc' cannot be run"),
            std::string::npos)
      << message;
  EXPECT_TRUE(CacheFiles().empty());  // nothing left behind
}

TEST_F(CompiledPlantTest, FailingCompilerIsRefusedWithItsOutput) {
  // A "compiler" that prints a diagnostic and fails.
  const std::filesystem::path script = cache_home_ / "broken-cc";
  std::ofstream(script) << "#!/bin/sh\necho 'broken-cc: cannot compile' >&2\nexit 3\n";
  std::filesystem::permissions(script, std::filesystem::perms::owner_all);
  ::setenv("LOOKAHEAD_CC", script.c_str(), 1);
  const std::string message = ErrorOf(CompiledTanksSpec("compiled"));
  EXPECT_NE(message.find("failed (exit status 3)"), std::string::npos) << message;
  EXPECT_NE(message.find("broken-cc: cannot compile"), std::string::npos) << message;
  EXPECT_TRUE(CacheFiles().empty());
}

TEST_F(CompiledPlantTest, UnwritableCacheIsRefusedNamingTheDirectory) {
  // The cache home is a regular file: its lookahead directory cannot be made (root can write
  // anywhere, so permissions would not do).
  const std::filesystem::path file = cache_home_ / "not-a-directory";
  std::ofstream(file) << "x";
  ::setenv("XDG_CACHE_HOME", file.c_str(), 1);
  const std::string message = ErrorOf(CompiledTanksSpec("compiled"));
  EXPECT_NE(message.find("the cache directory " + (file / "lookahead").string() +
                         " cannot be made"),
            std::string::npos)
      << message;
}

TEST_F(CompiledPlantTest, TheTapeStaysTheDefault) {
  EXPECT_EQ(ExpressionPlantSpec().evaluator, "tape");
  { const ExpressionPlant plant(CompiledTanksSpec("tape")); }
  EXPECT_TRUE(CacheFiles().empty());
}

TEST_F(CompiledPlantTest, TwoThreadsLoadingAtOnceAgree) {
  Vector f1(2), f2(2);
  const Vector x{{0.7, 1.1}};
  const Vector u{{0.3}};
  std::thread a([&] { ExpressionPlant(CompiledTanksSpec("compiled")).Dynamics(0, x, u, f1); });
  std::thread b([&] { ExpressionPlant(CompiledTanksSpec("compiled")).Dynamics(0, x, u, f2); });
  a.join();
  b.join();
  EXPECT_EQ(f1, f2);
  EXPECT_EQ(CacheFiles().size(), 1u);
}

TEST_F(CompiledPlantTest, TwoProcessesLoadingAtOnceAgree) {
  // Two children made at once, each compiling into the same empty cache and renaming its
  // object into place; each checks its plant against the tape and reports by exit status.
  std::vector<pid_t> children;
  for (int c = 0; c < 2; ++c) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      int status = 1;
      try {
        const ExpressionPlant tape(CompiledCartSpec("tape"));
        const ExpressionPlant compiled(CompiledCartSpec("compiled"));
        const Vector x{{0.2, -0.3, 0.5, 0.1}};
        const Vector u{{0.4, -0.2}};
        Vector f1(4), f2(4);
        tape.Dynamics(0, x, u, f1);
        compiled.Dynamics(0, x, u, f2);
        status = f1 == f2 ? 0 : 2;
      } catch (...) {
        status = 3;
      }
      ::_exit(status);
    }
    children.push_back(pid);
  }
  for (const pid_t pid : children) {
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0);
  }
  const std::vector<std::filesystem::path> files = CacheFiles();
  ASSERT_EQ(files.size(), 1u);  // one object, no temporary left
  EXPECT_EQ(files[0].extension(), ".so");
}

}  // namespace
}  // namespace lookahead
