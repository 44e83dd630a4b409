#!/usr/bin/python3
"""Offline probes of a trained model on an expert set's held-out demos (the ladder's extra figures).

  offline_probe.py MODEL_DIR EXPERT.h5 [--split val] [--samples 8]

For every demo step of the split (bc: the model's own task; other methods: all 18 tasks):
  direction cosine  mean cosine between (sampled target - ee) and (recorded target - ee), xyz,
                    over steps where the recorded target moves >= 2 mm from the pose (random: 0)
  mode error        mm between the mixture's mode (most probable component's mean) and the record
goal-conditioned models (lmp, gcbc) also:
  goal swap         mm the expected target moves when the demo's goal is replaced by another
                    task's demo goal, against the expected target's own error (mm): conditioning
                    on the goal must move the target by far more than its error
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

TASKS = ["grasp_lift", "grasp_upright", "grasp_flat", "open_sliding", "close_sliding", "open_drawer",
         "close_drawer", "sweep_object", "knock_object", "push_red", "push_green", "push_blue",
         "rotate_left", "rotate_right", "sweep_left", "sweep_right", "put_into_shelf", "pull_out_of_shelf"]


def names(f, key):
    return [n.decode() if isinstance(n, bytes) else n for n in f[key][()]]


def dist_params(net, c, spec, feats, goal, task_id):
    """Mixture (logits, means, log_scales) per step: [T, 8, K] each."""
    method = spec["method"]
    g = z = task = None
    if method in ("lmp", "gcbc"):
        g = net.goal(goal)
    if method == "lmp":
        mu, _ = net.propose(feats[:, 0], g)
        z = mu
    if method == "mtbc":
        task = torch.tensor([task_id])
    (logits, means, ls), _ = net.policy(net.policy_input(feats, g, z, task))
    return logits[0], means[0], ls[0].clamp_min(c["log_scale_min"])


def to_action(x, lo, hi):
    return lo + (np.clip(x, -1, 1) + 1) * 0.5 * (hi - lo)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("model")
    ap.add_argument("expert")
    ap.add_argument("--split", default="val")
    ap.add_argument("--samples", type=int, default=8)
    a = ap.parse_args()
    rng = np.random.default_rng(0)
    f = h5py.File(a.expert, "r")
    split = set(names(f, "mask/" + a.split))
    single = os.path.exists(os.path.join(a.model, "model.json"))
    cos, mode_err, shift, own = [], [], [], []
    demos = {t: [n for n in names(f, "mask/task_" + t) if n in split] for t in TASKS}
    for ti, t in enumerate(TASKS):
        mdir = a.model if single else os.path.join(a.model, t)
        if not os.path.exists(os.path.join(mdir, "model.json")):
            continue
        net, spec = pm.load(mdir)
        net.eval()
        c = spec["config"]
        if spec["method"] == "bc" and spec["task"] != t:
            continue
        lo, hi = np.array(spec["action_lo"]), np.array(spec["action_hi"])
        for di, n in enumerate(demos[t]):
            g = f["data/" + n]
            s = np.concatenate([g["obs/state"][()], g["obs/lights"][()].astype(np.float64)], -1)
            act = g["actions"][()]
            with torch.no_grad():
                st = pm.featurize(torch.tensor(s, dtype=torch.float32).unsqueeze(0), c)
                feats = net.features(st)
                last = net.features(st[:, -1:])[:, 0]
                T = feats.shape[1]
                logits, means, ls = dist_params(net, c, spec, feats, last, ti)
                k = logits.argmax(-1, keepdim=True)
                mode = to_action(means.gather(-1, k)[..., 0].double().numpy(), lo, hi)
                probs = torch.softmax(logits, -1)
                expect = to_action((probs * means).sum(-1).double().numpy(), lo, hi)
                for _ in range(a.samples):
                    comp = torch.distributions.Categorical(probs=probs).sample().unsqueeze(-1)
                    u = torch.rand(T, 8).clamp(1e-5, 1 - 1e-5)
                    x = means.gather(-1, comp)[..., 0] + torch.exp(ls.gather(-1, comp)[..., 0]) * (u.log() - (1 - u).log())
                    smp = to_action(x.double().numpy(), lo, hi)
                    d_rec = act[:, :3] - s[:, :3]
                    d_smp = smp[:, :3] - s[:, :3]
                    moving = np.linalg.norm(d_rec, axis=1) >= 0.002
                    num = (d_rec * d_smp).sum(1)
                    den = np.linalg.norm(d_rec, axis=1) * np.linalg.norm(d_smp, axis=1) + 1e-12
                    cos.extend((num / den)[moving].tolist())
                mode_err.extend((1000 * np.linalg.norm(mode[:, :3] - act[:, :3], axis=1)).tolist())
                if spec["method"] in ("lmp", "gcbc"):
                    own.extend((1000 * np.linalg.norm(expect[:, :3] - act[:, :3], axis=1)).tolist())
                    other = TASKS[(ti + 1 + rng.integers(17)) % 18]
                    on = demos[other][di % len(demos[other])]
                    og = f["data/" + on]
                    os_ = np.concatenate([og["obs/state"][()][-1:], og["obs/lights"][()][-1:].astype(np.float64)], -1)
                    ofeat = net.features(pm.featurize(torch.tensor(os_, dtype=torch.float32).unsqueeze(0), c))[:, 0]
                    l2, m2, _ = dist_params(net, c, spec, feats, ofeat, ti)
                    e2 = to_action((torch.softmax(l2, -1) * m2).sum(-1).double().numpy(), lo, hi)
                    shift.extend((1000 * np.linalg.norm(e2[:, :3] - expect[:, :3], axis=1)).tolist())
    if not mode_err:
        print("offline_probe: error: no model/demo pairs found", file=sys.stderr)
        return 2
    print(f"{a.model} on {a.expert} ({a.split}): direction cosine {np.mean(cos):.3f} over {len(cos)} sampled moving "
          f"steps; mode error {np.mean(mode_err):.1f} mm (median {np.median(mode_err):.1f})")
    if shift:
        print(f"  goal swap: expected target moves {np.mean(shift):.1f} mm (median {np.median(shift):.1f}) against its "
              f"own error {np.mean(own):.1f} mm (median {np.median(own):.1f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
