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
    with pytest.raises(ValueError, match="--marl-route"):
        ctap.solve(ctap.realworld(), planner="marl", marl_route="rrt")


def test_optimizer_solves_certify_bodies_near_their_guess_unless_told_otherwise():
    s = ctap.paper_suite(1, seed=1)[0]
    for planner in ("opt", "hybrid"):
        screened = ctap.solve(s, planner=planner)
        whole = ctap.solve(s, planner=planner, certificate_screening=0.0)
        assert screened.success and whole.success, planner
        assert "certified" in screened.initial_guess, planner
        assert "certified" not in whole.initial_guess, planner
    with pytest.raises(ValueError, match="--certificate-screening"):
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
    with pytest.raises(ValueError, match="--planner: expected one of"):
        ctap.solve(ctap.realworld(), planner="nope")
    with pytest.raises(ValueError, match="robot.platform_mass: expected a positive number"):
        ctap.Scenario.from_dict({"robot": {"platform_mass": -1}, "start": [0, 0, 0.5],
                                 "target": [0.5, 0.5, 0.8]})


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
