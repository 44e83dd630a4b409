"""Cost of the Python step against the C++ step, in one run, and batched rollouts on 1 and 2 threads.

    PYTHONPATH=build/python /usr/bin/python3 benchmarks/python_step.py [--steps 3000] [--rollouts 8]

C++: playground.rollout on one thread (rollout::Env::Step and the observation, no Python per step).
Python: env.step in a Python loop over the same actions from the same state (the same bytes, checked).
The figures are medians of 5 repeats; on a shared machine compare them within one run only.
"""
import argparse
import statistics
import time

import numpy as np

import playground


def median_time(f, repeats=5):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=3000)
    ap.add_argument("--rollouts", type=int, default=8)
    args = ap.parse_args()
    env = playground.make()
    env.reset(seed=0)
    start = env.get_state()
    env.action_space.seed(0)
    actions = np.stack([env.action_space.sample() for _ in range(args.steps)])

    def python_loop():
        env.reset(options={"state": start})
        for a in actions:
            env.step(a)
        return env.get_state()

    def cpp_loop():
        return playground.rollout([start], [actions], threads=1)[0]["state"]

    assert python_loop() == cpp_loop(), "the Python and C++ loops must end in the same state"
    t_py, t_cpp = median_time(python_loop), median_time(cpp_loop)
    us = 1e6 / args.steps
    print(f"step: C++ {t_cpp * us:.1f} us, Python env.step {t_py * us:.1f} us "
          f"(+{100 * (t_py / t_cpp - 1):.1f}%)")

    batch = [start] * args.rollouts
    acts = [actions[: args.steps // 4]] * args.rollouts
    t1 = median_time(lambda: playground.rollout(batch, acts, threads=1), 3)
    t2 = median_time(lambda: playground.rollout(batch, acts, threads=2), 3)
    print(f"rollout of {args.rollouts} x {args.steps // 4} steps: 1 thread {t1:.2f} s, 2 threads {t2:.2f} s "
          f"({t1 / t2:.2f}x)")


if __name__ == "__main__":
    main()
