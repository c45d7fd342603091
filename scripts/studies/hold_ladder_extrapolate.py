#!/usr/bin/env python3
"""The grain-size ladder's extrapolation to the paper's 50 mm (issue 28, item 4), by a rule fixed on
2026-12-22 before any run of the 100 mm or 75 mm rung existed (only 150 mm runs had been made):

    python3 scripts/studies/hold_ladder_extrapolate.py results/hold/ladder/ladder.csv [--json] [--csv OUT]
    python3 scripts/studies/hold_ladder_extrapolate.py --self-test   # the intervals' coverage on known lines

The rule. Runs are grouped by what they model (mu_s, mu_r, the fill rate, the rolling-torque frame and
the walls' spin rule), across grain diameters; each group's quantities are extrapolated on their own:
the centre-of-gravity shift (cog_shift_m, and at the maximum roll), the pile's repose angle, the
onset by the second detector (onset_above_baseline_deg) and the onset by the pre-registered rule
(onset_deg, only where every run of every rung has one; otherwise the rung's count without one is
reported and nothing is extrapolated).
1. Per rung (diameter d_k): the mean over seeds m_k of n_k runs; the replicate sd s pooled over the
   rungs with two or more seeds (dof = sum of n_k - 1).
2. One rung: no trend can be told (said so, with the rung's mean and sd).
3. Two or more rungs: m_k = a + b d_k by least squares weighted by n_k (a common sd s); the value at
   d = 50 mm, a + 0.05 b, with its standard error from s and the fit's design, and a 95 % interval
   with Student's t on the replicate dof. The slope b per 50 mm of grain with its 95 % interval:
   "depends on the grain size" where it excludes 0, else "no dependence detected" with the interval.
4. Converged: the change from the second-finest rung to the finest (m_finest - m_next) with its 95 %
   interval lies inside a margin stated now: 1.0 deg for an onset or the pile angle, 0.10 m for a
   shift (the paper's 16.0 deg and 1.3 m: about 6 % and 8 %). Otherwise "not converged", with the
   numbers. Straight in d is the simplest trend three rungs can test; the fit's residuals are listed
   so that a curved trend shows.
"""
import csv, json, math, os, sys
from collections import defaultdict

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import study_args  # noqa: E402
import student_t  # noqa: E402

QUANTITIES = [("cog_shift_m", "m", 0.10), ("cog_shift_at_max_roll_m", "m", 0.10), ("pile_repose_deg", "deg", 1.0),
              ("onset_above_baseline_deg", "deg", 1.0), ("onset_deg", "deg", 1.0)]
GROUP = ("mu_s", "mu_r", "fill_t_h", "rolling_torque_frame", "rolling_at_walls")
D_TARGET = 0.05  # [m] the paper's grain


def t975(dof):
    """Two-sided 95 % quantile of Student's t (student_t.py); infinite without dof."""
    return student_t.t_quantile(0.975, dof) if dof > 0 else float("inf")


def num(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return None


def extrapolate(rungs, margin):
    """rungs: {d_m: [values]} -> the rule's outcome for one quantity of one group."""
    ds = sorted(rungs)
    means = {d: sum(rungs[d]) / len(rungs[d]) for d in ds}
    ss = dof = 0.0
    for d in ds:
        vs = rungs[d]
        if len(vs) > 1:
            ss += sum((v - means[d]) ** 2 for v in vs)
            dof += len(vs) - 1
    s = math.sqrt(ss / dof) if dof > 0 else float("nan")
    out = dict(rungs=[dict(diameter_mm=round(d * 1000, 3), n=len(rungs[d]), mean=means[d]) for d in ds],
               replicate_sd=s, replicate_dof=int(dof))
    if len(ds) < 2:
        out["verdict"] = "one grain size: no trend can be told"
        return out
    # weighted least squares (weights n_k) of the means against d
    w = {d: len(rungs[d]) for d in ds}
    sw = sum(w.values()); swd = sum(w[d] * d for d in ds); swdd = sum(w[d] * d * d for d in ds)
    swm = sum(w[d] * means[d] for d in ds); swdm = sum(w[d] * d * means[d] for d in ds)
    det = sw * swdd - swd * swd
    b = (sw * swdm - swd * swm) / det
    a = (swm - b * swd) / sw
    x0 = D_TARGET
    var0 = (swdd - 2 * x0 * swd + x0 * x0 * sw) / det  # x0^T (X^T W X)^-1 x0
    t = t975(dof)
    value = a + b * x0
    se = s * math.sqrt(var0) if s == s else float("nan")
    se_b = s * math.sqrt(sw / det) if s == s else float("nan")
    slope = b * 0.05
    out.update(value_at_50mm=value, se_at_50mm=se, ci95_at_50mm=[value - t * se, value + t * se],
               slope_per_50mm=slope, slope_ci95_per_50mm=[slope - t * se_b * 0.05, slope + t * se_b * 0.05],
               residuals=[dict(diameter_mm=round(d * 1000, 3), residual=means[d] - (a + b * d)) for d in ds])
    lo_b, hi_b = out["slope_ci95_per_50mm"]
    out["grain_size"] = ("depends on the grain size" if (lo_b > 0 or hi_b < 0) else "no dependence detected")
    f, nxt = ds[0], ds[1]
    step = means[f] - means[nxt]
    se_step = s * math.sqrt(1 / len(rungs[f]) + 1 / len(rungs[nxt])) if s == s else float("nan")
    ci = [step - t * se_step, step + t * se_step]
    out.update(last_step=step, last_step_ci95=ci, margin=margin,
               verdict="converged within the margin" if (ci[0] > -margin and ci[1] < margin) else "not converged")
    return out


def main(path, as_json, out_csv):
    groups = defaultdict(lambda: defaultdict(lambda: defaultdict(list)))
    missing = defaultdict(lambda: defaultdict(int))
    for r in csv.DictReader(open(path)):
        d = num(r.get("diameter_mm"))
        if d is None:
            continue
        key = tuple(r.get(k, "") for k in GROUP)
        for q, _, _ in QUANTITIES:
            v = num(r.get(q))
            if v is None:
                missing[(key, q)][d / 1000] += 1
            else:
                groups[key][q][d / 1000].append(v)
    results = []
    for key in sorted(groups):
        for q, unit, margin in QUANTITIES:
            rungs = groups[key][q]
            gap = missing.get((key, q), {})
            entry = dict(group=dict(zip(GROUP, key)), quantity=q, unit=unit)
            if q == "onset_deg" and gap:
                entry.update(verdict="not extrapolated: runs without an onset by the rule",
                             without_onset={str(round(d * 1000)): n for d, n in sorted(gap.items())},
                             with_onset={str(round(d * 1000)): len(v) for d, v in sorted(rungs.items())})
            elif rungs:
                entry.update(extrapolate(rungs, margin))
            else:
                continue
            results.append(entry)
    if as_json:
        print(json.dumps(results, indent=1))
    else:
        for e in results:
            g = e["group"]
            head = "(%s, %s) fill %s %s %s  %s:" % (g["mu_s"], g["mu_r"], g["fill_t_h"], g["rolling_torque_frame"],
                                                 g["rolling_at_walls"], e["quantity"])
            if "value_at_50mm" in e:
                print(head, "50 mm %.3f [%.3f, %.3f] %s; slope %.3f per 50 mm [%.3f, %.3f]: %s; %s" % (
                    e["value_at_50mm"], *e["ci95_at_50mm"], e["unit"], e["slope_per_50mm"],
                    *e["slope_ci95_per_50mm"], e["grain_size"], e["verdict"]))
            else:
                print(head, e["verdict"], e.get("rungs", e.get("without_onset")))
    if out_csv:
        tmp = out_csv + ".tmp"
        with open(tmp, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["mu_s", "mu_r", "fill_t_h", "rolling_torque_frame", "rolling_at_walls", "quantity", "unit",
                        "rungs_mm", "value_at_50mm", "ci95_lo", "ci95_hi", "slope_per_50mm", "grain_size", "verdict"])
            for e in results:
                g = e["group"]
                w.writerow([g[k] for k in GROUP] + [e["quantity"], e["unit"],
                            " ".join(str(r["diameter_mm"]) for r in e.get("rungs", [])),
                            e.get("value_at_50mm", ""), *(e.get("ci95_at_50mm") or ["", ""]),
                            e.get("slope_per_50mm", ""), e.get("grain_size", ""), e["verdict"]])
        os.replace(tmp, out_csv)


def self_test(draws=3000):
    """The 95 % interval at 50 mm on constructed ladders with a known line (shift = 1.0 + 2.0 d, replicate
    sd 0.02 m, 3 seeds a rung): its coverage with three rungs (150, 100, 75 mm) and with two."""
    import random
    random.seed(7)
    out = {}
    for ds in ((0.15, 0.1, 0.075), (0.15, 0.1)):
        hit = 0
        for _ in range(draws):
            rungs = {d: [1.0 + 2.0 * d + random.gauss(0, 0.02) for _ in range(3)] for d in ds}
            lo, hi = extrapolate(rungs, 0.1)["ci95_at_50mm"]
            hit += lo <= 1.0 + 2.0 * D_TARGET <= hi
        out["%d rungs" % len(ds)] = hit / draws
    print(json.dumps({"coverage_of_the_95pct_interval": out, "draws": draws}))


if __name__ == "__main__":
    if "--self-test" in sys.argv:
        self_test()
        sys.exit(0)
    args, opts, flags = study_args.parse(sys.argv[1:], options=("--csv",), flags=("--json",))
    if len(args) != 1:
        sys.exit(__doc__)
    main(args[0], flags["--json"], opts["--csv"])
