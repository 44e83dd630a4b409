#!/usr/bin/python3
"""Does a longer demo (a goal farther away) fail more often within a task? Dev-set records of the
play methods at their current settings, split per task at the median demo length.
Run from the project root:  /usr/bin/python3 docs/results/session18/demo_length.py runs/dev40.h5
(runs/dev40.h5: benchmarks/dev_eval.sh makes it; docs/learning.md, eighteenth session)."""
import csv, collections, sys
import h5py, numpy as np
if len(sys.argv) != 2:
    sys.exit(__doc__)
R = 'docs/results/'
MODELS = {  # method: (records files, model names in them): the best weights of each seed
    'Play-LMP (4 seeds)': ([R + 'session16_dev/dev_lmp_gcbccfg_s1/records.csv', R + 'session16_dev/dev_lmp_gcbccfg_s2/records.csv',
                            R + 'session17_dev/dev_r4/records.csv', R + 'session17_dev/dev_r5/records.csv'],
                           {'lmp_gcbccfg_s1', 'lmp_gcbccfg_s2', '/work/exp17/lmp_gcbccfg_s3', '/work/exp17/lmp_gcbccfg_s4'}),
    'Play-GCBC (3 seeds)': ([R + 'session16_dev/dev_eval1/records.csv', R + 'session16_dev/dev_gcbc_seeds/records.csv'],
                            {'/work/main/runs/mj14/models/gcbc_s1', '/work/exp14/gcbc_p360_22k_s2', '/work/exp14/gcbc_p360_22k_s3'}),
}
try:
    data = h5py.File(sys.argv[1], 'r')['data']
except OSError as e:
    sys.exit(f'demo_length.py: error: {sys.argv[1]}: {e}')
length = {k: data[k]['actions'].shape[0] for k in data}
for method, (files, names) in MODELS.items():
    by_task = collections.defaultdict(list)
    seen = set()
    for fn in files:
        for r in csv.DictReader(open(fn)):
            if r['model'] in names:
                seen.add(r['model'])
                by_task[r['task']].append((length[r['demo']], int(r['success'])))
    if seen != names:
        sys.exit(f'demo_length.py: error: models not found in the records: {sorted(names - seen)}')
    print(f'{method}: success % for demos at or under / over the task\'s median length')
    n = np.zeros(4)
    for task, v in by_task.items():
        ls = np.array([x[0] for x in v]); s = np.array([x[1] for x in v]); short = ls <= np.median(ls)
        print(f'  {task:18s} {ls.min():3d}-{ls.max():3d} steps  {100 * s[short].mean():5.1f}  {100 * s[~short].mean():5.1f}')
        n += [s[short].sum(), short.sum(), s[~short].sum(), (~short).sum()]
    print(f'  {"all":18s}              {100 * n[0] / n[1]:5.1f}  {100 * n[2] / n[3]:5.1f}')
