"""playground.Dataset: a sealed file read through the C++ reader equals h5py's reading of it; its
stored states re-simulate exactly through playground.rollout; damaged files raise, never crash."""
import os
import shutil
import subprocess
import tempfile
import unittest

import h5py
import numpy as np

import playground

TINY = os.path.join(os.environ.get("PG_SOURCE_DIR", "."), "tests", "data", "tiny_play.h5")  # synthetic states
COLLECT = os.environ.get("PG_COLLECT_EXE", "pg-collect")


def setUpModule():
    """Real data: 0.2 minutes of play and one expert demo per task (pg-collect, ~8 s)."""
    global TMP, PLAY, EXPERT
    TMP = tempfile.TemporaryDirectory()
    PLAY, EXPERT = os.path.join(TMP.name, "play.h5"), os.path.join(TMP.name, "expert.h5")
    for args in (["play", "--minutes", "0.2", "--out", PLAY], ["expert", "--demos", "1", "--val", "0", "--test", "0",
                                                                "--out", EXPERT]):
        subprocess.run([COLLECT] + args + ["--seed", "1", "--threads", "2"], check=True, stdout=subprocess.DEVNULL,
                       stderr=subprocess.PIPE)


def tearDownModule():
    TMP.cleanup()


def attr_str(v):
    return v.decode() if isinstance(v, bytes) else str(v)


class DatasetTest(unittest.TestCase):
    def test_equal_to_h5py(self):
        for path in (TINY, PLAY, EXPERT):
            with self.subTest(path=path):
                self.check_equal_to_h5py(path)

    def check_equal_to_h5py(self, path):
        ds = playground.Dataset(path)
        with h5py.File(path, "r") as f:
            data = f["data"]
            self.assertEqual(ds.attrs["kind"], attr_str(data.attrs["kind"]))
            self.assertEqual(ds.attrs["env_args"], attr_str(data.attrs["env_args"]))
            self.assertEqual(ds.attrs["total"], int(data.attrs["total"]))
            self.assertEqual(ds.attrs["seed"], int(data.attrs["seed"]))
            self.assertEqual(ds.attrs["model_hash"], attr_str(data.attrs["model_hash"]))
            self.assertEqual(ds.attrs["obs_names"], [attr_str(x) for x in data.attrs["obs_names"]])
            self.assertEqual(ds.total, int(data.attrs["total"]))
            self.assertEqual(sorted(ds.episodes), sorted(data.keys()))
            self.assertEqual(sorted(ds.masks), sorted(f["mask"].keys()))
            for split in ds.masks:
                self.assertEqual(ds.masks[split], [attr_str(x) for x in f["mask"][split][:]])
            for name in ds.episodes:
                ep, h = ds[name], data[name]
                self.assertEqual(ep["name"], name)
                self.assertEqual(ep["num_samples"], int(h.attrs["num_samples"]))
                self.assertEqual(ep["seed"], int(h.attrs["seed"]))
                self.assertEqual(ep["task"], attr_str(h.attrs["task"]) if "task" in h.attrs else None)
                for key, path in [("actions", "actions"), ("obs", "obs/state"), ("next_obs", "next_obs/state"),
                                  ("lights", "obs/lights"), ("rewards", "rewards"), ("dones", "dones"),
                                  ("keyframe_steps", "states/keyframe_steps")]:
                    want = h[path][:]
                    self.assertEqual(ep[key].dtype, want.dtype, key)
                    self.assertEqual(ep[key].shape, want.shape, key)
                    self.assertEqual(ep[key].tobytes(), want.tobytes(), key)
                raw, off = h["states/bytes"][:], h["states/offsets"][:]
                self.assertEqual(ep["keyframes"], [raw[off[k]:off[k + 1]].tobytes() for k in range(len(off) - 1)])
                self.assertNotIn("rgb", ep)
        self.assertEqual(len(ds), len(ds.episodes))
        self.assertEqual(list(ds), ds.episodes)
        self.assertIn(ds.episodes[0], ds)
        self.assertEqual(ds[-1]["name"], ds.episodes[-1])
        self.assertIn(ds.attrs["kind"], repr(ds))

    def test_stored_states_resimulate_exactly(self):
        eps = []
        for path in (PLAY, EXPERT):
            with playground.Dataset(path) as ds:
                eps += [ds[n] for n in ds.episodes]
        r = playground.rollout([e["keyframes"][0] for e in eps], [e["actions"] for e in eps], threads=2)
        for e, out in zip(eps, r):
            self.assertEqual(e["keyframe_steps"][-1], e["num_samples"])
            self.assertEqual(out["state"], e["keyframes"][-1])
            np.testing.assert_array_equal(out["obs"][:-1, :19], e["obs"])
            np.testing.assert_array_equal(out["obs"][1:, :19], e["next_obs"])
            np.testing.assert_array_equal(out["obs"][:-1, 19:], e["lights"])

    def test_bad_files_raise(self):
        with self.assertRaisesRegex(ValueError, "no such file"):
            playground.Dataset("/nonexistent/x.h5")
        tmp = tempfile.mkdtemp()
        try:
            # A flipped byte inside the sealed part: the seal refuses it before HDF5 parses it.
            damaged = os.path.join(tmp, "damaged.h5")
            shutil.copy(TINY, damaged)
            with open(damaged, "r+b") as f:
                f.seek(os.path.getsize(damaged) // 2)
                b = f.read(1)
                f.seek(-1, 1)
                f.write(bytes([b[0] ^ 0xFF]))
            with self.assertRaisesRegex(RuntimeError, "damaged.h5"):
                playground.Dataset(damaged)
            # Truncated, and not HDF5 at all.
            short = os.path.join(tmp, "short.h5")
            with open(TINY, "rb") as f, open(short, "wb") as g:
                g.write(f.read(3000))
            with self.assertRaisesRegex(RuntimeError, "short.h5"):
                playground.Dataset(short)
            text = os.path.join(tmp, "text.h5")
            with open(text, "w") as f:
                f.write("hello\n")
            with self.assertRaisesRegex(RuntimeError, "text.h5"):
                playground.Dataset(text)
        finally:
            shutil.rmtree(tmp)
        ds = playground.Dataset(TINY)
        with self.assertRaisesRegex(KeyError, "no such episode"):
            ds["demo_99"]
        with self.assertRaises(IndexError):
            ds[99]
        with self.assertRaises(TypeError):
            ds[1.5]
        ds.close()
        with self.assertRaisesRegex(RuntimeError, "closed"):
            ds.episodes

    def test_windows(self):
        with playground.Dataset(PLAY) as ds:
            ep = ds[0]
        w = playground.windows(ep, 32, stride=10)
        n = ep["num_samples"]
        self.assertEqual(w["states"].shape, (len(range(0, n - 32, 10)), 32, 22))
        self.assertEqual(w["actions"].shape[1:], (32, 8))
        k = 3
        t = w["starts"][k]
        np.testing.assert_array_equal(w["states"][k][:, :19], ep["obs"][t:t + 32])
        np.testing.assert_array_equal(w["states"][k][:, 19:], ep["lights"][t:t + 32])
        np.testing.assert_array_equal(w["actions"][k], ep["actions"][t:t + 32])
        np.testing.assert_array_equal(w["goals"][k][:19], ep["obs"][t + 32])
        self.assertEqual(len(playground.windows(ep, n)["starts"]), 0)
        with self.assertRaises(ValueError):
            playground.windows(ep, 0)

    def test_import_h5(self):
        """A file edited with h5py is unsealed: refused until imported, then read as before."""
        tmp = tempfile.mkdtemp()
        try:
            edited, sealed = os.path.join(tmp, "edited.h5"), os.path.join(tmp, "sealed.h5")
            shutil.copy(PLAY, edited)
            with h5py.File(edited, "r+") as f:
                f["data"].attrs["git"] = "edited"
            with self.assertRaisesRegex(RuntimeError, "edited.h5"):
                playground.Dataset(edited)
            playground.import_h5(edited, sealed)
            with playground.Dataset(sealed) as ds, playground.Dataset(PLAY) as orig:
                self.assertEqual(ds.attrs["git"], "edited")
                self.assertEqual(ds.episodes, orig.episodes)
                a, b = ds[0], orig[0]
                self.assertEqual(a["actions"].tobytes(), b["actions"].tobytes())
                self.assertEqual(a["keyframes"], b["keyframes"])
            with open(edited, "r+b") as f:  # damage inside HDF5's own structures
                f.seek(600)
                f.write(b"\xff" * 64)
            with self.assertRaisesRegex(RuntimeError, "edited.h5"):
                playground.import_h5(edited, os.path.join(tmp, "again.h5"))
            with self.assertRaisesRegex(ValueError, "no such file"):
                playground.import_h5(os.path.join(tmp, "none.h5"), sealed)
        finally:
            shutil.rmtree(tmp)

    def test_demo_reset_option(self):
        """The evaluation protocol's instance: a demo's own actions from its start succeed (the
        checker accepts its ground truth) and end in its final state."""
        env = playground.make(max_episode_steps=1000)
        with playground.Dataset(EXPERT) as ds:
            names = ds.episodes
            self.assertEqual(len(names), 18)
            for name in names:
                ep = ds[name]
                obs, info = env.reset(options={"demo": (ds, name)})
                self.assertEqual(info["task"], ep["task"])
                np.testing.assert_array_equal(obs[:19], ep["obs"][0])
                self.assertEqual(env.get_state(), ep["keyframes"][0])
                steps = [env.step(a) for a in ep["actions"]]
                self.assertTrue(any(s[4]["success"] for s in steps), name)
                self.assertEqual(env.get_state(), ep["keyframes"][-1])
                self.assertEqual(env.goal.tobytes(), steps[-1][0].tobytes())  # the goal is the final state
        # By file name; a task Env refuses another task's demo.
        obs, info = playground.make().reset(options={"demo": (EXPERT, names[0])})
        with self.assertRaisesRegex(ValueError, "is a demo of"):
            playground.make("push_blue").reset(options={"demo": (EXPERT, names[0])})
        with self.assertRaisesRegex(ValueError, "exclude"):
            env.reset(options={"demo": (EXPERT, names[0]), "state": env.get_state()})


if __name__ == "__main__":
    unittest.main()
