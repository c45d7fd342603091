#!/usr/bin/env bash
# May the tilting box tilt ten times faster than the Code? (issue 33: "a faster rate only where a
# study shows it gives the same angle"). The Code's 0.3 deg/s (experiments/tilt-box.toml) against
# 3 deg/s (experiments/tilt-box-fast.toml), same material (0.7, 0.6), seeds 1-5 each (SEEDS; 1-3 until 2026-12-22 ~17:00, below).
#   scripts/studies/tilt_rate_study.sh            # runs to runs/tilt-rate/, resumes, skips finished
#   python3 scripts/studies/tilt_rate_table.py runs/tilt-rate
# The rule, fixed 2026-12-22 before the study's second seeds ran (seed 1 of each rate existed:
# 49.67 deg at 0.3 deg/s, 49.50 at 3 deg/s): the fast rate may stand in for the Code's where the
# 90 % confidence interval of the difference of mean slide angles (fast - Code, Welch) lies inside
# +-0.5 deg (two one-sided tests at 5 %); otherwise it may not, and the Code's rate is used.
# Changed 2026-12-22 ~17:00 UTC, before any result of seeds 2 and up at either rate existed (only
# seed 1 of each had been seen, as above): the test is PAIRED by seed and the study has SEEDS 1-5.
# Why: the two files differ only in the tilt (rate, its phase's length, the snapshot interval), so a
# seed gives both rates the same bed at the tilt's start, bit for bit (seed 1: kinetic energy then
# 0.08746550314627727 J in both runs); the bed's scatter (the slide angle's replicate sd is 0.75 deg
# at 3 deg/s over the valley study's 30 runs, results/design/) is shared, and the unpaired test
# counts it as noise: with 3 seeds a rate its 90 % interval would be some +-1.3 deg wide even with
# no difference, so it could never show +-0.5. Now: d_s = fast - Code for each seed s, the 90 %
# interval d_mean +- t(0.95, n-1) sd_d / sqrt(n) inside +-0.5 deg (margin and level unchanged). The
# table reports the earlier unpaired (Welch) result beside it.
set -uo pipefail
cd "$(dirname "$0")/../.."
BIN=${BIN:-build/cargoslip}
OUT=${TILT_RATE_OUT:-runs/tilt-rate}
THREADS=${THREADS:-1}
SEEDS=${SEEDS:-"1 2 3 4 5"}
mkdir -p "$OUT"
# Seed 1 of each rate ran before this script (results/tilt/): their summaries stand for those runs.
for exp in tilt-box-fast tilt-box; do
  d="$OUT/$exp-mus0.7-mur0.6-seed1"
  [ -f "results/tilt/$exp-mus0.7-mur0.6-seed1/summary.json" ] && [ ! -f "$d/summary.json" ] &&
    mkdir -p "$d" && cp "results/tilt/$exp-mus0.7-mur0.6-seed1/summary.json" "$d/"
done
for seed in $SEEDS; do
  for exp in tilt-box-fast tilt-box; do
    dir="$OUT/$exp-mus0.7-mur0.6-seed$seed"
    [ -f "$dir/summary.json" ] && { echo "tilt-rate: $dir done"; continue; }
    resume=()
    [ -f "$dir.partial/checkpoint.h5" ] && resume=(--resume)
    [ ${#resume[@]} -eq 0 ] && [ -d "$dir.partial" ] && rm -rf "$dir.partial"
    echo "tilt-rate: $dir ${resume[*]:-start} ($(date -u +%FT%TZ))"
    "$BIN" tilt "experiments/$exp.toml" --mu-s 0.7 --mu-r 0.6 --seed "$seed" --threads "$THREADS" \
      --checkpoint-every 600 "${resume[@]}" --out "$dir" >> "$dir.log" 2>&1 \
      || { echo "tilt-rate: $dir stopped (exit $?), see $dir.log"; exit 1; }
  done
done
