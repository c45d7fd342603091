#!/usr/bin/env bash
# Which test breaks the default rig's valley (issue 33): the rig and the tilting box at five points
# along the valley of the default rig's calibration, three seeds each.
#   scripts/studies/valley_crossing_run.sh [POINT ...]     POINT = MU_S:MU_R (default: the five below)
# The points (fixed 2026-12-22 before any run, from results/calibration/rig-default/
# result-angles+extras/likelihood_region.csv: the mu_r of least chi2 at each mu_s, inside the 95 %
# region), from the low-mu_s/high-mu_r arm to the high-mu_s/low-mu_r arm:
#   (0.45, 0.90) (0.50, 0.70) (0.60, 0.58) (0.75, 0.55) (0.90, 0.55)
# Each point: `cargoslip rig experiments/rig.toml` (the default rig: four angles and the extras) and
# `cargoslip tilt experiments/tilt-box-fast.toml` (3 deg/s: its angle stands for the Code's 0.3 deg/s
# only once the rate study has shown it; the table says so), seeds 1-3. A finished run (summary.json)
# is skipped, a stopped one resumed from its checkpoint. Runs go to runs/valley/ (VALLEY_OUT), one
# after another, THREADS threads each (default 1), BIN (default build/cargoslip).
# The table: python3 scripts/studies/valley_crossing_table.py runs/valley results/design
set -uo pipefail
cd "$(dirname "$0")/../.."
BIN=${BIN:-build/cargoslip}
OUT=${VALLEY_OUT:-runs/valley}
THREADS=${THREADS:-1}
SEEDS=${SEEDS:-"1 2 3"}
POINTS=(0.45:0.90 0.50:0.70 0.60:0.58 0.75:0.55 0.90:0.55)
[ $# -gt 0 ] && POINTS=("$@")
mkdir -p "$OUT"
run() {  # run KIND EXPERIMENT MU_S MU_R SEED
  local kind=$1 exp=$2 mus=$3 mur=$4 seed=$5
  local dir="$OUT/$kind-mus$mus-mur$mur-seed$seed"
  [ -f "$dir/summary.json" ] && { echo "valley: $dir done"; return 0; }
  local resume=()
  [ -f "$dir.partial/checkpoint.h5" ] && resume=(--resume)
  [ ${#resume[@]} -eq 0 ] && [ -d "$dir.partial" ] && rm -rf "$dir.partial"
  echo "valley: $dir ${resume[*]:-start} ($(date -u +%FT%TZ))"
  local extra=()
  [ "$kind" = rig ] && extra=(--no-snapshots)
  "$BIN" "$kind" "$exp" --mu-s "$mus" --mu-r "$mur" --seed "$seed" --threads "$THREADS" \
    --checkpoint-every 600 "${extra[@]}" "${resume[@]}" --out "$dir" >> "$dir.log" 2>&1 \
    || { echo "valley: $dir stopped (exit $?), see $dir.log"; return 1; }
}
for seed in $SEEDS; do
  for p in "${POINTS[@]}"; do
    IFS=: read -r mus mur <<< "$p"
    run rig experiments/rig.toml "$mus" "$mur" "$seed" || exit 1
    run tilt experiments/tilt-box-fast.toml "$mus" "$mur" "$seed" || exit 1
  done
done
