"""examples/train_gcbc.py runs end to end (a few updates, short rollouts) and prints its table."""
import os
import subprocess
import sys
import tempfile
import unittest

SOURCE = os.environ.get("PG_SOURCE_DIR", ".")
COLLECT = os.environ.get("PG_COLLECT_EXE", "pg-collect")


class ExampleTest(unittest.TestCase):
    def test_train_gcbc_example(self):
        with tempfile.TemporaryDirectory() as tmp:
            play, expert = os.path.join(tmp, "play.h5"), os.path.join(tmp, "expert.h5")
            for args in (["play", "--minutes", "0.3", "--out", play],
                         ["expert", "--demos", "1", "--val", "0", "--test", "1", "--out", expert]):
                subprocess.run([COLLECT] + args + ["--seed", "1", "--threads", "2"], check=True,
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
            r = subprocess.run([sys.executable, os.path.join(SOURCE, "examples", "train_gcbc.py"), "--play", play,
                                "--tasks", expert, "--steps", "20", "--batch", "32", "--horizon", "5"],
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("step 20: loss", r.stdout)
            self.assertRegex(r.stdout, r"mean over 18 tasks: \d+\.\d%")


if __name__ == "__main__":
    unittest.main()
