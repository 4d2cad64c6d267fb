#include "lookahead/core/errors.h"

#include <sstream>
#include <utility>

#include "lookahead/core/validation.h"

namespace lookahead {
namespace {
std::string DescribeSolverError(const std::string& scheme, const std::string& flag_name, int flag,
                                double time, double step, const std::string& detail) {
  std::ostringstream out;
  out << scheme << " failed: " << flag_name << " (flag " << flag << ") at t = "
      << FormatNumber(time) << ", step = " << FormatNumber(step);
  if (!detail.empty()) out << "; " << detail;
  return out.str();
}
}  // namespace

SolverError::SolverError(std::string scheme, std::string flag_name, int flag, double time,
                         double step, const std::string& detail)
    : std::runtime_error(DescribeSolverError(scheme, flag_name, flag, time, step, detail)),
      scheme_(std::move(scheme)),
      flag_name_(std::move(flag_name)),
      flag_(flag),
      time_(time),
      step_(step) {}

namespace {
std::string DescribeSingular(double time, double reciprocal_condition, double threshold) {
  std::ostringstream out;
  out << "Singular dg/du at t = " << FormatNumber(time)
      << ": reciprocal condition number = " << FormatNumber(reciprocal_condition)
      << "; must be >= " << FormatNumber(threshold);
  return out.str();
}
}  // namespace

SingularJacobianError::SingularJacobianError(double time, double reciprocal_condition,
                                             double threshold)
    : std::runtime_error(DescribeSingular(time, reciprocal_condition, threshold)),
      time_(time),
      reciprocal_condition_(reciprocal_condition),
      threshold_(threshold) {}

}  // namespace lookahead
