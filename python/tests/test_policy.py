"""playground.load_policy: tiny models trained by pg-train act exactly as the C++ policy does
(pg_policy_actions, the same run over the same states), closed loop in an Env, and bad input
raises."""
import os
import subprocess
import tempfile
import unittest

import numpy as np

import playground

SOURCE = os.environ.get("PG_SOURCE_DIR", ".")
TINY = os.path.join(SOURCE, "tests", "data", "tiny_play.h5")
TRAIN = os.environ.get("PG_TRAIN_EXE", "pg-train")
COLLECT = os.environ.get("PG_COLLECT_EXE", "pg-collect")
ACTIONS = os.environ.get("PG_POLICY_ACTIONS_EXE", "pg_policy_actions")
# tests/learning/tiny_data.h: TinyConfigJson.
TINY_CONFIG = ('{"kappa_low": 8, "kappa_high": 16, "batch": 16, "policy_hidden": 32, "policy_layers": 1, '
               '"mixtures": 3, "lr": 0.003, "log_every": 10, "val_every": 50, "val_batches": 1, "image_embed": 8, '
               '"cosine": 0, "state_noise": 0.0, "policy_frames": 7')
LMP_EXTRA = ', "z_dim": 4, "encoder_hidden": 16, "prior_hidden": 32, "prior_layers": 1'


def setUpModule():
    global TMP, RUNS
    TMP = tempfile.TemporaryDirectory()
    RUNS = {}
    for method in ("gcbc", "lmp"):
        cfg = os.path.join(TMP.name, method + ".json")
        with open(cfg, "w") as f:
            f.write(TINY_CONFIG + (LMP_EXTRA if method == "lmp" else "") + "}")
        out = os.path.join(TMP.name, method)
        subprocess.run([TRAIN, "--method", method, "--data", TINY, "--steps", "30", "--seed", "1", "--threads", "1",
                        "--config", cfg, "--out", out], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        RUNS[method] = out
    # A pixel model: 6 seconds of play with 40 x 40 images, a few updates of GCBC on them.
    global RGB
    RGB = os.path.join(TMP.name, "rgb.h5")
    subprocess.run([COLLECT, "play", "--minutes", "0.1", "--slot-minutes", "0.1", "--obs", "rgb", "--size", "40",
                    "--seed", "2", "--threads", "1", "--out", RGB], check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.PIPE)
    out = os.path.join(TMP.name, "gcbc_rgb")
    subprocess.run([TRAIN, "--method", "gcbc", "--obs", "rgb", "--data", RGB, "--steps", "3", "--seed", "1",
                    "--threads", "1", "--config", os.path.join(TMP.name, "gcbc.json"), "--out", out], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    RUNS_RGB["gcbc"] = out


RUNS_RGB = {}


def tearDownModule():
    TMP.cleanup()


def cpp_actions(run, episode, seed, mode=False, data=None):
    args = [ACTIONS, run, data or TINY, episode, str(seed)] + (["--mode"] if mode else [])
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    return np.array([[float(x) for x in line.split(",")] for line in out.splitlines()])


class PolicyTest(unittest.TestCase):
    def python_actions(self, policy, ep, seed):
        states = np.hstack([ep["obs"], ep["lights"].astype(np.float64)])
        policy.reset(goal=states[-1], seed=seed)
        return np.stack([policy.act(s) for s in states])

    def test_actions_equal_the_cpp_policy(self):
        with playground.Dataset(TINY) as ds:
            ep = ds[ds.episodes[0]]
        for method, run in RUNS.items():
            for seed, mode in ((3, False), (4, True)):
                p = playground.load_policy(run, plan_mean=mode, action_mode=mode, threads=1)
                got = self.python_actions(p, ep, seed)
                want = cpp_actions(run, ep["name"], seed, mode)
                self.assertEqual(got.shape, (ep["num_samples"], 8))
                self.assertEqual(got.tobytes(), want.tobytes(), f"{method} seed {seed} mode {mode}")
                # The same seed again: the same actions (everything random comes from the seed).
                self.assertEqual(self.python_actions(p, ep, seed).tobytes(), got.tobytes())
            self.assertEqual(p.name, method)

    def test_pixel_policy_equals_the_cpp_policy(self):
        run = RUNS_RGB["gcbc"]
        with playground.Dataset(RGB) as ds:
            ep = ds[ds.episodes[0]]
        states = np.hstack([ep["obs"], ep["lights"].astype(np.float64)])
        images = ep["rgb"]
        self.assertEqual(images.shape[1:], (40, 40, 3))
        p = playground.load_policy(run, threads=1)
        p.reset(goal=states[-1], goal_image=images[-1], seed=3)
        got = np.stack([p.act(s, image=im) for s, im in zip(states, images)])
        want = cpp_actions(run, ep["name"], 3, data=RGB)
        self.assertEqual(got.tobytes(), want.tobytes())
        # Without an image, or with a wrong one: the C++ message / a ValueError, no crash.
        with self.assertRaisesRegex(RuntimeError, "40x40 camera image"):
            p.act(states[0])
        with self.assertRaisesRegex(ValueError, "uint8"):
            p.act(states[0], image=images[0].astype(np.float32))
        with self.assertRaisesRegex(ValueError, "H x W x 3"):
            p.act(states[0], image=images[0][:, :, :2])
        with self.assertRaisesRegex(ValueError, "goal_image needs the goal state"):
            p.reset(goal_image=images[-1])

    def test_closed_loop_in_an_env(self):
        p = playground.load_policy(RUNS["gcbc"], threads=1)
        env = playground.make("open_drawer", max_episode_steps=20)

        def episode():
            obs, info = env.reset(seed=2)
            p.reset(goal=info["goal"], seed=7)
            trace = [obs]
            truncated = terminated = False
            while not (terminated or truncated):
                obs, _, terminated, truncated, _ = env.step(p.act(obs))
                trace.append(obs)
            return np.stack(trace).tobytes()

        self.assertEqual(episode(), episode())

    def test_policy_rollout_equals_the_python_loop(self):
        p = playground.load_policy(RUNS["lmp"], threads=1)
        env = playground.make()
        starts, goals = [], []
        for s in range(3):
            obs, _ = env.reset(seed=s)
            starts.append(env.get_state())
            goals.append(obs)
        goals = goals[1:] + goals[:1]
        one = playground.rollout(starts, policy=p, goals=goals, seeds=[5, 6, 7], horizon=12, threads=1)
        two = playground.rollout(starts, policy=p, goals=goals, seeds=[5, 6, 7], horizon=12, threads=2,
                                 task="open_drawer")
        for i, (a, b) in enumerate(zip(one, two)):
            self.assertEqual(a["obs"].shape, (13, 22))
            self.assertEqual(a["actions"].shape, (12, 8))
            self.assertEqual(a["obs"].tobytes(), b["obs"].tobytes())
            self.assertEqual(a["state"], b["state"])
            self.assertIn("success", b)
            # The same episode stepped from Python.
            obs, _ = env.reset(options={"state": starts[i]})
            p.reset(goal=goals[i], seed=5 + i)
            rows, acts = [obs], []
            for _ in range(12):
                acts.append(p.act(obs))
                obs = env.step(acts[-1])[0]
                rows.append(obs)
            self.assertEqual(np.stack(acts).tobytes(), a["actions"].tobytes())
            self.assertEqual(np.stack(rows).tobytes(), a["obs"].tobytes())
            self.assertEqual(env.get_state(), a["state"])
        with self.assertRaisesRegex(ValueError, "not both"):
            playground.rollout(starts, [np.zeros((2, 8))] * 3, policy=p)
        with self.assertRaisesRegex(ValueError, "3 states but 1 goals"):
            playground.rollout(starts, policy=p, goals=goals[:1])
        with self.assertRaises(TypeError):
            playground.rollout(starts, policy="lmp")

    def test_bad_input(self):
        with self.assertRaisesRegex(ValueError, "no such run directory"):
            playground.load_policy("/nonexistent/run")
        with self.assertRaises(RuntimeError):  # a directory that is not a run: the C++ message
            playground.load_policy(TMP.name)
        p = playground.load_policy(RUNS["gcbc"])
        with self.assertRaisesRegex(RuntimeError, "reset"):
            p.act(np.zeros(22))
        with self.assertRaisesRegex(ValueError, r"goal must have shape \(22,\)"):
            p.reset(goal=np.zeros(19))
        p.reset(goal=np.zeros(22), seed=1)
        with self.assertRaisesRegex(ValueError, r"obs\[5\] is nan"):
            p.act(np.where(np.arange(22) == 5, np.nan, 0.0))
        with self.assertRaisesRegex(ValueError, "grasp_lift"):
            p.reset(task="fly")


if __name__ == "__main__":
    unittest.main()
