#!/usr/bin/python3
"""Does a goal-conditioned play model key its action on objects the window does not touch?

  context_probe.py MODEL_DIR PLAY.h5 EXPERT.h5 [--split val]

Takes every play state where the gripper hovers above the open sliding door's handle (door open
more than 0.8, within 4 cm of (0.24, 0.05) m in x/y, above 0.85 m) and the door closes within the
next 96 steps: the moment before close_sliding's descent, where the failing policies hover. For
those states it prints the model's expected target minus the end effector (mm, x/y/z; LMP: the
proposal's mean plan) with
  - the recorded goal 60 steps ahead (what the model was trained on),
  - the goal of the split's first close_sliding demo instead,
  - the objects the door closing does not involve (block, drawer, buttons, lamps) set, in the
    state and the goal alike, to that demo's start values — one object at a time and all at once.
A model that acts on the door and the goal alone moves its expected target little when the
untouched objects change. The recorded targets' mean is printed for reference.
Reads the model through benchmarks/pg_models.py (the C++ networks in torch.nn).
"""
import argparse
import os
import sys

import h5py
import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pg_models as pm  # noqa: E402


def full_state(g):
    return np.concatenate([g["obs/state"][()], g["obs/lights"][()].astype(np.float64)], -1)


def text(x):
    return x.decode() if isinstance(x, bytes) else x


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("model")
    ap.add_argument("play")
    ap.add_argument("expert")
    ap.add_argument("--split", default="val")
    a = ap.parse_args()
    net, spec = pm.load(a.model)
    net.eval()
    c = spec["config"]
    if spec["method"] not in ("gcbc", "lmp"):
        print("context_probe: error: %s: a gcbc or lmp model is needed" % a.model, file=sys.stderr)
        return 2
    lo, hi = np.array(spec["action_lo"]), np.array(spec["action_hi"])
    e = h5py.File(a.expert, "r")
    split = [text(n) for n in e["mask/" + a.split][()]]
    demos = [n for n in split if text(e["data/" + n].attrs["task"]) == "close_sliding"]
    if not demos:
        print("context_probe: error: %s: no close_sliding demo in split %s" % (a.expert, a.split), file=sys.stderr)
        return 2
    demo = full_state(e["data/" + demos[0]])
    ev_start, ev_goal = demo[0], demo[-1]
    f = h5py.File(a.play, "r")
    S, G, A = [], [], []
    for k in f["data"]:
        s = full_state(f["data/" + k])
        act = f["data/" + k]["actions"][()]
        for t in range(len(s) - 100):
            ee = s[t, :3]
            if (s[t, 14] > 0.8 and np.hypot(ee[0] - 0.24, ee[1] - 0.05) < 0.04 and ee[2] > 0.85
                    and s[t:t + 96, 14].min() < 0.2):
                S.append(s[t])
                G.append(s[t + 60])
                A.append(act[t])
    if not S:
        print("context_probe: error: %s: no hover state before a door closing" % a.play, file=sys.stderr)
        return 2
    S, G, A = map(np.array, (S, G, A))

    def expected(states, goals):
        with torch.no_grad():
            st = pm.featurize(torch.tensor(states, dtype=torch.float32).unsqueeze(1), c)
            gt = pm.featurize(torch.tensor(goals, dtype=torch.float32).unsqueeze(1), c)
            feats = net.features(st)
            g = net.goal(net.features(gt)[:, 0])
            z = net.propose(feats[:, 0], g)[0] if spec["method"] == "lmp" else None
            (logits, means, _), _ = net.policy(net.policy_input(feats, g, z, None))
            x = (torch.softmax(logits, -1) * means).sum(-1)[:, 0].double().numpy()
        return lo + (np.clip(x, -1, 1) + 1) * 0.5 * (hi - lo)

    def row(name, states, goals):
        d = 1000 * (expected(states, goals)[:, :3] - states[:, :3]).mean(0)
        print("  %-44s %7.1f %7.1f %7.1f" % (name, d[0], d[1], d[2]))

    rec = 1000 * (A[:, :3] - S[:, :3]).mean(0)
    print("%s on %s: %d hover states before the door closes; mean target - ee (mm, x y z)" % (a.model, a.play, len(S)))
    print("  %-44s %7.1f %7.1f %7.1f" % ("recorded targets", rec[0], rec[1], rec[2]))
    row("model, recorded goal", S, G)
    row("model, the demo's goal", S, np.repeat(ev_goal[None], len(S), 0))
    groups = [("block", slice(8, 14)), ("drawer", slice(15, 16)), ("buttons", slice(16, 19)), ("lamps", slice(19, 22))]
    S_all, G_all = S.copy(), G.copy()
    for name, sl in groups:
        S2, G2 = S.copy(), G.copy()
        S2[:, sl] = ev_start[sl]
        G2[:, sl] = ev_start[sl]
        S_all[:, sl] = ev_start[sl]
        G_all[:, sl] = ev_start[sl]
        row("model, recorded goal, %s as in the demo" % name, S2, G2)
    row("model, recorded goal, all four as in the demo", S_all, G_all)
    return 0


if __name__ == "__main__":
    sys.exit(main())
