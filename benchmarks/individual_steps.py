"""Global against individual time steps on one scene case: python benchmarks/individual_steps.py
[sedov|sod] [resolution] [--set name=value ...].

Runs the case twice through the scene runner, once per ``time_stepping``, and writes
benchmarks/results/individual_steps_<scene><resolution>.json and .md: steps (substeps for
individual steps), particle updates (force evaluations of one particle: N per global step),
woken particles, wall and CPU time, and every check row the scene measures, side by side. Particle
updates and steps do not depend on the machine's load; wall and CPU times do (the record says
what the machine was doing).
"""

import json
import os
import platform
import sys
import time
from pathlib import Path

from comparisons.harness.runner import run_scene
from comparisons.scenes import sedov, sod
from spf.atomic import atomic_path
from spf.snapshot import git_revision

SCENES = {"sedov": sedov, "sod": sod}
MODES = ("global", "individual")
RESULTS = Path(__file__).resolve().parent / "results"


def _plain(value):
    """A JSON value: non-finite floats as null (the record's JSON is strict)."""
    if isinstance(value, float) and not value == value or value in (float("inf"), -float("inf")):
        return None
    return value


def measure(scene, overrides):
    rows = {}
    for mode in MODES:
        wall, cpu = time.perf_counter(), time.process_time()
        result, checks, summary = run_scene(scene, {**overrides, "time_stepping": mode},
                                            progress=False)
        rows[mode] = {"steps": result.steps, "particle_updates": result.particle_updates,
                      "woken": result.woken, "n_particles": result.particles.n,
                      "time": result.time, "wall_s": time.perf_counter() - wall,
                      "cpu_s": time.process_time() - cpu,
                      "checks": {c.check: {"measured": _plain(c.measured), "passed": c.passed,
                                           "tolerance": _plain(c.tolerance)} for c in checks}}
        print(f"{mode}: {result.steps} steps, {result.particle_updates} particle updates, "
              f"{rows[mode]['wall_s']:.1f} s wall", file=sys.stderr)
    return rows


def markdown(name, overrides, rows, machine):
    g, i = rows["global"], rows["individual"]
    lines = [f"# {name}: global against individual time steps", "",
             f"Case: {json.dumps(overrides)}; {g['n_particles']} particles; {machine}.", "",
             "| | global | individual | individual / global |", "|---|---|---|---|"]
    for key, label in (("steps", "steps (substeps)"), ("particle_updates", "particle updates"),
                       ("woken", "woken particles"), ("wall_s", "wall s"), ("cpu_s", "CPU s")):
        ratio = f"{i[key] / g[key]:.3f}" if g[key] else "-"
        lines.append(f"| {label} | {g[key]:.4g} | {i[key]:.4g} | {ratio} |")
    lines += ["", "| check | global | individual | individual / global - 1 |",
              "|---|---|---|---|"]
    for check, row in g["checks"].items():
        other = i["checks"].get(check)
        if other is None:
            continue
        verdict = {True: " PASS", False: " FAIL", None: ""}
        if row["measured"] is None or other["measured"] is None:
            continue
        change = (other["measured"] / row["measured"] - 1.0) if row["measured"] else float("nan")
        lines.append(f"| {check} | {row['measured']:.5g}{verdict[row['passed']]} | "
                     f"{other['measured']:.5g}{verdict[other['passed']]} | {change:+.2e} |")
    return "\n".join(lines) + "\n"


def main(argv):
    name = argv[0] if argv else "sedov"
    scene = SCENES[name]
    resolution = int(argv[1]) if len(argv) > 1 else 32
    overrides = {"resolution": resolution}
    rest = argv[2:]
    while rest:
        if rest[0] != "--set" or len(rest) < 2:
            raise SystemExit(__doc__)
        key, value = rest[1].split("=", 1)
        overrides[key] = json.loads(value) if value[:1] in "0123456789-[{tf" else value
        rest = rest[2:]
    revision = git_revision()
    machine = (f"spf {revision}; {platform.machine()}, {os.cpu_count()} cores, NUMBA_NUM_THREADS="
               f"{os.environ.get('NUMBA_NUM_THREADS', 'all')}, load average "
               f"{os.getloadavg()[0]:.1f} at the start")
    rows = measure(scene, overrides)
    stem = RESULTS / f"individual_steps_{name}{resolution}"
    record = {"scene": name, "overrides": overrides, "revision": revision, "machine": machine,
              "runs": rows}
    with atomic_path(stem.with_suffix(".json")) as path:
        Path(path).write_text(json.dumps(record, indent=1, allow_nan=False) + "\n")
    with atomic_path(stem.with_suffix(".md")) as path:
        Path(path).write_text(markdown(name, overrides, rows, machine))
    print(stem.with_suffix(".md").read_text())


if __name__ == "__main__":
    main(sys.argv[1:])
