#!/usr/bin/env bash
# Regenerates tests/golden/hashes.txt from the fixed action files. A change to the hashes needs
# its reason in the commit message (a physics change, an asset change, a new toolchain).
# Usage: scripts/regen_golden.sh [build-dir]   (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
sim=$(realpath "$build/pg-sim")
g=tests/golden
[ -f $g/tour.csv ] || "$sim" --script tour --write-actions $g/tour.csv > /dev/null
[ -f $g/random.csv ] || python3 $g/make_actions.py
out=$g/hashes.txt.tmp
{
  echo "# Golden final state hashes of pg-sim runs: <name> <hash> <pg-sim arguments>."
  echo "# Regenerate with scripts/regen_golden.sh and give the reason in the commit message."
  echo "# compiler: $(${CXX:-c++} --version | head -n1)"
  echo "# arch: $(uname -m)"
  echo "# bullet: $(pkg-config --modversion bullet-float64)"
  while read -r name args; do
    [ -z "$name" ] && continue
    # shellcheck disable=SC2086
    h=$(cd $g && "$sim" $args 2>/dev/null | tail -n1 | sed 's/^state-hash: //')
    echo "$name $h $args"
  done <<'RUNS'
tour --actions tour.csv
tour_perturbed --actions tour.csv --perturb-ee 0.1 --seed 3
random --actions random.csv
walk --actions walk.csv
walk_short --actions walk.csv --steps 100
script_grasp --script grasp
RUNS
} > $out
mv $out $g/hashes.txt
cat $g/hashes.txt
