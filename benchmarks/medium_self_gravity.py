"""Does drag_decelerating need the hot medium's gravity on itself? Paired seeds, with and without.

    python benchmarks/medium_self_gravity.py --run DIR [--seeds 0 1 ...]   # the runs (spf run)
    python benchmarks/medium_self_gravity.py --collect DIR                 # -> the JSON record
    python benchmarks/medium_self_gravity.py                               # -> the markdown

The model is drag_decelerating's M=1/3 x1 (500 km/s in 1e8 K gas; the longest of the paper's
decelerating runs, where the wake's own gravity has longest to act), seed k meaning
glass_seed = clump_seed = k, each seed run with ``medium_self_gravity`` true and false. A run
folder's arm and seed are read from its params.json, never from its name.

The rule was fixed before any run was read: the medium's gravity on itself is left out when,
for R_eff and V_end/V_0, the mean paired shift |mean(d_k)|, d_k = X(without) - X(with), is at
most half the realisation scatter s (the standard deviation over seeds of the arm with it).
That rule named R_eff and V_end/V_0 as the quantities the tier judges; the tier also judges the
remora counts (Mach 1/3 within a factor 2 of 44; Mach 1 "none", at most 2), and the rebuild
without the medium's gravity flipped the Mach-1 verdict. So the record states the verdict of
the rule as fixed and of the same rule over every quantity the tier judges (TIER_JUDGED),
corrected after the runs and said so, with the Mach 1 x1 model's three seeds from the reports
beside the Mach 1/3 test. The paired t = mean(d)/SE is reported for every quantity.
"""

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
from pathlib import Path

from comparisons.common.profiles import measured_value

HERE = Path(__file__).resolve().parent
RECORD = HERE / "results" / "medium_self_gravity.json"
MARKDOWN = HERE / "results" / "medium_self_gravity.md"
MODEL = {"temperature_k": "1e8", "velocity_kms": "500"}
MODELS = {(1e8, 500.0): "M=1/3 x1", (1e7, 500.0): "M=1 x1"}  # (T [K], V [km/s]): the name
JUDGED = ("R_eff", "V_end / V_0")  # as the rule was fixed
TIER_JUDGED = (*JUDGED, "remoras")  # what the tier judges (comparisons.drag.decelerating_rows)
QUANTITIES = (*JUDGED, "remoras", "correlation shell: radius",
              "correlation shell: 1 + xi at the peak")
SHIFT_OF_SCATTER = 0.5  # RULE: a shift of at most half the realisation scatter is left out
RULE = ("left out when, for R_eff and V_end/V_0, |mean paired shift| <= "
        f"{SHIFT_OF_SCATTER} x the realisation scatter of the runs with it")


def run(folder, seeds):
    """Each seed with and without the medium's self-gravity, two at a time (spf run)."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    commands = []
    for seed in seeds:
        for arm in ("true", "false"):
            sets = [*(f"{k}={v}" for k, v in MODEL.items()), f"glass_seed={seed}",
                    f"clump_seed={seed}", f"medium_self_gravity={arm}"]
            commands.append(["spf", "run", "drag_decelerating",
                             *(a for s in sets for a in ("--set", s)),
                             "--out", str(folder / f"seed{seed}_self_gravity_{arm}")])
    env = {**os.environ, "NUMBA_NUM_THREADS": "1"}
    running = []
    for command in commands:
        while len(running) >= 2:
            running.pop(0).wait()
        print(" ".join(command), flush=True)
        running.append(subprocess.Popen(command, env=env))
    for process in running:
        process.wait()


def collect(folders):
    """The record's runs from their folders (metrics.json and params.json)."""
    runs = []
    for folder in sorted(Path(f) for f in folders):
        params = json.loads((folder / "params.json").read_text())
        metrics = json.loads((folder / "metrics.json").read_text())
        p = params["parameters"]
        model = MODELS.get((p["temperature_k"], p["velocity_kms"]))
        if params["scene"] != "drag_decelerating" or model is None:
            raise SystemExit(f"{folder}: not one of drag_decelerating's models {MODELS}")
        if p["glass_seed"] != p["clump_seed"]:
            raise SystemExit(f"{folder}: glass_seed {p['glass_seed']} != clump_seed "
                             f"{p['clump_seed']}")
        runs.append({"model": model, "seed": p["glass_seed"],
                     "self_gravity": p["medium_self_gravity"],
                     "values": {q: measured_value(metrics, q) for q in QUANTITIES},
                     "wall_s": metrics["wall_s"], "steps": metrics["steps"],
                     "particle_updates": metrics["particle_updates"],
                     "code_hash": metrics["code_hash"], "git_revision": metrics["git_revision"],
                     "clean": metrics["clean"]})
    return {"rule": RULE, "runs": sorted(runs, key=lambda r: (r["model"], r["seed"],
                                                             not r["self_gravity"]))}


def paired_shift(on, off):
    """Paired seeds of a reference arm (on) and a changed one (off): the means, the mean shift
    d = off - on with its standard error and t, the reference arm's scatter over the seeds."""
    d = [b - a for a, b in zip(on, off)]
    shift = statistics.mean(d)
    se = statistics.stdev(d) / math.sqrt(len(d))
    return {"with": statistics.mean(on), "without": statistics.mean(off), "shift": shift,
            "se": se, "t": shift / se if se else math.inf, "scatter": statistics.stdev(on),
            "per_seed": d}


def paired(record, model="M=1/3 x1"):
    """(seeds, {quantity: dict(with, without, shift, se, t, scatter, per_seed)}, (timed seeds,
    {arm: wall s})) of one model over the seeds run in both arms."""
    arms = {(r["seed"], r["self_gravity"]): r for r in record["runs"]
            if r["model"] == model}
    seeds = sorted(s for s, g in arms if g and (s, False) in arms)
    out = {q: paired_shift([arms[s, True]["values"][q] for s in seeds],
                           [arms[s, False]["values"][q] for s in seeds]) for q in QUANTITIES}
    # run time only where both arms were made in one sitting (one revision): equal load
    timed = [s for s in seeds if arms[s, True]["git_revision"] == arms[s, False]["git_revision"]]
    wall = {g: sum(arms[s, g]["wall_s"] for s in timed) for g in (True, False)}
    return seeds, out, (timed, wall)


def shift_row(quantity, r, judged):
    """A markdown table row of one quantity's paired_shift: means, shift, SE, t, shift/scatter."""
    ratio = abs(r["shift"]) / r["scatter"] if r["scatter"] else math.inf
    return (f"| {quantity} | {r['with']:.4g} | {r['without']:.4g} | {r['shift']:+.3g} | "
            f"{r['se']:.2g} | {r['t']:+.2f} | {ratio:.2f} | {'yes' if judged else 'no'} |")


def holds(rows, quantities):
    """The rule: every quantity's |mean shift| at most SHIFT_OF_SCATTER x its scatter."""
    return all(abs(rows[q]["shift"]) <= SHIFT_OF_SCATTER * rows[q]["scatter"] for q in quantities)


def markdown(record):
    models = sorted({r["model"] for r in record["runs"]}, reverse=True)
    hashes = sorted({r["code_hash"] for r in record["runs"]})
    lines = [
        "# drag_decelerating with and without the hot medium's gravity on itself",
        "",
        f"Generated by `python3 benchmarks/medium_self_gravity.py` from medium_self_gravity.json "
        f"({len(record['runs'])} runs: {', '.join(models)}, each seed with and without; run "
        f"code {', '.join(hashes)}, which differ in that parameter's default alone; every run "
        f"from a clean tree: {all(r['clean'] for r in record['runs'])}).",
        "",
        f"Rule, fixed before any run was read: the medium's self-gravity is {record['rule']}. "
        "d = value without - value with, per seed; SE its standard error over the seeds; "
        "scatter: the standard deviation over the seeds of the runs with it.", ""]
    verdicts = {}
    for model in models:
        seeds, rows, (timed, wall) = paired(record, model)
        verdicts[model] = (holds(rows, JUDGED), holds(rows, TIER_JUDGED))
        lines += [f"## {model}, seeds {', '.join(map(str, seeds))}", "",
                  "| quantity | with (mean) | without (mean) | shift | SE | t | shift / scatter | "
                  "judged by the tier |", "|---|---|---|---|---|---|---|---|"]
        lines += [shift_row(q, r, q in TIER_JUDGED) for q, r in rows.items()]
        lines += ["", "| d per seed | " + " | ".join(f"seed {s}" for s in seeds) + " |",
                  "|---|" + "---|" * len(seeds)]
        for q, r in rows.items():
            lines.append(f"| {q} | " + " | ".join(f"{x:+.3g}" for x in r["per_seed"]) + " |")
        if timed:
            lines += ["", f"Run time of seeds {', '.join(map(str, timed))} (both arms made in "
                      f"one sitting, two runs at a time on 2 cores): {wall[True] / 3600:.2f} h "
                      f"with it, {wall[False] / 3600:.2f} h without "
                      f"({wall[True] / wall[False]:.2f}x)."]
        lines.append("")
    as_fixed = all(v[0] for v in verdicts.values())
    corrected = all(v[1] for v in verdicts.values())
    lines += [f"Verdict of the rule as fixed ({' and '.join(JUDGED)}): "
              f"{'leave it out' if as_fixed else 'keep it'}.",
              "",
              f"Verdict over every quantity the tier judges ({', '.join(TIER_JUDGED)}; corrected "
              f"after the runs, because the rule as fixed left out the remora counts the tier "
              f"also judges): {'leave it out' if corrected else 'keep it'}"
              + ("" if corrected else " (" + "; ".join(
                  f"{m}: {', '.join(q for q in TIER_JUDGED if q not in JUDGED)} beyond "
                  f"{SHIFT_OF_SCATTER} x the scatter" for m, v in verdicts.items() if not v[1])
                 + ")") + "."]
    return "\n".join(lines) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--run", metavar="DIR", help="make the runs in DIR")
    parser.add_argument("--seeds", type=int, nargs="*", default=list(range(8)),
                        help="seeds to run (0-7)")
    parser.add_argument("--collect", metavar="DIR", nargs="+",
                        help="run folders to write the JSON record from")
    parser.add_argument("--record", default=str(RECORD), help="the JSON record (read/written)")
    parser.add_argument("--write", action="store_true", help=f"write {MARKDOWN.name}")
    args = parser.parse_args()
    if args.run:
        run(args.run, args.seeds)
        return
    if args.collect:
        Path(args.record).write_text(json.dumps(collect(args.collect), indent=1) + "\n")
        return
    text = markdown(json.loads(Path(args.record).read_text()))
    if args.write:
        MARKDOWN.write_text(text)
    sys.stdout.write(text)


if __name__ == "__main__":
    main()
