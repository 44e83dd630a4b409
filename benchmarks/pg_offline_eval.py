#!/usr/bin/python3
"""Offline check of a trained goal-conditioned model (lmp / gcbc) on held-out play, in Python.

For windows of `kappa` steps from the validation episodes, the goal is the window's last state;
the policy (LMP: z = the proposal mean) runs over the window from a cleared recurrent state and its
most probable bin per action dimension is compared with the recorded action. Baseline: "hold the
current pose" (the action equal to the current end-effector pose and fingers).
Usage: pg_offline_eval.py RUN_DIR DATA.h5 [--windows N] [--kappa K]
"""
import json
import sys

import h5py
import numpy as np
import torch

sys.path.insert(0, __file__.rsplit("/", 1)[0])
import pg_models as pm  # noqa: E402


def main():
    run, data = sys.argv[1], sys.argv[2]
    a = dict(zip(sys.argv[3::2], sys.argv[4::2]))
    n_win, kappa = int(a.get("--windows", 256)), int(a.get("--kappa", 32))
    net, spec = pm.load(run)
    net.eval()
    c = spec["config"]
    lo, hi = np.array(spec["action_lo"]), np.array(spec["action_hi"])
    f = h5py.File(data, "r")
    names = sorted(f["data"].keys(), key=lambda s: int(s.split("_")[1]))
    val = list(f["mask/val"][()]) if "mask/val" in f else [names[-1].encode()]
    rng = np.random.default_rng(1)
    err_pol, err_hold = [], []
    for i in range(n_win):
        ep = f["data"][val[rng.integers(len(val))].decode()]
        n = ep.attrs["num_samples"]
        t = rng.integers(0, n - kappa)
        s = np.concatenate([ep["obs/state"][t:t + kappa], ep["obs/lights"][t:t + kappa]], 1).astype(np.float32)
        act = np.clip(ep["actions"][t:t + kappa - 1], lo, hi)
        with torch.no_grad():
            st = torch.from_numpy(s).unsqueeze(0)
            feats = net.features(st)
            goal = net.goal(feats[:, -1])
            z = net.propose(feats[:, 0], goal)[0] if spec["method"] == "lmp" else None
            m, _ = net.policy(net.policy_input(feats[:, :-1], goal, z))
            p = pm.bin_probs(m, c["bins"], c["log_scale_min"])[0]  # [T, 8, bins]
            x = -1 + 2 * p.argmax(-1).numpy() / (c["bins"] - 1)
        pred = lo + (x + 1) / 2 * (hi - lo)
        # Relative pose dimensions (learning/nets.h): the bin is an offset from the current pose.
        rel = np.array([c.get("relative_pos", 0.0)] * 3 + [c.get("relative_rot", 0.0)] * 3 + [0.0, 0.0])
        r = rel > 0
        pred[:, r] = s[:-1, :8][:, r] + x[:, r] * rel[r]
        if rel[5] > 0:
            pred[:, 5] = (pred[:, 5] + np.pi) % (2 * np.pi) - np.pi
        pred = np.clip(pred, lo, hi)
        err_pol.append(np.abs(pred - act))
        err_hold.append(np.abs(s[:-1, :8] - act))
    ep_, eh = np.concatenate(err_pol), np.concatenate(err_hold)
    names8 = ["ee_x", "ee_y", "ee_z", "roll", "pitch", "yaw", "f_left", "f_right"]
    print(f"{n_win} held-out windows of {kappa} steps; mean |action error| per dimension (m / rad)")
    print("dim       policy    hold-pose")
    for k in range(8):
        print(f"{names8[k]:8s} {ep_[:, k].mean():8.4f}  {eh[:, k].mean():8.4f}")
    print(f"position (mean of x,y,z): policy {ep_[:, :3].mean():.4f} m, hold-pose {eh[:, :3].mean():.4f} m")


if __name__ == "__main__":
    main()
