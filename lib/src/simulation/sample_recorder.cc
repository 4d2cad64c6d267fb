#include "lookahead/simulation/sample_recorder.h"

#include <cstddef>
#include <limits>

namespace lookahead {
namespace {

constexpr double kUnsetRate = std::numeric_limits<double>::quiet_NaN();

}  // namespace

SampleRecorder::SampleRecorder(const Plant& plant, const Reference& reference,
                               std::int64_t capacity, SimulationResult& result)
    : plant_(plant), reference_(reference), result_(result) {
  const auto rows = static_cast<Eigen::Index>(capacity);
  result_.time.reserve(static_cast<std::size_t>(capacity));
  result_.states.resize(rows, plant.state_dimension());
  result_.inputs.resize(rows, plant.input_dimension());
  result_.outputs.resize(rows, plant.output_dimension());
  result_.references.resize(rows, reference.dimension());
  result_.input_rates.resize(rows, plant.input_dimension());
  result_.reciprocal_conditions.resize(rows);
  output_.resize(plant.output_dimension());
  reference_value_.resize(reference.dimension());
}

Eigen::Index SampleRecorder::Record(double t, const VectorConstRef& x, const VectorConstRef& u) {
  const auto row = static_cast<Eigen::Index>(result_.time.size());
  result_.time.push_back(t);
  result_.states.row(row) = x.transpose();
  result_.inputs.row(row) = u.transpose();
  plant_.Output(x, output_);
  result_.outputs.row(row) = output_.transpose();
  reference_.Value(t, reference_value_);
  result_.references.row(row) = reference_value_.transpose();
  result_.input_rates.row(row).setConstant(kUnsetRate);
  result_.reciprocal_conditions(row) = kUnsetRate;
  return row;
}

void SampleRecorder::SetInputRate(Eigen::Index row, const VectorConstRef& rate,
                                  double reciprocal_condition) {
  result_.input_rates.row(row) = rate.transpose();
  result_.reciprocal_conditions(row) = reciprocal_condition;
}

void SampleRecorder::Finish() {
  const auto rows = static_cast<Eigen::Index>(result_.time.size());
  result_.states.conservativeResize(rows, Eigen::NoChange);
  result_.inputs.conservativeResize(rows, Eigen::NoChange);
  result_.outputs.conservativeResize(rows, Eigen::NoChange);
  result_.references.conservativeResize(rows, Eigen::NoChange);
  result_.input_rates.conservativeResize(rows, Eigen::NoChange);
  result_.reciprocal_conditions.conservativeResize(rows);
}

}  // namespace lookahead
