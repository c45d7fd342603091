#!/usr/bin/env bash
# May the tilting box tilt ten times faster than the Code? (issue 33: "a faster rate only where a
# study shows it gives the same angle"). The Code's 0.3 deg/s (experiments/tilt-box.toml) against
# 3 deg/s (experiments/tilt-box-fast.toml), same material (0.7, 0.6), seeds 1-3 each (SEEDS).
#   scripts/studies/tilt_rate_study.sh            # runs to runs/tilt-rate/, resumes, skips finished
#   python3 scripts/studies/tilt_rate_table.py runs/tilt-rate
# The rule, fixed 2026-12-22 before the study's second seeds ran (seed 1 of each rate existed:
# 49.67 deg at 0.3 deg/s, 49.50 at 3 deg/s): the fast rate may stand in for the Code's where the
# 90 % confidence interval of the difference of mean slide angles (fast - Code, Welch) lies inside
# +-0.5 deg (two one-sided tests at 5 %); otherwise it may not, and the Code's rate is used.
set -uo pipefail
cd "$(dirname "$0")/../.."
BIN=${BIN:-build/cargoslip}
OUT=${TILT_RATE_OUT:-runs/tilt-rate}
THREADS=${THREADS:-1}
SEEDS=${SEEDS:-"1 2 3"}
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
