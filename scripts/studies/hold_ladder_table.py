#!/usr/bin/python3
"""The grain-size ladder's table: one row per hold run (its summary.json), as issue 28 lays it out.

    scripts/studies/hold_ladder_table.py SUMMARY.json... [--csv OUT.csv] [--md]

Columns: experiment, grain diameter [mm], mu_s, mu_r, seed, fill rate [t/h], particles, status,
onset [deg] (the pre-registered rule of the run's [slip] table, or why none was found), the
centre-of-gravity shift [m] (hold frame, roll start to end) and at the maximum roll, the pile's
repose angle after loading [deg], the kinetic energy at the roll's start [J] and why the settle
ended, the rule-free roll angles at which 5 % and 25 % of the cargo had moved more than one grain
diameter relative to the hold, particle-steps, wall time [s], particle-steps per second, and the
code version. Beside each run, the theories for its own material: rig_alpha_deg, the mean shear angle
(alpha1, alpha2) of the default rig at the run's (mu_s, mu_r) from the 81-run grid
(results/calibration/grid/grid.csv, seed 1, measured with the angle fit before commit 8ca67d3,
whose shear angles are 1.1-1.7 deg above today's); theory_cohesionless_deg = rig_alpha_deg - the
run's own pile angle, the static roll at which a cohesionless face at the pile's angle reaches the
material's friction angle (`cargoslip theory slope --n 0 --theta-a 0` and `theory flow` with
delta = phi_t both give it); wall_slide_deg = atan(wall friction), the roll at which the cargo
slides on the tank top as a block. onset_above_baseline_deg is the fallback detector decided on 2026-12-22 after the
first ladder run (results/hold/README.md): from the summary's slip_onset_above_baseline, or, for
a summary written before it existed, computed here from the run's timeseries.csv by the same rule
(find_onset_above_baseline in src/analysis/slip_detector.cpp). Summaries from a binary without the pile / rule-free keys leave those cells empty.
With --md a markdown table goes to stdout, and below it, per (experiment, mu_s, mu_r), the mean
and sd over seeds of the onset and the shift.
"""
import csv
import json
import math
import os
import sys
from collections import defaultdict
from statistics import mean, stdev

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from hold_onset import onset_above_baseline  # noqa: E402  (scripts/hold_onset.py)

COLS = ["experiment", "diameter_mm", "mu_s", "mu_r", "seed", "fill_t_h", "particles", "status", "onset_deg",
        "onset_note", "rolling_torque_frame", "rolling_at_walls", "onset_above_baseline_deg", "cog_shift_m", "cog_shift_at_max_roll_m", "pile_repose_deg", "ke_roll_start_J",
        "settle_end", "rule_free_5pct_deg", "rule_free_25pct_deg", "rig_alpha_deg", "theory_cohesionless_deg", "wall_slide_deg", "particle_steps", "wall_s",
        "particle_steps_per_s", "code_version"]


def fallback_from_timeseries(path, j):
    import os
    ts = os.path.join(os.path.dirname(path), "timeseries.csv")
    if not os.path.exists(ts):
        return None
    rows = list(csv.DictReader(open(ts)))
    t = [float(r["time_s"]) for r in rows]
    a = [float(r["roll_angle_deg"]) for r in rows]
    m = [float(r["slipped_mass_kg"]) for r in rows]
    rule = j["slip_rule"]
    t0 = j["roll"]["start_time_s"]
    return onset_above_baseline(t, a, m, rule["mass_kg"], rule["duration_s"], t0, t0 + j["roll"]["out_time_s"])


GRID = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "results", "calibration", "grid",
                    "grid.csv")


_GRID_ROWS = None


def rig_alpha(mu_s, mu_r):
    """Mean of alpha1 and alpha2 of the grid's run at (mu_s, mu_r), or None off the grid (the grid
    read once)."""
    global _GRID_ROWS
    if _GRID_ROWS is None:
        _GRID_ROWS = list(csv.DictReader(open(GRID))) if os.path.exists(GRID) else []
    if mu_s is None or mu_r is None:
        return None
    for r in _GRID_ROWS:
        if abs(float(r["mu_s"]) - mu_s) < 1e-9 and abs(float(r["mu_r"]) - mu_r) < 1e-9 and r["status"] == "ok":
            return 0.5 * (float(r["alpha1"]) + float(r["alpha2"]))
    return None


def rolling_law(path):
    """The run's [materials] rolling_torque_frame and rolling_at_walls, from the experiment.toml beside
    its summary (the defaults, LIGGGHTS 3.8's, where the file names neither or is absent)."""
    frame, walls = "liggghts-3.8", "particle-spin"
    f = os.path.join(os.path.dirname(path), "experiment.toml")
    if os.path.exists(f):
        import tomllib
        m = tomllib.load(open(f, "rb")).get("materials", {})
        frame, walls = m.get("rolling_torque_frame", frame), m.get("rolling_at_walls", walls)
    return frame, walls


def row(path):
    j = json.load(open(path))
    frame, walls = rolling_law(path)
    fb = j.get("slip_onset_above_baseline")
    if fb is None:
        fb_deg = fallback_from_timeseries(path, j)
    else:
        fb_deg = fb.get("roll_angle_deg") if fb.get("found") else None
    p = j.get("parameters", {})
    on = j.get("slip_onset", {})
    cog = j.get("centre_of_gravity", {})
    pile = j.get("pile_after_loading", {})
    rf = (j.get("rule_free") or {}).get("roll_angle_deg_at_displaced_fraction", {})
    alpha = rig_alpha(p.get("mu_s"), p.get("mu_r"))
    return {
        "experiment": j["experiment"]["name"], "diameter_mm": round(1e3 * p.get("diameter_m", float("nan")), 1),
        "mu_s": p.get("mu_s"), "mu_r": p.get("mu_r"), "seed": j.get("seed"),
        "fill_t_h": round(j["charge"]["mass_rate_t_h"]), "particles": j["charge"]["in_hold_at_end"],
        "status": j["status"], "onset_deg": on.get("roll_angle_deg") if on.get("found") else None,
        "onset_note": "" if on.get("found") else on.get("reason", "not found"),
        "rolling_torque_frame": frame, "rolling_at_walls": walls,
        "onset_above_baseline_deg": fb_deg,
        "cog_shift_m": cog.get("shift_in_section_m"), "cog_shift_at_max_roll_m": cog.get("shift_at_max_roll_m"),
        "pile_repose_deg": pile.get("repose_deg"), "ke_roll_start_J": pile.get("kinetic_energy_at_roll_start_J"),
        "settle_end": pile.get("settle_end_reason", ""), "rule_free_5pct_deg": rf.get("0.05"),
        "rule_free_25pct_deg": rf.get("0.25"), "rig_alpha_deg": alpha,
        "theory_cohesionless_deg": None if alpha is None or pile.get("repose_deg") is None else alpha - pile["repose_deg"],
        "wall_slide_deg": math.degrees(math.atan(p["wall_friction"])) if "wall_friction" in p else None,
        "particle_steps": j.get("particle_steps"),
        "wall_s": j.get("wall_seconds"), "particle_steps_per_s": j.get("particle_steps_per_s"),
        "code_version": j.get("cargoslip_version")}


def fmt(v):
    if v is None:
        return ""
    if isinstance(v, float):
        return f"{v:.4g}" if abs(v) >= 1e5 else f"{v:.3f}".rstrip("0").rstrip(".")
    return str(v)


def main():
    args = sys.argv[1:]
    out_csv = None
    if "--csv" in args:
        k = args.index("--csv")
        out_csv = args[k + 1]
        del args[k:k + 2]
    md = "--md" in args
    files = [a for a in args if a != "--md"]
    if not files:
        sys.exit(__doc__)
    rows = sorted((row(f) for f in files), key=lambda r: (r["experiment"], r["mu_s"], r["mu_r"], r["seed"]))
    if out_csv:
        tmp = out_csv + ".tmp"
        with open(tmp, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=COLS)
            w.writeheader()
            for r in rows:
                w.writerow({k: fmt(r[k]) for k in COLS})
        import os
        os.replace(tmp, out_csv)
    if md:
        print("| " + " | ".join(COLS) + " |")
        print("|" + "---|" * len(COLS))
        for r in rows:
            print("| " + " | ".join(fmt(r[k]) for k in COLS) + " |")
        groups = defaultdict(list)
        for r in rows:
            groups[(r["experiment"], r["mu_s"], r["mu_r"])].append(r)
        print("\n| experiment | mu_s | mu_r | runs | onset found | onset mean ± sd [deg] | shift mean ± sd [m] |")
        print("|---|---|---|---|---|---|---|")
        for (e, s, rr), g in groups.items():
            on = [x["onset_deg"] for x in g if x["onset_deg"] is not None]
            sh = [x["cog_shift_m"] for x in g if x["cog_shift_m"] is not None]
            ms = lambda v: "" if not v else (f"{v[0]:.2f}" if len(v) == 1 else f"{mean(v):.2f} ± {stdev(v):.2f}")
            print(f"| {e} | {s} | {rr} | {len(g)} | {len(on)} | {ms(on)} | {ms(sh)} |")


if __name__ == "__main__":
    main()
