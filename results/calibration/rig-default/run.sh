#!/usr/bin/env bash
# Calibration on the spec's default rig (issue 5, acceptance 3): resumable, many hours.
#   results/calibration/rig-default/run.sh            # start, or continue where it stopped
# Target: experiments/measured/rig-default.toml (one run of experiments/rig.toml at the known
# (mu_s, mu_r) = (0.7, 0.6), seed 3; the search's seeds start at 101). Every finished DEM run goes
# into the run database runs/rig-default.h5 (not committed: it grows by one record per run); a
# killed calibration rerun with the same command repeats no finished run, and resumes the run it
# was in from its last checkpoint (runs/rig-default.h5.checkpoints/, every 600 s). JOBS runs at once,
# THREADS threads each (default 1 x 1: one core, leaving the other to the user).
set -uo pipefail
cd "$(dirname "$0")/../../.."
BIN=${CARGOSLIP_BIN:-build/cargoslip}
mkdir -p runs
exec "$BIN" calibrate experiments/measured/rig-default.toml --experiment experiments/rig.toml \
  --budget "${BUDGET:-30}" --seed 101 --jobs "${JOBS:-1}" --threads "${THREADS:-1}" \
  --db runs/rig-default.h5 --out results/calibration/rig-default/result
