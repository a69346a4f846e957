"""Figures and the report section of ``spf bench``, drawn from bench.csv (never from re-runs).

Per scene: CPU time against each of its error panels, spf's points with the Pareto front (the
points no other point beats in both time and error), and SWIFT's points beside them: measured
ones (time and error, from benchmarks/results/side_by_side_*.json, written by
benchmarks/swift_side_by_side.py on the same particles) and, as horizontal lines, the errors
reference/peers/README.md gives without a time.
"""

import json
import math
import os
import re
from pathlib import Path

from spf.snapshot import git_revision

REPOSITORY = Path(__file__).resolve().parents[2]
SIDE_BY_SIDE = REPOSITORY / "benchmarks" / "results"
PEERS_README = REPOSITORY / "reference" / "peers" / "README.md"


def _value(row_value):
    try:
        return float(row_value)
    except (TypeError, ValueError):
        return float("nan")


def point_metrics(rows):
    """{point: {"timing": row, "metrics": {metric: (measured, tolerance)}}} in sweep order."""
    out = {}
    for row in rows:
        entry = out.setdefault(row["point"], {"timing": row, "metrics": {}})
        entry["metrics"][row["metric"]] = (_value(row["measured"]), _value(row["tolerance"]))
    return out


def panel_value(panel, metrics, params=None):
    """A panel's error for one point: the sum of its rows (NaN if any is missing)."""
    total = 0.0
    for pattern in panel.rows:
        name = pattern.format(**(params or {})) if "{" in pattern else pattern
        if name.startswith("*") and name.endswith("*"):  # the first row containing it
            matches = [k for k in metrics if name[1:-1] in k]
            name = matches[0] if matches else None
        elif name.endswith("*"):  # the first row starting with it
            matches = [k for k in metrics if k.startswith(name[:-1])]
            name = matches[0] if matches else None
        if name not in metrics:
            return float("nan")
        measured, tolerance = metrics[name]
        value = tolerance / abs(measured) if panel.relative else measured
        total += abs(value - panel.offset) / panel.scale
    return total


def pareto_front(xy):
    """Indices of the points not beaten in both coordinates (lower is better), by x."""
    order = sorted((i for i, (x, y) in enumerate(xy) if math.isfinite(x) and math.isfinite(y)),
                   key=lambda i: (xy[i][0], xy[i][1]))
    front, best = [], math.inf
    for i in order:
        if xy[i][1] < best:
            front.append(i)
            best = xy[i][1]
    return front


def fronts(sweep, entries, cpu, errors):
    """Pareto fronts as lists of point indices: one over all points of a scene run, whose error
    falls with resolution (time buys accuracy); one per particle number for a force
    evaluation, whose error at a given N is all the opening angle or mesh buys."""
    labels = list(entries)
    if sweep.timer == "run" or not sweep.resolution:
        groups = [list(range(len(labels)))]
    else:
        by_n = {}
        for i, label in enumerate(labels):
            by_n.setdefault(_params(entries[label]).get(sweep.resolution), []).append(i)
        groups = list(by_n.values())
    return [[group[k] for k in pareto_front([(cpu[i], errors[i]) for i in group])]
            for group in groups]


def swift_measured(scene, results=SIDE_BY_SIDE, code="swift"):
    """[(label, cpu_s, {metric: (value, nan)}, particle updates, N)] for a scene, from the
    JSON files benchmarks/swift_side_by_side.py writes (the code's least-CPU repeat)."""
    out = []
    for path in sorted(Path(results).glob("side_by_side_*.json")):
        record = json.loads(path.read_text())
        if record.get("scene") != scene:
            continue
        best = record["best"][code]
        metrics = {k: (_value(v), float("nan")) for k, v in best["errors"].items()}
        name = "SWIFT" if code == "swift" else f"spf {record.get('spf_revision', '')}".strip()
        out.append((f"{name} {record['resolution']}, {record.get('threads', '?')} threads",
                    float(best["cpu_s"]), metrics,
                    best["particle_updates"], record["n_particles"]))
    return out


def swift_readme(scene, readme=PEERS_README):
    """[(label, {metric: (value, nan)})]: the SWIFT minimal values the peers README tabulates."""
    from .bench import SOD_L1

    if not Path(readme).exists():
        return []
    text = Path(readme).read_text()
    out = []
    if scene == "sod":
        for resolution, *values in re.findall(
                r"\|\s*SWIFT minimal, Sod (\d+)\s*\|\s*([\d.]+)\s*\|\s*([\d.]+)\s*\|\s*([\d.]+)",
                text):
            out.append((f"SWIFT {resolution} (peers README)",
                        {n: (float(v), float("nan")) for n, v in zip(SOD_L1, values)}))
    elif scene == "sedov":
        for resolution, radius, peak in re.findall(
                r"\|\s*SWIFT minimal, Sedov (\d+)\^3[^|]*\|\s*([\d.]+)\s*\|\s*([\d.]+)", text):
            out.append((f"SWIFT {resolution}^3 (peers README)",
                        {"shock radius r_peak/R": (float(radius), float("nan")),
                         "peak density": (float(peak), float("nan"))}))
    return out


def _params(entry):
    overrides = json.loads(entry["timing"]["overrides"])
    return {k: tuple(v) if isinstance(v, list) else v for k, v in overrides.items()}


def scene_figure(sweep, rows, out_dir):
    """bench_SCENE.png: CPU time against each panel's error; None if there is nothing to draw."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    entries = point_metrics(rows)
    if not entries or not sweep.panels:
        return None
    labels = list(entries)
    cpu = [_value(entries[k]["timing"]["cpu_s"]) for k in labels]
    fig, axes = plt.subplots(1, len(sweep.panels), figsize=(5.2 * len(sweep.panels), 4.2),
                             squeeze=False)
    knobs = sorted({entries[k]["timing"]["knob"] for k in labels})
    colours = {knob: f"C{i}" for i, knob in enumerate(knobs)}
    for ax, panel in zip(axes[0], sweep.panels):
        errors = [panel_value(panel, entries[k]["metrics"], _params(entries[k])) for k in labels]
        for knob in knobs:
            chosen = [i for i, k in enumerate(labels) if entries[k]["timing"]["knob"] == knob]
            ax.plot([cpu[i] for i in chosen], [errors[i] for i in chosen], "o",
                    color=colours[knob], ms=6, label=f"spf, {knob}" if knob else "spf, defaults")
            for i in chosen:
                timing = entries[labels[i]]["timing"]
                text = (f"{knob}={timing['knob_value']}" if knob
                        else _short(labels[i], sweep.resolution))
                ax.annotate(text, (cpu[i], errors[i]),
                            fontsize=6, xytext=(3, 3), textcoords="offset points")
        for k, front in enumerate(fronts(sweep, entries, cpu, errors)):
            ax.step([cpu[i] for i in front], [errors[i] for i in front], where="post",
                    color="k", lw=1.0, ls="--", label="Pareto front (spf)" if k == 0 else None)
            ax.plot([cpu[i] for i in front], [errors[i] for i in front], "o", mfc="none",
                    mec="k", ms=11)
        swift_x, swift_y = [], []
        for label, seconds, metrics, _, _ in swift_measured(sweep.swift) if sweep.swift else ():
            value = panel_value(panel, metrics)
            if math.isfinite(value):
                swift_x.append(seconds)
                swift_y.append(value)
                ax.plot(seconds, value, "*", color="red", ms=12)
                ax.annotate(label, (seconds, value), fontsize=7, color="red", xytext=(4, -9),
                            textcoords="offset points")
        for label, metrics in swift_readme(sweep.swift) if sweep.swift else ():
            value = panel_value(panel, metrics)
            if math.isfinite(value):
                swift_y.append(value)
                ax.axhline(value, color="red", ls=":", lw=0.8)
                ax.annotate(label + ", no time", (0.02, value), xycoords=("axes fraction", "data"),
                            fontsize=6, color="red", xytext=(0, 2), textcoords="offset points")
        ax.set(xlabel="CPU time [s] (all threads of the run)", ylabel=panel.label,
               title=f"{sweep.scene}: {panel.label}")
        _log_axes(ax, cpu + swift_x, errors + swift_y)
        ax.legend(fontsize=6, loc="best")
    timing = entries[labels[0]]["timing"]
    loads = [_value(entries[k]["timing"]["load_before"]) for k in labels]
    under_load = ": times under load" if max(loads) > (os.cpu_count() or 1) else ""
    fig.text(0.01, 0.005, f"spf {timing['git_revision'] or git_revision()} | "
             f"NUMBA_NUM_THREADS {timing['threads']} | load (1 min) {min(loads):.1f}-"
             f"{max(loads):.1f}{under_load}\nSWIFT minimal: benchmarks/results (stars), "
             "reference/peers/README.md (dotted)", fontsize=7, color="0.35", ha="left",
             va="bottom")
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    path = Path(out_dir) / f"bench_{sweep.scene}.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _log_axes(ax, xs, ys):
    """Log axes padded by a factor 1.6 each way and labelled at 1, 2, 5 x 10^k: a sweep often
    spans less than a decade, where matplotlib's default log ticks carry no label."""
    from matplotlib.ticker import FuncFormatter, LogLocator

    for axis, data, setter, scale in ((ax.xaxis, xs, ax.set_xlim, ax.set_xscale),
                                      (ax.yaxis, ys, ax.set_ylim, ax.set_yscale)):
        data = [v for v in data if math.isfinite(v) and v > 0]
        if not data:
            continue
        scale("log")
        setter(min(data) / 1.6, max(data) * 1.6)
        axis.set_major_locator(LogLocator(base=10.0, subs=(1.0, 2.0, 5.0)))
        axis.set_major_formatter(FuncFormatter(lambda value, _: f"{float(f'{value:.2g}'):g}"))
        axis.set_minor_formatter(FuncFormatter(lambda value, _: ""))


def _short(label, resolution):
    if resolution and label.startswith(f"{resolution}="):
        return label.split(",")[0]
    return label


def bench_section(bench_dir, relative_to=None):
    """Markdown for the verification report: the throughput table (particle updates per second
    per scene, the machine's core count) and the run-time-against-error figures.

    ``bench_dir`` holds bench.csv and bench.json (``spf bench --out``); figure links are made
    relative to ``relative_to`` (the report's folder), default ``bench_dir``.
    """
    from .bench import SWEEPS, read_csv, rows_of

    bench_dir = Path(bench_dir)
    if not (bench_dir / "bench.csv").exists():
        return ("## Run time against error\n\nNo bench results in "
                f"{bench_dir} (run `spf bench --quick --out {bench_dir}`).\n")
    meta = json.loads((bench_dir / "bench.json").read_text())
    rows = read_csv(bench_dir / "bench.csv")
    loads = [_value(r["load_before"]) for r in rows] + [_value(r["load_after"]) for r in rows]
    lines = ["## Run time against error", "",
             f"`spf bench{' --quick' if meta['quick'] else ''}` at spf {meta['git_revision']}, "
             f"{meta['date']}: {meta['cores']} cores, NUMBA_NUM_THREADS {meta['threads']}, "
             f"best of {meta['repeats']} run(s) per point, {meta['duration_s'] / 60:.1f} min in "
             f"all. The machine's load average (1 min) ran from {min(loads):.1f} to "
             f"{max(loads):.1f} during the runs"
             + (f", above its {meta['cores']} cores: other jobs slowed these times, CPU "
                "times less than wall times." if max(loads) > meta["cores"] else "."), "",
             "### Throughput", "",
             "Particle updates per second at each scene's largest point with default knobs "
             "(a force-evaluation scene: particles per evaluation).", "",
             "| scene | point | N | steps | particle updates | CPU [s] | wall [s] | "
             "updates / CPU-s | updates / wall-s |", "|---|---|---|---|---|---|---|---|---|"]
    for sweep in SWEEPS:
        entries = point_metrics(rows_of(rows, sweep.scene))
        defaults = [e["timing"] for e in entries.values() if not e["timing"]["knob"]]
        if not defaults:
            continue
        t = max(defaults, key=lambda r: int(r["n_particles"]))
        updates, cpu, wall = int(t["particle_updates"]), _value(t["cpu_s"]), _value(t["wall_s"])
        lines.append(f"| {sweep.scene} | {t['point']} | {int(t['n_particles']):,} | {t['steps']} "
                     f"| {updates:,} | {cpu:.3g} | {wall:.3g} | {updates / cpu:.3g} | "
                     f"{updates / wall:.3g} |")
    for sweep in SWEEPS:
        for code in ("spf", "swift") if sweep.swift else ():
            for label, seconds, _, updates, n in swift_measured(sweep.swift, code=code):
                lines.append(f"| {sweep.scene} ({label}, side by side) | - | {n:,} "
                             f"| - | {updates:,} | {seconds:.3g} | - | {updates / seconds:.3g} "
                             "| - |")
    lines += ["", "### Figures", "",
              "CPU time against error; dashed: spf's Pareto front (no other point is both "
              "faster and more accurate); red stars: SWIFT minimal SPH measured on the same "
              "particles; red dotted: SWIFT errors from reference/peers/README.md (no time).", ""]
    base = Path(relative_to) if relative_to is not None else bench_dir
    for scene, name in meta.get("figures", {}).items():
        link = Path(os.path.relpath(bench_dir / name, base))
        front = _front_text(next(s for s in SWEEPS if s.scene == scene), rows_of(rows, scene))
        lines += [f"![{scene}: run time against error]({link.as_posix()})", "", front, ""]
    return "\n".join(lines) + "\n"


def _front_text(sweep, rows):
    entries = point_metrics(rows)
    labels = list(entries)
    if not labels or not sweep.panels:
        return ""
    panel = sweep.panels[0]
    cpu = [_value(entries[k]["timing"]["cpu_s"]) for k in labels]
    errors = [panel_value(panel, entries[k]["metrics"], _params(entries[k])) for k in labels]
    listed = " | ".join("; ".join(f"{labels[i]} ({cpu[i]:.2g} CPU-s, {errors[i]:.3g})"
                                  for i in front)
                        for front in fronts(sweep, entries, cpu, errors) if front)
    return f"{sweep.scene}, Pareto front in {panel.label}: {listed or 'no finite points'}."
