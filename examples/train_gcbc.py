"""Bring your own learner: train a small goal-conditioned policy (GCBC) in PyTorch on a play file
read with playground.Dataset, then evaluate it with playground.evaluate — the paper's protocol and
pg-eval's records, so the numbers compare with the README's tables.

    PYTHONPATH=build/python /usr/bin/python3 examples/train_gcbc.py \
        --play runs/main/play.h5 --tasks runs/main/expert.h5 --steps 3000

Relabelling as in Play-GCBC: a state s_t, a goal s_{t+k} from the same episode (k in [1, 64]),
the action a_t. The MLP regresses the action scaled to [-1, 1] by the action bounds (mean squared
error; the C++ learner's mixture of logistics is not reproduced here).
"""
import argparse
import collections

import numpy as np
import torch

import playground


def load_play(path):
    """The 22-d states (19 + lamps) and actions of every episode."""
    with playground.Dataset(path) as ds:
        eps = [ds[name] for name in ds.episodes]
    return [(np.hstack([e["obs"], e["lights"]]).astype(np.float32), e["actions"].astype(np.float32)) for e in eps]


class GoalPolicy:
    """What playground.evaluate calls: reset(goal, seed) per episode, act(obs) per step."""

    def __init__(self, net, mean, std, lo, hi):
        self.net, self.mean, self.std, self.lo, self.hi = net, mean, std, lo, hi
        self.goal = None

    def reset(self, goal, seed):
        self.goal = goal

    def act(self, obs):
        x = np.concatenate([(obs - self.mean) / self.std, (self.goal - self.mean) / self.std])
        with torch.no_grad():
            y = self.net(torch.as_tensor(x, dtype=torch.float32)[None])[0].numpy().astype(np.float64)
        return self.lo + (np.clip(y, -1, 1) + 1) / 2 * (self.hi - self.lo)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--play", required=True)
    ap.add_argument("--tasks", required=True, help="expert file whose split is evaluated")
    ap.add_argument("--split", default="test")
    ap.add_argument("--steps", type=int, default=3000)
    ap.add_argument("--batch", type=int, default=256)
    ap.add_argument("--horizon", type=int, default=300)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    torch.manual_seed(args.seed)
    rng = np.random.default_rng(args.seed)
    eps = [e for e in load_play(args.play) if len(e[0]) > 1]
    states = np.concatenate([s for s, _ in eps])
    mean, std = states.mean(0), states.std(0) + 1e-3
    lo, hi = playground.make().action_space.low, playground.make().action_space.high
    net = torch.nn.Sequential(torch.nn.Linear(44, 256), torch.nn.ReLU(), torch.nn.Linear(256, 256), torch.nn.ReLU(),
                              torch.nn.Linear(256, 8))
    opt = torch.optim.Adam(net.parameters(), lr=1e-3)
    for step in range(1, args.steps + 1):
        x, y = [], []
        for i in rng.integers(len(eps), size=args.batch):
            s, a = eps[i]
            t = rng.integers(len(s) - 1)
            g = min(len(s) - 1, t + rng.integers(1, 65))
            x.append(np.concatenate([(s[t] - mean) / std, (s[g] - mean) / std]))
            y.append(2 * (a[t] - lo) / (hi - lo) - 1)
        x, y = torch.as_tensor(np.array(x, np.float32)), torch.as_tensor(np.array(y, np.float32))
        loss = torch.nn.functional.mse_loss(net(x), y)
        opt.zero_grad()
        loss.backward()
        opt.step()
        if step % max(1, args.steps // 10) == 0:
            print(f"step {step}: loss {loss.item():.4f}", flush=True)
    policy = GoalPolicy(net, mean.astype(np.float64), std.astype(np.float64), lo, hi)
    records = playground.evaluate(policy, args.tasks, args.split, horizon=args.horizon, threads=args.threads)
    per_task = collections.defaultdict(list)
    for r in records:
        per_task[r["task"]].append(r["success"])
    for task, s in per_task.items():
        print(f"{task:20s} {100 * np.mean(s):5.1f}%")
    print(f"mean over {len(per_task)} tasks: {100 * np.mean([np.mean(s) for s in per_task.values()]):.1f}%")


if __name__ == "__main__":
    main()
