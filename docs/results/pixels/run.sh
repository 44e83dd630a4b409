#!/bin/bash
# Pixel-observation models (nice 19: they use what the main run leaves idle).
set -e
B=../../build
[ -f play30_rgb.h5 ] || $B/pg-render ../full/ablation/play_30.h5 --size 128 --threads 2 --out play30_rgb.h5
[ -f expert_small.h5 ] || $B/pg-collect expert --demos 10 --val 1 --test 1 --seed 7 --threads 2 --out expert_small.h5
[ -f expert_small_rgb.h5 ] || $B/pg-render expert_small.h5 --size 128 --threads 2 --out expert_small_rgb.h5
for m in gcbc lmp; do
  if [ ! -f ${m}_rgb/done ]; then
    if [ -f ${m}_rgb/config.json ]; then $B/pg-train --resume ${m}_rgb; else
    $B/pg-train --method $m --obs rgb --data play30_rgb.h5 --steps 200 --seed 1 --threads 1 --config rgb_play.json --checkpoint-every 50 --out ${m}_rgb; fi
    touch ${m}_rgb/done
  fi
done
if [ ! -f bc_rgb/done ]; then
  if [ -f bc_rgb/config.json ]; then $B/pg-train --resume bc_rgb; else
  $B/pg-train --method bc --obs rgb --data expert_small_rgb.h5 --steps 20 --seed 1 --threads 1 --config rgb_bc.json --checkpoint-every 10 --out bc_rgb; fi
  touch bc_rgb/done
fi
echo pixels trained
