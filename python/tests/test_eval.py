"""playground.evaluate: pg-eval's protocol and records — the same records as pg-eval for the
built-in replay and for a trained model, the same for 1 and 2 threads, bad input raising."""
import csv
import os
import subprocess
import tempfile
import unittest

import playground

SOURCE = os.environ.get("PG_SOURCE_DIR", ".")
TINY = os.path.join(SOURCE, "tests", "data", "tiny_play.h5")
COLLECT = os.environ.get("PG_COLLECT_EXE", "pg-collect")
TRAIN = os.environ.get("PG_TRAIN_EXE", "pg-train")
EVAL = os.environ.get("PG_EVAL_EXE", "pg-eval")
TINY_CONFIG = ('{"kappa_low": 8, "kappa_high": 16, "batch": 16, "policy_hidden": 32, "policy_layers": 1, '
               '"mixtures": 3, "lr": 0.003, "log_every": 10, "val_every": 50, "val_batches": 1, "image_embed": 8, '
               '"cosine": 0, "state_noise": 0.0, "policy_frames": 7}')


def run(args):
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)


def setUpModule():
    """One expert demo per task in train and test (~8 s) and a tiny GCBC model (~2 s)."""
    global TMP, EXPERT, GCBC
    TMP = tempfile.TemporaryDirectory()
    EXPERT, GCBC = os.path.join(TMP.name, "expert.h5"), os.path.join(TMP.name, "gcbc")
    run([COLLECT, "expert", "--demos", "1", "--val", "0", "--test", "1", "--seed", "2", "--threads", "2",
         "--out", EXPERT])
    cfg = os.path.join(TMP.name, "tiny.json")
    with open(cfg, "w") as f:
        f.write(TINY_CONFIG)
    run([TRAIN, "--method", "gcbc", "--data", TINY, "--steps", "30", "--seed", "1", "--threads", "1", "--config", cfg,
         "--out", GCBC])


def tearDownModule():
    TMP.cleanup()


def pg_eval(model, extra):
    out = os.path.join(TMP.name, "eval_" + os.path.basename(model).replace(":", "_"))
    run([EVAL, "--models", model, "--tasks", EXPERT, "--split", "test", "--threads", "2", "--out", out] + extra)
    with open(os.path.join(out, "records.csv"), newline="") as f:
        return list(csv.DictReader(f))


def as_csv(r):
    """The string fields of a record in records.csv's spelling (hash in hex, flags 0/1)."""
    return {"task": r["task"], "demo": r["demo"], "success": str(int(r["success"])),
            "success_end": str(int(r["success_end"])), "final_hash": f"{r['final_hash']:016x}"}


class EvaluateTest(unittest.TestCase):
    def compare(self, ours, theirs):
        self.assertEqual(len(ours), len(theirs))
        for a, b in zip(ours, theirs):
            for k, v in as_csv(a).items():
                self.assertEqual(v, b[k], k)
            for k in ("job", "demo_index", "seed", "first_success", "steps", "perturb_redraws"):
                self.assertEqual(a[k], int(b[k]), k)
            self.assertEqual(a["perturb_m"], float(b["perturb_m"]))

    def test_replay_succeeds_everywhere_as_in_pg_eval(self):
        ours = playground.evaluate("builtin:replay", EXPERT, "test", threads=2)
        self.assertEqual(len(ours), 18)
        self.assertTrue(all(r["success"] for r in ours), [r["task"] for r in ours if not r["success"]])
        self.assertEqual([r["task"] for r in ours], playground.task_names())
        self.compare(ours, pg_eval("builtin:replay", []))

    def test_trained_model_records_equal_pg_eval(self):
        ours = playground.evaluate(GCBC, EXPERT, "test", horizon=20, levels=[0.0, 0.05], threads=2)
        self.assertEqual(len(ours), 36)
        self.compare(ours, pg_eval(GCBC, ["--horizon", "20", "--levels", "0", "0.05"]))
        # A loaded policy and one thread: the same records.
        p = playground.load_policy(GCBC, threads=1)
        again = playground.evaluate(p, EXPERT, "test", horizon=20, levels=[0.0, 0.05], threads=1)
        self.assertEqual([r["final_hash"] for r in again], [r["final_hash"] for r in ours])

    def test_env_reproduces_a_perturbed_record(self):
        """reset(seed=record seed, options={demo, perturb}) + the demo's actions = pg-robustness's
        builtin:replay rollout at that level (same perturbation, same final state)."""
        records = playground.evaluate("builtin:replay", EXPERT, "test", levels=[0.05], threads=2)
        env = playground.make(max_episode_steps=1000)
        with playground.Dataset(EXPERT) as ds:
            for r in records[:4]:
                obs, info = env.reset(seed=r["seed"], options={"demo": (ds, r["demo"]), "perturb": 0.05})
                self.assertEqual(info["perturb"]["redraws"], r["perturb_redraws"])
                self.assertEqual(info["perturb"]["achieved_m"], r["perturb_achieved_m"])
                successes = [env.step(a)[4]["success"] for a in ds[r["demo"]]["actions"]]
                self.assertEqual(env.state_hash(), r["final_hash"], r["task"])
                self.assertEqual(any(successes), r["success"])

    def test_python_policy(self):
        def hold(obs):
            return obs[:8]

        one = playground.evaluate(hold, EXPERT, "test", horizon=10, threads=1)
        two = playground.evaluate(hold, EXPERT, "test", horizon=10, threads=2)
        self.assertEqual([r["final_hash"] for r in one], [r["final_hash"] for r in two])
        self.assertEqual(one[0]["method"], "python")

    def test_bad_input(self):
        with self.assertRaisesRegex(RuntimeError, "split"):
            playground.evaluate("builtin:replay", EXPERT, "val")
        with self.assertRaisesRegex(RuntimeError, "builtin:nope"):
            playground.evaluate("builtin:nope", EXPERT)
        with self.assertRaisesRegex(ValueError, "levels"):
            playground.evaluate("builtin:random", EXPERT, levels=[-1])
        with self.assertRaisesRegex(ValueError, "no such run directory"):
            playground.evaluate(os.path.join(TMP.name, "none"), EXPERT)
        with self.assertRaises(RuntimeError):
            playground.evaluate("builtin:random", TINY)  # not an expert set


if __name__ == "__main__":
    unittest.main()
