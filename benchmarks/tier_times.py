"""What a tier's runs cost, from a report folder: python benchmarks/tier_times.py DIR [DIR ...]
[--since "YYYY-MM-DD HH:MM:SS"] [--markdown].

Reads every DIR/SCENE/CASE/metrics.json (wall time, steps, particles) and run.log (its first
and last time stamps) and prints per scene: the runs, their summed wall time, the median wall
time per particle-step, and the span from the first run's start to the last run's end. With
several folders (e.g. a report whose verification scenes were reused from another) the scenes
of all are listed. ``--since`` counts only runs that started after that moment (the runs a
rebuild made, not the ones it reused). Wall times are each run's own on its one numba thread
under ``spf verify --jobs 2``, so the sum over runs is about twice the span on 2 cores.
"""

import argparse
import json
import statistics
from datetime import datetime
from pathlib import Path

STAMP = "%Y-%m-%d %H:%M:%S"


def _stamps(log):
    lines = [line for line in log.read_text().splitlines() if line[:4].isdigit()]
    if not lines:
        return None
    return (datetime.strptime(lines[0][:19], STAMP), datetime.strptime(lines[-1][:19], STAMP))


def runs(folder, since=None):
    """[(scene, case, wall_s, steps, particles, start, end)] of a report folder."""
    out = []
    for metrics in sorted(Path(folder).glob("*/*/metrics.json")):
        data = json.loads(metrics.read_text())
        log = metrics.with_name("run.log")
        stamps = _stamps(log) if log.exists() else None
        if stamps is None or (since and stamps[0] < since):
            continue
        out.append((data["scene"], data.get("case", metrics.parent.name), float(data["wall_s"]),
                    int(data.get("steps") or 0), int(data.get("n_particles") or 0), *stamps))
    return out


def table(all_runs):
    """{scene: (runs, summed wall s, median us per particle-step, first start, last end)}."""
    out = {}
    for scene in sorted({r[0] for r in all_runs}):
        mine = [r for r in all_runs if r[0] == scene]
        per_step = [r[2] / (r[3] * r[4]) * 1e6 for r in mine if r[3] and r[4]]
        out[scene] = (len(mine), sum(r[2] for r in mine),
                      statistics.median(per_step) if per_step else float("nan"),
                      min(r[5] for r in mine), max(r[6] for r in mine))
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folders", nargs="+", help="report folders (DIR/SCENE/CASE/metrics.json)")
    parser.add_argument("--since", help="only runs started after this time stamp (YYYY-MM-DD "
                                        "HH:MM:SS, as in run.log)")
    parser.add_argument("--markdown", action="store_true", help="a markdown table")
    args = parser.parse_args(argv)
    since = datetime.strptime(args.since, STAMP) if args.since else None
    all_runs = [r for folder in args.folders for r in runs(folder, since)]
    if not all_runs:
        parser.error("no runs with metrics.json and a time-stamped run.log in those folders")
    rows = table(all_runs)
    head = ("scene", "runs", "run time [h]", "median wall per particle-step [us]", "first start",
            "last end")
    if args.markdown:
        print("| " + " | ".join(head) + " |\n|" + "---|" * len(head))
    for scene, (n, wall, per_step, start, end) in rows.items():
        cells = (scene, str(n), f"{wall / 3600:.2f}", f"{per_step:.2f}", start.strftime(STAMP),
                 end.strftime(STAMP))
        print("| " + " | ".join(cells) + " |" if args.markdown else "  ".join(cells))
    start, end = min(r[5] for r in all_runs), max(r[6] for r in all_runs)
    total = sum(r[2] for r in all_runs)
    print(f"\n{len(all_runs)} runs, run time {total / 3600:.2f} h, "
          f"{(end - start).total_seconds() / 3600:.2f} h end to end "
          f"({start.strftime(STAMP)} to {end.strftime(STAMP)})")


if __name__ == "__main__":
    main()
