"""ctap: motion planning for cable-towed aerial platforms.

Plan a case, executed and judged in the MuJoCo simulation::

    import ctap
    r = ctap.solve(ctap.realworld(), planner="auto")
    print(r.success, r.status, r.trajectory.platform.shape)

Scenarios come from ``ctap.realworld()``, ``ctap.load_scenario(path)`` (JSON, or a
coltrans-planning ``*.yaml``), ``ctap.Scenario.from_dict(d)`` and the generators
``ctap.paper_suite`` and ``ctap.clutter_suite``. ``ctap.bench`` runs suites as ``ctap bench``
does; ``ctap.Policy`` is the learned agents' runtime and ``ctap.MultiAgentEnv`` the environment
they were trained in (PettingZoo's parallel API). Bad input raises ``ctap.InputError`` (a
``ValueError``) with the command line's message.
"""

from ._ctap import (
    InputError,
    MultiAgentEnv,
    Policy,
    Result,
    Scenario,
    Trajectory,
    bench,
    clutter_suite,
    default_policy_path,
    load_scenario,
    load_suite,
    paper_suite,
    planner_names,
    realworld,
    shipped_policy_paths,
    solve,
)

__version__ = "0.1.0"

__all__ = [
    "InputError",
    "MultiAgentEnv",
    "Policy",
    "Result",
    "Scenario",
    "Trajectory",
    "bench",
    "clutter_suite",
    "default_policy_path",
    "load_scenario",
    "load_suite",
    "paper_suite",
    "planner_names",
    "shipped_policy_paths",
    "realworld",
    "solve",
]
