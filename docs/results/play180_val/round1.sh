#!/usr/bin/env bash
# Round 1 (validation only): the main job's LMP and GCBC on 180 min of the new default play.
cd /work/main
while [ ! -f runs/seeds/lmp_s3/done ] || [ ! -f runs/seeds/gcbc_s3/done ]; do sleep 10; done
tr() { build/pg-train --method $1 --data /tmp/exp/play180.h5 --steps 15000 --seed 1 --threads 1 --checkpoint-every 2500 --out runs/exp/$1_p180 --val-data runs/main/expert.h5 --val-every 2500 --val-per-task 5 > runs/exp/$1_p180.log 2>&1 && touch runs/exp/$1_p180/done; }
tr lmp & tr gcbc & wait
