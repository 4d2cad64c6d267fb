#include "lookahead/nmpc/nmpc_controller.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "lookahead/core/thread_cpu_time.h"
#include "lookahead/nmpc/multiple_shooting_problem.h"

namespace lookahead {
namespace {

constexpr double kNmpcNaN = std::numeric_limits<double>::quiet_NaN();
// IPOPT's "no bound" (nlp_lower_bound_inf, nlp_upper_bound_inf).
constexpr double kIpoptInfinity = 1e19;

const char* StatusName(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "unknown IPOPT status";
}

// The starting point of a solve and the solution it returns (primal w, bound multipliers z_L,
// z_U, constraint multipliers lambda).
struct Iterate {
  Vector w, z_lower, z_upper, lambda;
  bool has_value = false;
};

// IPOPT's view of MultipleShootingProblem. Callbacks never throw into IPOPT: an exception
// (e.g. a non-finite state from the integrator at a trial point) returns false, which makes
// IPOPT shorten the step or stop with Invalid_Number_Detected.
class ShootingNlp final : public Ipopt::TNLP {
 public:
  // hessian: NmpcOptions::hessian; "limited-memory" gives IPOPT no Hessian.
  ShootingNlp(MultipleShootingProblem& problem, const std::string& hessian)
      : problem_(problem),
        gauss_newton_(hessian == "gauss-newton"),
        lagrangian_(hessian == "exact") {}

  Iterate start;     // read by get_starting_point
  Iterate solution;  // written by finalize_solution
  bool warm = false;

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = static_cast<Ipopt::Index>(problem_.variable_count());
    m = static_cast<Ipopt::Index>(problem_.constraint_count());
    nnz_jac_g = static_cast<Ipopt::Index>(problem_.jacobian_nonzeros());
    nnz_h_lag = gauss_newton_ ? static_cast<Ipopt::Index>(problem_.hessian_nonzeros())
                : lagrangian_ ? static_cast<Ipopt::Index>(problem_.lagrangian_hessian_nonzeros())
                              : 0;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    Eigen::Map<Vector> lower(x_l, n), upper(x_u, n);
    problem_.VariableBounds(lower, upper);
    lower = lower.cwiseMax(-kIpoptInfinity);
    upper = upper.cwiseMin(kIpoptInfinity);
    std::fill(g_l, g_l + m, 0.0);
    std::fill(g_u, g_u + m, 0.0);
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number* z_L, Ipopt::Number* z_U, Ipopt::Index m,
                          bool init_lambda, Ipopt::Number* lambda) override {
    if (init_x) Eigen::Map<Vector>(x, n) = start.w;
    if (init_z || init_lambda) {
      if (!warm) return false;
      if (init_z) {
        Eigen::Map<Vector>(z_L, n) = start.z_lower;
        Eigen::Map<Vector>(z_U, n) = start.z_upper;
      }
      if (init_lambda) Eigen::Map<Vector>(lambda, m) = start.lambda;
    }
    return true;
  }

  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& value) override {
    return Guarded([&] { value = problem_.Cost(Eigen::Map<const Vector>(x, n)); });
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool,
                   Ipopt::Number* gradient) override {
    return Guarded([&] {
      Eigen::Map<Vector> out(gradient, n);
      problem_.CostGradient(Eigen::Map<const Vector>(x, n), out);
    });
  }

  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m,
              Ipopt::Number* g) override {
    return Guarded([&] {
      Eigen::Map<Vector> out(g, m);
      problem_.Constraints(Eigen::Map<const Vector>(x, n), out);
    });
  }

  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index,
                  Ipopt::Index nele_jac, Ipopt::Index* rows, Ipopt::Index* columns,
                  Ipopt::Number* values) override {
    if (values == nullptr) {
      std::copy(problem_.jacobian_rows().begin(), problem_.jacobian_rows().end(), rows);
      std::copy(problem_.jacobian_columns().begin(), problem_.jacobian_columns().end(), columns);
      return true;
    }
    return Guarded([&] {
      Eigen::Map<Vector> out(values, nele_jac);
      problem_.JacobianValues(Eigen::Map<const Vector>(x, n), out);
    });
  }

  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number obj_factor,
              Ipopt::Index m, const Ipopt::Number* lambda, bool, Ipopt::Index nele_hess,
              Ipopt::Index* rows, Ipopt::Index* columns, Ipopt::Number* values) override {
    if (!gauss_newton_ && !lagrangian_) return false;
    if (values == nullptr) {
      const auto& r = gauss_newton_ ? problem_.hessian_rows() : problem_.lagrangian_hessian_rows();
      const auto& c =
          gauss_newton_ ? problem_.hessian_columns() : problem_.lagrangian_hessian_columns();
      std::copy(r.begin(), r.end(), rows);
      std::copy(c.begin(), c.end(), columns);
      return true;
    }
    return Guarded([&] {
      Eigen::Map<Vector> out(values, nele_hess);
      const Eigen::Map<const Vector> w(x, n);
      if (gauss_newton_) {
        problem_.HessianValues(w, obj_factor, out);
      } else {
        problem_.LagrangianHessianValues(w, obj_factor, Eigen::Map<const Vector>(lambda, m), out);
      }
    });
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                         const Ipopt::Number*, const Ipopt::Number* lambda,
                         Ipopt::Number obj_value, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    solution.w = Eigen::Map<const Vector>(x, n);
    solution.z_lower = Eigen::Map<const Vector>(z_L, n);
    solution.z_upper = Eigen::Map<const Vector>(z_U, n);
    solution.lambda = Eigen::Map<const Vector>(lambda, m);
    solution.has_value = true;
    objective = obj_value;
  }

  double objective = kNmpcNaN;

 private:
  template <typename Body>
  static bool Guarded(Body&& body) {
    try {
      body();
      return true;
    } catch (const std::exception&) {
      return false;
    }
  }

  MultipleShootingProblem& problem_;
  bool gauss_newton_;
  bool lagrangian_;
};

// The previous solution moved one interval on: block i takes block i + 1, the last block is
// repeated, and x_0 is the new measurement (its multipliers shift the same way).
void ShiftBlocks(const Vector& from, Vector& to, Eigen::Index block_size) {
  const Eigen::Index total = from.size();
  to.resize(total);
  to.head(total - block_size) = from.tail(total - block_size);
  to.tail(block_size) = from.tail(block_size);
}

}  // namespace

struct NmpcController::Impl {
  Impl(const Plant& plant_in, const Reference& reference_in, const IntegratorConfig& integrator,
       double period, const NmpcOptions& options_in)
      : plant(plant_in),
        reference(reference_in),
        options(options_in),
        sample_period(period),
        problem(plant_in, reference_in, integrator, period, options_in),
        nlp(new ShootingNlp(problem, options_in.hessian)),
        application(IpoptApplicationFactory()) {
    Ipopt::OptionsList& list = *application->Options();
    list.SetIntegerValue("print_level", 0);
    list.SetStringValue("sb", "yes");  // no banner
    list.SetNumericValue("tol", options.tolerance);
    list.SetIntegerValue("max_iter", options.max_iterations);
    list.SetNumericValue("max_cpu_time", std::min(options.time_budget, 1e20));
    list.SetStringValue("hessian_approximation",
                        options.hessian == "limited-memory" ? "limited-memory" : "exact");
    // The box is the actuator's: IPOPT neither relaxes it nor returns a point outside it.
    list.SetNumericValue("bound_relax_factor", 0.0);
    list.SetStringValue("honor_original_bounds", "yes");
    if (application->Initialize() != Ipopt::Solve_Succeeded) {
      throw std::runtime_error("NmpcController: IPOPT failed to initialise");
    }
    report.input = Vector::Zero(plant.input_dimension());
  }

  const Plant& plant;
  const Reference& reference;
  NmpcOptions options;
  double sample_period;
  MultipleShootingProblem problem;
  Ipopt::SmartPtr<ShootingNlp> nlp;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> application;
  Iterate previous;
  NmpcSolveReport report;
  Vector last_solution;
};

NmpcController::NmpcController(const Plant& plant, const Reference& reference,
                               const IntegratorConfig& interval_integrator,
                               double sample_period, const NmpcOptions& options)
    : impl_(std::make_unique<Impl>(plant, reference, interval_integrator, sample_period,
                                   options)) {}

NmpcController::~NmpcController() = default;
NmpcController::NmpcController(NmpcController&&) noexcept = default;
NmpcController& NmpcController::operator=(NmpcController&&) noexcept = default;

const NmpcSolveReport& NmpcController::Solve(double t, const VectorConstRef& x,
                                             const VectorConstRef& previous_input) {
  const double cpu_start = ThreadCpuSeconds();
  Impl& impl = *impl_;
  MultipleShootingProblem& problem = impl.problem;
  problem.SetStage(t, x, previous_input);
  ShootingNlp& nlp = *impl.nlp;
  const Eigen::Index stage = problem.state_dimension() + problem.input_dimension();
  nlp.warm = impl.options.warm_start && impl.previous.has_value;
  nlp.start.w.resize(problem.variable_count());
  if (nlp.warm) {
    ShiftBlocks(impl.previous.w, nlp.start.w, stage);
    nlp.start.w.head(problem.state_dimension()) = x;
    ShiftBlocks(impl.previous.z_lower, nlp.start.z_lower, stage);
    ShiftBlocks(impl.previous.z_upper, nlp.start.z_upper, stage);
    ShiftBlocks(impl.previous.lambda, nlp.start.lambda, problem.state_dimension());
  } else {
    problem.InitialGuess(nlp.start.w);
  }
  Ipopt::OptionsList& list = *impl.application->Options();
  list.SetStringValue("warm_start_init_point", nlp.warm ? "yes" : "no");
  if (nlp.warm) {
    list.SetNumericValue("warm_start_bound_push", 1e-6);
    list.SetNumericValue("warm_start_mult_bound_push", 1e-6);
    list.SetNumericValue("mu_init", 1e-4);
  } else {
    list.SetNumericValue("mu_init", 0.1);
  }
  nlp.solution.has_value = false;
  nlp.objective = kNmpcNaN;
  const Ipopt::ApplicationReturnStatus status =
      impl.application->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(Ipopt::GetRawPtr(impl.nlp)));

  NmpcSolveReport& report = impl.report;
  report.status = StatusName(status);
  report.status_code = static_cast<int>(status);
  const auto statistics = impl.application->Statistics();
  report.iterations = Ipopt::IsValid(statistics) ? statistics->IterationCount() : 0;
  // IPOPT checks its budget between iterations on a coarse process clock; a solve that ends
  // within its last iteration but past the budget (by this thread's clock) is over it too.
  report.cpu_seconds = ThreadCpuSeconds() - cpu_start;
  report.budget_exceeded = status == Ipopt::Maximum_CpuTime_Exceeded ||
                           report.cpu_seconds > impl.options.time_budget;
  report.iteration_limited =
      status == Ipopt::Maximum_Iterations_Exceeded && impl.options.accept_iteration_limit;
  report.applied = nlp.solution.has_value && !report.budget_exceeded &&
                   (status == Ipopt::Solve_Succeeded ||
                    status == Ipopt::Solved_To_Acceptable_Level || report.iteration_limited) &&
                   nlp.solution.w.allFinite();
  report.objective = nlp.objective;
  if (report.applied) {
    report.input = nlp.solution.w.segment(problem.input_offset(0), problem.input_dimension());
    impl.previous = nlp.solution;
    impl.last_solution = nlp.solution.w;
  } else {
    // No new input: the previous one is held, and the next solve starts cold.
    report.input = previous_input;
    impl.previous.has_value = false;
  }
  return report;
}

void NmpcController::Reset() { impl_->previous.has_value = false; }

const Plant& NmpcController::plant() const { return impl_->plant; }
const Reference& NmpcController::reference() const { return impl_->reference; }
const NmpcOptions& NmpcController::options() const { return impl_->options; }
double NmpcController::sample_period() const { return impl_->sample_period; }
const Vector& NmpcController::last_solution() const { return impl_->last_solution; }

}  // namespace lookahead
