"""playground.Env: the Gymnasium contract (checked the way gymnasium.utils.env_checker does, without
Gymnasium), determinism and exact state, and bad input raising Python exceptions."""
import inspect
import unittest

import numpy as np

import playground
from playground.spaces import Box


def check_space(test, space, name):
    """gymnasium.utils.env_checker's space checks, for Box."""
    test.assertIsInstance(space, Box, name)
    test.assertIsInstance(space.shape, tuple)
    test.assertEqual(space.low.shape, space.shape)
    test.assertEqual(space.high.shape, space.shape)
    test.assertEqual(space.low.dtype, space.dtype)
    test.assertEqual(space.high.dtype, space.dtype)
    test.assertTrue(np.all(space.low <= space.high))
    test.assertFalse(np.any(np.isnan(space.low)) or np.any(np.isnan(space.high)))
    # sample() is in the space and reproducible from a seed.
    space.seed(7)
    a = [space.sample() for _ in range(20)]
    space.seed(7)
    b = [space.sample() for _ in range(20)]
    for x, y in zip(a, b):
        test.assertTrue(space.contains(x), f"{name}: sample {x} outside the space")
        test.assertEqual(x.dtype, space.dtype)
        test.assertEqual(x.tobytes(), y.tobytes())


def check_obs(test, env, obs, where):
    test.assertIsInstance(obs, np.ndarray, where)
    test.assertEqual(obs.dtype, env.observation_space.dtype, where)
    test.assertEqual(obs.shape, env.observation_space.shape, where)
    test.assertTrue(env.observation_space.contains(obs), f"{where}: observation outside observation_space")


class ContractTest(unittest.TestCase):
    """What gymnasium.utils.env_checker.check_env verifies."""

    def check_env(self, env):
        self.assertIn("render_modes", env.metadata)
        self.assertIs(env.unwrapped, env)
        check_space(self, env.action_space, "action_space")
        check_space(self, env.observation_space, "observation_space")
        self.assertTrue(env.action_space.is_bounded())
        # reset's signature: keyword-only seed and options, both defaulting to None.
        params = inspect.signature(env.reset).parameters
        for p in ("seed", "options"):
            self.assertIn(p, params)
            self.assertIsNone(params[p].default)
        # reset returns (obs, info); obs in the space.
        result = env.reset(seed=123)
        self.assertIsInstance(result, tuple)
        self.assertEqual(len(result), 2)
        obs1, info = result
        self.assertIsInstance(info, dict)
        check_obs(self, env, obs1, "reset")
        # Determinism of reset for a seed, and its np_random.
        r1 = env.np_random.random()
        obs2, _ = env.reset(seed=123)
        self.assertEqual(obs1.tobytes(), obs2.tobytes())
        self.assertEqual(env.np_random.random(), r1)
        # reset() without a seed continues the sequence: another start, itself reproducible.
        obs3, _ = env.reset()
        env.reset(seed=123)
        obs4, _ = env.reset()
        self.assertEqual(obs3.tobytes(), obs4.tobytes())
        # step's signature and types.
        env.reset(seed=5)
        env.action_space.seed(5)
        for _ in range(3):
            result = env.step(env.action_space.sample())
            self.assertIsInstance(result, tuple)
            self.assertEqual(len(result), 5)
            obs, reward, terminated, truncated, info = result
            check_obs(self, env, obs, "step")
            self.assertIsInstance(reward, float)
            self.assertIsInstance(terminated, bool)
            self.assertIsInstance(truncated, bool)
            self.assertIsInstance(info, dict)
        env.close()

    def test_contract_without_task(self):
        env = playground.make()
        self.check_env(env)
        self.assertEqual(env.observation_space.shape, (22,))
        self.assertEqual(env.action_space.shape, (8,))
        self.assertEqual(env.action_space.dtype, np.float64)
        self.assertIsNone(env.max_episode_steps)

    def test_contract_with_task(self):
        env = playground.make("push_red", seed=0)
        self.check_env(env)
        obs, info = env.reset(seed=3)
        self.assertEqual(info["task"], "push_red")
        self.assertEqual(info["goal"].shape, (22,))
        self.assertFalse(info["success"])
        _, _, _, _, info = env.step(env.action_space.sample())
        self.assertIn("success", info)
        self.assertEqual(env.max_episode_steps, 300)

    def test_truncated_at_max_episode_steps(self):
        env = playground.make(max_episode_steps=3)
        env.reset(seed=0)
        hold = env.reset(seed=0)[0][:8]
        flags = [env.step(hold)[3] for _ in range(3)]
        self.assertEqual(flags, [False, False, True])

    def test_action_bounds_are_the_controllers(self):
        env = playground.make()
        np.testing.assert_array_equal(env.action_space.low[:3], [-0.75, -0.6, 0.25])
        np.testing.assert_array_equal(env.action_space.high[:3], [0.6, 0.35, 1.1])
        self.assertEqual(env.action_space.high[6], 0.045)


class DeterminismTest(unittest.TestCase):
    def run_episode(self, seed, actions, task=None):
        env = playground.make(task, seed=seed)
        obs, _ = env.reset(seed=seed)
        out = [obs.tobytes()]
        for a in actions:
            out.append(env.step(a)[0].tobytes())
        return out, env.get_state()

    def test_same_seed_same_actions_same_bytes(self):
        space = playground.make().action_space
        space.seed(11)
        actions = [space.sample() for _ in range(40)]
        a, sa = self.run_episode(4, actions)
        b, sb = self.run_episode(4, actions)
        self.assertEqual(a, b)
        self.assertEqual(sa, sb)
        c, _ = self.run_episode(5, actions)
        self.assertNotEqual(a[0], c[0])  # another seed, another start

    def test_task_reset_is_seeded(self):
        env = playground.make("open_drawer")
        o1, i1 = env.reset(seed=9)
        o2, i2 = env.reset(seed=9)
        self.assertEqual(o1.tobytes(), o2.tobytes())
        self.assertEqual(i1["goal"].tobytes(), i2["goal"].tobytes())
        o3, _ = env.reset(seed=10)
        self.assertNotEqual(o1.tobytes(), o3.tobytes())

    def test_perturb_option(self):
        env = playground.make("open_drawer")
        base, _ = env.reset(seed=4)
        a, info = env.reset(seed=4, options={"perturb": 0.1})
        b, _ = env.reset(seed=4, options={"perturb": 0.1})
        self.assertEqual(a.tobytes(), b.tobytes())
        self.assertEqual(info["perturb"]["commanded_m"], 0.1)
        self.assertAlmostEqual(float(np.linalg.norm(a[:3] - base[:3])), 0.1, delta=0.02)

    def test_set_state_round_trip_steps_bit_identically(self):
        env = playground.make(seed=2)
        env.reset(seed=2)
        space = env.action_space
        space.seed(3)
        for _ in range(30):  # into contact-free motion and on
            env.step(space.sample())
        saved = env.get_state()
        actions = [space.sample() for _ in range(30)]
        first = [env.step(a)[0].tobytes() for a in actions]
        end = env.get_state()
        # In place.
        env.set_state(saved)
        self.assertEqual(env.get_state(), saved)
        self.assertEqual([env.step(a)[0].tobytes() for a in actions], first)
        self.assertEqual(env.get_state(), end)
        # Into a fresh Env, through reset(options={"state": ...}).
        other = playground.make()
        obs, _ = other.reset(options={"state": saved})
        self.assertEqual([other.step(a)[0].tobytes() for a in actions], first)
        self.assertEqual(other.get_state(), end)
        self.assertEqual(other.state_hash(), env.state_hash())


class ThreadsTest(unittest.TestCase):
    def test_threads_sharing_an_env_do_not_crash(self):
        """The GIL is released while the simulator steps; a Sim serialises its users."""
        import threading

        env = playground.make()
        obs, _ = env.reset(seed=0)
        errors = []

        def work():
            try:
                for _ in range(40):
                    env.step(obs[:8])
                    env.get_state()
            except Exception as e:  # noqa: BLE001
                errors.append(e)

        threads = [threading.Thread(target=work) for _ in range(3)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        self.assertEqual(errors, [])
        env.set_state(env.get_state())


class BadInputTest(unittest.TestCase):
    def setUp(self):
        self.env = playground.make()
        self.obs, _ = self.env.reset(seed=0)

    def test_step_before_reset(self):
        with self.assertRaisesRegex(RuntimeError, "reset"):
            playground.make().step(np.zeros(8))

    def test_bad_actions(self):
        before = self.env.get_state()
        with self.assertRaisesRegex(ValueError, r"action must have shape \(8,\), got shape \(3,\)"):
            self.env.step(np.zeros(3))
        with self.assertRaisesRegex(ValueError, "action must have shape"):
            self.env.step("left")
        with self.assertRaisesRegex(ValueError, "action must have shape"):
            self.env.step(np.zeros((2, 8)))
        a = self.obs[:8].copy()
        a[3] = np.nan
        with self.assertRaisesRegex(ValueError, r"action\[3\] is nan"):
            self.env.step(a)
        a[3] = np.inf
        with self.assertRaises(ValueError):
            self.env.step(a)
        self.assertEqual(self.env.get_state(), before)  # nothing reached the physics
        self.env.set_state(bytearray(before))  # any bytes-like state
        self.env.set_state(memoryview(before))
        self.env.step(list(self.obs[:8]))  # a list is an array-like action

    def test_bad_states(self):
        with self.assertRaisesRegex(ValueError, "bytes"):
            self.env.set_state("not bytes")
        with self.assertRaises(RuntimeError):
            self.env.set_state(b"garbage")
        state = self.env.get_state()
        with self.assertRaises(RuntimeError):
            self.env.set_state(state[:-5])
        with self.assertRaises(RuntimeError):
            self.env.reset(options={"state": state + b"x"})

    def test_bad_arguments(self):
        with self.assertRaisesRegex(ValueError, "unknown reset option"):
            self.env.reset(options={"colour": 1})
        with self.assertRaisesRegex(ValueError, "seed"):
            self.env.reset(seed=-1)
        with self.assertRaisesRegex(ValueError, "perturb"):
            self.env.reset(options={"perturb": -0.1})
        with self.assertRaisesRegex(ValueError, "perturb"):
            self.env.reset(options={"perturb": "far"})
        with self.assertRaisesRegex(ValueError, "grasp_lift"):  # the message lists the names
            playground.make("fly")
        with self.assertRaises(ValueError):
            playground.make(task=18)
        with self.assertRaises(ValueError):
            playground.make(obs="depth")
        goal = np.zeros(22)
        goal[19] = 0.5
        with self.assertRaisesRegex(ValueError, "lamp"):
            playground.make("push_red").reset(options={"state": self.env.get_state(), "goal": goal})


class SpaceTest(unittest.TestCase):
    def test_box_semantics(self):
        b = Box(np.array([0.0, -np.inf, 0.0, -np.inf]), np.array([1.0, np.inf, np.inf, 2.0]), seed=0)
        self.assertEqual(b.shape, (4,))
        self.assertFalse(b.is_bounded())
        self.assertTrue(b.is_bounded("below") is False)
        for _ in range(100):
            x = b.sample()
            self.assertTrue(b.contains(x))
            self.assertTrue(0 <= x[0] < 1 and x[2] >= 0 and x[3] <= 2)
        self.assertFalse(b.contains(np.zeros(3)))
        self.assertFalse(b.contains(np.array([2.0, 0, 0, 0])))
        self.assertEqual(Box(0, 1, (2,)), Box(np.zeros(2), np.ones(2)))
        i = Box(0, 255, (4, 4, 3), np.uint8, seed=1)
        self.assertEqual(i.sample().dtype, np.uint8)
        with self.assertRaises(ValueError):
            Box(1.0, 0.0, (2,))


if __name__ == "__main__":
    unittest.main()
