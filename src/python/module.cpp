// The Python module `ctap` (its compiled part, ctap._ctap): scenarios, solve, bench, the suite
// generators, the policy runtime and the multi-agent environment over numpy. Bad input raises
// ctap.InputError (a ValueError) with the command line's one-line message; arrays of the wrong
// shape raise TypeError naming the expected one; solves and bench runs release the GIL.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <memory>
#include <sstream>

#include "ctap/api/api.hpp"
#include "ctap/api/bench.hpp"
#include "ctap/model/coltrans.hpp"
#include "ctap/rl/env.hpp"
#include "ctap/rl/policy.hpp"
#include "ctap/rl/rollout.hpp"

namespace py = pybind11;

namespace ctap {
namespace {

// nlohmann JSON -> Python objects, through Python's json module (exact for numbers and strings)
py::object to_python(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

std::string type_name(const py::handle& o) {
  return py::str(py::type::handle_of(o).attr("__name__")).cast<std::string>();
}

// Python values -> JSON: dicts, lists, tuples, numbers, strings, None, numpy arrays and scalars
// (by tolist()), paths (os.PathLike, as strings); InputError naming the key `where` otherwise,
// and for numbers that are not finite (as the file formats reject them).
nlohmann::json json_of(const py::handle& o, const std::string& where) {
  if (o.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(o)) return o.cast<bool>();
  if (py::isinstance<py::int_>(o)) {
    try {
      return o.cast<long long>();
    } catch (const py::cast_error&) {
      throw InputError(where + ": expected a number, got an integer too large for one");
    }
  }
  if (py::isinstance<py::float_>(o)) {
    const double v = o.cast<double>();
    if (!std::isfinite(v))
      throw InputError(where + ": expected a finite number, got " +
                       py::repr(o).cast<std::string>());
    return v;
  }
  if (py::isinstance<py::str>(o)) return o.cast<std::string>();
  if (py::isinstance<py::dict>(o)) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [k, v] : o.cast<py::dict>()) {
      if (!py::isinstance<py::str>(k))
        throw InputError(where + ": expected string keys, got " + py::repr(k).cast<std::string>());
      const std::string key = k.cast<std::string>();
      j[key] = json_of(v, where + "." + key);
    }
    return j;
  }
  if (py::isinstance<py::list>(o) || py::isinstance<py::tuple>(o)) {
    nlohmann::json j = nlohmann::json::array();
    size_t k = 0;
    for (const py::handle& v : o) j.push_back(json_of(v, where + "[" + std::to_string(k++) + "]"));
    return j;
  }
  if (py::hasattr(o, "__fspath__"))
    return py::module_::import("os").attr("fspath")(o).cast<std::string>();
  if (py::hasattr(o, "tolist") && py::hasattr(o, "dtype"))  // numpy arrays and scalars
    return json_of(o.attr("tolist")(), where);
  throw InputError(where + ": expected a number, string, list or dict, got " + type_name(o));
}

// A file name from a str or an os.PathLike.
std::string path_of(const py::handle& o, const std::string& what) {
  if (py::isinstance<py::str>(o)) return o.cast<std::string>();
  if (py::hasattr(o, "__fspath__"))
    return py::module_::import("os").attr("fspath")(o).cast<std::string>();
  throw InputError(what + ": expected a file name (str or a path), got " + type_name(o));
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

// A Scenario from a Scenario, a dict, JSON text, or a file (a str or a path).
Scenario scenario_from(const py::handle& o) {
  if (py::isinstance<Scenario>(o)) return o.cast<Scenario>();
  if (py::isinstance<py::str>(o)) {
    const std::string text = o.cast<std::string>();
    const size_t first = text.find_first_not_of(" \t\r\n");
    if (first != std::string::npos && text[first] == '{')  // JSON text, not a file name
      return scenario_from_json(parse_json_text(text, "scenario"), "scenario");
    return load_scenario(text);
  }
  if (py::hasattr(o, "__fspath__")) return load_scenario(path_of(o, "scenario"));
  return scenario_from_json(json_of(o, "scenario"), "scenario");
}

// The option of a Python keyword, or nullptr.
const Option* option_by_key(const std::vector<Option>& table, const std::string& key) {
  for (const Option& o : table)
    if (key == o.key) return &o;
  return nullptr;
}

// Sets an option from a Python value of its type (numpy scalars too); InputError naming the key.
void set_from_python(const Option& o, const py::handle& v) {
  const std::string key = o.key;
  auto bad = [&](const std::string& expected) {
    return InputError(key + ": expected " + expected + ", got " + py::repr(v).cast<std::string>());
  };
  const bool is_bool = py::isinstance<py::bool_>(v) || type_name(v) == "bool_";
  if (std::holds_alternative<double*>(o.value)) {
    if (is_bool || py::isinstance<py::str>(v) || !PyNumber_Check(v.ptr())) throw bad("a number");
    *std::get<double*>(o.value) = py::float_(py::reinterpret_borrow<py::object>(v));
  } else if (std::holds_alternative<int*>(o.value) ||
             std::holds_alternative<std::uint64_t*>(o.value)) {
    if (is_bool || !PyIndex_Check(v.ptr())) throw bad("an integer");
    const py::object i = py::int_(py::reinterpret_borrow<py::object>(v));
    const std::string text = py::str(i).cast<std::string>();
    set_option(o, text);  // its range checked there
  } else if (auto* b = std::get_if<bool*>(&o.value)) {
    if (!is_bool) throw bad("True or False");
    **b = PyObject_IsTrue(v.ptr()) == 1;
  } else if (std::holds_alternative<std::string*>(o.value)) {
    if (!py::isinstance<py::str>(v) && !py::hasattr(v, "__fspath__")) throw bad("a string");
    set_option(o, path_of(v, key));
  } else if (std::holds_alternative<std::vector<double>*>(o.value)) {
    if (!py::isinstance<py::list>(v) && !py::isinstance<py::tuple>(v))
      throw bad("a list of numbers, e.g. [1.05, 0.95]");
    std::vector<double> values;
    for (const py::handle x : v) {
      if (py::isinstance<py::bool_>(x) || py::isinstance<py::str>(x) || !PyNumber_Check(x.ptr()))
        throw bad("a list of numbers, e.g. [1.05, 0.95]");
      values.push_back(py::float_(py::reinterpret_borrow<py::object>(x)).cast<double>());
    }
    *std::get<std::vector<double>*>(o.value) = std::move(values);  // (ranges: validate)
  } else if (auto* ipopt = std::get_if<IpoptSettings*>(&o.value)) {
    if (!py::isinstance<py::dict>(v))
      throw bad("a dict of Ipopt options, e.g. {\"mu_init\": 0.01}");
    (*ipopt)->clear();
    for (const auto& [name, value] : v.cast<py::dict>())
      (*ipopt)->emplace_back(py::str(name).cast<std::string>(), py::str(value).cast<std::string>());
  }
}

// The error as Python names it: the option's keyword for the field (run_bench: options.FIELD).
InputError keyed(const OptionError& e) {
  std::string field = e.field();
  if (field.rfind("options.", 0) == 0) field = field.substr(8);
  PlanOptions defaults;
  for (const Option& t : options_of(defaults))
    if (field == t.field) field = t.key;
  return InputError(field + ": " + e.message());
}

// PlanOptions from `base` and Python keywords (the option table's keys), validated; InputError
// naming the keyword for a bad value or an unknown one (with the known ones).
PlanOptions options_from(const py::kwargs& kwargs, PlanOptions base, const std::string& fn) {
  const std::vector<Option> table = options_of(base);
  try {
    for (const auto& [k, v] : kwargs) {
      const std::string key = py::str(k).cast<std::string>();
      const Option* o = option_by_key(table, key);
      if (!o) {
        std::string keys;
        for (const Option& t : table) keys += (keys.empty() ? "" : ", ") + std::string(t.key);
        throw InputError(fn + ": no option '" + key + "' (the options: " + keys + ")");
      }
      set_from_python(*o, v);
    }
    base.validate();
  } catch (const OptionError& e) {
    throw keyed(e);
  }
  return base;
}

// A Python value of an option (what ctap.options() lists as its default).
py::object python_value(const Option& o) {
  struct Value {
    py::object operator()(double* v) const { return py::float_(*v); }
    py::object operator()(int* v) const { return py::int_(*v); }
    py::object operator()(bool* v) const { return py::bool_(*v); }
    py::object operator()(std::string* v) const { return py::str(*v); }
    py::object operator()(std::uint64_t* v) const { return py::int_(*v); }
    py::object operator()(IpoptSettings* v) const {
      py::dict d;
      for (const auto& [k, val] : *v) d[py::str(k)] = val;
      return d;
    }
    py::object operator()(std::vector<double>* v) const {
      py::list l;
      for (double x : *v) l.append(x);
      return l;
    }
  };
  return std::visit(Value{}, o.value);
}

// Runs f() on a worker thread while this one, holding the GIL between waits, watches for
// Ctrl-C: on KeyboardInterrupt every deadline is made to pass (request_stop), the work ends as
// at a time limit, and the interrupt is raised here.
template <class F>
auto interruptible(F f) -> decltype(f()) {
  auto task = std::async(std::launch::async, [f = std::move(f)] {
    try {
      return f();
    } catch (const OptionError& e) {
      throw keyed(e);
    }
  });
  for (;;) {
    {
      py::gil_scoped_release release;
      if (task.wait_for(std::chrono::milliseconds(50)) == std::future_status::ready) break;
    }
    if (PyErr_CheckSignals() != 0) {
      request_stop(true);
      {
        py::gil_scoped_release release;
        task.wait();
      }
      request_stop(false);
      throw py::error_already_set();
    }
  }
  return task.get();
}

std::vector<std::string> guess_names(const std::vector<Guess>& guesses) {
  std::vector<std::string> out;
  for (Guess g : guesses) out.emplace_back(to_string(g));
  return out;
}

// A planning result that owns its scenario, for to_dict().
struct Result {
  PlanResult r;
  Scenario scenario;
};

// A plan not yet executed (ctap.plan), with what ctap.judge needs to execute it.
struct Plan {
  PlanOutcome o;
  PlanOptions options;  // as planned (planner, seed, the simulation's options)
};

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
  m.attr("__version__") = CTAP_VERSION;
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);

  py::class_<Scenario>(m, "Scenario", "A planning problem: robot, obstacles, start and target")
      .def_static(
          "from_dict",
          [](const py::object& d) {
            return scenario_from_json(json_of(d, "scenario"), "scenario");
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
      .def_property_readonly(
          "min_clearance_m",
          [](const Result& r) -> py::object {
            if (r.r.min_clearance_m >= kNoClearance) return py::none();
            return py::float_(r.r.min_clearance_m);
          },
          "[m] The least clearance over the run (None: no obstacles)")
      .def_property_readonly("iterations", [](const Result& r) { return r.r.iterations; })
      .def_property_readonly(
          "coarse_iterations", [](const Result& r) { return r.r.coarse_iterations; },
          "Of the iterations, those of a coarse solve that seeded the full one (-1: none)")
      .def_property_readonly(
          "solver_time_s", [](const Result& r) { return r.r.solver_time_s; },
          "[s] Of the planning time, inside the NLP solver (< 0: none)")
      .def_property_readonly("seed", [](const Result& r) { return r.r.seed; })
      .def_property_readonly(
          "cables",
          [](const Result& r) {
            return to_python(
                to_json(r.r, r.scenario, false).value("cables", nlohmann::json::array()));
          },
          "What each cable carried, as the judge saw it: name, rating_n, max_n (the highest mean "
          "over a control period, what is judged), peak_n, mean_n, slack_fraction, rms_vs_plan_n")
      .def_property_readonly(
          "overload",
          [](const Result& r) -> py::object {
            if (!r.r.overload) return py::none();
            return to_python(to_json(r.r, r.scenario, false).at("overload"));
          },
          "The first overload (cable, name, time_s, tension_n, limit_n), or None")
      .def_property_readonly(
          "replanning",
          [](const Result& r) -> py::object {
            if (!r.r.replanning) return py::none();
            return to_python(to_json(r.r, r.scenario, false).at("replanning"));
          },
          "replan's re-solves against the clock (timing, latency_s, resolves, kept_previous, "
          "late, stale_time_s, compute_s: median, p95, max, switch_times_s, each_compute_s), or "
          "None")
      .def_property_readonly("initial_guess", [](const Result& r) { return r.r.initial_guess; })
      .def_property_readonly(
          "guess", [](const Result& r) { return std::string(to_string(r.r.guess)); },
          "How the plan's initial guess was made: none, straight line, route, ompl, marl rollout")
      .def_property_readonly(
          "fell_back_from", [](const Result& r) { return guess_names(r.r.fell_back_from); },
          "The guesses tried first, in order, that gave no guess or no plan")
      .def_property_readonly(
          "unrefined", [](const Result& r) { return r.r.unrefined; },
          "hybrid: the optimizer failed and the agents' rollout is the plan")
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

  py::class_<Plan>(m, "Plan", "A plan, not executed (ctap.plan); ctap.judge executes it")
      .def_property_readonly("planner", [](const Plan& p) { return p.options.planner; })
      .def_property_readonly(
          "ok", [](const Plan& p) { return p.o.ok; }, "A plan exists")
      .def_property_readonly(
          "status",
          [](const Plan& p) { return std::string(p.o.ok ? "planned" : to_string(p.o.failure)); },
          "\"planned\", or why there is no plan (a status of Result)")
      .def_property_readonly("planning_time_s", [](const Plan& p) { return p.o.planning_time_s; })
      .def_property_readonly("iterations", [](const Plan& p) { return p.o.iterations; })
      .def_property_readonly(
          "coarse_iterations", [](const Plan& p) { return p.o.coarse_iterations; },
          "Of the iterations, those of a coarse solve that seeded the full one (-1: none)")
      .def_property_readonly("solver_time_s", [](const Plan& p) { return p.o.solver_time_s; })
      .def_property_readonly("initial_guess", [](const Plan& p) { return p.o.initial_guess; })
      .def_property_readonly("guess",
                             [](const Plan& p) { return std::string(to_string(p.o.guess)); })
      .def_property_readonly("fell_back_from",
                             [](const Plan& p) { return guess_names(p.o.fell_back_from); })
      .def_property_readonly("unrefined", [](const Plan& p) { return p.o.unrefined; })
      .def_property_readonly("note", [](const Plan& p) { return p.o.note; })
      .def_property_readonly(
          "trajectory", [](const Plan& p) -> const Trajectory& { return p.o.plan; },
          py::return_value_policy::reference_internal, "The planned trajectory")
      .def("__repr__", [](const Plan& p) {
        return "<ctap.Plan " + p.options.planner + ": " +
               (p.o.ok ? std::string("planned") : std::string(to_string(p.o.failure))) + ">";
      });

  m.def("realworld", &realworld_scenario, "The paper's real-world case (the embedded default)");
  m.def(
      "load_scenario", [](const py::object& path) { return load_scenario(path_of(path, "path")); },
      py::arg("path"), "A scenario file (JSON), or a coltrans-planning problem (*.yaml)");
  m.def(
      "load_suite",
      [](const py::object& path) { return load_scenarios(path_of(path, "path")).scenarios; },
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
        "Every shipped policy (data/policy*/policy.ctp), one per team");
  m.def("user_policy_dir", &user_policy_dir,
        "Where `ctap train` installs its policies ($CTAP_POLICY_DIR, else "
        "$XDG_DATA_HOME/ctap/policies, else ~/.local/share/ctap/policies)");
  m.def("policy_paths", &policy_paths,
        "The policies the learned planners choose from (the user's first, then the shipped "
        "ones); each scenario takes the one that fits its team best");

  m.def(
      "options",
      [] {
        PlanOptions defaults;
        py::list out;
        for (const Option& o : options_of(defaults)) {
          py::dict d;
          d["key"] = o.key;
          d["flag"] = o.flag;
          d["field"] = o.field;
          d["default"] = python_value(o);
          d["help"] = o.help;
          d["choices"] = o.choices;
          out.append(d);
        }
        return out;
      },
      "Every option solve, plan, judge and bench take as keywords: its key, the command line's "
      "flag, the C++ field (PlanOptions), its default, what it does and the values it may take");

  m.def(
      "solve",
      [](const py::object& scenario, const std::string& planner, const py::kwargs& kwargs) {
        auto out = std::make_unique<Result>();
        out->scenario = scenario_from(scenario);
        PlanOptions o = options_from(kwargs, PlanOptions{}, "solve");
        o.planner = planner;
        o.validate();
        out->r = interruptible([&] { return solve(out->scenario, o); });
        return out;
      },
      py::arg("scenario"), py::arg("planner") = "auto",
      "Plan, execute in the simulation and judge (ctap plan). `scenario`: a Scenario, a dict, "
      "JSON text or a file; every other keyword is an option (ctap.options()). Ctrl-C stops it.");

  m.def(
      "plan",
      [](const py::object& scenario, const std::string& planner, const py::kwargs& kwargs) {
        const Scenario s = scenario_from(scenario);
        auto out = std::make_unique<Plan>();
        out->options = options_from(kwargs, PlanOptions{}, "plan");
        out->options.planner = planner;
        out->options.validate();
        out->o = interruptible([&] { return plan(s, out->options); });
        return out;
      },
      py::arg("scenario"), py::arg("planner") = "auto",
      "Plan without executing anything; ctap.judge(scenario, plan) executes and judges it. "
      "marl and replan give what they would do open loop (their agents rolled out in the "
      "quasi-static model; the first solve).");

  m.def(
      "judge",
      [](const py::object& scenario, const Plan& p) {
        auto out = std::make_unique<Result>();
        out->scenario = scenario_from(scenario);
        out->r = interruptible([&] { return judge(out->scenario, p.o, p.options); });
        return out;
      },
      py::arg("scenario"), py::arg("plan"),
      "Execute a plan (ctap.plan) in the simulation and judge it");

  m.def(
      "bench",
      [](const py::object& suite, const std::vector<std::string>& planners, int count, int jobs,
         bool warmup, const py::object& progress, const py::kwargs& kwargs) {
        BenchSpec spec;
        if (py::isinstance<py::str>(suite)) {
          spec.suite = suite.cast<std::string>();
        } else if (py::hasattr(suite, "__fspath__")) {
          spec.suite = path_of(suite, "suite");
        } else {
          Suite s;
          s.name = "python";
          for (const py::handle& h : suite) s.scenarios.push_back(scenario_from(h));
          spec.suite = s.name;
          spec.scenarios = std::move(s);
        }
        spec.planners = planners;
        spec.count = count;
        spec.jobs = jobs;
        spec.warmup = warmup;
        spec.options = options_from(kwargs, bench_options(), "bench");
        validate(spec);
        std::function<void(int, int, const std::string&)> report;
        if (!progress.is_none())
          report = [progress](int done, int total, const std::string& line) {
            py::gil_scoped_acquire hold;
            progress(done, total, line);
          };
        const nlohmann::json summary = interruptible([&] { return run_bench(spec, report); });
        return to_python(summary);
      },
      py::arg("suite") = "paper", py::arg("planners") = std::vector<std::string>{"auto", "opt"},
      py::arg("count") = 100, py::arg("jobs") = 1, py::arg("warmup") = true,
      py::arg("progress") = py::none(),
      "Run a suite (a name as in ctap bench --suite, a suite file, or a list of scenarios) with "
      "several planners; the summary as a dict (that of `ctap bench`, summary.json). "
      "`progress(done, total, line)` is called after each run. `warmup`: each thread first plans "
      "the first case once with every planner, untimed. Every other keyword is an option "
      "(ctap.options(); time_limit defaults to 60 s here). Ctrl-C stops it.");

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
