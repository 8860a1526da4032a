// The Python module `ctap` (its compiled part, ctap._ctap): scenarios, solve, bench, the suite
// generators, the policy runtime and the multi-agent environment over numpy. Bad input raises
// ctap.InputError (a ValueError) with the command line's one-line message; arrays of the wrong
// shape raise TypeError naming the expected one; solves and bench runs release the GIL.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

#include "api/api.hpp"
#include "api/bench.hpp"
#include "model/coltrans.hpp"
#include "rl/env.hpp"
#include "rl/policy.hpp"
#include "rl/rollout.hpp"

namespace py = pybind11;

namespace ctap {
namespace {

// nlohmann JSON <-> Python objects, through Python's json module (exact for numbers and strings)
py::object to_python(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}
nlohmann::json from_python(const py::handle& o, const std::string& source) {
  const std::string text = py::module_::import("json").attr("dumps")(o).cast<std::string>();
  return parse_json_text(text, source);
}

std::string shape_of(const py::array& a) {
  std::ostringstream os;
  os << "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) os << (k ? ", " : "") << a.shape(k);
  os << (a.ndim() == 1 ? ",)" : ")");
  return os.str();
}

// A float32 vector of `size` from any array-like, or TypeError naming the expected shape.
Eigen::VectorXf vector_of(const py::handle& o, long size, const std::string& what) {
  const auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(o);
  if (!a)
    throw py::type_error(what + ": expected an array of shape (" + std::to_string(size) + ",)");
  if (a.ndim() != 1 || a.shape(0) != size)
    throw py::type_error(what + ": expected shape (" + std::to_string(size) + ",), got " +
                         shape_of(a));
  return Eigen::Map<const Eigen::VectorXf>(a.data(), size);
}

py::array_t<float> array_of(const Eigen::VectorXf& v) {
  py::array_t<float> a(v.size());
  std::copy(v.data(), v.data() + v.size(), a.mutable_data());
  return a;
}

static_assert(sizeof(Vec3) == 3 * sizeof(double), "a std::vector<Vec3> is N x 3 doubles");

// A read-only view of `count` x `width` doubles owned by `owner` (no copy).
py::array view(const double* data, py::ssize_t count, py::ssize_t width, py::handle owner) {
  std::vector<py::ssize_t> shape{count}, strides{static_cast<py::ssize_t>(sizeof(double)) * width};
  if (width > 1) {
    shape.push_back(width);
    strides.push_back(sizeof(double));
  }
  py::array a(py::dtype::of<double>(), shape, strides, data, owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

// [k][sample] lists stacked into (k, samples[, 3]) (a copy: the lists are separate buffers)
py::array_t<double> stack(const std::vector<std::vector<Vec3>>& lists, py::ssize_t samples) {
  py::array_t<double> a({static_cast<py::ssize_t>(lists.size()), samples, py::ssize_t{3}});
  double* out = a.mutable_data();
  for (const auto& l : lists)
    for (const Vec3& v : l)
      for (int c = 0; c < 3; ++c) *out++ = v[c];
  return a;
}
py::array_t<double> stack(const std::vector<std::vector<double>>& lists, py::ssize_t samples) {
  py::array_t<double> a({static_cast<py::ssize_t>(lists.size()), samples});
  double* out = a.mutable_data();
  for (const auto& l : lists) out = std::copy(l.begin(), l.end(), out);
  return a;
}

Scenario scenario_from(const py::handle& o) {
  if (py::isinstance<Scenario>(o)) return o.cast<Scenario>();
  if (py::isinstance<py::str>(o)) return load_scenario(o.cast<std::string>());
  return scenario_from_json(from_python(o, "scenario"), "scenario");
}

// A planning result that owns its scenario, for to_dict().
struct Result {
  PlanResult r;
  Scenario scenario;
};

PlanOptions plan_options(const std::string& planner, std::uint64_t seed, double time_limit,
                         const std::string& policy, const std::string& linear_solver,
                         double ompl_time, const std::map<std::string, std::string>& ipopt,
                         const std::string& marl_route, double certificate_screening) {
  PlanOptions o;
  o.marl_route = marl_route;
  o.optimizer.certificate_screening = certificate_screening;
  o.planner = planner;
  o.seed = seed;
  o.time_limit_s = time_limit;
  o.policy = policy;
  o.optimizer.linear_solver = linear_solver;
  o.sampler.time_limit = ompl_time;
  for (const auto& [k, v] : ipopt) o.optimizer.ipopt.emplace_back(k, v);
  return o;
}

// The PettingZoo-style parallel environment over numpy: observations, rewards, terminations,
// truncations and infos as dicts keyed by agent name.
class PyEnv {
 public:
  PyEnv(const Scenario& s, const std::string& backend, double time_limit, bool end_on_overload,
        const rl::Policy* policy)
      : scenario_(s) {
    EnvConfig c;
    if (policy) rl::configure_for(*policy, c);
    if (backend == "mujoco")
      c.backend = EnvBackend::kMuJoCo;
    else if (backend != "quasi_static")
      throw InputError("MultiAgentEnv: backend: expected quasi_static or mujoco, got \"" + backend +
                       "\"");
    if (!(time_limit > 0.0 && std::isfinite(time_limit)))
      throw InputError("MultiAgentEnv: time_limit: expected simulated seconds > 0, got " +
                       py::repr(py::float_(time_limit)).cast<std::string>());
    c.time_limit = time_limit;
    c.end_on_overload = end_on_overload;
    env_ = std::make_unique<MultiAgentEnv>(s.robot, c);
  }
  const std::vector<std::string>& agents() const { return env_->agents(); }
  // PettingZoo's `agents`: the agents still acting, none before reset() and after the episode
  std::vector<std::string> live_agents() const {
    return done_ ? std::vector<std::string>{} : agents();
  }
  int observation_size() const { return env_->observation_size(); }
  int action_size(const std::string& agent) const { return env_->action_size(index(agent)); }

  py::tuple reset(std::uint64_t seed, const py::object& scenario) {
    if (!scenario.is_none()) scenario_ = scenario_from(scenario);
    const auto obs = env_->reset(scenario_, seed);
    done_ = false;
    return py::make_tuple(observations(obs), infos(nullptr));
  }

  py::tuple step(const py::dict& actions) {
    if (done_)
      throw InputError(
          "MultiAgentEnv.step: no agent is acting (the episode ended, or reset() was not called)");
    for (const auto& item : actions) {
      const std::string key = py::str(item.first);
      if (std::find(agents().begin(), agents().end(), key) == agents().end())
        throw InputError("actions: no agent \"" + key + "\" (the agents: " + agent_list() + ")");
    }
    std::vector<Eigen::VectorXf> a;
    for (int k = 0; k < env_->num_agents(); ++k) {
      const std::string& name = agents()[k];
      if (!actions.contains(name))
        throw py::type_error("actions: expected one array per agent, missing \"" + name + "\"");
      a.push_back(
          vector_of(actions[py::str(name)], env_->action_size(k), "actions[\"" + name + "\"]"));
      if (!a.back().allFinite())
        throw InputError("actions[\"" + name + "\"]: expected finite numbers");
    }
    EnvStep st;
    {
      py::gil_scoped_release release;
      st = env_->step(a);
    }
    py::dict rewards, terminations, truncations;
    bool all_done = true;
    for (int k = 0; k < env_->num_agents(); ++k) {
      const py::str name(agents()[k]);
      rewards[name] = st.rewards[k];
      terminations[name] = static_cast<bool>(st.terminated[k]);
      truncations[name] = static_cast<bool>(st.truncated[k]);
      all_done = all_done && (st.terminated[k] || st.truncated[k]);
    }
    done_ = all_done;
    return py::make_tuple(observations(st.observations), rewards, terminations, truncations,
                          infos(&st.info));
  }
  py::array_t<float> state() const { return array_of(env_->state()); }

 private:
  std::string agent_list() const {
    std::string out;
    for (const std::string& n : agents()) out += (out.empty() ? "" : ", ") + n;
    return out;
  }
  int index(const std::string& agent) const {
    for (int k = 0; k < env_->num_agents(); ++k)
      if (agents()[k] == agent) return k;
    throw InputError("MultiAgentEnv: no agent \"" + agent + "\"");
  }
  py::dict observations(const std::vector<Eigen::VectorXf>& obs) const {
    py::dict d;
    for (int k = 0; k < env_->num_agents(); ++k) d[py::str(agents()[k])] = array_of(obs[k]);
    return d;
  }
  py::dict infos(const EnvInfo* info) const {
    py::dict d;
    for (const std::string& name : agents()) {
      py::dict i;
      if (info) {
        i["distance"] = info->distance;
        i["reached"] = info->reached;
        i["collided"] = info->collided;
        i["overloaded"] = info->overloaded;
        i["out_of_bounds"] = info->out_of_bounds;
        i["clearance"] = info->clearance.value;
        i["tensions"] = info->tensions;
      }
      d[py::str(name)] = i;
    }
    return d;
  }
  Scenario scenario_;
  std::unique_ptr<MultiAgentEnv> env_;
  bool done_ = true;
};

}  // namespace
}  // namespace ctap

PYBIND11_MODULE(_ctap, m) {
  using namespace ctap;
  m.doc() = "ctap: motion planning for cable-towed aerial platforms";
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);

  py::class_<Scenario>(m, "Scenario", "A planning problem: robot, obstacles, start and target")
      .def_static(
          "from_dict",
          [](const py::object& d) {
            return scenario_from_json(from_python(d, "scenario"), "scenario");
          },
          py::arg("d"), "A scenario from a dict in the file format of docs/scenario.md")
      .def_static(
          "from_json", [](const std::string& text) { return parse_scenario(text, "scenario"); },
          py::arg("text"))
      .def(
          "to_dict", [](const Scenario& s) { return to_python(to_json(s)); },
          "The scenario as understood, defaults filled in")
      .def_readwrite("name", &Scenario::name)
      .def_property_readonly(
          "start",
          [](const Scenario& s) { return std::vector<double>(s.start.data(), s.start.data() + 3); })
      .def_property_readonly("target",
                             [](const Scenario& s) {
                               return std::vector<double>(s.target.data(), s.target.data() + 3);
                             })
      .def_property_readonly("n_aerial", [](const Scenario& s) { return s.robot.n_aerial(); })
      .def_property_readonly("n_ground", [](const Scenario& s) { return s.robot.n_ground(); })
      .def_property_readonly("obstacle_count", [](const Scenario& s) { return s.obstacles.size(); })
      .def("__repr__", [](const Scenario& s) {
        return "<ctap.Scenario '" + s.name + "': " + std::to_string(s.robot.n_aerial()) +
               " UAVs, " + std::to_string(s.robot.n_ground()) + " winches, " +
               std::to_string(s.obstacles.size()) + " obstacles>";
      });

  py::class_<Trajectory>(m, "Trajectory",
                         "A trajectory: times, platform and UAV positions, winch lengths, tensions")
      .def_property_readonly(
          "t",
          [](py::object self) {
            const auto& tr = self.cast<const Trajectory&>();
            return view(tr.t.data(), tr.size(), 1, self);
          },
          "(N,) times [s] (a view, no copy)")
      .def_property_readonly(
          "platform",
          [](py::object self) {
            const auto& tr = self.cast<const Trajectory&>();
            return view(tr.platform.empty() ? nullptr : tr.platform.front().data(), tr.size(), 3,
                        self);
          },
          "(N, 3) platform positions [m] (a view, no copy)")
      .def_property_readonly(
          "aerial", [](const Trajectory& tr) { return stack(tr.aerial, tr.size()); },
          "(n_aerial, N, 3) UAV positions [m]")
      .def_property_readonly(
          "winch_lengths", [](const Trajectory& tr) { return stack(tr.winch_lengths, tr.size()); },
          "(n_ground, N) winch cable lengths [m]")
      .def_property_readonly(
          "tensions",
          [](const Trajectory& tr) {
            return stack(tr.tensions, tr.tensions.empty() ? 0 : tr.size());
          },
          "(n_cables, N) cable tensions [N], aerial cables first (empty when not recorded)")
      .def("__len__", &Trajectory::size);

  py::class_<Result>(m, "Result", "A run: planned, executed in the simulation and judged")
      .def_property_readonly("planner", [](const Result& r) { return r.r.planner; })
      .def_property_readonly("success", [](const Result& r) { return r.r.success; })
      .def_property_readonly("status",
                             [](const Result& r) { return std::string(to_string(r.r.status)); })
      .def_property_readonly("planning_time_s", [](const Result& r) { return r.r.planning_time_s; })
      .def_property_readonly("path_length_m", [](const Result& r) { return r.r.path_length_m; })
      .def_property_readonly("path_length_lower_bound_m",
                             [](const Result& r) { return r.r.path_length_lower_bound_m; })
      .def_property_readonly("final_error_m", [](const Result& r) { return r.r.final_error_m; })
      .def_property_readonly("min_clearance_m", [](const Result& r) { return r.r.min_clearance_m; })
      .def_property_readonly("iterations", [](const Result& r) { return r.r.iterations; })
      .def_property_readonly("initial_guess", [](const Result& r) { return r.r.initial_guess; })
      .def_property_readonly("note", [](const Result& r) { return r.r.note; })
      .def_property_readonly(
          "trajectory", [](const Result& r) -> const Trajectory& { return r.r.trajectory; },
          py::return_value_policy::reference_internal, "As executed in the simulation")
      .def_property_readonly(
          "plan", [](const Result& r) -> const Trajectory& { return r.r.plan; },
          py::return_value_policy::reference_internal, "As planned (offline planners)")
      .def(
          "to_dict",
          [](const Result& r, bool with_trajectory) {
            return to_python(to_json(r.r, r.scenario, with_trajectory));
          },
          py::arg("with_trajectory") = true, "The result in the format of `ctap plan --out`")
      .def("__repr__", [](const Result& r) {
        return "<ctap.Result " + r.r.planner + " on '" + r.scenario.name +
               "': " + to_string(r.r.status) + ">";
      });

  m.def("realworld", &realworld_scenario, "The paper's real-world case (the embedded default)");
  m.def("load_scenario", &load_scenario, py::arg("path"),
        "A scenario file (JSON), or a coltrans-planning problem (*.yaml)");
  m.def(
      "load_suite", [](const std::string& path) { return load_scenarios(path).scenarios; },
      py::arg("path"), "The scenarios of a suite file (or of one scenario file)");
  m.def(
      "paper_suite",
      [](int count, std::uint64_t seed) { return generate_paper_suite(count, seed).scenarios; },
      py::arg("count") = 100, py::arg("seed") = 1,
      "The seeded paper suite (docs/model.md section 7)");
  m.def(
      "clutter_suite",
      [](int count, int boxes, std::uint64_t seed) {
        return generate_clutter_suite(count, boxes, seed).scenarios;
      },
      py::arg("count") = 10, py::arg("boxes") = 16, py::arg("seed") = 1,
      "Cluttered scenes of `boxes` small boxes (ctap suite --clutter)");
  m.def("planner_names", &planner_names);
  m.def("default_policy_path", &default_policy_path);
  m.def("shipped_policy_paths", &shipped_policy_paths,
        "Every shipped policy, one per team; the learned planners take a scenario's team's");

  m.def(
      "solve",
      [](const py::object& scenario, const std::string& planner, std::uint64_t seed,
         double time_limit, const std::string& policy, const std::string& linear_solver,
         double ompl_time, const std::map<std::string, std::string>& ipopt,
         const std::string& marl_route, double certificate_screening) {
        auto out = std::make_unique<Result>();
        out->scenario = scenario_from(scenario);
        const PlanOptions o = plan_options(planner, seed, time_limit, policy, linear_solver,
                                           ompl_time, ipopt, marl_route, certificate_screening);
        py::gil_scoped_release release;
        out->r = solve(out->scenario, o);
        return out;
      },
      py::arg("scenario"), py::arg("planner") = "auto", py::arg("seed") = 1,
      py::arg("time_limit") = 0.0, py::arg("policy") = "", py::arg("linear_solver") = "ldl",
      py::arg("ompl_time") = sampling::SamplerOptions().time_limit,
      py::arg("ipopt") = std::map<std::string, std::string>{},
      py::arg("marl_route") = kDefaultMarlRoute,
      py::arg("certificate_screening") = optim::OptimizerOptions().certificate_screening,
      "Plan, execute in the simulation and judge (ctap plan). `scenario`: a Scenario, a dict or "
      "a file path. `marl_route`: the platform route marl's agents follow, \"ompl\" or "
      "\"none\" (ctap plan --marl-route). `certificate_screening`: [m] the optimizer solves "
      "certify only the swept bodies this near their obstacles along their guess (0: every body; "
      "ctap plan --certificate-screening).");

  m.def(
      "bench",
      [](const py::object& suite, const std::vector<std::string>& planners, int count,
         std::uint64_t seed, int jobs, double time_limit, double ompl_time, bool warmup,
         const py::object& progress) {
        BenchSpec spec;
        if (py::isinstance<py::str>(suite)) {
          spec.suite = suite.cast<std::string>();
        } else {
          Suite s;
          s.name = "python";
          for (const py::handle& h : suite) s.scenarios.push_back(scenario_from(h));
          spec.suite = s.name;
          spec.scenarios = std::move(s);
        }
        spec.planners = planners;
        spec.count = count;
        spec.seed = seed;
        spec.jobs = jobs;
        spec.time_limit_s = time_limit;
        spec.ompl_time_s = ompl_time;
        spec.warmup = warmup;
        std::function<void(int, int, const std::string&)> report;
        if (!progress.is_none())
          report = [progress](int done, int total, const std::string& line) {
            py::gil_scoped_acquire hold;
            progress(done, total, line);
          };
        nlohmann::json summary;
        {
          py::gil_scoped_release release;
          summary = run_bench(spec, report);
        }
        return to_python(summary);
      },
      py::arg("suite") = "paper", py::arg("planners") = std::vector<std::string>{"auto", "opt"},
      py::arg("count") = 100, py::arg("seed") = 1, py::arg("jobs") = 1,
      py::arg("time_limit") = kBenchTimeLimit,
      py::arg("ompl_time") = sampling::SamplerOptions().time_limit, py::arg("warmup") = true,
      py::arg("progress") = py::none(),
      "Run a suite (a name as in ctap bench --suite, or a list of scenarios) with several "
      "planners; the summary (docs/cli.md, Outputs) as a dict. `progress(done, total, line)` is "
      "called "
      "after each run. `warmup`: each thread first plans the first case once with every planner, "
      "untimed (ctap bench without --no-warmup).");

  py::class_<rl::Policy>(m, "Policy", "The learned agents' actors (the .ctp runtime, no libtorch)")
      .def_static(
          "load",
          [](const std::string& path) {
            return rl::load_policy(path.empty() ? default_policy_path() : path);
          },
          py::arg("path") = "", "A policy file (default: the shipped policy)")
      .def_readonly("agents", &rl::Policy::agents)
      .def_property_readonly("observation_size", &rl::Policy::observation_size)
      .def(
          "act",
          [](const rl::Policy& p, const py::object& agent, const py::object& obs) {
            int k = -1;
            if (py::isinstance<py::str>(agent)) {
              for (size_t i = 0; i < p.agents.size(); ++i)
                if (p.agents[i] == agent.cast<std::string>()) k = static_cast<int>(i);
            } else {
              k = agent.cast<int>();
            }
            if (k < 0 || k >= static_cast<int>(p.actors.size()))
              throw InputError("Policy.act: no agent " + py::str(agent).cast<std::string>());
            return array_of(p.actors[k].forward(vector_of(obs, p.observation_size(), "obs")));
          },
          py::arg("agent"), py::arg("obs"),
          "The agent's network output in [-1, 1] for its observation (float32, shape "
          "(observation_size,)): its action, or for a residual policy (guided) the correction "
          "that MultiAgentEnv(policy=this) adds to the agent's guide")
      .def_property_readonly(
          "guided", [](const rl::Policy& p) { return p.header.contains("guide"); },
          "Whether this is a residual policy: actions are its guide's plus the scaled network's");

  py::class_<PyEnv>(m, "MultiAgentEnv",
                    "The multi-agent environment, PettingZoo's parallel API over numpy: one agent "
                    "per UAV (aerial_i, its velocity), one for the winches (ground, their rates)")
      .def(py::init([](const py::object& scenario, const std::string& backend, double time_limit,
                       bool end_on_overload, const rl::Policy* policy) {
             return std::make_unique<PyEnv>(scenario_from(scenario), backend, time_limit,
                                            end_on_overload, policy);
           }),
           py::arg("scenario"), py::arg("backend") = "quasi_static", py::arg("time_limit") = 40.0,
           py::arg("end_on_overload") = true, py::arg("policy") = nullptr,
           "policy: observe in that policy's layout and, for a residual policy, take actions as "
           "corrections to its guide (default: the current layout, no guide)")
      .def_property_readonly("possible_agents", &PyEnv::agents)
      .def_property_readonly("agents", &PyEnv::live_agents,
                             "The agents still acting: all after reset(), none once the episode "
                             "has ended")
      .def_property_readonly("observation_size", &PyEnv::observation_size)
      .def("action_size", &PyEnv::action_size, py::arg("agent"))
      .def("reset", &PyEnv::reset, py::arg("seed") = 1, py::arg("scenario") = py::none(),
           "(observations, infos); a new scenario may be given")
      .def("step", &PyEnv::step, py::arg("actions"),
           "(observations, rewards, terminations, truncations, infos)")
      .def("state", &PyEnv::state, "The noise-free global observation");
}
