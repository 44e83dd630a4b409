#!/usr/bin/python3
# Classify grasp rollouts from policy_trace output: never held / held not lifted / lifted then lost / success
import subprocess, sys, re
model, tasks = sys.argv[1], sys.argv[2].split(',')
env = None
for task in tasks:
    counts = {}
    for i in range(10):
        out = subprocess.run(['build/benchmarks/policy_trace', model, 'runs/main/expert.h5', 'val', task, str(i), '--every', '1'],
                             capture_output=True, text=True).stdout.splitlines()
        head = out[0]
        succ = ' success 1' in head
        rows = []
        for l in out[2:]:
            if '|' not in l: continue
            parts = l.split('|')
            try:
                t = int(parts[0]); a = parts[1].split(); b = parts[2].split()
                meas = float(b[0]); bz = float(b[3]); ez = float(a[2])
                rows.append((t, meas, bz, ez))
            except Exception:
                continue
        z0 = rows[0][2]
        held = [r for r in rows if 40 <= r[1] <= 60]
        lifted = [r for r in rows if r[2] > z0 + 30 and 40 <= r[1] <= 60]
        if succ: k = 'success'
        elif not held: k = 'never_held'
        elif not lifted: k = 'held_not_lifted'
        else:
            k = 'lifted_then_lost' if rows[-1][2] < z0 + 30 or not (40 <= rows[-1][1] <= 60) else 'lifted_not_at_goal'
        counts[k] = counts.get(k, 0) + 1
        print(f'{task} {i} {k} held_steps={len(held)} max_bz={max(r[2] for r in rows)-z0:.0f}mm', file=sys.stderr)
    print(model, task, counts)
