// The Ipopt adapter: the only file that includes Ipopt.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <ctime>
#include <functional>
#include <mutex>
#include <sstream>

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <IpUtils.hpp>

#include "ctap/optim/kkt_solver.hpp"
#include "ctap/optim/multipliers.hpp"
#include "ctap/optim/optimizer.hpp"
#include "ctap/optim/redundancy.hpp"
#include "ctap/optim/screening.hpp"
#include "ctap/optim/warm_start.hpp"

namespace ctap::optim {

// reads of Ipopt's clocks on this thread, through the replacements at the end of this file
thread_local long t_clock_reads = 0;

const char* to_string(SolveStatus s) {
  switch (s) {
    case SolveStatus::kSolved:
      return "solved";
    case SolveStatus::kAcceptable:
      return "acceptable";
    case SolveStatus::kInfeasible:
      return "infeasible";
    case SolveStatus::kIterationLimit:
      return "iteration_limit";
    case SolveStatus::kTimeLimit:
      return "time_limit";
    case SolveStatus::kFailed:
      return "failed";
    case SolveStatus::kStopped:
      return "stopped";
  }
  return "failed";
}

namespace {

// The barrier a repeated solve of the screening starts at, from the last solution's point and
// multipliers estimated there.
constexpr double kRepeatedSolveMu = 1e-3;

using Ipopt::Index;
using Ipopt::Number;

const char* ipopt_name(Ipopt::SolverReturn s) {
  switch (s) {
    case Ipopt::SUCCESS:
      return "Solve_Succeeded";
    case Ipopt::MAXITER_EXCEEDED:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::CPUTIME_EXCEEDED:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::STOP_AT_TINY_STEP:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::STOP_AT_ACCEPTABLE_POINT:
      return "Solved_To_Acceptable_Level";
    case Ipopt::LOCAL_INFEASIBILITY:
      return "Infeasible_Problem_Detected";
    case Ipopt::USER_REQUESTED_STOP:
      return "User_Requested_Stop";
    case Ipopt::DIVERGING_ITERATES:
      return "Diverging_Iterates";
    case Ipopt::RESTORATION_FAILURE:
      return "Restoration_Failed";
    case Ipopt::ERROR_IN_STEP_COMPUTATION:
      return "Error_In_Step_Computation";
    case Ipopt::INVALID_NUMBER_DETECTED:
      return "Invalid_Number_Detected";
    case Ipopt::TOO_FEW_DEGREES_OF_FREEDOM:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::INTERNAL_ERROR:
      return "Internal_Error";
    default:
      return "Unknown_Error";
  }
}

// CPU time of the calling thread: the solve's own, whatever other threads do
double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Debian's MUMPS is not safe to call from several threads at once: its solves take turns.
std::timed_mutex g_mumps;

// [s] per NLP variable from the Adapter's start to Ipopt's first iterate (sparsity, ordering,
// the first factorizations: one piece that cannot be cut short), as last seen in this process;
// the start value is this machine's with a margin (2 cores of an EPYC: 0.48 s for 67,500
// variables, 7 us each).
std::atomic<double> g_setup_s_per_variable{8e-6};

class Adapter : public Ipopt::TNLP {
 public:
  Adapter(const Nlp& nlp, Eigen::VectorXd x0, const Multipliers* mult, double cpu_limit_s,
          Deadline deadline)
      : nlp_(nlp),
        x0_(std::move(x0)),
        mult_(mult),
        cpu_limit_s_(cpu_limit_s),
        cpu_start_s_(thread_cpu_seconds()),
        deadline_(deadline) {
    nlp_.bounds(g_lo_, g_hi_);
    // record the sparsity once, at the start point
    nlp_.jacobian(x0_.data(), jac_);
    y_probe_ = Eigen::VectorXd::Ones(nlp_.rows());
    nlp_.hessian(x0_.data(), 1.0, y_probe_.data(), hess_);
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = nlp_.n;
    m = nlp_.rows();
    nnz_jac = static_cast<Index>(jac_.size());
    nnz_h = static_cast<Index>(hess_.size());
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = nlp_.x_lo[i];
      x_u[i] = nlp_.x_hi[i];
    }
    for (Index i = 0; i < m; ++i) {
      g_l[i] = g_lo_[i];
      g_u[i] = g_hi_[i];
    }
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L, Number* z_U,
                          Index m, bool init_lambda, Number* lambda) override {
    if (init_x)
      for (Index i = 0; i < n; ++i) x[i] = x0_[i];
    if (init_z || init_lambda) {
      if (!mult_ || mult_->z_lower.size() != n || mult_->constraints.size() != m) return false;
      if (init_z)
        for (Index i = 0; i < n; ++i) {
          z_L[i] = mult_->z_lower[i];
          z_U[i] = mult_->z_upper[i];
        }
      if (init_lambda)
        for (Index i = 0; i < m; ++i) lambda[i] = mult_->constraints[i];
    }
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& obj) override {
    obj = nlp_.cost(x);
    return std::isfinite(obj);
  }
  bool eval_grad_f(Index, const Number* x, bool, Number* grad) override {
    nlp_.cost_gradient(x, grad);
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    nlp_.constraints(x, g);
    return true;
  }
  bool eval_jac_g(Index, const Number* x, bool, Index, Index nele, Index* iRow, Index* jCol,
                  Number* values) override {
    if (!values) {
      for (Index e = 0; e < nele; ++e) {
        iRow[e] = jac_.rows()[e];
        jCol[e] = jac_.cols()[e];
      }
      return true;
    }
    jac_.begin_values();
    nlp_.jacobian(x, jac_);
    if (jac_.cursor() != jac_.size()) return false;  // structure changed: a bug, stop cleanly
    std::copy(jac_.values().begin(), jac_.values().end(), values);
    return true;
  }
  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index, const Number* lambda, bool,
              Index nele, Index* iRow, Index* jCol, Number* values) override {
    if (!values) {
      for (Index e = 0; e < nele; ++e) {
        iRow[e] = hess_.rows()[e];
        jCol[e] = hess_.cols()[e];
      }
      return true;
    }
    hess_.begin_values();
    nlp_.hessian(x, obj_factor, lambda, hess_);
    if (hess_.cursor() != hess_.size()) return false;
    std::copy(hess_.values().begin(), hess_.values().end(), values);
    return true;
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number, Number, Number, Number,
                             Number, Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    iterations_ = iter;
    if (proceed_ && !proceed_(iter)) {
      stopped_ = true;
      return false;
    }
    if (iter == 0 && nlp_.n > 0)
      g_setup_s_per_variable = seconds_since(created_) / static_cast<double>(nlp_.n);
    // Ipopt 3.11's max_cpu_time counts the whole process's CPU time, so solves running in
    // other threads would shorten it: the limit is checked here on this thread's clock
    if (thread_cpu_seconds() - cpu_start_s_ > cpu_limit_s_) {
      out_of_time_ = true;
      return false;
    }
    if (deadline_.set()) {
      // no iteration begun that would end after the deadline, judged by the recent ones (the
      // longest, decaying: one with a long line search does not stop all that follow)
      const auto now = std::chrono::steady_clock::now();
      // (before the first: a third of the setup, which factorizes about three times)
      recent_s_ = iter > 0 ? std::max(seconds_since(last_), 0.7 * recent_s_)
                           : seconds_since(created_) / 3.0;
      last_ = now;
      if (deadline_.remaining_s() <= recent_s_) {
        out_of_time_ = deadline_passed_ = true;
        return false;
      }
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number* z_L,
                         const Number* z_U, Index m, const Number*, const Number* lambda,
                         Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    status_ = status;
    x_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    result_mult_.z_lower = Eigen::Map<const Eigen::VectorXd>(z_L, n);
    result_mult_.z_upper = Eigen::Map<const Eigen::VectorXd>(z_U, n);
    result_mult_.constraints = Eigen::Map<const Eigen::VectorXd>(lambda, m);
    objective_ = obj;
  }

  const Nlp& nlp_;
  Eigen::VectorXd x0_, g_lo_, g_hi_, y_probe_;
  const Multipliers* mult_;
  Triplets jac_, hess_;
  Ipopt::SolverReturn status_ = Ipopt::INTERNAL_ERROR;
  Eigen::VectorXd x_;
  Multipliers result_mult_;
  double objective_ = 0.0;
  int iterations_ = 0;
  double cpu_limit_s_, cpu_start_s_;
  Deadline deadline_;
  std::chrono::steady_clock::time_point created_ = std::chrono::steady_clock::now(), last_;
  double recent_s_ = 0.0;  // [s] the recent iterations' length
  bool out_of_time_ = false, deadline_passed_ = false, stopped_ = false;
  std::function<bool(int)> proceed_;  // OptimizerOptions::proceed
};

// Sets an Ipopt option given as text, typed by Ipopt's registry; bad names and values are input
// errors.
void set_option(Ipopt::IpoptApplication& app, const std::string& name, const std::string& value) {
  const auto opt = app.RegOptions()->GetOption(name);
  const std::string where = "Ipopt option '" + name + "'";
  if (!Ipopt::IsValid(opt)) throw InputError(where + ": no such option");
  if (name == "linear_solver")  // the choice decides how solves share threads: one place for it
    throw InputError(where + ": expected the KKT solver from --linear-solver (ldl or mumps)");
  bool ok = false;
  try {
    size_t used = 0;
    switch (opt->Type()) {
      case Ipopt::OT_Number: {
        const double v = std::stod(value, &used);
        ok = used == value.size() && app.Options()->SetNumericValue(name, v);
        break;
      }
      case Ipopt::OT_Integer: {
        const long v = std::stol(value, &used);
        ok = used == value.size() && app.Options()->SetIntegerValue(name, static_cast<int>(v));
        break;
      }
      default:
        ok = app.Options()->SetStringValue(name, value);
    }
  } catch (const std::logic_error&) {
    ok = false;
  }
  if (!ok) throw InputError(where + ": invalid value '" + value + "'");
}

// A fresh application with a fresh options list, over the registered options and journalist of
// one made once per thread: registering Ipopt's few hundred options took a twentieth of a warm
// solve. Ipopt's reference counts are not atomic, so nothing here is shared between threads. An
// output file adds a journal to the journalist: such a solve gets an application of its own.
Ipopt::SmartPtr<Ipopt::IpoptApplication> new_application(const OptimizerOptions& options) {
  for (const auto& option : options.ipopt)
    if (option.first == "output_file") return IpoptApplicationFactory();
  thread_local const Ipopt::SmartPtr<Ipopt::IpoptApplication> registry = IpoptApplicationFactory();
  return new Ipopt::IpoptApplication(
      registry->RegOptions(), new Ipopt::OptionsList(registry->RegOptions(), registry->Jnlst()),
      registry->Jnlst());
}

}  // namespace

namespace {

// One solve, of the transcription certifying the bodies `certified` (empty: all).
OptimizerResult solve_once(const Scenario& scenario, const OptimizerOptions& options,
                           const std::optional<Trajectory>& guess, const std::string& guess_name,
                           const Multipliers* multipliers, const Eigen::VectorXd* x_start,
                           const std::vector<char>& certified = {}) {
  const auto t_start = std::chrono::steady_clock::now();
  OptimizerResult result;
  if (options.proceed && !options.proceed(0)) {  // (stopped before its setup)
    result.status = SolveStatus::kStopped;
    result.ipopt_status = "Stopped (OptimizerOptions::proceed)";
    result.initial_guess = guess ? guess_name : "straight line";
    return result;
  }
  const Transcription tr(scenario, options.transcription, certified);
  const WarmStart& ws = warm_start_of(options);
  result.initial_guess = guess ? guess_name : "straight line";
  result.intervals = tr.layout().intervals;
  result.time_indexed = options.transcription.fixed_duration > 0.0 && scenario.obstacles_move();
  result.obstacle_horizon = options.transcription.obstacle_horizon;
  const bool whole_point = x_start && x_start->size() == tr.nlp().n;
  if (x_start && !whole_point)  // said, not silent: the plan then starts from the guess
    result.initial_guess += " (start point of " + std::to_string(x_start->size()) +
                            " variables ignored: this NLP has " + std::to_string(tr.nlp().n) + ")";
  Eigen::VectorXd x0 =
      whole_point ? Eigen::VectorXd(x_start->cwiseMax(tr.nlp().x_lo).cwiseMin(tr.nlp().x_hi))
                  : tr.initial_point(guess ? *guess : tr.straight_line_guess());
  Eigen::VectorXd unresolved;  // the guess's own point, kept for the primal start
  if (ws.resolve_redundancy && !whole_point) {
    unresolved = x0;
    resolve_redundancy(tr, x0, ws.redundancy);  // certificates re-derived too
  }

  // multipliers only with a start of this transcription's size (a previous solve of it)
  const bool use_mult = options.warm_start_multipliers && multipliers && whole_point &&
                        multipliers->z_lower.size() == tr.nlp().n &&
                        multipliers->constraints.size() == tr.nlp().rows();
  if (options.warm_start_multipliers && multipliers && !use_mult)
    result.initial_guess += " (multipliers ignored: not of this NLP's start point)";
  MultiplierEstimate estimate;
  bool estimated = ws.estimate_multipliers && !use_mult;
  double start_mu = ws.estimated_mu;  // Ipopt's barrier at an estimated start
  if (estimated) {
    if (!(ws.estimated_mu > 0.0 && ws.estimated_mu < 1.0))
      throw InputError(
          "optimizer option estimated_mu: expected a barrier parameter in (0, 1), got " +
          std::to_string(ws.estimated_mu));
    if (ws.estimate_fallback_mu != 0.0 &&
        !(ws.estimate_fallback_mu > 0.0 && ws.estimate_fallback_mu < 1.0))
      throw InputError(
          "optimizer option estimate_fallback_mu: expected 0 or a barrier parameter in (0, 1), "
          "got " +
          std::to_string(ws.estimate_fallback_mu));
    Eigen::VectorXd centred = x0;
    tr.center_certificates(centred);
    estimate = estimate_multipliers(tr.nlp(), centred, ws.estimated_mu);
    if (ws.estimate_max_residual > 0.0 && estimate.residual > ws.estimate_max_residual) {
      // far from a KKT point: an estimate this near the barrier's end would mislead Ipopt
      std::ostringstream note;
      note << " (estimate's KKT residual " << estimate.residual;
      if (ws.estimate_fallback_mu > 0.0) {
        // re-estimated for a start further up the barrier path, from the same point
        start_mu = ws.estimate_fallback_mu;
        estimate = estimate_multipliers(tr.nlp(), centred, start_mu);
        x0 = std::move(centred);
        note << ": re-estimated at barrier " << start_mu << ")";
      } else {
        // Ipopt's defaults from the guess's own point (the resolve's point starts them no
        // better: benchmarks/README.md)
        estimated = false;
        if (unresolved.size() > 0) x0 = unresolved;
        note << ": primal start)";
      }
      result.initial_guess += note.str();
    } else {
      x0 = std::move(centred);
    }
  }
  // the deadline passed before Ipopt starts: the start point is the best there is
  auto stop_at_deadline = [&](const char* where) {
    result.status = SolveStatus::kTimeLimit;
    result.deadline_passed = true;
    result.ipopt_status = std::string("Time limit (") + where + ")";
    result.x = x0;
    result.constraint_violation = tr.nlp().violation(x0.data());
    result.plan = tr.trajectory(x0);
    result.solve_time_s = seconds_since(t_start);
  };
  if (options.deadline.passed()) {
    stop_at_deadline("before the solve");
    return result;
  }
  if (options.deadline.remaining_s() < g_setup_s_per_variable * tr.nlp().n) {
    stop_at_deadline("too little time left for the solve's setup");
    return result;
  }
  Ipopt::SmartPtr<Adapter> adapter = new Adapter(tr.nlp(), x0,
                                                 use_mult    ? multipliers
                                                 : estimated ? &estimate.multipliers
                                                             : nullptr,
                                                 options.max_cpu_time, options.deadline);
  adapter->proceed_ = options.proceed;
  result.variables = tr.nlp().n;
  result.constraints = tr.nlp().rows();
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new_application(options);
  app->Options()->SetIntegerValue("print_level", options.print_level);
  app->Options()->SetStringValue("sb", "yes");  // no banner
  app->Options()->SetNumericValue("tol", options.tolerance);
  app->Options()->SetNumericValue("acceptable_tol", options.acceptable_tolerance);
  app->Options()->SetIntegerValue("max_iter", options.max_iterations);
  app->Options()->SetNumericValue("mu_init", ws.mu_init);
  app->Options()->SetStringValue("bound_mult_init_method",
                                 ws.mu_based_bound_multipliers ? "mu-based" : "constant");
  app->Options()->SetStringValue("mu_strategy", ws.mu_strategy);
  app->Options()->SetStringValue("mu_oracle", ws.mu_oracle);
  app->Options()->SetStringValue("fast_step_computation", ws.fast_step_computation ? "yes" : "no");
  app->Options()->SetStringValue("hessian_approximation",
                                 options.exact_hessian ? "exact" : "limited-memory");
  if (use_mult || estimated) {
    app->Options()->SetStringValue("warm_start_init_point", "yes");
    // a previous solve's point stays where it is; an estimate is pushed as far as its barrier
    const double push = use_mult ? 1e-9 : start_mu;
    for (const char* o :
         {"warm_start_bound_push", "warm_start_bound_frac", "warm_start_slack_bound_push",
          "warm_start_slack_bound_frac", "warm_start_mult_bound_push"})
      app->Options()->SetNumericValue(o, push);
    if (estimated) app->Options()->SetNumericValue("mu_init", start_mu);
  }
  if (options.linear_solver == "ldl") {
    kkt::register_ldl_with_ipopt();
    app->Options()->SetStringValue("linear_solver", "ma27");
    app->Options()->SetStringValue("linear_system_scaling", "none");
    // without pivoting the factorization needs the quasi-definite form: always regularize
    // the constraint block; MA27's pivot tolerance means nothing here
    app->Options()->SetStringValue("perturb_always_cd", "yes");
    app->Options()->SetNumericValue("ma27_pivtolmax", 1e-8);
    app->Options()->SetNumericValue("ma27_liw_init_factor", 1.0);
    app->Options()->SetNumericValue("ma27_la_init_factor", 1.0);
  } else if (options.linear_solver != "mumps") {  // linear_solver_names()
    throw InputError("optimizer option linear_solver: expected ldl or mumps, got \"" +
                     options.linear_solver + "\"");
  }
  if (options.derivative_test) {
    app->Options()->SetStringValue("derivative_test", "second-order");
    app->Options()->SetNumericValue("derivative_test_tol", 1e-4);
  }
  for (const auto& [name, value] : options.ipopt) set_option(*app, name, value);
  // no options file: a stray ipopt.opt in the working directory must not change results
  Ipopt::ApplicationReturnStatus st = app->Initialize("");
  if (st != Ipopt::Solve_Succeeded) {
    result.ipopt_status = "Initialization_Failed";
    return result;
  }
  std::unique_lock<std::timed_mutex> mumps_turn(g_mumps, std::defer_lock);
  if (options.linear_solver == "mumps") {
    if (!options.deadline.set()) {
      mumps_turn.lock();
    } else if (!mumps_turn.try_lock_for(
                   std::chrono::duration<double>(options.deadline.remaining_s()))) {
      stop_at_deadline("waiting for MUMPS");
      return result;
    }
  }
  const auto t_ipopt = std::chrono::steady_clock::now();
  const long clock_reads = t_clock_reads;
  {
    const kkt::ScopedDeadline refuse_late_factorizations(options.deadline);
    st = app->OptimizeTNLP(adapter);
  }
  result.ipopt_clock_reads = t_clock_reads - clock_reads;
  // The application owns its MUMPS instance, whose destructor calls MUMPS (job -2, and MPI's
  // instance count): it goes while this solve still has MUMPS's turn.
  app = nullptr;
  if (mumps_turn.owns_lock()) mumps_turn.unlock();
  const auto t_end = std::chrono::steady_clock::now();
  result.solve_time_s = std::chrono::duration<double>(t_end - t_start).count();
  result.ipopt_time_s = std::chrono::duration<double>(t_end - t_ipopt).count();
  // stopped by the deadline: in the callback, or by a factorization refused
  result.deadline_passed = adapter->deadline_passed_ ||
                           (options.deadline.passed() && adapter->status_ != Ipopt::SUCCESS &&
                            adapter->status_ != Ipopt::STOP_AT_ACCEPTABLE_POINT);
  if (adapter->out_of_time_ || result.deadline_passed) adapter->status_ = Ipopt::CPUTIME_EXCEEDED;
  // (Ipopt 3.14's name for its max_wall_time)
  result.ipopt_status =
      result.deadline_passed ? "Maximum_WallTime_Exceeded" : ipopt_name(adapter->status_);
  result.iterations = adapter->iterations_;
  if (adapter->stopped_) result.ipopt_status = "Stopped (OptimizerOptions::proceed)";
  switch (adapter->stopped_ ? Ipopt::USER_REQUESTED_STOP : adapter->status_) {
    case Ipopt::USER_REQUESTED_STOP:
      result.status = adapter->stopped_ ? SolveStatus::kStopped : SolveStatus::kFailed;
      break;
    case Ipopt::SUCCESS:
      result.status = SolveStatus::kSolved;
      break;
    case Ipopt::STOP_AT_ACCEPTABLE_POINT:
      result.status = SolveStatus::kAcceptable;
      break;
    case Ipopt::LOCAL_INFEASIBILITY:
      result.status = SolveStatus::kInfeasible;
      break;
    case Ipopt::MAXITER_EXCEEDED:
      result.status = SolveStatus::kIterationLimit;
      break;
    case Ipopt::CPUTIME_EXCEEDED:
      result.status = SolveStatus::kTimeLimit;
      break;
    default:
      result.status = SolveStatus::kFailed;
      break;
  }
  if (adapter->x_.size() == tr.nlp().n) {
    result.x = adapter->x_;
    result.objective = adapter->objective_;
    result.constraint_violation = tr.nlp().violation(result.x.data());
    result.plan = tr.trajectory(result.x);
    result.multipliers = adapter->result_mult_;
  }
  return result;
}

// The whole transcription's bodies that a solution brings nearer their obstacle than their
// margin although the NLP did not certify them.
int uncertified_violations(const Transcription& whole, const std::vector<char>& certified,
                           const Eigen::VectorXd& x) {
  const std::vector<char> near = bodies_near(whole, x, 0.0);
  int count = 0;
  for (size_t b = 0; b < near.size(); ++b) count += near[b] && !certified[b];
  return count;
}

}  // namespace

OptimizerResult optimize(const Scenario& scenario, const OptimizerOptions& options,
                         const std::optional<Trajectory>& guess, const std::string& guess_name,
                         const Multipliers* multipliers, const Eigen::VectorXd* x_start) {
  if (!(options.certificate_screening > 0.0) || x_start || multipliers ||
      scenario.obstacles.empty())
    return solve_once(scenario, options, guess, guess_name, multipliers, x_start);
  const auto t_start = std::chrono::steady_clock::now();
  // the knots once for the transcriptions below (their count comes from the path-length lower
  // bound, whose visibility graph costs more than building a transcription)
  OptimizerOptions opt = options;
  opt.transcription.intervals = interval_count(scenario, options.transcription);
  const Transcription whole(scenario, opt.transcription);
  // the guess's positions from a transcription certifying no body (bodies_near reads positions
  // alone, and the whole one's initial point would work out every body's certificate)
  const Transcription positions(scenario, opt.transcription,
                                std::vector<char>(whole.swept_bodies().size(), 0));
  std::vector<char> certified =
      bodies_near(whole, positions.initial_point(guess ? *guess : positions.straight_line_guess()),
                  opt.certificate_screening);
  OptimizerOptions repeat = opt;
  WarmStart& warm = edit_warm_start(repeat);
  warm.estimate_multipliers = true;
  warm.estimated_mu = kRepeatedSolveMu;
  warm.resolve_redundancy = false;
  OptimizerResult sum;
  for (int round = 1;; ++round) {
    const long count = std::count(certified.begin(), certified.end(), 1);
    const bool all = count == static_cast<long>(certified.size());
    // a repeated solve starts from the last solution, its multipliers estimated near the
    // barrier's end (docs/tuning.md, "Certificate screening"), unless told to start again
    const bool from_last =
        round > 1 && sum.ok() && sum.x.size() > 0 && warm_start_of(opt).repeat_from_solution;
    OptimizerResult r = solve_once(scenario, from_last ? repeat : opt,
                                   from_last ? std::optional<Trajectory>(sum.plan) : guess,
                                   guess_name, nullptr, nullptr, certified);
    r.iterations += sum.iterations;
    r.ipopt_time_s += sum.ipopt_time_s;
    r.ipopt_clock_reads += sum.ipopt_clock_reads;
    r.solve_time_s = seconds_since(t_start);
    const int violations = r.x.size() > 0 ? uncertified_violations(whole, certified, r.x) : 0;
    if ((violations == 0 && r.ok()) || all || r.deadline_passed ||
        r.status == SolveStatus::kStopped) {
      std::ostringstream note;
      note << " (certified " << count << " of " << certified.size() << " swept bodies";
      if (round > 1) note << ", " << round << " solves";
      note << (from_last ? ", the last from the one before)" : ")");
      r.initial_guess += note.str();
      return r;
    }
    // a body left out comes too near (or the solve failed): solve again with the bodies near
    // this solution certified too, the third time (or after a failure) with all
    sum = r;
    if (round >= 2 || !r.ok() || r.x.size() == 0) {
      certified.assign(certified.size(), 1);
    } else {
      const std::vector<char> near = bodies_near(whole, r.x, opt.certificate_screening);
      for (size_t b = 0; b < certified.size(); ++b) certified[b] = certified[b] || near[b];
    }
  }
}

}  // namespace ctap::optim

// Ipopt 3.11's profiling clocks. Its timed tasks call CpuTime(), SysTime() and WallclockTime() at
// every start and end, thousands of times a solve, and the first two are getrusage system calls
// (about 1.3 us each on these machines): 20 % of a solve with the LDL KKT solver. Ipopt 3.14
// stopped timing by default for this reason (coin-or/Ipopt#299); 3.11 has no option, but calls
// these through its PLT, so these definitions replace its own in every process that links ctap:
// a monotonic clock for both CPU and wall time, no system time. Ipopt's printed "CPU secs" are
// then wall seconds; ctap's CPU limit is measured on the solving thread's clock (Adapter).
namespace Ipopt {

Number CpuTime() {
  return WallclockTime();
}

Number SysTime() {
  return 0.0;
}

Number WallclockTime() {
  ++ctap::optim::t_clock_reads;
  static const auto t0 = std::chrono::steady_clock::now();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace Ipopt
