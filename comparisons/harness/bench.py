"""``spf bench``: run time against error for every scene (issue 11).

Per scene a ``Sweep`` names the parameter that sets the particle number (its ladder) and the
knobs that trade speed for accuracy (N_SPH, the Courant factor, the tree opening angle, the P3M
mesh, the orbit step, the drag run length). Points: every ladder value at the scene's defaults,
and at each ladder value every knob value with the others at their defaults (one knob at a
time, not the product). Knobs are scene parameters, set through ``resolve_params``; a knob a
scene lacks (``courant`` until HydroOptions has it) is skipped with a message, so the axis
appears by itself once the parameter exists.

Each point records wall time, CPU time (``time.process_time``: every thread of this process),
steps, particle updates (steps x N for a global step; a result's ``particle_updates`` once
individual steps report it) and every row of the scene's own ``metrics`` in bench.csv (one row
per metric, long format), so the figures (bench_figures.py) are drawn from stored data. Before
each timed point its initial conditions are built once untimed (relaxed glasses and clumps are
cached), and each scene's cheapest point runs once untimed first (numba's cache).
"""

import csv
import dataclasses
import io
import json
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from types import SimpleNamespace

from ..common.jsonio import write_atomic, write_json
from ..scenes import sedov, sod
from .registry import get_scene
from .runner import SceneError, resolve_params, run_scene

COLUMNS = ("scene", "point", "knob", "knob_value", "overrides", "n_particles", "steps",
           "particle_updates", "wall_s", "cpu_s", "threads", "load_before", "load_after",
           "metric", "measured", "tolerance", "units", "kind", "passed", "git_revision")

# A force evaluation of 1e3 particles takes ~1 ms: time repeated calls for at least this long
# (and at most this many) so the clock's resolution and one interruption do not dominate.
FORCE_TIMING_S = 0.5
FORCE_CALLS_MAX = 200


@dataclass(frozen=True)
class Panel:
    """One error axis of a scene's figure: the sum of the named metric rows of a point.

    ``rows`` are format strings filled with the point's parameters (``{thetas[0]:g}``).
    ``relative``: divide each row's tolerance (an info row's 1-sigma error) by its value.
    ``offset``/``scale``: plot |measured - offset| / scale (a deficit against an exact value).
    """

    label: str
    rows: tuple
    relative: bool = False
    offset: float = 0.0
    scale: float = 1.0


@dataclass(frozen=True)
class Sweep:
    scene: str
    resolution: str = None  # the parameter that sets the particle number (None: fixed)
    ladder: tuple = ()
    quick_ladder: tuple = ()
    knobs: dict = field(default_factory=dict)  # parameter -> values (full sweep)
    quick_knobs: dict = field(default_factory=dict)
    panels: tuple = ()
    base: dict = field(default_factory=dict)  # overrides of every point
    warm_up: dict = field(default_factory=dict)  # overrides of the untimed warm-up run
    timer: str = "run"  # run: the whole scene run; tree, p3m: one force evaluation
    swift: str = None  # scene name in benchmarks/results/side_by_side_*.json and peers README
    quick: bool = True  # False: full sweep only (minutes per point)


# The scenes' own row names (comparisons/scenes/sod.py, sedov.py metrics).
SOD_L1 = tuple(f"L1 {f} in {sod.WINDOW[0]} < x < {sod.WINDOW[1]}" for f in sod.FIELDS)
SEDOV_SHELL = f"{sedov.SHELL[0]} < r/R < {sedov.SHELL[1]}"
N_SPH = {"n_sph": (32, 40, 64)}
COURANT = {"courant": (0.15, 0.6)}

SWEEPS = (
    Sweep("sod", "resolution", (32, 64, 128), (32,), {**N_SPH, **COURANT},
          {"n_sph": (32,), **COURANT},
          (Panel("L1 density + v_x + pressure", SOD_L1), Panel("L1 density", SOD_L1[:1])),
          warm_up={"t_end": 0.002}, swift="sod"),
    Sweep("sedov", "resolution", (16, 32, 64), (16,), {**N_SPH, **COURANT},
          {"n_sph": (32,), **COURANT},
          # the first row of each name: judged against the peer ("... vs SWIFT at N") at the
          # resolutions with a peer snapshot, measured only at the others
          (Panel(f"L1 density in {SEDOV_SHELL}", (f"L1 density in {SEDOV_SHELL}*",)),
           Panel("1 - binned peak density / 4", ("*peak density*",),
                 offset=sedov.PEAK_DENSITY_EXACT, scale=sedov.PEAK_DENSITY_EXACT)),
          warm_up={"t_end": 0.0005}, swift="sedov"),
    Sweep("soundwave", "resolution", (16, 32, 64), (16,), {"n_sph": (33, 81), **COURANT},
          {}, (Panel("L1 v_x / (c_s A)", ("L1 v_x / (c_s A)",)),), warm_up={"t_end": 0.01}),
    Sweep("glass", "n_per_side", (8, 16, 24), (8,), {"n_sph": (32, 40, 64)}, {},
          (Panel("density rms scatter", ("density rms scatter",)),), warm_up={"t_end": 0.01}),
    # Up to 3e4: the scene's metrics sum REBOUND's O(N^2) reference again for every point
    # (minutes each at 1e5, which benchmarks/bench_gravity.py times on its own).
    Sweep("gravity_forces", "n_particles", (1000, 10000, 30000), (1000,),
          {"thetas": ((0.3,), (0.4,), (0.7,), (1.0,))}, {"thetas": ((1.0,),)},
          (Panel("median relative force error",
                 ("tree theta = {thetas[0]:g}: median relative error",)),
           Panel("99th percentile relative force error",
                 ("tree theta = {thetas[0]:g}: 99th percentile relative error",))),
          base={"thetas": (0.5,)}, timer="tree"),
    Sweep("gravity_periodic", "n_particles", (1000, 4000), (500,),
          {"mesh_ladder": ((16,), (32,), (128,))}, {"mesh_ladder": ((32,),)},
          (Panel("rms relative force error",
                 ("n_mesh = {mesh_ladder[0]:g}: rms relative force error",)),),
          base={"mesh_ladder": (64,)}, timer="p3m"),
    Sweep("gravity_orbits", "n_particles", (1000,), (1000,),
          {"dt": (1 / 32, 1 / 64, 1 / 256)}, {"dt": (1 / 64,)},
          (Panel("max |E(t)/E(0) - 1|", ("spf: max |E(t)/E(0) - 1|",)),),
          warm_up={"crossing_times": 0.1}),
    Sweep("clump_relax", None, (), (), {"n_sph": (32,), "dt_max_gyr": (0.01, 0.04)},
          {"dt_max_gyr": (0.04,)},
          (Panel("kinetic / |potential| at end", ("kinetic / |potential| energy at end",)),),
          warm_up={"relax_time_gyr": 0.1}),
    Sweep("clump_stability", None, (), (), {"dt_max_gyr": (0.01, 0.04)}, {"dt_max_gyr": (0.04,)},
          (Panel("max |r_half(t)/r_half(0) - 1|", ("max |r_half(t)/r_half(0) - 1|",)),),
          warm_up={"evolve_time_gyr": 0.02}),
    Sweep("drag_fixed", None, (), (), {"n_sph": (32, 40), "travel_mpc": (0.6, 1.2)}, {},
          (Panel("relative error of R_eff", ("R_eff",), relative=True),),
          base={"travel_mpc": 0.3, "compare_with_paper": False},
          warm_up={"travel_mpc": 0.01}, quick=False),
    Sweep("drag_decelerating", None, (), (), {"n_sph": (32, 40)}, {},
          (Panel("relative error of R_eff", ("R_eff",), relative=True),),
          warm_up={"travel_mpc": 0.01}, quick=False),
)

# Scenes bench does not sweep, each with why (a test holds SWEEPS and this to the registry).
NOT_SWEPT = {
    "cold_clump": "a stress scene: its own Courant sweep is the speed-accuracy trade "
                  "(spf verify --tier stress)",
    "noisy_glass": "a stress scene: energy drift over 10x a usual run, not an error to trade",
    "cluster_halo_relax": "set 4's relaxation (cached): its cost is paid once per halo",
    "cluster_halo": "set 4's 1 Gyr halo: one run per model, not a resolution ladder",
    "infall_clump": "set 4's clump preparation (cached)",
    "cluster_infall": "set 4's infall: the paper's seven runs, not a resolution ladder",
}


def sweep_for(name):
    for sweep in SWEEPS:
        if sweep.scene == name:
            return sweep
    raise SceneError(f"no bench sweep for scene {name!r}; sweeps: "
                     f"{', '.join(s.scene for s in SWEEPS)}")


def points(sweep, quick, log=print):
    """[(point name, knob, knob value, overrides)] of a sweep; knobs the scene lacks skipped."""
    scene = get_scene(sweep.scene)
    names = {f.name for f in dataclasses.fields(scene.Params)}
    knobs = {}
    for knob, values in (sweep.quick_knobs if quick else sweep.knobs).items():
        if knob in names:
            knobs[knob] = values
        else:
            log(f"bench: scene {sweep.scene!r} has no parameter {knob!r} yet; "
                f"skipping that axis")
    ladder = (sweep.quick_ladder if quick else sweep.ladder) if sweep.resolution else (None,)
    out, seen = [], set()
    for value in ladder:
        base = {sweep.resolution: value, **sweep.base} if value is not None else dict(sweep.base)
        variants = [("", None, base)] + [(knob, v, {**base, knob: v})
                                         for knob, values in knobs.items() for v in values]
        for knob, knob_value, overrides in variants:
            key = resolve_params(scene, overrides)  # a knob at its default is no new point
            if key in seen:
                continue
            seen.add(key)
            label = ", ".join(f"{k}={_text(v)}" for k, v in overrides.items()) or "defaults"
            out.append((label, knob, knob_value, overrides))
    return out


def _text(value):
    if isinstance(value, tuple) and len(value) == 1:
        value = value[0]
    return f"{value:g}" if isinstance(value, float) else str(value)


def _force_call(sweep, scene, p):
    """The timed solver call of a force-evaluation scene, and its particles."""
    from spf.gravity import accelerations

    particles = scene.initial_conditions(p)[0]
    position, mass = particles.position, particles.mass
    if sweep.timer == "tree":
        return (lambda: accelerations(position, mass, p.softening, method="tree",
                                      theta=float(p.thetas[0]))), particles
    box = scene.BOX
    return (lambda: accelerations(position, mass, 0.0, method="p3m", box=box,
                                  n_mesh=int(p.mesh_ladder[0]))), particles


def measure_point(sweep, overrides, repeats=1):
    """Timing and the scene's metric rows of one point (the repeat with the least CPU time)."""
    scene = get_scene(sweep.scene)
    p = resolve_params(scene, overrides)
    timings = []
    if sweep.timer == "run":
        scene.initial_conditions(p)  # untimed: fills the cache of relaxed glasses and clumps
        for _ in range(repeats):
            load = os.getloadavg()[0]
            wall, cpu = time.perf_counter(), time.process_time()
            result, checks, summary = run_scene(scene, overrides, progress=False)
            timings.append({"wall_s": time.perf_counter() - wall,
                            "cpu_s": time.process_time() - cpu, "load_before": load,
                            "load_after": os.getloadavg()[0], "steps": summary["steps"],
                            "n_particles": summary["n_particles"],
                            "particle_updates": getattr(result, "particle_updates",
                                                        summary["steps"] * summary["n_particles"])})
    else:
        call, particles = _force_call(sweep, scene, p)
        call()  # warm-up: numba's cache
        for _ in range(repeats):
            load = os.getloadavg()[0]
            wall, cpu, calls = time.perf_counter(), time.process_time(), 0
            # One evaluation can take a millisecond: repeat to FORCE_TIMING_S and divide.
            while calls < FORCE_CALLS_MAX and (calls == 0 or time.perf_counter() - wall
                                                < FORCE_TIMING_S):
                call()
                calls += 1
            timings.append({"wall_s": (time.perf_counter() - wall) / calls,
                            "cpu_s": (time.process_time() - cpu) / calls, "load_before": load,
                            "load_after": os.getloadavg()[0], "steps": 0,
                            "n_particles": particles.n, "particle_updates": particles.n})
        checks = scene.metrics(SimpleNamespace(particles=particles, time=0.0, records={}), p)
    return min(timings, key=lambda t: t["cpu_s"]), checks


def warm_up(sweep, log=print):
    """One untimed short run of the scene's cheapest point: loads (or compiles) numba's cache."""
    if sweep.timer != "run" or not sweep.warm_up:
        return
    base = dict(sweep.base)
    if sweep.resolution:
        base[sweep.resolution] = min(sweep.quick_ladder or sweep.ladder)
    try:
        run_scene(get_scene(sweep.scene), {**base, **sweep.warm_up}, progress=False)
    except Exception as error:  # a run this short may be too short for the scene's metrics
        log(f"bench: warm-up of {sweep.scene} failed ({type(error).__name__}: {error}); its "
            "first point's time includes loading numba's cache")


def bench(quick=False, out=None, only=None, repeats=None, log=print):
    """Run the sweeps; write bench.csv, bench.json and a figure per scene to ``out``."""
    from spf.snapshot import git_revision

    from .bench_figures import scene_figure

    out = Path(out) if out is not None else default_out(quick)
    out.mkdir(parents=True, exist_ok=True)
    repeats = repeats or (1 if quick else 2)
    sweeps = [sweep_for(name) for name in only] if only else [
        s for s in SWEEPS if s.quick or not quick]
    if quick and not only:
        skipped = [s.scene for s in SWEEPS if not s.quick]
        log(f"bench --quick: skipping {', '.join(skipped)} (minutes per point; full sweep only)")
    threads = os.environ.get("NUMBA_NUM_THREADS", str(os.cpu_count()))
    revision = git_revision()
    start = time.perf_counter()
    rows, figures = [], {}
    for sweep in sweeps:
        warm_up(sweep, log)
        for label, knob, knob_value, overrides in points(sweep, quick, log):
            timing, checks = measure_point(sweep, overrides, repeats)
            log(f"bench {sweep.scene} [{label}]: {timing['cpu_s']:.3g} CPU-s, "
                f"{timing['wall_s']:.3g} s wall, {timing['particle_updates']:,} updates")
            for c in checks:
                rows.append({"scene": sweep.scene, "point": label, "knob": knob or "",
                             "knob_value": _text(knob_value) if knob else "",
                             "overrides": json.dumps(overrides, sort_keys=True, default=str),
                             **timing, "threads": threads, "metric": c.check,
                             "measured": c.measured, "tolerance": c.tolerance, "units": c.units,
                             "kind": c.kind, "passed": "" if c.passed is None else c.passed,
                             "git_revision": revision})
        write_csv(out / "bench.csv", rows)
        figures[sweep.scene] = scene_figure(sweep, rows_of(rows, sweep.scene), out)
    meta = {"quick": quick, "cores": os.cpu_count(), "threads": threads, "repeats": repeats,
            "git_revision": revision, "date": time.strftime("%Y-%m-%d %H:%M:%S %Z"),
            "duration_s": time.perf_counter() - start, "load_at_end": os.getloadavg(),
            "scenes": [s.scene for s in sweeps],
            "figures": {k: Path(v).name for k, v in figures.items() if v}}
    write_json(out / "bench.json", meta)
    _write_markdown(out)
    return out, meta


def _write_markdown(out):
    """bench.md beside the CSV: the report section, readable on its own."""
    from ..common.jsonio import write_atomic
    from .bench_figures import bench_section

    write_atomic(Path(out) / "bench.md", bench_section(out))


def default_out(quick):
    """runs/verify/quick/bench or runs/verify/full/bench: beside the verification report of the
    tier that ``spf verify`` writes by default (untracked), never a committed report."""
    from .verify import RUNS_FOLDER

    return RUNS_FOLDER / ("quick" if quick else "full") / "bench"


def replot(out):
    """Redraw every figure of a finished bench from its bench.csv (no run)."""
    from .bench_figures import scene_figure

    out = Path(out)
    rows = read_csv(out / "bench.csv")
    meta = json.loads((out / "bench.json").read_text())
    figures = {}
    for name in meta["scenes"]:
        path = scene_figure(sweep_for(name), rows_of(rows, name), out)
        if path:
            figures[name] = Path(path).name
    meta["figures"] = figures
    write_json(out / "bench.json", meta)
    _write_markdown(out)
    return out, meta


def write_csv(path, rows):
    text = io.StringIO(newline="")
    writer = csv.DictWriter(text, fieldnames=COLUMNS)
    writer.writeheader()
    writer.writerows({k: row[k] for k in COLUMNS} for row in rows)
    write_atomic(path, text.getvalue())


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def rows_of(rows, scene):
    return [r for r in rows if r["scene"] == scene]
