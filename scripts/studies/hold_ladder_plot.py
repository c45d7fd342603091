#!/usr/bin/python3
"""The grain-size ladder's picture (issue 28): from ladder.csv (scripts/studies/hold_ladder_table.py),

    scripts/studies/hold_ladder_plot.py results/hold/ladder/ladder.csv OUT.png

three panels against the grain diameter: the onset (the pre-registered rule, filled; the second
detector decided 2026-12-22, open), the centre-of-gravity shift and the pile's repose angle after
loading, each run a point (material by colour, the fast fill by a diamond; the tests' variants
beside the ladder's runs: EPSD2's stored torque in the tangent plane with a black edge, 8 mm to the
right, the walls' friction 0.5 as a square, 14 mm to the right), the mean +- sd over
seeds of each (experiment, material) as a bar, and the paper's 50 mm values (16.0 deg, 1.3 m,
33-35 deg) and the tank top's sliding angle as lines; a fourth panel puts each run's onsets against
the theory for its own material (theory_cohesionless_deg of the table). A run without an onset is drawn at the
bottom of the panel as an 'x'. Nothing is fitted or extrapolated here: with fewer than two grain
sizes the ladder says nothing about the trend (the README says what it does say).
"""
import csv
import sys
from collections import defaultdict
from statistics import mean, stdev

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def num(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return None


def variant(exp):
    """x offset [mm], marker edge colour (None: the material's) and marker of an experiment's runs."""
    dx, edge = 0, None
    if "-tangent" in exp:
        dx, edge = 8, "k"
    if "-wall0.5" in exp:
        dx += 14
    return dx, edge, ("s" if "-wall0.5" in exp else None)


def main(src, out):
    rows = list(csv.DictReader(open(src)))
    if not rows:
        sys.exit("no runs in " + src)
    colours = {}
    palette = ["tab:blue", "tab:red", "tab:green", "tab:purple", "tab:orange", "tab:brown"]
    fig, ax = plt.subplots(1, 4, figsize=(17, 4.2))
    groups = defaultdict(list)
    for r in rows:
        mat = (r["mu_s"], r["mu_r"])
        colours.setdefault(mat, palette[len(colours) % len(palette)])
        groups[(r["experiment"], mat, num(r["diameter_mm"]))].append(r)
    for (exp, mat, d), rs in groups.items():
        c = colours[mat]
        fast = "fastfill" in exp
        dx, edge, mk = variant(exp)
        shift = (4 if fast else -4) + dx  # fast fill a little to the right, the tests' variants further
        marker = mk or ("D" if fast else "o")
        mec = edge or c
        for k, (key, panel) in enumerate([("onset_deg", 0), ("cog_shift_m", 1), ("pile_repose_deg", 2)]):
            vals = [num(r[key]) for r in rs]
            for v in vals:
                if v is None and key == "onset_deg":
                    ax[panel].plot(d + shift, 0.5, "x", color=c, ms=8)
                elif v is not None:
                    ax[panel].plot(d + shift, v, marker, color=c, mec=mec, mew=1.5 if edge else 1, ms=6)
            got = [v for v in vals if v is not None]
            if len(got) >= 2:
                ax[panel].errorbar(d + shift, mean(got), yerr=stdev(got), color=c, capsize=4, lw=1.5)
        for r in rs:
            v = num(r.get("onset_above_baseline_deg"))
            if v is not None:
                ax[0].plot(d + shift, v, marker, mfc="none", color=c, mec=mec, ms=8)
    # The fourth panel: each run's onsets against the theory for its own material (the rig's shear
    # angle at its (mu_s, mu_r) minus its own pile angle), with the 1:1 line and the tank top's angle.
    for r in rows:
        c = colours[(r["mu_s"], r["mu_r"])]
        th = num(r.get("theory_cohesionless_deg"))
        if th is None:
            continue
        for key, filled in [("onset_deg", True), ("onset_above_baseline_deg", False)]:
            v = num(r.get(key))
            if v is not None:
                ax[3].plot(th, v, "o", color=c, mfc=c if filled else "none", ms=7)
            elif filled:
                ax[3].plot(th, 0.5, "x", color=c, ms=8)
    ax[3].plot([0, 25], [0, 25], color="k", lw=0.8, label="onset = theory")
    ax[3].axhline(16.7, color="grey", ls=":", lw=1, label="tank top slides: atan(0.3)")
    ax[3].set_xlim(0, 25)
    ax[3].set_ylim(0, 25)
    ax[3].set_xlabel("theory for the run's material: rig alpha - pile angle [deg]")
    for mat, c in colours.items():
        ax[2].plot([], [], "o", color=c, label=f"(mu_s, mu_r) = ({mat[0]}, {mat[1]})")
    ax[2].plot([], [], "D", color="grey", label="fast fill (64,000 t/h)")
    ax[2].plot([], [], "o", color="grey", label="paper's rate (16,000 t/h)")
    ax[2].plot([], [], "D", color="grey", mec="k", mew=1.5, label="stored torque in the tangent plane")
    ax[2].plot([], [], "s", color="grey", label="walls' friction 0.5 (test)")
    ax[0].plot([], [], "o", mfc="none", color="grey", label="second detector (2026-12-22)")
    ax[0].plot([], [], "x", color="grey", label="no onset under the rule")
    ax[0].axhline(16.0, color="k", ls="--", lw=1, label="paper 16.0 deg (50 mm)")
    ax[0].axhline(16.7, color="grey", ls=":", lw=1, label="tank top slides: atan(0.3)")
    ax[1].axhline(1.3, color="k", ls="--", lw=1, label="paper 1.3 m")
    ax[2].axhspan(33, 35, color="k", alpha=0.1, label="paper 33-35 deg")
    for a, t in zip(ax[:3], ["slip onset [deg of roll]", "centre-of-gravity shift [m]", "pile repose angle [deg]"]):
        a.set_xlabel("grain diameter [mm]")
        a.set_title(t)
        a.set_xlim(25, 175)
        a.axvline(50, color="k", lw=0.5, alpha=0.3)
    for a in ax:
        a.legend(fontsize=7)
    ax[3].set_title("onset against the material's theory")
    ax[0].set_ylim(0, 20)
    fig.suptitle("The whole hold, 1,000 t: the grain-size ladder (one point a run)", fontsize=11)
    fig.tight_layout()
    fig.savefig(out + ".tmp.png", dpi=110)
    import os
    os.replace(out + ".tmp.png", out)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
