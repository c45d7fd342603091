#!/usr/bin/env python3
"""The tilting box's rate study (scripts/studies/tilt_rate_study.sh): slide angles at 0.3 and 3 deg/s
and the equivalence test fixed before the study's second seeds (margin +-0.5 deg, 90 % CI of the
difference of means, Welch).   python3 scripts/studies/tilt_rate_table.py RUNS_DIR [--json]"""
import json, math, os, re, sys

def t_quantile_95(dof):
    # one-sided 95 % quantile of Student's t (table; dof >= 1)
    table = {1: 6.314, 2: 2.920, 3: 2.353, 4: 2.132, 5: 2.015, 6: 1.943, 7: 1.895, 8: 1.860, 9: 1.833,
             10: 1.812, 15: 1.753, 20: 1.725, 30: 1.697}
    if dof >= 30: return 1.645 if dof > 1000 else 1.697
    keys = sorted(table)
    for k in keys:
        if dof <= k: return table[k]
    return 1.697

def main(runs, as_json):
    rx = re.compile(r"^(tilt-box(?:-fast)?)-mus0\.7-mur0\.6-seed(\d+)$")
    angles = {"tilt-box": [], "tilt-box-fast": []}
    for name in sorted(os.listdir(runs)):
        m = rx.match(name)
        f = os.path.join(runs, name, "summary.json")
        if m and os.path.exists(f):
            a = json.load(open(f)).get("slide_angle_deg")
            if a is not None: angles[m.group(1)].append(a)
    out = {"margin_deg": 0.5, "angles_deg": angles}
    code, fast = angles["tilt-box"], angles["tilt-box-fast"]
    if len(code) >= 2 and len(fast) >= 2:
        mc, mf = sum(code) / len(code), sum(fast) / len(fast)
        vc = sum((x - mc) ** 2 for x in code) / (len(code) - 1)
        vf = sum((x - mf) ** 2 for x in fast) / (len(fast) - 1)
        se = math.sqrt(vc / len(code) + vf / len(fast))
        dof = se ** 4 / ((vc / len(code)) ** 2 / (len(code) - 1) + (vf / len(fast)) ** 2 / (len(fast) - 1)) if se > 0 else 1e9
        t = t_quantile_95(int(math.floor(dof)))
        d = mf - mc
        lo, hi = d - t * se, d + t * se
        out.update(difference_deg=d, ci90_deg=[lo, hi], welch_dof=dof,
                   equivalent=lo > -0.5 and hi < 0.5)
    else:
        out["equivalent"] = None
        out["why"] = "needs at least two seeds at each rate"
    if as_json:
        print(json.dumps(out))
    else:
        print("0.3 deg/s:", code, " 3 deg/s:", fast)
        if out["equivalent"] is None: print(out["why"])
        else: print("fast - Code %.3f deg, 90%% CI [%.3f, %.3f] (Welch dof %.1f): %s" % (
            out["difference_deg"], *out["ci90_deg"], out["welch_dof"],
            "equivalent within +-0.5 deg" if out["equivalent"] else "not shown equivalent"))

if __name__ == "__main__":
    if len(sys.argv) < 2: sys.exit(__doc__)
    main(sys.argv[1], "--json" in sys.argv)
