// Micro-benchmarks of the kernels planners spend their time in. Prints and saves (with
// --benchmark_out=FILE --benchmark_out_format=json) Google Benchmark's figures.
#include <benchmark/benchmark.h>
#include <dlfcn.h>

#include <cmath>
#include <memory>
#include <vector>

#include "ctap/api/api.hpp"
#include "ctap/model/lower_bound.hpp"
#include "ctap/model/random.hpp"
#include "ctap/model/scenario.hpp"
#include "ctap/model/statics.hpp"
#include "ctap/optim/kkt_solver.hpp"
#include "ctap/optim/multipliers.hpp"
#include "ctap/optim/optimizer.hpp"
#include "ctap/optim/redundancy.hpp"
#include "ctap/render/html.hpp"
#include "ctap/rl/env.hpp"
#include "ctap/rl/policy.hpp"
#include "ctap/rl/team.hpp"
#include "ctap/sim/simulator.hpp"

namespace ctap {
namespace {

void BM_TensionClosedForm(benchmark::State& state) {
  const Scenario s = realworld_scenario();
  for (auto _ : state) benchmark::DoNotOptimize(solve_tensions(s.robot, s.start, s.start_aerial));
}
BENCHMARK(BM_TensionClosedForm);

void BM_TensionGeneralThreePlusThree(benchmark::State& state) {
  RobotParams r;
  r.aerial_cable_lengths = {1, 1, 1};
  r.ground_anchors = {{1.5, 0, 0}, {-0.75, 1.3, 0}, {-0.75, -1.3, 0}};
  const Vec3 p(0, 0, 0.6);
  const auto a = default_aerial_placement(r, p);
  for (auto _ : state) benchmark::DoNotOptimize(solve_tensions(r, p, a));
}
BENCHMARK(BM_TensionGeneralThreePlusThree);

void BM_ForwardStatics(benchmark::State& state) {
  const Scenario s = realworld_scenario();
  auto l = winch_lengths(s.robot, s.start);
  l[0] += 0.01;
  for (auto _ : state) benchmark::DoNotOptimize(forward_statics(s.robot, s.start_aerial, l));
}
BENCHMARK(BM_ForwardStatics);

// The quasi-static model's rest with torque-limited winches (Newton on the platform's energy),
// from the rest 5 mm away, as an environment step starts it.
void BM_WinchStatics(benchmark::State& state) {
  const Scenario s = realworld_scenario();
  auto l = winch_lengths(s.robot, s.start);
  l[0] += 0.01;
  const std::vector<double> ff{4.97, 4.97};
  const Vec3 guess = s.start + Vec3(0.005, 0, 0);
  for (auto _ : state)
    benchmark::DoNotOptimize(winch_statics(s.robot, s.start_aerial, l, ff, guess));
}
BENCHMARK(BM_WinchStatics);

void BM_SegmentBoxDistance(benchmark::State& state) {
  const Obstacle o = Obstacle::cuboid({0.45, -0.498, 0}, {0.4, 0.4, 0.8});
  Rng rng(1);
  std::vector<Vec3> pts;
  for (int i = 0; i < 1024; ++i)
    pts.emplace_back(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(0, 1.5));
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(o.distance(pts[k & 1023], pts[(k + 1) & 1023]));
    ++k;
  }
}
BENCHMARK(BM_SegmentBoxDistance);

// The hull of four points (a cable's sweep over an interval: within 0.2 m of each other, anywhere
// within 1 m of a box, 6 of the 256 meeting it) against the box, with the separating direction
// (the certificates' start, optim/transcription.cpp)
void BM_HullBoxDistance(benchmark::State& state) {
  const Aabb box = Obstacle::cuboid({0.45, -0.498, 0}, {0.4, 0.4, 0.8}).bounds();
  Rng rng(1);
  std::vector<Vec3> pts;
  for (int i = 0; i < 256; ++i) {
    const Vec3 c(rng.uniform(-0.5, 1.4), rng.uniform(-1.5, 0.5), rng.uniform(-0.5, 1.8));
    for (int j = 0; j < 4; ++j)
      pts.push_back(c +
                    Vec3(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1)));
  }
  size_t k = 0;
  Vec3 n;
  for (auto _ : state) {
    benchmark::DoNotOptimize(hull_box_distance(&pts[k & 1020], 4, box, &n));
    k += 4;
  }
}
BENCHMARK(BM_HullBoxDistance);

void BM_ConfigurationClearance(benchmark::State& state) {
  const Scenario s = realworld_scenario();
  const Configuration q = s.start_configuration();
  for (auto _ : state)
    benchmark::DoNotOptimize(clearance(s.robot, s.obstacles, q, s.robot.planning));
}
BENCHMARK(BM_ConfigurationClearance);

void BM_ConfigurationCheck(benchmark::State& state) {
  const Scenario s = realworld_scenario();
  const Configuration q = s.start_configuration();
  for (auto _ : state)
    benchmark::DoNotOptimize(check_configuration(s.robot, s.obstacles, q, s.robot.planning));
}
BENCHMARK(BM_ConfigurationCheck);

void BM_LowerBound(benchmark::State& state) {
  const Scenario s = realworld_scenario();
  for (auto _ : state)
    benchmark::DoNotOptimize(path_length_lower_bound(s.start, s.target, s.obstacles, 0.08));
}
BENCHMARK(BM_LowerBound)->Unit(benchmark::kMillisecond);

struct NlpFixture {
  Scenario s = realworld_scenario();
  optim::Transcription tr{s, optim::TranscriptionOptions{}};
  Eigen::VectorXd x = tr.initial_point(tr.straight_line_guess());
  Eigen::VectorXd g = Eigen::VectorXd::Zero(tr.nlp().rows());
  Eigen::VectorXd y = Eigen::VectorXd::Ones(tr.nlp().rows());
};

void BM_NlpConstraints(benchmark::State& state) {
  NlpFixture f;
  for (auto _ : state) f.tr.nlp().constraints(f.x.data(), f.g.data());
  state.counters["rows"] = f.tr.nlp().rows();
}
BENCHMARK(BM_NlpConstraints)->Unit(benchmark::kMicrosecond);

void BM_NlpJacobian(benchmark::State& state) {
  NlpFixture f;
  optim::Triplets jac;
  f.tr.nlp().jacobian(f.x.data(), jac);
  for (auto _ : state) {
    jac.begin_values();
    f.tr.nlp().jacobian(f.x.data(), jac);
  }
  state.counters["nonzeros"] = static_cast<double>(jac.size());
}
BENCHMARK(BM_NlpJacobian)->Unit(benchmark::kMicrosecond);

void BM_NlpHessian(benchmark::State& state) {
  NlpFixture f;
  optim::Triplets hess;
  f.tr.nlp().hessian(f.x.data(), 1.0, f.y.data(), hess);
  for (auto _ : state) {
    hess.begin_values();
    f.tr.nlp().hessian(f.x.data(), 1.0, f.y.data(), hess);
  }
  state.counters["nonzeros"] = static_cast<double>(hess.size());
}
BENCHMARK(BM_NlpHessian)->Unit(benchmark::kMicrosecond);

// The KKT solver's kernels on the real-world case's augmented system as Ipopt assembles it
// (variables, slacks of the inequalities, multipliers: [W + D_x, 0, J_c^T, J_d^T; 0, D_s, 0, -I;
// J_c, 0, -d, 0; J_d, -I, 0, -d], lower triangle) at the straight line, quasi-definite values
struct KktFixture {
  int n = 0, nz = 0, la = 0, liw = 0, nsteps = 0, maxfrt = 0;
  int icntl[30], info[20];
  double cntl[5];
  std::vector<int> irn, icn, iw, ikeep, iw1;
  std::vector<double> values, a;
  KktFixture() {
    NlpFixture f;
    const optim::Nlp& nlp = f.tr.nlp();
    optim::Triplets jac, hess;
    nlp.jacobian(f.x.data(), jac);  // the structure (with values), once
    nlp.hessian(f.x.data(), 1.0, f.y.data(), hess);
    Eigen::VectorXd g_lo, g_hi;
    nlp.bounds(g_lo, g_hi);
    const int nx = nlp.n, m = nlp.rows();
    std::vector<int> slack(m, -1), row(m);  // an inequality's slack; each row's place
    int ns = 0, nc = 0;
    for (int r = 0; r < m; ++r)
      if (g_lo[r] != g_hi[r]) slack[r] = ns++;
    for (int r = 0; r < m; ++r) row[r] = slack[r] < 0 ? nx + ns + nc++ : 0;
    for (int r = 0, nd = 0; r < m; ++r)
      if (slack[r] >= 0) row[r] = nx + ns + nc + nd++;
    n = nx + ns + m;
    auto add = [&](int i, int j, double v) {  // 0-based, either triangle
      irn.push_back(std::max(i, j) + 1);
      icn.push_back(std::min(i, j) + 1);
      values.push_back(v);
    };
    std::vector<double> diag(nx, 1.0);
    for (size_t k = 0; k < hess.size(); ++k) {
      const int i = hess.rows()[k], j = hess.cols()[k];
      const double v = hess.values()[k];
      if (i != j) {
        diag[i] += std::abs(v);
        diag[j] += std::abs(v);
      }
    }
    for (size_t k = 0; k < hess.size(); ++k) add(hess.rows()[k], hess.cols()[k], hess.values()[k]);
    for (int j = 0; j < nx; ++j) add(j, j, diag[j]);  // diagonally dominant: positive definite
    for (int s = 0; s < ns; ++s) add(nx + s, nx + s, 1.0);
    for (size_t k = 0; k < jac.size(); ++k) add(row[jac.rows()[k]], jac.cols()[k], jac.values()[k]);
    for (int r = 0; r < m; ++r) {
      if (slack[r] >= 0) add(row[r], nx + slack[r], -1.0);
      add(row[r], row[r], -1e-8);
    }
    nz = static_cast<int>(values.size());
    optim::kkt::ma27id(icntl, cntl);
    liw = 2 * (2 * nz + 3 * n + 1);
    iw.assign(liw, 0);
    ikeep.assign(3 * n, 0);
    iw1.assign(2 * n, 0);
    int iflag = 0;
    double ops = 0.0;
    optim::kkt::ma27ad(&n, &nz, irn.data(), icn.data(), iw.data(), &liw, ikeep.data(), iw1.data(),
                       &nsteps, &iflag, icntl, cntl, info, &ops);
    liw = info[5];
    la = std::max(nz, info[4]);
    iw.assign(liw, 0);
    a.assign(la, 0.0);
  }
  int factor() {
    std::copy(values.begin(), values.end(), a.begin());
    optim::kkt::ma27bd(&n, &nz, irn.data(), icn.data(), a.data(), &la, iw.data(), &liw,
                       ikeep.data(), &nsteps, &maxfrt, iw1.data(), icntl, cntl, info);
    return info[0];
  }
};

void BM_KktFactorization(benchmark::State& state) {
  KktFixture k;
  if (k.factor() != 0) state.SkipWithError("the KKT matrix did not factorize");
  for (auto _ : state) benchmark::DoNotOptimize(k.factor());
  state.counters["rows"] = k.n;
  state.counters["entries"] = k.nz;
  state.counters["negative pivots"] = k.info[14];
}
BENCHMARK(BM_KktFactorization)->Unit(benchmark::kMicrosecond);

void BM_KktSolve(benchmark::State& state) {
  KktFixture k;
  if (k.factor() != 0) state.SkipWithError("the KKT matrix did not factorize");
  std::vector<double> rhs(k.n, 1.0), w(k.maxfrt);
  for (auto _ : state) {
    optim::kkt::ma27cd(&k.n, k.a.data(), &k.la, k.iw.data(), &k.liw, w.data(), &k.maxfrt,
                       rhs.data(), k.iw1.data(), &k.nsteps, k.icntl, k.cntl);
    benchmark::DoNotOptimize(rhs.data());
  }
}
BENCHMARK(BM_KktSolve)->Unit(benchmark::kMicrosecond);

// the hybrid's warm-start extras at a collision-free point (the cold plan resampled): centring
// every body's certificate, then the multiplier estimate
struct WarmFixture {
  Scenario s = realworld_scenario();
  optim::Transcription tr{s, optim::TranscriptionOptions{}};
  Eigen::VectorXd x = tr.initial_point(optim::optimize(s, optim::OptimizerOptions{}).plan);
};

void BM_CenterCertificates(benchmark::State& state) {
  const WarmFixture f;
  int centred = 0;
  for (auto _ : state) {
    Eigen::VectorXd x = f.x;
    centred = f.tr.center_certificates(x);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["bodies"] = static_cast<double>(f.tr.swept_bodies().size());
  state.counters["centred"] = centred;
}
BENCHMARK(BM_CenterCertificates)->Unit(benchmark::kMicrosecond);

void BM_EstimateMultipliers(benchmark::State& state) {
  WarmFixture f;
  f.tr.center_certificates(f.x);
  int active = 0;
  for (auto _ : state) active = optim::estimate_multipliers(f.tr.nlp(), f.x, 1e-4).active;
  state.counters["active"] = active;
}
BENCHMARK(BM_EstimateMultipliers)->Unit(benchmark::kMicrosecond);

// The hybrid's resolve (optim/redundancy.hpp) on the real-world case from the straight line,
// platform held (0) or moving (1).
void BM_ResolveRedundancy(benchmark::State& state) {
  const Scenario s = realworld_scenario();
  const optim::Transcription tr(s, {});
  const Eigen::VectorXd x0 = tr.initial_point(tr.straight_line_guess());
  optim::RedundancyOptions options;
  options.move_platform = state.range(0) == 1;
  int steps = 0;
  for (auto _ : state) {
    Eigen::VectorXd x = x0;
    steps = optim::resolve_redundancy(tr, x, options).iterations;
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["LM steps"] = steps;
  state.counters["knots"] = tr.layout().knots();
}
BENCHMARK(BM_ResolveRedundancy)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The same, platform moving, on the first ten paper cases (seed 1) in turn: the hybrid's size
void BM_ResolveRedundancyPaper(benchmark::State& state) {
  const Suite suite = generate_paper_suite(10, 1);
  std::vector<std::unique_ptr<optim::Transcription>> trs;
  std::vector<Eigen::VectorXd> starts;
  for (const Scenario& s : suite.scenarios) {
    trs.push_back(std::make_unique<optim::Transcription>(s, optim::TranscriptionOptions{}));
    starts.push_back(trs.back()->initial_point(trs.back()->straight_line_guess()));
  }
  size_t c = 0;
  for (auto _ : state) {
    Eigen::VectorXd x = starts[c];
    benchmark::DoNotOptimize(optim::resolve_redundancy(*trs[c], x).iterations);
    c = (c + 1) % trs.size();
  }
}
BENCHMARK(BM_ResolveRedundancyPaper)->Unit(benchmark::kMillisecond);

// The real-world case solved cold, with each KKT solver inside Ipopt; ms_per_iteration (the time
// inside Ipopt over its iterations) is the figure to compare (both take the same iterations)
void ipopt_solve(benchmark::State& state, const char* linear_solver) {
  const Scenario s = realworld_scenario();
  optim::OptimizerOptions opt;
  opt.linear_solver = linear_solver;
  int iterations = 0;
  double seconds = 0.0;
  for (auto _ : state) {
    const optim::OptimizerResult r = optim::optimize(s, opt);
    iterations = r.iterations;
    seconds += r.ipopt_time_s;
  }
  state.counters["iterations"] = iterations;
  state.counters["ms_per_iteration"] =
      1e3 * seconds / (static_cast<double>(state.iterations()) * std::max(iterations, 1));
}
BENCHMARK_CAPTURE(ipopt_solve, RealWorldMumps, "mumps")
    ->Name("BM_IpoptSolveRealWorld/mumps")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);
BENCHMARK_CAPTURE(ipopt_solve, RealWorldLdl, "ldl")
    ->Name("BM_IpoptSolveRealWorld/ldl")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);

void BM_SimulatorControlStep(benchmark::State& state) {
  const Scenario s = realworld_scenario();
  Simulator sim(s);
  const std::vector<Vec3> v(2, Vec3(0.01, 0, 0));
  const std::vector<double> rate(2, 0.0);
  for (auto _ : state) sim.step(v, rate);
  state.counters["control_steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimulatorControlStep)->Unit(benchmark::kMicrosecond);

// one control step of the multi-agent environment, each backend, on one core
void env_steps(benchmark::State& state, EnvBackend backend) {
  const Scenario s = realworld_scenario();
  EnvConfig c;
  c.backend = backend;
  c.time_limit = 1e9;
  MultiAgentEnv env(s.robot, c);
  env.reset(s, 1);
  Rng rng(1);
  std::vector<Eigen::VectorXf> a;
  for (int i = 0; i < env.num_agents(); ++i) a.push_back(Eigen::VectorXf::Zero(env.action_size(i)));
  long k = 0;
  for (auto _ : state) {
    // small wandering commands, reset now and then
    for (auto& x : a)
      for (int c2 = 0; c2 < x.size(); ++c2)
        x[c2] = static_cast<float>(0.3 * std::sin(0.05 * k + c2));
    const EnvStep st = env.step(a);
    if (st.terminated[0] || st.truncated[0] || ++k % 500 == 0) env.reset(s, k);
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
void BM_EnvStepQuasiStatic(benchmark::State& state) {
  env_steps(state, EnvBackend::kQuasiStatic);
}
void BM_EnvStepMujoco(benchmark::State& state) {
  env_steps(state, EnvBackend::kMuJoCo);
}
BENCHMARK(BM_EnvStepQuasiStatic)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EnvStepMujoco)->Unit(benchmark::kMicrosecond);

// one agent's decision (the Eigen runtime), for network widths 64, 128, 256 (x hidden layers)
void BM_AgentDecision(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0)), layers = static_cast<int>(state.range(1));
  const rl::Policy p = rl::random_policy(RobotParams{}, std::vector<int>(layers, width), 1);
  const Eigen::VectorXf obs = Eigen::VectorXf::Constant(p.observation_size(), 0.1f);
  for (auto _ : state) benchmark::DoNotOptimize(p.actors[0].forward(obs));
}
BENCHMARK(BM_AgentDecision)->Args({64, 2})->Args({128, 2})->Args({256, 3});

// a residual policy's guide (guide.hpp), which its agents add to the network's output: one
// aerial agent's and the ground agent's, with 4 boxes observed (a validation scene's start)
void BM_GuideDecision(benchmark::State& state) {
  Scenario s = realworld_scenario();
  const Vec3 c = s.start;
  s.obstacles = {Obstacle::cuboid({c.x() + 0.5, c.y(), 0.0}, {0.3, 0.3, 0.6}),
                 Obstacle::cuboid({c.x() - 0.6, c.y() + 0.3, 0.0}, {0.2, 0.5, 1.0}),
                 Obstacle::cuboid({c.x(), c.y() - 0.7, 0.0}, {0.6, 0.1, 0.4}),
                 Obstacle::cuboid({c.x() + 0.4, c.y() + 0.8, 0.0}, {0.1, 0.1, 1.2})};
  EnvConfig config;
  MultiAgentEnv env(s.robot, config);
  const Eigen::VectorXf obs = env.reset(s, 1)[0];
  const int agent = static_cast<int>(state.range(0));
  for (auto _ : state)
    benchmark::DoNotOptimize(guide_action(s.robot, config.observation, config.guide, obs, agent));
}
BENCHMARK(BM_GuideDecision)->Arg(0)->Arg(2);

// the HTML viewer page of one real-world run (opt), written to memory; its size as a counter
void BM_ViewerPage(benchmark::State& state) {
  const Scenario s = realworld_scenario();
  PlanOptions o;
  o.planner = "opt";
  const PlanResult r = solve(s, o);
  size_t bytes = 0;
  for (auto _ : state) bytes = viewer_html(s, {{"opt", &r}}, "opt").size();
  state.counters["bytes"] = static_cast<double>(bytes);
  state.counters["samples"] = static_cast<double>(r.trajectory.size());
}
BENCHMARK(BM_ViewerPage)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ctap

int main(int argc, char** argv) {
  // single-threaded BLAS, as the ctap command runs
  using SetThreads = void (*)(int);
  if (auto f = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) f(1);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
