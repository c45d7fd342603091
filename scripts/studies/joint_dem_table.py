#!/usr/bin/env python3
"""The joint calibration study's table (issue 33, acceptance 3): for each truth, the joint calibration
(rig + tilting box) beside the rig's angles alone on the same run database.

    python3 scripts/studies/joint_dem_table.py DIR [DIR ...] [--csv OUT.csv] [--json]

Each DIR is one truth's folder of scripts/studies/joint_dem_run.sh (results/calibration/joint/<mus>-<mur>/,
or the synthetic pair's results/calibration/joint-synthetic/), holding joint/calibration.json and
rig-alone/calibration.json. One row a calibration: the truth, whether the 95 % likelihood region holds
it, the region's share of the bounds' box, its 95 % intervals, identifiability, the valley's extent,
the evaluations it made, and (joint) each target's share of the final chi2. The last column of a joint
row is its box fraction over the rig-alone one's: below 1, the tilting box narrowed the region.
"""
import csv, json, os, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import study_args  # noqa: E402

def row(folder, which):
    f = os.path.join(folder, which, "calibration.json")
    if not os.path.exists(f):
        return None
    d = json.load(open(f))
    region = d.get("likelihood_region95") or {}
    truth = d.get("truth") or {}
    iv = region.get("interval95") or {}
    ident = d.get("identifiable") or {}
    rec = d.get("recovered") or {}
    contrib = "; ".join("%s %.2f" % (c.get("target"), c.get("contribution", float("nan")))
                        for c in d.get("chi2_contributions") or [])
    return dict(
        truth="(%s, %s)" % (truth.get("mu_s"), truth.get("mu_r")) if truth else os.path.basename(folder.rstrip("/")),
        calibration=which,
        truth_in_region95=d.get("truth_in_likelihood_region95"),
        box_fraction=region.get("box_fraction"),
        mu_s_interval95="%.3f-%.3f" % tuple(iv["mu_s"]) if "mu_s" in iv else "",
        mu_r_interval95="%.3f-%.3f" % tuple(iv["mu_r"]) if "mu_r" in iv else "",
        recovered="(%s, %s)" % (rec.get("mu_s"), rec.get("mu_r")),
        identifiable="mu_s %s, mu_r %s" % (ident.get("mu_s"), ident.get("mu_r")),
        valley_extent=(d.get("valley") or {}).get("extent"),
        new_evaluations=d.get("new_evaluations"),
        interim=d.get("interim", False),
        chi2_contributions=contrib)

def main(folders, out_csv, as_json=False):
    rows = []
    for folder in folders:
        alone = row(folder, "rig-alone")
        joint = row(folder, "joint")
        for r in (joint, alone):
            if r is None:
                continue
            if r is joint and alone and alone["box_fraction"] and joint["box_fraction"] is not None:
                r["box_fraction_over_rig_alone"] = joint["box_fraction"] / alone["box_fraction"]
            rows.append(r)
    if not rows:
        sys.exit("joint_dem_table: no calibration.json under " + ", ".join(folders))
    keys = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    if as_json:
        print(json.dumps({"calibrations": rows}))
    else:
        print_markdown(rows, keys)
    if out_csv:
        tmp = out_csv + ".tmp"
        with open(tmp, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=keys)
            w.writeheader(); w.writerows(rows)
        os.replace(tmp, out_csv)

def print_markdown(rows, keys):
    print("| " + " | ".join(keys) + " |")
    print("|" + " --- |" * len(keys))
    for r in rows:
        print("| " + " | ".join("%.4g" % r[k] if isinstance(r.get(k), float) else str(r.get(k, "")) for k in keys) + " |")

if __name__ == "__main__":
    args, opts, flags = study_args.parse(sys.argv[1:], options=("--csv",), flags=("--json",))
    if not args:
        sys.exit(__doc__)
    main(args, opts["--csv"], flags["--json"])
