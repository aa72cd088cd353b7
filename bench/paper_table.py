"""The table of bench/paper.sh: each claim of Shen et al. against scaleup's figure, read from the
reports the rows wrote (verify's report.json, sweep's sweep.json, regimes.sh's summaries). A row whose run is missing is
listed as not run. Writes OUT/paper.json and prints the table.

    python3 bench/paper_table.py OUT COMMIT QUICK
"""
import glob
import json
import os
import sys

from fig13 import paper_regime

out, commit, quick = sys.argv[1], sys.argv[2], sys.argv[3] == "1"


def load(name, file):
    path = os.path.join(out, name, file)
    return json.load(open(path)) if os.path.exists(path) else None


def num(x, f="{:.3g}"):
    return "-" if x is None else f.format(x)


def criterion(verdict, name):
    return next(c for c in verdict["criteria"] if c["name"] == name)


def collapse_figures(r):
    """The verdict and the curve figures it rests on."""
    rms = criterion(r["verdict"], "curve_rms_distance")
    worst = criterion(r["verdict"], "curve_max_distance")
    return (f"{r['verdict']['words']}: RMS {num(rms['difference'])} / {num(rms['tolerance'])}, "
            f"max {num(worst['difference'])} / {num(worst['tolerance'])}")


def table2_collapse(name):
    r = load(name, "report.json")
    if not r:
        return None
    return collapse_figures(r), r["verdict"]["collapse"]


def table2_full_rsd(name):
    r = load(name, "report.json")
    if not r:
        return None
    s = [x["summary"] for x in r["scales"]]
    sampled = [x.get("rsd_at_end_of_spray_experiment_sampler") for x in s]
    every = [x.get("rsd_at_end_of_spray") for x in s]
    text = (f"five samples: {num(sampled[0])} (lab), {num(sampled[1])} (plant); every particle: "
            f"{num(every[0])}, {num(every[1])}")
    agree = all(x is not None and 0.09 <= x <= 0.109 for x in sampled)
    return text, agree


def table3(name):
    r = load(name, "report.json")
    if not r:
        return None
    text, ok = collapse_figures(r), r["verdict"]["collapse"]
    for s in r["scales"]:
        sm = s["summary"]
        at, end = sm.get("revolutions_to_rsd_0.1"), sm.get("spray_end_revolutions")
        text += f"; {s['name']} RSD 0.1 at {num(at)} of {num(end)} rev of spray"
        ok = ok and at is not None and end is not None and 0.8 <= at / end <= 1.2
    return text, ok


def froude_optimum(name):
    s = load(name, "sweep.json")
    if not s:
        return None
    fit = s["fit"]
    if "optimal_froude" not in fit:
        return f"no optimum: {fit.get('note', '')}", False
    lo, hi = fit["optimal_froude_interval"]
    # An interval spanning decades says nothing: the fit must also find the curvature.
    return (f"Fr {num(fit['optimal_froude'])} (95 %: {num(lo)} - {num(hi)}), "
            f"{fit['points']} runs, curvature {'' if fit['curvature_significant'] else 'not '}"
            f"significant", fit["paper_within_interval"] and fit["curvature_significant"])


def regimes(name):
    # bench/regimes.sh's runs, one directory per speed and wall friction. The paper gives no wall
    # friction: each one run is listed, and the row agrees where one of them gives Fig. 13's.
    runs = sorted(glob.glob(os.path.join(out, name, "rpm*_wall*", "summary.json")))
    if not runs:
        return None
    by_wall = {}
    for path in runs:
        d = json.load(open(path))
        wall = d["scene"]["wall"]["static_friction"]
        by_wall.setdefault(wall, {})[round(d["speed_rpm"], 3)] = d["regime"]
    parts, agree = [], False
    for wall, seen in sorted(by_wall.items(), reverse=True):
        seen = dict(sorted(seen.items()))
        matches = all(paper_regime(r) in (None, regime) for r, regime in seen.items())
        agree = agree or matches
        parts.append(f"mu_w {wall:g}: " + ", ".join(f"{rpm:g} rpm {regime}" for rpm, regime in seen.items()) +
                     (" (Fig. 13's)" if matches else ""))
    return "; ".join(parts), agree


def particle_size(name):
    s = load(name, "sweep.json")
    if not s:
        return None
    first = [(p["point"]["diameter_ratio"], p["curve"]["rsd"][0]) for p in s["points"]]
    text = "first RSD " + ", ".join(f"{num(x)} (D/d {r:g})" for r, x in first)
    rising = all(a[1] < b[1] for a, b in zip(first, first[1:]))
    # "As uniform after the same revolutions" is read as verify reads a scale-up: the curves of
    # one D/d and the next collapse within their replicate band (sweep.json "comparisons").
    # The paper finds it above D/d 10, so pairs that include D/d 10 or less are shown, not judged.
    above = True
    for c in s["comparisons"]:
        lo, hi = c["diameter_ratios"]
        v = c["verdict"]
        worst = criterion(v, "curve_max_distance") if v else None
        got = (f"{v['words']}, max {num(worst['difference'])} / {num(worst['tolerance'])}"
               if v else "not compared: " + c["reason"])
        text += f"; D/d {lo:g} against {hi:g}: {got}"
        if lo > 10:
            above = above and v is not None and v["process_scales"]
    return text, rising and above


rows = [
    ("table2_collapse", "Table 2's scale-up (20 -> 40 cm) collapses in revolutions",
     "collapse within error bars (Fig. 9B)", table2_collapse),
    ("table2_full_rsd", "RSD at the end of spray, full drums, five axial samples (Sec. 4.1)",
     "0.09-0.109", table2_full_rsd),
    ("table3_medium", "Table 3 slices 10 -> 20 cm collapse, RSD 0.1 at the end of spray",
     "collapse; RSD 0.1 at the end of spray (Fig. 12)", table3),
    ("table3_large", "Table 3 slices 10 -> 30 cm collapse, RSD 0.1 at the end of spray",
     "collapse; RSD 0.1 at the end of spray (Fig. 12)", table3),
    ("froude_optimum", "optimal Fr, 2nd-order fit of RSD at the end of spray against log10 Fr",
     "0.009 (Fig. 14)", froude_optimum),
    ("regimes", "regimes in the D = 20 cm, W = 8 cm slice",
     "slipping 1 rpm, rolling 10-25 rpm, cascading 50 rpm (Fig. 13)", regimes),
    ("particle_size", "smaller particles start at a larger RSD, uniform after the same revs",
     "Fig. 15A", particle_size),
]

def shell_command(cmd):
    """A row's command as a user types it: a bench script through bash, the rest through scaleup."""
    return ("bash " if cmd.startswith("bench/") else "scaleup ") + cmd


table = []
for name, claim, paper, read in rows:
    got = read(name)
    wall = os.path.join(out, name + ".wall")
    command = os.path.join(out, name + ".command")
    table.append({
        "row": name, "claim": claim, "paper": paper,
        "scaleup": got[0] if got else "not run",
        "agree": got[1] if got else None,
        "fidelity": "quick: D/d 16, one filling" if quick else "verify's default",
        "command": shell_command(open(command).read().strip()) if os.path.exists(command) else None,
        "wall_time_s": float(open(wall).read()) if os.path.exists(wall) else None,
    })

json.dump({"commit": commit, "quick": quick, "rows": table},
          open(os.path.join(out, "paper.json"), "w"), indent=2)
print(f"scaleup against Shen et al. at commit {commit} ({'quick' if quick else 'full'})")
for t in table:
    agree = {True: "agree", False: "DISAGREE", None: "-"}[t["agree"]]
    print(f"- {t['row']}: {agree} ({num(t['wall_time_s'], '{:.0f}')} s)\n"
          f"    paper:   {t['paper']}\n    scaleup: {t['scaleup']}\n    command: {t['command']}")
