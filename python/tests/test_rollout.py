"""playground.rollout: the golden hashes of pg-sim, input order, identical results for 1 and 2
threads, equal to stepping an Env, the GIL released, bad input raising ValueError."""
import os
import threading
import unittest

import numpy as np

import playground

GOLDEN = os.path.join(os.environ.get("PG_SOURCE_DIR", "."), "tests", "golden")


def golden_hash(name):
    with open(os.path.join(GOLDEN, "hashes.txt")) as f:
        for line in f:
            parts = line.split()
            if parts and parts[0] == name:
                return int(parts[1], 16)
    raise KeyError(name)


def actions_csv(name):
    return np.loadtxt(os.path.join(GOLDEN, name), delimiter=",", comments="#", ndmin=2)


def random_actions(n, steps, seed):
    space = playground.make().action_space
    space.seed(seed)
    return [np.stack([space.sample() for _ in range(steps)]) for _ in range(n)]


class RolloutTest(unittest.TestCase):
    def test_golden_hashes_of_pg_sim(self):
        walk, tour = actions_csv("walk.csv"), actions_csv("tour.csv")
        r = playground.rollout(
            [playground.initial_state(), playground.initial_state(0.1, 3), playground.initial_state()],
            [walk, tour, walk[:100]])
        self.assertEqual(r[0]["state_hash"], golden_hash("walk"))
        self.assertEqual(r[1]["state_hash"], golden_hash("tour_perturbed"))
        self.assertEqual(r[2]["state_hash"], golden_hash("walk_short"))
        self.assertEqual(r[0]["obs"].shape, (len(walk) + 1, 22))

    def test_threads_input_order_and_env_equality(self):
        env = playground.make()
        starts = []
        for s in range(6):
            env.reset(seed=s)
            starts.append(env.get_state())
        acts = random_actions(6, 25, seed=1)
        acts[2] = acts[2][:5]  # rollouts of different lengths
        one = playground.rollout(starts, acts, threads=1)
        two = playground.rollout(starts, acts, threads=2)
        self.assertEqual(len(one), 6)
        for a, b in zip(one, two):
            self.assertEqual(a["obs"].tobytes(), b["obs"].tobytes())
            self.assertEqual(a["state"], b["state"])
            self.assertEqual(a["state_hash"], b["state_hash"])
        self.assertEqual(one[2]["obs"].shape, (6, 22))
        # Rollout i is what an Env does from starts[i] with acts[i].
        for i in (0, 2, 5):
            obs, _ = env.reset(options={"state": starts[i]})
            rows = [obs] + [env.step(a)[0] for a in acts[i]]
            self.assertEqual(np.stack(rows).tobytes(), one[i]["obs"].tobytes())
            self.assertEqual(env.get_state(), one[i]["state"])
        # A 3-d array of actions works too.
        three = playground.rollout(starts[:2], np.stack([acts[0], acts[1]]), threads=2)
        self.assertEqual(three[1]["state"], one[1]["state"])

    def test_gil_is_released(self):
        starts = [playground.initial_state()] * 4
        acts = random_actions(4, 120, seed=2)
        done = threading.Event()
        ticks = [0]

        def run():
            playground.rollout(starts, acts, threads=1)
            done.set()

        t = threading.Thread(target=run)
        t.start()
        while not done.is_set():
            ticks[0] += 1
        t.join()
        # With the GIL held for the whole rollout (~0.5 s) this loop could not run at all.
        self.assertGreater(ticks[0], 1000)

    def test_python_policies(self):
        env = playground.make()
        starts = []
        for s in range(3):
            env.reset(seed=s)
            starts.append(env.get_state())
        step = np.array([0.004, -0.003, 0.002, 0, 0, 0.01, 0, 0])

        def push(obs):  # a stateless callable
            return obs[:8] + step

        one = playground.rollout(starts, policy=push, horizon=15, threads=1)
        two = playground.rollout(starts, policy=push, horizon=15, threads=2)
        for i, (a, b) in enumerate(zip(one, two)):
            self.assertEqual(a["obs"].tobytes(), b["obs"].tobytes())
            obs, _ = env.reset(options={"state": starts[i]})
            rows = [obs]
            for _ in range(15):
                obs = env.step(push(obs))[0]
                rows.append(obs)
            self.assertEqual(np.stack(rows).tobytes(), a["obs"].tobytes())
            self.assertEqual(env.get_state(), a["state"])

        class Counter:  # an object with reset(goal, seed) and act(obs)
            def reset(self, goal, seed):
                self.goal, self.seed, self.n = goal, seed, 0

            def act(self, obs):
                self.n += 1
                return self.goal[:8] + step * self.n

            def __init__(self):
                self.n = 0

        c = Counter()
        one = playground.rollout(starts, policy=c, seeds=[9, 8, 7], horizon=4, task="open_drawer", threads=1)
        two = playground.rollout(starts, policy=c, seeds=[9, 8, 7], horizon=4, task="open_drawer", threads=2)
        self.assertEqual(c.n, 0)  # the workers act on copies
        for i in range(3):
            self.assertEqual(one[i]["actions"].tobytes(), two[i]["actions"].tobytes())
            np.testing.assert_array_equal(one[i]["actions"][3], one[i]["obs"][0][:8] + 4 * step)  # goal = start
        self.assertFalse(one[0]["success"])

        def boom(obs):
            raise ZeroDivisionError("boom")

        with self.assertRaisesRegex(ZeroDivisionError, "boom"):
            playground.rollout(starts, policy=boom, horizon=3, threads=2)
        with self.assertRaisesRegex(ValueError, r"the policy's action must have shape \(8,\)"):
            playground.rollout(starts, policy=lambda obs: obs[:3], horizon=3)
        with self.assertRaisesRegex(ValueError, r"the policy's action\[0\] is nan"):
            playground.rollout(starts, policy=lambda obs: obs[:8] * np.nan, horizon=3)
        with self.assertRaises(TypeError):
            playground.rollout(starts, policy=42, horizon=3)
        with self.assertRaisesRegex(ValueError, "seeds"):
            playground.rollout(starts, policy=push, seeds=[-1, 0, 1])

    def test_bad_input(self):
        s = playground.initial_state()
        with self.assertRaisesRegex(ValueError, "2 states but 1 action"):
            playground.rollout([s, s], [np.zeros((3, 8))])
        with self.assertRaisesRegex(ValueError, r"actions\[0\] must be a T x 8"):
            playground.rollout([s], [np.zeros((3, 7))])
        a = np.zeros((3, 8))
        a[1, 2] = np.nan
        with self.assertRaisesRegex(ValueError, r"actions\[0\]\[1\]\[2\] is nan"):
            playground.rollout([s], [a])
        with self.assertRaisesRegex(ValueError, "threads"):
            playground.rollout([s], [np.zeros((3, 8))], threads=0)
        with self.assertRaisesRegex(RuntimeError, r"states\[1\]"):
            playground.rollout([s, s[:10]], [np.zeros((3, 8))] * 2)
        with self.assertRaisesRegex(ValueError, "sequence"):
            playground.rollout(s, [np.zeros((3, 8))])


if __name__ == "__main__":
    unittest.main()
