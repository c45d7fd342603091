#!/usr/bin/env python3
"""The tilting box's rate study (scripts/studies/tilt_rate_study.sh): slide angles at 0.3 and 3 deg/s
and its equivalence test, margin +-0.5 deg, 90 % interval of the difference fast - Code: PAIRED by
seed (the rule since 2026-12-22 ~17:00 UTC, fixed before any seed beyond 1 had a result: a seed gives
both rates the same bed at the tilt's start), with the earlier unpaired (Welch) test beside it.
    python3 scripts/studies/tilt_rate_table.py RUNS_DIR [--json]"""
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
    by_seed = {"tilt-box": {}, "tilt-box-fast": {}}
    for name in sorted(os.listdir(runs)):
        m = rx.match(name)
        f = os.path.join(runs, name, "summary.json")
        if m and os.path.exists(f):
            a = json.load(open(f)).get("slide_angle_deg")
            if a is not None:
                angles[m.group(1)].append(a)
                by_seed[m.group(1)][int(m.group(2))] = a
    out = {"margin_deg": 0.5, "angles_deg": angles}
    seeds = sorted(set(by_seed["tilt-box"]) & set(by_seed["tilt-box-fast"]))
    if len(seeds) >= 2:
        d = [by_seed["tilt-box-fast"][s] - by_seed["tilt-box"][s] for s in seeds]
        n = len(d)
        md = sum(d) / n
        sd = math.sqrt(sum((x - md) ** 2 for x in d) / (n - 1))
        half = t_quantile_95(n - 1) * sd / math.sqrt(n)
        out["paired"] = dict(seeds=seeds, differences_deg=d, mean_difference_deg=md, sd_difference_deg=sd,
                             ci90_deg=[md - half, md + half], equivalent=md - half > -0.5 and md + half < 0.5)
    else:
        out["paired"] = dict(seeds=seeds, equivalent=None, why="needs at least two seeds run at both rates")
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
        out["unpaired_welch"] = dict(difference_deg=d, ci90_deg=[lo, hi], welch_dof=dof,
                                     equivalent=lo > -0.5 and hi < 0.5)
    else:
        out["unpaired_welch"] = dict(equivalent=None, why="needs at least two seeds at each rate")
    out["equivalent"] = out["paired"]["equivalent"]  # the rule
    # the study's verdict is the one on all its seeds (1-5); before that the line is interim
    out["complete"] = seeds == [1, 2, 3, 4, 5]
    if as_json:
        print(json.dumps(out))
    else:
        print("0.3 deg/s:", code, " 3 deg/s:", fast, "" if out["complete"] else " (INTERIM: the study has seeds 1-5)")
        verdict = lambda e: "equivalent within +-0.5 deg" if e else "not shown equivalent"
        p = out["paired"]
        if p["equivalent"] is None: print("paired (the rule):", p["why"])
        else: print("paired (the rule), seeds %s: fast - Code %.3f deg (sd %.3f), 90%% CI [%.3f, %.3f]: %s" % (
            p["seeds"], p["mean_difference_deg"], p["sd_difference_deg"], *p["ci90_deg"], verdict(p["equivalent"])))
        w = out["unpaired_welch"]
        if w["equivalent"] is None: print("unpaired (the earlier rule):", w["why"])
        else: print("unpaired (the earlier rule): fast - Code %.3f deg, 90%% CI [%.3f, %.3f] (Welch dof %.1f): %s" % (
            w["difference_deg"], *w["ci90_deg"], w["welch_dof"], verdict(w["equivalent"])))

if __name__ == "__main__":
    if len(sys.argv) < 2: sys.exit(__doc__)
    main(sys.argv[1], "--json" in sys.argv)
