#!/usr/bin/env python3
"""Writes the fixed golden action files random.csv and walk.csv (tour.csv comes from
`pg-sim --script tour --write-actions`). These are inputs: regenerate only on purpose."""
import math
import os
import random

HERE = os.path.dirname(os.path.abspath(__file__))
LO = [-0.75, -0.60, 0.25, -math.pi / 2, -math.pi / 2, -math.pi, 0.0, 0.0]
HI = [0.60, 0.35, 1.10, math.pi / 2, math.pi / 2, math.pi, 0.045, 0.045]


def write(name, rows):
    with open(os.path.join(HERE, name), "w") as f:
        f.write("# ee_x,ee_y,ee_z,ee_roll,ee_pitch,ee_yaw,finger_left,finger_right\n")
        for r in rows:
            f.write(",".join("%.6f" % v for v in r) + "\n")


rng = random.Random(7)
# Uniform random actions in the bounds, as in the paper's random data.
write("random.csv", [[rng.uniform(l, h) for l, h in zip(LO, HI)] for _ in range(240)])

# A random walk of the gripper over the desk: sweeps the block, taps the desk, opens and closes.
rows, cur = [], [0.0, -0.031, 0.749, 0, 0, 0, 0.04, 0.04]
while len(rows) < 900:
    nxt = [rng.uniform(-0.35, 0.35), rng.uniform(-0.22, 0.08), rng.uniform(0.60, 0.85), 0, 0,
           rng.uniform(-1.6, 1.6), 0, 0]
    nxt[6] = nxt[7] = rng.uniform(0, 0.045)
    n = rng.randint(12, 36)
    for k in range(1, n + 1):
        s = 0.5 - 0.5 * math.cos(math.pi * k / n)
        rows.append([a + s * (b - a) for a, b in zip(cur, nxt)])
    cur = nxt
write("walk.csv", rows[:900])
