#include "lookahead/core/validation.h"

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "lookahead/core/errors.h"

namespace lookahead {
namespace {

std::string MessageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "<no exception>";
}

TEST(FormatNumberTest, ShortestRoundTrip) {
  EXPECT_EQ(FormatNumber(-1.0), "-1");
  EXPECT_EQ(FormatNumber(0.1), "0.1");
  EXPECT_EQ(FormatNumber(1e-10), "1e-10");
  EXPECT_EQ(FormatNumber(100.0), "100");
  const double third = 1.0 / 3.0;
  EXPECT_EQ(std::stod(FormatNumber(third)), third);
  EXPECT_EQ(FormatNumber(std::numeric_limits<double>::infinity()), "inf");
}

TEST(ValidationTest, MessageNamesContextArgumentAndValue) {
  EXPECT_EQ(MessageOf([] { RequirePositive("LookaheadConfig", "horizon", -1.0); }),
            "Invalid LookaheadConfig: horizon = -1; must be finite and > 0");
  EXPECT_EQ(MessageOf([] { RequireDimension("Plant", "x", 3, 2); }),
            "Invalid Plant: x size = 3; must be 2");
}

TEST(ValidationTest, FiniteChecksNameTheBadEntry) {
  Vector v(3);
  v << 1.0, std::nan(""), 2.0;
  EXPECT_NE(MessageOf([&] { RequireFinite("Ctx", "x", v); }).find("x[1] = nan"),
            std::string::npos);
  Matrix m = Matrix::Zero(2, 2);
  m(1, 0) = std::numeric_limits<double>::infinity();
  EXPECT_NE(MessageOf([&] { RequireFinite("Ctx", "A", m); }).find("A(1,0) = inf"),
            std::string::npos);
  EXPECT_NO_THROW(RequireFinite("Ctx", "x", Vector::Ones(3)));
  EXPECT_THROW(RequireFinite("Ctx", "t", std::nan("")), std::invalid_argument);
}

TEST(ValidationTest, SignChecks) {
  EXPECT_NO_THROW(RequirePositive("Ctx", "h", 1e-300));
  EXPECT_THROW(RequirePositive("Ctx", "h", 0.0), std::invalid_argument);
  EXPECT_THROW(RequirePositive("Ctx", "h", std::nan("")), std::invalid_argument);
  EXPECT_NO_THROW(RequireNonNegative("Ctx", "h", 0.0));
  EXPECT_THROW(RequireNonNegative("Ctx", "h", -1e-300), std::invalid_argument);
}

TEST(ValidationTest, ShapeCheck) {
  EXPECT_EQ(MessageOf([] { RequireShape("Ctx", "B", Matrix::Zero(2, 3), 2, 1); }),
            "Invalid Ctx: B shape = 2x3; must be 2x1");
  EXPECT_NO_THROW(RequireShape("Ctx", "B", Matrix::Zero(2, 1), 2, 1));
}

TEST(SolverErrorTest, CarriesSchemeFlagTimeAndStep) {
  const SolverError error("cvodes-bdf", "CV_TOO_MUCH_WORK", -1, 0.25, 1e-3, "CVode");
  EXPECT_EQ(error.scheme(), "cvodes-bdf");
  EXPECT_EQ(error.flag_name(), "CV_TOO_MUCH_WORK");
  EXPECT_EQ(error.flag(), -1);
  EXPECT_EQ(error.time(), 0.25);
  EXPECT_EQ(error.step(), 1e-3);
  const std::string what = error.what();
  EXPECT_NE(what.find("CV_TOO_MUCH_WORK"), std::string::npos);
  EXPECT_NE(what.find("t = 0.25"), std::string::npos);
}

}  // namespace
}  // namespace lookahead
