#!/usr/bin/env bash
# Seeds 2 and 3 of the main job's play methods (same command as scripts/main_job.sh's train_cmd).
cd /work/main
tr() { build/pg-train --method $1 --data runs/main/play.h5 --steps 15000 --seed $2 --threads 1 --checkpoint-every 500 --out runs/seeds/$1_s$2 --val-data runs/main/expert.h5 --val-every 2500 --val-per-task 5 > runs/seeds/$1_s$2.log 2>&1 && touch runs/seeds/$1_s$2/done; }
( tr lmp 2; tr lmp 3 ) &
( tr gcbc 2; tr gcbc 3 ) &
wait
