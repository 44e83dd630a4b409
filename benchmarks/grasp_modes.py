#!/usr/bin/python3
"""How a model's grasp rollouts end, from benchmarks/policy_trace (its own policy seed), per task:
success / lifted then lost / held, never lifted / never held / lifted, not at the goal.
"Held" = the fingers 40-60 mm apart (the block's 5 cm); "lifted" = held with the block 30 mm above
its start. Run from the project root after building:
  /usr/bin/python3 benchmarks/grasp_modes.py RUN_DIR grasp_flat,grasp_upright,grasp_lift [EXPERT.h5]
One line per rollout goes to stderr, the counts per task to stdout (docs/learning.md, eleventh
session)."""
import subprocess, sys, re
if len(sys.argv) < 3:
    sys.exit(__doc__)
model, tasks = sys.argv[1], sys.argv[2].split(',')
expert = sys.argv[3] if len(sys.argv) > 3 else 'runs/main/expert.h5'
for task in tasks:
    counts = {}
    for i in range(10):
        cmd = ['build/benchmarks/policy_trace', model, expert, 'val', task, str(i), '--every', '1']
        run = subprocess.run(cmd, capture_output=True, text=True)
        if run.returncode != 0 or not run.stdout:
            err = (run.stderr.strip().splitlines() or ['no output'])[-1]
            sys.exit(f"grasp_modes.py: error: {' '.join(cmd)} failed (exit {run.returncode}): {err}")
        out = run.stdout.splitlines()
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
            except (ValueError, IndexError):  # a table line of another shape (a header, a note)
                continue
        if not rows:
            sys.exit(f"grasp_modes.py: error: {' '.join(cmd)}: no step rows in its output (has its format changed?)")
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
