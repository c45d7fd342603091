#!/usr/bin/env bash
# The grain-size ladder's hold runs (issue 28), one after another, each checkpointed and resumed:
#   scripts/studies/hold_ladder_run.sh [RUN ...]        RUN = EXPERIMENT:MU_S:MU_R:SEED[:THREADS]
# e.g.  scripts/studies/hold_ladder_run.sh hold-d150-fastfill:0.7:0.6:1 hold-d150:0.7:0.6:1:2
# Without arguments: the plan below, in order. A run whose folder runs/ladder/<name> holds a
# summary.json is skipped; one with a partial folder is resumed (--resume); a new one is started.
# Every run checkpoints every CHECKPOINT_EVERY s (default 600) of wall clock, so a run killed at any
# point loses at most that much (one killed before its first checkpoint starts again). Logs in runs/ladder/<name>.log. BIN (default build/cargoslip).
# The summaries go into the table with scripts/studies/hold_ladder_table.py runs/ladder/*/summary.json.
set -uo pipefail
cd "$(dirname "$0")/../.."
BIN=${BIN:-build/cargoslip}
EVERY=${CHECKPOINT_EVERY:-600}
OUT=${LADDER_OUT:-runs/ladder}
PLAN=(
  # 150 mm: the fill-rate question first (it decides whether the fast fill may stand in for the
  # paper's rate on the finer rungs), then the material's effect.
  hold-d150-fastfill:0.7:0.6:1 hold-d150:0.7:0.6:1
  hold-d150-fastfill:0.7:0.6:2 hold-d150:0.7:0.6:2
  hold-d150-fastfill:0.7:0.6:3 hold-d150:0.7:0.6:3
  hold-d150-fastfill:0.3:0.1:1 hold-d150-fastfill:0.9:0.9:1
  hold-d150-fastfill:0.3:0.1:2 hold-d150-fastfill:0.9:0.9:2
  hold-d150-fastfill:0.3:0.1:3 hold-d150-fastfill:0.9:0.9:3
  # The two tests written after the first material runs, each with its expected outcome stated in
  # its file before it ran: the walls' friction (0.5) and a smooth roll start (sinusoid).
  hold-d150-fastfill-wall0.5:0.7:0.6:1 hold-d150-fastfill-smooth:0.7:0.6:1
  # The repeat in the tangent frame (EPSD2's stored torque turned into the tangent plane), decided
  # 2026-12-22 by the frame test's stated rule (results/hold/ladder/README.md): the three materials,
  # three seeds each.
  hold-d150-fastfill-tangent:0.9:0.9:1 hold-d150-fastfill-tangent:0.7:0.6:1 hold-d150-fastfill-tangent:0.3:0.1:1
  hold-d150-fastfill-tangent:0.7:0.6:2 hold-d150-fastfill-tangent:0.9:0.9:2 hold-d150-fastfill-tangent:0.3:0.1:2
  hold-d150-fastfill-tangent:0.7:0.6:3 hold-d150-fastfill-tangent:0.9:0.9:3 hold-d150-fastfill-tangent:0.3:0.1:3
  hold-d100-slice:0.7:0.6:1
  hold-d100:0.7:0.6:1 hold-d100:0.7:0.6:2 hold-d100:0.7:0.6:3
  hold-d75:0.7:0.6:1
)
[ $# -gt 0 ] && PLAN=("$@")
mkdir -p "$OUT"
for run in "${PLAN[@]}"; do
  IFS=: read -r exp mus mur seed threads <<< "$run"
  threads=${threads:-1}
  name="$exp-mus$mus-mur$mur-seed$seed"
  dir="$OUT/$name"
  if [ -f "$dir/summary.json" ]; then echo "ladder: $name done"; continue; fi
  resume=()
  if [ -f "$dir.partial/checkpoint.h5" ]; then resume=(--resume)
  elif [ -d "$dir.partial" ]; then rm -rf "$dir.partial"  # killed before its first checkpoint: start again
  fi
  echo "ladder: $name ${resume[*]:-start} ($(date -u +%FT%TZ))"
  "$BIN" hold "experiments/$exp.toml" --mu-s "$mus" --mu-r "$mur" --seed "$seed" --threads "$threads" \
    --no-plots --checkpoint-every "$EVERY" "${resume[@]}" --out "$dir" >> "$OUT/$name.log" 2>&1 \
    || { echo "ladder: $name stopped (exit $?), see $OUT/$name.log"; exit 1; }
done
