#!/usr/bin/env bash
# Round 2 (validation): LMP seeds 2 and 3 on 180 min of the new default play (as round 1).
cd /work/main
tr() { build/pg-train --method lmp --data /tmp/exp/play180.h5 --steps 15000 --seed $1 --threads 1 --checkpoint-every 2500 --out runs/exp/lmp_p180_s$1 --val-data runs/main/expert.h5 --val-every 2500 --val-per-task 5 > runs/exp/lmp_p180_s$1.log 2>&1 && touch runs/exp/lmp_p180_s$1/done; }
tr 2 &
while [ ! -f runs/exp/lmp_p180/done ]; do sleep 10; done
tr 3 &
wait
