"""playground.Env: the playground as a Gymnasium-style environment (the API and space semantics of
gymnasium.Env, without depending on it).

Observations ("state"): the learner's 22-d state, float64 — the 19 observation values of the README
("The environment") followed by the red, green and blue lamps as 0.0 / 1.0. With obs="rgb" the
observation is the camera image (size x size x 3 uint8, row 0 = top) and info["state"] holds the
22-d state. Actions: the 8-d absolute end-effector command, float64, within action_space (outside
it the controller clips; a non-finite action raises ValueError and never reaches the physics).

Seeding follows the project's rule (rollout/seeds.h), so an Env start is a collector's start:
reset(seed=s) with a task is the start of pg-collect expert attempt 0 of that task under seed s
(and the goal its expert aims at); without a task it is the start of a play segment seeded s.
reset() without a seed continues a deterministic sequence from the last seed (make(seed=...)).
"""
import numpy as np

from . import _core
from .spaces import Box

__all__ = ["Env", "make"]

_OPTIONS = ("state", "goal", "demo", "perturb")


def _task_index(task):
    if task is None:
        return None
    if isinstance(task, str):
        return _core.task_index(task)
    if isinstance(task, (int, np.integer)) and not isinstance(task, bool):
        if not 0 <= int(task) < len(_core.task_names()):
            raise ValueError(f"task index must be in [0, 18), got {task}")
        return int(task)
    raise ValueError(f"task must be a task name, an index or None, got {task!r}")


def _state_space():
    inf, pi = np.inf, np.pi
    low = np.array([-inf] * 3 + [-pi] * 3 + [-inf] * 5 + [-pi] * 3 + [0.0] * 8)
    high = np.array([inf] * 3 + [pi] * 3 + [inf] * 5 + [pi] * 3 + [1.0] * 8)
    return Box(low, high, (22,), np.float64)


class Env:
    """See the module docstring and docs/python.md."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(self, task=None, obs="state", size=128, seed=0, max_episode_steps=None, render_mode="rgb_array"):
        if obs not in ("state", "rgb"):
            raise ValueError(f"obs must be 'state' or 'rgb', got {obs!r}")
        if not isinstance(size, (int, np.integer)) or not 1 <= size <= 4096:
            raise ValueError(f"size must be an integer in [1, 4096], got {size!r}")
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be 'rgb_array' or None, got {render_mode!r}")
        self.task = _task_index(task)
        self.task_name = None if self.task is None else _core.task_names()[self.task]
        self.obs_mode = obs
        self.size = int(size)
        self.render_mode = render_mode
        if max_episode_steps is None and self.task is not None:
            max_episode_steps = 300  # the evaluation horizon (README "Evaluation protocol")
        self.max_episode_steps = max_episode_steps
        lo, hi = _core.action_bounds()
        self.action_space = Box(lo, hi, (8,), np.float64)
        if obs == "state":
            self.observation_space = _state_space()
        else:
            self.observation_space = Box(0, 255, (self.size, self.size, 3), np.uint8)
        self.obs_names = _core.obs_names()
        self.action_names = _core.action_names()
        self.spec = None
        self._sim = _core.Sim()
        self._seed = int(seed) & (2**64 - 1)
        self._episode = 0
        self._np_random = None
        self._started = False
        self._episode_task = self.task
        self._start = self._goal = None
        self._elapsed = 0

    # --- Gymnasium API -------------------------------------------------------------------------
    @property
    def unwrapped(self):
        return self

    @property
    def np_random(self):
        if self._np_random is None:
            self._np_random = np.random.default_rng(self._seed)
        return self._np_random

    def reset(self, *, seed=None, options=None):
        """Starts an episode; returns (obs, info). options: "state" (bytes: get_state() or a
        dataset keyframe), "goal" (22-d, the checker's and the policy's goal with "state"),
        "demo" ((file or Dataset, episode name): the evaluation protocol's instance — its first
        keyframe, its final state as the goal, its task), "perturb" (metres: the robustness
        perturbation, seeded by SubSeed(seed, 2, 0) as in pg-robustness)."""
        options = dict(options or {})
        unknown = sorted(set(options) - set(_OPTIONS))
        if unknown:
            raise ValueError(f"unknown reset option(s) {unknown}; known: {list(_OPTIONS)}")
        # Everything is checked before the simulator is touched.
        metres = 0.0
        if "perturb" in options:
            try:
                metres = float(options["perturb"])
            except (TypeError, ValueError):
                metres = float("nan")
            if not 0 <= metres <= 1:
                raise ValueError(f"reset option 'perturb' must be a distance in [0, 1] m, got {options['perturb']!r}")
        given_goal = _core.check_state(options["goal"], "options['goal']") if "goal" in options else None
        if "demo" in options and "state" in options:
            raise ValueError("reset options 'demo' and 'state' exclude each other")
        if seed is not None:
            if not isinstance(seed, (int, np.integer)) or isinstance(seed, bool) or seed < 0:
                raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
            self._seed, self._episode = int(seed) & (2**64 - 1), 0
        # Episode k after reset(seed=s): s itself for k = 0, then SubSeed(s, k, 0).
        episode_seed = self._seed if self._episode == 0 else _core.sub_seed(self._seed, self._episode, 0)
        self._episode += 1
        self._np_random = np.random.default_rng(episode_seed)
        self._episode_task = self.task
        goal = None
        if "demo" in options:
            goal = self._reset_demo(options["demo"])
        elif "state" in options:
            self._sim.set_state(options["state"])
        elif self.task is not None:
            goal = self._sim.reset_task(self.task, episode_seed)
        else:
            self._sim.reset_initial(episode_seed)
        if given_goal is not None:
            goal = given_goal
        # The checker's start is taken before the perturbation (rollout/episode.h, as pg-robustness).
        self._start = self._sim.observe()
        perturb = None
        if metres > 0:
            perturb = self._sim.perturb(metres, _core.sub_seed(episode_seed, 2, 0))
        self._goal = self._start.copy() if goal is None else goal
        self._elapsed = 0
        self._started = True
        state = self._sim.observe() if perturb is not None else self._start
        info = {"step": 0, "seed": episode_seed}
        if self._episode_task is not None:
            info["task"] = _core.task_names()[self._episode_task]
            info["goal"] = self._goal.copy()
            info["success"] = False
        if perturb is not None:
            info["perturb"] = perturb
        return self._observation(state, info), info

    def step(self, action):
        """One 30 Hz control step; returns (obs, reward, terminated, truncated, info). With a task:
        reward 1.0 and terminated when the task's checker passes (start = the reset state, goal =
        info["goal"] of reset); truncated at max_episode_steps."""
        if not self._started:
            raise RuntimeError("call reset() before step()")
        state = self._sim.step(action)
        self._elapsed += 1
        info = {"step": self._elapsed}
        success = False
        if self._episode_task is not None:
            success = bool(_core.success(self._episode_task, self._start, self._goal, state))
            info["success"] = success
        truncated = self.max_episode_steps is not None and self._elapsed >= self.max_episode_steps
        return self._observation(state, info), float(success), success, bool(truncated), info

    def render(self):
        """The camera image of the current state: size x size x 3 uint8, row 0 = top (OSMesa)."""
        if self.render_mode is None:
            return None
        return self._sim.render(self.size)

    def close(self):
        pass

    # --- exact state ---------------------------------------------------------------------------
    def get_state(self):
        """The simulator state as bytes (physics::Serialize): set_state() restores it exactly."""
        return self._sim.get_state()

    def set_state(self, state):
        """Restores get_state() bytes exactly (the episode's start, goal and step count stay)."""
        self._sim.set_state(state)

    def state_hash(self):
        return self._sim.state_hash()

    @property
    def goal(self):
        return None if self._goal is None else self._goal.copy()

    # --- helpers -------------------------------------------------------------------------------
    def _observation(self, state, info):
        if self.obs_mode == "state":
            return state
        info["state"] = state
        return self._sim.render(self.size)

    def _reset_demo(self, demo):
        try:
            source, name = demo
        except (TypeError, ValueError):
            raise ValueError("reset option 'demo' must be (file or Dataset, episode name)") from None
        ds = source if isinstance(source, _core.Dataset) else _core.Dataset(str(source))
        ep = ds.episode(name)
        if len(ep["keyframe_steps"]) == 0 or ep["keyframe_steps"][0] != 0 or ep["keyframe_steps"][-1] != ep["num_samples"]:
            raise ValueError(f"{ds.path}: /data/{name}: needs keyframes at step 0 and after its last action")
        if ep["task"] is not None:
            task = _core.task_index(ep["task"])
            if self.task is not None and task != self.task:
                raise ValueError(f"{ds.path}: /data/{name} is a demo of {ep['task']}, this Env's task is {self.task_name}")
            self._episode_task = task
        self._sim.set_state(ep["keyframes"][-1])
        goal = self._sim.observe()
        self._sim.set_state(ep["keyframes"][0])
        return goal


def make(task=None, obs="state", size=128, seed=0, **kwargs):
    """playground.make(task=None | name | index, obs="state" | "rgb", size=128, seed=0,
    max_episode_steps=None (300 with a task), render_mode="rgb_array")."""
    return Env(task=task, obs=obs, size=size, seed=seed, **kwargs)
