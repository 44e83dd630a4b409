"""playground: Python access to Playground's C++ core (import playground).

    env = playground.make("open_drawer", seed=0)
    obs, info = env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

Everything runs in the C++ libraries (rollout::Env, the dataset reader, the trained policies), so
the bits are the apps': the same seed gives the same bytes, get_state()/set_state() restore
exactly, and rollout() gives the same results for every thread count. docs/python.md has the API.
"""
from . import _core
import numpy as _np

from ._core import Dataset, Policy, import_h5, initial_state, load_policy, sub_seed
from .env import Env, make
from .spaces import Box

__all__ = ["Box", "Dataset", "Env", "Policy", "import_h5", "evaluate", "initial_state", "load_policy", "make", "rollout",
           "sub_seed", "task_names", "windows"]


def task_names():
    """The 18 task names, in index order (tasks::Task)."""
    return _core.task_names()


def rollout(states, actions=None, threads=1, *, policy=None, goals=None, seeds=None, horizon=300, task=None,
            stop_on_success=False):
    """Batched rollouts, like MuJoCo's rollout: rollout i restores states[i] (bytes from get_state()
    or a dataset keyframe) exactly, then

    - open loop: applies actions[i] (T_i x 8; or one N x T x 8 array), or
    - closed loop: runs `policy` for `horizon` steps with goal goals[i] (22-d; default: the
      start), reset seed seeds[i] (default i) and, with `task`, the task's checker (the task is
      also the policy's, for BC and Multitask BC); stop_on_success ends at success. The policy is
      a playground.Policy (load_policy: C++ throughout, one copy per thread), or any Python object
      with act(obs) -> action (and optionally reset(goal, seed)), or a callable obs -> action.
      Python policies are called with the GIL held from the worker threads; each worker gets its
      own copy (copy.deepcopy) of an object with reset(), so results do not depend on the thread
      count (the object passed in is not called itself); a plain callable is shared.

    Returns one dict per rollout, in input order: "obs" ((T_i + 1) x 22: the state before each
    action and after the last), "state" (the final state's bytes), "state_hash"; open loop also
    "actions_clipped", closed loop "actions" and, with a task, "success" and "first_success". Runs
    on `threads` C++ threads with the GIL released; results are identical for every thread count."""
    if isinstance(states, (bytes, bytearray)):
        raise ValueError("rollout: states must be a sequence of state bytes (one per rollout)")
    if policy is None:
        if actions is None:
            raise ValueError("rollout: give actions (open loop) or policy= (closed loop)")
        return _core.rollout(list(states), list(actions), int(threads))
    if actions is not None:
        raise ValueError("rollout: give actions or policy=, not both")
    task_index = None if task is None else (_core.task_index(task) if isinstance(task, str) else int(task))
    if seeds is not None:
        seeds = [int(s) for s in seeds]
        if any(s < 0 or s >= 2**64 for s in seeds):
            raise ValueError("rollout: seeds must be integers in [0, 2**64)")
    return _core.policy_rollout(policy, list(states), None if goals is None else list(goals), seeds,
                                int(horizon), task_index,
                                bool(stop_on_success), int(threads))


def evaluate(policy, tasks_file, split="test", seed=0, horizon=300, levels=(0.0,), threads=2, stop_on_success=False):
    """The paper's evaluation of one policy — pg-eval's protocol, seeds and records (README
    "Evaluation protocol"): every demo of `split` in the expert file `tasks_file` is a task
    instance (its start restored exactly, its final state the goal), run for `horizon` steps at
    every perturbation level in `levels` (metres). `policy` is a playground.Policy, a pg-train run
    directory (loaded as pg-eval loads it), "builtin:replay", "builtin:random", or a Python policy
    (see rollout). Returns one dict per rollout, in pg-eval's job order: task, demo, demo_index,
    perturb_m, seed, success, success_end, first_success, steps, final_hash, perturb_achieved_m,
    perturb_redraws, model, method, job. The same for every thread count."""
    if isinstance(policy, str) and not policy.startswith("builtin:"):
        policy = load_policy(policy, threads=1)
    return _core.evaluate(policy, str(tasks_file), split, int(seed), int(horizon), [float(x) for x in levels],
                          int(threads), bool(stop_on_success))


def windows(episode, length, stride=1):
    """Windows of `length` steps (the paper's kappa) of an episode from Dataset: "states"
    (W x length x 22: obs and lamps), "actions" (W x length x 8), "goals" (W x 22: the state after
    each window's last action, what Play-GCBC and Play-LMP relabel as the goal) and "starts" (W:
    the first step of each window). Read-only views where numpy allows; W = 0 if the episode is
    shorter than length + 1 steps."""
    length, stride = int(length), int(stride)
    if length < 1 or stride < 1:
        raise ValueError("windows: length and stride must be >= 1")
    states = _np.hstack([episode["obs"], episode["lights"].astype(_np.float64)])
    n = len(states)
    starts = _np.arange(0, max(0, n - length), stride)
    view = _np.lib.stride_tricks.sliding_window_view
    if len(starts) == 0:
        return {"states": _np.zeros((0, length, 22)), "actions": _np.zeros((0, length, 8)),
                "goals": _np.zeros((0, 22)), "starts": starts}
    s = view(states, (length, 22))[:, 0][starts]
    a = view(episode["actions"], (length, 8))[:, 0][starts]
    return {"states": s, "actions": a, "goals": states[starts + length], "starts": starts}
