#!/usr/bin/env bash
# The joint calibration on DEM runs (issue 33, acceptance 3): the default rig's four angles and the
# tilting box's slide angle (3 deg/s, experiments/tilt-box-fast.toml) against targets simulated at a
# known truth with seed 9001 (the searches' seeds start at 101), then the rig's angles alone on the
# same run database, so that the two 95 % regions can be compared on the same runs.
#   scripts/studies/joint_dem_run.sh [TRUTH ...]      TRUTH = MU_S:MU_R (default 0.7:0.6 0.45:0.35)
# The table: python3 scripts/studies/joint_dem_table.py results/calibration/joint/*/ (checked on the
# synthetic pair: results/calibration/joint-synthetic/ gives its README's 1.6 % against 2.6 %).
# Per truth, in results/calibration/joint/<mus>-<mur>/: the two measured files (made by `grid
# --point ... --write-measured`, one run each, uncertainty 0.5 deg: the rate study's margin, a choice
# made 2026-12-22 before any of these runs), joint/ and rig-alone/. Every command resumes: the run
# database keeps each finished run and the rig runs' checkpoints, so a killed study asked again
# repeats no finished run (the budget counts those of a stopped attempt). BIN (default build/cargoslip),
# THREADS per run (default 2), BUDGET per calibration (default 30), OUT (default
# results/calibration/joint; a run in progress may work under runs/ and be copied when done).
# Cost on this machine: a rig run ~11 min and a tilt run ~9 min of one core; a joint evaluation is
# both: ~30 evaluations ~ 10 CPU-hours a truth.
# RIG and TILT (default experiments/rig.toml, experiments/tilt-box-fast.toml) name the two
# experiments. A reduced study on the small rig and the CI's tilting box (tried 2026-12-22 to avoid
# the full study's ~20 CPU-hours) cannot run: the CI box (experiments/tilt-box-test.toml, 6 grains of
# 100 mm deep) gave no bulk slide by its rule at the truth (0.7, 0.6), seed 9001, to 75 deg (its
# grains drained over the low rim one by one: 800 -> 416), so it has no target to calibrate against.
set -euo pipefail
cd "$(dirname "$0")/../.."
BIN=${BIN:-build/cargoslip}
THREADS=${THREADS:-2}
BUDGET=${BUDGET:-30}
OUT=${OUT:-results/calibration/joint}
RIG=${RIG:-experiments/rig.toml}
TILT=${TILT:-experiments/tilt-box-fast.toml}
TRUTHS=(0.7:0.6 0.45:0.35)
[ $# -gt 0 ] && TRUTHS=("$@")
for t in "${TRUTHS[@]}"; do
  IFS=: read -r mus mur <<< "$t"
  dir="$OUT/$mus-$mur"
  db="$dir/runs.h5"
  mkdir -p "$dir"
  [ -f "$dir/rig-measured.toml" ] || "$BIN" grid "$RIG" --point "mu_s=$mus,mu_r=$mur" --seed 9001 \
    --uncertainty 0.5 --write-measured "$dir/rig-measured.toml" --db "$db" --out "$dir/point-rig" --threads "$THREADS"
  [ -f "$dir/tilt-measured.toml" ] || "$BIN" grid "$TILT" --point "mu_s=$mus,mu_r=$mur" --seed 9001 \
    --uncertainty 0.5 --write-measured "$dir/tilt-measured.toml" --db "$db" --out "$dir/point-tilt" --threads "$THREADS"
  "$BIN" calibrate "$dir/rig-measured.toml" "$dir/tilt-measured.toml" --targets alpha1,alpha2,beta1,beta2,slide_deg \
    --budget "$BUDGET" --db "$db" --out "$dir/joint" --threads "$THREADS"
  "$BIN" calibrate "$dir/rig-measured.toml" --targets alpha1,alpha2,beta1,beta2 \
    --budget "$BUDGET" --db "$db" --out "$dir/rig-alone" --threads "$THREADS"
done
