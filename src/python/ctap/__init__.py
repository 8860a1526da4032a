"""ctap: motion planning for cable-towed aerial platforms.

Plan a case, executed and judged in the MuJoCo simulation::

    import ctap
    r = ctap.solve(ctap.realworld(), planner="auto", time_limit=2.0)
    print(r.success, r.status, r.trajectory.platform.shape)

``ctap.plan`` plans without executing; ``ctap.judge`` executes and judges such a plan. Every
keyword beyond the planner is an option, the same as the command line's flags
(``ctap.options()`` lists them with their defaults).

Scenarios come from ``ctap.realworld()``, ``ctap.load_scenario(path)`` (JSON, or a
coltrans-planning ``*.yaml``), ``ctap.Scenario.from_dict(d)`` and the generators
``ctap.paper_suite`` and ``ctap.clutter_suite``. ``ctap.bench`` runs suites as ``ctap bench``
does; ``ctap.Policy`` is the learned agents' runtime and ``ctap.MultiAgentEnv`` the environment
they were trained in (PettingZoo's parallel API). Bad input raises ``ctap.InputError`` (a
``ValueError``) with the command line's message.
"""

from ._ctap import (  # (__version__: the build's, as `ctap --version` says)
    __version__,
    InputError,
    MultiAgentEnv,
    Plan,
    Policy,
    Result,
    Scenario,
    Trajectory,
    bench,
    clutter_suite,
    default_policy_path,
    judge,
    load_scenario,
    load_suite,
    options,
    paper_suite,
    plan,
    planner_names,
    realworld,
    shipped_policy_paths,
    user_policy_dir,
    policy_paths,
    solve,
)



class Box:
    """A box of real vectors, as ``gymnasium.spaces.Box`` has it (used when gymnasium is not
    installed): ``shape``, ``low``, ``high``, ``dtype``, ``contains(x)`` and ``sample()``."""

    def __init__(self, low, high, shape, dtype):
        import numpy as np

        self.shape = tuple(shape)
        self.dtype = np.dtype(dtype)
        self.low = np.full(self.shape, low, dtype=self.dtype)
        self.high = np.full(self.shape, high, dtype=self.dtype)
        self._rng = np.random.default_rng()

    def seed(self, seed=None):
        import numpy as np

        self._rng = np.random.default_rng(seed)

    def contains(self, x):
        import numpy as np

        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    def sample(self):
        import numpy as np

        low = np.where(np.isfinite(self.low), self.low, -1.0)
        high = np.where(np.isfinite(self.high), self.high, 1.0)
        return self._rng.uniform(low, high).astype(self.dtype)

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"


def _box(low, high, shape):
    try:
        from gymnasium.spaces import Box as GymBox

        return GymBox(low=low, high=high, shape=shape, dtype="float32")
    except ImportError:
        return Box(low, high, shape, "float32")


def _action_space(self, agent):
    """The agent's actions: its velocity (a UAV) or every winch's rate, each in [-1, 1] of its
    limit (a gymnasium Box when gymnasium is installed)."""
    return _box(-1.0, 1.0, (self.action_size(agent),))


def _observation_space(self, agent):
    """The agent's observation vector (unbounded)."""
    if agent not in self.possible_agents:
        raise InputError(f'MultiAgentEnv: no agent "{agent}"')
    return _box(-float("inf"), float("inf"), (self.observation_size,))


MultiAgentEnv.action_space = _action_space
MultiAgentEnv.observation_space = _observation_space

__all__ = [
    "Box",
    "InputError",
    "MultiAgentEnv",
    "Plan",
    "Policy",
    "Result",
    "Scenario",
    "Trajectory",
    "bench",
    "clutter_suite",
    "default_policy_path",
    "judge",
    "load_scenario",
    "load_suite",
    "options",
    "paper_suite",
    "plan",
    "planner_names",
    "shipped_policy_paths",
    "user_policy_dir",
    "policy_paths",
    "realworld",
    "solve",
]
