#!/usr/bin/env python3
"""cargoslip: plots of a tilting-box run folder (written by `cargoslip tilt`).

  tilt_slide.png:      the mass moving relative to the box (at the rule's speed and x0.5, x2) and the
                       mass displaced more than moved_distance since the tilt's start, against the
                       tilt angle; the rule's mass threshold and the slide angle marked.
  surface_profile.png: the free surface along the box (box frame) at every profile's tilt angle.
Usage: /usr/bin/python3 scripts/plot_tilt.py RUN_FOLDER
"""
import csv
import json
import os
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:  # pragma: no cover
    sys.stderr.write("warning: matplotlib is missing; no tilt plots\n")
    sys.exit(0)


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def slide_plot(run, summary):
    rows = [r for r in read_csv(os.path.join(run, "timeseries.csv")) if r["phase"] == summary["tilt"]["phase"]]
    ang = [float(r["tilt_deg"]) for r in rows]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for key, label in (("moving_mass_speed_x0.5_kg", "moving, speed x0.5"), ("moving_mass_kg", "moving (rule's speed)"),
                       ("moving_mass_speed_x2_kg", "moving, speed x2"), ("displaced_mass_kg", "displaced > moved_distance")):
        ax.plot(ang, [float(r[key]) for r in rows], label=label, lw=1)
    ax.axhline(summary["slide_rule"]["mass_kg"], color="k", ls=":", lw=1, label="rule's mass")
    if summary["slide_angle_deg"] is not None:
        ax.axvline(summary["slide_angle_deg"], color="r", ls="--", lw=1,
                   label="slide %.2f deg" % summary["slide_angle_deg"])
    ax.set_xlabel("tilt angle of the box top [deg]")
    ax.set_ylabel("mass [kg]")
    ax.set_title(summary["experiment"]["name"] + ": mu_s %.3g, mu_r %.3g, seed %d" % (
        summary["parameters"]["mu_s"], summary["parameters"]["mu_r"], summary["seed"]))
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(run, "tilt_slide.png"), dpi=120)
    plt.close(fig)


def profile_plot(run, summary):
    rows = read_csv(os.path.join(run, "surface_profile.csv"))
    by_angle = {}
    for r in rows:
        by_angle.setdefault(float(r["tilt_deg"]), []).append((float(r["x_m"]), float(r["z_median_m"])))
    fig, ax = plt.subplots(figsize=(8, 4.5))
    cmap = plt.get_cmap("viridis")
    angles = sorted(by_angle)
    for k, a in enumerate(angles):
        pts = sorted(by_angle[a])
        ax.plot([p[0] for p in pts], [p[1] for p in pts], color=cmap(k / max(1, len(angles) - 1)), lw=0.8)
    ax.set_xlabel("x along the box from the hinge [m] (box frame)")
    ax.set_ylabel("surface height above the floor [m]")
    ax.set_title("free surface, tilt %.0f (dark) to %.0f deg (light)" % (angles[0], angles[-1]) if angles else "")
    fig.tight_layout()
    fig.savefig(os.path.join(run, "surface_profile.png"), dpi=120)
    plt.close(fig)


def main(run):
    summary = json.load(open(os.path.join(run, "summary.json")))
    slide_plot(run, summary)
    profile_plot(run, summary)


if __name__ == "__main__":
    main(sys.argv[1])
