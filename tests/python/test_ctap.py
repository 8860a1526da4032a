"""The Python module end to end (run by scripts/test.sh through ctest: PYTHONPATH=build/python,
CTAP_EXE=build/ctap)."""

import json
import os
import subprocess
import threading

import numpy as np
import pytest

import ctap

CTAP_EXE = os.environ.get("CTAP_EXE", "build/ctap")
SOURCE = os.path.join(os.path.dirname(__file__), "..", "..")


def test_realworld_plans_and_gives_numpy_trajectories():
    r = ctap.solve(ctap.realworld())
    assert r.success and r.status == "reached"
    p = r.trajectory.platform
    assert p.ndim == 2 and p.shape[1] == 3 and p.shape[0] == len(r.trajectory) > 10
    assert p.dtype == np.float64 and not p.flags.writeable
    assert r.trajectory.t.shape == (p.shape[0],)
    assert r.trajectory.aerial.shape == (2, p.shape[0], 3)
    assert r.trajectory.winch_lengths.shape == (2, p.shape[0])
    assert r.trajectory.tensions.shape == (4, p.shape[0])
    # the UAVs are on their 1 m cables
    d = np.linalg.norm(r.trajectory.aerial[0] - p, axis=1)
    assert np.all(np.abs(d - 1.0) < 0.05)
    assert np.linalg.norm(p[-1] - np.array(ctap.realworld().target)) <= 0.05


def test_the_view_keeps_its_result_alive():
    platform = ctap.solve(ctap.realworld(), planner="opt").trajectory.platform
    copy = platform.copy()
    for _ in range(3):  # other results allocated and freed meanwhile
        ctap.solve(ctap.realworld(), planner="ompl")
    assert np.array_equal(platform, copy)


def test_same_plans_as_the_command_line(tmp_path):
    suite = ctap.paper_suite(10, 1)
    for s in suite:
        case = tmp_path / f"{s.name}.json"
        case.write_text(json.dumps(s.to_dict()))
        out = tmp_path / f"{s.name}-out.json"
        subprocess.run([CTAP_EXE, "plan", str(case), "--planner", "opt", "--out", str(out)],
                       check=True, capture_output=True)
        cli = json.loads(out.read_text())
        py = ctap.solve(s, planner="opt")
        assert py.status == cli["status"], s.name
        assert np.array_equal(py.trajectory.platform, np.array(cli["trajectory"]["platform"])), s.name


def test_marl_follows_its_platform_route_unless_told_not_to():
    routed = ctap.solve(ctap.realworld(), planner="marl")
    direct = ctap.solve(ctap.realworld(), planner="marl", marl_route="none")
    assert routed.success and direct.success
    # the route (the sampling planner's, the box being in the way) is planning time too
    assert routed.planning_time_s > direct.planning_time_s
    assert not np.array_equal(routed.trajectory.platform[-1], direct.trajectory.platform[-1])
    with pytest.raises(ValueError, match="^marl_route: expected one of ompl, none"):
        ctap.solve(ctap.realworld(), planner="marl", marl_route="rrt")


def test_optimizer_solves_certify_bodies_near_their_guess_unless_told_otherwise():
    s = ctap.paper_suite(1, seed=1)[0]
    for planner in ("opt", "hybrid"):
        screened = ctap.solve(s, planner=planner)
        whole = ctap.solve(s, planner=planner, certificate_screening=0.0)
        assert screened.success and whole.success, planner
        assert "certified" in screened.initial_guess, planner
        assert "certified" not in whole.initial_guess, planner
    with pytest.raises(ValueError, match="^certificate_screening: expected a distance"):
        ctap.solve(s, planner="hybrid", certificate_screening=-1.0)


def test_bad_input_raises_value_error_with_the_command_line_message(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"start": [0, 0, 0.5], "target": [9, 0, 0.8]}')
    with pytest.raises(ValueError) as e:
        ctap.load_scenario(str(bad))
    cli = subprocess.run([CTAP_EXE, "check", str(bad)], capture_output=True, text=True)
    assert cli.returncode == 2
    assert cli.stderr.strip() == "ctap: " + str(e.value)
    assert isinstance(e.value, ctap.InputError)
    with pytest.raises(ValueError, match="target: expected a point inside the workspace"):
        ctap.Scenario.from_dict({"start": [0, 0, 0.5], "target": [9, 0, 0.8]})
    with pytest.raises(ValueError, match="^planner: expected one of"):
        ctap.solve(ctap.realworld(), planner="nope")
    with pytest.raises(ValueError, match="robot.platform_mass: expected a positive number"):
        ctap.Scenario.from_dict({"robot": {"platform_mass": -1}, "start": [0, 0, 0.5],
                                 "target": [0.5, 0.5, 0.8]})


def test_replan_reports_its_resolves_against_the_clock():
    d = ctap.realworld().to_dict()
    d["obstacles"][0]["path"] = [{"t": 2.0, "offset": [0.0, 0.06, 0.0]}]
    r = ctap.solve(d, planner="replan", replan_timing="fixed", cycle_budget=0.2)
    assert r.success, r.status
    assert r.replanning["timing"] == "fixed"
    assert r.replanning["latency_s"] == pytest.approx(0.2)
    assert r.replanning["resolves"] == len(r.replanning["each_compute_s"]) > 0
    with pytest.raises(ValueError, match="^replan_timing: expected one of fixed, wall, paused"):
        ctap.solve(d, planner="replan", replan_timing="live")
    d["obstacles"][0]["path"].append({"t": 1.0, "offset": [0, 0, 0]})
    with pytest.raises(ValueError, match=r"obstacles\[0\]\.path\[1\]\.t: expected a time after"):
        ctap.Scenario.from_dict(d)


def test_scenarios_round_trip_through_dicts():
    s = ctap.realworld()
    d = s.to_dict()
    assert ctap.Scenario.from_dict(d).to_dict() == d
    assert ctap.solve(d, planner="ompl").success


def test_policy_acts_and_checks_shapes():
    p = ctap.Policy.load()
    assert p.agents[0] == "aerial_0" and p.observation_size > 0
    a = p.act("aerial_0", np.zeros(p.observation_size, dtype=np.float32))
    assert a.shape == (3,) and a.dtype == np.float32 and np.all(np.abs(a) <= 1)
    with pytest.raises(TypeError, match=r"obs: expected shape \(%d,\), got \(3, 2\)" % p.observation_size):
        p.act(0, np.zeros((3, 2)))
    with pytest.raises(TypeError, match="expected shape"):
        p.act(0, [1.0, 2.0])


def test_environment_follows_the_parallel_api():
    policy = ctap.Policy.load()
    env = ctap.MultiAgentEnv(ctap.realworld(), policy=policy)  # observing as the policy does
    assert env.observation_size == policy.observation_size
    obs, infos = env.reset(seed=3)
    assert set(obs) == set(env.agents) == {"aerial_0", "aerial_1", "ground"}
    assert all(o.shape == (env.observation_size,) for o in obs.values())
    total = {a: 0.0 for a in env.agents}
    for _ in range(20):
        actions = {a: policy.act(a, obs[a]) for a in env.agents}
        obs, rewards, terminations, truncations, infos = env.step(actions)
        for a in env.agents:
            total[a] += rewards[a]
        if any(terminations.values()) or any(truncations.values()):
            break
    assert "distance" in infos["aerial_0"]
    with pytest.raises(TypeError, match=r'actions\["ground"\]: expected shape \(2,\)'):
        env.reset()
        env.step({"aerial_0": np.zeros(3), "aerial_1": np.zeros(3), "ground": np.zeros(5)})
    with pytest.raises(TypeError, match='missing "ground"'):
        env.step({"aerial_0": np.zeros(3), "aerial_1": np.zeros(3)})


def test_the_shipped_residual_policy_reaches_the_realworld_target_in_the_environment():
    policy = ctap.Policy.load()
    assert policy.guided  # act() gives corrections; the environment adds each agent's guide
    env = ctap.MultiAgentEnv(ctap.realworld(), time_limit=45.0, policy=policy)
    obs, infos = env.reset(seed=1)
    for _ in range(450):
        obs, rewards, terminations, truncations, infos = env.step(
            {a: policy.act(a, obs[a]) for a in env.agents})
        if any(terminations.values()) or any(truncations.values()):
            break
    assert infos["aerial_0"]["reached"] and not infos["aerial_0"]["collided"]


def test_bench_runs_a_list_of_scenarios_and_reports_progress():
    seen = []
    summary = ctap.bench(ctap.paper_suite(3, 1), planners=["opt", "ompl"],
                         progress=lambda done, total, line: seen.append((done, total)))
    assert summary["planners"]["opt"]["runs"] == 3
    assert summary["planners"]["ompl"]["runs"] == 3
    assert seen[-1] == (6, 6)


def test_solves_release_the_gil():
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(1)
            stop.wait(0.001)

    t = threading.Thread(target=count)
    t.start()
    before = len(ticks)
    ctap.solve(ctap.realworld(), planner="opt")
    during = len(ticks) - before
    stop.set()
    t.join()
    assert during > 5  # the other thread ran while the solve did


def test_coltrans_files_and_generators():
    path = os.path.join(SOURCE, "..", "shared", "peers", "coltrans", "window_2robots.yaml")
    if not os.path.exists(path):
        pytest.skip("../shared is not beside the source tree")
    s = ctap.load_scenario(path)
    assert s.n_aerial == 2 and s.n_ground == 0 and s.obstacle_count == 2
    assert len(ctap.clutter_suite(2, 8, 1)) == 2
    assert "hybrid" in ctap.planner_names()


def test_a_forest_route_seed_is_solved_on_coarse_knots_first():
    s = ctap.load_scenario(os.path.join(SOURCE, "benchmarks", "coltrans", "forest_2robots.yaml"))
    p = ctap.plan(s, planner="opt-route")
    assert p.ok and p.guess == "route"
    assert 0 < p.coarse_iterations < p.iterations
    r = ctap.judge(s, p)
    assert r.success and r.coarse_iterations == p.coarse_iterations


def test_pettingzoo_loop_ends_when_the_agents_are_done():
    env = ctap.MultiAgentEnv(ctap.realworld(), time_limit=1.0)
    assert env.agents == []  # before reset
    obs, infos = env.reset(seed=2)
    assert env.agents == env.possible_agents == ["aerial_0", "aerial_1", "ground"]
    steps = 0
    while env.agents:  # PettingZoo's standard parallel loop
        actions = {a: env.action_space(a).sample() for a in env.agents}
        obs, rewards, terminations, truncations, infos = env.step(actions)
        steps += 1
        assert steps <= 11
    assert any(truncations.values()) or any(terminations.values())
    with pytest.raises(ValueError, match="no agent is acting"):
        env.step({a: np.zeros(env.action_size(a)) for a in env.possible_agents})


def test_environment_spaces_and_bad_actions():
    env = ctap.MultiAgentEnv(ctap.realworld())
    env.reset(seed=1)
    space = env.action_space("aerial_0")
    assert space.shape == (3,) and float(space.low.min()) == -1.0 and float(space.high.max()) == 1.0
    assert env.action_space("ground").shape == (2,)
    assert env.observation_space("ground").shape == (env.observation_size,)
    with pytest.raises(ValueError, match='no agent "aerial_7"'):
        env.action_space("aerial_7")
    zeros = {a: np.zeros(env.action_size(a)) for a in env.possible_agents}
    with pytest.raises(ValueError, match=r'actions\["aerial_1"\]: expected finite numbers'):
        env.step({**zeros, "aerial_1": np.array([0.0, np.nan, 0.0])})
    with pytest.raises(ValueError, match='no agent "aerial_9"'):
        env.step({**zeros, "aerial_9": np.zeros(3)})
    env.step(zeros)  # still acting after the refused steps
    for bad in (0.0, -1.0, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="time_limit: expected simulated seconds > 0"):
            ctap.MultiAgentEnv(ctap.realworld(), time_limit=bad)


def test_python_refuses_what_the_command_line_refuses():
    for count in (-1, 0, 10**9):
        with pytest.raises(ValueError, match="paper suite: count: expected 1 to 100000"):
            ctap.paper_suite(count)
    cases = ctap.paper_suite(2)
    with pytest.raises(ValueError, match="count: expected 1 to"):
        ctap.bench("paper", count=0)
    for jobs in (0, -3):
        with pytest.raises(ValueError, match="jobs: expected 1 to 256"):
            ctap.bench(cases, jobs=jobs)
    with pytest.raises(ValueError, match="planners: expected at least one planner"):
        ctap.bench(cases, planners=[])
    with pytest.raises(ValueError, match="planners: 'opt' named twice"):
        ctap.bench(cases, planners=["opt", "opt"])
    for t in (0.0, -5.0):
        with pytest.raises(ValueError, match="ompl_time: expected seconds > 0"):
            ctap.solve(cases[0], planner="ompl", ompl_time=t)
        with pytest.raises(ValueError, match="ompl_time: expected seconds > 0"):
            ctap.bench(cases, planners=["ompl"], ompl_time=t)


# --- options: one table for the library, the command line and Python ---------------------------

def _default_text(value):
    """A default as the command line's help prints it."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return "inf" if value == float("inf") else f"{value:g}"
    return str(value)


def test_every_option_is_a_flag_of_each_command_with_the_same_default():
    options = ctap.options()
    assert len({o["key"] for o in options}) == len(options) > 15
    for command in ["plan", "bench", "compare"]:
        out = subprocess.run([CTAP_EXE, command, "--help"], capture_output=True, text=True,
                             check=True).stdout
        # each flag's entry: its line and the lines wrapped under it
        entries = {}
        for line in out.splitlines():
            if line.startswith("  -"):
                flag = line.split()[0].split(",")[-1]
                entries[flag] = line
            elif line.startswith("   ") and entries:
                entries[flag] += " " + line.strip()
        for o in options:
            assert o["flag"] in entries, (command, o["flag"])
            if isinstance(o["default"], (dict, bool)) or o["default"] in ("", []):
                continue
            default = o["default"]
            if command == "bench" and o["key"] == "time_limit":
                default = 60.0  # bench's own default, as in ctap.bench
            entry = " ".join(entries[o["flag"]].split())
            assert entry.endswith(f"(default {_default_text(default)})"), (command, entry)


def test_options_are_checked_and_reach_the_run():
    s = ctap.realworld()
    r = ctap.solve(s, planner="opt", seed=np.uint64(3), certificate_screening=np.float64(0.3),
                   max_iterations=300, ipopt={"mu_init": 0.1})
    assert r.success and r.seed == 3
    assert r.to_dict(with_trajectory=False)["seed"] == 3
    with pytest.raises(ValueError, match="^solve: no option 'nope' \\(the options: seed, "):
        ctap.solve(s, nope=1)
    with pytest.raises(ValueError, match="^time_limit: expected seconds >= 0"):
        ctap.solve(s, time_limit=float("nan"))
    with pytest.raises(ValueError, match="^seed: expected an integer in"):
        ctap.solve(s, seed=-1)
    with pytest.raises(ValueError, match="^max_iterations: expected an integer"):
        ctap.solve(s, max_iterations=2.5)
    with pytest.raises(ValueError, match="^exact_hessian: expected True or False"):
        ctap.solve(s, exact_hessian=1)
    with pytest.raises(ValueError, match="^failed_actuator: expected -1 \\(none\\) or an actuator"):
        ctap.solve(s, planner="opt", failed_actuator=9)
    with pytest.raises(ValueError, match="^replan_period: expected seconds in"):
        ctap.bench([s], planners=["opt"], replan_period=-1)
    # the robot off its model: a list of one factor per UAV
    off = ctap.solve(s, planner="opt", payload_mass_scale=1.05, aerial_length_scale=[1.0, 1.0])
    assert off.to_dict(with_trajectory=False)["cables"][0]["mean_n"] > \
        r.to_dict(with_trajectory=False)["cables"][0]["mean_n"]
    with pytest.raises(ValueError, match="^aerial_length_scale: expected a list of numbers"):
        ctap.solve(s, planner="opt", aerial_length_scale=1.05)
    with pytest.raises(ValueError, match="^aerial_length_scale: expected one factor per UAV"):
        ctap.solve(s, planner="opt", aerial_length_scale=[1.05])


def test_scenarios_come_as_numpy_dicts_paths_or_json_text(tmp_path):
    d = ctap.realworld().to_dict()
    d["start"] = np.array(d["start"])
    d["target"] = [np.float64(v) for v in d["target"]]
    assert ctap.solve(d, planner="opt").success
    path = tmp_path / "case.json"
    path.write_text(json.dumps(ctap.realworld().to_dict()))
    assert ctap.load_scenario(path).name == ctap.realworld().name
    assert ctap.solve(path, planner="opt").success
    assert ctap.solve(path.read_text(), planner="opt").success
    assert len(ctap.load_suite(path)) == 1
    d["target"][0] = float("nan")
    with pytest.raises(ValueError, match="^scenario.target\\[0\\]: expected a finite number"):
        ctap.Scenario.from_dict(d)
    with pytest.raises(ValueError, match="scenario.robot: expected a number, string, list or dict"):
        ctap.Scenario.from_dict({"robot": object()})


def test_plan_apart_from_judge():
    s = ctap.realworld()
    p = ctap.plan(s, planner="opt")
    assert p.ok and p.status == "planned" and p.planner == "opt"
    assert p.guess == "straight line" and p.fell_back_from == [] and not p.unrefined
    fallback = ctap.plan(s, planner="opt-ompl", ompl_time=1e-6)
    assert fallback.guess == "straight line" and fallback.fell_back_from == ["ompl"]
    assert p.iterations > 0 and p.planning_time_s > 0 and len(p.trajectory) > 1
    assert p.coarse_iterations == -1  # from the straight line: no coarse solve first
    r = ctap.judge(s, p)
    assert r.success and r.planner == "opt" and r.coarse_iterations == -1
    assert r.solver_time_s > 0 and r.overload is None
    names = [c["name"] for c in r.cables]
    assert names == ["aerial0", "aerial1", "ground0", "ground1"]
    assert all(c["max_n"] <= 1.1 * c["rating_n"] for c in r.cables)
    assert r.path_length_m == pytest.approx(ctap.solve(s, planner="opt").path_length_m)
    empty = s.to_dict()
    empty["obstacles"] = []
    assert ctap.solve(empty, planner="opt").min_clearance_m is None


def test_ctrl_c_stops_a_long_call():
    import signal
    import time

    for count in [100000, 400]:  # stopped while the suite is made; while it runs
        timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
        t0 = time.monotonic()
        timer.start()
        with pytest.raises(KeyboardInterrupt):
            ctap.bench("paper", planners=["ompl", "opt"], count=count, warmup=False)
        assert time.monotonic() - t0 < 5.0, count
    # the stop is over: the next call plans as usual
    assert ctap.solve(ctap.realworld(), planner="opt").success


def test_the_stubs_match_the_module():
    import ast
    import inspect
    import re

    stub = ast.parse(open(os.path.join(SOURCE, "src", "python", "ctap", "_ctap.pyi")).read())
    module = ctap._ctap
    public = {n for n in dir(module) if not n.startswith("_")}
    stubbed = {node.name: node for node in stub.body
               if isinstance(node, (ast.FunctionDef, ast.ClassDef))}
    assert public <= set(stubbed), public - set(stubbed)
    for name in public:
        obj = getattr(module, name)
        node = stubbed[name]
        if inspect.isclass(obj):
            if issubclass(obj, BaseException):
                continue
            members = {m.name for m in node.body if isinstance(m, ast.FunctionDef)}
            members |= {m.target.id for m in node.body if isinstance(m, ast.AnnAssign)}
            mine = {m for m in dir(obj) if not m.startswith("_")}
            assert mine <= members, (name, mine - members)
            continue
        # pybind's signature line: name(a: T, b: T = v, **kwargs) -> R
        sig = obj.__doc__.splitlines()[0]
        params = [p.strip().split(":")[0].split("=")[0].strip()
                  for p in re.split(r",(?![^\[]*\])", sig[sig.index("(") + 1:sig.rindex(")")])
                  if p.strip()]
        wanted = [p for p in params if not p.startswith("*")]
        got = [a.arg for a in node.args.args]
        assert got == wanted, (name, got, wanted)
        assert ("**kwargs" in params) == (node.args.kwarg is not None), name
    options = next(n for n in stub.body if isinstance(n, ast.ClassDef) and n.name == "Options")
    keys = [m.target.id for m in options.body if isinstance(m, ast.AnnAssign)]
    assert keys == [o["key"] for o in ctap.options()]


def test_the_docs_name_every_option():
    cli = open(os.path.join(SOURCE, "docs", "cli.md")).read()
    for o in ctap.options():
        assert f"| `{o['flag']}` | `{o['key']}` | `{o['field']}` |" in cli, o["key"]


def test_the_version_is_the_command_lines():
    out = subprocess.run([CTAP_EXE, "--version"], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "ctap " + ctap.__version__


def test_the_guide_alone_drives_any_team_and_a_policy_for_another_team_is_refused():
    s = ctap.load_scenario(os.path.join(SOURCE, "tests", "data", "team_3_3.json"))
    r = ctap.solve(s, planner="marl", policy="guide", marl_route="none")
    assert len(r.trajectory) > 1 and r.planner == "marl"
    paper = os.path.join(SOURCE, "data", "policy", "policy.ctp")
    with pytest.raises(ValueError, match="trained for 2 UAVs .* team is 3 UAVs on 1 m cables"):
        ctap.solve(s, planner="marl", policy=paper)
    assert ctap.policy_paths()[-len(ctap.shipped_policy_paths()):] == ctap.shipped_policy_paths()
