#!/usr/bin/env python3
"""Which test breaks the default rig's valley (issue 33): the table of the valley-crossing study.

    python3 scripts/studies/valley_crossing_table.py RUNS_DIR OUT_DIR [--plot] [--json]

(--json: the table's rows as one JSON object on stdout instead of the text lines; --plot: also
OUT_DIR/valley-crossing.png, every target's runs and means along the valley, in units of
its pooled replicate sd about the valley's mean, with matplotlib: run it with /usr/bin/python3.)

Reads RUNS_DIR/{rig,tilt}-mus<A>-mur<B>-seed<S>/summary.json (scripts/studies/valley_crossing_run.sh)
and writes OUT_DIR/valley-crossing-runs.csv (one row a run and target) and
OUT_DIR/valley-crossing.csv (one row a target). For each target: the mean at each valley point, the
replicate sd pooled over the points (each point's seeds about their own mean), and the separation
= (mean at the valley's high-mu_s end - mean at its low-mu_s end) / pooled sd, with its standard error
from the two means' seed counts (sqrt(1/n1 + 1/n2)); also a straight-line fit of the target against
the point's position along the valley (0 at the low-mu_s end, 1 at the high-mu_s end), its whole-path
change over the pooled sd. A target whose separation is large breaks the valley: it tells apart
parameter sets the rig's four angles cannot. The four angles themselves are in the table as the
check: along their own valley their separation should be small.
Also OUT_DIR/valley-crossing-slide-rules.csv: the tilt box's separation under each of the 27 slide
rules of its sensitivity grid (speed, mass and duration each x0.5, x1, x2; summary.json's
slide_angle_sensitivity.rules), so that the answer can be seen not to hang on the one rule.
The rule (fixed 2026-12-22 before any run): the separation is the end-to-end difference of means
over the pooled replicate sd; a target "breaks the valley" when |separation| > 2 + 2 x its standard
error (a change of two replicate sd, beyond the seed noise of the estimate itself).
"""
import csv, json, math, os, re, sys
from collections import defaultdict

def get(d, path):
    for k in path.split('.'):
        if not isinstance(d, dict) or k not in d or d[k] is None:
            return None
        d = d[k]
    return d

RIG = [("alpha1_deg", "angles.alpha1.deg"), ("alpha2_deg", "angles.alpha2.deg"),
       ("beta1_deg", "angles.beta1.deg"), ("beta2_deg", "angles.beta2.deg"),
       ("middle_mass_kg", "middle_mass_kg"), ("discharge_time_s", "discharge_time_s"),
       ("settled_left_deg", "settled_angles.left.deg"), ("settled_right_deg", "settled_angles.right.deg")]
TILT = [("slide_deg", "slide_angle_deg"),
        ("tilt_at_1pct_displaced_deg", "rule_free.tilt_deg_at_displaced_fraction.0.01"),
        ("tilt_at_5pct_displaced_deg", "rule_free.tilt_deg_at_displaced_fraction.0.05"),
        ("tilt_at_10pct_displaced_deg", "rule_free.tilt_deg_at_displaced_fraction.0.1")]

def tilt_value(d, path):
    """A summary value; "rule_free.tilt_deg_at_displaced_fraction.F" names the fraction F's angle."""
    head = "rule_free.tilt_deg_at_displaced_fraction."
    if path.startswith(head):
        fractions = get(d, head[:-1]) or {}
        return fractions.get(path[len(head):])
    return get(d, path)

def main(runs, out, plot=False, as_json=False):
    rx = re.compile(r"^(rig|tilt)-mus([0-9.]+)-mur([0-9.]+)-seed(\d+)$")
    rows = []
    for name in sorted(os.listdir(runs)):
        m = rx.match(name)
        f = os.path.join(runs, name, "summary.json")
        if not m or not os.path.exists(f):
            continue
        kind, mus, mur, seed = m.group(1), float(m.group(2)), float(m.group(3)), int(m.group(4))
        d = json.load(open(f))
        if kind == "rig":
            vals = [(t, get(d, p)) for t, p in RIG]
            bm, dt = get(d, "bottom_mass_kg"), get(d, "discharge_time_s")
            vals.append(("discharge_rate_kg_s", bm / dt if bm and dt else None))
        else:
            vals = [(t, tilt_value(d, p)) for t, p in TILT]
        for t, v in vals:
            rows.append(dict(experiment=kind, target=t, mu_s=mus, mu_r=mur, seed=seed,
                             value="" if v is None else v, wall_s=get(d, "wall_seconds") or ""))
    if not rows:
        sys.exit("valley_crossing_table: no finished runs under %s" % runs)
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "valley-crossing-runs.csv.tmp"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0].keys()))
        w.writeheader(); w.writerows(rows)
    os.replace(os.path.join(out, "valley-crossing-runs.csv.tmp"), os.path.join(out, "valley-crossing-runs.csv"))

    points = sorted({(r["mu_s"], r["mu_r"]) for r in rows})
    pos = {p: (p[0] - points[0][0]) / (points[-1][0] - points[0][0]) if len(points) > 1 else 0.0 for p in points}
    by = defaultdict(lambda: defaultdict(list))
    unmeasured = defaultdict(int)
    for r in rows:
        key = (r["experiment"], r["target"])
        if r["value"] == "":
            unmeasured[key] += 1
        else:
            by[key][(r["mu_s"], r["mu_r"])].append(float(r["value"]))
    table = []
    for key in sorted(by, key=lambda k: (k[0], [t for t, _ in RIG + [("discharge_rate_kg_s", "")] + TILT].index(k[1]))):
        g = by[key]
        sep, se, sd, dof = separation(g, points)
        means = {p: sum(v) / len(v) for p, v in g.items()}
        # straight line through every run against the position along the valley
        xs = [pos[p] for p, vs in g.items() for _ in vs]
        ys = [v for p, vs in g.items() for v in vs]
        fit = float("nan")
        if len(set(xs)) > 1 and sd > 0:
            mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
            fit = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs) / sd
        breaks = "" if math.isnan(sep) else ("yes" if abs(sep) > 2 + 2 * se else "no")
        row = dict(experiment=key[0], target=key[1], pooled_sd=sd, replicate_dof=int(dof),
                   separation_end_to_end=sep, separation_se=se, line_fit_change_over_sd=fit,
                   breaks_valley=breaks, unmeasured_runs=unmeasured.get(key, 0))
        for p in points:
            row["mean_at_%g_%g" % p] = means.get(p, "")
            row["n_at_%g_%g" % p] = len(g.get(p, []))
        table.append(row)
    tmp = os.path.join(out, "valley-crossing.csv.tmp")
    with open(tmp, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(table[0].keys()))
        w.writeheader(); w.writerows(table)
    os.replace(tmp, os.path.join(out, "valley-crossing.csv"))
    write_rule_grid(runs, out, points)
    if plot:
        write_plot(os.path.join(out, "valley-crossing.png"), by, table, points, pos)
    if as_json:
        clean = lambda v: None if isinstance(v, float) and math.isnan(v) else v
        print(json.dumps({"targets": [{k: clean(v) for k, v in r.items()} for r in table]}))
        return
    for r in table:
        print("%-5s %-28s sd %8.4g  sep %6.2f +- %4.2f  line %6.2f  breaks %s" % (
            r["experiment"], r["target"], r["pooled_sd"], r["separation_end_to_end"], r["separation_se"],
            r["line_fit_change_over_sd"], r["breaks_valley"]))

def separation(values_at, points):
    """(end-to-end separation over the pooled replicate sd, its standard error, the pooled sd, its
    degrees of freedom) of one target's values at each valley point."""
    ss = dof = 0.0
    for vs in values_at.values():
        if len(vs) > 1:
            m = sum(vs) / len(vs)
            ss += sum((v - m) ** 2 for v in vs); dof += len(vs) - 1
    sd = math.sqrt(ss / dof) if dof > 0 else float("nan")
    lo, hi = points[0], points[-1]
    if lo not in values_at or hi not in values_at or not sd > 0:
        return float("nan"), float("nan"), sd, dof
    mean = lambda p: sum(values_at[p]) / len(values_at[p])
    return ((mean(hi) - mean(lo)) / sd, math.sqrt(1 / len(values_at[lo]) + 1 / len(values_at[hi])), sd, dof)

def write_rule_grid(runs, out, points):
    """The tilt box's separation under every rule of its slide-rule grid (one row a rule)."""
    rx = re.compile(r"^tilt-mus([0-9.]+)-mur([0-9.]+)-seed(\d+)$")
    by_rule = defaultdict(lambda: defaultdict(list))
    missing = defaultdict(int)
    for name in sorted(os.listdir(runs)):
        m = rx.match(name)
        f = os.path.join(runs, name, "summary.json")
        if not m or not os.path.exists(f):
            continue
        p = (float(m.group(1)), float(m.group(2)))
        sens = get(json.load(open(f)), "slide_angle_sensitivity") or {}
        base = next((r for r in sens.get("one_at_a_time", []) if r.get("variant") == "rule"), None)
        if base is None:
            continue
        for r in sens.get("rules", []):
            # a rule by its place in the grid: its factors on the stated rule (the mass is a fraction
            # of each box's own content, so it differs a little from run to run)
            key = tuple(round(r[q] / base[q], 3) for q in ("speed_m_s", "mass_kg", "duration_s"))
            if r.get("found") and r.get("slide_angle_deg") is not None:
                by_rule[key][p].append(r["slide_angle_deg"])
            else:
                missing[key] += 1
    if not by_rule:
        return
    rows = []
    for key in sorted(by_rule):
        sep, se, sd, _ = separation(by_rule[key], points)
        rows.append(dict(speed_factor=key[0], mass_factor=key[1], duration_factor=key[2], pooled_sd=sd,
                         separation_end_to_end=sep, separation_se=se, runs_without_slide=missing.get(key, 0),
                         breaks_valley="" if math.isnan(sep) else ("yes" if abs(sep) > 2 + 2 * se else "no")))
    tmp = os.path.join(out, "valley-crossing-slide-rules.csv.tmp")
    with open(tmp, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0].keys()))
        w.writeheader(); w.writerows(rows)
    os.replace(tmp, os.path.join(out, "valley-crossing-slide-rules.csv"))

def write_plot(path, by, table, points, pos):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    n = len(table)
    cols = 4
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 2.6 * rows), squeeze=False)
    for ax, r in zip(axes.flat, table):
        g = by[(r["experiment"], r["target"])]
        sd = r["pooled_sd"]
        allv = [v for vs in g.values() for v in vs]
        centre = sum(allv) / len(allv)
        scale = sd if sd == sd and sd > 0 else 1.0
        for p, vs in g.items():
            ax.plot([pos[p]] * len(vs), [(v - centre) / scale for v in vs], "o", color="0.6", ms=3)
        xs = sorted(g, key=lambda p: pos[p])
        ax.plot([pos[p] for p in xs], [(sum(g[p]) / len(g[p]) - centre) / scale for p in xs], "-", color="C0")
        ax.axhspan(-1, 1, color="C0", alpha=0.08)
        ax.set_title("%s %s\nseparation %.2f +- %.2f sd" % (r["experiment"], r["target"],
                     r["separation_end_to_end"], r["separation_se"]), fontsize=8)
        ax.set_xticks([pos[p] for p in points])
        ax.set_xticklabels(["(%g, %g)" % p for p in points], fontsize=6, rotation=30)
        ax.tick_params(axis="y", labelsize=7)
        ax.set_ylabel("(value - mean) / replicate sd", fontsize=7)
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    fig.suptitle("Along the default rig's valley, low-mu_s arm (left) to high-mu_s arm (right)", fontsize=9)
    fig.tight_layout()
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, path)

if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if a not in ("--plot", "--json")]
    if len(args) != 2:
        sys.exit(__doc__)
    main(args[0], args[1], plot="--plot" in sys.argv, as_json="--json" in sys.argv)
